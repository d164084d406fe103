//! The one iteration driver every solver runs on, in the manner of argmin's `init` /
//! `next_iter` / `terminate` split.
//!
//! A solver implements [`Method`]: how to start (frames and cost at the clamped start) and how
//! to take one iteration. [`drive`] owns everything else, the same for every solver: the option
//! and start checks, the first evaluation, the stopping tests ([`StopRule`]: cost, decrease,
//! step, goal tolerance, iteration and time budgets), abandoning a stagnating attempt while
//! restarts remain, the history, the evaluation counts ([`Counted`]) and the final report. The
//! same loop ([`iterate`]) also runs solvers without a [`Problem`] (CCD on a black-box
//! objective), through the smaller [`Iterate`] trait.
//!
//! The path of θ: `drive` checks `q0` and clamps it into [`Method::start_point`], the method
//! computes the start's frames and cost, and each [`Method::next_iter`] moves its current point
//! ([`Method::q`]); the report is finished from the evaluation at that point
//! ([`Method::workspace`]), so no evaluation is repeated.

use std::time::Instant;

use crate::error::Result;
use crate::kinematics::{Kinematics, check_q};
use crate::options::SolverOptions;
use crate::problem::{Mask, Problem, Workspace};
use crate::report::{IterationRecord, SolveReport, Termination};
use crate::restarts::{Stagnation, StagnationRule};
use crate::solver::Attempt;

/// A problem whose evaluations are counted: solvers evaluate through it, so that every solver's
/// counts mean the same thing (a residual evaluation is one `r(θ)`, a Jacobian evaluation one
/// `J(θ)`, whether or not FK ran for it).
#[derive(Debug)]
pub struct Counted<'a> {
    problem: &'a Problem,
    residuals: usize,
    jacobians: usize,
    /// Which blocks are evaluated (the others' rows zero): the driver's stages.
    mask: Mask,
}

impl<'a> Counted<'a> {
    /// Counts from zero.
    pub fn new(problem: &'a Problem) -> Self {
        Counted { problem, residuals: 0, jacobians: 0, mask: Mask::All }
    }

    /// The problem.
    pub fn problem(&self) -> &'a Problem {
        self.problem
    }

    /// FK, `r` (and `J` if `with_jacobian`) at `q` into `ws`; returns f. Unchecked: the driver
    /// checked the shapes once.
    pub fn evaluate(&mut self, q: &[f64], ws: &mut Workspace, with_jacobian: bool) -> f64 {
        self.residuals += 1;
        self.jacobians += usize::from(with_jacobian);
        ws.kinematics.update_unchecked(self.problem.rig(), q);
        self.problem.evaluate_terms_with(q, ws, with_jacobian, self.mask)
    }

    /// `r` (and `J`) from the frames already in `ws`, which must be those of `q` (no FK).
    pub fn evaluate_terms(&mut self, q: &[f64], ws: &mut Workspace, with_jacobian: bool) -> f64 {
        self.residuals += 1;
        self.jacobians += usize::from(with_jacobian);
        self.problem.evaluate_terms_with(q, ws, with_jacobian, self.mask)
    }

    /// `J` at a point whose residual was evaluated (and counted) without it, from the frames in
    /// `ws` (no FK): counted as a Jacobian evaluation only.
    pub fn complete_jacobian(&mut self, q: &[f64], ws: &mut Workspace) {
        self.jacobians += 1;
        self.problem.evaluate_terms_with(q, ws, true, self.mask);
    }

    /// Whether only the goals (and required terms) are evaluated: the goal-priority stage of
    /// [`drive`].
    pub fn goals_only(&self) -> bool {
        self.mask == Mask::GoalsAndRequired
    }

    /// Which blocks are evaluated.
    pub fn mask(&self) -> Mask {
        self.mask
    }

    /// Counts `n` evaluations of f that a method made its own way (CCD's O(goals) substeps).
    pub fn count_residuals(&mut self, n: usize) {
        self.residuals += n;
    }

    /// Residual evaluations so far.
    pub fn residual_evaluations(&self) -> usize {
        self.residuals
    }

    /// Jacobian evaluations so far.
    pub fn jacobian_evaluations(&self) -> usize {
        self.jacobians
    }
}

