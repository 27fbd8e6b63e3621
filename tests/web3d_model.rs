//! The web in three dimensions (src/model/web3d.rs, docs/web3d.md): its reductions to the
//! shake (eq. 9) and to the planar vibration (eq. 15), its linear frequencies, its first
//! integral and the pump's gain. Every expected value comes from the other models or from
//! the derivation, never from a number copied from a run.

use webdyn::analysis;
use webdyn::model::shake::{self, ShakeInitial, ShakeParams, Strategy};
use webdyn::model::vibrate::{self, StrandWeb, VibrateInitial, Web};
use webdyn::model::web3d::{self, Web3dInitial, Web3dParams, Web3dStrategy};
use webdyn::ode::OdeSettings;
use webdyn::trajectory::RunEnd;

/// The tight settings of the other models' claim tests (docs/validation.md: at rtol 1e-12
/// the shake's positions are good to ≤ 7.4e-14 m against rtol 1e-13).
fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    }
}

/// Two solvers of the same motion, each good to ~1e-13 m at rtol 1e-12 (docs/validation.md),
/// agree to within this; measured agreement is in docs/web3d.md.
const SAME_MOTION: f64 = 1e-12;

/// §2.2's geometry in ℝ³: anchors (0, ±z₀, 0) in the web plane, the shake's strands, legs
/// and postures; the body moves along the normal n = ẑ, which is the shake's x.
fn shake_in_3d(params: &ShakeParams) -> Web3dParams {
    Web3dParams {
        mass: params.mass,
        natural_length: params.natural_length,
        anchors: vec![
            [0.0, params.anchor_height, 0.0],
            [0.0, -params.anchor_height, 0.0],
        ],
        // Eq. (9)'s V = k(ℓ − ℓ₀)² is the two strands' ½k(ℓ − ℓ₀)² each: the same k.
        stiffness: vec![params.stiffness; 2],
        leg_length: params.leg_length,
        phi_plus: params.phi_plus,
        phi_minus: params.phi_minus,
        strategy: match params.strategy {
            Strategy::Pump => Web3dStrategy::Pump,
            Strategy::Damp => Web3dStrategy::Damp,
        },
        gravity: [0.0; 3],
        damping: params.damping,
    }
}

/// Largest differences (position, velocity, posture) between a web3d run along the normal
/// and a shake run, sample by sample; also checks the in-plane coordinates stay exactly 0.
fn compare_with_shake(run: &web3d::Web3dRun, reference: &shake::ShakeRun) -> (f64, f64, f64) {
    let (a, b) = (&run.trajectory.samples, &reference.trajectory.samples);
    assert_eq!(a.len(), b.len());
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (s, r) in a.iter().zip(b) {
        assert_eq!(s.t, r.t);
        // The two strands' in-plane pulls cancel exactly; the body never leaves the normal.
        assert_eq!([s.position[0], s.position[1]], [0.0, 0.0], "t = {}", s.t);
        assert_eq!([s.velocity[0], s.velocity[1]], [0.0, 0.0], "t = {}", s.t);
        assert_eq!(s.taut, 2);
        worst.0 = worst.0.max((s.position[2] - r.x).abs());
        worst.1 = worst.1.max((s.velocity[2] - r.vx).abs());
        worst.2 = worst.2.max((s.phi - r.phi).abs());
    }
    worst
}

