//! Regularisation (eqs. 22–23) and priors over poses: rows on θ alone.

use nalgebra::DMatrixViewMut;

use super::{EvalContext, Term};
use crate::error::{Error, Result, check_weight};
use crate::rig::Rig;

/// `Σ εᵢ (θᵢ − θ_refᵢ)²`: eq. 22 with θ_ref = 0, eq. 23 with θ_ref = the previous solution.
///
/// The reference can be moved every frame without rebuilding the problem
/// ([`Problem::set_regularization_reference`](crate::Problem::set_regularization_reference)).
#[derive(Debug, Clone, PartialEq)]
pub struct Regularization {
    sqrt_w: Vec<f64>,
    reference: Vec<f64>,
}

impl Regularization {
    /// Eq. 22: `ε‖θ‖²` over `n` parameters.
    pub fn toward_zero(n: usize, eps: f64) -> Self {
        Self::new(vec![eps; n], vec![0.0; n])
    }

    /// Eq. 23: `ε‖θ − θ_old‖²`.
    pub fn toward(reference: Vec<f64>, eps: f64) -> Self {
        Self::new(vec![eps; reference.len()], reference)
    }

    /// Per-parameter weights εᵢ (cost units) and a reference.
    pub fn new(weights: Vec<f64>, reference: Vec<f64>) -> Self {
        let sqrt_w = weights.iter().map(|&w| if w >= 0.0 { w.sqrt() } else { f64::NAN }).collect();
        Regularization { sqrt_w, reference }
    }

    /// The current reference θ_ref.
    pub fn reference(&self) -> &[f64] {
        &self.reference
    }

    pub(crate) fn set_reference(&mut self, q: &[f64]) -> Result<()> {
        if q.len() != self.reference.len() {
            return Err(Error::WrongLength {
                what: "regularization reference".into(),
                expected: self.reference.len(),
                got: q.len(),
            });
        }
        crate::error::check_all_finite("regularization reference", q)?;
        self.reference.copy_from_slice(q);
        Ok(())
    }
}

fn check_dof_vec(what: &str, v: &[f64], rig: &Rig) -> Result<()> {
    if v.len() != rig.dof() {
        return Err(Error::WrongLength { what: what.into(), expected: rig.dof(), got: v.len() });
    }
    crate::error::check_all_finite(what, v)
}

fn check_sqrt_weights(what: &str, w: &[f64], rig: &Rig) -> Result<()> {
    if w.len() != rig.dof() {
        return Err(Error::WrongLength { what: format!("{what} weights"), expected: rig.dof(), got: w.len() });
    }
    for (i, &x) in w.iter().enumerate() {
        check_weight(|| format!("{what} weight [{i}]"), if x.is_nan() { -1.0 } else { x * x })?;
    }
    Ok(())
}

impl Term for Regularization {
    fn diagonal(&self) -> bool {
        true // n rows, row i on θᵢ alone (checked by validate)
    }
    fn label(&self) -> &str {
        "regularization"
    }
    fn dim(&self) -> usize {
        self.sqrt_w.len()
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_sqrt_weights("regularization", &self.sqrt_w, rig)?;
        check_dof_vec("regularization reference", &self.reference, rig)
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        for (((ri, w), q), p) in r.iter_mut().zip(&self.sqrt_w).zip(ctx.q).zip(&self.reference) {
            *ri = w * (q - p);
        }
        if let Some(j) = jacobian {
            for i in 0..self.sqrt_w.len() {
                j[(i, i)] = self.sqrt_w[i];
            }
        }
    }
}

/// A bias towards known good poses (the notes' remark after eq. 23, after Grochow et al.):
/// `Σ εᵢ (θᵢ − θ̂ᵢ)²` with θ̂ the reference pose nearest to θ in that weighted metric.
///
/// The nearest pose is chosen at every evaluation, so the cost is continuous and piecewise
/// quadratic; its Jacobian is exact away from the switching surfaces, where the two nearest
/// poses are equidistant.
#[derive(Debug, Clone, PartialEq)]
pub struct PosePrior {
    sqrt_w: Vec<f64>,
    poses: Vec<Vec<f64>>,
}

impl PosePrior {
    /// Pull towards the nearest of `poses`, each weighted by `eps`.
    pub fn nearest(poses: Vec<Vec<f64>>, eps: f64) -> Self {
        let n = poses.first().map_or(0, Vec::len);
        Self::with_weights(poses, vec![eps; n])
    }

    /// Per-parameter weights εᵢ.
    pub fn with_weights(poses: Vec<Vec<f64>>, weights: Vec<f64>) -> Self {
        let sqrt_w = weights.iter().map(|&w| if w >= 0.0 { w.sqrt() } else { f64::NAN }).collect();
        PosePrior { sqrt_w, poses }
    }

    /// The reference poses.
    pub fn poses(&self) -> &[Vec<f64>] {
        &self.poses
    }

    /// Index of the reference pose nearest to `q` in the weighted metric.
    pub fn nearest_index(&self, q: &[f64]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (k, p) in self.poses.iter().enumerate() {
            let d: f64 = p.iter().zip(q).zip(&self.sqrt_w).map(|((a, b), w)| (w * (b - a)).powi(2)).sum();
            if d < best.0 {
                best = (d, k);
            }
        }
        best.1
    }
}

