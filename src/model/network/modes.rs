//! Modes: the linear natural frequencies and mode shapes about an equilibrium.
//!
//! Small motions q = q* + x obey M ẍ + K x = 0 with K the tangent stiffness at q* (elastic
//! and geometric, [`BeadModel::stiffness`]) and M the lumped mass ([`BeadModel::mass_matrix`]);
//! the modes solve K x = λ M x, ω = √λ, f = ω/2π.
//!
//! Both methods work on the shift-inverted operator: with M = LLᵀ (L: √m on bead
//! coordinates, the body block's Cholesky factor; no column for a coordinate without mass)
//!
//!   B = Lᵀ (K − σM)⁻¹ L,   B y = μ y  ⇔  K x = λ M x,  λ = σ + 1/μ,  x = (K − σM)⁻¹ L y / μ,
//!
//! B symmetric positive definite, its largest μ the modes nearest σ ≤ 0 (the lowest), x
//! mass-normalized. σ = 0 when K is positive definite (a taut web), else a small negative
//! shift (free spins, slack threads). Coordinates without mass (beads of massless threads, a
//! junction with no spider) need no special treatment: (K − σM)⁻¹ condenses them exactly.
//! Why shift-invert even for the dense method: the eigenvalues of L⁻¹KL⁻ᵀ carry an absolute
//! error ε λ_max, and a bead web's axial modes lie 10⁸–10¹⁰ above its lowest; B's carry
//! ε μ_max, a relative error ε λ/λ_min on the low modes.
//!
//! **Dense** (small webs): a dense Cholesky of K − σM, B formed in full and decomposed by
//! faer's self-adjoint eigen. Cost O(n³), memory O(n²).
//!
//! **Shift-invert block Krylov** (large webs): a block Krylov method of our own (see
//! `block_krylov` below for why not faer's Krylov–Schur, which was erratic on the orb webs)
//! on B applied through a sparse Cholesky of K − σM made once ([`super::sparse`], AMD
//! ordering). Cost: one factorization (for a planar web's graph, fill ≈ n log n) plus two
//! triangular solves per block vector; memory linear in n for the factor's fill and the
//! Krylov vectors.
//!
//! **In-plane share** of a mode (web plane with unit normal n): the part of its kinetic energy
//! in motion within the plane — a bead's velocity projected on the plane; the body's
//! translation in the plane and its spin about n — over the whole (the body's rotation about
//! in-plane axes moves it out of the plane). With the body's principal axis along n the two
//! parts add up to the whole.

use super::beads::{BeadModel, Configuration};
use super::forces::{MassMatrix, Triplets};
use super::sparse::{Cholesky, CholeskyFactory};
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use nalgebra::{DMatrix, Vector3};
use std::f64::consts::TAU;
use std::fmt;

/// Which eigensolver.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EigenMethod {
    /// Dense up to [`DENSE_LIMIT`] coordinates (or when more than a third of them are asked
    /// for), shift-invert block Krylov above.
    Auto,
    /// Dense eigendecomposition.
    Dense,
    /// Shift-invert block Krylov on a sparse Cholesky.
    ShiftInvert,
}

/// Up to this many coordinates [`EigenMethod::Auto`] is dense: about a second of O(n³).
pub const DENSE_LIMIT: usize = 1500;

/// Settings of [`modes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeOptions {
    /// How many of the lowest modes.
    pub count: usize,
    /// The eigensolver.
    pub method: EigenMethod,
    /// The web plane's normal (for the in-plane share).
    pub normal: Vector3<f64>,
}

impl Default for ModeOptions {
    /// The lowest 20, [`EigenMethod::Auto`], the plane z = 0.
    fn default() -> Self {
        Self {
            count: 20,
            method: EigenMethod::Auto,
            normal: Vector3::z(),
        }
    }
}

