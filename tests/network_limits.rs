//! The paper's radial webs as networks reproduce the other motions (issue 19, item 2's last
//! bullet): §2.2's strand against `shake`'s ODE (the spider a point mass or on legs, small
//! and large amplitude, passive, pumped and damped), eq. (35)'s three strings and N regular
//! strands against `vibrate`'s eq. (15) in the plane, and N strands with the spider on legs
//! against `web3d`'s ODE (passive and pumped) — both solvers, their trajectories against the
//! other motion's ODE solved in the test. Then the limit itself: threads of mass m_t in 4
//! segments approach the massless strand as m_t → 0. Tolerances are about three times the
//! errors of the study in docs/validation.md ("The paper's radial webs"), which
//! `cargo test --release --test network_limits -- --nocapture` prints.

use nalgebra::Vector3;
use std::path::Path;
use webdyn::engine::{EngineSettings, network as engine};
use webdyn::model::network::dynamics::{self, Postures, State};
use webdyn::model::network::radial::{self, Legs, RadialWeb};
use webdyn::model::network::{BeadModel, Configuration, Discretization};
use webdyn::model::paper;
use webdyn::model::shake::{self, ShakeInitial, ShakeParams, Strategy};
use webdyn::model::vibrate::{self, StrandWeb, VibrateInitial};
use webdyn::model::web3d::{self, Web3dInitial, Web3dParams, Web3dStrategy};
use webdyn::ode::OdeSettings;
use webdyn::scene::{Overrides, load_network};
use webdyn::trajectory::{NetworkSample, RunEnd, Trajectory};

/// The other motions' ODEs at tolerances far below the network's step errors.
fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        sample_dt: 1e-3,
        max_step: f64::INFINITY,
    }
}

/// The steps of the study, s: the spider's fastest rate is ≤ 120 rad/s on these webs, so
/// ω·dt ≤ 0.012 at the largest.
const STEPS: [f64; 3] = [1e-4, 5e-5, 2.5e-5];

/// A network of the radial web with `segments` per massive thread and no gravity, started
/// with the spider displaced by `offset` and moving at `velocity` from the web's unloaded
/// equilibrium (the centre), every thread straight between its ends (the massless string's
/// shape), in the first posture `postures` gives.
fn network(
    web: &RadialWeb,
    segments: usize,
    offset: [f64; 3],
    velocity: [f64; 3],
    postures: Option<&Postures>,
) -> (BeadModel, State) {
    let model = BeadModel::new(
        &web.generated.web,
        Some(web.spider.clone()),
        Discretization::Segments(segments),
        Vector3::zeros(),
    )
    .expect("model");
    dynamics::check_dynamics(&model).expect("integrable");
    let mut start = State::at_rest(&model, model.reference());
    dynamics::displace_spider(
        &model,
        &mut start,
        Vector3::from(offset),
        Vector3::from(velocity),
    );
    if let Some(p) = postures {
        let posture = p.posture(Postures::first_direction(&model, &start));
        dynamics::set_posture(&model, &mut start, posture);
    }
    straighten(&model, &web.generated.web, &mut start.config);
    (model, start)
}

/// Put every interior bead on the straight line between its thread's ends, at its share of
/// the thread's length: a massless thread's shape, so that a light thread starts without a
/// kink.
fn straighten(model: &BeadModel, web: &webdyn::model::network::Web, config: &mut Configuration) {
    let reference = model.reference();
    for (b, bead) in model.beads.iter().enumerate() {
        let Some(t) = bead.thread else { continue };
        let [a, z] = web.threads[t].ends;
        let (ra, rz) = (reference.beads[a], reference.beads[z]);
        let s = (reference.beads[b] - ra).norm() / (rz - ra).norm();
        config.beads[b] = config.beads[a] + s * (config.beads[z] - config.beads[a]);
    }
}

/// Both solvers at step `dt`: (reference, engine).
fn both(
    model: &BeadModel,
    start: &State,
    postures: Option<&Postures>,
    t_end: f64,
    dt: f64,
) -> [Trajectory<NetworkSample>; 2] {
    let r = dynamics::solve_with(model, start, t_end, 1e-3, dt, postures);
    let e = engine::run_switching(
        model,
        start,
        postures,
        t_end,
        1e-3,
        &EngineSettings::new(dt),
        None,
    );
    for t in [&r.trajectory, &e.trajectory] {
        assert!(matches!(t.end, RunEnd::Completed), "{:?}", t.end);
    }
    [r.trajectory, e.trajectory]
}

