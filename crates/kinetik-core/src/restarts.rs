//! Restarts: the one path by which every solver gets a global search.
//!
//! [`Restarting`] wraps any [`Solver`]: when an attempt misses the goal tolerances it starts
//! again from a configuration sampled within the bounds, and keeps the best result. Solvers that
//! run on the [driver](crate::driver) can also give up early on an attempt that stagnates while
//! restarts remain ([`StagnationRule`]); the others (external backends) run each attempt to its
//! end.

use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::options::nonneg;
use crate::problem::Problem;
use crate::report::SolveReport;
use crate::sampling::{SplitMix64, sample_within};
use crate::solver::{Abandon, Attempt, Solver};

/// Random restarts: when a solve ends with its goals not met, start again from a configuration
/// sampled uniformly within the bounds, with a seeded deterministic generator, and keep the best
/// result. Off by default (`max_restarts = 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct RestartOptions {
    /// How many restarts at most (0 = off, the default).
    pub max_restarts: usize,
    /// Seed of the sampler (SplitMix64). Default 0.
    pub seed: u64,
    /// A solve is good enough (no restart) when every goal is within this many metres. Default 1e-4.
    pub position_tolerance: f64,
    /// ... and this many radians. Default 1e-3.
    pub rotation_tolerance: f64,
    /// While restarts remain, an attempt is abandoned when it stagnates above the tolerance
    /// (see [`StagnationRule`]): it is heading for a local minimum, and a fresh start is cheaper
    /// than converging to it. `None` (the default) takes the solver's own measured rule
    /// (`kinetik_lm::STAGNATION`, `kinetik_gauss_newton::STAGNATION`; CCD never abandons).
    pub stagnation: Option<StagnationRule>,
}

impl Default for RestartOptions {
    fn default() -> Self {
        RestartOptions {
            max_restarts: 0,
            seed: 0,
            position_tolerance: 1e-4,
            rotation_tolerance: 1e-3,
            stagnation: None,
        }
    }
}

impl RestartOptions {
    /// Checks the tolerances and the stagnation rule.
    pub fn validate(&self) -> Result<()> {
        nonneg("position_tolerance", self.position_tolerance)?;
        nonneg("rotation_tolerance", self.rotation_tolerance)?;
        if let Some(rule) = self.stagnation {
            rule.validate()?;
        }
        Ok(())
    }

    /// Whether a finished solve met the goal tolerances.
    pub fn is_success(&self, r: &SolveReport) -> bool {
        r.goals_met(self.position_tolerance, self.rotation_tolerance)
    }
}

/// When an attempt counts as stagnating: its cost is above `position_tolerance²` and fell by less
/// than a factor `ratio` over the last `window` iterations. `window = 0` never fires. Each solver
/// crate states its own measured rule next to its step rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StagnationRule {
    /// Iterations looked back over (at most [`Stagnation::MAX_WINDOW`]).
    pub window: usize,
    /// The cost must have fallen below `ratio` times its value `window` iterations ago, in (0, 1].
    pub ratio: f64,
}

impl StagnationRule {
    /// Never abandon.
    pub const OFF: StagnationRule = StagnationRule { window: 0, ratio: 1.0 };

    /// Checks `ratio ∈ (0, 1]` and `window ≤ MAX_WINDOW`.
    pub fn validate(&self) -> Result<()> {
        if !(self.ratio > 0.0 && self.ratio <= 1.0) {
            return Err(Error::InvalidOption { name: "stagnation.ratio", reason: "must be in (0, 1]".into() });
        }
        if self.window > Stagnation::MAX_WINDOW {
            return Err(Error::InvalidOption {
                name: "stagnation.window",
                reason: format!("must be ≤ {}", Stagnation::MAX_WINDOW),
            });
        }
        Ok(())
    }
}

/// Detects an attempt that stagnates above the goal tolerance (see [`StagnationRule`]).
/// Fixed-size, no allocation.
#[derive(Debug, Clone)]
pub struct Stagnation {
    costs: [f64; Stagnation::MAX_WINDOW + 1],
    seen: usize,
    window: usize,
    ratio: f64,
    floor: f64,
}

impl Stagnation {
    /// Largest supported window.
    pub const MAX_WINDOW: usize = 31;