/// What one iteration did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Next {
    /// Stop at the current point without an iteration (a stationary point:
    /// [`Termination::GradientTolerance`]).
    Stop(Termination),
    /// The iteration ran; the current point is the new one (θ may not have moved: a CCD sweep
    /// whose substeps were all rejected).
    Moved(StepRecord),
    /// The iteration found no acceptable step: stop at the current point,
    /// [`Termination::Stalled`].
    Stalled(StepRecord),
}

/// The figures of one iteration, for the stopping tests and the history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// f at the current point after the iteration.
    pub cost: f64,
    /// ‖Δθ‖ of the step taken (or tried, when stalled).
    pub step_norm: f64,
    /// Max-norm of the projected gradient at the point the step started from (NaN if unknown).
    pub gradient_norm: f64,
    /// The damping λ used (LM), else 0.
    pub damping: f64,
}

/// A solver on a [`Problem`], driven by [`drive`]: it says how to start and how to take one
/// iteration; the driver does the rest.
pub trait Method {
    /// A short, stable name (`"lm"`, `"ccd"`, ...).
    fn name(&self) -> &'static str;

    /// The shared options (iteration cap, tolerances, budget, history).
    fn options(&self) -> &SolverOptions;

    /// Checks the options (called at every solve).
    fn validate(&self) -> Result<()>;

    /// The solver's own rule for abandoning a stagnating attempt while restarts remain, used
    /// where [`RestartOptions::stagnation`](crate::RestartOptions::stagnation) is `None`.
    /// Default: never abandon.
    fn stagnation(&self) -> StagnationRule {
        StagnationRule::OFF
    }

    /// Sizes the scratch for `problem` (reallocating only when its shape changed) and checks it
    /// fits ([`Problem::check`]); resets any per-attempt state. `repeat`: the previous call was
    /// for this same problem in the same solve ([`Attempt::repeat`]), so the scratch fits.
    fn prepare(&mut self, problem: &Problem, repeat: bool) -> Result<()>;

    /// The buffer the driver writes the checked start, brought into the bounds, into.
    fn start_point(&mut self) -> &mut Vec<f64>;

    /// Makes that start the current point and computes its link frames (into
    /// [`workspace`](Self::workspace)`.kinematics`), by FK or from frames the method kept.
    fn start_frames(&mut self, problem: &Problem);

