//! What every backend does the same way: the start of a solve, the joint limits as penalty
//! rows, and the clamped end.

use std::time::Instant;

use kinetik_core::{Bounds, Problem, Result, SolveReport, Workspace, initial_point};

/// How far a backend's own θ was outside the bounds before kinetik clamped it: the backends are
/// unconstrained, so the limits are only penalised and their result may leave the box.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ClampLog {
    last_violation: f64,
    clamped: usize,
}

impl ClampLog {
    /// How far (max over parameters, in the parameter's unit) the backend's θ was outside the
    /// bounds in the last solve, before the clamp; `0.0` if it was inside.
    pub fn last_bound_violation(&self) -> f64 {
        self.last_violation
    }

    /// Number of solves, since the solver was made, whose result had to be clamped.
    pub fn clamped_solves(&self) -> usize {
        self.clamped
    }
}

/// The start of a backend's solve: resets `report`, checks and clamps `q0`, checks the problem
/// and evaluates the start's cost into `initial_cost` (one residual evaluation). Returns the
/// clamped start and a workspace for the problem.
pub(crate) fn start(
    problem: &Problem,
    q0: &[f64],
    report: &mut SolveReport,
    name: &'static str,
) -> Result<(Vec<f64>, Workspace)> {
    report.reset(name);
    let mut q = Vec::with_capacity(problem.dof());
    initial_point(problem, q0, &mut q)?;
    let mut ws = problem.workspace();
    problem.check(&q, &ws)?;
    report.initial_cost = problem.evaluate_unchecked(&q, &mut ws, false);
    report.residual_evaluations = 1;
    Ok((q, ws))
}

/// The limit penalty of parameter `i` at `x`, `k·((lᵢ − x)⁺ + (x − uᵢ)⁺)`, and its derivative
/// (`∓k` outside, 0 inside; an infinite bound gives 0).
#[inline]
pub(crate) fn penalty_row(bounds: &Bounds, weight: f64, i: usize, x: f64) -> (f64, f64) {
    let (v, d) = Bounds::violation(x, bounds.lower()[i], bounds.upper()[i]);
    (weight * v, weight * d)
}

/// `Σᵢ penalty_row(i)²`: the limits' part of a backend's cost.
pub(crate) fn penalty_cost(bounds: &Bounds, weight: f64, q: &[f64]) -> f64 {
    q.iter().enumerate().map(|(i, &x)| penalty_row(bounds, weight, i, x).0.powi(2)).sum()
}

/// The end of a backend's solve: brings `q` into the bounds (recording it in `log`; an angle that
/// wraps goes by whole turns, `Bounds::project`) and finishes
/// `report` there, never with a point worse than `start`.
pub(crate) fn finish_clamped(
    problem: &Problem,
    q: &mut [f64],
    start: &[f64],
    log: &mut ClampLog,
    ws: &mut Workspace,
    report: &mut SolveReport,
    started: Instant,
) {
    let b = problem.bounds();
    log.last_violation = b.max_violation(q);
    if log.last_violation > 0.0 {
        log.clamped += 1;
        b.project(q);
    }
    // Clamping can cost more than the start did: never return worse than the start.
    report.finish_no_worse(problem, q, start, ws, started);
}
