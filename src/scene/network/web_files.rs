//! Any web from two CSV files (issue 19, item 2; DESIGN.md "Web files"): a traced or
//! user-made web read into [`Web`], every refusal naming the file, the line and the reason.
//!
//! The contract (header row; extra columns allowed and ignored, in any order):
//!
//! - nodes `id,x,y,z,fixed,mass_kg`: a unique, non-empty id; the position in metres
//!   (finite); `fixed` 0 or 1 (1: an anchor); `mass_kg` a point mass at the node, kg
//!   (finite, ≥ 0; 0 for none);
//! - threads `a,b,kind,rest_length_m,ea_n,mass_kg`: the ids of its two nodes (known,
//!   different, and no other thread between the same two); its kind (`radial`, `spiral`,
//!   `frame`, `mooring` or a name of the user's, not empty); its natural length ℓ₀, m, and
//!   axial stiffness EA, N, finite and > 0 (eq. 2's tension EA(ℓ − ℓ₀)/ℓ₀); the whole
//!   thread's mass, kg (finite, ≥ 0).
//!
//! The web must hold together: its two end nodes apart (a thread needs a direction), one
//! piece (every node reached from every other along threads), and at least one anchor (an
//! unanchored web has no equilibrium). Leading and trailing blanks of a field are ignored;
//! a file is at most [`MAX_WEB_FILE_BYTES`] (so `/dev/zero` is refused, not read forever).
//!
//! Reading files is not physics: the web's meaning and its own validation are
//! [`crate::model::network::web`]'s; this is the edge that turns text into it.

use crate::model::network::web::{Node, Thread, ThreadKind, Web, WebError, WebItem};
use crate::scene::{ECHO_LIMIT, SceneError, cap_echo};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Largest web file read, bytes: 64 MiB, room for a million threads at ~60 bytes a row.
pub const MAX_WEB_FILE_BYTES: u64 = 64 << 20;

/// The nodes file's columns, in the contract's order.
pub const NODE_COLUMNS: [&str; 6] = ["id", "x", "y", "z", "fixed", "mass_kg"];

/// The threads file's columns, in the contract's order.
pub const THREAD_COLUMNS: [&str; 6] = ["a", "b", "kind", "rest_length_m", "ea_n", "mass_kg"];

