//! The `[network.silk.<kind>]` tables: the silk of each thread kind of a scene's web (issue
//! 19: "optional per kind: a nonlinear silk law given as a stress–strain curve (points,
//! interpolated) with a cross-section, a breaking strain, Kelvin–Voigt internal damping, air
//! drag per unit length"). The model's [`Silk`] is the meaning; this is its reading and its
//! refusals (file, key, allowed range).
//!
//! ```toml
//! [network.silk.spiral]
//! strain = [0.0, 0.5, 2.0]        # ε, from 0, increasing
//! stress_pa = [0.0, 1.5e6, 9e6]   # σ(ε), Pa, from 0, increasing (with area_m2)
//! area_m2 = 7.07e-12              # the cross-section the stress acts on
//! breaking_strain = 2.7           # the segment breaks past it during a run
//! damping_n_s = 1e-7              # Kelvin–Voigt c: viscous tension c ε̇
//! drag_n_s_m2 = 6e-5              # air drag per unit length, linear in the velocity
//! ```

use super::super::SceneError;
use super::super::check::Checker;
use crate::model::network::{Silk, SilkLaw, StressStrain, ThreadKind};
use serde::Deserialize;
use std::collections::BTreeMap;

/// One kind's table as written.
#[derive(Debug, Default, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(in crate::scene) struct RawSilk {
    strain: Option<Vec<f64>>,
    stress_pa: Option<Vec<f64>>,
    area_m2: Option<f64>,
    breaking_strain: Option<f64>,
    damping_n_s: Option<f64>,
    drag_n_s_m2: Option<f64>,
}

/// Read every kind's silk, refusing kinds the web does not have (`kinds`, its kinds) and
/// values out of range, each naming `network.silk.<kind>.<key>`.
pub(in crate::scene) fn read_silks(
    c: &Checker,
    raw: &BTreeMap<String, RawSilk>,
    kinds: &[ThreadKind],
) -> Result<BTreeMap<ThreadKind, Silk>, SceneError> {
    let mut out = BTreeMap::new();
    for (name, r) in raw {
        let kind = ThreadKind::from_name(name);
        let key = |k: &str| format!("network.silk.{name}.{k}");
        if !kinds.contains(&kind) {
            let known: Vec<&str> = kinds.iter().map(ThreadKind::name).collect();
            return Err(c.error(
                &format!("network.silk.{name}"),
                format!(
                    "this web has no thread of kind \"{name}\"; its kinds are {}",
                    known.join(", ")
                ),
            ));
        }
        let law = match (&r.strain, &r.stress_pa, r.area_m2) {
            (None, None, None) => SilkLaw::Linear,
            (Some(strain), Some(stress), Some(_)) => {
                let area = c.positive(&key("area_m2"), r.area_m2, 1.0)?;
                let curve = StressStrain {
                    strain: strain.clone(),
                    stress: stress.clone(),
                    area,
                };
                curve.check().map_err(|why| {
                    c.error(
                        &key("stress_pa"),
                        format!(
                            "{why}; expected at least two points (strain, stress_pa) from (0, 0), both strictly increasing, and area_m2 > 0"
                        ),
                    )
                })?;
                SilkLaw::Curve(curve)
            }
            _ => {
                return Err(c.error(
                    &key("strain"),
                    "a stress–strain curve needs all three of strain, stress_pa (Pa) and area_m2 (m²); give none for eq. (2)'s linear law with the thread's EA"
                        .into(),
                ));
            }
        };
        let breaking_strain = match r.breaking_strain {
            None => None,
            Some(_) => Some(c.number(
                &key("breaking_strain"),
                r.breaking_strain,
                1.0,
                "(0, ∞) (dimensionless strain)",
                |v| v > 0.0,
            )?),
        };
        let damping = c.number(
            &key("damping_n_s"),
            r.damping_n_s,
            0.0,
            "[0, ∞) N·s",
            |v| v >= 0.0,
        )?;
        let drag = c.number(
            &key("drag_n_s_m2"),
            r.drag_n_s_m2,
            0.0,
            "[0, ∞) N·s/m²",
            |v| v >= 0.0,
        )?;
        let silk = Silk {
            law,
            breaking_strain,
            damping,
            drag,
        };
        silk.check()
            .map_err(|why| c.error(&format!("network.silk.{name}"), why))?;
        out.insert(kind, silk);
    }
    Ok(out)
}