/// One mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// λ = ω², rad²/s² (negative for an unstable equilibrium).
    pub eigenvalue: f64,
    /// f = √λ/2π, Hz (0 for λ ≤ 0).
    pub frequency: f64,
    /// The shape in the generalized coordinates, mass-normalized (xᵀ M x = 1).
    pub shape: Vec<f64>,
    /// The shape as each bead's displacement, m per unit modal coordinate (anchors zero,
    /// gripped beads moving with the body).
    pub bead_shape: Vec<Vector3<f64>>,
    /// The body's translation and rotation in the shape, if the spider is rigid.
    pub body_shape: Option<(Vector3<f64>, Vector3<f64>)>,
    /// The share of the mode's kinetic energy in motion within the web plane, in [0, 1].
    pub in_plane_share: f64,
}

/// The modes found.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// The lowest modes, by ascending frequency.
    pub modes: Vec<Mode>,
    /// The method used (never `Auto`).
    pub method: EigenMethod,
    /// The shift σ of the shift-invert method, rad²/s² (0 for dense).
    pub shift: f64,
    /// Largest relative residual ‖Kx − λMx‖/(‖Kx‖ + |λ|‖Mx‖) over the modes returned.
    pub residual: f64,
    /// Applications of the shift-invert operator (two triangular solves each; 0 for dense).
    pub applications: usize,
}

/// The modes could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum ModesError {
    /// No coordinates (everything fixed) or nothing with mass.
    Empty,
    /// The stiffness of the massless coordinates (or K − σM) is singular: something
    /// without mass is held by nothing.
    Singular(String),
    /// The eigensolver failed or did not converge.
    Eigen(String),
}

impl fmt::Display for ModesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModesError::Empty => write!(f, "the web has no coordinate with mass: no modes"),
            ModesError::Singular(why) => write!(f, "modes: singular stiffness: {why}"),
            ModesError::Eigen(why) => write!(f, "modes: eigensolver: {why}"),
        }
    }
}

impl std::error::Error for ModesError {}

/// The lowest `options.count` modes of `model` about the equilibrium `config`.
pub fn modes(
    model: &BeadModel,
    config: &Configuration,
    options: &ModeOptions,
) -> Result<Modes, ModesError> {
    let n = model.dofs.count;
    let k = model.stiffness(config);
    let m = model.mass_matrix(config);
    let massive = (0..n)
        .filter(|&i| {
            m.diagonal[i] > 0.0
                || m.body
                    .as_ref()
                    .is_some_and(|(f, b)| (*f..f + b.nrows()).contains(&i))
        })
        .count();
    if n == 0 || massive == 0 || options.count == 0 {
        return Err(ModesError::Empty);
    }
    let count = options.count.min(massive);
    let method = match options.method {
        EigenMethod::Auto if n <= DENSE_LIMIT || 3 * count > n => EigenMethod::Dense,
        EigenMethod::Auto => EigenMethod::ShiftInvert,
        other => other,
    };
    let (pairs, shift, applications) = match method {
        EigenMethod::Dense => {
            let (pairs, shift) = dense(&k, &m, count)?;
            (pairs, shift, 0)
        }
        _ => shift_invert(&k, &m, count)?,
    };
    let kd = &k;
    let mut residual = 0.0f64;
    let normal = options.normal.normalize();
    let modes = pairs
        .into_iter()
        .map(|(lambda, shape)| {
            let kx = multiply(kd, &shape);
            let mx = m.apply(&shape);
            let r: f64 = kx
                .iter()
                .zip(&mx)
                .map(|(a, b)| (a - lambda * b).powi(2))
                .sum::<f64>()
                .sqrt();
            let scale = norm(&kx) + lambda.abs() * norm(&mx);
            residual = residual.max(if scale > 0.0 { r / scale } else { 0.0 });
            mode(model, config, lambda, shape, &normal)
        })
        .collect();
    Ok(Modes {
        modes,
        method,
        shift,
        residual,
        applications,
    })
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn multiply(k: &Triplets, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; k.order];
    for &(i, j, v) in &k.entries {
        y[i] += v * x[j];
    }
    y
}