/// What is wrong with a web file (the reason of a [`WebFileError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WebFileProblem {
    /// The file cannot be read, is too large or is not UTF-8 text.
    #[error("cannot read the web file: {0}")]
    Read(String),
    /// Not well-formed CSV (e.g. a row with more or fewer fields than the header).
    #[error("malformed CSV: {0}")]
    Malformed(String),
    /// The header lacks a column of the contract.
    #[error(
        "no column \"{column}\" in the header; the columns are {expected} (extra columns allowed)"
    )]
    MissingColumn {
        /// The missing column.
        column: &'static str,
        /// The contract's columns.
        expected: String,
    },
    /// The header names a column of the contract twice.
    #[error("column \"{column}\" appears twice in the header")]
    DuplicateColumn {
        /// The column.
        column: String,
    },
    /// A number column holds something else.
    #[error("{column} = \"{value}\" is not a number")]
    NotANumber {
        /// The column.
        column: String,
        /// The text found (capped).
        value: String,
    },
    /// A number is NaN or infinite.
    #[error("{column} = {value} is not finite")]
    NotFinite {
        /// The column.
        column: &'static str,
        /// The value.
        value: f64,
    },
    /// A number is outside its range.
    #[error("{column} = {value} is out of range; allowed: {allowed}")]
    OutOfRange {
        /// The column.
        column: &'static str,
        /// The value.
        value: f64,
        /// The allowed range, with its unit.
        allowed: &'static str,
    },
    /// `fixed` is neither 0 nor 1.
    #[error("fixed = \"{value}\": allowed 0 (free) or 1 (an anchor)")]
    Fixed {
        /// The text found (capped).
        value: String,
    },
    /// An id or a kind is empty.
    #[error("{column} is empty")]
    Empty {
        /// The column.
        column: &'static str,
    },
    /// Two nodes share an id.
    #[error("node id \"{id}\" is used twice (first on line {first_line})")]
    DuplicateNode {
        /// The id.
        id: String,
        /// The line of the first node with it.
        first_line: u64,
    },
    /// A thread names a node the nodes file does not have.
    #[error("{column} = \"{id}\" names no node of {nodes}")]
    UnknownNode {
        /// `a` or `b`.
        column: &'static str,
        /// The id (capped).
        id: String,
        /// The nodes file.
        nodes: String,
    },
    /// A thread joins a node to itself.
    #[error("the thread joins node \"{id}\" to itself")]
    SelfLoop {
        /// The node.
        id: String,
    },
    /// A second thread between the same two nodes.
    #[error(
        "a second thread between nodes \"{a}\" and \"{b}\" (the first on line {first_line}): give one thread, its EA and mass the sum of theirs if they are parallel"
    )]
    DuplicateThread {
        /// One node.
        a: String,
        /// The other.
        b: String,
        /// The line of the first thread between them.
        first_line: u64,
    },
    /// A thread whose two nodes are at the same position.
    #[error(
        "nodes \"{a}\" and \"{b}\" are at the same position: the thread has no length and no direction"
    )]
    ZeroLength {
        /// One node.
        a: String,
        /// The other.
        b: String,
    },
    /// The file has a header and no rows.
    #[error("no {what}: the file has a header and no rows")]
    NoRows {
        /// `nodes` or `threads`.
        what: &'static str,
    },
    /// The web falls apart.
    #[error(
        "the web falls apart into {pieces} pieces: node \"{id}\" is not connected to node \"{first}\" (line {first_line}) by threads{detail}"
    )]
    Disconnected {
        /// A node of a piece apart from the first node's.
        id: String,
        /// The first node.
        first: String,
        /// Its line.
        first_line: u64,
        /// How many pieces.
        pieces: usize,
        /// What else is known of the stray piece (it has no anchor, or no thread at all).
        detail: String,
    },
    /// No node is fixed.
    #[error(
        "no node is fixed (fixed = 1): an unanchored web has no equilibrium — under gravity it falls, without it its position is undetermined"
    )]
    Unanchored,
    /// Anything else the web's own validation refuses.
    #[error("{0}")]
    Web(WebError),
}

/// A web file refused: the file, the line (1 is the header; none for the file as a whole)
/// and the reason. The command line reports it as bad input, exit code 2 (through
/// [`SceneError`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WebFileError {
    /// The nodes or threads file.
    pub file: PathBuf,
    /// The line the problem is on, if it is on one.
    pub line: Option<u64>,
    /// What is wrong (boxed: it keeps the error small, clippy's `result_large_err`).
    pub problem: Box<WebFileProblem>,
}

impl fmt::Display for WebFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}: line {line}: {}", self.file.display(), self.problem),
            None => write!(f, "{}: {}", self.file.display(), self.problem),
        }
    }
}

impl std::error::Error for WebFileError {}

impl From<WebFileError> for SceneError {
    /// Origin the file, key the line, message the reason: printed as
    /// `file: line N: reason`, as [`WebFileError`] displays itself.
    fn from(e: WebFileError) -> Self {
        SceneError {
            origin: e.file.display().to_string(),
            key: e.line.map(|l| format!("line {l}")).unwrap_or_default(),
            message: e.problem.to_string(),
        }
    }
}

/// A web read from its files, with where each node and thread came from.
#[derive(Debug, Clone, PartialEq)]
pub struct WebFiles {
    /// The web (validated; no silk per kind: every kind has eq. 2's linear law until a scene
    /// gives it one).
    pub web: Web,
    /// The nodes file.
    pub nodes_file: PathBuf,
    /// The threads file.
    pub threads_file: PathBuf,
    /// The line of each node in the nodes file.
    pub node_lines: Vec<u64>,
    /// The line of each thread in the threads file.
    pub thread_lines: Vec<u64>,
}

