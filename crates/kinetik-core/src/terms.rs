//! Residual blocks: goals, regularisers, priors and penalties (eqs. 17–25 of the notes).
//!
//! A problem's cost is `f(θ) = ‖r(θ)‖²`, with `r` the stack of every block's residuals. Every
//! weight is given in *cost* units — it multiplies the block's squared norm — so a block stores
//! `√w` and multiplies its residual by it: `w‖e‖² = ‖√w·e‖²`. The maths of each block and its
//! Jacobian is derived in `docs/design.md`.

use std::fmt;

use nalgebra::{DMatrixViewMut, Isometry3, Point3, UnitQuaternion, Vector3};

use crate::error::{Error, Result, check_finite, check_weight};
use crate::kinematics::Kinematics;
use crate::rig::{LinkId, Rig};
use crate::so3;

/// What a block sees when it is evaluated: the rig, θ, and the frames FK computed for θ.
#[derive(Debug, Clone, Copy)]
pub struct EvalContext<'a> {
    /// The rig.
    pub rig: &'a Rig,
    /// The parameters.
    pub q: &'a [f64],
    /// Link frames for `q`.
    pub kinematics: &'a Kinematics,
}

/// A block of residuals over the joint vector, in the manner of a Ceres cost function.
///
/// Implement it for custom objectives; the built-in blocks implement it too.
pub trait Term: Send + Sync + fmt::Debug {
    /// A short name for reports, e.g. `"regularization"`.
    fn label(&self) -> &str;
    /// Number of residual rows (constant for the life of the term).
    fn dim(&self) -> usize;
    /// Checks the term against the rig it is added to (sizes, link ids).
    fn validate(&self, rig: &Rig) -> Result<()> {
        let _ = rig;
        Ok(())
    }
    /// Whether the residual reads link frames. Terms that only read θ return `false`, which lets
    /// solvers such as CCD evaluate them without forward kinematics.
    fn uses_kinematics(&self) -> bool {
        true
    }
    /// Writes all `dim()` residuals into `residual` and, if asked, the `dim() × n` Jacobian into
    /// `jacobian`, which the caller has zeroed.
    fn evaluate(&self, ctx: &EvalContext<'_>, residual: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>);
}

// ---------------------------------------------------------------------------------------------
// Goals
// ---------------------------------------------------------------------------------------------

/// Which parts of a frame a goal constrains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GoalKind {
    /// A point on the link reaches a target point (3 residuals).
    Position,
    /// The link's orientation matches a target orientation (3 residuals, a rotation vector).
    Orientation,
    /// Both: 3 position then 3 orientation residuals.
    Pose,
}

/// An end-effector goal on one link: eqs. 17 and 20–21.
///
/// The residual is `√w_p ∘ (p(θ) − p*)` for position and `√w_r ∘ log(R(θ) R*ᵀ)` for orientation,
/// where `p(θ)` and `R(θ)` are the tool frame (the link frame times `tool`) in the root frame.
/// A weight of 0 on an axis masks it.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    link: LinkId,
    kind: GoalKind,
    tool: Isometry3<f64>,
    target: Isometry3<f64>,
    /// The whole goal's weight and the per-axis weights, as given (validated when added).
    weight: f64,
    wp: Vector3<f64>,
    wr: Vector3<f64>,
    /// `√(weight · w)` per axis, kept in step by every builder method.
    sqrt_wp: Vector3<f64>,
    sqrt_wr: Vector3<f64>,
}

/// Distance of a goal from its target, unweighted.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GoalError {
    /// ‖p − p*‖ in metres (0 for an orientation goal).
    pub position: f64,
    /// Angle of `R R*ᵀ` in radians, in [0, π] (0 for a position goal).
    pub rotation: f64,
}