fn mode(
    model: &BeadModel,
    config: &Configuration,
    eigenvalue: f64,
    shape: Vec<f64>,
    normal: &Vector3<f64>,
) -> Mode {
    let bead_shape = model.bead_velocities(config, &shape);
    let body_shape = model.dofs.body.map(|d| {
        let v = Vector3::new(shape[d], shape[d + 1], shape[d + 2]);
        let w = if model.dofs.turning {
            Vector3::new(shape[d + 3], shape[d + 4], shape[d + 5])
        } else {
            Vector3::zeros()
        };
        (v, w)
    });
    let split = |v: &Vector3<f64>| {
        let along = v.dot(normal);
        ((v - along * normal).norm_squared(), along * along)
    };
    let (mut inside, mut outside) = (0.0, 0.0);
    for (bead, x) in model.beads.iter().zip(&bead_shape) {
        let (i, o) = split(x);
        inside += bead.mass * i;
        outside += bead.mass * o;
    }
    if let (Some((v, w)), Some(body), Some(pose)) = (body_shape, model.rigid(), config.body) {
        let (i, o) = split(&v);
        inside += body.mass * i;
        outside += body.mass * o;
        if let Some(inertia) = body.inertia {
            let world = pose.orientation.matrix() * inertia * pose.orientation.matrix().transpose();
            let spin = w.dot(normal) * normal;
            let tilt = w - spin;
            inside += spin.dot(&(world * spin));
            outside += tilt.dot(&(world * tilt));
        }
    }
    let total = inside + outside;
    Mode {
        eigenvalue,
        frequency: eigenvalue.max(0.0).sqrt() / TAU,
        shape,
        bead_shape,
        body_shape,
        in_plane_share: if total > 0.0 { inside / total } else { 0.0 },
    }
}

/// Eigenpairs (λ or μ, vector).
type Pairs = Vec<(f64, Vec<f64>)>;

/// The coordinates with mass: bead coordinates of positive mass and the body's.
fn heavy_coordinates(m: &MassMatrix) -> Vec<usize> {
    let in_body = |i: usize| {
        m.body
            .as_ref()
            .is_some_and(|(f, b)| (*f..f + b.nrows()).contains(&i))
    };
    (0..m.diagonal.len())
        .filter(|&i| m.diagonal[i] > 0.0 || in_body(i))
        .collect()
}

/// The shifts tried, rad²/s²: 0 (K positive definite: a taut web), then small negative
/// shifts relative to the fastest diagonal rate max K_ii/M_ii (free spins, slack threads).
fn shifts(k: &Triplets, m: &MassMatrix) -> [f64; 4] {
    let mut kdiag = vec![0.0; k.order];
    for &(i, j, v) in &k.entries {
        if i == j {
            kdiag[i] += v;
        }
    }
    let mut top = (0..k.order)
        .filter(|&i| m.diagonal[i] > 0.0)
        .map(|i| kdiag[i] / m.diagonal[i])
        .fold(0.0, f64::max);
    if let Some((first, block)) = &m.body {
        for i in 0..block.nrows() {
            top = top.max(kdiag[first + i] / block[(i, i)]);
        }
    }
    let top = top.max(f64::MIN_POSITIVE);
    [0.0, -1e-8 * top, -1e-6 * top, -1e-4 * top]
}

/// K − σM as triplets.
fn shifted(k: &Triplets, m: &MassMatrix, shift: f64) -> Triplets {
    let mut a = k.clone();
    if shift != 0.0 {
        let n = k.order;
        a.entries.extend(
            (0..n)
                .filter(|&i| m.diagonal[i] > 0.0)
                .map(|i| (i, i, -shift * m.diagonal[i])),
        );
        if let Some((first, block)) = &m.body {
            for i in 0..block.nrows() {
                for j in 0..block.ncols() {
                    a.entries
                        .push((first + i, first + j, -shift * block[(i, j)]));
                }
            }
        }
    }
    a
}

