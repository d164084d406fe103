//! The shared solver interface: [`Solver`], its [`SolverOptions`], and the [`SolveReport`].
//!
//! Every solver crate implements [`Solver`], so solvers can be swapped and compared on the same
//! problems. A solve that does not reach its tolerances is still `Ok`: the report's
//! [`Termination`] says why it stopped. `Err` is only for setup mistakes (wrong θ length, NaN).

use std::fmt::{self, Write as _};
use std::time::{Duration, Instant};

use crate::error::{Error, Result};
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
    /// Every goal within [`SolverOptions::goal_tolerance`].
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

    /// A human message.
    pub fn message(self) -> &'static str {
        match self {
            Termination::NotStarted => "not started",
            Termination::CostTolerance => "cost below tolerance",
            Termination::GoalTolerance => "every goal within the goal tolerance",
            Termination::CostDecreaseTolerance => "relative cost decrease below tolerance",
            Termination::StepTolerance => "step below tolerance",
            Termination::GradientTolerance => "gradient below tolerance",
            Termination::MaxIterations => "maximum iterations reached",
            Termination::TimeBudget => "time budget used up",
            Termination::Stalled => "no decreasing step found",
            Termination::NumericalFailure => "non-finite value in evaluation",
        }
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

/// Options every solver understands. Solver-specific options live in the solver crates.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverOptions {
    /// Iteration cap (an iteration is a sweep for CCD, a step for GN/LM). Default 100.
    pub max_iterations: usize,
    /// Stop when `f ≤ cost_tolerance`. Default `1e-14`: a position error near 1e-7 m.
    pub cost_tolerance: f64,
    /// Stop when an iteration decreases f by less than this fraction of f. Default `1e-12`.
    pub cost_decrease_tolerance: f64,
    /// Stop when `‖Δθ‖ ≤ step_tolerance · (‖θ‖ + step_tolerance)`. Default `1e-12`.
    pub step_tolerance: f64,
    /// Stop when the projected gradient's max-norm ≤ this. Default `1e-12`.
    pub gradient_tolerance: f64,
    /// Optional wall-time budget, checked once an iteration. Default none.
    pub time_budget: Option<Duration>,
    /// Record one [`IterationRecord`] per iteration in the report. Default off (no allocation).
    pub record_history: bool,
    /// Stop as soon as every goal is within these errors, whatever the rest of the cost
    /// (regularisation, priors) still says. Default none: converge fully. Frame-to-frame
    /// tracking uses it so that a frame costs one or two steps.
    pub goal_tolerance: Option<GoalTolerance>,
}

/// Goal errors below which a solve may stop ([`SolverOptions::goal_tolerance`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalTolerance {
    /// Metres.
    pub position: f64,
    /// Radians.
    pub rotation: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            max_iterations: 100,
            cost_tolerance: 1e-14,
            cost_decrease_tolerance: 1e-12,
            step_tolerance: 1e-12,
            gradient_tolerance: 1e-12,
            time_budget: None,
            record_history: false,
            goal_tolerance: None,
        }
    }
}

impl SolverOptions {
    /// Checks every field is in range.
    pub fn validate(&self) -> Result<()> {
        let nonneg = |name: &'static str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidOption { name, reason: format!("must be finite and ≥ 0, got {v}") })
            }
        };
        nonneg("cost_tolerance", self.cost_tolerance)?;
        nonneg("cost_decrease_tolerance", self.cost_decrease_tolerance)?;
        nonneg("step_tolerance", self.step_tolerance)?;
        nonneg("gradient_tolerance", self.gradient_tolerance)?;
        if self.max_iterations == 0 {
            return Err(Error::InvalidOption { name: "max_iterations", reason: "must be ≥ 1".into() });
        }
        if let Some(g) = self.goal_tolerance {
            nonneg("goal_tolerance.position", g.position)?;
            nonneg("goal_tolerance.rotation", g.rotation)?;
        }
        Ok(())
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

