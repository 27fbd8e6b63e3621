//! The controller's turning point, located within the step that sensed it (the shake's,
//! §3.1, and the 3D web's on its normal component). The controller senses the velocity
//! change sign at the end of a step; the crossing was δ = v/a earlier, and the switch of
//! posture takes effect from there: the state is moved back to the turning point, and the
//! step's end corrected as if the new force had acted over the last δ. Without this,
//! switching late by up to one step shifts every later swing in time — an O(dt) position
//! error (docs/validation.md).

use std::ops::{Add, Mul, Sub};

/// How long before the step's end, s, the velocity component `v` (m/s) under the constant
/// acceleration component `a` (m/s²) crossed zero: δ = v/a, kept within [0, `dt`]; 0
/// without acceleration.
pub fn delay(v: f64, a: f64, dt: f64) -> f64 {
    if a != 0.0 {
        (v / a).clamp(0.0, dt)
    } else {
        0.0
    }
}

/// Position and velocity `delay` before the step's end, from those at its end (`x`, m;
/// `v`, m/s) under the step's constant acceleration `a`, m/s²: x − vδ + ½aδ², v − aδ.
pub fn back<V>(x: V, v: V, a: V, delay: f64) -> (V, V)
where
    V: Copy + Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>,
{
    (x - v * delay + a * (0.5 * delay * delay), v - a * delay)
}

/// Position and velocity at the step's end had the acceleration been `a_new` instead of
/// `a_old` (m/s²) over its last `delay`, s: x + ½Δa δ², v + Δa δ.
pub fn switched<V>(x: V, v: V, a_old: V, a_new: V, delay: f64) -> (V, V)
where
    V: Copy + Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>,
{
    let dv = (a_new - a_old) * delay;
    (x + dv * (0.5 * delay), v + dv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn going_back_to_the_turning_point_finds_zero_velocity_and_the_path_it_came_along() {
        // Uniform deceleration from rest at t = 0: x = ½at², v = at with a = −2, so the
        // state at t = 0.3 is x = −0.09, v = −0.6, and the turning point is 0.3 back.
        let (a, t) = (-2.0, 0.3);
        let (x, v) = (0.5 * a * t * t, a * t);
        let d = delay(v, a, 1.0);
        assert!((d - t).abs() < 1e-15);
        let (x0, v0) = back(x, v, a, d);
        assert!(x0.abs() < 1e-15 && v0.abs() < 1e-15);
        // Kept within the step, and none without acceleration.
        assert_eq!(delay(v, a, 0.1), 0.1);
        assert_eq!(delay(1.0, 0.0, 0.1), 0.0);
        // Had the acceleration been a_new from the turning point: the exact state then.
        let a_new = 5.0;
        let (x1, v1) = switched(x, v, a, a_new, d);
        assert!((x1 - 0.5 * a_new * t * t).abs() < 1e-15);
        assert!((v1 - a_new * t).abs() < 1e-15);
    }
}
