//! What acts on the whole web during a run (issue 19): the silk of each thread kind from the
//! scene (stress–strain curve, breaking strain, Kelvin–Voigt damping, air drag), the engine
//! running every silk, threads breaking during a run, and force histories at nodes. Expected
//! values from physics (a quadrature of the energy integral, the linear oscillator's step
//! response, the modal decay rate of drag) or from the other solver at an equal step; the
//! measured figures are printed with `--nocapture` and quoted in docs/validation.md.

use nalgebra::Vector3;
use std::path::Path;
use webdyn::engine::{EngineSettings, network as engine};
use webdyn::model::network::dynamics::{self, State};
use webdyn::model::network::{
    BeadModel, Discretization, ForceHistory, ModeOptions, Node, OrbWeb, Silk, SilkLaw, Spider,
    Thread, ThreadKind, Web, modes,
};
use webdyn::outcome::Outcome;
use webdyn::scene::{NetworkScene, Overrides, load_network_from};
use webdyn::trajectory::{NetworkSample, RunEnd};

fn scene(text: &str) -> NetworkScene {
    load_network_from(
        Some(Path::new("actions.toml")),
        Some(text),
        &Overrides::default(),
    )
    .expect("the scene loads")
}

fn completed(out: &Outcome<NetworkSample>) {
    assert!(
        matches!(out.trajectory.end, RunEnd::Completed),
        "{:?}",
        out.trajectory.end
    );
}

fn reference(
    s: &NetworkScene,
    start: &State,
    dt: f64,
    loads: &[ForceHistory],
) -> Outcome<NetworkSample> {
    let out = dynamics::solve_acted(
        &s.model,
        start,
        s.run.t_end,
        s.run.sample_dt,
        dt,
        None,
        loads,
    );
    completed(&out);
    out
}

fn engine_run(
    s: &NetworkScene,
    start: &State,
    dt: f64,
    loads: &[ForceHistory],
) -> Outcome<NetworkSample> {
    let out = engine::run_acted(
        &s.model,
        start,
        None,
        loads,
        s.run.t_end,
        s.run.sample_dt,
        &EngineSettings::new(dt),
        None,
    );
    completed(&out);
    out
}

/// Largest distance between the two runs' beads over every common sample, m.
fn bead_error(a: &Outcome<NetworkSample>, b: &Outcome<NetworkSample>) -> f64 {
    a.trajectory
        .samples
        .iter()
        .zip(&b.trajectory.samples)
        .flat_map(|(x, y)| {
            x.beads
                .iter()
                .zip(y.beads.iter())
                .map(|(p, q)| (Vector3::from(*p) - Vector3::from(*q)).norm())
        })
        .fold(0.0, f64::max)
}

const SMALL_ORB: &str = "motion = \"network\"\n[network]\nradials = 6\nrings = 2\nsegments = 2\ninitial = [0.0, 0.0, 1e-3, 0.0, 0.0, 0.0]\n";