/// What a solve did, modelled on Ceres' `Solver::Summary`.
///
/// Reuse one report across solves with [`Solver::solve_into`]: its vectors keep their capacity,
/// so a warm solve allocates nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveReport {
    /// Name of the solver that produced it.
    pub solver: &'static str,
    /// Why it stopped.
    pub termination: Termination,
    /// f(θ₀) (after clamping θ₀ into the bounds).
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
        self.history.clear();
    }

    /// Largest position error over the goals (m).
    pub fn max_position_error(&self) -> f64 {
        self.goal_errors.iter().map(|e| e.position).fold(0.0, f64::max)
    }

    /// Largest rotation error over the goals (rad).
    pub fn max_rotation_error(&self) -> f64 {
        self.goal_errors.iter().map(|e| e.rotation).fold(0.0, f64::max)
    }

    /// Whether every goal is within `pos_tol` metres and `rot_tol` radians.
    pub fn goals_met(&self, pos_tol: f64, rot_tol: f64) -> bool {
        self.max_position_error() <= pos_tol && self.max_rotation_error() <= rot_tol
    }

    /// One line, like Ceres' `BriefReport()`.
    pub fn brief(&self) -> String {
        format!(
            "{}: {} after {} iterations, cost {:.3e} -> {:.3e}, max errors {:.2e} m / {:.2e} rad, {:?}",
            self.solver,
            self.termination,
            self.iterations,
            self.initial_cost,
            self.final_cost,
            self.max_position_error(),
            self.max_rotation_error(),
            self.elapsed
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
        self.elapsed = started.elapsed();
    }

    /// Like [`finish`](Self::finish) when `ws` already holds the evaluation at `q` with cost `f`
    /// (the accepted point of a least-squares solver): no evaluation is repeated.
    pub fn finish_evaluated(&mut self, problem: &Problem, q: &[f64], f: f64, ws: &Workspace, started: Instant) {
        self.q.clear();
        self.q.extend_from_slice(q);
        self.final_cost = f;
        problem.goal_errors_from_frames(&ws.kinematics, &mut self.goal_errors);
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

/// An IK solver. Holds its options and scratch; the problem is passed in.
pub trait Solver {
    /// A short, stable name (`"lm"`, `"ccd"`, ...).
    fn name(&self) -> &'static str;

    /// Solves `problem` from `q0` (clamped into the bounds first), writing into `report`.
    ///
    /// Reusing `report` (and the solver) across calls avoids all allocation once their buffers
    /// have grown. `Err` only for setup mistakes: wrong `q0` length, non-finite `q0`, an empty
    /// problem, invalid options.
    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()>;

    /// Like [`solve_into`](Self::solve_into), returning a fresh report.
    fn solve(&mut self, problem: &Problem, q0: &[f64]) -> Result<SolveReport> {
        let mut r = SolveReport::default();
        self.solve_into(problem, q0, &mut r)?;
        Ok(r)
    }
}

/// Shared stopping tests, so all solvers apply the same [`SolverOptions`] in the same way.
#[derive(Debug, Clone, Copy)]
pub struct StopRule<'a> {
    options: &'a SolverOptions,
    started: Instant,
}

impl<'a> StopRule<'a> {
    /// Starts the clock.
    pub fn new(options: &'a SolverOptions, started: Instant) -> Self {
        StopRule { options, started }
    }

    /// Tests made after an accepted iteration that moved f from `before` to `after` with a step
    /// of norm `step` at a point of norm `q_norm`, and projected-gradient max-norm `grad`
    /// (pass NaN if unknown). Returns the first test that passes.
    pub fn after_step(&self, before: f64, after: f64, step: f64, q_norm: f64, grad: f64) -> Option<Termination> {
        let o = self.options;
        if after <= o.cost_tolerance {
            return Some(Termination::CostTolerance);
        }
        if grad <= o.gradient_tolerance {
            return Some(Termination::GradientTolerance);
        }
        if before - after <= o.cost_decrease_tolerance * before {
            return Some(Termination::CostDecreaseTolerance);
        }
        if step <= o.step_tolerance * (q_norm + o.step_tolerance) {
            return Some(Termination::StepTolerance);
        }
        None
    }

    /// Whether `goal_tolerance` is set and every goal is within it, for the frames in `k`.
    pub fn goals_met(&self, problem: &Problem, k: &crate::Kinematics) -> bool {
        self.options.goal_tolerance.is_some_and(|t| problem.goals_within(k, t.position, t.rotation))
    }

    /// Budget tests made at the end of iteration `iteration` (from 1).
    pub fn budget(&self, iteration: usize) -> Option<Termination> {
        if iteration >= self.options.max_iterations {
            return Some(Termination::MaxIterations);
        }
        if let Some(b) = self.options.time_budget
            && self.started.elapsed() >= b
        {
            return Some(Termination::TimeBudget);
        }
        None
    }
}

/// Clamps a copy of `q0` into the problem's bounds after checking it, into `q` (reused).
pub fn initial_point(problem: &Problem, q0: &[f64], q: &mut Vec<f64>) -> Result<()> {
    crate::kinematics::check_q(problem.rig(), q0)?;
    q.clear();
    q.extend_from_slice(q0);
    problem.bounds().project(q);
    Ok(())
}

/// Random restarts (opt-in): when a solve ends with its goals not met, start again from a
/// configuration sampled uniformly within the bounds, with a seeded deterministic generator,
/// and keep the best result. Off by default: frame-to-frame use needs continuity more than a
/// global search.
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
    /// than converging to it. `None` (the default) takes the solver's own measured rule:
    /// [`StagnationRule::LM`] for LM with the Chan or Nielsen damping,
    /// [`StagnationRule::GAUSS_NEWTON`] for Gauss-Newton and for LM's slower fixed-λ rules.
    pub stagnation: Option<StagnationRule>,
}

/// When an attempt counts as stagnating: its cost is above `position_tolerance²` and fell by less
/// than a factor `ratio` over the last `window` iterations. `window = 0` never fires.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StagnationRule {
    /// Iterations looked back over (at most [`Stagnation::MAX_WINDOW`]).
    pub window: usize,
    /// The cost must have fallen below `ratio` times its value `window` iterations ago, in (0, 1].
    pub ratio: f64,
}