impl Goal {
    fn new(link: LinkId, kind: GoalKind, target: Isometry3<f64>) -> Goal {
        Goal {
            link,
            kind,
            tool: Isometry3::identity(),
            target,
            weight: 1.0,
            wp: Vector3::repeat(1.0),
            wr: Vector3::repeat(1.0),
            sqrt_wp: Vector3::repeat(1.0),
            sqrt_wr: Vector3::repeat(1.0),
        }
    }

    /// Recomputes `√(weight · w)`; invalid (negative, NaN) inputs give NaN here and an error
    /// when the goal is added.
    fn refresh(&mut self) {
        let root = |w: f64| if w >= 0.0 { w.sqrt() } else { f64::NAN };
        self.sqrt_wp = self.wp.map(|w| root(self.weight * w));
        self.sqrt_wr = self.wr.map(|w| root(self.weight * w));
    }

    /// The link's origin (or tool point) reaches `target`.
    pub fn position(link: LinkId, target: Point3<f64>) -> Goal {
        Goal::new(link, GoalKind::Position, Isometry3::from_parts(target.coords.into(), UnitQuaternion::identity()))
    }

    /// The link's (or tool's) orientation matches `target`.
    pub fn orientation(link: LinkId, target: UnitQuaternion<f64>) -> Goal {
        Goal::new(link, GoalKind::Orientation, Isometry3::from_parts(Vector3::zeros().into(), target))
    }

    /// The link's (or tool's) full pose matches `target`.
    pub fn pose(link: LinkId, target: Isometry3<f64>) -> Goal {
        Goal::new(link, GoalKind::Pose, target)
    }

    /// Attaches the goal to a tool frame fixed on the link (e.g. a fingertip offset).
    pub fn with_tool(mut self, tool: Isometry3<f64>) -> Goal {
        self.tool = tool;
        self
    }

    /// Scales the whole goal's cost by `w` (≥ 0); combines with the per-axis weights, in any
    /// order.
    pub fn with_weight(mut self, w: f64) -> Goal {
        self.weight = w;
        self.refresh();
        self
    }

    /// Per-axis cost weights of the position residual (root-frame x, y, z; 0 masks an axis).
    pub fn with_position_weights(mut self, w: Vector3<f64>) -> Goal {
        self.wp = w;
        self.refresh();
        self
    }

    /// Per-axis cost weights of the orientation residual (root-frame rotation-vector axes).
    pub fn with_rotation_weights(mut self, w: Vector3<f64>) -> Goal {
        self.wr = w;
        self.refresh();
        self
    }

    /// The link the goal is on.
    pub fn link(&self) -> LinkId {
        self.link
    }

    /// Position, orientation or pose.
    pub fn kind(&self) -> GoalKind {
        self.kind
    }

    /// The tool frame on the link.
    pub fn tool(&self) -> &Isometry3<f64> {
        &self.tool
    }

    /// The target (for a position goal only the translation is used).
    pub fn target(&self) -> &Isometry3<f64> {
        &self.target
    }

    /// `√w` per position axis.
    pub fn sqrt_position_weights(&self) -> &Vector3<f64> {
        &self.sqrt_wp
    }

    /// `√w` per rotation axis.
    pub fn sqrt_rotation_weights(&self) -> &Vector3<f64> {
        &self.sqrt_wr
    }

    pub(crate) fn set_target(&mut self, target: Isometry3<f64>) -> Result<()> {
        check_isometry("goal target", &target)?;
        self.target = target;
        Ok(())
    }

    fn has_position(&self) -> bool {
        self.kind != GoalKind::Orientation
    }

    fn has_rotation(&self) -> bool {
        self.kind != GoalKind::Position
    }

    /// Unweighted errors of the tool frame `x` (in the root frame) from the target.
    pub fn error_of(&self, x: &Isometry3<f64>) -> GoalError {
        let mut e = GoalError::default();
        if self.has_position() {
            e.position = (x.translation.vector - self.target.translation.vector).norm();
        }
        if self.has_rotation() {
            e.rotation = so3::log(&(x.rotation * self.target.rotation.inverse())).norm();
        }
        e
    }