/// The mass factor L (n × heavy, M = LLᵀ): √m on bead coordinates, the body block's
/// Cholesky factor.
fn mass_factor(m: &MassMatrix, heavy: &[usize]) -> Result<DMatrix<f64>, ModesError> {
    let n = m.diagonal.len();
    let mut l = DMatrix::zeros(n, heavy.len());
    let column = |row: usize| heavy.iter().position(|&h| h == row);
    for (c, &row) in heavy.iter().enumerate() {
        if m.diagonal[row] > 0.0 {
            l[(row, c)] = m.diagonal[row].sqrt();
        }
    }
    if let Some((first, block)) = &m.body {
        let factor = nalgebra::Cholesky::new(block.clone())
            .ok_or_else(|| {
                ModesError::Singular("the body's mass block is not positive definite".into())
            })?
            .l();
        for i in 0..block.nrows() {
            for j in 0..block.ncols() {
                if let Some(c) = column(first + j) {
                    l[(first + i, c)] = factor[(i, j)];
                }
            }
        }
    }
    Ok(l)
}

/// Dense shift-invert: B = Lᵀ (K − σM)⁻¹ L formed in full and decomposed by faer's
/// self-adjoint eigen; its largest μ are the lowest λ = σ + 1/μ. Why not L⁻¹ K L⁻ᵀ: its
/// eigenvalues carry an absolute error ε λ_max, and a bead web's axial modes put λ_max
/// 10⁸–10¹⁰ above its lowest (relative errors 10⁻⁸–10⁻⁶ measured); B's carry ε μ_max, a
/// relative error ε λ/λ_min for the low modes. Massless coordinates need no condensation:
/// L has no column for them and (K − σM)⁻¹ condenses them exactly.
fn dense(k: &Triplets, m: &MassMatrix, count: usize) -> Result<(Pairs, f64), ModesError> {
    let n = k.order;
    let heavy = heavy_coordinates(m);
    let l = mass_factor(m, &heavy)?;
    let mut factored = None;
    for shift in shifts(k, m) {
        let a = shifted(k, m, shift).to_dense();
        let a = Mat::from_fn(n, n, |i, j| a[(i, j)]);
        if let Ok(chol) = a.llt(Side::Lower) {
            factored = Some((chol, shift));
            break;
        }
    }
    let (chol, shift) = factored.ok_or_else(|| {
        ModesError::Singular("K − σM is not positive definite for σ = 0 … −10⁻⁴ λ_max: a part of the web has no stiffness and no mass".into())
    })?;
    let mut x = Mat::from_fn(n, heavy.len(), |i, j| l[(i, j)]);
    chol.solve_in_place(x.as_mut());
    let lf = Mat::from_fn(n, heavy.len(), |i, j| l[(i, j)]);
    let b = lf.transpose() * &x;
    let b = Mat::from_fn(b.nrows(), b.ncols(), |i, j| 0.5 * (b[(i, j)] + b[(j, i)]));
    let eig = b
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| ModesError::Eigen(format!("{e:?}")))?;
    let (s, u) = (eig.S(), eig.U());
    let top = heavy.len();
    Ok((
        (0..count)
            .map(|c| {
                let col = top - 1 - c;
                let mu = s[col];
                let shape: Vec<f64> = (0..n)
                    .map(|i| (0..top).map(|j| x[(i, j)] * u[(j, col)]).sum::<f64>() / mu)
                    .collect();
                (shift + 1.0 / mu, shape)
            })
            .collect(),
        shift,
    ))
}

/// The shift-invert operator B = Lᵀ (K − σM)⁻¹ L.
#[derive(Debug)]
struct ShiftInvert<'a> {
    chol: Cholesky,
    mass: &'a MassMatrix,
    /// The body block's Cholesky factor, if any.
    body_factor: Option<(usize, DMatrix<f64>)>,
    /// How many times B was applied.
    applications: std::sync::atomic::AtomicUsize,
}

