//! The paper's radial webs as `network` scenes (issue 19, item 2's last bullet): §2.2's
//! strand (`web = "strand"`, the `shake` motion's web), eq. (35)'s three strings
//! (`three_strings`, `vibrate`'s) and N regular strands (`strands`, `strands = N`: `vibrate`'s
//! and `web3d`'s regular N-gon), each a massless thread of one segment per strand, the spider
//! a point mass at the hub or, with `spider = "legs"`, web3d's rigid body on legs of length h
//! gripping the strands' ends (`model::network::radial`).

use crate::model::network::dynamics::Postures;
use crate::model::network::radial::{self, Legs, RadialWeb};
use crate::model::network::{Spider, WebError};
use crate::model::paper;
use crate::model::shake::ShakeParams;
use crate::model::vibrate::StrandWeb;

/// Which of the paper's radial webs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RadialKind {
    /// §2.2's strand: two strings from (0, ±z₀, 0), eqs. (25)–(27) ([`ShakeParams::paper`]).
    Strand,
    /// A regular N-gon of strands with eq. (36)'s values ([`StrandWeb::regular`]; eq. 35 for
    /// N = 3).
    Regular(usize),
}

/// The default leg length on a radial web, m: eq. (25)'s h = 25 mm (the shake's and web3d's).
pub const RADIAL_LEG_LENGTH: f64 = paper::SHAKE_LEG_LENGTH;

/// The web of `kind` with a spider of `mass` (kg): a point mass at the hub, or on legs of
/// length h (m) at `postures`' φ₋ (translating, web3d's body).
pub fn radial_scene_web(
    kind: RadialKind,
    mass: f64,
    legs: Option<(f64, &Postures)>,
) -> Result<RadialWeb, WebError> {
    let legs = legs.map(|(length, p)| Legs {
        length,
        posture: p.phi_minus,
        inertia: None,
    });
    let mut web = match kind {
        RadialKind::Strand => radial::strand(&ShakeParams::paper(), legs)?,
        RadialKind::Regular(n) => radial::strands(
            &StrandWeb::regular(
                n,
                paper::VIBRATE_MASS,
                paper::VIBRATE_STIFFNESS,
                paper::VIBRATE_NATURAL_LENGTH,
                paper::PRESTRETCH,
            ),
            legs,
        )?,
    };
    match &mut web.spider {
        Spider::PointMass { mass: m, .. } => *m = mass,
        Spider::Rigid(body) => body.mass = mass,
    }
    Ok(web)
}

/// The largest leg length a radial web of `kind` accepts, m (exclusive): with the legs in the
/// plane (φ = 0) every strand must stay taut with the body at the centre, so h is below the
/// strands' stretch there — z₀ − ℓ₀ for §2.2's strand (the shake's check z₀ − h cos φ > ℓ₀),
/// eq. (36)'s pre-stretch a for the N-gon.
pub fn max_leg_length(kind: RadialKind) -> f64 {
    match kind {
        RadialKind::Strand => {
            let p = ShakeParams::paper();
            p.anchor_height - p.natural_length
        }
        RadialKind::Regular(_) => paper::PRESTRETCH,
    }
}