    /// Whether tool frame `x` is within `position` m and `rotation` rad of the target: the same
    /// test as comparing [`error_of`](Self::error_of) with the tolerances, without the log map —
    /// the error rotation's angle θ satisfies θ ≤ t exactly when |w| ≥ cos(t/2) for its unit
    /// quaternion (w, v), since θ = 2·acos|w| is decreasing in |w|.
    #[inline]
    pub fn is_within(&self, x: &Isometry3<f64>, position: f64, rotation: f64) -> bool {
        if self.has_position() {
            let d2 = (x.translation.vector - self.target.translation.vector).norm_squared();
            if d2 > position * position {
                return false;
            }
        }
        if self.has_rotation() {
            if rotation >= std::f64::consts::PI {
                return true;
            }
            let w = (x.rotation * self.target.rotation.inverse()).as_ref().w.abs();
            return w >= (0.5 * rotation).cos();
        }
        true
    }

    /// Writes the weighted residual of tool frame `x` into `r` (length [`Term::dim`]); returns
    /// the unweighted rotation vector `log(R R*ᵀ)` (zero for a position goal).
    #[inline]
    pub fn residual_of(&self, x: &Isometry3<f64>, r: &mut [f64]) -> Vector3<f64> {
        let mut k = 0;
        if self.has_position() {
            let d = x.translation.vector - self.target.translation.vector;
            for a in 0..3 {
                r[a] = self.sqrt_wp[a] * d[a];
            }
            k = 3;
        }
        if self.has_rotation() {
            let e = so3::log(&(x.rotation * self.target.rotation.inverse()));
            for a in 0..3 {
                r[k + a] = self.sqrt_wr[a] * e[a];
            }
            e
        } else {
            Vector3::zeros()
        }
    }
}

fn check_isometry(what: &str, x: &Isometry3<f64>) -> Result<()> {
    for (i, v) in x.translation.vector.iter().chain(x.rotation.coords.iter()).enumerate() {
        check_finite(|| format!("{what} ({})", ["x", "y", "z", "qx", "qy", "qz", "qw"][i]), *v)?;
    }
    crate::error::check_unit_quaternion(what, &x.rotation)
}

impl Term for Goal {
    fn label(&self) -> &str {
        match self.kind {
            GoalKind::Position => "position goal",
            GoalKind::Orientation => "orientation goal",
            GoalKind::Pose => "pose goal",
        }
    }

    fn dim(&self) -> usize {
        match self.kind {
            GoalKind::Pose => 6,
            _ => 3,
        }
    }

    fn validate(&self, rig: &Rig) -> Result<()> {
        rig.check_link(self.link)?;
        check_isometry("goal target", &self.target)?;
        check_isometry("goal tool frame", &self.tool)?;
        check_weight(|| "goal weight".into(), self.weight)?;
        for (i, w) in self.wp.iter().enumerate() {
            check_weight(|| format!("goal position weight {}", ["x", "y", "z"][i]), *w)?;
        }
        for (i, w) in self.wr.iter().enumerate() {
            check_weight(|| format!("goal rotation weight {}", ["x", "y", "z"][i]), *w)?;
        }
        for (i, w) in self.sqrt_wp.iter().chain(self.sqrt_wr.iter()).enumerate() {
            // weight · w can overflow although both are finite.
            check_finite(|| format!("goal weight product {i}"), *w)?;
        }
        Ok(())
    }

    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let x = ctx.kinematics.frame(self.link) * self.tool;
        let e = self.residual_of(&x, r);
        let Some(jac) = jacobian else { return };
        let p = x.translation.vector;
        let rot0 = if self.has_position() { 3 } else { 0 };
        let jl_inv = if self.has_rotation() {
            so3::left_jacobian_inverse_at(&e, &(x.rotation * self.target.rotation.inverse()))
        } else {
            nalgebra::Matrix3::zeros()
        };
        let (has_p, has_r) = (self.has_position(), self.has_rotation());
        ctx.kinematics.for_each_column(ctx.rig, self.link, &p, |d, lin, ang| {
            if has_p {
                for a in 0..3 {
                    jac[(a, d)] += self.sqrt_wp[a] * lin[a];
                }
            }
            if has_r {
                let w = jl_inv * ang;
                for a in 0..3 {
                    jac[(rot0 + a, d)] += self.sqrt_wr[a] * w[a];
                }
            }
        });
    }
}