#[test]
fn figure_2s_pumping_is_eq_9_along_the_normal() {
    let params = ShakeParams::paper();
    let initial = ShakeInitial {
        x: 0.001,
        vx: 0.0,
        phi: 0.0,
    };
    let reference = shake::solve(&params, &initial, 0.5, &tight());
    let web = shake_in_3d(&params);
    // The two strand lengths are eq. (5) exactly.
    for (z, phi) in [(0.001, 0.0), (-0.07, params.phi_plus), (0.1, 0.3)] {
        for j in 0..2 {
            assert_eq!(
                web.strand_length(j, [0.0, 0.0, z], phi),
                params.strand_length(z, phi)
            );
        }
        let f = web.force([0.0, 0.0, z], [0.0; 3], phi);
        assert_eq!([f[0], f[1]], [0.0, 0.0]);
        let expected = params.force(z, phi);
        assert!((f[2] - expected).abs() <= 4.0 * f64::EPSILON * expected.abs());
    }
    let run = web3d::solve(
        &web,
        &Web3dInitial {
            position: [0.0, 0.0, initial.x],
            velocity: [0.0; 3],
            phi: initial.phi,
        },
        0.5,
        &tight(),
    );
    assert_eq!(run.trajectory.end, RunEnd::Completed);
    assert_eq!(run.trajectory.end, reference.trajectory.end);
    let (dz, dv, dphi) = compare_with_shake(&run, &reference);
    let dt = run
        .switches
        .iter()
        .zip(&reference.switches)
        .map(|(s, r)| (s.t - r.t).abs())
        .fold(0.0, f64::max);
    eprintln!("pump: |Δz| ≤ {dz:.2e} m, |Δv| ≤ {dv:.2e} m/s, switch times ≤ {dt:.2e} s");
    assert!(dz < SAME_MOTION, "position differs by {dz} m");
    // Velocities scale with ω ≈ 50 rad/s.
    assert!(dv < 100.0 * SAME_MOTION, "velocity differs by {dv} m/s");
    assert_eq!(dphi, 0.0, "the postures are the same two angles");
    assert_eq!(run.switches.len(), reference.switches.len());
    assert!(run.switches.len() >= 7, "{} switches", run.switches.len());
    for (s, r) in run.switches.iter().zip(&reference.switches) {
        assert!(
            (s.t - r.t).abs() < SAME_MOTION,
            "switch at {} vs {}",
            s.t,
            r.t
        );
        assert!((s.position[2] - r.x).abs() < SAME_MOTION);
        assert_eq!((s.phi_before, s.phi_after), (r.phi_before, r.phi_after));
    }
    assert_eq!(run.slack_events, 0);
    assert!(run.slides.is_empty());
}

#[test]
fn the_damping_strategy_halts_where_and_when_the_shake_does() {
    // scenes/fig2-damp.toml: x₀ = 90 mm, damp, 1 s.
    let params = ShakeParams {
        strategy: Strategy::Damp,
        ..ShakeParams::paper()
    };
    let initial = ShakeInitial {
        x: 0.09,
        vx: 0.0,
        phi: 0.0,
    };
    let reference = shake::solve(&params, &initial, 1.0, &tight());
    let run = web3d::solve(
        &shake_in_3d(&params),
        &Web3dInitial {
            position: [0.0, 0.0, initial.x],
            velocity: [0.0; 3],
            phi: initial.phi,
        },
        1.0,
        &tight(),
    );
    let RunEnd::Halted {
        t: t_ref,
        position: x_ref,
    } = reference.trajectory.end
    else {
        panic!("the shake does not halt: {:?}", reference.trajectory.end)
    };
    let RunEnd::Halted { t, position } = run.trajectory.end else {
        panic!("web3d does not halt: {:?}", run.trajectory.end)
    };
    eprintln!(
        "damp: halt Δt = {:.2e} s, Δz = {:.2e} m",
        (t - t_ref).abs(),
        (position - x_ref).abs()
    );
    assert!(
        (t - t_ref).abs() < SAME_MOTION,
        "halt at t = {t} vs {t_ref}"
    );
    assert!(
        (position - x_ref).abs() < SAME_MOTION,
        "halt at {position} vs {x_ref}"
    );
    let (dz, dv, dphi) = compare_with_shake(&run, &reference);
    eprintln!("damp: |Δz| ≤ {dz:.2e} m, |Δv| ≤ {dv:.2e} m/s, |Δφ| ≤ {dphi:.2e}");
    assert!(dz < SAME_MOTION, "position differs by {dz} m");
    assert!(dv < 100.0 * SAME_MOTION, "velocity differs by {dv} m/s");
    // At rest the posture is the one that balances the web: asin(x/h) in the shake, the
    // bisection's root here.
    assert!(dphi < 1e-12, "posture differs by {dphi} rad");
    assert_eq!(run.switches.len(), reference.switches.len());
    assert!(run.slides.is_empty(), "a purely normal halt, not a slide");
}