impl ShiftInvert<'_> {
    /// L v (v in the mass-scaled space).
    fn l(&self, v: &[f64]) -> Vec<f64> {
        let mut out: Vec<f64> = self
            .mass
            .diagonal
            .iter()
            .zip(v)
            .map(|(m, x)| m.sqrt() * x)
            .collect();
        if let Some((first, f)) = &self.body_factor {
            let b = f.nrows();
            let part = f * nalgebra::DVector::from_column_slice(&v[*first..first + b]);
            out[*first..first + b].copy_from_slice(part.as_slice());
        }
        out
    }

    /// Lᵀ v.
    fn lt(&self, v: &[f64]) -> Vec<f64> {
        let mut out: Vec<f64> = self
            .mass
            .diagonal
            .iter()
            .zip(v)
            .map(|(m, x)| m.sqrt() * x)
            .collect();
        if let Some((first, f)) = &self.body_factor {
            let b = f.nrows();
            let part = f.transpose() * nalgebra::DVector::from_column_slice(&v[*first..first + b]);
            out[*first..first + b].copy_from_slice(part.as_slice());
        }
        out
    }

    /// (K − σM)⁻¹ L v.
    fn solve_l(&self, v: &[f64]) -> Vec<f64> {
        let mut z = self.l(v);
        self.chol.solve_in_place(&mut z);
        z
    }

    fn apply_vec(&self, v: &[f64]) -> Vec<f64> {
        self.applications
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.lt(&self.solve_l(v))
    }
}

/// A deterministic start vector with no symmetry (a regular web's antisymmetric modes would
/// be missed by a symmetric one): a xorshift sequence in (−1, 1).
fn start_vector(n: usize) -> Vec<f64> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

fn shift_invert(
    k: &Triplets,
    m: &MassMatrix,
    count: usize,
) -> Result<(Pairs, f64, usize), ModesError> {
    let mut factored = None;
    for shift in shifts(k, m) {
        if let Some(chol) = CholeskyFactory::default().factor(&shifted(k, m, shift), None) {
            factored = Some((chol, shift));
            break;
        }
    }
    let (chol, shift) = factored.ok_or_else(|| {
        ModesError::Singular("K − σM is not positive definite for σ = 0 … −10⁻⁴ λ_max: a part of the web has no stiffness and no mass".into())
    })?;
    let body_factor = match &m.body {
        Some((first, block)) => Some((
            *first,
            nalgebra::Cholesky::new(block.clone())
                .ok_or_else(|| {
                    ModesError::Singular("the body's mass block is not positive definite".into())
                })?
                .l(),
        )),
        None => None,
    };
    let op = ShiftInvert {
        chol,
        mass: m,
        body_factor,
        applications: Default::default(),
    };
    let ritz = block_krylov(&op, count)?;
    let mut pairs: Vec<(f64, Vec<f64>)> = ritz
        .into_iter()
        .take(count)
        .map(|(mu, y)| {
            let x: Vec<f64> = op.solve_l(&y).into_iter().map(|z| z / mu).collect();
            (shift + 1.0 / mu, x)
        })
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok((pairs, shift, op.applications.into_inner()))
}

