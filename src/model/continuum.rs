//! The web of infinitely many strands (§2.3, appendix A): strands from every point
//! Z = p(cos θ, sin θ) of a hoop of radius p = ℓ₀ + a to the body. The force is central;
//! we evaluate it three ways — the closed form through elliptic integrals (eqs. 41, 43),
//! direct quadrature of eq. (22), and the N-string sum of eq. (15) as N grows — and the
//! tests hold them to each other.
//!
//! The stiffness here is a density: k per radian of hoop, N/(m·rad). N strands of
//! stiffness 2πk/N tend to this web as N → ∞.

use std::f64::consts::PI;

/// A continuum web (appendix A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuumWeb {
    /// Spider mass m, kg.
    pub mass: f64,
    /// Stiffness density k, N/m per radian of hoop.
    pub stiffness: f64,
    /// Natural length ℓ₀ of every strand, m.
    pub natural_length: f64,
    /// Pre-stretch a of every strand with the body at the centre, m.
    pub stretch: f64,
}

/// Which evaluation of the continuum force to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceEvaluation {
    /// Eqs. (23) + (41) with elliptic integrals (the corrected (41), docs/paper-notes.md).
    ClosedForm,
    /// Adaptive quadrature of eq. (22).
    Quadrature,
}

impl ContinuumWeb {
    /// Eq. (36)'s mass, natural length and pre-stretch with k = 18π × 10⁻² N/m per radian.
    pub fn paper() -> Self {
        Self {
            mass: 0.2e-3,
            stiffness: 18.0 * PI * 1e-2,
            natural_length: 0.17,
            stretch: 0.03,
        }
    }

    /// Radius p = ℓ₀ + a of the hoop, m.
    pub fn hoop_radius(&self) -> f64 {
        self.natural_length + self.stretch
    }

    /// Eq. (21): the strands at hoop angle |θ| < ψ are slack with the body at radius r;
    /// ψ = 0 while all are taut (r ≤ a), rad.
    ///
    /// Eq. (21) reads cos ψ = (p² + r² − ℓ₀²)/(2pr); in that form p² − ℓ₀² cancels (at
    /// ℓ₀ = 10⁶ m only four digits of 2ℓ₀a survive, at 10¹⁸ m none). The same equation,
    /// |Z − X|² = (p − r)² + 4pr sin²(θ/2) = ℓ₀², gives
    /// sin²(ψ/2) = (r − a)(2ℓ₀ + a − r)/(4pr), every factor computed to full precision.
    pub fn slack_angle(&self, r: f64) -> f64 {
        let (a, l0) = (self.stretch, self.natural_length);
        if r <= a {
            return 0.0;
        }
        let p = self.hoop_radius();
        let half_sin_sq = (r - a) * (2.0 * l0 + a - r) / (4.0 * p * r);
        2.0 * half_sin_sq.clamp(0.0, 1.0).sqrt().asin()
    }

    /// Stretch |Z − X| − ℓ₀ of the strand at hoop angle θ with the body at radius r, m
    /// (negative where it is slack), and the strand's length |Z − X|, m.
    ///
    /// Computed as (|Z − X|² − ℓ₀²)/(|Z − X| + ℓ₀) with
    /// |Z − X|² − ℓ₀² = (a − r)(2ℓ₀ + a − r) + 4pr sin²(θ/2): the plain difference
    /// |Z − X| − ℓ₀ of two lengths of order ℓ₀ keeps only the digits of a/ℓ₀, and the
    /// quadratures of a web with ℓ₀ = 10⁶ m never met their tolerance on that noise
    /// (docs/reliability.md).
    fn strand_stretch(&self, r: f64, theta: f64) -> (f64, f64) {
        let (a, l0, p) = (self.stretch, self.natural_length, self.hoop_radius());
        let half_sin = (0.5 * theta).sin();
        let squared_excess = (a - r) * (2.0 * l0 + a - r) + 4.0 * p * r * half_sin * half_sin;
        let length = ((p - r) * (p - r) + 4.0 * p * r * half_sin * half_sin).sqrt();
        (squared_excess / (length + l0), length)
    }