/// The silk tables reach the model: the spiral's stress–strain curve is the law its
/// segments carry, and the prestress rule inverted it (the generated web's spiral pulls with
/// the generated tension under the curve); the radials' breaking strain, damping and drag
/// are the model's. Before, the `[network]` table had no `silk` (refused as unknown).
#[test]
fn silk_per_kind_comes_from_the_scene() {
    let text = format!(
        "{SMALL_ORB}[network.silk.spiral]\nstrain = [0.0, 0.5, 2.0]\nstress_pa = [0.0, 1.5e6, 9e6]\narea_m2 = 7.07e-12\n[network.silk.radial]\nbreaking_strain = 0.3\ndamping_n_s = 1e-9\ndrag_n_s_m2 = 6e-5\n[run]\nt_end = 0.001\n"
    );
    let s = scene(&text);
    let spiral = s.web.silk(&ThreadKind::Spiral);
    let SilkLaw::Curve(curve) = &spiral.law else {
        panic!("the spiral's law is {:?}", spiral.law)
    };
    assert_eq!(curve.strain, vec![0.0, 0.5, 2.0]);
    assert_eq!(curve.area, 7.07e-12);
    let radial = s.web.silk(&ThreadKind::Radial);
    assert_eq!(
        radial,
        Silk {
            law: SilkLaw::Linear,
            breaking_strain: Some(0.3),
            damping: 1e-9,
            drag: 6e-5,
        }
    );
    // The prestress rule used the curve: every spiral segment of the unloaded generated web
    // pulls with the generated spiral tension (within rounding of ℓ₀ = ℓ/(1 + ε(T))).
    let unloaded = s.model.reference();
    let tensions = s.model.tensions(&unloaded);
    let want = OrbWeb::default().spiral.tension;
    let mut spirals = 0;
    for (i, seg) in s.model.segments.iter().enumerate() {
        if s.web.threads[seg.thread].kind == ThreadKind::Spiral {
            spirals += 1;
            assert!(
                (tensions[i] - want).abs() < 1e-9 * want,
                "{} vs {want}",
                tensions[i]
            );
        }
    }
    assert!(spirals > 0);
    // The engine runs the curve (before: "unavailable", the reference alone): at an equal
    // step it agrees with the reference to round-off, as with eq. (2)'s law.
    assert!(engine::unavailable(&s.model).is_none());
    let short = scene(&text.replace("t_end = 0.001", "t_end = 0.005"));
    let dt = short.reference_dt();
    let error = bead_error(
        &engine_run(&short, &short.start, dt, &[]),
        &reference(&short, &short.start, dt, &[]),
    );
    println!(
        "stress–strain spiral, damped radials: engine − reference at an equal step {error:.3e} m"
    );
    assert!(error < 1e-11, "{error:e}");
}

/// Every refusal names the key and the allowed values (exit 2: a `SceneError`).
#[test]
fn bad_silks_and_forces_are_refused_with_the_key() {
    for (table, key, says) in [
        (
            "[network.silk.spiral]\nstrain = [0.0, 0.5]\nstress_pa = [0.0, -1.0]\narea_m2 = 1e-12\n",
            "network.silk.spiral.stress_pa",
            "increase",
        ),
        (
            "[network.silk.spiral]\nstrain = [0.0, 0.5]\n",
            "network.silk.spiral.strain",
            "all three",
        ),
        (
            "[network.silk.glue]\ndamping_n_s = 1.0\n",
            "network.silk.glue",
            "no thread of kind",
        ),
        (
            "[network.silk.radial]\ndamping_n_s = -1.0\n",
            "network.silk.radial.damping_n_s",
            "[0, ∞) N·s",
        ),
        (
            "[network.silk.frame]\nbreaking_strain = 0.0\n",
            "network.silk.frame.breaking_strain",
            "(0, ∞)",
        ),
        (
            "[network.silk.mooring]\ndrag_n_s_m2 = -1.0\n",
            "network.silk.mooring.drag_n_s_m2",
            "N·s/m²",
        ),
        (
            "[[network.force]]\nnode = 0\nt = [0.0, 1.0]\nf = [[0.0, 0.0, 1.0], [0.0, 0.0]]\n",
            "network.force[0].f",
            "expected 3",
        ),
        (
            "[[network.force]]\nnode = 0\nt = [0.0, 0.0]\nf = [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]\n",
            "network.force[0]",
            "increase strictly",
        ),
        (
            "[[network.force]]\nnode = 100000\nt = [0.0]\nf = [[0.0, 0.0, 1.0]]\n",
            "network.force[0].node",
            "free node",
        ),
        (
            "[[network.force]]\nnode = 0\n",
            "network.force[0]",
            "either t",
        ),
        (
            "[[network.force]]\nnode = 0\nfile = \"/nonexistent/prey.csv\"\n",
            "network.force[0].file",
            "prey.csv",
        ),
    ] {
        let err = load_network_from(
            Some(Path::new("bad.toml")),
            Some(&format!("{SMALL_ORB}{table}")),
            &Overrides::default(),
        )
        .expect_err(table);
        assert_eq!(err.key, key, "{table}: {err}");
        assert!(err.to_string().contains(says), "{table}: {err}");
        assert!(err.to_string().contains("bad.toml"), "{err}");
    }
    // An anchor cannot be pushed.
    let s = scene(SMALL_ORB);
    let anchor = s.web.nodes.iter().position(|n| n.fixed).expect("anchor");
    let err = load_network_from(
        Some(Path::new("bad.toml")),
        Some(&format!(
            "{SMALL_ORB}[[network.force]]\nnode = {anchor}\nt = [0.0]\nf = [[0.0, 0.0, 1.0]]\n"
        )),
        &Overrides::default(),
    )
    .expect_err("an anchor");
    assert_eq!(err.key, "network.force[0].node");
}

