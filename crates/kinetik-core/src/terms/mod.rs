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
use crate::rig::Rig;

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
    /// Whether the rows are structurally diagonal: exactly n rows, row i depending on θᵢ alone
    /// (so its Jacobian is diagonal). Solvers then form `JᵀJ` from the other rows plus a
    /// diagonal ([`RowStructure`](crate::RowStructure)). Default `false`; a term that says
    /// `true` must have `dim() == n` (checked when it is added) and write only the diagonal of
    /// its Jacobian: the other entries are zero and are not cleared between evaluations.
    fn diagonal(&self) -> bool {
        false
    }
    /// Writes all `dim()` residuals into `residual` and, if asked, the `dim() × n` Jacobian into
    /// `jacobian`, which the caller has zeroed (for a [diagonal](Self::diagonal) term: whose
    /// off-diagonal entries are zero).
    fn evaluate(&self, ctx: &EvalContext<'_>, residual: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>);
}
