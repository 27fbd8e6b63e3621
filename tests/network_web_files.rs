//! Webs from two CSV files (src/scene/network/web_files.rs; DESIGN.md "Web files"): every
//! refusal names the file, the line and the reason; a generated orb web written to the two
//! files and read back is the same web with the same frequencies; nlevp_webs' traced
//! Deinopis web read through the files reproduces its printed table.

mod nlevp_webs;

use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use webdyn::model::network::exact::{StringNetwork, WaveFamily, natural_frequencies};
use webdyn::model::network::modes::{EigenMethod, ModeOptions};
use webdyn::model::network::{BeadModel, Discretization, OrbWeb, Spider, modes};
use webdyn::scene::SceneError;
use webdyn::scene::network::{WebFileError, WebFileProblem, WebFiles, read_web, web_to_csv};

const NODES: &str = "\
id,x,y,z,fixed,mass_kg
hub,0,0,0,0,1e-4
a1,0.1,0,0,1,0
a2,-0.05,0.0866,0,1,0
a3,-0.05,-0.0866,0,1,0
";

const THREADS: &str = "\
a,b,kind,rest_length_m,ea_n,mass_kg
hub,a1,radial,0.09,0.057,3.7e-9
hub,a2,radial,0.09,0.057,3.7e-9
hub,a3,radial,0.09,0.057,3.7e-9
";

/// The two files written into a fresh folder (kept alive with the paths).
#[derive(Debug)]
struct Files {
    _dir: tempfile::TempDir,
    nodes: PathBuf,
    threads: PathBuf,
}

fn files(nodes: &str, threads: &str) -> Files {
    let dir = tempfile::tempdir().unwrap();
    let (n, t) = (dir.path().join("nodes.csv"), dir.path().join("threads.csv"));
    std::fs::write(&n, nodes).unwrap();
    std::fs::write(&t, threads).unwrap();
    Files {
        _dir: dir,
        nodes: n,
        threads: t,
    }
}

fn read(nodes: &str, threads: &str) -> Result<WebFiles, Box<(WebFileError, Files)>> {
    let f = files(nodes, threads);
    read_web(&f.nodes, &f.threads).map_err(|e| Box::new((e, f)))
}

/// Read, expect a refusal in `which` file ("nodes" or "threads") at `line`, and return its
/// problem (the message is printed: what a user sees).
fn refused(nodes: &str, threads: &str, which: &str, line: Option<u64>) -> WebFileProblem {
    let (e, f) = *read(nodes, threads).expect_err("refused");
    let expected: &Path = if which == "nodes" {
        &f.nodes
    } else {
        &f.threads
    };
    println!("{e}");
    assert_eq!(e.file, expected, "{e}");
    assert_eq!(e.line, line, "{e}");
    let message = e.to_string();
    assert!(
        message.starts_with(&expected.display().to_string()),
        "{message}"
    );
    if let Some(l) = line {
        assert!(message.contains(&format!(": line {l}: ")), "{message}");
    }
    *e.problem
}

/// `text` with line `line` (1-based) replaced.
fn with_line(text: &str, line: usize, new: &str) -> String {
    text.lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { new } else { l })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn a_well_formed_web_is_read_with_extra_columns_in_any_order() {
    let web = read(NODES, THREADS).unwrap().web;
    assert_eq!(web.nodes.len(), 4);
    assert_eq!(web.threads.len(), 3);
    assert!(web.nodes[1].fixed && !web.nodes[0].fixed);
    assert_eq!(web.nodes[0].mass, 1e-4);
    assert_eq!(web.threads[2].ends, [0, 3]);
    assert_eq!(web.threads[0].natural_length, 0.09);
    // Columns reordered, an extra column, blanks around fields: the same web.
    let nodes = "\
note, fixed ,mass_kg,id,z,y,x
traced by hand,0,1e-4,hub,0,0,0
,1,0,a1,0,0,0.1
,1,0,a2,0,0.0866,-0.05
,1,0,a3,0,-0.0866,-0.05
";
    let threads = "\
kind,mass_kg,ea_n,rest_length_m,b,a,colour
radial,3.7e-9,0.057,0.09,a1,hub,red
radial,3.7e-9,0.057,0.09,a2,hub,red
radial,3.7e-9,0.057,0.09, a3 ,hub,red
";
    assert_eq!(read(nodes, threads).unwrap().web, web);
}