    /// The largest tension k{|Z − X| − ℓ₀}₊ of the hoop with the body at radius r, N per
    /// radian of hoop (eq. 2 for the strands of appendix A): that of the strand opposite
    /// the body (hoop angle θ = π), the longest.
    pub fn largest_tension(&self, r: f64) -> f64 {
        let (stretch, _) = self.strand_stretch(r, PI);
        self.stiffness * stretch.max(0.0)
    }

    /// Taut fraction (π − ψ)/π of the hoop at radius r (the `taut` CSV column).
    pub fn taut_fraction(&self, r: f64) -> f64 {
        (PI - self.slack_angle(r)) / PI
    }

    /// Radial component of the force at radius r, N (negative: towards the centre).
    pub fn radial_force(&self, r: f64, evaluation: ForceEvaluation) -> f64 {
        if r <= 0.0 {
            return 0.0;
        }
        match evaluation {
            ForceEvaluation::Quadrature => self.radial_force_quadrature(r),
            // The elliptic modulus reaches 1 at r = p; outside the hoop use quadrature.
            ForceEvaluation::ClosedForm if r >= self.hoop_radius() * (1.0 - 1e-9) => {
                self.radial_force_quadrature(r)
            }
            // Where the closed form's terms cancel beyond CLOSED_FORM_MAX_ERROR (a hoop far
            // larger than the body's radius), the quadrature, whose integrand has no such
            // cancellation, gives the force to the solver's precision.
            ForceEvaluation::ClosedForm => match self.closed_form_with_error(r) {
                (force, error) if error <= CLOSED_FORM_MAX_ERROR => force,
                _ => self.radial_force_quadrature(r),
            },
        }
    }

    /// Eq. (23) with the integral in closed form, N:
    /// F = −2k((π − ψ)r + p sin ψ + I), and I from the corrected eq. (41):
    /// I = (ℓ₀/r)[(p − r)F(δ, s) − (p + r)E(δ, s) + 2pr sin θ/√(p² + r² − 2pr cos θ)] from ψ to π,
    /// s = 2√(pr)/(p + r) (eq. 42). At ψ = 0 this is eq. (43).
    pub fn radial_force_closed_form(&self, r: f64) -> f64 {
        self.closed_form_with_error(r).0
    }

    /// [`Self::radial_force_closed_form`] and a bound on its relative rounding error:
    /// a few ε times the sum of the magnitudes of its terms over the magnitude of the
    /// result. The terms are of order p·ℓ₀/r and the result of order r, so the form loses
    /// about (p/r)² ε: 10⁻¹⁴ for the paper's web at r = 4 cm, 10⁻⁷ at ℓ₀ = 10³ m and 10⁻¹
    /// at ℓ₀ = 10⁶ m, where the solver's steps shrank to nothing on the noise.
    fn closed_form_with_error(&self, r: f64) -> (f64, f64) {
        let (p, l0, k) = (self.hoop_radius(), self.natural_length, self.stiffness);
        let psi = self.slack_angle(r);
        let m = 4.0 * p * r / ((p + r) * (p + r));
        let complete_k = ellip::ellipk(m).unwrap_or(f64::NAN);
        let complete_e = ellip::ellipe(m).unwrap_or(f64::NAN);
        let mut bracket = (p - r) * complete_k - (p + r) * complete_e;
        let mut bracket_size = (p - r).abs() * complete_k + (p + r) * complete_e;
        if psi > 0.0 {
            // Lower limit θ = ψ, where p² + r² − 2pr cos ψ = ℓ₀²:
            // (p + r)²(1 − cos ψ)/(2ℓ₀²) = (p + r)² sin²(ψ/2)/ℓ₀².
            let half_sin = (0.5 * psi).sin();
            let sin_delta_sq = ((p + r) * half_sin / l0).powi(2).clamp(0.0, 1.0);
            let delta = sin_delta_sq.sqrt().asin();
            let incomplete_f = ellip::ellipf(delta, m).unwrap_or(f64::NAN);
            let incomplete_e = ellip::ellipeinc(delta, m).unwrap_or(f64::NAN);
            let edge = 2.0 * p * r * psi.sin() / l0;
            bracket -= (p - r) * incomplete_f - (p + r) * incomplete_e + edge;
            bracket_size += (p - r).abs() * incomplete_f + (p + r) * incomplete_e + edge;
        }
        let integral = l0 / r * bracket;
        let sum = (PI - psi) * r + p * psi.sin() + integral;
        let size = (PI - psi) * r + p * psi.sin() + l0 / r * bracket_size;
        (
            -2.0 * k * sum,
            CLOSED_FORM_ROUNDING * f64::EPSILON * size / sum.abs(),
        )
    }