fn planar_reduction(initial: VibrateInitial) {
    let planar = StrandWeb::paper();
    let reference = vibrate::solve(&Web::Strands(planar.clone()), &initial, 3.0, &tight());
    // h = 0: the legs vanish and the posture has no effect.
    let web = Web3dParams {
        leg_length: 0.0,
        strategy: Web3dStrategy::None,
        ..Web3dParams::paper()
    };
    for (j, a) in planar.anchors.iter().enumerate() {
        assert_eq!(web.anchors[j], [a[0], a[1], 0.0], "the anchors of eq. (35)");
    }
    // Eq. (15)'s force, bit for bit, at the initial point and off it.
    for (x, y) in [(initial.x, initial.y), (0.031, -0.047), (0.0, 0.0)] {
        let f = web.force([x, y, 0.0], [0.0; 3], 0.4);
        assert_eq!([f[0], f[1]], planar.force(x, y));
        assert_eq!(f[2], 0.0);
    }
    let run = web3d::solve(
        &web,
        &Web3dInitial {
            position: [initial.x, initial.y, 0.0],
            velocity: [initial.vx, initial.vy, 0.0],
            phi: 0.0,
        },
        3.0,
        &tight(),
    );
    assert_eq!(run.trajectory.end, RunEnd::Completed);
    let (a, b) = (&run.trajectory.samples, &reference.samples);
    assert_eq!(a.len(), b.len());
    let (mut dx, mut dv) = (0.0f64, 0.0f64);
    for (s, r) in a.iter().zip(b) {
        assert_eq!(s.t, r.t);
        assert_eq!((s.position[2], s.velocity[2]), (0.0, 0.0), "z ≡ 0");
        dx = dx.max((s.position[0] - r.x).hypot(s.position[1] - r.y));
        dv = dv.max((s.velocity[0] - r.vx).hypot(s.velocity[1] - r.vy));
    }
    // Figure 5's orbits: each solver good to ~1e-11 m over 3 s at rtol 1e-12
    // (docs/validation.md, the least smooth scenes); measured in docs/web3d.md.
    assert!(dx < 1e-10, "{initial:?}: position differs by {dx} m");
    assert!(dv < 1e-8, "{initial:?}: velocity differs by {dv} m/s");
    eprintln!("{initial:?}: |ΔX| ≤ {dx:.2e} m, |ΔV| ≤ {dv:.2e} m/s");
}

#[test]
fn figure_5a_is_eq_15_in_the_plane() {
    planar_reduction(VibrateInitial::figure_5a());
}

#[test]
fn figure_5b_is_eq_15_in_the_plane() {
    planar_reduction(VibrateInitial::figure_5b());
}

/// Frequency of a coordinate from a run's samples (maxima of `q`), Hz.
fn measured_frequency(run: &web3d::Web3dRun, axis: usize) -> f64 {
    let s = &run.trajectory.samples;
    let t: Vec<f64> = s.iter().map(|s| s.t).collect();
    let q: Vec<f64> = s.iter().map(|s| s.position[axis]).collect();
    let v: Vec<f64> = s.iter().map(|s| s.velocity[axis]).collect();
    analysis::frequency(&analysis::turning_points(&t, &q, &v)).unwrap()
}

#[test]
fn h_zero_in_plane_frequency_is_eq_16_for_3_4_and_6_strings() {
    for n in [3, 4, 6] {
        for a in [0.01, 0.03, 0.1] {
            let web = Web3dParams::regular(
                n,
                0.2e-3,
                18.0 * std::f64::consts::PI * 1e-2,
                0.17,
                a,
                0.0,
                0.0,
                0.0,
                Web3dStrategy::None,
            );
            let eq16 = StrandWeb::regular_frequency(n, web.mass, web.stiffness[0], 0.17, a);
            let lin = web.linearise(0.0);
            let [f1, f2] = lin.in_plane_frequencies();
            for f in [web.in_plane_frequency(0.0), f1, f2] {
                assert!(
                    (f / eq16 - 1.0).abs() < 1e-13,
                    "N = {n}, a = {a}: {f} vs {eq16}"
                );
            }
        }
    }
}

/// The paper's web with a fixed posture φ.
fn fixed_posture(n: usize, stretch: f64, phi: f64) -> Web3dParams {
    Web3dParams::regular(
        n,
        0.2e-3,
        18.0 * std::f64::consts::PI * 1e-2,
        0.17,
        stretch,
        0.025,
        phi,
        phi,
        Web3dStrategy::None,
    )
}