    /// A detector for `rule` (its window capped at [`MAX_WINDOW`](Self::MAX_WINDOW)); costs at
    /// or below `floor` never count as stagnating.
    pub fn new(rule: StagnationRule, floor: f64) -> Self {
        Stagnation {
            costs: [0.0; Self::MAX_WINDOW + 1],
            seen: 0,
            window: rule.window.min(Self::MAX_WINDOW),
            ratio: rule.ratio,
            floor,
        }
    }

    /// The detector for one attempt: `abandon`'s rule (or `own`, the solver's) while restarts
    /// remain, one that never fires otherwise.
    pub fn for_attempt(abandon: Option<&Abandon>, own: StagnationRule) -> Self {
        match abandon {
            Some(a) => Stagnation::new(a.rule.unwrap_or(own), a.floor),
            None => Stagnation::new(StagnationRule::OFF, 0.0),
        }
    }

    /// Records the cost after an iteration (or the initial cost); `true` means give up.
    pub fn push(&mut self, cost: f64) -> bool {
        if self.window == 0 {
            return false;
        }
        let slot = self.seen % (self.window + 1);
        self.costs[slot] = cost;
        self.seen += 1;
        if self.seen <= self.window {
            return false;
        }
        let old = self.costs[self.seen % (self.window + 1)];
        cost > self.floor && cost > self.ratio * old
    }
}

/// Gives any [`Solver`] random restarts (see [`RestartOptions`]): the one restart path, for the
/// native solvers and the backends alike. It runs the inner solver from `q0`, then from up to
/// `max_restarts` sampled starts while the result misses the tolerances and the time budget
/// lasts, and leaves the best result (meets the tolerances, else the lower final cost) with the
/// iteration and evaluation counts of all attempts added up and `restarts` set. Every attempt
/// but the last may be abandoned early (see [`Solver::solve_attempt`]).
///
/// Its buffers are reused across solves (no allocation once they have grown).
#[derive(Debug, Clone)]
pub struct Restarting<S> {
    /// The wrapped solver.
    pub inner: S,
    /// When and how to restart.
    pub restarts: RestartOptions,
    /// Wall-time budget over all attempts.
    pub time_budget: Option<Duration>,
    scratch: SolveReport,
    q_start: Vec<f64>,
}

impl<S: Solver> Restarting<S> {
    /// Wraps `inner`.
    pub fn new(inner: S, restarts: RestartOptions, time_budget: Option<Duration>) -> Self {
        Restarting { inner, restarts, time_budget, scratch: SolveReport::default(), q_start: Vec::new() }
    }
}

impl<S: Solver> Solver for Restarting<S> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        let restarts = &self.restarts;
        restarts.validate()?;
        let started = Instant::now();
        let attempt = |remaining: bool, repeat: bool| Attempt {
            started,
            repeat,
            abandon: remaining.then_some(Abandon {
                rule: restarts.stagnation,
                floor: restarts.position_tolerance * restarts.position_tolerance,
            }),
        };
        self.inner.solve_attempt(problem, q0, report, &attempt(restarts.max_restarts > 0, false))?;
        if restarts.max_restarts == 0 || restarts.is_success(report) {
            return Ok(());
        }
        let initial_cost = report.initial_cost;
        let (mut iters, mut res_evals, mut jac_evals) =
            (report.iterations, report.residual_evaluations, report.jacobian_evaluations);
        let mut rng = SplitMix64::new(restarts.seed);
        let (scratch, q_start) = (&mut self.scratch, &mut self.q_start);
        q_start.clear();
        q_start.resize(problem.dof(), 0.0);
        let mut used = 0;
        while used < restarts.max_restarts && !restarts.is_success(report) {
            if self.time_budget.is_some_and(|b| started.elapsed() >= b) {
                break;
            }
            sample_within(problem.bounds(), &mut rng, q_start);
            used += 1;
            self.inner.solve_attempt(problem, q_start, scratch, &attempt(used < restarts.max_restarts, true))?;
            iters += scratch.iterations;
            res_evals += scratch.residual_evaluations;
            jac_evals += scratch.jacobian_evaluations;
            let better = match (restarts.is_success(scratch), restarts.is_success(report)) {
                (true, false) => true,
                (false, true) => false,
                _ => scratch.final_cost < report.final_cost,
            };
            if better {
                std::mem::swap(report, scratch);
            }
        }
        report.initial_cost = initial_cost;
        report.iterations = iters;
        report.residual_evaluations = res_evals;
        report.jacobian_evaluations = jac_evals;
        report.restarts = used;
        report.elapsed = started.elapsed();
        Ok(())
    }
}