    /// Eq. (22) by adaptive Simpson quadrature over the taut arc [ψ, π], N.
    pub fn radial_force_quadrature(&self, r: f64) -> f64 {
        let (p, k) = (self.hoop_radius(), self.stiffness);
        let psi = self.slack_angle(r);
        let integrand = |theta: f64| {
            let along = r - p * theta.cos();
            let (stretch, length) = self.strand_stretch(r, theta);
            // along·(1 − ℓ₀/|Z − X|), with the stretch computed without cancellation.
            along * stretch / length
        };
        -2.0 * k * adaptive_simpson(&integrand, psi, PI, 1e-14)
    }

    /// Eq. (15) for `n` strands of stiffness 2πk/n at hoop angles 2πj/n, with the body at
    /// (r, 0): the radial (x) component of the force, N.
    pub fn radial_force_strings(&self, r: f64, n: usize) -> f64 {
        let (p, l0) = (self.hoop_radius(), self.natural_length);
        let k_strand = 2.0 * PI * self.stiffness / n as f64;
        (1..=n)
            .map(|j| {
                let angle = 2.0 * PI * j as f64 / n as f64;
                let (zx, zy) = (p * angle.cos() - r, p * angle.sin());
                let length = zx.hypot(zy);
                super::strand_tension(k_strand, l0, length) * zx / length
            })
            .sum()
    }

    /// The force on the body at (x, y), N, from the closed form.
    pub fn force_vector(&self, x: f64, y: f64) -> [f64; 2] {
        let r = x.hypot(y);
        if r == 0.0 {
            return [0.0, 0.0];
        }
        let f = self.radial_force(r, ForceEvaluation::ClosedForm);
        [f * x / r, f * y / r]
    }

    /// Elastic energy ∫ ½k{|XZ| − ℓ₀}₊² dθ over the hoop at radius r, J (quadrature).
    pub fn potential(&self, r: f64) -> f64 {
        let psi = self.slack_angle(r);
        let integrand = |theta: f64| {
            let stretch = self.strand_stretch(r, theta).0.max(0.0);
            stretch * stretch
        };
        let k = self.stiffness;
        k * adaptive_simpson(&integrand, psi, PI, 1e-16)
    }

    /// The small-r stiffness F ≈ −κ r, N/m, from expanding eq. (43) with eq. (40):
    /// κ = 2πk(1 − ℓ₀/(2p)). This agrees with eq. (37)'s A = κ/m; eq. (44) as printed,
    /// 2k(π − ℓ₀/(2p)), lacks a factor π on its second term (docs/paper-notes.md).
    pub fn small_r_stiffness(&self) -> f64 {
        2.0 * PI * self.stiffness * (1.0 - self.natural_length / (2.0 * self.hoop_radius()))
    }