/// Largest distance between the network's spider and the other motion's `expected`
/// position (m) at every common sample.
fn error(net: &Trajectory<NetworkSample>, expected: &[[f64; 3]]) -> f64 {
    net.samples
        .iter()
        .zip(expected)
        .map(|(s, x)| {
            (0..3)
                .map(|i| (s.position[i] - x[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max)
}

/// Largest excursion of the expected motion from its start, m: what the errors are relative
/// to.
fn excursion(expected: &[[f64; 3]]) -> f64 {
    expected
        .iter()
        .map(|x| x.iter().map(|c| c * c).sum::<f64>().sqrt())
        .fold(0.0, f64::max)
}

#[allow(clippy::too_many_arguments)]
/// Run the study of one case: both solvers at every step of [`STEPS`] against `expected`.
/// With `order` Some(p): the error at the largest step below `tolerance` (m) and every
/// halving's order at least p. With `None` (a switching run, whose turning points are sensed
/// at the end of a step: a timing error uniform in [0, dt), so the error is bounded by C dt
/// but not regular from one step to the next): every step's error below `tolerance` scaled
/// by dt/STEPS[0] — first-order convergence. Returns the errors (reference, engine) by step.
fn study(
    label: &str,
    model: &BeadModel,
    start: &State,
    postures: Option<&Postures>,
    expected: &[[f64; 3]],
    t_end: f64,
    tolerance: f64,
    order: Option<f64>,
) -> Vec<[f64; 2]> {
    let errors: Vec<[f64; 2]> = STEPS
        .iter()
        .map(|&dt| {
            let [r, e] = both(model, start, postures, t_end, dt);
            assert_eq!(r.samples.len(), expected.len(), "{label}: samples");
            let pair = [error(&r, expected), error(&e, expected)];
            println!(
                "{label}: dt = {dt:e} s: reference {:.3e} m, engine {:.3e} m (motion {:.3e} m)",
                pair[0],
                pair[1],
                excursion(expected)
            );
            pair
        })
        .collect();
    for solver in 0..2 {
        let orders: Vec<f64> = errors
            .windows(2)
            .map(|w| (w[0][solver] / w[1][solver]).log2())
            .collect();
        println!(
            "{label}: {} orders {orders:?}",
            ["reference", "engine"][solver]
        );
        match order {
            Some(order) => {
                for p in &orders {
                    assert!(*p >= order, "{label}: order {p} < {order}");
                }
                assert!(
                    errors[0][solver] < tolerance,
                    "{label}: {:e} m at {} s",
                    errors[0][solver],
                    STEPS[0]
                );
            }
            None => {
                for (e, dt) in errors.iter().zip(STEPS) {
                    let bound = tolerance * dt / STEPS[0];
                    assert!(e[solver] < bound, "{label}: {:e} m at {dt} s", e[solver]);
                }
            }
        }
    }
    errors
}

/// The shake's x(t) as the network's spider position (0, 0, x): §2.2's transverse axis is
/// the web's normal.
fn shake_positions(params: &ShakeParams, initial: &ShakeInitial, t_end: f64) -> Vec<[f64; 3]> {
    shake::solve(params, initial, t_end, &tight())
        .trajectory
        .samples
        .iter()
        .map(|s| [0.0, 0.0, s.x])
        .collect()
}

/// §2.2's strand with the spider a point mass (h = 0: the shake's eq. 9 without legs) and on
/// legs of h = 25 mm pumping and damping as Figure 2: the network's spider follows the
/// shake's x(t). Passive runs converge at second order (velocity Verlet); switching ones at
/// first order at least (the network senses a turning point at the end of a step, the shake
/// locates it exactly: a timing error below one step).
#[test]
fn the_strand_reproduces_the_shake() {
    let paper_params = ShakeParams::paper();
    let mut point = paper_params;
    point.leg_length = 0.0;
    let point_web = radial::strand(&point, None).expect("web");
    // (label, x0, tolerance at 100 µs in m: three times the measured 3.11e-8 and 1.60e-6 m)
    for (label, x0, tolerance) in [
        ("strand, point mass, 1 mm", 1e-3, 1e-7),
        ("strand, point mass, 50 mm", 5e-2, 5e-6),
    ] {
        let initial = ShakeInitial {
            x: x0,
            vx: 0.0,
            phi: 0.0,
        };
        let expected = shake_positions(&point, &initial, 0.5);
        let (model, start) = network(&point_web, 1, [0.0, 0.0, x0], [0.0; 3], None);
        study(
            label,
            &model,
            &start,
            None,
            &expected,
            0.5,
            tolerance,
            Some(1.8),
        );
    }
    // (label, strategies, x0, t_end, tolerance at 100 µs: three times the measured 8.41e-4
    // and 1.12e-4 m, scaled with dt)
    for (label, strategy, web_strategy, x0, t_end, tolerance) in [
        (
            "strand on legs, pump from 1 mm",
            Strategy::Pump,
            Web3dStrategy::Pump,
            1e-3,
            0.5,
            2.5e-3,
        ),
        (
            "strand on legs, damp from 100 mm",
            Strategy::Damp,
            Web3dStrategy::Damp,
            0.1,
            0.3,
            3.5e-4,
        ),
    ] {
        let mut params = paper_params;
        params.strategy = strategy;
        let initial = ShakeInitial {
            x: x0,
            vx: 0.0,
            phi: params.phi_minus,
        };
        let expected = shake_positions(&params, &initial, t_end);
        let web = radial::strand(
            &params,
            Some(Legs {
                length: params.leg_length,
                posture: params.phi_minus,
                inertia: None,
            }),
        )
        .expect("web");
        let postures = Postures {
            strategy: web_strategy,
            phi_plus: params.phi_plus,
            phi_minus: params.phi_minus,
            dwell: 0.0,
        };
        let (model, start) = network(&web, 1, [0.0, 0.0, x0], [0.0; 3], Some(&postures));
        study(
            label,
            &model,
            &start,
            Some(&postures),
            &expected,
            t_end,
            tolerance,
            None,
        );
    }
}

/// Eq. (35)'s three strings and regular 4- and 6-gons of strands with eq. (36)'s values, the
/// spider a point mass: in the plane the network is `vibrate`'s eq. (15), strands going slack
/// included (Figure 5a's and 5b's starts reach beyond the pre-stretch a = 3 cm).
#[test]
fn regular_strands_reproduce_vibrate_in_the_plane() {
    // Tolerances at 100 µs: three times the measured 3.23e-6, 1.32e-6, 4.01e-6, 9.59e-6 m;
    // the least order measured 1.70 (the 4-gon's first halving: a slack kink's timing).
    for (n, initial, tolerance) in [
        (3, VibrateInitial::figure_5a(), 1e-5),
        (3, VibrateInitial::figure_5b(), 4e-6),
        (4, VibrateInitial::figure_5a(), 1.2e-5),
        (6, VibrateInitial::figure_5a(), 3e-5),
    ] {
        let web = StrandWeb::regular(
            n,
            paper::VIBRATE_MASS,
            paper::VIBRATE_STIFFNESS,
            paper::VIBRATE_NATURAL_LENGTH,
            paper::PRESTRETCH,
        );
        let expected: Vec<[f64; 3]> =
            vibrate::solve(&vibrate::Web::Strands(web.clone()), &initial, 0.5, &tight())
                .samples
                .iter()
                .map(|s| [s.x, s.y, 0.0])
                .collect();
        let radial = radial::strands(&web, None).expect("web");
        let (model, start) = network(
            &radial,
            1,
            [initial.x, initial.y, 0.0],
            [initial.vx, initial.vy, 0.0],
            None,
        );
        study(
            &format!(
                "{n} strands, vibrate from ({}, {}, {}, {})",
                initial.x, initial.vx, initial.y, initial.vy
            ),
            &model,
            &start,
            None,
            &expected,
            0.5,
            tolerance,
            Some(1.6),
        );
    }
}

/// N regular strands with web3d's spider on legs (h = 25 mm, not turning): passive from an
/// in-plane and out-of-plane start, and pumping out of the plane (φ switched at the turning
/// points of the normal velocity), against `web3d`'s ODE.
#[test]
fn strands_on_legs_reproduce_web3d() {
    // Tolerances at 100 µs: three times the measured 8.41e-7, 2.23e-6 and 3.27e-5 m (the
    // pump's scaled with dt).
    for (n, strategy, position, velocity, tolerance, order) in [
        (
            3,
            Web3dStrategy::None,
            [0.02, 0.01, 0.01],
            [0.0, 0.0, 0.0],
            2.5e-6,
            Some(1.8),
        ),
        (
            6,
            Web3dStrategy::None,
            [0.01, -0.02, 0.005],
            [0.1, 0.0, 0.0],
            7e-6,
            Some(1.8),
        ),
        (
            3,
            Web3dStrategy::Pump,
            [0.005, 0.0, 0.001],
            [0.0, 0.0, 0.0],
            1e-4,
            None,
        ),
    ] {
        let params = Web3dParams::regular(
            n,
            paper::VIBRATE_MASS,
            paper::VIBRATE_STIFFNESS,
            paper::VIBRATE_NATURAL_LENGTH,
            paper::PRESTRETCH,
            paper::SHAKE_LEG_LENGTH,
            paper::PHI_PLUS_DEG.to_radians(),
            paper::PHI_MINUS,
            strategy,
        );
        let initial = Web3dInitial {
            position,
            velocity,
            phi: params.phi_minus,
        };
        let expected: Vec<[f64; 3]> = web3d::solve(&params, &initial, 0.5, &tight())
            .trajectory
            .samples
            .iter()
            .map(|s| s.position)
            .collect();
        let web = radial::web3d(&params, params.phi_minus, None).expect("web");
        let postures = Postures {
            strategy,
            phi_plus: params.phi_plus,
            phi_minus: params.phi_minus,
            dwell: 0.0,
        };
        let (model, start) = network(&web, 1, position, velocity, Some(&postures));
        study(
            &format!("{n} strands on legs, web3d {}", strategy.name()),
            &model,
            &start,
            Some(&postures),
            &expected,
            0.5,
            tolerance,
            order,
        );
    }
}

/// The limit itself: the strands given mass m_t each, in 4 segments, approach the massless
/// strands as m_t → 0 — §2.2's strand out of the plane (the shake) and the three strings in
/// the plane (vibrate). While every strand stays taut the error is first order in m_t/m (the
/// threads' mass adds to the spider's inertia: a string moving with its end carries a third
/// of its mass). Figure 5a's start takes strands slack: a slack massive thread's beads fly
/// free and it is not straight when it tightens again, so there the limit is slower
/// (measured, docs/validation.md). The steps are the reference's
/// ([`dynamics::REFERENCE_STEP_FRACTION`] of the fastest bead mode's stability limit), so
/// the time error is far below the mass's.
#[test]
fn light_threads_approach_the_massless_strands() {
    let mut point = ShakeParams::paper();
    point.leg_length = 0.0;
    let t_end = 0.3;
    let strand = radial::strand(&point, None).expect("web");
    let shake_expected = shake_positions(
        &point,
        &ShakeInitial {
            x: 0.01,
            vx: 0.0,
            phi: 0.0,
        },
        t_end,
    );
    let three = StrandWeb::paper();
    let strings = radial::strands(&three, None).expect("web");
    let in_plane = |initial: &VibrateInitial| -> Vec<[f64; 3]> {
        vibrate::solve(
            &vibrate::Web::Strands(three.clone()),
            initial,
            t_end,
            &tight(),
        )
        .samples
        .iter()
        .map(|s| [s.x, s.y, 0.0])
        .collect()
    };
    let taut = VibrateInitial {
        x: 0.005,
        vx: 0.0,
        y: 0.01,
        vy: 0.0,
    };
    let slack = VibrateInitial::figure_5a();
    // (label, web, spider offset, expected, spider mass, allowed orders in m_t: measured
    // 1.00, 1.00 (strand), 1.00, 1.00 (taut strings), 0.85, 0.62 (slack strands))
    for (label, web, offset, expected, spider_mass, orders_allowed) in [
        (
            "strand, 10 mm out of the plane",
            &strand,
            [0.0, 0.0, 0.01],
            shake_expected,
            point.mass,
            0.9..1.1,
        ),
        (
            "three strings, (5, 10) mm in the plane, taut",
            &strings,
            [taut.x, taut.y, 0.0],
            in_plane(&taut),
            three.mass,
            0.9..1.1,
        ),
        (
            "three strings, Figure 5a, strands going slack",
            &strings,
            [slack.x, slack.y, 0.0],
            in_plane(&slack),
            three.mass,
            0.4..1.1,
        ),
    ] {
        let errors: Vec<f64> = [1e-2, 1e-3, 1e-4]
            .iter()
            .map(|&ratio| {
                let mut massive = web.clone();
                for t in &mut massive.generated.web.threads {
                    t.mass = ratio * spider_mass;
                }
                let (model, start) = network(&massive, 4, offset, [0.0; 3], None);
                let dt = dynamics::REFERENCE_STEP_FRACTION * 2.0
                    / dynamics::fastest_rate(&model, &start.config);
                let r = dynamics::solve(&model, &start, t_end, 1e-3, dt).trajectory;
                assert!(matches!(r.end, RunEnd::Completed), "{:?}", r.end);
                let e = error(&r, &expected);
                println!(
                    "{label}: m_t/m = {ratio:e}, 4 segments, dt = {dt:.3e} s: error {e:.3e} m (motion {:.3e} m)",
                    excursion(&expected)
                );
                e
            })
            .collect();
        let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log10()).collect();
        println!("{label}: orders in m_t {orders:?}");
        for p in &orders {
            assert!(orders_allowed.contains(p), "{label}: order {p}");
        }
    }
}

/// The shipped scenes load as the webs of the study and run with both solvers: the
/// `network-strand` scene is Figure 2's pump (its amplitude reaches the shake's ~0.1 m in
/// 0.5 s), `network-strands-6` vibrate's hexagon.
#[test]
fn the_radial_web_scenes_run() {
    let strand = load_network(
        Some(Path::new("scenes/network-strand.toml")),
        &Overrides::default(),
    )
    .expect("network-strand");
    let mut params = ShakeParams::paper();
    params.strategy = Strategy::Pump;
    let expected = shake_positions(
        &params,
        &ShakeInitial {
            x: paper::FIGURE_2_X0,
            vx: 0.0,
            phi: 0.0,
        },
        0.5,
    );
    let [r, e] = both(
        &strand.model,
        &strand.start,
        strand.postures.as_ref(),
        0.5,
        STEPS[0],
    );
    for t in [&r, &e] {
        let err = error(t, &expected);
        let amplitude = t
            .samples
            .iter()
            .map(|s| s.position[2].abs())
            .fold(0.0, f64::max);
        println!("network-strand scene at 100 µs: {err:.3e} m, amplitude {amplitude:.4} m");
        // The study's pump case (8.41e-4 m measured).
        assert!(err < 2.5e-3, "{err:e}");
        assert!(amplitude > 0.09, "{amplitude}");
    }
    let six = load_network(
        Some(Path::new("scenes/network-strands-6.toml")),
        &Overrides::default(),
    )
    .expect("network-strands-6");
    assert_eq!(six.web.threads.len(), 6);
    let web = StrandWeb::regular(
        6,
        paper::VIBRATE_MASS,
        paper::VIBRATE_STIFFNESS,
        paper::VIBRATE_NATURAL_LENGTH,
        paper::PRESTRETCH,
    );
    let expected: Vec<[f64; 3]> = vibrate::solve(
        &vibrate::Web::Strands(web),
        &VibrateInitial::figure_5a(),
        0.5,
        &tight(),
    )
    .samples
    .iter()
    .map(|s| [s.x, s.y, 0.0])
    .collect();
    let [r, e] = both(&six.model, &six.start, None, 0.5, STEPS[0]);
    for t in [&r, &e] {
        let err = error(t, &expected);
        println!("network-strands-6 scene at 100 µs: {err:.3e} m");
        // The study's 6-gon case (9.59e-6 m measured).
        assert!(err < 3e-5, "{err:e}");
    }
}