/// The small orb web with drag and Kelvin–Voigt damping on the radials, frame and moorings,
/// started in its lowest mode's shape (1 mm at the spider). Not on the spiral: its beads'
/// transverse stiffness T/ℓ (5 µN over 2 cm) is below the drag's c_d ℓ ω at the mode's ω,
/// so there the drag is no small perturbation of the mode (with it the decay rate measured
/// 3 % off the first-order σ).
fn damped_orb(t_end: f64, drag: f64, damping: f64, amplitude: f64) -> (NetworkScene, State) {
    let mut tables = String::new();
    for kind in ["radial", "spiral", "frame", "mooring"] {
        let (cd, kv) = if kind == "spiral" {
            (0.0, 0.0)
        } else {
            (drag, damping)
        };
        tables.push_str(&format!(
            "[network.silk.{kind}]\ndrag_n_s_m2 = {cd:e}\ndamping_n_s = {kv:e}\n"
        ));
    }
    let s = scene(&format!(
        "{SMALL_ORB}{tables}[run]\nt_end = {t_end}\nsample_dt = 1e-3\n"
    ));
    let found = s.modes(1).expect("modes");
    let shape = &found.modes[0].shape;
    let d = dynamics::spider_dof(&s.model).expect("spider");
    let at = (shape[d].powi(2) + shape[d + 1].powi(2) + shape[d + 2].powi(2)).sqrt();
    let delta: Vec<f64> = shape.iter().map(|v| v * amplitude / at).collect();
    let start = State::at_rest(&s.model, s.model.displaced(&s.equilibrium.config, &delta));
    (s, start)
}

/// Energy above the loaded equilibrium of every sample, J.
fn energies(s: &NetworkScene, out: &Outcome<NetworkSample>) -> Vec<f64> {
    let e0 = s.model.potential(&s.equilibrium.config);
    out.trajectory
        .samples
        .iter()
        .map(|x| {
            let (k, v) = dynamics::sample_energy(&s.model, x);
            k + v - e0
        })
        .collect()
}

