//! What a solve did: the [`SolveReport`] (modelled on Ceres' `Solver::Summary`), its
//! [`Termination`] and the per-iteration [`IterationRecord`]s.

use std::fmt::{self, Write as _};
use std::time::{Duration, Instant};

use crate::problem::{Problem, Workspace};
use crate::terms::GoalError;

/// Why a solve stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Termination {
    /// Not yet run.
    NotStarted,
    /// `f(θ) ≤ cost_tolerance`: the goals are met (up to regularisation).
    CostTolerance,
    /// Every goal within [`SolverOptions::goal_tolerance`](crate::SolverOptions::goal_tolerance).
    GoalTolerance,
    /// The relative decrease of f over an iteration fell below `cost_decrease_tolerance`.
    CostDecreaseTolerance,
    /// The step fell below `step_tolerance`.
    StepTolerance,
    /// The projected gradient fell below `gradient_tolerance`: a (local or constrained) minimum.
    GradientTolerance,
    /// `max_iterations` reached.
    MaxIterations,
    /// `time_budget` used up.
    TimeBudget,
    /// No step could decrease f (e.g. damping hit its ceiling); θ is the best point found.
    Stalled,
    /// Evaluation produced NaN or inf; θ is the last finite point.
    NumericalFailure,
    /// Given up while restarts remained: the cost stagnated above the goal tolerance
    /// ([`StagnationRule`](crate::StagnationRule)), so a fresh start was cheaper.
    Abandoned,
}

impl Termination {
    /// Whether the solver stopped because a convergence test passed (not a budget or failure).
    pub fn converged(self) -> bool {
        matches!(
            self,
            Termination::CostTolerance
                | Termination::GoalTolerance
                | Termination::CostDecreaseTolerance
                | Termination::StepTolerance
                | Termination::GradientTolerance
        )
    }

    /// Why the solve stopped, worded for a user (the line after the outcome in
    /// [`SolveReport::brief`]).
    pub fn message(self) -> &'static str {
        match self {
            Termination::NotStarted => "not started",
            Termination::CostTolerance => "converged: the cost fell below its tolerance",
            Termination::GoalTolerance => "every goal is within its tolerance",
            Termination::CostDecreaseTolerance => "converged: the cost stopped decreasing",
            Termination::StepTolerance => "converged: the steps became negligible",
            Termination::GradientTolerance => "converged to a minimum: the gradient vanished",
            Termination::MaxIterations => "the iteration cap was reached",
            Termination::TimeBudget => "the time budget ran out",
            Termination::Stalled => "no step lowered the cost any further (a minimum, or a singular pose)",
            Termination::NumericalFailure => "a value became NaN or infinite",
            Termination::Abandoned => "given up for a restart: the cost stopped improving above the tolerance",
        }
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

/// One iteration of a solve, for convergence plots (Ceres' `IterationSummary`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IterationRecord {
    /// Iteration number, from 1.
    pub iteration: usize,
    /// f after the iteration.
    pub cost: f64,
    /// Decrease of f over the iteration (≥ 0 for an accepted step).
    pub cost_change: f64,
    /// Max-norm of the projected gradient at the new point (NaN if the solver does not compute it).
    pub gradient_norm: f64,
    /// ‖Δθ‖ of the step tried.
    pub step_norm: f64,
    /// Damping λ (LM) or 0.
    pub damping: f64,
    /// Whether the step was accepted.
    pub accepted: bool,
}

/// The smallest slack of a solution's [required](crate::Term::required) terms, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintSlack {
    /// The block (in residual order, as [`Problem::term`]) whose slack it is.
    pub block: usize,
    /// The slack, `min C(θ)` (m for a clearance); negative when violated.
    pub value: f64,
    /// The term's index of the constraint (for a clearance term: its pair).
    pub at: usize,
}

impl ConstraintSlack {
    fn of(problem: &Problem, q: &[f64], ws: &Workspace) -> Option<Self> {
        problem.slack(q, &ws.kinematics).map(Self::from_block)
    }

    /// From [`Problem::slack`]'s block and slack.
    fn from_block((block, s): (usize, crate::terms::Slack)) -> Self {
        ConstraintSlack { block, value: s.value, at: s.at }
    }
}