impl WebFiles {
    /// A [`WebError`] about this web placed in its file and line (for the errors found after
    /// reading: a spider on an anchor, a silk that cannot be used).
    pub fn locate(&self, error: WebError) -> WebFileError {
        let (file, line) = match error.item() {
            WebItem::Node(i) => (&self.nodes_file, self.node_lines.get(i).copied()),
            WebItem::Thread(t) => (&self.threads_file, self.thread_lines.get(t).copied()),
            _ => (&self.threads_file, None),
        };
        WebFileError {
            file: file.clone(),
            line,
            problem: Box::new(WebFileProblem::Web(error)),
        }
    }
}

#[derive(Deserialize)]
struct NodeRow {
    id: String,
    x: f64,
    y: f64,
    z: f64,
    fixed: String,
    mass_kg: f64,
}

#[derive(Deserialize)]
struct ThreadRow {
    a: String,
    b: String,
    kind: String,
    rest_length_m: f64,
    ea_n: f64,
    mass_kg: f64,
}

#[derive(Serialize)]
struct NodeOut<'a> {
    id: &'a str,
    x: f64,
    y: f64,
    z: f64,
    fixed: u8,
    mass_kg: f64,
}

#[derive(Serialize)]
struct ThreadOut<'a> {
    a: &'a str,
    b: &'a str,
    kind: &'a str,
    rest_length_m: f64,
    ea_n: f64,
    mass_kg: f64,
}

/// Read the web of the nodes file `nodes` and the threads file `threads`.
pub fn read_web(nodes: &Path, threads: &Path) -> Result<WebFiles, WebFileError> {
    let node_bytes = read_bytes(nodes)?;
    let thread_bytes = read_bytes(threads)?;
    read_web_from(nodes, &node_bytes, threads, &thread_bytes)
}