/// Air drag on the threads damps the lowest mode at the modal rate σ = ½ φᵀCφ (φ the
/// mass-normalized shape, C the lumped drag: each segment's c_d ℓ shared half to each end),
/// so the mode's energy falls as e^{−2σt}; the reference and the engine (which before
/// refused any silk but eq. 2's: "unavailable") agree at an equal step to round-off, and the
/// engine at its default step converges to the reference at second order.
#[test]
fn drag_and_damping_run_in_both_solvers_and_decay_at_the_modal_rate() {
    let drag = 5e-4;
    let (s, start) = damped_orb(0.3, drag, 0.0, 1e-5);
    assert!(engine::unavailable(&s.model).is_none());
    // σ from the mode shape and the lumped drag at the equilibrium.
    let found = modes(
        &s.model,
        &s.equilibrium.config,
        &ModeOptions {
            count: 1,
            ..Default::default()
        },
    )
    .expect("modes");
    let shape = &found.modes[0].bead_shape;
    let mut c = vec![0.0; s.model.beads.len()];
    for (i, seg) in s.model.segments.iter().enumerate() {
        let (_, l) = s.model.segment_vector(&s.equilibrium.config, i);
        let cd = s.model.silk(i).drag;
        for b in seg.ends {
            c[b] += 0.5 * cd * l;
        }
    }
    let sigma: f64 = 0.5
        * c.iter()
            .zip(shape)
            .map(|(c, x)| c * x.norm_squared())
            .sum::<f64>();
    let dt = s.reference_dt();
    let r = reference(&s, &start, dt, &[]);
    let e = energies(&s, &r);
    // Fit ln E = a − 2σt + b sin 2ωt + c cos 2ωt over every sample: the energy leaves in
    // steps, fastest where the velocity peaks, twice a period (the oscillating term is
    // ~σ/ω; fitting a line alone biased σ by 3 % over these two periods).
    let omega = 2.0 * std::f64::consts::PI * found.modes[0].frequency;
    let rows: Vec<[f64; 4]> = r
        .trajectory
        .samples
        .iter()
        .map(|x| {
            [
                1.0,
                x.t,
                (2.0 * omega * x.t).sin(),
                (2.0 * omega * x.t).cos(),
            ]
        })
        .collect();
    let a = nalgebra::DMatrix::from_fn(rows.len(), 4, |i, j| rows[i][j]);
    let y = nalgebra::DVector::from_iterator(e.len(), e.iter().map(|v| v.ln()));
    let fit = (a.transpose() * &a)
        .lu()
        .solve(&(a.transpose() * y))
        .expect("the fit");
    let slope = fit[1];
    let measured = -0.5 * slope;
    println!(
        "drag {drag} N·s/m²: modal σ = {sigma:.5} 1/s, measured {measured:.5} 1/s ({:.2e} relative), energy {:.3e} → {:.3e} J",
        (measured - sigma) / sigma,
        e[0],
        e[e.len() - 1]
    );
    assert!(e[e.len() - 1] < 0.9 * e[0]);
    // Measured 1.5e-4 relative (the first-order σ: O(ζ²) and the drag's lag left).
    assert!(
        (measured - sigma).abs() < 1e-3 * sigma,
        "{measured} vs {sigma}"
    );
    // Engine against reference, drag and Kelvin–Voigt damping: equal step, then the
    // engine's default step and halves against the reference at a sixteenth.
    let (s, start) = damped_orb(0.05, drag, 1e-9, 1e-3);
    let dt = s.reference_dt();
    let equal = bead_error(
        &engine_run(&s, &start, dt, &[]),
        &reference(&s, &start, dt, &[]),
    );
    let undamped = {
        let (u, ustart) = damped_orb(0.05, 0.0, 0.0, 1e-3);
        bead_error(
            &reference(&u, &ustart, dt, &[]),
            &reference(&s, &start, dt, &[]),
        )
    };
    println!(
        "equal step {dt:.3e} s: engine − reference {equal:.3e} m; the damping's own effect {undamped:.3e} m"
    );
    assert!(undamped > 1e-6, "{undamped}");
    // Round-off (measured 1.8e-16 m), as without damping (docs/validation.md).
    assert!(equal < 1e-11, "{equal:e} vs {undamped:e}");
    let dt0 = s.default_engine_dt();
    let fine = reference(&s, &start, dt0 / 64.0, &[]);
    let errors: Vec<f64> = [1.0, 2.0, 4.0]
        .iter()
        .map(|k| bead_error(&engine_run(&s, &start, dt0 / k, &[]), &fine))
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!(
        "engine at dt0 = {dt0:.3e} s and halves, against the reference at dt0/64: {errors:?} m, orders {orders:?}"
    );
    // Measured 4.1e-11 m at dt0, orders 2.001 and 2.002.
    for p in &orders {
        assert!(*p > 1.9, "order {p}");
    }
    assert!(errors[0] < 1.2e-10, "{:e}", errors[0]);
}

/// A point mass between two anchors on two massless threads (prestressed, no gravity),
/// struck along the normal: it moves along the normal (symmetry) with the energy integral
/// ½mż² + V(z) = ½mv₀² + V(0), V = 2 · ½(EA/ℓ₀)(ℓ(z) − ℓ₀)², ℓ = √(a² + z²), and the thread
/// whose silk breaks at ε_b breaks when ℓ = ℓ₀(1 + ε_b), at t_b = ∫₀^{z_b} dz/ż(z).
fn two_threads(breaking: Option<f64>) -> (BeadModel, Web) {
    let (a, ea, tension) = (0.05, 0.0565, 5e-3);
    let l0 = a / (1.0 + tension / ea);
    let node = |id: &str, x: f64, fixed: bool| Node {
        id: id.into(),
        position: Vector3::new(x, 0.0, 0.0),
        fixed,
        mass: 0.0,
    };
    let thread = |b: usize, kind: &str| Thread {
        ends: [0, b],
        kind: ThreadKind::from_name(kind),
        natural_length: l0,
        ea,
        mass: 0.0,
    };
    let mut web = Web {
        nodes: vec![
            node("m", 0.0, false),
            node("l", -a, true),
            node("r", a, true),
        ],
        threads: vec![thread(1, "left"), thread(2, "right")],
        silks: Default::default(),
    };
    web.silks.insert(
        ThreadKind::from_name("left"),
        Silk {
            breaking_strain: breaking,
            ..Silk::default()
        },
    );
    let model = BeadModel::new(
        &web,
        Some(Spider::PointMass {
            node: 0,
            mass: 2e-4,
        }),
        Discretization::Segments(1),
        Vector3::zeros(),
    )
    .expect("the model");
    (model, web)
}