    /// Eq. (44) as printed: 2k(π − ℓ₀/(2p)), N/m.
    pub fn paper_small_r_stiffness(&self) -> f64 {
        2.0 * self.stiffness * (PI - self.natural_length / (2.0 * self.hoop_radius()))
    }

    /// Angular frequency of small radial oscillations, rad/s: 2π × [`Self::radial_frequency`]
    /// (what a run's length is checked against, docs/reliability.md).
    pub fn fastest_frequency(&self) -> f64 {
        std::f64::consts::TAU * self.radial_frequency()
    }

    /// Eq. (37): A = κ/m, 1/s².
    pub fn small_r_rate(&self) -> f64 {
        self.small_r_stiffness() / self.mass
    }

    /// Frequency of small radial oscillations about the circular orbit of eq. (38), Hz:
    /// V''(r*) = 4A, so f = (1/2π)√(4A) = √A/π, independent of the angular momentum.
    /// The paper prints (1/2π)√(2A) (docs/paper-notes.md).
    pub fn radial_frequency(&self) -> f64 {
        (4.0 * self.small_r_rate()).sqrt() / (2.0 * PI)
    }
}

/// Adaptive Simpson quadrature of `f` over [a, b] to absolute tolerance `tol`, or to the
/// rounding level of the integral where `tol` is below it.
///
/// Bounded work: a panel is accepted once its Richardson correction is within `tol` or
/// within [`RELATIVE_FLOOR`] of the panel's own magnitude (no f64 sum can do better, and
/// an absolute 1e-16 on an integral of order 10⁶ could never be met), when it is not
/// finite, or at [`MAX_DEPTH`] halvings; after [`MAX_EVALUATIONS`] evaluations every
/// remaining panel is accepted as it is; and a Ctrl-C/SIGTERM ([`crate::interrupt`])
/// ends the refinement the same way.
pub fn adaptive_simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let (fa, fm, fb) = (f(a), f(0.5 * (a + b)), f(b));
    let mut budget = MAX_EVALUATIONS;
    simpson_panel(f, Panel { a, b, fa, fm, fb }, tol, MAX_DEPTH, &mut budget)
}

/// Largest relative rounding error of the closed form (eqs. 41, 43) that the continuum
/// force accepts; beyond it the force is the quadrature of eq. (22). The adaptive solver
/// keeps its steps where the force's noise is below its rtol (an error estimate of order
/// h·noise·|a| against rtol·|v|), so 10⁻¹² leaves two decades below the default rtol
/// (10⁻¹⁰); the paper's web reaches it only within 7.5 mm of the centre.
pub const CLOSED_FORM_MAX_ERROR: f64 = 1e-12;

/// Units of rounding per term in the closed form's error estimate: each term is a
/// product of a few correctly rounded factors and an elliptic integral good to a few ε.
const CLOSED_FORM_ROUNDING: f64 = 4.0;

/// Relative accuracy below which [`adaptive_simpson`] does not refine: a few ulps
/// (8 ε ≈ 1.8e-15), the rounding of a five-point Simpson sum.
pub const RELATIVE_FLOOR: f64 = 8.0 * f64::EPSILON;

/// Most halvings of a panel in [`adaptive_simpson`]: 2⁻³⁰ of the interval is below the
/// spacing of f64 near π for the widest interval used, [0, π].
pub const MAX_DEPTH: u32 = 30;

/// Most integrand evaluations of one [`adaptive_simpson`] call (≈ 0.1 s): the smooth
/// integrands here converge in ~10³; only an integrand the tolerance cannot be met for
/// (a kink at 1e-16, overflow) comes near it.
pub const MAX_EVALUATIONS: usize = 1 << 20;

/// An interval with its end and mid values, for [`adaptive_simpson`].
#[derive(Clone, Copy)]
struct Panel {
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
}

impl Panel {
    fn simpson(&self) -> f64 {
        (self.b - self.a) / 6.0 * (self.fa + 4.0 * self.fm + self.fb)
    }
}