/// What a solve did, modelled on Ceres' `Solver::Summary`.
///
/// Reuse one report across solves with [`Solver::solve_into`](crate::Solver::solve_into): its vectors keep their capacity,
/// so a warm solve allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveReport {
    /// Name of the solver that produced it.
    pub solver: &'static str,
    /// Why it stopped.
    pub termination: Termination,
    /// f(θ₀) (after clamping θ₀ into the bounds). With required terms, NaN where it is not
    /// computed: with [`SolverOptions::record_initial_cost`](crate::SolverOptions::record_initial_cost)
    /// off, and in the report of a later attempt ([`Attempt::repeat`](crate::Attempt::repeat);
    /// a solve's report has the first attempt's).
    pub initial_cost: f64,
    /// f(θ) at the returned θ.
    pub final_cost: f64,
    /// Iterations run (sweeps for CCD).
    pub iterations: usize,
    /// Residual (cost) evaluations.
    pub residual_evaluations: usize,
    /// Jacobian evaluations.
    pub jacobian_evaluations: usize,
    /// Restarts used (0 unless the solver restarts).
    pub restarts: usize,
    /// Wall time of the solve.
    pub elapsed: Duration,
    /// The solution θ, always finite and within the problem's bounds.
    pub q: Vec<f64>,
    /// Per-goal errors at θ, in goal order.
    pub goal_errors: Vec<GoalError>,
    /// The smallest slack of the problem's [required](crate::Term::required) terms at θ (the
    /// closest pair's clearance), `None` if it has none. A solve with a negative slack has not
    /// succeeded, whatever its goal errors.
    pub constraint: Option<ConstraintSlack>,
    /// Per-iteration records, if `record_history` was set.
    pub history: Vec<IterationRecord>,
}

impl Default for SolveReport {
    fn default() -> Self {
        SolveReport {
            solver: "",
            termination: Termination::NotStarted,
            initial_cost: f64::NAN,
            final_cost: f64::NAN,
            iterations: 0,
            residual_evaluations: 0,
            jacobian_evaluations: 0,
            restarts: 0,
            elapsed: Duration::ZERO,
            q: Vec::new(),
            goal_errors: Vec::new(),
            constraint: None,
            history: Vec::new(),
        }
    }
}

impl SolveReport {
    /// Clears counters and vectors (keeping capacity) for a new solve by `solver`.
    pub fn reset(&mut self, solver: &'static str) {
        self.solver = solver;
        self.termination = Termination::NotStarted;
        self.initial_cost = f64::NAN;
        self.final_cost = f64::NAN;
        self.iterations = 0;
        self.residual_evaluations = 0;
        self.jacobian_evaluations = 0;
        self.restarts = 0;
        self.elapsed = Duration::ZERO;
        self.q.clear();
        self.goal_errors.clear();
        self.constraint = None;
        self.history.clear();
    }

    /// Largest position error over the goals (m).
    pub fn max_position_error(&self) -> f64 {
        crate::numeric::max_or_nan(self.goal_errors.iter().map(|e| e.position))
    }

    /// Largest rotation error over the goals (rad).
    pub fn max_rotation_error(&self) -> f64 {
        crate::numeric::max_or_nan(self.goal_errors.iter().map(|e| e.rotation))
    }

    /// Whether every goal is within `pos_tol` metres and `rot_tol` radians.
    pub fn goals_met(&self, pos_tol: f64, rot_tol: f64) -> bool {
        self.max_position_error() <= pos_tol && self.max_rotation_error() <= rot_tol
    }

    /// Whether the constraints of the required terms hold (no slack below 0, none NaN); `true`
    /// without required terms.
    pub fn constraints_hold(&self) -> bool {
        self.constraint.is_none_or(|c| c.value >= 0.0)
    }

    /// Success: every goal within the tolerances and every required constraint holding.
    pub fn succeeded(&self, pos_tol: f64, rot_tol: f64) -> bool {
        self.goals_met(pos_tol, rot_tol) && self.constraints_hold()
    }

    /// One line, like Ceres' `BriefReport()`, leading with the outcome: whether the goals are
    /// met within the default success tolerances ([`RestartOptions`](crate::RestartOptions):
    /// 1e-4 m, 1e-3 rad), the largest errors, iterations, restarts and time; then the solver
    /// and why it stopped.
    pub fn brief(&self) -> String {
        let d = crate::RestartOptions::default();
        let outcome = if self.goal_errors.is_empty() {
            "no goals"
        } else if !self.goals_met(d.position_tolerance, d.rotation_tolerance) {
            "goals not met"
        } else if self.constraints_hold() {
            "goals met"
        } else {
            "goals met but constraints violated"
        };
        let slack = self.constraint.map_or_else(String::new, |c| format!("; smallest slack {:.2e}", c.value));
        format!(
            "{outcome}: errors {:.2e} m, {:.2e} rad{slack}; {} iterations, {} restarts, {:?}; {} stopped: {} (cost {:.3e} -> {:.3e})",
            self.max_position_error(),
            self.max_rotation_error(),
            self.iterations,
            self.restarts,
            self.elapsed,
            self.solver,
            self.termination,
            self.initial_cost,
            self.final_cost,
        )
    }