#[test]
fn a_struck_thread_breaks_when_the_energy_integral_says_in_both_solvers() {
    let eps_b = 0.2;
    let (model, web) = two_threads(Some(eps_b));
    let (a, l0, k) = (
        0.05,
        web.threads[0].natural_length,
        0.0565 / web.threads[0].natural_length,
    );
    let (m, v0) = (2e-4, 1.5);
    let potential = |z: f64| {
        let l = (a * a + z * z).sqrt();
        k * (l - l0).powi(2)
    };
    let speed = |z: f64| (v0 * v0 - 2.0 * (potential(z) - potential(0.0)) / m).sqrt();
    let lb = l0 * (1.0 + eps_b);
    let zb = (lb * lb - a * a).sqrt();
    // Composite Simpson on a smooth integrand (ż > 0 throughout: the strike breaks it).
    let n = 20_000;
    let h = zb / n as f64;
    let t_b = h / 3.0
        * (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w / speed(i as f64 * h)
            })
            .sum::<f64>();
    let mut start = State::at_rest(&model, model.reference());
    dynamics::apply_impulse(&model, &mut start, 0, Vector3::new(0.0, 0.0, m * v0)).expect("J");
    let dt = 1e-6;
    let r = dynamics::solve_acted(&model, &start, 0.03, 1e-3, dt, None, &[]);
    let e = engine::run_acted(
        &model,
        &start,
        None,
        &[],
        0.03,
        1e-3,
        &EngineSettings::new(dt),
        None,
    );
    completed(&r);
    completed(&e);
    let (rb, eb) = (r.breaks(), e.breaks());
    println!("energy integral t_b = {t_b:.9e} s; reference {rb:?}; engine {eb:?}");
    assert_eq!(rb.len(), 1, "{rb:?}");
    assert_eq!(eb.len(), 1, "{eb:?}");
    assert_eq!((rb[0].thread, rb[0].segment), (0, 0));
    assert_eq!((eb[0].thread, eb[0].segment), (0, 0));
    // Detected at the end of the step the strain crossed ε_b on.
    for b in [rb[0], eb[0]] {
        assert!(
            b.t >= t_b - 1e-9 && b.t <= t_b + dt + 1e-9,
            "{} vs {t_b}",
            b.t
        );
        assert!(b.strain > eps_b && b.strain < eps_b + 1e-3);
    }
    assert_eq!(rb[0].t, eb[0].t);
    // After the break the mass hangs on the right thread only: it moves towards +x, and the
    // samples list the broken segment.
    let last = r.trajectory.samples.last().expect("samples");
    assert_eq!(&*last.broken, &[0]);
    assert!(last.position[0] > 1e-3, "{:?}", last.position);
    // Without a breaking strain nothing breaks and the motion stays on the normal.
    let (whole, _) = two_threads(None);
    let w = dynamics::solve_acted(&whole, &start, 0.03, 1e-3, dt, None, &[]);
    assert!(w.breaks().is_empty());
    assert!(
        w.trajectory
            .samples
            .iter()
            .all(|s| s.position[0].abs() < 1e-12)
    );
}

/// A prey's strike at a spiral node of the small orb web breaks spiral threads near it;
/// at an equal step both solvers break the same segments on the same steps.
#[test]
fn a_prey_impulse_breaks_the_same_threads_in_both_solvers() {
    let text = format!(
        "{SMALL_ORB}impulse = [9.0, 0.0, 0.0, 1e-6]\n[network.silk.spiral]\nbreaking_strain = 0.5\n[network.silk.radial]\nbreaking_strain = 0.15\n[run]\nt_end = 0.01\nsample_dt = 1e-3\n"
    );
    let s = scene(&text);
    assert!(
        s.web
            .threads
            .iter()
            .any(|t| t.ends.contains(&9) && t.kind == ThreadKind::Spiral)
    );
    let dt = s.reference_dt();
    let r = reference(&s, &s.start, dt, &[]);
    let e = engine_run(&s, &s.start, dt, &[]);
    let (rb, eb) = (r.breaks(), e.breaks());
    println!("reference breaks {rb:?}\nengine breaks    {eb:?}");
    assert!(!rb.is_empty());
    assert_eq!(rb.len(), eb.len());
    for (x, y) in rb.iter().zip(&eb) {
        assert_eq!((x.thread, x.segment), (y.thread, y.segment));
        assert!((x.t - y.t).abs() <= 0.5 * dt, "{} vs {}", x.t, y.t);
    }
    let summary = webdyn::motion::Motion::summary(&s, &r);
    assert!(summary.contains("thread broke"), "{summary}");
}

