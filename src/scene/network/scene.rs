//! The whole web's scene (issue 19): the `[network]` table and its loader. A scene is a web
//! (a generated orb web, the two CSV files of a traced one, or eq. (35)'s three strings),
//! split into beads, with its spider, gravity, the loaded equilibrium statics finds for it,
//! and the start the dynamics runs from (the spider displaced from that equilibrium, an
//! impulse at a node).

use super::super::check::{Checker, Overrides};
use super::super::file::{read, scene_name};
use super::super::run::{RunSettings, run_settings};
use super::super::{Motion, SceneError};
use super::loads::{RawForce, read_forces};
use super::radial_webs::{RADIAL_LEG_LENGTH, RadialKind, max_leg_length, radial_scene_web};
use super::silk::{RawSilk, read_silks};
use super::web_files::read_web;
use crate::model::network::dynamics::{self, Postures, State};
use crate::model::network::{
    BeadModel, Discretization, Hub, OrbWeb, Spider, StaticsOptions, Web, equilibrium,
};
use crate::model::network::{ForceHistory, ThreadKind};
use crate::model::paper;
use crate::model::web3d::Web3dStrategy;
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Most segments a scene's bead system may have: 2·10⁶ (a few hundred MB of statics and
/// samples; issue 19's scale target is 10⁴).
pub const MAX_SEGMENTS: usize = 2_000_000;

/// Which web a scene is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NetworkWeb {
    /// A generated orb web ([`OrbWeb`], with the scene's radials and rings).
    Orb,
    /// The web of two CSV files (`nodes`, `threads`).
    Files,
    /// Eq. (35)'s three strings with eq. (36)'s values (`vibrate`'s web), massless: the
    /// paper's radial web as a network.
    ThreeStrings,
    /// §2.2's strand (the `shake` motion's web, eqs. 25–27), massless.
    Strand,
    /// N regular strands (`strands = N`) with eq. (36)'s values (`vibrate`'s and `web3d`'s
    /// regular N-gon), massless.
    Strands,
}

impl NetworkWeb {
    /// The name in the scene file.
    pub fn name(self) -> &'static str {
        match self {
            NetworkWeb::Orb => "orb",
            NetworkWeb::Files => "files",
            NetworkWeb::ThreeStrings => "three_strings",
            NetworkWeb::Strand => "strand",
            NetworkWeb::Strands => "strands",
        }
    }

    /// The paper's radial web this is, if it is one (`strands`: the scene's N).
    fn radial(self, strands: usize) -> Option<RadialKind> {
        match self {
            NetworkWeb::ThreeStrings => Some(RadialKind::Regular(paper::THREE_STRINGS)),
            NetworkWeb::Strand => Some(RadialKind::Strand),
            NetworkWeb::Strands => Some(RadialKind::Regular(strands)),
            NetworkWeb::Orb | NetworkWeb::Files => None,
        }
    }
}

/// A validated network scene: the bead system, its equilibrium and the start of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkScene {
    /// Name used for recordings (`network-<name>`).
    pub name: String,
    /// Run settings.
    pub run: RunSettings,
    /// Which web.
    pub web_kind: NetworkWeb,
    /// The web.
    pub web: Web,
    /// Its bead system with the spider and gravity.
    pub model: BeadModel,
    /// Segments per thread (massive threads; massless ones have one).
    pub segments: usize,
    /// The node the point-mass spider sits on.
    pub spider_node: usize,
    /// The loaded equilibrium the run starts from.
    pub equilibrium: crate::model::network::Equilibrium,
    /// The start: the equilibrium with the spider displaced and the impulse applied.
    pub start: State,
    /// The spider's displacement from the equilibrium and its velocity, m, m/s.
    pub initial: [f64; 6],
    /// An impulse at a node at t = 0: (node index, J in N·s).
    pub impulse: Option<(usize, [f64; 3])>,
    /// How many modes the model summary lists (0: none).
    pub modes: usize,
    /// The rigid spider's postures and strategy (`spider = "legs"`), `None` for a point mass.
    pub postures: Option<Postures>,
    /// Bound of the fastest angular frequency of the bead system at the start, rad/s.
    pub fastest: f64,
    /// Force histories at nodes (`[[network.force]]`).
    pub loads: Vec<ForceHistory>,
}