#[test]
fn non_finite_values_are_refused() {
    let nodes = with_line(NODES, 3, "a1,inf,0,0,1,0");
    let p = refused(&nodes, THREADS, "nodes", Some(3));
    assert!(
        matches!(p, WebFileProblem::NotFinite { column: "x", .. }),
        "{p:?}"
    );
    let threads = with_line(THREADS, 4, "hub,a3,radial,0.09,NaN,3.7e-9");
    let p = refused(NODES, &threads, "threads", Some(4));
    assert!(
        matches!(p, WebFileProblem::NotFinite { column: "ea_n", .. }),
        "{p:?}"
    );
    let nodes = with_line(NODES, 2, "hub,0,zero,0,0,0");
    let p = refused(&nodes, THREADS, "nodes", Some(2));
    assert_eq!(
        p,
        WebFileProblem::NotANumber {
            column: "y".into(),
            value: "zero".into()
        }
    );
}

#[test]
fn negative_masses_are_refused() {
    let nodes = with_line(NODES, 2, "hub,0,0,0,0,-1e-4");
    let p = refused(&nodes, THREADS, "nodes", Some(2));
    assert!(
        matches!(
            p,
            WebFileProblem::OutOfRange {
                column: "mass_kg",
                ..
            }
        ),
        "{p:?}"
    );
    let threads = with_line(THREADS, 3, "hub,a2,radial,0.09,0.057,-3.7e-9");
    let p = refused(NODES, &threads, "threads", Some(3));
    assert!(
        matches!(
            p,
            WebFileProblem::OutOfRange {
                column: "mass_kg",
                ..
            }
        ),
        "{p:?}"
    );
}

#[test]
fn non_positive_rest_lengths_and_stiffnesses_are_refused() {
    let threads = with_line(THREADS, 2, "hub,a1,radial,0,0.057,3.7e-9");
    let p = refused(NODES, &threads, "threads", Some(2));
    assert!(
        matches!(p, WebFileProblem::OutOfRange { column: "rest_length_m", value, .. } if value == 0.0),
        "{p:?}"
    );
    let threads = with_line(THREADS, 4, "hub,a3,radial,0.09,-0.057,3.7e-9");
    let p = refused(NODES, &threads, "threads", Some(4));
    assert!(
        matches!(p, WebFileProblem::OutOfRange { column: "ea_n", .. }),
        "{p:?}"
    );
}

#[test]
fn fixed_must_be_0_or_1() {
    for bad in ["2", "yes", "1.0", ""] {
        let nodes = with_line(NODES, 4, &format!("a2,-0.05,0.0866,0,{bad},0"));
        let p = refused(&nodes, THREADS, "nodes", Some(4));
        assert_eq!(p, WebFileProblem::Fixed { value: bad.into() });
    }
}

#[test]
fn duplicate_node_ids_are_refused() {
    let nodes = with_line(NODES, 5, "a1,-0.05,-0.0866,0,1,0");
    let p = refused(&nodes, THREADS, "nodes", Some(5));
    assert_eq!(
        p,
        WebFileProblem::DuplicateNode {
            id: "a1".into(),
            first_line: 3
        }
    );
}

#[test]
fn duplicate_threads_are_refused_either_way_round() {
    let threads = format!("{THREADS}a2,hub,radial,0.09,0.057,3.7e-9\n");
    let p = refused(NODES, &threads, "threads", Some(5));
    assert_eq!(
        p,
        WebFileProblem::DuplicateThread {
            a: "a2".into(),
            b: "hub".into(),
            first_line: 3
        }
    );
}

#[test]
fn threads_naming_unknown_nodes_are_refused() {
    let threads = with_line(THREADS, 3, "hub,a9,radial,0.09,0.057,3.7e-9");
    let p = refused(NODES, &threads, "threads", Some(3));
    assert!(
        matches!(&p, WebFileProblem::UnknownNode { column: "b", id, .. } if id == "a9"),
        "{p:?}"
    );
}

#[test]
fn self_loops_are_refused() {
    let threads = with_line(THREADS, 2, "hub,hub,radial,0.09,0.057,3.7e-9");
    let p = refused(NODES, &threads, "threads", Some(2));
    assert_eq!(p, WebFileProblem::SelfLoop { id: "hub".into() });
}

