//! # kinetik
//!
//! Inverse kinematics for Rust as regularised nonlinear least squares, with pluggable solvers.
//! This facade re-exports [`kinetik_core`] (rigs, FK, Jacobians, goals, penalties, the
//! [`Solver`] trait and [`SolveReport`]) and the solver crates enabled by features:
//!
//! | feature | what | default |
//! |---|---|---|
//! | `lm` | native Levenberg-Marquardt ([`lm`]) | yes |
//! | `gauss-newton` | native Gauss-Newton ([`gauss_newton`]) | yes |
//! | `ccd` | Cyclic Coordinate Descent ([`ccd`]) | yes |
//! | `minpack` | the `levenberg-marquardt` crate as a backend (`kinetik::backends`) | no |
//! | `argmin` | argmin's Gauss-Newton and L-BFGS as backends (`kinetik::backends`) | no |
//! | `urdf` | URDF files → rigs (`kinetik::urdf`) | no |
//! | `collision` | collision-aware IK: link geometry, obstacles, the clearance term (`kinetik::collision`) | no |
//! | `parallel` | batch solving over threads (`kinetik::batch`, std scoped threads) | no |
//!
//! Programs that take the solver from configuration use [`SolverKind`]:
//!
//! ```
//! use kinetik::{SolverKind, SolverConfig, rigs, Goal, Problem, Solver};
//! use kinetik::kinematics::link_pose;
//!
//! let rig = rigs::ur5();
//! let tip = rig.link_id(rigs::TIP)?;
//! let target = link_pose(&rig, tip, &[0.3, -1.2, 1.0, -0.5, 1.1, 0.2])?;
//! let mut problem = Problem::new(rig.clone());
//! problem.add_goal(Goal::pose(tip, target))?;
//!
//! let kind: SolverKind = "lm".parse()?;
//! let mut solver = kind.build(&SolverConfig::default())?;
//! let report = solver.solve(&problem, &rig.zero_pose())?;
//! println!("{}", report.brief());
//! # Ok::<(), kinetik::Error>(())
//! ```

use std::fmt;
use std::str::FromStr;

/// The core crate itself (its `Error` is shadowed here by the facade's [`Error`]).
pub use kinetik_core;
pub use kinetik_core::*;

#[cfg(any(feature = "minpack", feature = "argmin"))]
pub use kinetik_backends as backends;
#[cfg(feature = "ccd")]
pub use kinetik_ccd as ccd;
#[cfg(feature = "collision")]
pub use kinetik_collision as collision;
#[cfg(feature = "gauss-newton")]
pub use kinetik_gauss_newton as gauss_newton;
#[cfg(feature = "lm")]
pub use kinetik_lm as lm;
#[cfg(feature = "urdf")]
pub use kinetik_urdf as urdf;

#[cfg(feature = "parallel")]
pub mod batch;
pub mod nearest;

/// Errors of the facade: a core error, or a solver name that is unknown or not compiled in.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// From kinetik-core.
    #[error(transparent)]
    Core(#[from] kinetik_core::Error),
    /// A solver name that kinetik does not know.
    #[error("unknown solver `{name}` (known: {known})")]
    UnknownSolver {
        /// The name given.
        name: String,
        /// The names kinetik knows.
        known: String,
    },
    /// A solver that exists but whose feature was not enabled in this build.
    #[error("solver `{name}` is not compiled in: build kinetik with the `{feature}` feature")]
    NotCompiled {
        /// The solver.
        name: &'static str,
        /// The cargo feature that brings it.
        feature: &'static str,
    },
}

