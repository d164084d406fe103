//! # kinetik-backends
//!
//! External optimisers on kinetik problems, behind [`Solver`](kinetik_core::Solver), for
//! comparison with the native solvers on the same rigs:
//!
//! | feature | module | solvers |
//! |---|---|---|
//! | `argmin` | [`argmin`](mod@crate::argmin) | argmin's Gauss-Newton with line search, and L-BFGS |
//! | `minpack` | [`minpack`] | the `levenberg-marquardt` crate (a MINPACK port) |
//!
//! None of them handles bounds, so every backend treats the joint limits the same way
//! (`common`): `n` penalty rows `k·((lᵢ − θᵢ)⁺ + (θᵢ − uᵢ)⁺)` appended to the residual, the
//! result clamped into the bounds afterwards (recorded in a [`ClampLog`]), and never a result
//! worse than the start ([`SolveReport::finish_no_worse`](kinetik_core::SolveReport::finish_no_worse)).

#[cfg(feature = "argmin")]
pub mod argmin;
#[cfg(any(feature = "argmin", feature = "minpack"))]
mod common;
#[cfg(feature = "minpack")]
pub mod minpack;

#[cfg(any(feature = "argmin", feature = "minpack"))]
pub use common::ClampLog;