#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(in crate::scene) struct RawNetwork {
    web: Option<NetworkWeb>,
    nodes: Option<String>,
    threads: Option<String>,
    radials: Option<i64>,
    rings: Option<i64>,
    strands: Option<i64>,
    segments: Option<i64>,
    gravity: Option<Vec<f64>>,
    spider_mass: Option<f64>,
    spider_node: Option<i64>,
    initial: Option<Vec<f64>>,
    impulse: Option<Vec<f64>>,
    modes: Option<i64>,
    spider: Option<SpiderKind>,
    leg_length: Option<f64>,
    phi_plus_deg: Option<f64>,
    phi_minus_deg: Option<f64>,
    strategy: Option<Web3dStrategy>,
    dwell_s: Option<f64>,
    silk: Option<BTreeMap<String, RawSilk>>,
    force: Option<Vec<RawForce>>,
}

/// The spider of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpiderKind {
    /// A point mass at a node.
    Point,
    /// A rigid body whose legs grip the orb web's hub ring, or a radial web's strands
    /// (translating, its posture switched by the strategy).
    Legs,
}

/// Load a network scene (`file` = None: a generated orb web of 8 radials and 4 rings, 2
/// segments per thread, the paper's spider at the hub, gravity in the web's plane, the spider
/// started 1 mm out of the plane, 0.4 s) and apply `overrides`.
pub fn load_network(
    file: Option<&Path>,
    overrides: &Overrides,
) -> Result<NetworkScene, SceneError> {
    load_network_from(file, None, overrides)
}

fn count(
    c: &Checker,
    key: &str,
    value: Option<i64>,
    default: usize,
    lo: usize,
    hi: usize,
) -> Result<usize, SceneError> {
    let v = c.number(
        key,
        value.map(|v| v as f64),
        default as f64,
        &format!("whole numbers {lo}..={hi}"),
        |v| v.fract() == 0.0 && v >= lo as f64 && v <= hi as f64,
    )?;
    Ok(v as usize)
}