#[test]
fn zero_length_threads_are_refused() {
    let nodes = with_line(NODES, 3, "a1,0,0,0,1,0");
    let p = refused(&nodes, THREADS, "threads", Some(2));
    assert!(matches!(p, WebFileProblem::ZeroLength { .. }), "{p:?}");
}

#[test]
fn disconnected_webs_are_refused() {
    // A second, anchored piece: two nodes and a thread apart from the hub's.
    let nodes = format!("{NODES}p,1,1,0,0,0\nq,1,1.1,0,1,0\n");
    let threads = format!("{THREADS}p,q,frame,0.09,0.057,0\n");
    let p = refused(&nodes, &threads, "nodes", Some(6));
    assert!(
        matches!(&p, WebFileProblem::Disconnected { id, pieces: 2, first_line: 2, detail, .. }
            if id == "p" && detail.is_empty()),
        "{p:?}"
    );
    // A node no thread ends at.
    let nodes = format!("{NODES}lonely,1,1,0,1,0\n");
    let p = refused(&nodes, THREADS, "nodes", Some(6));
    assert!(
        matches!(&p, WebFileProblem::Disconnected { detail, .. } if detail.contains("no thread")),
        "{p:?}"
    );
}

#[test]
fn a_piece_without_an_anchor_is_refused() {
    // The stray piece has no anchor: said in the refusal.
    let nodes = format!("{NODES}p,1,1,0,0,0\nq,1,1.1,0,0,0\n");
    let threads = format!("{THREADS}p,q,frame,0.09,0.057,0\n");
    let p = refused(&nodes, &threads, "nodes", Some(6));
    assert!(
        matches!(&p, WebFileProblem::Disconnected { detail, .. } if detail.contains("no anchor")),
        "{p:?}"
    );
    // One piece, no anchor at all.
    let nodes: String = NODES.replace(",1,0\n", ",0,0\n");
    let p = refused(&nodes, THREADS, "nodes", None);
    assert_eq!(p, WebFileProblem::Unanchored);
}

#[test]
fn malformed_files_are_refused() {
    // A missing column.
    let p = refused(&NODES.replace("mass_kg", "mass"), THREADS, "nodes", Some(1));
    assert!(
        matches!(
            p,
            WebFileProblem::MissingColumn {
                column: "mass_kg",
                ..
            }
        ),
        "{p:?}"
    );
    // A column twice.
    let threads: String = THREADS.lines().map(|l| format!("{l},1\n")).collect();
    let threads = threads.replacen(",1\n", ",ea_n\n", 1);
    let p = refused(NODES, &threads, "threads", Some(1));
    assert!(matches!(p, WebFileProblem::DuplicateColumn { .. }), "{p:?}");
    // A row with a field too many.
    let threads = with_line(THREADS, 3, "hub,a2,radial,0.09,0.057,3.7e-9,7");
    let p = refused(NODES, &threads, "threads", Some(3));
    assert!(matches!(p, WebFileProblem::Malformed(_)), "{p:?}");
    // A header and no rows; an empty file.
    let p = refused(
        NODES,
        "a,b,kind,rest_length_m,ea_n,mass_kg\n",
        "threads",
        None,
    );
    assert_eq!(p, WebFileProblem::NoRows { what: "threads" });
    let p = refused("", THREADS, "nodes", Some(1));
    assert!(
        matches!(p, WebFileProblem::MissingColumn { column: "id", .. }),
        "{p:?}"
    );
    // Not UTF-8.
    let f = files(NODES, THREADS);
    std::fs::write(&f.nodes, b"id,x,y,z,fixed,mass_kg\nh\xff,0,0,0,0,0\n").unwrap();
    let e = read_web(&f.nodes, &f.threads).unwrap_err();
    assert!(matches!(*e.problem, WebFileProblem::Read(_)), "{e}");
    // A file that is not there.
    let e = read_web(Path::new("/nonexistent/nodes.csv"), &f.threads).unwrap_err();
    assert!(
        matches!(*e.problem, WebFileProblem::Read(_)) && e.line.is_none(),
        "{e}"
    );
}

#[test]
fn refusals_become_scene_errors_naming_file_and_line() {
    let nodes = with_line(NODES, 2, "hub,0,0,0,0,-1");
    let (e, f) = *read(&nodes, THREADS).unwrap_err();
    let scene: SceneError = e.clone().into();
    assert_eq!(scene.origin, f.nodes.display().to_string());
    assert_eq!(scene.key, "line 2");
    assert_eq!(scene.to_string(), e.to_string());
}

