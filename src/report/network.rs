//! The whole web's section of the report (issue 19, "What the report must answer"):
//! (a) the paper's reduced frequencies — eq. (16) in the plane, eq. (24)'s shake, web3d's
//! out of the plane — against the full web's modes once the spiral, the frame and the
//! thread mass are in; (b) §3.1's pumping on a full orb web and where its energy goes;
//! (c) a prey's impulse at a spiral node reaching the spider, against the threads' wave
//! speeds, with the spider at the hub, off it, and on legs. The physics (energy split, wave
//! speeds, arrival) is `model::network::signals`; the runs, CSVs, figures and prose are here
//! (prose in `network/prose.rs`).

mod prose;

use super::plot::{self, Panel, Series, Style};
use crate::model::network::dynamics::{self, State};
use crate::model::network::orb::MA_LINEAR_DENSITY;
use crate::model::network::signals::{
    EnergySplit, arrival_time, energy_split, sample_energy_split, wave_speeds,
};
use crate::model::network::{
    BeadModel, Discretization, GeneratedWeb, Hub, KindSpec, ModeOptions, OrbWeb, Spider,
    StaticsOptions, ThreadKind, Web, equilibrium, modes, radial,
};
use crate::model::paper;
use crate::model::shake::ShakeParams;
use crate::model::vibrate::StrandWeb;
use crate::model::web3d::Web3dParams;
use crate::motion::Motion;
use crate::scene::{Overrides, load_network_from};
use nalgebra::Vector3;
use std::io;
use std::path::Path;

/// How large the section's runs are: the full report's and CI's quick one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetworkSizes {
    /// (radials, rings) of the orb webs of (a).
    pub orb: (usize, usize),
    /// Segments per massive thread in (a)'s orb webs.
    pub orb_segments: usize,
    /// Segments per thread of (a)'s radial webs with silk mass.
    pub radial_segments: usize,
    /// Length of (b)'s pumped run, s.
    pub pump_seconds: f64,
    /// Segments per thread of (c)'s web.
    pub impulse_segments: usize,
}

impl NetworkSizes {
    /// The full report's.
    pub fn full() -> Self {
        Self {
            orb: (16, 19),
            orb_segments: 4,
            radial_segments: 16,
            pump_seconds: 0.6,
            impulse_segments: 8,
        }
    }
    /// CI's quick report's.
    pub fn quick() -> Self {
        Self {
            orb: (8, 4),
            orb_segments: 2,
            radial_segments: 8,
            pump_seconds: 0.3,
            impulse_segments: 4,
        }
    }
}

/// The paper's reduced frequencies, Hz, computed by the other models.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reduced {
    /// Eq. (16): the three strings' in-plane frequency (`StrandWeb::regular_frequency`).
    pub eq16: f64,
    /// Eq. (24): the shake's transverse frequency (`ShakeParams::paper_frequency`).
    pub eq24: f64,
    /// web3d's out-of-plane frequency of the paper's web, the spider a point mass (h = 0).
    pub web3d_out: f64,
}

/// The reduced predictions for the paper's parameters.
pub fn reduced() -> Reduced {
    let mut w3 = Web3dParams::paper();
    w3.leg_length = 0.0;
    Reduced {
        eq16: StrandWeb::regular_frequency(
            paper::THREE_STRINGS,
            paper::VIBRATE_MASS,
            paper::VIBRATE_STIFFNESS,
            paper::VIBRATE_NATURAL_LENGTH,
            paper::PRESTRETCH,
        ),
        eq24: ShakeParams::paper().paper_frequency(),
        web3d_out: w3.out_of_plane_frequency(0.0),
    }
}

/// (a): one web's lowest out-of-plane and in-plane modes.
#[derive(Debug, Clone, PartialEq)]
pub struct WebModes {
    /// What the web is.
    pub web: String,
    /// Which reduced prediction it is measured against (`eq16+web3d` or `eq24`).
    pub against: &'static str,
    /// Segments per massive thread.
    pub segments: usize,
    /// The threads' whole mass, kg.
    pub thread_mass: f64,
    /// Lowest mode with in-plane share < ½, Hz.
    pub out_of_plane: f64,
    /// Lowest mode with in-plane share ≥ ½, Hz (NaN if none in the modes computed).
    pub in_plane: f64,
}

