//! The engine's column of the table: its values for the claims it can speak to, from the
//! figure scenes the report runs with both solvers.

use super::table::Claim;
use crate::analysis;
use crate::model::shake::ShakeParams;
use crate::report::Runs;
use crate::trajectory::{RunEnd, ShakeSample, Trajectory, VibrateSample, WhirlSample};

/// The fourth maximum of the shake's displacement, from samples.
fn fourth_maximum(t: &Trajectory<ShakeSample>) -> Option<analysis::TurningPoint> {
    let points = analysis::turning_points(
        &t.times(),
        &t.column("x").unwrap_or_default(),
        &t.column("vx").unwrap_or_default(),
    );
    points.into_iter().filter(|p| p.maximum).nth(3)
}

/// Fill the engine column for the claims the engine can speak to: Figure 2's growth,
/// frequency and gain, the damping halt, Figure 4c's height and Figure 5's orbit classes.
pub fn add_engine_values(
    claims: &mut [Claim],
    params: &ShakeParams,
    pump: &Runs<ShakeSample>,
    damp: &Runs<ShakeSample>,
    whirls: &[Runs<WhirlSample>],
    vibrates: &[Runs<VibrateSample>],
) {
    let set = |claims: &mut [Claim], location: &str, statement_start: &str, value: String| {
        if let Some(c) = claims
            .iter_mut()
            .find(|c| c.location == location && c.statement.starts_with(statement_start))
        {
            c.engine = Some(value);
        }
    };
    if let Some(e) = &pump.engine
        && let Some(fourth) = fourth_maximum(e)
    {
        set(
            claims,
            "§3.1, Figure 2",
            "1 mm grows",
            format!("{:.2} mm", fourth.value * 1e3),
        );
        set(
            claims,
            "§3.1, Figure 2",
            "this takes",
            format!("{:.4} s", fourth.t),
        );
        set(
            claims,
            "§3.1, Figure 2",
            "frequency",
            format!("{:.3} Hz", 4.0 / fourth.t),
        );
        let gains = analysis::amplitude_per_cycle(&analysis::turning_points(
            &e.times(),
            &e.column("x").unwrap_or_default(),
            &e.column("vx").unwrap_or_default(),
        ));
        if let Some(g) = gains.first() {
            set(
                claims,
                "§3.1 eq. (29)",
                "amplitude grows",
                format!("{:.4} mm", g * 1e3),
            );
        }
    }
    if let Some(e) = &damp.engine
        && let RunEnd::Halted { t, position } = e.end
    {
        let inside = position > 0.0 && position < params.leg_length * params.phi_plus.sin();
        set(
            claims,
            "§3.1",
            "damping stops",
            format!(
                "halts at t = {t:.4} s, x = {:.3} mm{}",
                position * 1e3,
                if inside {
                    ""
                } else {
                    " (outside the interval)"
                }
            ),
        );
    }
    if let Some(c) = whirls.iter().find(|r| r.name == "fig4c")
        && let Some(e) = &c.engine
    {
        let z_max = e
            .samples
            .iter()
            .map(WhirlSample::z)
            .fold(f64::NEG_INFINITY, f64::max);
        set(
            claims,
            "§3.2, Figure 4c",
            "ω = 12",
            format!("max z = {z_max:.4} m"),
        );
    }
    for (name, location) in [("fig5a", "§3.3, Figure 5a"), ("fig5b", "§3.3, Figure 5b")] {
        if let Some(r) = vibrates.iter().find(|r| r.name == name)
            && let Some(e) = &r.engine
        {
            let c = |n: &str| e.column(n).unwrap_or_default();
            let (class, _) = analysis::orbit_class(&c("x"), &c("y"), &c("vx"), &c("vy"));
            set(claims, location, "a ", class.name().into());
        }
    }
}