/// Every solver kinetik knows, compiled in or not. Parsed from and printed as its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SolverKind {
    /// `ccd`: Cyclic Coordinate Descent (feature `ccd`).
    Ccd,
    /// `gauss-newton`: native Gauss-Newton (feature `gauss-newton`).
    GaussNewton,
    /// `lm`: native Levenberg-Marquardt (feature `lm`).
    Lm,
    /// `minpack-lm`: the `levenberg-marquardt` crate (feature `minpack`).
    MinpackLm,
    /// `argmin-gauss-newton`: argmin's Gauss-Newton with line search (feature `argmin`).
    ArgminGaussNewton,
    /// `argmin-lbfgs`: argmin's L-BFGS on f and ∇f (feature `argmin`).
    ArgminLbfgs,
}

impl SolverKind {
    /// All kinds, native first.
    pub const ALL: [SolverKind; 6] = [
        SolverKind::Lm,
        SolverKind::GaussNewton,
        SolverKind::Ccd,
        SolverKind::MinpackLm,
        SolverKind::ArgminGaussNewton,
        SolverKind::ArgminLbfgs,
    ];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Ccd => "ccd",
            SolverKind::GaussNewton => "gauss-newton",
            SolverKind::Lm => "lm",
            SolverKind::MinpackLm => "minpack-lm",
            SolverKind::ArgminGaussNewton => "argmin-gauss-newton",
            SolverKind::ArgminLbfgs => "argmin-lbfgs",
        }
    }

    /// The cargo feature that compiles it in.
    pub fn feature(self) -> &'static str {
        match self {
            SolverKind::Ccd => "ccd",
            SolverKind::GaussNewton => "gauss-newton",
            SolverKind::Lm => "lm",
            SolverKind::MinpackLm => "minpack",
            SolverKind::ArgminGaussNewton | SolverKind::ArgminLbfgs => "argmin",
        }
    }

    /// Whether this build has it.
    pub fn is_available(self) -> bool {
        match self {
            SolverKind::Ccd => cfg!(feature = "ccd"),
            SolverKind::GaussNewton => cfg!(feature = "gauss-newton"),
            SolverKind::Lm => cfg!(feature = "lm"),
            SolverKind::MinpackLm => cfg!(feature = "minpack"),
            SolverKind::ArgminGaussNewton | SolverKind::ArgminLbfgs => cfg!(feature = "argmin"),
        }
    }

    /// The kinds compiled into this build.
    pub fn available() -> impl Iterator<Item = SolverKind> {
        Self::ALL.into_iter().filter(|k| k.is_available())
    }

    /// The shared options this kind uses by default: [`SolverOptions::default`], except CCD's
    /// 500 sweeps (it needs more, cheaper, iterations than GN/LM need steps). [`build`](Self::build)
    /// adds a goal tolerance a tenth of the restart tolerances when the options are left to it.
    pub fn default_options(self) -> SolverOptions {
        match self {
            SolverKind::Ccd => SolverOptions { max_iterations: 500, ..SolverOptions::default() },
            _ => SolverOptions::default(),
        }
    }

    /// The options [`build`](Self::build) gives this kind when `config.options` is `None`:
    /// [`default_options`](Self::default_options), stopping once every goal is within a tenth of
    /// `restarts`' success tolerances (further digits would cost iterations that no caller of
    /// the success test sees).
    pub fn options_for(self, restarts: &RestartOptions) -> SolverOptions {
        SolverOptions {
            goal_tolerance: Some(GoalTolerance {
                position: restarts.position_tolerance / 10.0,
                rotation: restarts.rotation_tolerance / 10.0,
            }),
            ..self.default_options()
        }
    }

    /// A [`Tracker`] with kinetik's tracking defaults: restarts near the last frame's solution
    /// first ([`RestartOrder::Near`]), eq. 23 with ε = [`TRACKING_SMOOTHING`], and a pull of
    /// [`TRACKING_REST_PULL`] towards the middle of the limits, from the pose `q0`.
    pub fn tracker(self, problem: Problem, q0: &[f64]) -> Result<Tracker<Box<dyn Solver + Send>>, Error> {
        let restarts = RestartOptions { order: RestartOrder::Near, ..RestartOptions::default() };
        let solver = self.build(&SolverConfig { options: None, restarts })?;
        let mid = problem.rig().mid_pose();
        Ok(Tracker::new(problem, solver, q0, TRACKING_SMOOTHING)?.with_rest_pose(&mid, TRACKING_REST_PULL)?)
    }

    /// A solver of this kind with `config`, or [`Error::NotCompiled`]. With restarts (the
    /// default, [`RestartOptions::default`]), every kind is wrapped in [`Restarting`], the one
    /// restart path; `config.options = None` gives [`options_for`](Self::options_for).
    pub fn build(self, config: &SolverConfig) -> Result<Box<dyn Solver + Send>, Error> {
        if let Some(o) = &config.options {
            o.validate()?;
        }
        config.restarts.validate()?;
        let solver = self.build_single(config.options.clone().unwrap_or_else(|| self.options_for(&config.restarts)))?;
        Ok(if config.restarts.max_restarts == 0 {
            solver
        } else {
            let budget = config.options.as_ref().and_then(|o| o.time_budget);
            Box::new(Restarting::new(solver, config.restarts.clone(), budget))
        })
    }

    /// One solver of this kind with shared options `solver` and its own defaults otherwise.
    #[allow(unused_variables)]
    fn build_single(self, solver: SolverOptions) -> Result<Box<dyn Solver + Send>, Error> {
        match self {
            #[cfg(feature = "lm")]
            SolverKind::Lm => Ok(Box::new(lm::LevenbergMarquardt::new(lm::LmOptions { solver, ..Default::default() }))),
            #[cfg(feature = "gauss-newton")]
            SolverKind::GaussNewton => Ok(Box::new(gauss_newton::GaussNewton::new(gauss_newton::GaussNewtonOptions {
                solver,
                ..Default::default()
            }))),
            #[cfg(feature = "ccd")]
            SolverKind::Ccd => Ok(Box::new(ccd::Ccd::new(ccd::CcdOptions { solver, ..Default::default() }))),
            #[cfg(feature = "minpack")]
            SolverKind::MinpackLm => {
                Ok(Box::new(backends::minpack::MinpackLm::new(backends::minpack::MinpackLmOptions {
                    solver,
                    ..Default::default()
                })))
            }
            #[cfg(feature = "argmin")]
            SolverKind::ArgminGaussNewton => {
                Ok(Box::new(backends::argmin::ArgminGaussNewton::new(backends::argmin::ArgminGaussNewtonOptions {
                    solver,
                    ..Default::default()
                })))
            }
            #[cfg(feature = "argmin")]
            SolverKind::ArgminLbfgs => {
                Ok(Box::new(backends::argmin::ArgminLbfgs::new(backends::argmin::ArgminLbfgsOptions {
                    solver,
                    ..Default::default()
                })))
            }
            #[allow(unreachable_patterns)]
            _ => Err(Error::NotCompiled { name: self.name(), feature: self.feature() }),
        }
    }
}

impl fmt::Display for SolverKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SolverKind {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self, Error> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| Error::UnknownSolver { name: s.to_owned(), known: Self::ALL.map(|k| k.name()).join(", ") })
    }
}

/// Settings every solver kind takes: the shared options and restarts. The default is the
/// configuration that measured best (docs/design.md, "Defaults"): each kind's own options,
/// stopping at a tenth of the success tolerances, and restarts on.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SolverConfig {
    /// Iteration limits, tolerances, time budget, history; `None` keeps each solver's own
    /// defaults (CCD, for one, allows more of its cheap sweeps than GN/LM allow steps), with a
    /// goal tolerance from `restarts` ([`SolverKind::options_for`]).
    pub options: Option<SolverOptions>,
    /// Restarts, and the success tolerances they test (on by default: [`RestartOptions`]).
    pub restarts: RestartOptions,
}

/// The README's examples, compiled and run as doctests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