/// [`read_web`] of the files' contents, `nodes` and `threads` naming them in errors.
pub fn read_web_from(
    nodes: &Path,
    node_text: &[u8],
    threads: &Path,
    thread_text: &[u8],
) -> Result<WebFiles, WebFileError> {
    let at = |file: &Path, line: Option<u64>, problem| WebFileError {
        file: file.to_path_buf(),
        line,
        problem: Box::new(problem),
    };
    let mut web = Web::default();
    let mut node_lines = Vec::new();
    let mut ids: HashMap<String, usize> = HashMap::new();
    for row in rows::<NodeRow>(nodes, node_text, &NODE_COLUMNS)? {
        let (line, row) = row?;
        let here = |problem| at(nodes, Some(line), problem);
        let fixed = match row.fixed.as_str() {
            "0" => false,
            "1" => true,
            other => {
                return Err(here(WebFileProblem::Fixed {
                    value: cap_echo(other, ECHO_LIMIT),
                }));
            }
        };
        if row.id.is_empty() {
            return Err(here(WebFileProblem::Empty { column: "id" }));
        }
        if let Some(&first) = ids.get(&row.id) {
            return Err(here(WebFileProblem::DuplicateNode {
                id: cap_echo(&row.id, ECHO_LIMIT),
                first_line: node_lines[first],
            }));
        }
        for (column, value) in [("x", row.x), ("y", row.y), ("z", row.z)] {
            finite(column, value).map_err(here)?;
        }
        at_least_zero("mass_kg", row.mass_kg, "finite and >= 0, kg (0 for none)").map_err(here)?;
        ids.insert(row.id.clone(), web.nodes.len());
        node_lines.push(line);
        web.nodes.push(Node {
            id: row.id,
            position: Vector3::new(row.x, row.y, row.z),
            fixed,
            mass: row.mass_kg,
        });
    }
    if web.nodes.is_empty() {
        return Err(at(nodes, None, WebFileProblem::NoRows { what: "nodes" }));
    }
    let mut thread_lines = Vec::new();
    let mut pairs: HashMap<(usize, usize), u64> = HashMap::new();
    for row in rows::<ThreadRow>(threads, thread_text, &THREAD_COLUMNS)? {
        let (line, row) = row?;
        let here = |problem| at(threads, Some(line), problem);
        let mut ends = [0; 2];
        for (end, (column, id)) in ends.iter_mut().zip([("a", &row.a), ("b", &row.b)]) {
            if id.is_empty() {
                return Err(here(WebFileProblem::Empty { column }));
            }
            *end = *ids.get(id).ok_or_else(|| {
                here(WebFileProblem::UnknownNode {
                    column,
                    id: cap_echo(id, ECHO_LIMIT),
                    nodes: nodes.display().to_string(),
                })
            })?;
        }
        let [a, b] = ends;
        let name = |i: usize| cap_echo(&web.nodes[i].id, ECHO_LIMIT);
        if a == b {
            return Err(here(WebFileProblem::SelfLoop { id: name(a) }));
        }
        if let Some(&first_line) = pairs.get(&(a.min(b), a.max(b))) {
            return Err(here(WebFileProblem::DuplicateThread {
                a: name(a),
                b: name(b),
                first_line,
            }));
        }
        if row.kind.is_empty() {
            return Err(here(WebFileProblem::Empty { column: "kind" }));
        }
        positive("rest_length_m", row.rest_length_m, "finite and > 0, m").map_err(here)?;
        positive("ea_n", row.ea_n, "finite and > 0, N").map_err(here)?;
        at_least_zero("mass_kg", row.mass_kg, "finite and >= 0, kg (0: massless)").map_err(here)?;
        if web.nodes[a].position == web.nodes[b].position {
            return Err(here(WebFileProblem::ZeroLength {
                a: name(a),
                b: name(b),
            }));
        }
        pairs.insert((a.min(b), a.max(b)), line);
        thread_lines.push(line);
        web.threads.push(Thread {
            ends,
            kind: ThreadKind::from_name(&row.kind),
            natural_length: row.rest_length_m,
            ea: row.ea_n,
            mass: row.mass_kg,
        });
    }
    if web.threads.is_empty() {
        return Err(at(
            threads,
            None,
            WebFileProblem::NoRows { what: "threads" },
        ));
    }
    let part = web.parts();
    let pieces = 1 + part.iter().copied().max().unwrap_or(0);
    if pieces > 1 {
        let stray = part.iter().position(|&p| p != part[0]).unwrap_or(0);
        let members: Vec<usize> = (0..part.len())
            .filter(|&i| part[i] == part[stray])
            .collect();
        let detail = if members.len() == 1 {
            ": no thread ends at it".to_string()
        } else if members.iter().all(|&i| !web.nodes[i].fixed) {
            format!(
                "; its piece of {} nodes has no anchor either",
                members.len()
            )
        } else {
            String::new()
        };
        return Err(at(
            nodes,
            Some(node_lines[stray]),
            WebFileProblem::Disconnected {
                id: cap_echo(&web.nodes[stray].id, ECHO_LIMIT),
                first: cap_echo(&web.nodes[0].id, ECHO_LIMIT),
                first_line: node_lines[0],
                pieces,
                detail,
            },
        ));
    }
    if !web.nodes.iter().any(|n| n.fixed) {
        return Err(at(nodes, None, WebFileProblem::Unanchored));
    }
    let files = WebFiles {
        web,
        nodes_file: nodes.to_path_buf(),
        threads_file: threads.to_path_buf(),
        node_lines,
        thread_lines,
    };
    // Everything the model refuses was refused above, each with its line; the model's own
    // validation stays the last word (a check added there is reported here, placed).
    files.web.validate().map_err(|e| files.locate(e))?;
    Ok(files)
}

/// The web as the two files' text (nodes, threads), in the contract's columns: what
/// [`read_web_from`] reads back to the same web (numbers in the shortest form that parses
/// to the same f64). Its silk per kind is not written (the files have no column for it).
pub fn web_to_csv(web: &Web) -> (String, String) {
    let mut nodes = csv::Writer::from_writer(Vec::new());
    for n in &web.nodes {
        nodes
            .serialize(NodeOut {
                id: &n.id,
                x: n.position.x,
                y: n.position.y,
                z: n.position.z,
                fixed: u8::from(n.fixed),
                mass_kg: n.mass,
            })
            .expect("writing CSV to memory cannot fail");
    }
    let mut threads = csv::Writer::from_writer(Vec::new());
    for t in &web.threads {
        threads
            .serialize(ThreadOut {
                a: &web.nodes[t.ends[0]].id,
                b: &web.nodes[t.ends[1]].id,
                kind: t.kind.name(),
                rest_length_m: t.natural_length,
                ea_n: t.ea,
                mass_kg: t.mass,
            })
            .expect("writing CSV to memory cannot fail");
    }
    let text = |w: csv::Writer<Vec<u8>>| {
        String::from_utf8(w.into_inner().expect("in memory")).expect("written from str and f64")
    };
    (text(nodes), text(threads))
}