/// The `count` largest eigenpairs (μ, y) of B, μ descending, by a block Krylov method with
/// full orthogonalization and Rayleigh–Ritz: the basis V grows by B applied to its last block
/// (3 vectors, so a degenerate pair or triple of a symmetric web is spanned from the start —
/// a single-vector Krylov space holds one direction of an exactly degenerate eigenspace),
/// each new vector orthogonalized twice against all of V; every 4 blocks the Ritz pairs of
/// H = Vᵀ B V are checked, converged when ‖B y − θ y‖ ≤ 10⁻¹⁰ θ_max for the `count` largest
/// (a relative error of the eigenvalue ≈ r²/(gap θ), far smaller). No restarts: the basis
/// grows to at most 12·count + 120 vectors (memory 2 × that × n; 20 modes of a
/// 10,000-segment web: 360 vectors of 30,483, 175 MB at most).
///
/// Why not faer's `partial_self_adjoint_eigen` (Krylov–Schur): on the orb webs it converged
/// in three restarts or never, erratically with the subspace size and tolerance (one
/// 10,000-segment run: 2.7 s with 120 vectors; none in 60, 90 or 176, hours), and it returned
/// one vector of a degenerate pair twice.
fn block_krylov(op: &ShiftInvert<'_>, count: usize) -> Result<Pairs, ModesError> {
    let n = op.chol.order();
    let block = 3.min(n);
    let cap = (12 * count + 120).min(n);
    let start = start_vector(n * block);
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut images: Vec<Vec<f64>> = Vec::new();
    let mut h: Vec<Vec<f64>> = Vec::new();
    let mut next: Vec<Vec<f64>> = (0..block)
        .map(|b| start[b * n..(b + 1) * n].to_vec())
        .collect();
    let mut since_check = 0;
    loop {
        for mut v in std::mem::take(&mut next) {
            let original = norm(&v);
            for _ in 0..2 {
                for q in &basis {
                    let d: f64 = q.iter().zip(&v).map(|(a, b)| a * b).sum();
                    for (x, y) in v.iter_mut().zip(q) {
                        *x -= d * y;
                    }
                }
            }
            let left = norm(&v);
            // A dependent vector (the Krylov space is exhausted in its direction): a fresh
            // pseudo-random one keeps the block's width.
            let v: Vec<f64> = if left > 1e-10 * original && left > 0.0 {
                v.into_iter().map(|x| x / left).collect()
            } else {
                let mut fresh =
                    start_vector(n + basis.len() * 7 + 1)[basis.len() * 7 + 1..].to_vec();
                for _ in 0..2 {
                    for q in &basis {
                        let d: f64 = q.iter().zip(&fresh).map(|(a, b)| a * b).sum();
                        for (x, y) in fresh.iter_mut().zip(q) {
                            *x -= d * y;
                        }
                    }
                }
                let l = norm(&fresh);
                fresh.into_iter().map(|x| x / l).collect()
            };
            let w = op.apply_vec(&v);
            let j = basis.len();
            let column: Vec<f64> = basis
                .iter()
                .chain(std::iter::once(&v))
                .map(|q| q.iter().zip(&w).map(|(a, b)| a * b).sum())
                .collect();
            for (i, row) in h.iter_mut().enumerate() {
                row.push(column[i]);
            }
            h.push(column);
            // Keep H symmetric: average the two triangles' entries as they arrive.
            let (upper, last) = h.split_at_mut(j);
            for (i, row) in upper.iter_mut().enumerate() {
                let avg = 0.5 * (row[j] + last[0][i]);
                (row[j], last[0][i]) = (avg, avg);
            }
            basis.push(v);
            next.push(w.clone());
            images.push(w);
        }
        since_check += 1;
        let m = basis.len();
        if m < (2 * count + block).min(n) || (since_check < 4 && m < cap) {
            continue;
        }
        since_check = 0;
        let hm = Mat::from_fn(m, m, |i, j| h[i][j]);
        let eig = hm
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| ModesError::Eigen(format!("{e:?}")))?;
        let (theta, s) = (eig.S(), eig.U());
        let top = theta[m - 1].abs().max(f64::MIN_POSITIVE);
        let take = count.min(m);
        let mut pairs = Vec::with_capacity(take);
        let mut converged = true;
        for c in (m - take..m).rev() {
            let mut y = vec![0.0; n];
            let mut by = vec![0.0; n];
            for k in 0..m {
                let coefficient = s[(k, c)];
                for i in 0..n {
                    y[i] += coefficient * basis[k][i];
                    by[i] += coefficient * images[k][i];
                }
            }
            let r: f64 = by
                .iter()
                .zip(&y)
                .map(|(b, x)| (b - theta[c] * x).powi(2))
                .sum::<f64>()
                .sqrt();
            converged &= r <= 1e-10 * top;
            pairs.push((theta[c], y));
        }
        if converged {
            return Ok(pairs);
        }
        if m >= cap {
            return Err(ModesError::Eigen(format!(
                "block Krylov did not converge on {count} modes within {m} vectors"
            )));
        }
    }
}