    /// A multi-line report with the history, like Ceres' `FullReport()`.
    pub fn full(&self) -> String {
        let mut s = self.brief();
        let _ = write!(
            s,
            "\n  evaluations: {} residual, {} jacobian; restarts {}",
            self.residual_evaluations, self.jacobian_evaluations, self.restarts
        );
        for (i, e) in self.goal_errors.iter().enumerate() {
            let _ = write!(s, "\n  goal {i}: {:.3e} m, {:.3e} rad", e.position, e.rotation);
        }
        if !self.history.is_empty() {
            s.push_str("\n  iter        cost      change   |grad|     |step|    damping  accepted");
            for h in &self.history {
                let _ = write!(
                    s,
                    "\n  {:4} {:11.4e} {:11.4e} {:9.2e} {:10.2e} {:10.2e}  {}",
                    h.iteration, h.cost, h.cost_change, h.gradient_norm, h.step_norm, h.damping, h.accepted
                );
            }
        }
        s
    }

    /// Fills `q`, `final_cost`, `goal_errors` and `elapsed` at the end of a solve: the one place
    /// every solver finishes through, so reports are comparable. Runs one FK and one cost
    /// evaluation at `q` (counted).
    pub fn finish(&mut self, problem: &Problem, q: &[f64], ws: &mut Workspace, started: Instant) {
        self.q.clear();
        self.q.extend_from_slice(q);
        self.final_cost = problem.evaluate_unchecked(q, ws, false);
        self.residual_evaluations += 1;
        problem.goal_errors_from_frames(&ws.kinematics, &mut self.goal_errors);
        self.constraint = ConstraintSlack::of(problem, q, ws);
        self.elapsed = started.elapsed();
    }

    /// Like [`finish`](Self::finish) when `ws` already holds the evaluation at `q` with cost `f`
    /// (the accepted point of a least-squares solver): no evaluation is repeated.
    pub fn finish_evaluated(&mut self, problem: &Problem, q: &[f64], f: f64, ws: &Workspace, started: Instant) {
        self.finish_with_slack(problem, q, f, ws, problem.slack(q, &ws.kinematics), started);
    }

    /// [`finish_evaluated`](Self::finish_evaluated) with the required terms' smallest slack at
    /// `q` already known (`slack`, as [`Problem::slack`] gives it), so it is not searched for
    /// again.
    pub(crate) fn finish_with_slack(
        &mut self,
        problem: &Problem,
        q: &[f64],
        f: f64,
        ws: &Workspace,
        slack: Option<(usize, crate::terms::Slack)>,
        started: Instant,
    ) {
        self.q.clear();
        self.q.extend_from_slice(q);
        self.final_cost = f;
        problem.goal_errors_from_frames(&ws.kinematics, &mut self.goal_errors);
        self.constraint = slack.map(ConstraintSlack::from_block);
        self.elapsed = started.elapsed();
    }

    /// [`finish`](Self::finish), but never with a point worse than `start` (the clamped start,
    /// whose cost is `initial_cost`): if `q` costs more, the report returns `start` and says
    /// [`Termination::Stalled`]. For backends whose own iterate is clamped into the bounds after
    /// the fact, which can cost more than where they began.
    pub fn finish_no_worse(
        &mut self,
        problem: &Problem,
        q: &[f64],
        start: &[f64],
        ws: &mut Workspace,
        started: Instant,
    ) {
        self.finish(problem, q, ws, started);
        if self.final_cost.is_nan() || self.final_cost > self.initial_cost {
            self.termination = Termination::Stalled;
            self.finish(problem, start, ws, started);
        }
    }
}

#[cfg(test)]
mod brief_tests {
    use super::*;
    use crate::terms::GoalError;

    /// The one-line summary leads with the outcome (issue 15: a met solve read "no decreasing
    /// step found after 12 iterations"), judged by the default success tolerances.
    #[test]
    fn brief_leads_with_the_outcome() {
        let mut r = SolveReport { termination: Termination::Stalled, iterations: 12, ..Default::default() };
        r.goal_errors = vec![GoalError { position: 3e-6, rotation: 1e-5 }];
        assert!(r.brief().starts_with("goals met: errors 3.00e-6 m"), "{}", r.brief());
        r.goal_errors[0].position = 2e-4;
        assert!(r.brief().starts_with("goals not met"), "{}", r.brief());
        r.goal_errors[0].position = f64::NAN;
        assert!(r.brief().starts_with("goals not met"), "a NaN error is not met: {}", r.brief());
        r.goal_errors.clear();
        assert!(r.brief().starts_with("no goals"), "{}", r.brief());
    }
}