#[test]
fn linear_frequencies_match_the_closed_forms_and_the_ode() {
    for (n, stretch, phi_deg) in [
        (3, 0.03, 0.0),
        (3, 0.03, 30.0),
        (4, 0.05, 10.0),
        (6, 0.03, 0.0),
    ] {
        let phi = f64::to_radians(phi_deg);
        let web = fixed_posture(n, stretch, phi);
        let (m, k) = (web.mass, web.stiffness[0]);
        let lin = web.linearise(phi);
        // The equilibrium is the centre lifted by h sin φ, strands in the plane at X*.
        let centre = [0.0, 0.0, web.leg_length * phi.sin()];
        for (found, expected) in lin.equilibrium.iter().zip(centre) {
            assert!((found - expected).abs() < 1e-15, "{:?}", lin.equilibrium);
        }
        let f_in = Web3dParams::regular_in_plane_frequency(n, m, k, 0.17, stretch, 0.025, phi);
        let f_n = Web3dParams::regular_out_of_plane_frequency(n, m, k, 0.17, stretch, 0.025, phi);
        assert!((web.in_plane_frequency(phi) / f_in - 1.0).abs() < 1e-13);
        assert!((web.out_of_plane_frequency(phi) / f_n - 1.0).abs() < 1e-13);
        // Σ T_j/(m L_j) with the tensions of the model at X*.
        let sum: f64 = (0..n)
            .map(|j| {
                web.tension(j, lin.equilibrium, phi)
                    / (m * web.strand_length(j, lin.equilibrium, phi))
            })
            .sum();
        assert!((sum.sqrt() / std::f64::consts::TAU / f_n - 1.0).abs() < 1e-13);
        // The ODE at 10 µm amplitude (Strategy None): the frequency shift of the nonlinear
        // terms is O((A/s)²) ≲ 1e-7, below the 1e-5 resolution of counting maxima over
        // 2 s (the shake's small-amplitude test).
        let amplitude = 1e-5;
        for (axis, expected) in [(0, f_in), (1, f_in), (2, f_n)] {
            let mut start = lin.equilibrium;
            start[axis] += amplitude;
            let run = web3d::solve(
                &web,
                &Web3dInitial {
                    position: start,
                    velocity: [0.0; 3],
                    phi,
                },
                2.0,
                &tight(),
            );
            let measured = measured_frequency(&run, axis);
            assert!(
                (measured / expected - 1.0).abs() < 1e-5,
                "N = {n}, a = {stretch}, φ = {phi_deg}°, axis {axis}: {measured} vs {expected} Hz"
            );
        }
    }
}

#[test]
fn the_frequency_ratio_depends_only_on_the_stretch_at_equilibrium() {
    // f_n/f_in = √(2s/(2s + ℓ₀)), s = a − h cos φ, for every regular N-gon; printed as the
    // table of docs/web3d.md (`-- --nocapture`).
    eprintln!(
        "| a (mm) | h = 25 mm, φ = 0: N = 3 | N = 4 | N = 6 | h = 25 mm, φ = 30°: N = 3 | h = 0: N = 3 |"
    );
    eprintln!("|---|---|---|---|---|---|");
    for stretch in [0.03, 0.035, 0.04, 0.05, 0.06, 0.08, 0.1, 0.15, 0.2] {
        let mut row = format!("| {:.0} |", stretch * 1e3);
        for (n, h, phi) in [
            (3, 0.025, 0.0),
            (4, 0.025, 0.0),
            (6, 0.025, 0.0),
            (3, 0.025, 30f64.to_radians()),
            (3, 0.0, 0.0),
        ] {
            let web = Web3dParams {
                leg_length: h,
                ..fixed_posture(n, stretch, phi)
            };
            let ratio = web.out_of_plane_frequency(phi) / web.in_plane_frequency(phi);
            let s = stretch - h * phi.cos();
            let expected = (2.0 * s / (2.0 * s + 0.17)).sqrt();
            assert!(
                (ratio / expected - 1.0).abs() < 1e-12,
                "N = {n}, a = {stretch}, h = {h}, φ = {phi}"
            );
            row.push_str(&format!(" {ratio:.4} |"));
        }
        eprintln!("{row}");
    }
}

#[test]
fn the_shake_geometry_has_the_shakes_small_amplitude_frequency() {
    let params = ShakeParams::paper();
    let web = shake_in_3d(&params);
    for phi in [0.0, params.phi_plus] {
        let expected = params.small_amplitude_frequency(phi);
        assert!((web.out_of_plane_frequency(phi) / expected - 1.0).abs() < 1e-13);
        let eq = web.equilibrium(phi);
        assert!((eq[2] - params.swing_centre(phi)).abs() < 1e-15);
    }
}

#[test]
fn energy_is_conserved_with_a_fixed_posture_in_3d() {
    // Off-centre, all three directions moving, strands going slack and taut.
    for phi_deg in [0.0f64, 30.0] {
        let phi = phi_deg.to_radians();
        let web = Web3dParams {
            phi_minus: phi,
            strategy: Web3dStrategy::None,
            ..Web3dParams::paper()
        };
        let run = web3d::solve(
            &web,
            &Web3dInitial {
                position: [0.02, 0.04, 0.03],
                velocity: [0.1, -0.3, 0.2],
                phi,
            },
            3.0,
            &tight(),
        );
        assert_eq!(run.trajectory.end, RunEnd::Completed);
        assert!(run.slack_events > 0, "φ = {phi_deg}°: no slack transitions");
        assert!(run.trajectory.samples.iter().all(|s| s.phi == phi));
        let energy: Vec<f64> = run
            .trajectory
            .samples
            .iter()
            .map(|s| web.energy(s.position, s.velocity, s.phi))
            .collect();
        let drift = analysis::drift(&energy) / energy[0];
        eprintln!("fixed posture φ = {phi_deg}°: relative energy drift {drift:.2e}");
        // As eq. (15)'s energy test (docs/validation.md: 4.6e-11 measured, 1e-9).
        assert!(drift < 1e-9, "φ = {phi_deg}°: relative drift {drift}");
    }
}

