//! §2.3/§3.3, in-plane vibration: eq. (16) for regular webs, Figure 5's box and loop
//! orbits, the first integral, and the one-sided strands.

use webdyn::analysis::{self, OrbitClass};
use webdyn::model::vibrate::{self, StrandWeb, VibrateInitial, Web};
use webdyn::ode::OdeSettings;

fn tight() -> OdeSettings {
    OdeSettings {
        rtol: 1e-12,
        atol: 1e-14,
        ..OdeSettings::default()
    }
}

fn paper_web(n: usize) -> StrandWeb {
    let p = StrandWeb::paper();
    StrandWeb::regular(n, p.mass, p.stiffness[0], p.natural_length, 0.03)
}

#[test]
fn the_three_string_web_is_eq_35() {
    let web = StrandWeb::paper();
    let p = 0.17 + 0.03;
    let s3 = 3f64.sqrt() / 2.0;
    let expected = [[p * s3, -0.5 * p], [-p * s3, -0.5 * p], [0.0, p]];
    for e in expected {
        assert!(
            web.anchors
                .iter()
                .any(|a| (a[0] - e[0]).abs() < 1e-15 && (a[1] - e[1]).abs() < 1e-15),
            "{e:?} missing"
        );
    }
    // The centre is an equilibrium with all strands taut at ℓ₀ + a.
    let [fx, fy] = web.force(0.0, 0.0);
    assert!(fx.abs() < 1e-15 && fy.abs() < 1e-15);
    assert_eq!(web.taut_count(0.0, 0.0), 3);
}

#[test]
fn eq_16_gives_the_small_oscillation_frequency_for_3_4_and_6_strings() {
    for n in [3, 4, 6] {
        let web = paper_web(n);
        let expected =
            StrandWeb::regular_frequency(n, web.mass, web.stiffness[0], web.natural_length, 0.03);
        for initial in [
            VibrateInitial {
                x: 1e-4,
                vx: 0.0,
                y: 0.0,
                vy: 0.0,
            },
            VibrateInitial {
                x: 0.0,
                vx: 0.0,
                y: 1e-4,
                vy: 0.0,
            },
        ] {
            let run = vibrate::solve(&Web::Strands(web.clone()), &initial, 1.0, &tight());
            let (q, v) = if initial.x != 0.0 {
                ("x", "vx")
            } else {
                ("y", "vy")
            };
            let points = analysis::turning_points(
                &run.times(),
                &run.column(q).unwrap(),
                &run.column(v).unwrap(),
            );
            let measured = analysis::frequency(&points).unwrap();
            assert!(
                (measured / expected - 1.0).abs() < 1e-5,
                "N = {n}, along {q}: {measured} Hz vs eq. (16) {expected} Hz"
            );
        }
    }
}

#[test]
fn figure_5a_is_a_box_orbit_and_5b_a_loop_orbit() {
    let web = Web::Strands(StrandWeb::paper());
    for (initial, class) in [
        (VibrateInitial::figure_5a(), OrbitClass::Box),
        (VibrateInitial::figure_5b(), OrbitClass::Loop),
    ] {
        let run = vibrate::solve(&web, &initial, 3.0, &tight());
        let c = |n: &str| run.column(n).unwrap();
        let (found, reversals) = analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"));
        assert_eq!(
            found, class,
            "{initial:?}: {reversals} reversals of the angular momentum"
        );
    }
}

#[test]
fn figure_5a_starts_beyond_a_so_strands_go_slack() {
    // §3.3: displacements within a leg-span (5 cm) exceed a = 3 cm, so not all strands stay
    // taut — the {·}₊ of eq. (15) matters.
    let run = vibrate::solve(
        &Web::Strands(StrandWeb::paper()),
        &VibrateInitial::figure_5a(),
        3.0,
        &tight(),
    );
    let taut = run.column("taut").unwrap();
    assert!(taut.iter().any(|t| *t < 3.0) && taut.contains(&3.0));
}

#[test]
fn energy_is_conserved_across_slack_transitions() {
    let web = Web::Strands(StrandWeb::paper());
    for initial in [VibrateInitial::figure_5a(), VibrateInitial::figure_5b()] {
        let run = vibrate::solve(&web, &initial, 3.0, &tight());
        let energy: Vec<f64> = run
            .samples
            .iter()
            .map(|s| web.energy(s.x, s.y, s.vx, s.vy))
            .collect();
        let drift = analysis::drift(&energy) / energy[0];
        // Measured 4.6e-11 for 5a at rtol 1e-12 over 33 cycles (docs/validation.md).
        assert!(drift < 1e-9, "{initial:?}: relative drift {drift}");
    }
}

#[test]
fn a_slack_strand_pulls_exactly_zero() {
    let web = StrandWeb::paper();
    // Towards the top anchor by more than a: the top strand is shorter than ℓ₀.
    let (x, y) = (0.0, 0.05);
    let top = web.anchors.iter().position(|a| a[1] > 0.0).unwrap();
    assert!(web.strand_length(top, x, y) < web.natural_length);
    assert_eq!(web.tension(top, x, y), 0.0);
    let only_taut: [f64; 2] = (0..3).filter(|&j| j != top).fold([0.0, 0.0], |acc, j| {
        let [zx, zy] = web.anchors[j];
        let l = web.strand_length(j, x, y);
        let t = web.tension(j, x, y);
        [acc[0] + t * (zx - x) / l, acc[1] + t * (zy - y) / l]
    });
    assert_eq!(web.force(x, y), only_taut);
}