/// The three strings' point mass pushed along the normal by a constant force F₀ for half its
/// out-of-plane period T: the linear oscillator's step response, z(t) = (F₀/mω²)(1 − cos ωt)
/// while the force lasts and (F₀/mω²)(cos ω(t − T) − cos ωt) after (ω from the model's
/// lowest out-of-plane mode). The engine agrees with the reference at an equal step, and a
/// history from a CSV file is the same as inline.
#[test]
fn a_force_history_drives_the_web_in_both_solvers() {
    let base = "motion = \"network\"\n[network]\nweb = \"three_strings\"\ninitial = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n";
    let s0 = scene(&format!("{base}[run]\nt_end = 0.001\n"));
    let found = s0.modes(3).expect("modes");
    let mode = found
        .modes
        .iter()
        .find(|m| m.in_plane_share < 0.5)
        .expect("an out-of-plane mode");
    let omega = 2.0 * std::f64::consts::PI * mode.frequency;
    let m = s0.model.beads[s0.spider_node].mass;
    let k = m * omega * omega;
    let f0 = 5e-7 * k; // 1 µm peak: linear (the strings are ~0.1 m)
    let half = std::f64::consts::PI / omega;
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("prey.csv");
    let csv = csv.to_str().unwrap();
    std::fs::write(
        csv,
        format!("t,fx,fy,fz,note\n0,0,0,{f0:e},on\n{half:e},0,0,{f0:e},off\n"),
    )
    .expect("write");
    let t_end = 4.0 * half;
    let inline = scene(&format!(
        "{base}[[network.force]]\nnode = {}\nt = [0.0, {half:e}]\nf = [[0.0, 0.0, {f0:e}], [0.0, 0.0, {f0:e}]]\n[run]\nt_end = {t_end}\nsample_dt = {:e}\n",
        s0.spider_node,
        half / 50.0
    ));
    let filed = scene(&format!(
        "{base}[[network.force]]\nnode = {}\nfile = \"{csv}\"\n[run]\nt_end = {t_end}\nsample_dt = {:e}\n",
        s0.spider_node,
        half / 50.0
    ));
    assert_eq!(inline.loads, filed.loads);
    let _ = std::fs::remove_file(csv);
    let dt = half / 5000.0;
    let r = reference(&inline, &inline.start, dt, &inline.loads);
    let z0 = inline.spider_equilibrium()[2];
    let amplitude = 2.0 * f0 / k;
    let mut worst: f64 = 0.0;
    for x in &r.trajectory.samples {
        let t = x.t;
        let want = if t <= half {
            f0 / k * (1.0 - (omega * t).cos())
        } else {
            f0 / k * ((omega * (t - half)).cos() - (omega * t).cos())
        };
        worst = worst.max((x.position[2] - z0 - want).abs());
    }
    println!(
        "force history: step response off by {:.3e} of its amplitude {amplitude:.3e} m",
        worst / amplitude
    );
    assert!(worst < 1e-3 * amplitude, "{worst:e} of {amplitude:e}");
    // Without the force the spider stays put: the test sees the force.
    let still = reference(&inline, &inline.start, dt, &[]);
    assert!(
        still
            .trajectory
            .samples
            .iter()
            .all(|x| (x.position[2] - z0).abs() < 1e-15)
    );
    let e = engine_run(&inline, &inline.start, dt, &inline.loads);
    let error = bead_error(&e, &r);
    println!("force history: engine − reference at an equal step {error:.3e} m");
    assert!(error < 1e-11 * amplitude / 1e-6, "{error:e}");
}