fn read_bytes(path: &Path) -> Result<Vec<u8>, WebFileError> {
    use std::io::Read;
    let error = |message: String| WebFileError {
        file: path.to_path_buf(),
        line: None,
        problem: Box::new(WebFileProblem::Read(message)),
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_WEB_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| error(e.to_string()))?;
    if bytes.len() as u64 > MAX_WEB_FILE_BYTES {
        return Err(error(format!(
            "larger than the {MAX_WEB_FILE_BYTES}-byte (64 MiB) limit"
        )));
    }
    Ok(bytes)
}

/// The rows of a CSV text as `R`, each with its line, after checking the header has each
/// of `columns` once.
fn rows<'a, R: serde::de::DeserializeOwned>(
    file: &'a Path,
    text: &'a [u8],
    columns: &'a [&'static str],
) -> Result<impl Iterator<Item = Result<(u64, R), WebFileError>> + 'a, WebFileError> {
    let at = move |line: Option<u64>, problem| WebFileError {
        file: file.to_path_buf(),
        line,
        problem: Box::new(problem),
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text);
    let headers = reader
        .headers()
        .map_err(|e| at(e.position().map(|p| p.line()), malformed(&e)))?
        .clone();
    for column in columns {
        match headers.iter().filter(|h| h == column).count() {
            0 => {
                return Err(at(
                    Some(1),
                    WebFileProblem::MissingColumn {
                        column,
                        expected: columns.join(","),
                    },
                ));
            }
            1 => {}
            _ => {
                return Err(at(
                    Some(1),
                    WebFileProblem::DuplicateColumn {
                        column: column.to_string(),
                    },
                ));
            }
        }
    }
    Ok(reader.into_records().map(move |record| {
        let record = record.map_err(|e| at(e.position().map(|p| p.line()), malformed(&e)))?;
        let line = record.position().map(|p| p.line());
        record
            .deserialize::<R>(Some(&headers))
            .map(|row| (line.unwrap_or(0), row))
            .map_err(|e| {
                let problem = match e.kind() {
                    csv::ErrorKind::Deserialize { err, .. } => match err.field() {
                        Some(field) => WebFileProblem::NotANumber {
                            column: headers.get(field as usize).unwrap_or("?").to_string(),
                            value: cap_echo(record.get(field as usize).unwrap_or(""), ECHO_LIMIT),
                        },
                        None => WebFileProblem::Malformed(err.to_string()),
                    },
                    _ => malformed(&e),
                };
                at(line, problem)
            })
    }))
}

/// A CSV error's reason, without the position the error's own text repeats.
fn malformed(e: &csv::Error) -> WebFileProblem {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => WebFileProblem::Malformed(format!("{len} fields where the header has {expected_len}")),
        csv::ErrorKind::Utf8 { .. } => WebFileProblem::Read("not UTF-8 text".into()),
        csv::ErrorKind::Io(io) => WebFileProblem::Read(io.to_string()),
        _ => WebFileProblem::Malformed(cap_echo(&e.to_string(), ECHO_LIMIT)),
    }
}

fn finite(column: &'static str, value: f64) -> Result<(), WebFileProblem> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(WebFileProblem::NotFinite { column, value })
    }
}

fn positive(column: &'static str, value: f64, allowed: &'static str) -> Result<(), WebFileProblem> {
    finite(column, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(WebFileProblem::OutOfRange {
            column,
            value,
            allowed,
        })
    }
}

fn at_least_zero(
    column: &'static str,
    value: f64,
    allowed: &'static str,
) -> Result<(), WebFileProblem> {
    finite(column, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(WebFileProblem::OutOfRange {
            column,
            value,
            allowed,
        })
    }
}