// ---------------------------------------------------------------------------------------------
// Regularisation and priors
// ---------------------------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------------------------
// Penalties (soft constraints, eqs. 18–19 and 25)
// ---------------------------------------------------------------------------------------------

fn check_mu(what: &str, mu: f64) -> Result<()> {
    if mu.is_finite() && mu > 0.0 { Ok(()) } else { Err(Error::InvalidMu { what: what.into(), mu }) }
}

/// Which side of a bound a [`OneSidedPenalty`] keeps a parameter on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// θᵢ ≥ bound.
    AtLeast,
    /// θᵢ ≤ bound.
    AtMost,
}

/// Eqs. 18–19: `(1/μ)·(c⁻)²` with `c = θᵢ − b` (or `b − θᵢ`) and `c⁻ = max(0, −c)`.
/// With `b = 0`, [`Side::AtLeast`] this is the notes' φ ≥ 0 penalty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneSidedPenalty {
    dof: usize,
    bound: f64,
    side: Side,
    inv_sqrt_mu: f64,
    mu: f64,
}

impl OneSidedPenalty {
    /// Penalises `θ[dof]` for being on the wrong side of `bound`, with parameter μ > 0.
    pub fn new(dof: usize, side: Side, bound: f64, mu: f64) -> Self {
        OneSidedPenalty { dof, bound, side, inv_sqrt_mu: 1.0 / mu.sqrt(), mu }
    }
}

impl Term for OneSidedPenalty {
    fn label(&self) -> &str {
        "one-sided penalty"
    }
    fn dim(&self) -> usize {
        1
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_mu("one-sided penalty", self.mu)?;
        check_finite(|| "one-sided penalty bound".into(), self.bound)?;
        if self.dof >= rig.dof() {
            return Err(Error::IdOutOfRange { what: "dof", id: self.dof, len: rig.dof() });
        }
        Ok(())
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let (c, dc) = match self.side {
            Side::AtLeast => (ctx.q[self.dof] - self.bound, 1.0),
            Side::AtMost => (self.bound - ctx.q[self.dof], -1.0),
        };
        // r = c⁻/√μ = −min(c, 0)/√μ; dr/dθ = −dc/√μ where c < 0.
        r[0] = if c < 0.0 { -c * self.inv_sqrt_mu } else { 0.0 };
        if let (Some(j), true) = (jacobian, c < 0.0) {
            j[(0, self.dof)] = -dc * self.inv_sqrt_mu;
        }
    }
}

/// Soft joint limits: `(1/μ) Σ ((lᵢ − θᵢ)⁺ + (θᵢ − uᵢ)⁺)²`, one row per parameter: eq. 25 with
/// C(θ) = (θ − l, u − θ). For rigs whose hard bounds are switched off, or as a margin inside them.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimitPenalty {
    lower: Vec<f64>,
    upper: Vec<f64>,
    inv_sqrt_mu: f64,
    mu: f64,
}

impl JointLimitPenalty {
    /// Penalises leaving the rig's own limits.
    pub fn from_rig(rig: &Rig, mu: f64) -> Self {
        let (lower, upper) = rig.limits().iter().map(|l| (l.lower, l.upper)).unzip();
        Self::new(lower, upper, mu)
    }