/// The first `count` frequencies of the bead model, Hz (4 segments per thread, about the
/// web's own geometry: a generated web is its equilibrium).
fn bead_frequencies(web: &webdyn::model::network::Web, spider: Option<Spider>) -> Vec<f64> {
    let model = BeadModel::new(web, spider, Discretization::Segments(4), Vector3::zeros()).unwrap();
    modes(
        &model,
        &model.reference(),
        &ModeOptions {
            count: 12,
            method: EigenMethod::Dense,
            normal: Vector3::z(),
        },
    )
    .unwrap()
    .modes
    .iter()
    .map(|m| m.frequency)
    .collect()
}

#[test]
fn a_generated_orb_web_written_and_read_back_has_the_same_frequencies() {
    let generated = OrbWeb {
        radials: 5,
        rings: 2,
        ..OrbWeb::default()
    }
    .generate()
    .unwrap();
    let mut web = generated.web;
    web.nodes[generated.hub[0]].mass = 2e-6;
    web.nodes[generated.rings[1][3]].id = "ring 2, \"radial\" 4".into();
    let (nodes, threads) = web_to_csv(&web);
    let back = read(&nodes, &threads).unwrap().web;
    // Every number parses back to the same f64: the same web, bit for bit.
    assert_eq!(back, web);
    let (before, after) = (bead_frequencies(&web, None), bead_frequencies(&back, None));
    assert_eq!(before, after);
    let exact = |w| {
        natural_frequencies(
            &StringNetwork::from_web(w, None).unwrap(),
            WaveFamily::Spatial,
            12,
        )
        .unwrap()
    };
    assert_eq!(exact(&web), exact(&back));
}

#[test]
fn nlevp_webs_deinopis_web_read_from_the_files_reproduces_its_table() {
    // nlevp_webs' traced Deinopis web (tests/data/nlevp_webs, spider1.m): degree-1 nodes
    // anchored, every string stretched s = 2 (ℓ₀ = L/2), k = EA₀ = 1, ρ = 1 (mass L).
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/nlevp_webs");
    let xy: Vec<(f64, f64)> = std::fs::read_to_string(format!("{dir}/deinopis_nodes.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let (x, y) = l.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect();
    let edges: Vec<(usize, usize)> = std::fs::read_to_string(format!("{dir}/deinopis_edges.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    let mut degree = vec![0; xy.len()];
    for &(a, b) in &edges {
        degree[a - 1] += 1;
        degree[b - 1] += 1;
    }
    let mut nodes = String::from("id,x,y,z,fixed,mass_kg\n");
    for (i, (x, y)) in xy.iter().enumerate() {
        nodes += &format!("{},{x},{y},0,{},0\n", i + 1, u8::from(degree[i] == 1));
    }
    let mut threads = String::from("a,b,kind,rest_length_m,ea_n,mass_kg\n");
    for &(a, b) in &edges {
        let (p, q) = (xy[a - 1], xy[b - 1]);
        let length = (q.0 - p.0).hypot(q.1 - p.1);
        threads += &format!("{a},{b},traced,{},1,{length}\n", length / 2.0);
    }
    let web = read(&nodes, &threads).unwrap().web;
    let network = StringNetwork::from_web(&web, None).unwrap();
    let got = natural_frequencies(&network, WaveFamily::InPlane, 24).unwrap();
    let worst = got
        .iter()
        .zip(&nlevp_webs::DEINOPIS)
        .map(|(g, t)| (g - t).abs())
        .fold(0.0, f64::max);
    println!("Deinopis through the web files: {worst:e} (table to 8 decimals, bound 6e-9)");
    assert!(worst < 6e-9, "{worst:e}");
}

#[test]
fn the_shipped_example_web_is_the_generated_orb_web() {
    // scenes/network/orb-8x4-*.csv (README there): OrbWeb { 8 radials, 4 rings, defaults }.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/network");
    let read = read_web(
        &dir.join("orb-8x4-nodes.csv"),
        &dir.join("orb-8x4-threads.csv"),
    )
    .unwrap()
    .web;
    let generated = OrbWeb {
        radials: 8,
        rings: 4,
        ..OrbWeb::default()
    }
    .generate()
    .unwrap()
    .web;
    assert_eq!(read, generated);
}