#[test]
fn energy_with_gravity_and_the_force_is_minus_the_gradient_of_the_potential() {
    let web = Web3dParams {
        gravity: [0.3, -1.0, -9.81],
        ..Web3dParams::paper()
    };
    let (x, phi) = ([0.013, -0.021, 0.017], 0.2);
    let f = web.force(x, [0.0; 3], phi);
    let step = 1e-6;
    for i in 0..3 {
        let (mut a, mut b) = (x, x);
        a[i] += step;
        b[i] -= step;
        let gradient = (web.potential(a, phi) - web.potential(b, phi)) / (2.0 * step);
        // Central difference: error O(step² V'''), far below 1e-7 of the force.
        assert!(
            (f[i] + gradient).abs() < 1e-7 * f[i].abs().max(1e-3),
            "component {i}"
        );
    }
    let run = web3d::solve(
        &Web3dParams {
            strategy: Web3dStrategy::None,
            ..web.clone()
        },
        &Web3dInitial {
            position: [0.01, 0.0, -0.02],
            velocity: [0.0, 0.2, 0.1],
            phi: 0.0,
        },
        2.0,
        &tight(),
    );
    let p = Web3dParams {
        strategy: Web3dStrategy::None,
        ..web
    };
    let energy: Vec<f64> = run
        .trajectory
        .samples
        .iter()
        .map(|s| p.energy(s.position, s.velocity, s.phi))
        .collect();
    let scale = energy.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    eprintln!(
        "gravity: relative energy drift {:.2e}",
        analysis::drift(&energy) / scale
    );
    assert!(analysis::drift(&energy) / scale < 1e-9);
}

#[test]
fn pumping_along_the_normal_of_the_paper_web_gains_eq_29s_amplitude_each_cycle() {
    // On a regular web with anchors in the plane each swing is symmetric about its centre
    // h sin φ, so successive maxima grow by 2h(sin φ₊ − sin φ₋) exactly (docs/web3d.md).
    let web = Web3dParams::paper();
    let run = web3d::solve(
        &web,
        &Web3dInitial {
            position: [0.0, 0.0, 0.001],
            velocity: [0.0; 3],
            phi: 0.0,
        },
        2.0,
        &tight(),
    );
    let gain = 2.0 * web.leg_length * (web.phi_plus.sin() - web.phi_minus.sin());
    let maxima: Vec<&web3d::Web3dSwitch> = run
        .switches
        .iter()
        .filter(|s| s.phi_before == web.phi_plus)
        .collect();
    assert!(maxima.len() >= 4, "{} maxima", maxima.len());
    for w in maxima.windows(2) {
        let grown = w[1].position[2] - w[0].position[2];
        assert!(
            (grown - gain).abs() < 1e-12,
            "grew {grown}, eq. (29) {gain}"
        );
    }
    // Within a swing the energy is the potential at the switch that began it with the new
    // posture: the spider's work at each switch is V(z_k, φ_after) − V(z_k, φ_before).
    let samples = &run.trajectory.samples;
    for (k, switch) in run.switches.iter().enumerate() {
        let end = run.switches.get(k + 1).map_or(f64::INFINITY, |s| s.t);
        let expected = web.potential(switch.position, switch.phi_after);
        for s in samples.iter().filter(|s| s.t > switch.t && s.t < end) {
            let e = web.energy(s.position, s.velocity, s.phi);
            assert!(
                (e / expected - 1.0).abs() < 1e-9,
                "t = {}: {e} vs {expected}",
                s.t
            );
        }
    }
    // The in-plane motion stays at rounding level: the three pulls cancel on the normal.
    let in_plane = run
        .trajectory
        .samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.position[0].hypot(s.position[1])));
    assert!(in_plane < 1e-12, "in-plane excursion {in_plane} m");
}

