//! The ODE's accuracy against its tolerance, for docs/validation.md: for each figure scene,
//! the largest position error over the run against a reference at rtol = 1e-13, at
//! rtol = 1e-6 … 1e-12. Run: `cargo run --release --example ode_tolerance_study`.

use std::path::Path;
use webdyn::analysis;
use webdyn::model::{shake, vibrate, whirl};
use webdyn::ode::OdeSettings;
use webdyn::scene::{self, Overrides};

fn settings(rtol: f64) -> OdeSettings {
    OdeSettings {
        rtol,
        atol: rtol * 1e-2,
        ..OdeSettings::default()
    }
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let tolerances = [1e-6, 1e-8, 1e-10, 1e-12];
    println!(
        "| scene | {} |",
        tolerances.map(|t| format!("rtol {t:e}")).join(" | ")
    );
    println!("|---|{}", "---|".repeat(tolerances.len()));
    for name in ["fig2-pump", "fig2-damp"] {
        let s = scene::load_shake(
            Some(&dir.join(format!("{name}.toml"))),
            &Overrides::default(),
        )
        .unwrap();
        let reference =
            shake::solve(&s.params, &s.initial, s.run.t_end, &settings(1e-13)).trajectory;
        let row = tolerances.map(|t| {
            let run = shake::solve(&s.params, &s.initial, s.run.t_end, &settings(t)).trajectory;
            format!(
                "{:.1e} m",
                analysis::agreement(&run, &reference).max_position_error
            )
        });
        println!("| {name} | {} |", row.join(" | "));
    }
    for name in ["fig4a", "fig4b", "fig4c"] {
        let s = scene::load_whirl(
            Some(&dir.join(format!("{name}.toml"))),
            &Overrides::default(),
        )
        .unwrap();
        let f = whirl::Formulation::Cartesian;
        let reference = whirl::solve(&s.params, &s.initial, s.run.t_end, &settings(1e-13), f);
        let row = tolerances.map(|t| {
            let run = whirl::solve(&s.params, &s.initial, s.run.t_end, &settings(t), f);
            format!(
                "{:.1e} m",
                analysis::agreement(&run, &reference).max_position_error
            )
        });
        println!("| {name} | {} |", row.join(" | "));
    }
    for name in ["fig5a", "fig5b", "continuum"] {
        let s = scene::load_vibrate(
            Some(&dir.join(format!("{name}.toml"))),
            &Overrides::default(),
        )
        .unwrap();
        let reference = vibrate::solve(&s.web, &s.initial, s.run.t_end, &settings(1e-13));
        let row = tolerances.map(|t| {
            let run = vibrate::solve(&s.web, &s.initial, s.run.t_end, &settings(t));
            format!(
                "{:.1e} m",
                analysis::agreement(&run, &reference).max_position_error
            )
        });
        println!("| {name} | {} |", row.join(" | "));
    }
}