impl Term for PosePrior {
    fn diagonal(&self) -> bool {
        true // n rows, row i on θᵢ alone (checked by validate)
    }
    fn label(&self) -> &str {
        "pose prior"
    }
    fn dim(&self) -> usize {
        self.sqrt_w.len()
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        if self.poses.is_empty() {
            return Err(Error::WrongLength { what: "pose prior (number of poses)".into(), expected: 1, got: 0 });
        }
        check_sqrt_weights("pose prior", &self.sqrt_w, rig)?;
        for (k, p) in self.poses.iter().enumerate() {
            check_dof_vec(&format!("pose prior pose {k}"), p, rig)?;
        }
        Ok(())
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let p = &self.poses[self.nearest_index(ctx.q)];
        for (((ri, w), q), p) in r.iter_mut().zip(&self.sqrt_w).zip(ctx.q).zip(p) {
            *ri = w * (q - p);
        }
        if let Some(j) = jacobian {
            for i in 0..self.sqrt_w.len() {
                j[(i, i)] = self.sqrt_w[i];
            }
        }
    }
}

/// A Gaussian pose prior: `w (θ − μ)ᵀ Σ⁻¹ (θ − μ)`, the negative log-likelihood (up to a constant)
/// of a normal distribution of good poses, as a whitened residual `r = √w L⁻¹ (θ − μ)` with
/// `Σ = L Lᵀ`. Unlike [`PosePrior`] it is smooth everywhere and knows which joints move together.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianPrior {
    mean: Vec<f64>,
    /// `√w L⁻¹`, lower triangular, row-major n×n.
    whitening: Vec<f64>,
}

impl GaussianPrior {
    /// From a mean and a symmetric positive-definite covariance (row-major n×n), with weight
    /// `w ≥ 0`. Errors: wrong sizes, non-finite entries, a covariance that is not positive
    /// definite.
    pub fn new(mean: Vec<f64>, covariance: &[f64], w: f64) -> Result<Self> {
        let n = mean.len();
        crate::error::check_all_finite("gaussian prior mean", &mean)?;
        crate::error::check_all_finite("gaussian prior covariance", covariance)?;
        check_weight(|| "gaussian prior weight".into(), w)?;
        if covariance.len() != n * n {
            return Err(Error::WrongLength {
                what: "gaussian prior covariance (n×n)".into(),
                expected: n * n,
                got: covariance.len(),
            });
        }
        // Cholesky Σ = L Lᵀ (row-major), then invert L by forward substitution.
        let mut l = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let mut s = 0.5 * (covariance[i * n + j] + covariance[j * n + i]);
                for k in 0..j {
                    s -= l[i * n + k] * l[j * n + k];
                }
                if i == j {
                    if s.is_nan() || s <= 1e-300 {
                        return Err(Error::InvalidOption {
                            name: "covariance",
                            reason: format!("gaussian prior covariance is not positive definite (pivot {i})"),
                        });
                    }
                    l[i * n + i] = s.sqrt();
                } else {
                    l[i * n + j] = s / l[j * n + j];
                }
            }
        }
        let mut inv = vec![0.0; n * n];
        for c in 0..n {
            for i in c..n {
                let mut s = if i == c { 1.0 } else { 0.0 };
                for k in c..i {
                    s -= l[i * n + k] * inv[k * n + c];
                }
                inv[i * n + c] = s / l[i * n + i];
            }
        }
        let sw = w.sqrt();
        inv.iter_mut().for_each(|x| *x *= sw);
        Ok(GaussianPrior { mean, whitening: inv })
    }

    /// Fits mean and covariance to sample poses (at least 2), adding `ridge` to the covariance's
    /// diagonal so that a joint that never moves in the samples still gives a definite Σ.
    pub fn from_samples(poses: &[Vec<f64>], w: f64, ridge: f64) -> Result<Self> {
        let m = poses.len();
        if m < 2 {
            return Err(Error::WrongLength { what: "gaussian prior samples".into(), expected: 2, got: m });
        }
        let n = poses[0].len();
        for (k, p) in poses.iter().enumerate() {
            if p.len() != n {
                return Err(Error::WrongLength {
                    what: format!("gaussian prior sample {k}"),
                    expected: n,
                    got: p.len(),
                });
            }
        }
        let mean: Vec<f64> = (0..n).map(|i| poses.iter().map(|p| p[i]).sum::<f64>() / m as f64).collect();
        let mut cov = vec![0.0; n * n];
        for p in poses {
            for i in 0..n {
                for j in 0..n {
                    cov[i * n + j] += (p[i] - mean[i]) * (p[j] - mean[j]) / (m - 1) as f64;
                }
            }
        }
        for i in 0..n {
            cov[i * n + i] += ridge;
        }
        Self::new(mean, &cov, w)
    }

    /// The mean pose μ.
    pub fn mean(&self) -> &[f64] {
        &self.mean
    }
}

impl Term for GaussianPrior {
    fn label(&self) -> &str {
        "gaussian prior"
    }
    fn dim(&self) -> usize {
        self.mean.len()
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_dof_vec("gaussian prior mean", &self.mean, rig)
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let n = self.mean.len();
        for (i, ri) in r.iter_mut().enumerate() {
            let row = &self.whitening[i * n..i * n + i + 1];
            *ri = row.iter().zip(ctx.q).zip(&self.mean).map(|((a, q), m)| a * (q - m)).sum();
        }
        if let Some(j) = jacobian {
            for i in 0..n {
                for k in 0..=i {
                    j[(i, k)] = self.whitening[i * n + k];
                }
            }
        }
    }
}