#[test]
fn damping_with_in_plane_motion_slides_with_the_balancing_posture() {
    // Damp from a large normal swing while the body also moves in the plane: at the
    // Filippov point the normal motion stops (v_n = 0, z fixed) and the body slides on
    // in the plane. With the anchors in the plane and no gravity the balancing posture is
    // asin(z/h) and stays so: the slide lasts to the end.
    let web = Web3dParams {
        strategy: Web3dStrategy::Damp,
        ..Web3dParams::paper()
    };
    let run = web3d::solve(
        &web,
        &Web3dInitial {
            position: [0.002, 0.0, 0.06],
            velocity: [0.0, 0.02, 0.0],
            phi: 0.0,
        },
        1.5,
        &tight(),
    );
    assert_eq!(run.trajectory.end, RunEnd::Completed);
    let slide = *run.slides.first().expect("no sliding");
    assert_eq!(slide.t_end, f64::INFINITY);
    let after: Vec<_> = run
        .trajectory
        .samples
        .iter()
        .filter(|s| s.t > slide.t_start)
        .collect();
    assert!(after.len() > 100);
    let z = after[0].position[2];
    assert!(z > 0.0 && z < web.leg_length * web.phi_plus.sin());
    let phi_star = (z / web.leg_length).asin();
    let mut in_plane_speed = 0.0f64;
    for s in &after {
        assert_eq!(s.position[2], z);
        assert_eq!(s.velocity[2], 0.0);
        assert!((s.phi - phi_star).abs() < 1e-12, "{} vs {phi_star}", s.phi);
        assert!(web.normal_force(s.position, s.velocity, s.phi).abs() < 1e-12);
        in_plane_speed = in_plane_speed.max(s.velocity[0].hypot(s.velocity[1]));
    }
    assert!(in_plane_speed > 1e-3, "the in-plane motion goes on");
    // With φ* fixed the in-plane motion is conservative.
    let energy: Vec<f64> = after
        .iter()
        .map(|s| web.energy(s.position, s.velocity, phi_star))
        .collect();
    assert!(analysis::drift(&energy) / energy[0] < 1e-9);
}

#[test]
fn a_purely_normal_damped_swing_on_the_paper_web_halts() {
    let web = Web3dParams {
        strategy: Web3dStrategy::Damp,
        ..Web3dParams::paper()
    };
    let run = web3d::solve(
        &web,
        &Web3dInitial {
            position: [0.0, 0.0, 0.09],
            velocity: [0.0; 3],
            phi: 0.0,
        },
        1.5,
        &tight(),
    );
    let RunEnd::Halted { t, position } = run.trajectory.end else {
        panic!("no halt: {:?}", run.trajectory.end)
    };
    // Every cycle removes 2h sin φ₊ (eq. 29): from 90 mm the halt lands in (0, h sin φ₊).
    assert!(position > 0.0 && position < web.leg_length * web.phi_plus.sin());
    assert!(t > 0.0 && t < 1.5);
    let last = run.trajectory.samples.last().unwrap();
    assert_eq!(last.velocity, [0.0; 3]);
    assert!((last.phi - (position / web.leg_length).asin()).abs() < 1e-12);
}

#[test]
fn rotating_a_regular_web_rotates_its_motion() {
    // The 3-gon is invariant under a turn by 2π/3 about n: the motion from the turned
    // initial state is the turned motion.
    let web = Web3dParams {
        phi_minus: 0.3,
        strategy: Web3dStrategy::None,
        ..Web3dParams::paper()
    };
    let (sin, cos) = (std::f64::consts::TAU / 3.0).sin_cos();
    let turn = |p: [f64; 3]| [cos * p[0] - sin * p[1], sin * p[0] + cos * p[1], p[2]];
    let x0 = [0.015, -0.03, 0.02];
    let v0 = [0.05, 0.1, -0.2];
    let a = web3d::solve(
        &web,
        &Web3dInitial {
            position: x0,
            velocity: v0,
            phi: 0.0,
        },
        1.0,
        &tight(),
    );
    let b = web3d::solve(
        &web,
        &Web3dInitial {
            position: turn(x0),
            velocity: turn(v0),
            phi: 0.0,
        },
        1.0,
        &tight(),
    );
    let mut worst = 0.0f64;
    for (p, q) in a.trajectory.samples.iter().zip(&b.trajectory.samples) {
        let r = turn(p.position);
        worst = worst.max(
            (0..3)
                .map(|i| (r[i] - q.position[i]).abs())
                .fold(0.0, f64::max),
        );
        assert_eq!(p.taut, q.taut);
    }
    eprintln!("rotated motion differs by {worst:.2e} m");
    assert!(worst < 1e-10, "rotated motion differs by {worst} m");
    assert_eq!(a.slack_events, b.slack_events);
}