fn simpson_panel(
    f: &dyn Fn(f64) -> f64,
    p: Panel,
    tol: f64,
    depth: u32,
    budget: &mut usize,
) -> f64 {
    let m = 0.5 * (p.a + p.b);
    let left = Panel {
        a: p.a,
        b: m,
        fa: p.fa,
        fm: f(0.5 * (p.a + m)),
        fb: p.fm,
    };
    let right = Panel {
        a: m,
        b: p.b,
        fa: p.fm,
        fm: f(0.5 * (m + p.b)),
        fb: p.fb,
    };
    let (l, r) = (left.simpson(), right.simpson());
    let delta = l + r - p.simpson();
    *budget = budget.saturating_sub(2);
    let floor = RELATIVE_FLOOR * (l.abs() + r.abs());
    // Richardson: the two halves are 16× more accurate than the whole.
    if depth == 0
        || !delta.is_finite()
        || delta.abs() <= 15.0 * tol.max(floor)
        || *budget == 0
        || crate::interrupt::requested()
    {
        return l + r + delta / 15.0;
    }
    simpson_panel(f, left, 0.5 * tol, depth - 1, budget)
        + simpson_panel(f, right, 0.5 * tol, depth - 1, budget)
}

/// Which written form of the appendix's integral I (the last term of eq. 23) to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegralForm {
    /// Eq. (23)'s own term: I = −ℓ₀ ∫ (r − p cos θ)/√D dθ, D = p² + r² − 2pr cos θ.
    Definition,
    /// The first equality before eq. (39) as printed: (ℓ₀/2r) ∫ (2r² − 2rp cos θ)/√D dθ.
    PrintedFirstEquality,
    /// Eq. (39) as printed: (ℓ₀/2r)[(p² − r²)∫D^{−1/2} dθ + ∫√D dθ].
    Printed39,
    /// Eq. (39) corrected: (ℓ₀/2r)[(p² − r²)∫D^{−1/2} dθ − ∫√D dθ] (docs/paper-notes.md).
    Corrected39,
}

impl ContinuumWeb {
    /// The appendix's integral I over the taut arc [ψ, π] at radius r, in the chosen written
    /// form, by adaptive quadrature, N/(m·rad)/k units of m (I enters F = −2k(… + I)).
    pub fn appendix_integral(&self, r: f64, form: IntegralForm) -> f64 {
        let (p, l0) = (self.hoop_radius(), self.natural_length);
        let psi = self.slack_angle(r);
        let d = |theta: f64| p * p + r * r - 2.0 * r * p * theta.cos();
        let q = |f: &dyn Fn(f64) -> f64| adaptive_simpson(f, psi, PI, 1e-15);
        match form {
            IntegralForm::Definition => q(&|th| -l0 * (r - p * th.cos()) / d(th).sqrt()),
            IntegralForm::PrintedFirstEquality => {
                q(&|th| l0 / (2.0 * r) * (2.0 * r * r - 2.0 * r * p * th.cos()) / d(th).sqrt())
            }
            IntegralForm::Printed39 | IntegralForm::Corrected39 => {
                let first = q(&|th| 1.0 / d(th).sqrt());
                let second = q(&|th| d(th).sqrt());
                let sign = if form == IntegralForm::Printed39 {
                    1.0
                } else {
                    -1.0
                };
                l0 / (2.0 * r) * ((p * p - r * r) * first + sign * second)
            }
        }
    }