    /// Penalises leaving `[lower, upper]` (infinite ends are never violated).
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, mu: f64) -> Self {
        JointLimitPenalty { lower, upper, inv_sqrt_mu: 1.0 / mu.sqrt(), mu }
    }
}

impl Term for JointLimitPenalty {
    fn label(&self) -> &str {
        "joint limit penalty"
    }
    fn dim(&self) -> usize {
        self.lower.len()
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_mu("joint limit penalty", self.mu)?;
        for (what, v) in [("lower", &self.lower), ("upper", &self.upper)] {
            if v.len() != rig.dof() {
                return Err(Error::WrongLength {
                    what: format!("joint limit penalty {what} limits"),
                    expected: rig.dof(),
                    got: v.len(),
                });
            }
        }
        for (i, (l, u)) in self.lower.iter().zip(&self.upper).enumerate() {
            if !crate::error::valid_interval(*l, *u) {
                return Err(Error::InvalidLimits { joint: format!("dof {i}"), lower: *l, upper: *u });
            }
        }
        Ok(())
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let s = self.inv_sqrt_mu;
        let mut jac = jacobian;
        for i in 0..self.lower.len() {
            let (v, d) = crate::Bounds::violation(ctx.q[i], self.lower[i], self.upper[i]);
            r[i] = s * v;
            if let Some(j) = jac.as_deref_mut() {
                j[(i, i)] = s * d;
            }
        }
    }
}

/// A user constraint `C(θ) ≥ 0` (vector valued) with its Jacobian, for eq. 25.
pub trait Constraint: Send + Sync + fmt::Debug {
    /// Number of components of C.
    fn dim(&self) -> usize;
    /// Checks the constraint against the rig.
    fn validate(&self, rig: &Rig) -> Result<()> {
        let _ = rig;
        Ok(())
    }
    /// Writes `C(θ)` into `c` and, if asked, `∂C/∂θ` (`dim × n`, pre-zeroed) into `jacobian`.
    fn evaluate(&self, ctx: &EvalContext<'_>, c: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>);
}

/// Eq. 25: the soft-constraint penalty `(1/μ)‖C(θ)⁻‖²` of a user [`Constraint`].
#[derive(Debug)]
pub struct ConstraintPenalty {
    constraint: Box<dyn Constraint>,
    inv_sqrt_mu: f64,
    mu: f64,
}

impl ConstraintPenalty {
    /// Penalises violations of `constraint` with parameter μ > 0 (smaller μ, stiffer).
    pub fn new(constraint: Box<dyn Constraint>, mu: f64) -> Self {
        ConstraintPenalty { constraint, inv_sqrt_mu: 1.0 / mu.sqrt(), mu }
    }
}

impl Term for ConstraintPenalty {
    fn label(&self) -> &str {
        "constraint penalty"
    }
    fn dim(&self) -> usize {
        self.constraint.dim()
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_mu("constraint penalty", self.mu)?;
        self.constraint.validate(rig)
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        // C and ∂C/∂θ are written in place, then turned into r = C⁻/√μ and its Jacobian:
        // where Cᵢ < 0, rᵢ = −Cᵢ/√μ and ∂rᵢ = −∂Cᵢ/√μ; elsewhere both are 0.
        let s = self.inv_sqrt_mu;
        match jacobian {
            Some(j) => {
                self.constraint.evaluate(ctx, r, Some(&mut *j));
                for (i, ri) in r.iter_mut().enumerate() {
                    let f = if *ri < 0.0 { -s } else { 0.0 };
                    j.row_mut(i).scale_mut(f);
                    *ri = if *ri < 0.0 { -*ri * s } else { 0.0 };
                }
            }
            None => {
                self.constraint.evaluate(ctx, r, None);
                for ri in r.iter_mut() {
                    *ri = if *ri < 0.0 { -*ri * s } else { 0.0 };
                }
            }
        }
    }
}
