//! Engine vs ODE on in-plane vibration (§3.3, Figure 5) and the small-oscillation
//! frequency (16). Tolerances from `examples/convergence.rs` (docs/validation.md).

use std::path::Path;
use webdyn::analysis::{self, OrbitClass};
use webdyn::engine::{EngineSettings, defaults, vibrate};
use webdyn::model::vibrate::{self as model, StrandWeb, VibrateInitial, Web};
use webdyn::ode::OdeSettings;
use webdyn::scene::{self, Overrides, VibrateScene};
use webdyn::trajectory::{Trajectory, VibrateSample};

fn load(file: &str) -> (VibrateScene, StrandWeb) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(file);
    let scene = scene::load_vibrate(Some(&path), &Overrides::default()).unwrap();
    let Web::Strands(web) = scene.web.clone() else {
        panic!("{file} is not a strand web")
    };
    (scene, web)
}

fn class(t: &Trajectory<VibrateSample>) -> OrbitClass {
    let c = |n: &str| t.column(n).unwrap();
    analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy")).0
}

fn first_second(t: &Trajectory<VibrateSample>) -> Trajectory<VibrateSample> {
    Trajectory {
        samples: t
            .samples
            .iter()
            .filter(|s| s.t <= 1.0 + 1e-9)
            .cloned()
            .collect(),
        ..t.clone()
    }
}

#[test]
fn figure_5_engine_follows_the_ode_for_a_second_and_keeps_its_orbit_class() {
    // Bounds: about three times the study's 3.5e-5 m (5a) and 1.7e-5 m (5b).
    for (file, bound, expected) in [
        ("fig5a.toml", 1e-4, OrbitClass::Box),
        ("fig5b.toml", 5e-5, OrbitClass::Loop),
    ] {
        let (scene, web) = load(file);
        let settings = OdeSettings {
            rtol: 1e-12,
            atol: 1e-14,
            ..scene.run.ode()
        };
        let ode = model::solve(&scene.web, &scene.initial, scene.run.t_end, &settings);
        let e = vibrate::run(
            &web,
            &scene.initial,
            scene.run.t_end,
            scene.run.sample_dt,
            &EngineSettings::new(defaults::VIBRATE_DT),
        );
        let a = analysis::agreement(&first_second(&ode), &first_second(&e.trajectory));
        assert!(
            a.max_position_error < bound,
            "{file}: error {:e} m",
            a.max_position_error
        );
        assert_eq!(class(&ode), expected, "{file}: ODE orbit class");
        assert_eq!(class(&e.trajectory), expected, "{file}: engine orbit class");
        // The taut-strand count agrees wherever the positions do.
        let differ = ode
            .samples
            .iter()
            .zip(&e.trajectory.samples)
            .take(1001)
            .filter(|(o, g)| o.taut != g.taut)
            .count();
        assert!(
            differ <= 5,
            "{file}: taut count differs at {differ} samples"
        );
    }
}

#[test]
fn small_oscillations_have_the_eq16_frequency_for_3_4_and_6_strands() {
    let (m, k, l0, a) = (0.2e-3, 18.0 * std::f64::consts::PI * 1e-2, 0.17, 0.03);
    for n in [3, 4, 6] {
        let web = StrandWeb::regular(n, m, k, l0, a);
        // 0.1 mm from the centre: the nonlinear correction is ~(1e-4/0.2)² ≈ 3e-7.
        let initial = VibrateInitial {
            x: 1e-4,
            vx: 0.0,
            y: 0.0,
            vy: 0.0,
        };
        let e = vibrate::run(
            &web,
            &initial,
            2.0,
            1e-3,
            &EngineSettings::new(defaults::VIBRATE_DT),
        );
        let t = &e.trajectory;
        let f = analysis::frequency(&analysis::turning_points(
            &t.times(),
            &t.column("x").unwrap(),
            &t.column("vx").unwrap(),
        ))
        .unwrap();
        let expected = StrandWeb::regular_frequency(n, m, k, l0, a);
        // Study: relative errors 1.3e-5, 1.7e-5, 2.5e-5 at the default step.
        assert!(
            (f - expected).abs() / expected < 1e-4,
            "N = {n}: {f} Hz vs eq. (16) {expected} Hz"
        );
    }
}