    /// Gradshteyn & Ryzhik 2.571.5 and 2.576.2 as quoted in the appendix, with A = p² + r²,
    /// B = 2pr: the definite integrals (∫D^{−1/2} dθ, ∫√D dθ) over [from, to] ⊂ [0, π] from
    /// the antiderivatives 2F(δ, R)/√(A + B) and 2√(A + B)E(δ, R) − 2B sin θ/√(A − B cos θ),
    /// δ = asin √((A + B)(1 − cos θ)/(2(A − B cos θ))), R² = 2B/(A + B) = s² (eq. 42).
    pub fn gradshteyn_ryzhik(&self, r: f64, from: f64, to: f64) -> (f64, f64) {
        let p = self.hoop_radius();
        let (a, b) = (p * p + r * r, 2.0 * p * r);
        let m = 2.0 * b / (a + b);
        let delta = |theta: f64| {
            ((a + b) * (1.0 - theta.cos()) / (2.0 * (a - b * theta.cos())))
                .clamp(0.0, 1.0)
                .sqrt()
                .asin()
        };
        let first =
            |theta: f64| 2.0 / (a + b).sqrt() * ellip::ellipf(delta(theta), m).unwrap_or(f64::NAN);
        let second = |theta: f64| {
            2.0 * (a + b).sqrt() * ellip::ellipeinc(delta(theta), m).unwrap_or(f64::NAN)
                - 2.0 * b * theta.sin() / (a - b * theta.cos()).sqrt()
        };
        (first(to) - first(from), second(to) - second(from))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// ∫₀^π A sin θ dθ = 2A. At A = 10⁶ an absolute tolerance of 1e-16 is 10⁻²² relative,
    /// unreachable in f64: the relative floor accepts the rounding-level answer after a
    /// bounded number of evaluations instead of refining to depth 40 (2⁴⁰ evaluations).
    #[test]
    fn unreachable_tolerance_ends_at_rounding_level() {
        let calls = Cell::new(0usize);
        let a = 1e6;
        let f = |t: f64| {
            calls.set(calls.get() + 1);
            a * t.sin()
        };
        let value = adaptive_simpson(&f, 0.0, PI, 1e-16);
        assert!((value - 2.0 * a).abs() <= 1e-9 * 2.0 * a, "{value}");
        assert!(calls.get() <= MAX_EVALUATIONS + 3, "{} calls", calls.get());
    }

    /// The closed form's error estimate is an upper bound on its distance from the
    /// quadrature (good to ~1e-14 here) wherever it is accepted, and it sends the paper's
    /// web to the quadrature only within 7.5 mm of the centre.
    #[test]
    fn the_closed_form_is_used_only_where_its_error_estimate_allows() {
        let web = ContinuumWeb::paper();
        for r in [
            1e-3, 0.005, 0.0075, 0.01, 0.02, 0.0299, 0.0301, 0.05, 0.1, 0.19,
        ] {
            let (closed, error) = web.closed_form_with_error(r);
            let quadrature = web.radial_force_quadrature(r);
            let actual = (closed / quadrature - 1.0).abs();
            assert!(
                actual <= error + 1e-13,
                "r = {r}: error {actual:e} > estimate {error:e}"
            );
            assert_eq!(
                error <= CLOSED_FORM_MAX_ERROR,
                r >= 0.0075,
                "r = {r}: {error:e}"
            );
        }
    }

    /// A non-finite integrand ends at once with a non-finite value (no refinement can
    /// make NaN converge), and a kinked one stays within the evaluation budget.
    #[test]
    fn non_finite_and_kinked_integrands_end() {
        let calls = Cell::new(0usize);
        let nan = |_: f64| {
            calls.set(calls.get() + 1);
            f64::NAN
        };
        assert!(adaptive_simpson(&nan, 0.0, 1.0, 1e-16).is_nan());
        assert!(calls.get() < 10, "{} calls", calls.get());
        calls.set(0);
        let kink = |t: f64| {
            calls.set(calls.get() + 1);
            (t - 1.0 / 3.0).max(0.0).powi(2) * 1e300
        };
        let value = adaptive_simpson(&kink, 0.0, 1.0, 1e-16);
        let exact = 1e300 * (2.0f64 / 3.0).powi(3) / 3.0;
        assert!((value - exact).abs() <= 1e-9 * exact, "{value} vs {exact}");
        assert!(calls.get() <= MAX_EVALUATIONS + 3);
    }
}
