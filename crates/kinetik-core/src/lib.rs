//! # kinetik-core
//!
//! The foundation of kinetik: rigs, forward kinematics and Jacobians, and inverse kinematics
//! posed as the regularised nonlinear least-squares problem of the reference notes (eqs. 20–25):
//!
//! ```text
//! min_θ  ‖r(θ)‖²  subject to  l ≤ θ ≤ u,
//! r = [goal residuals; √ε(θ − θ_ref); prior; C(θ)⁻/√μ; …]
//! ```
//!
//! Data flows one way: a [`Rig`] (immutable) → a [`Problem`] (a stateless stack of residual
//! blocks over the rig, plus [`Bounds`]) → a [`Solver`] (owns its scratch) → a [`SolveReport`].
//! This crate has no solver in it: it defines the problem, the [`Solver`] trait, the one
//! iteration loop every native solver runs on ([`driver`]) and the one restart path
//! ([`Restarting`]). `kinetik-ccd`, and `kinetik-gauss-newton` and `kinetik-lm` over
//! `kinetik-lsq`, implement the solvers. It depends only on nalgebra and thiserror, and is
//! usable alone.
//!
#![doc = include_str!("example.md")]

pub mod check;
pub mod driver;
mod error;
pub mod kinematics;
mod location;
pub mod numeric;
mod options;
mod problem;
mod report;
mod restarts;
mod rig;
pub mod rigs;
pub mod sampling;
pub mod so3;
mod solver;
pub mod terms;
pub mod text;
pub mod tracker;
mod trig;

pub use driver::StopRule;
pub use error::{Error, Result};
pub use kinematics::Kinematics;
pub use location::At;
pub use numeric::{LENGTH_LIMIT, MAX_DOF};
pub use options::{GoalTolerance, SolverOptions, nonneg, positive};
pub use problem::{Bounds, ColumnBlock, GoalId, Mask, Problem, RowStructure, TermId, Workspace};
pub use report::{ConstraintSlack, IterationRecord, SolveReport, Termination};
pub use restarts::{
    DEFAULT_MAX_RESTARTS, DEFAULT_MAX_RESTARTS_REQUIRED, RestartOptions, RestartOrder, Restarting, Stagnation,
    StagnationRule, default_max_restarts,
};
pub use rig::{Actuation, Joint, JointId, JointKind, JointSpec, Limits, Link, LinkId, Rig, RigBuilder};
pub use solver::{Abandon, Attempt, Solver, initial_point};
pub use terms::{
    Constraint, ConstraintPenalty, EvalContext, GaussianPrior, Goal, GoalError, GoalKind, JointLimitPenalty,
    OneSidedPenalty, PosePrior, Regularization, Side, Slack, Term,
};
pub use tracker::{PREDICTION_LIMIT, TRACKING_REST_PULL, TRACKING_SMOOTHING, Tracker, predicted_start};

/// Re-export of the nalgebra version kinetik is built on, so users need not pin it themselves.
pub use nalgebra;
