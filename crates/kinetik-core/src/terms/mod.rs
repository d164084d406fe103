//! Residual blocks: goals, regularisers, priors and penalties (eqs. 17–25 of the notes).
//!
//! A problem's cost is `f(θ) = ‖r(θ)‖²`, with `r` the stack of every block's residuals. Every
//! weight is given in *cost* units — it multiplies the block's squared norm — so a block stores
//! `√w` and multiplies its residual by it: `w‖e‖² = ‖√w·e‖²`. The maths of each block and its
//! Jacobian is derived in `docs/design.md`.
//!
//! - [`goals`]: end-effector goals (eqs. 17, 20–21);
//! - [`priors`]: regularisation (eqs. 22–23), the nearest-pose and Gaussian priors;
//! - [`penalties`]: soft constraints (eqs. 18–19 and 25).

use std::any::Any;
use std::fmt;

use nalgebra::DMatrixViewMut;

use crate::error::Result;
use crate::kinematics::Kinematics;
use crate::rig::{LinkId, Rig};

pub mod goals;
pub mod penalties;
pub mod priors;

pub use goals::{Goal, GoalError, GoalKind};
pub use penalties::{Constraint, ConstraintPenalty, JointLimitPenalty, OneSidedPenalty, Side};
pub use priors::{GaussianPrior, PosePrior, Regularization};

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

/// The smallest constraint value of a [required](Term::required) term, and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slack {
    /// `min C(θ)`: ≥ 0 when satisfied (a clearance in metres).
    pub value: f64,
    /// Which of the term's constraints it is (the term's own numbering, e.g. a pair of links).
    pub at: usize,
}

/// A block of residuals over the joint vector, in the manner of a Ceres cost function.
///
/// Implement it for custom objectives; the built-in blocks implement it too. Add any term with
/// [`Problem::add_term`](crate::Problem::add_term); [`Problem::term_mut`](crate::Problem::term_mut)
/// gives it back by its concrete type.
pub trait Term: Any + Send + Sync + fmt::Debug {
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
    /// The links whose frames the term reads, if it can list them; forward kinematics then
    /// computes only those frames and the movable joints above them (a humanoid's head and
    /// fingers are skipped when no term reads them). A term that lists its links must read no
    /// other link's frame, and the list must not change for the life of the term. Default:
    /// none for a term that does not [use kinematics](Self::uses_kinematics), else `None`
    /// (every frame: always right).
    fn links(&self) -> Option<&[LinkId]> {
        if self.uses_kinematics() { None } else { Some(&[]) }
    }

    /// Whether the residual is the same at θ and at θ with a revolute joint's angle a whole turn
    /// (2π) away: true of a term computed from link frames alone (goals, clearances), false of
    /// one that measures the angles themselves (a regulariser, a prior). While every term of a
    /// problem says `true`, angles whose range spans a turn wrap instead of stopping at their
    /// limits ([`Bounds`](crate::Bounds)). Read when the term is added, so the answer must not
    /// change for the life of the term. Default `false`, which is always safe.
    fn turn_periodic(&self) -> bool {
        false
    }

    /// Whether the rows are structurally diagonal: exactly n rows, row i depending on θᵢ alone
    /// (so its Jacobian is diagonal). Solvers then form `JᵀJ` from the other rows plus a
    /// diagonal ([`RowStructure`](crate::RowStructure)). Default `false`; a term that says
    /// `true` must have `dim() == n` (checked when it is added) and write only the diagonal of
    /// its Jacobian: the other entries are zero and are not cleared between evaluations.
    fn diagonal(&self) -> bool {
        false
    }
    /// Whether the term is a requirement of success, such as a collision clearance: a solve
    /// then succeeds only where [`slack`](Self::slack) is ≥ 0, the goal tolerance test waits
    /// for it, and the driver's goal-priority stage keeps the term with the goals. Default
    /// `false`: other terms only choose among the goals' solutions.
    fn required(&self) -> bool {
        false
    }
    /// For a [required](Self::required) term: the smallest value of its constraints
    /// `C(θ) ≥ 0` at the point of `ctx`, computed from scratch (it runs only where the goals
    /// are met, and once per finished attempt), with an index the term can name (for a
    /// clearance: the pair of bodies). NaN counts as violated. Default `None`.
    fn slack(&self, ctx: &EvalContext<'_>) -> Option<Slack> {
        let _ = ctx;
        None
    }
    /// For a [required](Self::required) term: the slack below which a point that meets the goals
    /// is beyond rescue, so an attempt that reaches the goals that deep in violation is given up
    /// for a restart (while restarts remain) instead of running the whole problem from there
    /// (docs/collision.md, "Solving"). Default `None`: always run it.
    fn rescue_limit(&self) -> Option<f64> {
        None
    }
    /// For a [required](Self::required) term: a slack at or above which every residual of the
    /// term is zero (a clearance term: its margin). Where the driver has just found the slack
    /// that high, it takes the term's share of the cost as zero instead of evaluating the term
    /// again. A term that says `Some(s)` must write only zeros wherever its slack is ≥ s.
    /// Default `None`: always evaluate.
    fn inactive_above(&self) -> Option<f64> {
        None
    }

    /// Whether the constraints hold at the point of `ctx`: [`slack`](Self::slack) ≥ 0 (or
    /// none). The driver's goal test calls it at every iteration that meets the goals; a term
    /// can answer it more cheaply than it finds the smallest slack (any violated constraint
    /// settles it).
    fn constraints_hold(&self, ctx: &EvalContext<'_>) -> bool {
        self.slack(ctx).is_none_or(|s| s.value >= 0.0)
    }
    /// Writes all `dim()` residuals into `residual` and, if asked, the `dim() × n` Jacobian into
    /// `jacobian`, which the caller has zeroed (for a [diagonal](Self::diagonal) term: whose
    /// off-diagonal entries are zero).
    fn evaluate(&self, ctx: &EvalContext<'_>, residual: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>);
}
