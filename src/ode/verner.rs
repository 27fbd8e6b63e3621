//! The method: the Verner 9(8) tableau of `differential-equations` (`rkv989e`) in the
//! sparse form the stepper's loops use, and the dense output of one accepted step as a
//! polynomial with vector coefficients (why: the module doc of `ode`).

use super::State;
use differential_equations::tableau::ButcherTableau;
use std::sync::OnceLock;

/// The Verner 9(8) "efficient" pair of `differential-equations` (`rkv989e`): 16 stages,
/// 10 more for the ninth-order interpolant. Kept in the sparse form the loops below use.
pub(super) struct Tableau {
    /// Nodes c_i of all 26 stages.
    pub(super) c: [f64; ALL_STAGES],
    /// Nonzero a_ij of each stage as (j, a_ij), j increasing (the crate's summation order).
    pub(super) a: Vec<Vec<(usize, f64)>>,
    /// Nonzero weights of the ninth-order solution, (i, b_i).
    pub(super) b: Vec<(usize, f64)>,
    /// Nonzero weights of the embedded eighth-order solution, (i, b̂_i).
    pub(super) bh: Vec<(usize, f64)>,
    /// Interpolant: y(t_prev + s h) = y_prev + h Σ_p s^(p+1) Σ_i bi_ip k_i, with the
    /// nonzero bi_ip of each power p as (i, bi_ip).
    pub(super) bi: Vec<Vec<(usize, f64)>>,
}

pub(super) const STAGES: usize = 16;
pub(super) const ALL_STAGES: usize = 26;
/// Order of the method and degree of its interpolant.
pub(super) const DEGREE: usize = 9;

pub(super) fn tableau() -> &'static Tableau {
    static TABLEAU: OnceLock<Tableau> = OnceLock::new();
    TABLEAU.get_or_init(|| {
        let t = ButcherTableau::<f64, STAGES, ALL_STAGES>::rkv989e();
        let nonzero = |row: &[f64]| -> Vec<(usize, f64)> {
            row.iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(j, v)| (j, *v))
                .collect()
        };
        let bi = t.bi.expect("rkv989e has an interpolant");
        Tableau {
            c: t.c,
            a: (0..ALL_STAGES).map(|i| nonzero(&t.a[i][..i])).collect(),
            b: nonzero(&t.b),
            bh: nonzero(&t.bh.expect("rkv989e is an embedded pair")),
            bi: (0..DEGREE)
                .map(|p| {
                    let column: Vec<f64> = (0..ALL_STAGES).map(|i| bi[i][p]).collect();
                    nonzero(&column)
                })
                .collect(),
        }
    })
}

/// The interpolant of one accepted step as a polynomial in s = (t − t_prev)/h:
/// y(s) = y_prev + s (q₁ + s (q₂ + … + s q₉)). Built once per step that needs it, so that a
/// sample costs nine vector multiply-adds instead of the 26 × 9 scalar Horner steps and 26
/// vector updates of evaluating the tableau's form directly.
pub(super) struct Dense<const N: usize> {
    t_prev: f64,
    h: f64,
    y_prev: State<N>,
    q: [State<N>; DEGREE],
}

impl<const N: usize> Dense<N> {
    pub(super) fn new() -> Self {
        Self {
            t_prev: 0.0,
            h: 1.0,
            y_prev: State::zeros(),
            q: [State::zeros(); DEGREE],
        }
    }

    pub(super) fn build(
        &mut self,
        tab: &Tableau,
        t_prev: f64,
        h: f64,
        y_prev: &State<N>,
        k: &[State<N>],
    ) {
        self.t_prev = t_prev;
        self.h = h;
        self.y_prev = *y_prev;
        for (q, weights) in self.q.iter_mut().zip(&tab.bi) {
            let mut sum = State::<N>::zeros();
            for &(i, w) in weights {
                sum += k[i] * w;
            }
            *q = sum * h;
        }
    }

    pub(super) fn at(&self, t: f64) -> State<N> {
        let s = (t - self.t_prev) / self.h;
        let mut acc = self.q[DEGREE - 1];
        for q in self.q[..DEGREE - 1].iter().rev() {
            acc = acc * s + q;
        }
        self.y_prev + acc * s
    }
}