impl StagnationRule {
    /// LM's default: 2 iterations, 0.7 (less than 30 % decrease). Measured best of windows 1–6
    /// and ratios 0.5–0.97 (docs/benchmarks.md: native LM from the Panda's zero pose, 50
    /// restarts, 5000 targets, seeds 7 and 99: mean evaluations per solve 22.4 with 2 and 0.7
    /// against 26.3 and 25.9 with 4 and 0.9, all 5000/5000 successes).
    pub const LM: StagnationRule = StagnationRule { window: 2, ratio: 0.7 };
    /// Gauss-Newton's default: 4 iterations, 0.9 (less than 10 % decrease). LM's rule measured
    /// 4992/5000 successes for GN on the Panda (4987/5000 on the UR5) against 5000/5000 with
    /// this one, which abandons undamped steps' slower progress less eagerly.
    pub const GAUSS_NEWTON: StagnationRule = StagnationRule { window: 4, ratio: 0.9 };
    /// Never abandon.
    pub const OFF: StagnationRule = StagnationRule { window: 0, ratio: 1.0 };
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

    /// A detector for `opts`, with `default` where `opts.stagnation` is `None`; `active = false`
    /// (no restart left) gives one that never fires.
    pub fn new(opts: &RestartOptions, default: StagnationRule, active: bool) -> Self {
        let rule = opts.stagnation.unwrap_or(default);
        let window = if active { rule.window.min(Self::MAX_WINDOW) } else { 0 };
        Stagnation {
            costs: [0.0; Self::MAX_WINDOW + 1],
            seen: 0,
            window,
            ratio: rule.ratio,
            floor: opts.position_tolerance * opts.position_tolerance,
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

impl RestartOptions {
    /// Checks the tolerances.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in
            [("position_tolerance", self.position_tolerance), ("rotation_tolerance", self.rotation_tolerance)]
        {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidOption { name, reason: format!("must be finite and ≥ 0, got {v}") });
            }
        }
        if let Some(rule) = self.stagnation {
            if !(rule.ratio > 0.0 && rule.ratio <= 1.0) {
                return Err(Error::InvalidOption { name: "stagnation.ratio", reason: "must be in (0, 1]".into() });
            }
            if rule.window > Stagnation::MAX_WINDOW {
                return Err(Error::InvalidOption {
                    name: "stagnation.window",
                    reason: format!("must be ≤ {}", Stagnation::MAX_WINDOW),
                });
            }
        }
        Ok(())
    }

    /// Whether a finished solve met the goal tolerances.
    pub fn is_success(&self, r: &SolveReport) -> bool {
        r.goals_met(self.position_tolerance, self.rotation_tolerance)
    }
}

/// Runs `once` from `q0`, then from up to `max_restarts` sampled starts while the result misses
/// the tolerances and the time budget lasts; leaves the best result in `report` with the
/// iteration and evaluation counts of all attempts added up and `restarts` set. `once`'s last
/// argument says whether restarts remain (so the attempt may be abandoned, see [`Stagnation`]).
///
/// `scratch` and `q_start` are caller-owned buffers (no allocation once they have grown).
/// "Best" is: meets the tolerances, else the lower final cost.
#[allow(clippy::too_many_arguments)]
pub fn solve_with_restarts(
    problem: &Problem,
    q0: &[f64],
    restarts: &RestartOptions,
    time_budget: Option<Duration>,
    started: Instant,
    report: &mut SolveReport,
    scratch: &mut SolveReport,
    q_start: &mut Vec<f64>,
    mut once: impl FnMut(&[f64], &mut SolveReport, bool) -> Result<()>,
) -> Result<()> {
    once(q0, report, restarts.max_restarts > 0)?;
    if restarts.max_restarts == 0 || restarts.is_success(report) {
        return Ok(());
    }
    let initial_cost = report.initial_cost;
    let (mut iters, mut res_evals, mut jac_evals) =
        (report.iterations, report.residual_evaluations, report.jacobian_evaluations);
    let mut rng = crate::sampling::SplitMix64::new(restarts.seed);
    q_start.clear();
    q_start.resize(problem.dof(), 0.0);
    let mut used = 0;
    while used < restarts.max_restarts && !restarts.is_success(report) {
        if time_budget.is_some_and(|b| started.elapsed() >= b) {
            break;
        }
        crate::sampling::sample_within(problem.bounds(), &mut rng, q_start);
        used += 1;
        once(q_start, scratch, used < restarts.max_restarts)?;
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

/// Gives any [`Solver`] random restarts (see [`RestartOptions`]): the way CCD and the external
/// backends get the same global search as the native GN and LM, which restart by themselves
/// (and can also abandon a stagnating attempt early, which a wrapper cannot).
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
        self.restarts.validate()?;
        let started = Instant::now();
        let Restarting { inner, restarts, time_budget, scratch, q_start } = self;
        solve_with_restarts(problem, q0, restarts, *time_budget, started, report, scratch, q_start, |q, r, _| {
            inner.solve_into(problem, q, r)
        })
    }
}

impl<S: Solver + ?Sized> Solver for Box<S> {
    fn name(&self) -> &'static str {
        (**self).name()
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        (**self).solve_into(problem, q0, report)
    }
}