#[test]
fn the_legs_shift_the_anchors_and_an_axial_anchor_has_no_in_plane_leg() {
    let web = Web3dParams::paper();
    let (x, phi) = ([0.01, 0.02, -0.005], 0.4);
    for j in 0..web.strand_count() {
        let u = web.leg_direction(j);
        assert!((u[0].hypot(u[1]) - 1.0).abs() < 1e-15 && u[2] == 0.0);
        let t = web.leg_tip(j, x, phi);
        let d = ((t[0] - x[0]).powi(2) + (t[1] - x[1]).powi(2) + (t[2] - x[2]).powi(2)).sqrt();
        assert!((d - web.leg_length).abs() < 1e-15, "the leg is rigid");
        // φ is the angle of the leg to the web plane, the tip below the body for φ > 0.
        assert!(((x[2] - t[2]) / web.leg_length - phi.sin()).abs() < 1e-15);
    }
    let axial = Web3dParams {
        anchors: vec![[0.0, 0.0, 0.3]],
        stiffness: vec![1.0],
        ..Web3dParams::paper()
    };
    assert_eq!(axial.leg_direction(0), [0.0; 3]);
    let t = axial.leg_tip(0, [0.0; 3], phi);
    assert_eq!([t[0], t[1]], [0.0, 0.0]);
    assert_eq!(web.taut_count([0.0, 0.0, 0.0], 0.0), 3);
    assert_eq!(web.posture(1.0), web.phi_plus);
    assert_eq!(web.posture(-1.0), web.phi_minus);
}

#[test]
fn with_gravity_the_sliding_posture_moves_and_the_slides_end() {
    // Gravity along −n: n·F = Σ_j (T_j/ℓ_j)(h sin φ − z) − mg, so the balancing posture
    // depends on the in-plane position and a fast in-plane motion (2 m/s, strands going
    // slack) drives φ* out of [φ₋, φ₊]: the body leaves the slide, swings, and slides again.
    let web = Web3dParams {
        strategy: Web3dStrategy::Damp,
        gravity: [0.0, 0.0, -9.81],
        ..Web3dParams::paper()
    };
    let run = web3d::solve(
        &web,
        &Web3dInitial {
            position: [0.0, 0.0, -0.03],
            velocity: [2.0, 0.0, 0.0],
            phi: 0.0,
        },
        2.0,
        &tight(),
    );
    assert_eq!(run.trajectory.end, RunEnd::Completed);
    let ended: Vec<_> = run.slides.iter().filter(|s| s.t_end.is_finite()).collect();
    assert!(ended.len() >= 5, "{} slides ended", ended.len());
    let (lo, hi) = (web.phi_minus, web.phi_plus);
    let mut postures = (f64::INFINITY, f64::NEG_INFINITY);
    for slide in &run.slides {
        let inside: Vec<_> = run
            .trajectory
            .samples
            .iter()
            .filter(|s| s.t > slide.t_start && s.t < slide.t_end)
            .collect();
        for s in &inside {
            assert_eq!(s.velocity[2], 0.0);
            assert_eq!(s.position[2], inside[0].position[2], "z held while sliding");
            assert!(s.phi >= lo && s.phi <= hi, "φ* = {} outside", s.phi);
            // The posture balances the normal force (bisection to rounding; forces ~1e-3 N).
            let f = web.normal_force(s.position, s.velocity, s.phi);
            assert!(f.abs() < 1e-15, "normal force {f} N at t = {}", s.t);
            postures = (postures.0.min(s.phi), postures.1.max(s.phi));
        }
        // Leaving the slide is a switch to the posture of the direction it leaves in.
        if slide.t_end.is_finite() {
            let switch = run
                .switches
                .iter()
                .find(|w| w.t == slide.t_end)
                .expect("a switch where the slide ends");
            assert!(switch.phi_after == lo || switch.phi_after == hi);
            assert!(
                (switch.phi_before - lo).abs() < 1e-12 || (switch.phi_before - hi).abs() < 1e-12
            );
        }
    }
    assert!(postures.1 - postures.0 > 0.1, "φ* moved over {postures:?}");
}

