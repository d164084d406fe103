//! End-effector goals (eqs. 17, 20–21): position, orientation and pose residuals of a tool
//! frame on a link, and their unweighted errors.

use nalgebra::{DMatrixViewMut, Isometry3, Point3, UnitQuaternion, Vector3};

use super::{EvalContext, Term};
use crate::error::{Result, check_finite, check_length, check_weight};
use crate::rig::{LinkId, Rig};
use crate::so3;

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

    /// The tool frame in the root frame, given the link's frame there (no product for the
    /// identity tool, the usual case: a goal on a URDF's tool link).
    #[inline]
    pub fn tool_frame(&self, link_frame: &Isometry3<f64>) -> Isometry3<f64> {
        if self.tool == Isometry3::identity() { *link_frame } else { link_frame * self.tool }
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
            e.position = crate::numeric::norm3(&(x.translation.vector - self.target.translation.vector));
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
        self.is_within_cos(x, position, cos_half(rotation))
    }

    /// [`is_within`](Self::is_within) with `cos(rotation / 2)` given (from [`cos_half`]).
    #[inline]
    pub(crate) fn is_within_cos(&self, x: &Isometry3<f64>, position: f64, cos_half_rotation: f64) -> bool {
        if self.has_position() {
            let d2 = (x.translation.vector - self.target.translation.vector).norm_squared();
            if d2 > position * position {
                return false;
            }
        }
        if self.has_rotation() {
            let w = (x.rotation * self.target.rotation.inverse()).as_ref().w.abs();
            return w >= cos_half_rotation;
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

/// `cos(rotation / 2)` for the rotation test of [`Goal::is_within`], with a tolerance of π or
/// more (or +∞) passing every rotation (−∞ then, below any |w|).
pub(crate) fn cos_half(rotation: f64) -> f64 {
    if rotation >= std::f64::consts::PI { f64::NEG_INFINITY } else { (0.5 * rotation).cos() }
}

fn check_isometry(what: &str, x: &Isometry3<f64>) -> Result<()> {
    for (i, v) in x.translation.vector.iter().chain(x.rotation.coords.iter()).enumerate() {
        check_finite(|| format!("{what} ({})", ["x", "y", "z", "qx", "qy", "qz", "qw"][i]), *v)?;
    }
    for (i, v) in x.translation.vector.iter().enumerate() {
        check_length(|| format!("{what} ({})", ["x", "y", "z"][i]), *v)?;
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

    fn links(&self) -> Option<&[LinkId]> {
        Some(std::slice::from_ref(&self.link))
    }

    /// A goal reads its link's frame only.
    fn turn_periodic(&self) -> bool {
        true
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
        let x = self.tool_frame(ctx.kinematics.frame(self.link));
        let e = self.residual_of(&x, r);
        let Some(jac) = jacobian else { return };
        let p = x.translation.vector;
        let rot0 = if self.has_position() { 3 } else { 0 };
        // The rotation rows' map from a column's angular velocity: diag(√w_r) · J_l⁻¹.
        let wr = if self.has_rotation() {
            let jl_inv = so3::left_jacobian_inverse_at(&e, &(x.rotation * self.target.rotation.inverse()));
            nalgebra::Matrix3::from_fn(|a, b| self.sqrt_wr[a] * jl_inv[(a, b)])
        } else {
            nalgebra::Matrix3::zeros()
        };
        let (has_p, has_r) = (self.has_position(), self.has_rotation());
        let (sp, dim) = (self.sqrt_wp, self.dim());
        ctx.kinematics.for_each_column(ctx.rig, self.link, &p, |d, lin, ang| {
            // The column's rows of this goal are contiguous (J is column-major).
            let mut col = jac.column_mut(d);
            let col = &mut col.as_mut_slice()[..dim];
            if has_p {
                for a in 0..3 {
                    col[a] += sp[a] * lin[a];
                }
            }
            if has_r {
                let w = wr * ang;
                for a in 0..3 {
                    col[rot0 + a] += w[a];
                }
            }
        });
    }
}