/// The paper's silk for every kind: EA = 2 GPa · π (3 µm)² and 1300 kg/m³ (§3.1), the
/// default orb web's tensions.
fn paper_silk(spec: &KindSpec) -> KindSpec {
    let ea = paper::SILK_YOUNGS_MODULUS * std::f64::consts::PI * paper::STRAND_RADIUS.powi(2);
    KindSpec {
        ea,
        linear_density: MA_LINEAR_DENSITY,
        tension: spec.tension,
        silk: spec.silk.clone(),
    }
}

fn lowest_modes(
    web: &Web,
    spider: Spider,
    segments: usize,
    gravity: Vector3<f64>,
) -> Result<(f64, f64), String> {
    let model = BeadModel::new(
        web,
        Some(spider),
        Discretization::Segments(segments),
        gravity,
    )
    .map_err(|e| e.to_string())?;
    let loaded = equilibrium(&model, &model.reference(), &StaticsOptions::default())
        .map_err(|e| e.to_string())?;
    // Massless threads leave only the spider's three coordinates with inertia: three modes.
    // With massive threads 20: the block Krylov's basis grows with the count asked (12k +
    // 120 vectors), and on the 16 × 19 orb web 4 or 8 modes do not converge within theirs
    // while 20 do (docs/network.md, "Scale").
    let massive = web.threads.iter().any(|t| t.mass > 0.0);
    let count = model.dofs.count.min(if massive { 20 } else { 3 });
    let found = modes(
        &model,
        &loaded.config,
        &ModeOptions {
            count,
            ..ModeOptions::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let first = |in_plane: bool| {
        found
            .modes
            .iter()
            .find(|m| (m.in_plane_share >= 0.5) == in_plane)
            .map_or(f64::NAN, |m| m.frequency)
    };
    Ok((first(false), first(true)))
}

/// (a): the paper's radial webs without and with the paper's silk's mass, and orb webs of
/// the paper's silk and of realistic silk, without and with thread mass.
pub fn mode_table(sizes: &NetworkSizes) -> Result<Vec<WebModes>, String> {
    let mut rows = Vec::new();
    let silk_mass = |web: &mut Web| {
        for t in &mut web.threads {
            t.mass = MA_LINEAR_DENSITY * t.natural_length;
        }
    };
    let total = |web: &Web| web.threads.iter().map(|t| t.mass).sum::<f64>();
    let three = radial::strands(&StrandWeb::paper(), None).map_err(|e| e.to_string())?;
    let strand = radial::strand(&ShakeParams::paper(), None).map_err(|e| e.to_string())?;
    for (name, against, r) in [
        ("eq. (35)'s three strings", "eq16+web3d", &three),
        ("§2.2's strand", "eq24", &strand),
    ] {
        for massive in [false, true] {
            let mut web = r.generated.web.clone();
            let segments = if massive {
                silk_mass(&mut web);
                sizes.radial_segments
            } else {
                1
            };
            let (out, inp) = lowest_modes(&web, r.spider.clone(), segments, Vector3::zeros())?;
            rows.push(WebModes {
                web: format!(
                    "{name}, {}",
                    if massive {
                        "the paper's silk's mass (r = 3 µm, 1300 kg/m³)"
                    } else {
                        "massless"
                    }
                ),
                against,
                segments,
                thread_mass: total(&web),
                out_of_plane: out,
                in_plane: inp,
            });
        }
    }
    let (radials, rings) = sizes.orb;
    let realistic = OrbWeb {
        radials,
        rings,
        ..OrbWeb::default()
    };
    let paperish = OrbWeb {
        spiral: paper_silk(&realistic.spiral),
        ..realistic.clone()
    };
    for (name, orb) in [
        ("orb web, the paper's silk in every thread", &paperish),
        ("orb web, realistic silk (flagelliform spiral)", &realistic),
    ] {
        let generated = orb.generate().map_err(|e| e.to_string())?;
        let spider = Spider::PointMass {
            node: generated.hub[0],
            mass: paper::SPIDER_MASS,
        };
        for massive in [false, true] {
            let mut web = generated.web.clone();
            if !massive {
                for t in &mut web.threads {
                    t.mass = 0.0;
                }
            }
            let segments = if massive { sizes.orb_segments } else { 1 };
            let (out, inp) = lowest_modes(
                &web,
                spider.clone(),
                segments,
                Vector3::new(0.0, -paper::GRAVITY, 0.0),
            )?;
            rows.push(WebModes {
                web: format!(
                    "{name} {radials} × {rings}, {}",
                    if massive {
                        "thread mass"
                    } else {
                        "massless threads"
                    }
                ),
                against: "eq16+web3d",
                segments,
                thread_mass: total(&web),
                out_of_plane: out,
                in_plane: inp,
            });
        }
    }
    Ok(rows)
}

/// (b): the pumped run's energy above the loaded equilibrium, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct PumpEnergy {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// The split above the equilibrium at each sample, J.
    pub split: Vec<EnergySplit>,
    /// The body's normal position at each sample, m.
    pub z: Vec<f64>,
    /// Posture switches.
    pub switches: usize,
    /// The web's threads' whole mass, kg.
    pub thread_mass: f64,
    /// Time of the first posture switch, s (infinite if none).
    pub first_switch: f64,
}

/// The small orb web (6 radials, 2 rings, 1 segment a thread, gravity in its plane) with the
/// spider on legs (h = 10 mm, φ₋ = 0, φ₊ = 30°) pumping from 1 mm out of the plane — the
/// run of `the_spider_pumps_and_damps_the_full_web` (tests/network_dynamics.rs).
pub fn pump_energy(seconds: f64) -> Result<PumpEnergy, String> {
    let text = format!(
        "motion = \"network\"\n[network]\nradials = 6\nrings = 2\nsegments = 1\nspider = \"legs\"\nstrategy = \"pump\"\ninitial = [0.0, 0.0, 1e-3, 0.0, 0.0, 0.0]\n[run]\nt_end = {seconds}\nsample_dt = 1e-3\n"
    );
    let scene = load_network_from(
        Some(Path::new("report-pump.toml")),
        Some(&text),
        &Overrides::default(),
    )
    .map_err(|e| e.to_string())?;
    let base = {
        let rest = State::at_rest(&scene.model, scene.equilibrium.config.clone());
        let velocities = scene.model.bead_velocities(&rest.config, &rest.velocity);
        energy_split(&scene.model, &rest.config, &velocities, Vector3::zeros())
    };
    let run = scene.solve_ode(&scene.ode_settings());
    let samples = &run.trajectory.samples;
    Ok(PumpEnergy {
        t: samples.iter().map(|s| s.t).collect(),
        split: samples
            .iter()
            .map(|s| sample_energy_split(&scene.model, s).above(&base))
            .collect(),
        z: samples.iter().map(|s| s.position[2]).collect(),
        switches: run.switches().len(),
        thread_mass: scene.web.threads.iter().map(|t| t.mass).sum(),
        first_switch: run.switches().first().map_or(f64::INFINITY, |s| s.t),
    })
}

/// (c): one impulse run's arrival at the spider.
#[derive(Debug, Clone, PartialEq)]
pub struct Arrival {
    /// Where the spider is.
    pub spider: &'static str,
    /// The impulse's direction: `transverse` (out of the plane) or `axial` (along the radial).
    pub direction: &'static str,
    /// The path's length along the radials from the struck node to the spider's node, m.
    pub path: f64,
    /// The path's time at the radials' transverse speeds √(T/μ), s.
    pub transverse_time: f64,
    /// The path's time at their axial speed √(EA/μ₀), s.
    pub axial_time: f64,
    /// Arrival at the spider (its displacement first at 1 % of its largest in the window), s.
    pub arrival_1: f64,
    /// The same at 10 %, s.
    pub arrival_10: f64,
    /// The spider's largest displacement in the window, m.
    pub peak: f64,
    /// The spider's displacement by sample, m (for the figure).
    pub displacement: Vec<f64>,
    /// Sample times, s.
    pub t: Vec<f64>,
}

/// Length of the impulse window, s: a few transverse crossings of the web's radius
/// (0.15 m / 370 m/s ≈ 0.4 ms).
pub const IMPULSE_WINDOW: f64 = 2e-3;

/// The impulse, N·s: small enough that the web answers linearly (the struck node's lumped
/// mass is ~10⁻⁸ kg: 10⁻¹¹ N·s starts it at ~1 mm/s).
pub const IMPULSE: f64 = 1e-11;

/// Time of the path through `nodes` (consecutive nodes joined by radial threads) at each
/// thread's speed, s, and its length, m.
fn path_time(
    model: &BeadModel,
    web: &Web,
    config: &crate::model::network::Configuration,
    nodes: &[usize],
) -> (f64, f64, f64) {
    let (mut length, mut transverse, mut axial) = (0.0, 0.0, 0.0);
    for pair in nodes.windows(2) {
        let Some(t) = web.threads.iter().position(|t| {
            t.kind == ThreadKind::Radial
                && (t.ends == [pair[0], pair[1]] || t.ends == [pair[1], pair[0]])
        }) else {
            continue;
        };
        let l: f64 = model.thread_segments[t]
            .clone()
            .map(|s| model.segment_vector(config, s).1)
            .sum();
        if let Some(c) = wave_speeds(model, web, config, t) {
            length += l;
            transverse += l / c.transverse;
            axial += l / c.axial;
        }
    }
    (length, transverse, axial)
}

/// (c): an impulse at the outer ring's node on radial 0 of an 8 × 4 orb web (gravity in the
/// plane), transverse and axial, with the spider a point mass at the hub, a point mass on
/// the inner ring a quarter turn away, and on legs gripping a hub ring.
pub fn arrivals(sizes: &NetworkSizes) -> Result<Vec<Arrival>, String> {
    let mut out = Vec::new();
    let legs_h = 0.01;
    for (spider, legs) in [
        ("point mass at the hub", false),
        ("point mass off the hub", false),
        ("on legs at the hub", true),
    ] {
        let orb = OrbWeb {
            radials: 8,
            rings: 4,
            hub: if legs {
                Hub::Ring { radius: legs_h }
            } else {
                Hub::Centre
            },
            ..OrbWeb::default()
        };
        let generated: GeneratedWeb = orb.generate().map_err(|e| e.to_string())?;
        let outer = generated.rings[orb.rings - 1][0];
        let off = generated.rings[0][2];
        let spider_line = match (legs, spider) {
            (true, _) => "spider = \"legs\"\nstrategy = \"none\"\nleg_length = 0.01\n".to_string(),
            (false, "point mass off the hub") => format!("spider_node = {off}\n"),
            _ => String::new(),
        };
        // Path along radial 0 from the struck node in to the spider's node.
        let mut path: Vec<usize> = (0..orb.rings)
            .rev()
            .map(|r| generated.rings[r][0])
            .collect();
        path.push(generated.hub[0]);
        if spider == "point mass off the hub" {
            path.push(off);
        }
        let direction_of = |dir: &str| -> [f64; 3] {
            match dir {
                "transverse" => [0.0, 0.0, IMPULSE],
                _ => {
                    let p = generated.web.nodes[outer].position;
                    let u = Vector3::new(p.x, p.y, 0.0).normalize() * IMPULSE;
                    [u.x, u.y, u.z]
                }
            }
        };
        for direction in ["transverse", "axial"] {
            let j = direction_of(direction);
            let text = format!(
                "motion = \"network\"\n[network]\nradials = 8\nrings = 4\nsegments = {}\n{spider_line}initial = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\nimpulse = [{outer}.0, {:e}, {:e}, {:e}]\n[run]\nt_end = {IMPULSE_WINDOW}\nsample_dt = 5e-6\n",
                sizes.impulse_segments, j[0], j[1], j[2]
            );
            let scene = load_network_from(
                Some(Path::new("report-impulse.toml")),
                Some(&text),
                &Overrides::default(),
            )
            .map_err(|e| e.to_string())?;
            let run = dynamics::solve(
                &scene.model,
                &scene.start,
                IMPULSE_WINDOW,
                5e-6,
                scene.reference_dt(),
            );
            let samples = &run.trajectory.samples;
            let x0 = Vector3::from(samples[0].position);
            let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
            let displacement: Vec<f64> = samples
                .iter()
                .map(|s| (Vector3::from(s.position) - x0).norm())
                .collect();
            let (length, transverse_time, axial_time) =
                path_time(&scene.model, &scene.web, &scene.equilibrium.config, &path);
            out.push(Arrival {
                spider,
                direction,
                path: length,
                transverse_time,
                axial_time,
                arrival_1: arrival_time(&t, &displacement, 0.01).unwrap_or(f64::NAN),
                arrival_10: arrival_time(&t, &displacement, 0.1).unwrap_or(f64::NAN),
                peak: displacement.iter().copied().fold(0.0, f64::max),
                displacement,
                t,
            });
        }
    }
    Ok(out)
}

fn modes_csv(rows: &[WebModes], r: &Reduced) -> String {
    let mut s = String::from(
        "web,segments,thread_mass_kg,out_of_plane_hz,in_plane_hz,against,eq16_hz,eq24_hz,web3d_out_hz\n",
    );
    for w in rows {
        s.push_str(&format!(
            "\"{}\",{},{:e},{},{},{},{},{},{}\n",
            w.web,
            w.segments,
            w.thread_mass,
            w.out_of_plane,
            w.in_plane,
            w.against,
            r.eq16,
            r.eq24,
            r.web3d_out
        ));
    }
    s
}

fn energy_csv(p: &PumpEnergy) -> String {
    let mut s = String::from("t,z,spider_kinetic_j,thread_kinetic_j,elastic_j,gravity_j,total_j\n");
    for ((t, z), e) in p.t.iter().zip(&p.z).zip(&p.split) {
        s.push_str(&format!(
            "{t},{z:e},{:e},{:e},{:e},{:e},{:e}\n",
            e.spider_kinetic,
            e.thread_kinetic,
            e.elastic,
            e.gravity,
            e.total()
        ));
    }
    s
}

fn arrivals_csv(rows: &[Arrival]) -> String {
    let mut s = String::from(
        "spider,direction,path_m,transverse_time_s,axial_time_s,arrival_1pc_s,arrival_10pc_s,peak_m\n",
    );
    for a in rows {
        s.push_str(&format!(
            "{},{},{},{:e},{:e},{:e},{:e},{:e}\n",
            a.spider,
            a.direction,
            a.path,
            a.transverse_time,
            a.axial_time,
            a.arrival_1,
            a.arrival_10,
            a.peak
        ));
    }
    s
}

fn energy_figure(path: &Path, p: &PumpEnergy) -> Result<(), String> {
    let ms: Vec<f64> = p.t.clone();
    let pick = |f: fn(&EnergySplit) -> f64| -> Vec<f64> { p.split.iter().map(f).collect() };
    let energies = Panel {
        title: "pumping on the small orb web: energy above the equilibrium".into(),
        x_label: "t (s)".into(),
        y_label: "energy (J)".into(),
        series: vec![
            Series::new(
                "spider kinetic",
                &ms,
                &pick(|e| e.spider_kinetic),
                plot::PALETTE[0],
                Style::Line,
            ),
            Series::new(
                "threads kinetic",
                &ms,
                &pick(|e| e.thread_kinetic),
                plot::PALETTE[1],
                Style::Line,
            ),
            Series::new(
                "threads elastic",
                &ms,
                &pick(|e| e.elastic),
                plot::PALETTE[2],
                Style::Line,
            ),
            Series::new(
                "total",
                &ms,
                &pick(EnergySplit::total),
                plot::REFERENCE,
                Style::Thin,
            ),
        ],
        ..Panel::default()
    };
    let swing = Panel {
        title: "the body's normal position".into(),
        x_label: "t (s)".into(),
        y_label: "z (m)".into(),
        series: vec![Series::new("z", &ms, &p.z, plot::ODE, Style::Line)],
        ..Panel::default()
    };
    plot::render(path, &[energies, swing], 2, (640, 480))
}

fn arrivals_figure(path: &Path, rows: &[Arrival]) -> Result<(), String> {
    let panels: Vec<Panel> = ["transverse", "axial"]
        .iter()
        .map(|dir| {
            let mut series = Vec::new();
            for (i, a) in rows.iter().filter(|a| a.direction == *dir).enumerate() {
                let ms: Vec<f64> = a.t.iter().map(|t| t * 1e3).collect();
                let y: Vec<f64> = a
                    .displacement
                    .iter()
                    .map(|d| d / a.peak.max(f64::MIN_POSITIVE))
                    .collect();
                series.push(Series::new(
                    a.spider,
                    &ms,
                    &y,
                    plot::PALETTE[i],
                    Style::Line,
                ));
                let predicted = if *dir == "transverse" {
                    a.transverse_time
                } else {
                    a.axial_time
                } * 1e3;
                series.push(Series::new(
                    &format!("{}: path / wave speed", a.spider),
                    &[predicted, predicted],
                    &[0.0, 1.0],
                    plot::PALETTE[i],
                    Style::Thin,
                ));
            }
            Panel {
                title: format!("{dir} impulse at the outer spiral node: the spider's displacement"),
                x_label: "t (ms)".into(),
                y_label: "displacement / its largest".into(),
                series,
                ..Panel::default()
            }
        })
        .collect();
    plot::render(path, &panels, 2, (640, 480))
}

/// Run the section into `out_dir`: `network-modes.csv`, `network-pump-energy.csv`,
/// `network-arrivals.csv` and the figures `network-pump-energy.png`,
/// `network-arrivals.png`. Returns the markdown, links relative to the parent of `out_dir`.
pub fn run(out_dir: &Path, quick: bool) -> Result<String, io::Error> {
    let sizes = if quick {
        NetworkSizes::quick()
    } else {
        NetworkSizes::full()
    };
    std::fs::create_dir_all(out_dir)?;
    let reduced = reduced();
    let table = mode_table(&sizes).map_err(io::Error::other)?;
    std::fs::write(
        out_dir.join("network-modes.csv"),
        modes_csv(&table, &reduced),
    )?;
    let pump = pump_energy(sizes.pump_seconds).map_err(io::Error::other)?;
    std::fs::write(out_dir.join("network-pump-energy.csv"), energy_csv(&pump))?;
    energy_figure(&out_dir.join("network-pump-energy.png"), &pump).map_err(io::Error::other)?;
    let arrivals = arrivals(&sizes).map_err(io::Error::other)?;
    std::fs::write(
        out_dir.join("network-arrivals.csv"),
        arrivals_csv(&arrivals),
    )?;
    arrivals_figure(&out_dir.join("network-arrivals.png"), &arrivals).map_err(io::Error::other)?;
    let prefix = out_dir
        .file_name()
        .map(|name| format!("{}/", name.to_string_lossy()))
        .unwrap_or_default();
    Ok(prose::markdown(
        &sizes, &reduced, &table, &pump, &arrivals, &prefix,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quick section writes its CSVs and figures, and its numbers are physics: the
    /// massless radial webs' modes are the reduced models' (10⁻⁹), thread mass lowers a
    /// frequency, pumping adds energy, the spider's arrival is no earlier than the axial
    /// wave's path time allows (a lumped chain's precursor at 1 % aside: ≥ half of it).
    #[test]
    fn the_quick_section_answers_with_physics() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("network");
        let md = run(&out, true).unwrap();
        for f in [
            "network-modes.csv",
            "network-pump-energy.csv",
            "network-arrivals.csv",
        ] {
            assert!(out.join(f).exists(), "{f}");
        }
        for png in ["network-pump-energy.png", "network-arrivals.png"] {
            let bytes = std::fs::read(out.join(png)).unwrap();
            assert_eq!(&bytes[1..4], b"PNG");
        }
        assert!(md.contains("(network/network-arrivals.png)"));
        let r = reduced();
        let table = mode_table(&NetworkSizes::quick()).unwrap();
        let three = &table[0];
        assert!((three.in_plane / r.eq16 - 1.0).abs() < 1e-9, "{three:?}");
        assert!(
            (three.out_of_plane / r.web3d_out - 1.0).abs() < 1e-9,
            "{three:?}"
        );
        // The strand's transverse mode is exact eq. 24 for h = 0 (docs/network.md).
        let strand = &table[2];
        assert!(
            (strand.out_of_plane / r.eq24 - 1.0).abs() < 1e-9,
            "{strand:?}"
        );
        for pair in table.chunks(2) {
            assert!(pair[1].out_of_plane < pair[0].out_of_plane, "{pair:?}");
        }
        let pump = pump_energy(0.3).unwrap();
        let (first, last) = (pump.split[0].total(), pump.split.last().unwrap().total());
        assert!(last > 10.0 * first, "{first} → {last}");
        for a in arrivals(&NetworkSizes::quick()).unwrap() {
            assert!(a.arrival_10 >= 0.5 * a.axial_time, "{a:?}");
        }
    }

    /// Regenerates the committed full section's data: `cargo test --release --lib
    /// report::network -- --ignored --nocapture` writes docs/report/network/ (CSVs and
    /// PNGs only: the report replaces that folder whole) and prints the section.
    #[test]
    #[ignore]
    fn regenerate_the_full_section_in_docs_report_network() {
        let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/report/network");
        let started = std::time::Instant::now();
        let md = run(&out, false).unwrap();
        println!("{md}");
        eprintln!("full section in {:.1} s", started.elapsed().as_secs_f64());
    }
}
