//! # kinetik-lsq
//!
//! Bounded nonlinear least squares on kinetik problems, shared by the Gauss-Newton and
//! Levenberg-Marquardt solvers: `min ‖r(θ)‖²` subject to `l ≤ θ ≤ u`.
//!
//! - [`normal`]: the normal equations `JᵀJ s = −Jᵀr` of the linearised residual, formed from
//!   the problem's dense rows plus its diagonal blocks, with kernels in which n is a constant up
//!   to 8 parameters, and the dual (m×m) form for problems with fewer residuals than parameters.
//! - [`bounded`]: the active set, the damped solve over the free parameters, and pinning the
//!   parameters a step would carry across a bound (projected Newton, Bertsekas 1982).
//! - [`linalg`]: in-place Cholesky factorisations, plain and pivoted (rank-revealing).
//! - [`iterate`]: [`LeastSquares`], which runs a [`StepRule`] on kinetik-core's one driver.
//!
//! A solver crate implements [`StepRule`] for its options type: how to turn `g`, `JᵀJ` and the
//! bounds into an accepted trial. The maths is in `docs/design.md` ("Bounded steps").

pub mod bounded;
pub mod iterate;
pub mod linalg;
pub mod normal;

pub use iterate::{LeastSquares, LsqBuffers, StepRule};
pub use normal::NormalEquations;