    /// f at the current point from those frames, with `J` if `with_jacobian` (the driver asks
    /// for it only when the goals are not already met there).
    fn start_cost(&mut self, p: &mut Counted<'_>, with_jacobian: bool) -> f64;

    /// One iteration from the current point, whose cost is `f`.
    fn next_iter(&mut self, p: &mut Counted<'_>, f: f64) -> Next;

    /// The current point.
    fn q(&self) -> &[f64];

    /// The evaluation (frames, r) at the current point.
    fn workspace(&self) -> &Workspace;

    /// The same, to evaluate the whole problem into once more at the end of a goal-priority
    /// stage (its frames stay those of the current point).
    fn workspace_mut(&mut self) -> &mut Workspace;

    /// Whether every evaluation the method makes goes through [`Counted`], so that the driver
    /// can run its goal-priority stage on it. Default `true`; CCD's O(goals) substeps compute
    /// their own costs, so it says `false`.
    fn honours_goals_only(&self) -> bool {
        true
    }

    /// Called once the attempt has ended and its report is written (GN and LM keep the frames,
    /// so a solve that starts where this one ended skips its first FK).
    fn end(&mut self, problem: &Problem) {
        let _ = problem;
    }
}

/// The most iteration records a report makes room for before an attempt (a larger
/// `max_iterations` grows the history as it goes).
const HISTORY_ROOM: usize = 1000;

/// Runs `method` on `problem` from `q0` as one attempt, writing `report`: the solve every
/// [`Method`] implements [`Solver`](crate::Solver) with.
pub fn drive<M: Method + ?Sized>(
    method: &mut M,
    problem: &Problem,
    q0: &[f64],
    report: &mut SolveReport,
    attempt: &Attempt,
) -> Result<()> {
    if !attempt.repeat {
        method.validate()?;
    }
    check_q(problem.rig(), q0)?;
    method.prepare(problem, attempt.repeat)?;
    report.reset(method.name());
    restart_at(method, q0, problem);
    let options = method.options().clone(); // no heap data: no allocation
    if options.record_history {
        // An attempt records at most `max_iterations`: room for them up front (up to
        // `HISTORY_ROOM`), so a warm solve whose attempts run longer than any before (reports
        // are swapped between attempts) still allocates nothing.
        report.history.reserve(options.max_iterations.min(HISTORY_ROOM));
    }
    let stop = StopRule::new(&options, attempt.started);
    // The goal test reads frames only, so it comes first: a start that already meets the goals
    // (a tracker's next frame) needs no Jacobian.
    let goals_met = stop.goals_met(problem, method.q(), &method.workspace().kinematics);
    let mut counted = Counted::new(problem);
    // Required terms (clearances) come last: the first stage runs without them to the goals,
    // then the whole problem continues from there. Pushed off obstacles from the start, a
    // solve stalls against them far from the goals; from the goals' solution the clearances
    // only have to move the arm off them, or the attempt ends colliding and a restart tries
    // another branch (docs/collision.md, "Solving").
    let mut done = 0;
    let mut initial = None;
    // Set when the first stage met the goals so deep inside a constraint that the whole
    // problem would not move it out (the term's rescue limit): with restarts left, another
    // start is cheaper.
    let mut hopeless = false;
    // The required terms where the goals-only stage left the goals met, each term's slack
    // computed once there: the goal test, the rescue test and the report's slack all read it
    // (each used to search the pairs again), and where every term is inactive the stage's own
    // cost is the whole problem's.
    let mut at_stage_end = None;
    let mut stage_cost = f64::NAN;
    // Set when the goals-only stage was abandoned (or ran out of time): the attempt ends
    // there, as it would without the required terms (an abandoned one after the goal-priority
    // stage below, if secondary terms held the goals off); the whole problem from a point
    // heading for a local minimum of the goals only delayed the restart.
    let mut stage_end = None;
    if !goals_met && !attempt.resume && problem.has_required_terms() && method.honours_goals_only() {
        report.q.clear();
        report.q.extend_from_slice(method.q());
        // The whole cost at θ₀, for the report (the frames it computes are θ₀'s, as before).
        // A later attempt's is not computed: the restart path reports the first attempt's.
        initial = Some(if attempt.repeat || !options.record_initial_cost {
            f64::NAN
        } else {
            counted.residuals += 1;
            problem.evaluate_unchecked(&report.q, method.workspace_mut(), false)
        });
        counted.mask = Mask::WithoutRequired;
        let free_met = stop.goals_within(problem, &method.workspace().kinematics);
        let fs = method.start_cost(&mut counted, !free_met);
        stage_cost = fs;
        if fs.is_finite() && fs > options.cost_tolerance && !free_met {
            let mut stagnation = Stagnation::for_attempt(attempt.abandon.as_ref(), method.stagnation());
            let history = options.record_history.then_some(&mut report.history);
            let mut driven =
                Driven { method: &mut *method, counted: &mut counted, stop: &stop, problem, required: false };
            let (t, it, f_end) = iterate(&mut driven, fs, 0, &stop, &mut stagnation, history);
            done = it;
            if t == Termination::NumericalFailure {
                restart_at(method, q0, problem);
                stage_cost = f64::NAN;
            } else {
                restart_here(method, &mut report.q, problem);
                stage_cost = f_end;
                if matches!(t, Termination::Abandoned | Termination::TimeBudget) {
                    stage_end = Some(t);
                }
            }
        }
        counted.mask = Mask::All;
        let k = &method.workspace().kinematics;
        if stop.goals_within(problem, k) {
            let state = problem.required_state(method.q(), k);
            hopeless = attempt.abandon.is_some() && state.beyond_rescue;
            at_stage_end = Some(state);
        }
    }
    let goals_met = match &at_stage_end {
        Some(state) => state.hold,
        None => stop.goals_met(problem, method.q(), &method.workspace().kinematics),
    };
    // An attempt that ends where the stage did needs f there for its report only.
    let ends_here = goals_met || hopeless || stage_end.is_some();
    let f0 = match &at_stage_end {
        Some(state) if ends_here && state.inactive && stage_cost.is_finite() => stage_cost,
        _ => method.start_cost(&mut counted, !ends_here),
    };
    report.initial_cost = initial.unwrap_or(f0);
    let mut moved = false;
    let (mut termination, mut iterations, mut f) = if !f0.is_finite() {
        (Termination::NumericalFailure, done, f0)
    } else if goals_met && done > 0 {
        // The goals-only stage ended on its goal test, as the attempt would without them.
        (Termination::GoalTolerance, done, f0)
    } else if f0 <= options.cost_tolerance {
        (Termination::CostTolerance, done, f0)
    } else if goals_met {
        (Termination::GoalTolerance, done, f0)
    } else if hopeless {
        (Termination::Abandoned, done, f0)
    } else if let Some(t) = stage_end {
        (t, done, f0)
    } else if done >= options.max_iterations {
        (Termination::MaxIterations, done, f0)
    } else {
        moved = true;
        let mut stagnation = Stagnation::for_attempt(attempt.abandon.as_ref(), method.stagnation());
        let history = options.record_history.then_some(&mut report.history);
        let mut driven = Driven { method: &mut *method, counted: &mut counted, stop: &stop, problem, required: true };
        iterate(&mut driven, f0, done, &stop, &mut stagnation, history)
    };
    // The goal-priority stage: where the goal tolerance is set and the whole problem's minimum
    // misses it (a prior or regulariser pulling the goals off), continue from there on the
    // goals alone, so that a secondary term never costs a reachable goal its tolerance; the
    // secondary terms have still chosen where on the goals' solution set the solve lands.
    let goal_stage = options.goal_tolerance.is_some()
        && !hopeless
        && method.honours_goals_only()
        // Secondary terms besides the goals and the required terms (with none, the goals and
        // required terms are the whole problem, which has run).
        && problem.goal_count() + problem.required_count() < problem.block_count()
        && iterations < options.max_iterations
        && !matches!(termination, Termination::GoalTolerance | Termination::NumericalFailure | Termination::TimeBudget)
        && !stop.goals_met(problem, method.q(), &method.workspace().kinematics);
    if goal_stage {
        moved = true;
        restart_here(method, &mut report.q, problem);
        counted.mask = Mask::GoalsAndRequired;
        let f1 = method.start_cost(&mut counted, true);
        // An attempt that stagnated because the secondary terms held the goals off gets here
        // too; one heading for a local minimum of the goals is abandoned again, as fast.
        let mut stagnation = Stagnation::for_attempt(attempt.abandon.as_ref(), method.stagnation());
        let history = options.record_history.then_some(&mut report.history);
        let mut driven = Driven { method: &mut *method, counted: &mut counted, stop: &stop, problem, required: true };
        // The stage shares the attempt's iteration cap: it continues the count.
        let (t, it, _) = iterate(&mut driven, f1, iterations, &stop, &mut stagnation, history);
        termination = t;
        iterations = it;
        report.q.clear();
        report.q.extend_from_slice(method.q());
        // The stage can end in a local minimum of the goals next to where the secondary terms
        // held the solve; a strong prior holds every attempt at the same place, so restarts
        // would not help. Then the goals alone run from this attempt's own start too, and that
        // result is kept if it meets them (report.q keeps the stage's end meanwhile).
        let retry = iterations < options.max_iterations
            && !matches!(termination, Termination::NumericalFailure | Termination::TimeBudget)
            && !stop.goals_met(problem, method.q(), &method.workspace().kinematics);
        if retry {
            restart_at(method, q0, problem);
            let f2 = method.start_cost(&mut counted, true);
            let mut stagnation = Stagnation::for_attempt(attempt.abandon.as_ref(), method.stagnation());
            let history = options.record_history.then_some(&mut report.history);
            let mut driven =
                Driven { method: &mut *method, counted: &mut counted, stop: &stop, problem, required: true };
            let (t, it, _) = iterate(&mut driven, f2, iterations, &stop, &mut stagnation, history);
            iterations = it;
            if stop.goals_met(problem, method.q(), &method.workspace().kinematics) {
                termination = t;
                report.q.clear();
                report.q.extend_from_slice(method.q());
            } else {
                restart_at(method, &report.q, problem);
            }
        }
        // The report's cost is the whole problem's, at the point the stage ended.
        f = problem.evaluate_unchecked(&report.q, method.workspace_mut(), false);
        counted.residuals += 1;
    }
    report.termination = termination;
    report.iterations = iterations;
    report.residual_evaluations = counted.residual_evaluations();
    report.jacobian_evaluations = counted.jacobian_evaluations();
    match at_stage_end {
        Some(state) if !moved => {
            report.finish_with_slack(problem, method.q(), f, method.workspace(), state.slack, attempt.started)
        }
        _ => report.finish_evaluated(problem, method.q(), f, method.workspace(), attempt.started),
    }
    method.end(problem);
    Ok(())
}

/// Makes the method's current point its start again (frames included), through `scratch` (the
/// start buffer and the current point are the method's own, so one cannot be copied into the
/// other directly): how the driver's stages continue from where the last one ended.
fn restart_here<M: Method + ?Sized>(method: &mut M, scratch: &mut Vec<f64>, problem: &Problem) {
    scratch.clear();
    scratch.extend_from_slice(method.q());
    restart_at(method, scratch, problem);
}

/// Makes `q`, brought into the bounds ([`Bounds::project`](crate::Bounds::project)), the method's start (frames included).
fn restart_at<M: Method + ?Sized>(method: &mut M, q: &[f64], problem: &Problem) {
    let start = method.start_point();
    start.clear();
    start.extend_from_slice(q);
    problem.bounds().project(start);
    method.start_frames(problem);
}

/// A [`Method`] seen as an [`Iterate`]: its goal test reads the method's frames.
struct Driven<'a, 'p, M: ?Sized> {
    method: &'a mut M,
    counted: &'a mut Counted<'p>,
    stop: &'a StopRule<'a>,
    problem: &'p Problem,
    /// Whether the goal test also needs the required terms' constraints (not in the stage
    /// that runs without them).
    required: bool,
}

impl<M: Method + ?Sized> Iterate for Driven<'_, '_, M> {
    fn next_iter(&mut self, f: f64) -> Next {
        self.method.next_iter(self.counted, f)
    }

    fn q(&self) -> &[f64] {
        self.method.q()
    }

    fn goals_met(&self) -> bool {
        let k = &self.method.workspace().kinematics;
        if self.required {
            self.stop.goals_met(self.problem, self.method.q(), k)
        } else {
            self.stop.goals_within(self.problem, k)
        }
    }
}

/// What [`iterate`] runs: one iteration at a time, the current point, and the goal test.
pub trait Iterate {
    /// One iteration from the current point, whose cost is `f`.
    fn next_iter(&mut self, f: f64) -> Next;

    /// The current point.
    fn q(&self) -> &[f64];

    /// Whether the goal tolerance is set and met at the current point. Default: no goals.
    fn goals_met(&self) -> bool {
        false
    }
}

/// The loop every solver runs: iterate from cost `f0`, after `done` iterations of the same
/// attempt (they count towards the iteration cap), until a test of `stop` passes, the
/// iteration stalls or fails, or `stagnation` fires; push one record per iteration to `history`
/// if given. Returns why it stopped, the iterations run in all and the final cost.
///
/// After each iteration, in order: a non-finite cost stops with
/// [`Termination::NumericalFailure`], then the goal tolerance, the cost, decrease and step tests,
/// the iteration and time budgets, and the stagnation test ([`Termination::Abandoned`]).
pub fn iterate(
    it: &mut impl Iterate,
    f0: f64,
    done: usize,
    stop: &StopRule<'_>,
    stagnation: &mut Stagnation,
    mut history: Option<&mut Vec<IterationRecord>>,
) -> (Termination, usize, f64) {
    let mut f = f0;
    let mut iteration = done;
    stagnation.push(f);
    let termination = loop {
        let (record, stalled) = match it.next_iter(f) {
            Next::Stop(t) => break t,
            Next::Moved(r) => (r, false),
            Next::Stalled(r) => (r, true),
        };
        iteration += 1;
        let cost = if stalled { f } else { record.cost };
        if let Some(h) = history.as_deref_mut() {
            h.push(IterationRecord {
                iteration,
                cost,
                cost_change: f - cost,
                gradient_norm: record.gradient_norm,
                step_norm: record.step_norm,
                damping: record.damping,
                accepted: !stalled && record.step_norm > 0.0,
            });
        }
        if stalled {
            break Termination::Stalled;
        }
        let before = f;
        f = cost;
        if !f.is_finite() {
            break Termination::NumericalFailure;
        }
        if it.goals_met() {
            break Termination::GoalTolerance;
        }
        let q_norm = it.q().iter().map(|x| x * x).sum::<f64>().sqrt();
        if let Some(t) = stop.after_step(before, f, record.step_norm, q_norm, f64::NAN) {
            break t;
        }
        if let Some(t) = stop.budget(iteration) {
            break t;
        }
        if stagnation.push(f) {
            break Termination::Abandoned;
        }
    };
    (termination, iteration, f)
}

/// Shared stopping tests, so all solvers apply the same [`SolverOptions`] in the same way.
#[derive(Debug, Clone, Copy)]
pub struct StopRule<'a> {
    options: &'a SolverOptions,
    started: Instant,
    /// cos(½ · the goal tolerance's rotation), computed once (the goal test runs every
    /// iteration; see [`Goal::is_within`](crate::Goal::is_within)).
    cos_half_rotation: f64,
}

impl<'a> StopRule<'a> {
    /// Starts the clock.
    pub fn new(options: &'a SolverOptions, started: Instant) -> Self {
        let cos_half_rotation = options.goal_tolerance.map_or(1.0, |t| crate::terms::goals::cos_half(t.rotation));
        StopRule { options, started, cos_half_rotation }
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

    /// Whether `goal_tolerance` is set, every goal is within it for the frames in `k` (of
    /// `q`), and the required terms' constraints hold there ([`Problem::constraints_hold`],
    /// tested only once the goals are met).
    pub fn goals_met(&self, problem: &Problem, q: &[f64], k: &Kinematics) -> bool {
        self.goals_within(problem, k) && problem.constraints_hold(q, k)
    }

    /// Whether `goal_tolerance` is set and every goal is within it for the frames in `k`,
    /// whatever the required terms say.
    pub fn goals_within(&self, problem: &Problem, k: &Kinematics) -> bool {
        self.options.goal_tolerance.is_some_and(|t| problem.goals_within_cos(k, t.position, self.cos_half_rotation))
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