/// [`load_network`] from `file`, or from `text` (a sweep's point) with `file` naming it in
/// errors.
pub fn load_network_from(
    file: Option<&Path>,
    text: Option<&str>,
    overrides: &Overrides,
) -> Result<NetworkScene, SceneError> {
    let raw = read(file, text, Motion::Network)?;
    let c = Checker { file, overrides };
    let w = raw.network.clone().unwrap_or_default();
    let files_given = c.overrides.get_text("network.nodes").is_some()
        || c.overrides.get_text("network.threads").is_some();
    let web_kind = if files_given {
        NetworkWeb::Files
    } else {
        w.web.unwrap_or(NetworkWeb::Orb)
    };
    let segments = count(&c, "network.segments", w.segments, 2, 1, 100_000)?;
    let spider_kind = match c.overrides.get_text("network.spider") {
        None => w.spider.unwrap_or(SpiderKind::Point),
        Some(t) if t == "point" => SpiderKind::Point,
        Some(t) if t == "legs" => SpiderKind::Legs,
        Some(t) => {
            return Err(c.error(
                "network.spider",
                format!("\"{t}\" is not a spider; expected \"point\" or \"legs\""),
            ));
        }
    };
    let legs = match spider_kind {
        SpiderKind::Point => None,
        SpiderKind::Legs => {
            if web_kind == NetworkWeb::Files {
                return Err(c.error(
                    "network.spider",
                    "\"legs\" grips a generated orb web's hub ring or a radial web's strands: it needs web = \"orb\", \"strand\", \"three_strings\" or \"strands\"".into(),
                ));
            }
            let angle = |key: &str, v: Option<f64>, default: f64| {
                c.number(key, v, default, "[0, 80] degrees", |d| {
                    (0.0..=80.0).contains(&d)
                })
                .map(f64::to_radians)
            };
            let phi_plus = angle("network.phi_plus_deg", w.phi_plus_deg, paper::PHI_PLUS_DEG)?;
            let phi_minus = angle(
                "network.phi_minus_deg",
                w.phi_minus_deg,
                paper::PHI_MINUS.to_degrees(),
            )?;
            let strategy = match c.overrides.get_text("network.strategy") {
                None => w.strategy.unwrap_or(Web3dStrategy::Pump),
                Some(text) => <Web3dStrategy as clap::ValueEnum>::from_str(&text, false)
                    .map_err(|_| {
                        c.error(
                            "network.strategy",
                            format!(
                                "\"{text}\" is not a strategy; expected \"pump\", \"damp\" or \"none\""
                            ),
                        )
                    })?,
            };
            Some(Postures {
                strategy,
                phi_plus,
                phi_minus,
                dwell: 0.0,
            })
        }
    };
    let strands = match web_kind {
        NetworkWeb::Strands => count(&c, "network.strands", w.strands, 6, 2, 10_000)?,
        _ => paper::THREE_STRINGS,
    };
    let mut radial_spider = None;
    let (web, hub, default_gravity, generated) = match web_kind {
        NetworkWeb::Orb => {
            let radials = count(&c, "network.radials", w.radials, 8, 3, 10_000)?;
            let rings = count(&c, "network.rings", w.rings, 4, 1, 10_000)?;
            if radials * (rings + 2) > MAX_SEGMENTS / 4 {
                return Err(c.error(
                    "network.rings",
                    format!(
                        "{radials} radials × ({rings} rings + 2) nodes; at most {} (memory and time): use fewer radials or rings",
                        MAX_SEGMENTS / 4
                    ),
                ));
            }
            let mut orb = OrbWeb {
                radials,
                rings,
                ..OrbWeb::default()
            };
            // Silks before generating: the prestress rule inverts each kind's law.
            let kinds = [
                ThreadKind::Radial,
                ThreadKind::Spiral,
                ThreadKind::Frame,
                ThreadKind::Mooring,
            ];
            for (kind, silk) in read_silks(&c, w.silk.as_ref().unwrap_or(&BTreeMap::new()), &kinds)?
            {
                match kind {
                    ThreadKind::Radial => orb.radial.silk = silk,
                    ThreadKind::Spiral => orb.spiral.silk = silk,
                    ThreadKind::Frame => orb.frame.silk = silk,
                    _ => orb.mooring.silk = silk,
                }
            }
            if let Some(p) = &legs {
                // The hub ring where the legs reach at φ₋: h cos φ₋, inside the spiral.
                let h = c.number(
                    "network.leg_length",
                    w.leg_length,
                    0.01,
                    &format!(
                        "(0, spiral_inner / cos φ₋ = {:.4}) m",
                        orb.spiral_inner / p.phi_minus.cos()
                    ),
                    |h| h > 0.0 && h * p.phi_minus.cos() < orb.spiral_inner,
                )?;
                orb.hub = Hub::Ring {
                    radius: h * p.phi_minus.cos(),
                };
            }
            let generated = orb
                .generate()
                .map_err(|e| c.error("network.radials", e.to_string()))?;
            let hub = generated.hub[0];
            // A vertical orb web: gravity in its plane, along −y.
            (
                generated.web.clone(),
                Some(hub),
                [0.0, -paper::GRAVITY, 0.0],
                Some(generated),
            )
        }
        NetworkWeb::ThreeStrings | NetworkWeb::Strand | NetworkWeb::Strands => {
            let kind = web_kind.radial(strands).expect("a radial web");
            let legs = match &legs {
                None => None,
                Some(p) => {
                    let most = max_leg_length(kind);
                    let h = c.number(
                        "network.leg_length",
                        w.leg_length,
                        RADIAL_LEG_LENGTH.min(0.5 * most),
                        &format!("(0, {most}) m: every strand taut at the centre"),
                        |h| h > 0.0 && h < most,
                    )?;
                    Some((h, p))
                }
            };
            let mass = c.positive("network.spider_mass", w.spider_mass, paper::SPIDER_MASS)?;
            let radial = radial_scene_web(kind, mass, legs)
                .map_err(|e| c.error("network.web", e.to_string()))?;
            radial_spider = legs.map(|_| radial.spider.clone());
            // The paper's radial models have no gravity (§2.2, §2.3).
            (
                radial.generated.web,
                Some(radial.generated.hub[0]),
                [0.0; 3],
                None,
            )
        }
        NetworkWeb::Files => {
            let path = |key: &str, value: &Option<String>| -> Result<PathBuf, SceneError> {
                match c.overrides.get_text(key) {
                    Some(p) => Ok(PathBuf::from(p)),
                    None => match value {
                        // Relative to the scene file's folder.
                        Some(p) => Ok(file
                            .and_then(Path::parent)
                            .map_or_else(|| PathBuf::from(p), |d| d.join(p))),
                        None => Err(c.error(
                            key,
                            "web = \"files\" needs both nodes and threads (CSV files; --nodes, --threads)"
                                .into(),
                        )),
                    },
                }
            };
            let nodes = path("network.nodes", &w.nodes)?;
            let threads = path("network.threads", &w.threads)?;
            (
                read_web(&nodes, &threads)?.web,
                None,
                [0.0, -paper::GRAVITY, 0.0],
                None,
            )
        }
    };
    let mut web = web;
    if web_kind != NetworkWeb::Orb
        && let Some(raw_silks) = &w.silk
    {
        let mut kinds: Vec<ThreadKind> = web.threads.iter().map(|t| t.kind.clone()).collect();
        kinds.sort();
        kinds.dedup();
        web.silks.extend(read_silks(&c, raw_silks, &kinds)?);
    }
    let massive = web.threads.iter().filter(|t| t.mass > 0.0).count();
    let total = massive * segments + (web.threads.len() - massive);
    if total > MAX_SEGMENTS {
        return Err(c.error(
            "network.segments",
            format!(
                "{segments} segments × {massive} massive threads = {total} segments; at most {MAX_SEGMENTS} (memory and time): use fewer segments or a smaller web"
            ),
        ));
    }
    let node_range = format!("a free node's index 0..{} of the web", web.nodes.len());
    let spider_node = match (
        w.spider_node,
        c.overrides.get_number("network.spider_node"),
        hub,
    ) {
        (None, None, Some(h)) => h,
        _ => {
            let first_free = web.nodes.iter().position(|n| !n.fixed).unwrap_or(0);
            let v = c.number(
                "network.spider_node",
                w.spider_node.map(|v| v as f64),
                hub.unwrap_or(first_free) as f64,
                &node_range,
                |v| {
                    v.fract() == 0.0
                        && v >= 0.0
                        && (v as usize) < web.nodes.len()
                        && !web.nodes[v as usize].fixed
                },
            )?;
            v as usize
        }
    };
    let spider_mass = c.positive("network.spider_mass", w.spider_mass, paper::SPIDER_MASS)?;
    let gravity = c.list(
        "network.gravity",
        w.gravity,
        &default_gravity,
        "gx, gy, gz in m/s²",
    )?;
    let spider = match (&legs, &generated, radial_spider) {
        (Some(_), None, Some(body)) => body,
        (Some(p), Some(g), _) => Spider::Rigid(
            OrbWeb::rigid_spider(g, p.phi_minus, spider_mass, None)
                .map_err(|e| c.error("network.spider", e.to_string()))?,
        ),
        _ => Spider::PointMass {
            node: spider_node,
            mass: spider_mass,
        },
    };
    let model = BeadModel::new(
        &web,
        Some(spider),
        Discretization::Segments(segments),
        Vector3::new(gravity[0], gravity[1], gravity[2]),
    )
    .map_err(|e| c.error("network.web", e.to_string()))?;
    dynamics::check_dynamics(&model).map_err(|m| c.error("network.web", m))?;
    let loaded = equilibrium(&model, &model.reference(), &StaticsOptions::default())
        .map_err(|e| c.error("network.gravity", format!("statics: {e}")))?;
    let default_initial = match web_kind {
        NetworkWeb::ThreeStrings | NetworkWeb::Strands => [
            paper::FIGURE_5A_INITIAL[0],
            paper::FIGURE_5A_INITIAL[2],
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        // Figure 2's start: 1 mm from the vertical (the shake's x is the network's z).
        NetworkWeb::Strand => [0.0, 0.0, paper::FIGURE_2_X0, 0.0, 0.0, 0.0],
        _ => [0.0, 0.0, 1e-3, 0.0, 0.0, 0.0],
    };
    let ic = c.list(
        "network.initial",
        w.initial,
        &default_initial,
        "dx, dy, dz, vx, vy, vz: the spider's displacement from the equilibrium, m, and velocity, m/s",
    )?;
    let mut start = State::at_rest(&model, loaded.config.clone());
    dynamics::displace_spider(
        &model,
        &mut start,
        Vector3::new(ic[0], ic[1], ic[2]),
        Vector3::new(ic[3], ic[4], ic[5]),
    );
    let impulse = match c
        .overrides
        .get_list("network.impulse")
        .or(w.impulse.clone())
    {
        None => None,
        Some(_) => {
            let v = c.list(
                "network.impulse",
                w.impulse.clone(),
                &[0.0; 4],
                "node, Jx, Jy, Jz: a node's index and the impulse, N·s",
            )?;
            let node = v[0];
            if !(node.fract() == 0.0
                && node >= 0.0
                && (node as usize) < web.nodes.len()
                && !web.nodes[node as usize].fixed)
            {
                return Err(c.error(
                    "network.impulse",
                    format!("node {node} is not allowed; expected {node_range}"),
                ));
            }
            let j = [v[1], v[2], v[3]];
            dynamics::apply_impulse(&model, &mut start, node as usize, Vector3::from(j))
                .map_err(|m| c.error("network.impulse", m))?;
            Some((node as usize, j))
        }
    };
    let mut legs = legs;
    if let Some(p) = legs.as_mut() {
        // A quarter of the slowest mode's period (the spider's swing on its legs), unless
        // given.
        let first = crate::model::network::modes(
            &model,
            &loaded.config,
            &crate::model::network::ModeOptions {
                count: 1,
                ..Default::default()
            },
        )
        .map_err(|e| c.error("network.spider", format!("modes for the switch dwell: {e}")))?;
        // On a radial web's massless strands the body's normal velocity is its swing alone
        // (no thread modes): the spider switches at every turning point, as the paper's.
        let default = if web_kind.radial(strands).is_some() {
            0.0
        } else {
            0.25 / first.modes[0].frequency
        };
        p.dwell = c.number("network.dwell_s", w.dwell_s, default, "[0, ∞) s", |v| {
            v >= 0.0
        })?;
        // The first swing's posture, as the strategy has it.
        let posture = p.posture(Postures::first_direction(&model, &start));
        dynamics::set_posture(&model, &mut start, posture);
    }
    let loads = read_forces(&c, w.force.as_deref().unwrap_or(&[]), &web, file)?;
    let modes = count(&c, "network.modes", w.modes, 0, 0, 1000)?;
    let fastest = dynamics::fastest_rate(&model, &start.config);
    // 0.4 s: a little over two of the spider's out-of-plane periods on the default orb web
    // (5.5 Hz), so its frequency is measured between two maxima; 0.5 s for the three strings
    // (about four of its in-plane periods, as Figure 5a).
    let default_t_end = match web_kind {
        // Figure 2's 0.5 s (four shake periods) and Figure 5's for the N-gon.
        NetworkWeb::ThreeStrings | NetworkWeb::Strand | NetworkWeb::Strands => 0.5,
        _ => 0.4,
    };
    let run = run_settings(&c, raw.run.clone(), default_t_end)?;
    let default_name = match web_kind {
        NetworkWeb::Orb => format!(
            "orb{}x{}-s{segments}",
            c.overrides
                .get_number("network.radials")
                .map_or(w.radials.unwrap_or(8), |v| v as i64),
            c.overrides
                .get_number("network.rings")
                .map_or(w.rings.unwrap_or(4), |v| v as i64)
        ),
        NetworkWeb::Files => "files".to_string(),
        NetworkWeb::ThreeStrings => "three-strings".to_string(),
        NetworkWeb::Strand => "strand".to_string(),
        NetworkWeb::Strands => format!("strands-{strands}"),
    };
    Ok(NetworkScene {
        name: scene_name(&raw, file, &default_name),
        run,
        web_kind,
        web,
        model,
        segments,
        spider_node,
        equilibrium: loaded,
        start,
        initial: [ic[0], ic[1], ic[2], ic[3], ic[4], ic[5]],
        impulse,
        modes,
        postures: legs,
        fastest,
        loads,
    })
}