/// The sliding posture's closed form φ* = asin(z/h) (every anchor in the plane, no normal
/// load) is the bisection's root: the normal force vanishes there, and the bisection
/// between the two postures lands on it to rounding. With gravity along n the closed
/// form does not hold and is not used.
#[test]
fn the_sliding_posture_in_a_planar_web_is_asin_z_over_h() {
    let mut params = Web3dParams::paper();
    params.strategy = Web3dStrategy::Damp;
    params.anchors = Web3dParams::regular(
        100,
        params.mass,
        params.stiffness[0],
        params.natural_length,
        0.03,
        params.leg_length,
        params.phi_plus,
        params.phi_minus,
        Web3dStrategy::Damp,
    )
    .anchors;
    params.stiffness = vec![params.stiffness[0]; 100];
    let h = params.leg_length;
    let (lo, hi) = (
        params.phi_minus.min(params.phi_plus),
        params.phi_minus.max(params.phi_plus),
    );
    let mut checked = 0;
    for (x, y, z) in [(0.02, 0.05, 0.2), (0.0, 0.0, 0.5), (-0.03, 0.01, 0.1)] {
        let x = [x, y, z * h * lo.sin().max(hi.sin())];
        let v = [0.1, -0.2, 0.0];
        let Some(phi) = params.planar_balance(x, v) else {
            panic!("{x:?}: every anchor is in the plane")
        };
        assert!((phi - (x[2] / h).asin()).abs() == 0.0);
        if !(lo <= phi && phi <= hi) {
            continue;
        }
        checked += 1;
        let bisection = params.sliding_posture_bracketed(x, v);
        assert!(
            (params.sliding_posture(x, v) - bisection).abs() < 1e-14,
            "{x:?}"
        );
        let scale: f64 = params
            .web_force(x, params.phi_plus)
            .iter()
            .map(|f| f.abs())
            .sum();
        assert!(
            params.normal_force(x, v, phi).abs() < 1e-12 * scale,
            "{x:?}"
        );
    }
    assert!(checked >= 2, "the states lie between the two postures");
    params.gravity = [0.0, 0.0, -9.81];
    assert_eq!(params.planar_balance([0.0, 0.0, 0.001], [0.0; 3]), None);

    // With gravity along n there is no closed form: the root finder (regula falsi,
    // Illinois) must land where the normal force changes sign, to the last bits — the
    // neighbouring floats on either side have forces of opposite signs (or zero).
    let mut bracketed = 0;
    for (x, y, z) in [(0.02, 0.05, 0.2), (0.0, 0.0, 0.5), (-0.03, 0.01, 0.1)] {
        let x = [x, y, z * h * lo.sin().max(hi.sin())];
        let v = [0.1, -0.2, 0.0];
        let (fa, fb) = (params.normal_force(x, v, lo), params.normal_force(x, v, hi));
        if fa.signum() == fb.signum() {
            continue;
        }
        bracketed += 1;
        let phi = params.sliding_posture(x, v);
        assert!(lo <= phi && phi <= hi, "{x:?}: {phi} outside the postures");
        let below = params.normal_force(x, v, phi - 4.0 * f64::EPSILON * phi.abs().max(1.0));
        let above = params.normal_force(x, v, phi + 4.0 * f64::EPSILON * phi.abs().max(1.0));
        assert!(
            below == 0.0 || above == 0.0 || below.signum() != above.signum(),
            "{x:?}: no sign change of the normal force within 4 ulp of {phi}"
        );
    }
    assert!(
        bracketed >= 1,
        "a state with a Filippov point under gravity"
    );
}

#[test]
fn the_largest_strain_is_the_geometrys_prestrain_and_grows_along_the_normal() {
    use webdyn::model::web3d_strain::{largest_strain, largest_strain_along};
    use webdyn::trajectory::Web3dSample;
    let (l0, h) = (0.17, 0.025);
    for n in [3, 4, 6] {
        for a in [0.03, 0.07, 0.176] {
            let params = fixed_posture(n, a, 0.0);
            // At rest the anchors are ℓ₀ + a out and the leg tips h: ℓ = ℓ₀ + a − h.
            let x = params.linearise(0.0).equilibrium;
            let rest = largest_strain(&params, x, 0.0);
            assert!(
                (rest - (a - h) / l0).abs() < 1e-12,
                "N = {n}, a = {a}: {rest}"
            );
            // On the normal at height z with posture φ every strand has the same length
            // √((ℓ₀ + a − h cos φ)² + (z − h sin φ)²) (docs/web3d.md's leg tip).
            for (z, phi) in [(0.1, 0.0), (0.3, 30f64.to_radians()), (-0.2, 0.4)] {
                let expected = ((l0 + a - h * phi.cos()).hypot(z - h * phi.sin()) - l0) / l0;
                let got = largest_strain(&params, [0.0, 0.0, z], phi);
                assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
            }
            // Moving the body straight away from anchor 0 lengthens strand 0 by exactly d
            // and every other strand by less.
            let u = params.leg_direction(0);
            let d = 0.02;
            let off = [x[0] - d * u[0], x[1] - d * u[1], 0.0];
            assert!((largest_strain(&params, off, 0.0) - (a - h + d) / l0).abs() < 1e-12);
            // Over samples: the largest, each with its posture.
            let samples: Vec<Web3dSample> = [(0.1, 0.0), (0.3, 0.5), (0.05, 0.2)]
                .iter()
                .map(|&(z, phi)| Web3dSample {
                    t: 0.0,
                    position: [0.0, 0.0, z],
                    velocity: [0.0; 3],
                    phi,
                    taut: n,
                })
                .collect();
            let along = largest_strain_along(&params, &samples);
            assert_eq!(along, largest_strain(&params, [0.0, 0.0, 0.3], 0.5));
        }
    }
}
