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
use crate::problem::Bounds;
use crate::problem::Problem;
use crate::report::{SolveReport, Termination};
use crate::sampling::{SplitMix64, lerp, sample_within, sampling_range};
use crate::solver::{Abandon, Attempt, Solver};

/// Restarts: when a solve ends with its goals not met, start again from another configuration
/// (see [`RestartOrder`]), with a seeded deterministic generator, and keep the best result. On
/// by default ([`DEFAULT_MAX_RESTARTS`]); an attempt that meets the tolerances ends the solve,
/// so a target the first attempt solves costs one attempt.
#[derive(Debug, Clone, PartialEq)]
pub struct RestartOptions {
    /// How many restarts at most (0 = off). Default [`DEFAULT_MAX_RESTARTS`].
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
    /// Where the restarts start from. Default [`RestartOrder::Uniform`].
    pub order: RestartOrder,
}

/// The default cap on restarts per solve (docs/design.md, "Restarts", says how it was chosen).
pub const DEFAULT_MAX_RESTARTS: usize = 50;

/// The cap the CLI and the Python package default to when the problem has
/// [required](crate::Term::required) terms (collision clearances): a pose in clutter has few
/// free IK branches, so a hard target needs more starts, and an attempt whose goals-only stage
/// stagnates or collides deeply ends at once (docs/collision.md, "Speed", has the measurements).
pub const DEFAULT_MAX_RESTARTS_REQUIRED: usize = 100;

/// The default restart cap for a problem with or without [required](crate::Term::required)
/// terms: [`DEFAULT_MAX_RESTARTS_REQUIRED`] or [`DEFAULT_MAX_RESTARTS`].
pub fn default_max_restarts(required_terms: bool) -> usize {
    if required_terms { DEFAULT_MAX_RESTARTS_REQUIRED } else { DEFAULT_MAX_RESTARTS }
}

/// Where restarts start from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum RestartOrder {
    /// Outwards from the start: first the start with every parameter that sits on a bound moved
    /// a tenth of its range inside (a straight limb on its limit is a singular start from which
    /// a local method cannot tell which way to bend), then the centre of the limits, then
    /// samples in boxes around the start whose half-width doubles (an eighth, a quarter, a half
    /// of each range, two samples each), then uniform samples within the bounds. Measured
    /// costlier than [`Uniform`](Self::Uniform) on cold solves, at the same success
    /// (docs/benchmarks.md, "Robust defaults").
    Spread,
    /// Near the start first, for tracking, where a jump to another branch is worse than a
    /// slower frame: samples in boxes around the start whose half-width doubles from 1/32 of
    /// each range to a half (two samples each), then uniform samples within the bounds. The
    /// first attempt that meets the goals is thus the one from the smallest box that works.
    Near,
    /// Uniform samples within the bounds from the first restart on: the default, because it
    /// measured cheapest at equal success on the arms and the humanoid.
    #[default]
    Uniform,
}

impl Default for RestartOptions {
    fn default() -> Self {
        RestartOptions {
            max_restarts: DEFAULT_MAX_RESTARTS,
            seed: 0,
            position_tolerance: 1e-4,
            rotation_tolerance: 1e-3,
            stagnation: None,
            order: RestartOrder::Uniform,
        }
    }
}

impl RestartOptions {
    /// No restarts: one attempt from the start.
    pub fn off() -> Self {
        RestartOptions { max_restarts: 0, ..RestartOptions::default() }
    }
}

/// The `k`-th restart's start (k from 1) in `order`, around the clamped start `base`, into `q`.
/// Overflow-free for any finite bounds (half-ranges are halved before they are subtracted, and
/// samples are drawn by [`lerp`]).
fn restart_start(order: RestartOrder, k: usize, base: &[f64], bounds: &Bounds, rng: &mut SplitMix64, q: &mut [f64]) {
    match order {
        RestartOrder::Uniform => return sample_within(bounds, rng, q),
        RestartOrder::Near => {
            let stage = k - 1;
            for (i, x) in q.iter_mut().enumerate() {
                let (lo, hi) = sampling_range(bounds, i);
                let half = 0.5 * hi - 0.5 * lo;
                let c = base[i].clamp(lo, hi);
                let (a, b) = if stage < 10 {
                    let w = half / f64::from(1u32 << (5 - stage / 2));
                    ((c - w).max(lo), (c + w).min(hi))
                } else {
                    (lo, hi)
                };
                *x = lerp(a, b, rng.next_f64());
            }
            return;
        }
        RestartOrder::Spread => {}
    }
    // Stage 0 is skipped when no parameter sits on a bound (an angle that wraps never does:
    // its limit stops nothing).
    let on_bound = |i: usize| {
        let (l, u) = (bounds.lower()[i], bounds.upper()[i]);
        l < u && !bounds.wraps(i) && (base[i] <= l || base[i] >= u)
    };
    let stage = if (0..base.len()).any(on_bound) { k - 1 } else { k };
    for (i, x) in q.iter_mut().enumerate() {
        let (lo, hi) = sampling_range(bounds, i);
        let half = 0.5 * hi - 0.5 * lo;
        let c = base[i].clamp(lo, hi);
        *x = match stage {
            0 if on_bound(i) => {
                if c <= lo {
                    lo + 0.2 * half
                } else {
                    hi - 0.2 * half
                }
            }
            0 => c,
            1 => 0.5 * lo + 0.5 * hi,
            2..=7 => {
                let w = half * [0.125, 0.25, 0.5][(stage - 2) / 2];
                let (a, b) = ((c - w).max(lo), (c + w).min(hi));
                lerp(a, b, rng.next_f64())
            }
            _ => lerp(lo, hi, rng.next_f64()),
        };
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

    /// Whether a finished solve succeeded: it met the goal tolerances and its required
    /// constraints hold ([`SolveReport::succeeded`]).
    pub fn is_success(&self, r: &SolveReport) -> bool {
        r.succeeded(self.position_tolerance, self.rotation_tolerance)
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
/// but the last few may be abandoned early (see [`Solver::solve_attempt`]); those last ones (a
/// fifth of `max_restarts`, between 1 and 10) are kept for when no attempt met the tolerances:
/// they continue the cheapest abandoned attempts to convergence instead of fresh starts, so an
/// unreachable target's result is the closest reach of the best basins found. A solve that the
/// time budget ended without success says [`Termination::TimeBudget`].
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
    q_base: Vec<f64>,
    tops: Candidates,
    /// Which parameters a limb-wise restart keeps (see `keep_met_limbs`).
    keep: Vec<bool>,
}

impl<S: Solver> Restarting<S> {
    /// Wraps `inner`.
    pub fn new(inner: S, restarts: RestartOptions, time_budget: Option<Duration>) -> Self {
        Restarting {
            inner,
            restarts,
            time_budget,
            scratch: SolveReport::default(),
            q_start: Vec::new(),
            q_base: Vec::new(),
            tops: Candidates::default(),
            keep: Vec::new(),
        }
    }
}

impl<S: Solver> Solver for Restarting<S> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        self.solve_from(problem, &[], q0, report)
    }

    fn solve_with_guesses(
        &mut self,
        problem: &Problem,
        guesses: &[&[f64]],
        q0: &[f64],
        report: &mut SolveReport,
    ) -> Result<()> {
        crate::kinematics::check_q(problem.rig(), q0)?;
        for g in guesses {
            crate::kinematics::check_q(problem.rig(), g)?;
        }
        self.solve_from(problem, guesses, q0, report)
    }
}

impl<S: Solver> Restarting<S> {
    /// The restarting solve: the first attempt from the first guess if there is one, else from
    /// `q0`; with guesses, the other guesses and then `q0` are the first restarts. Sampled
    /// restarts are around `q0` in either case. Guesses are checked by the caller. Only as many
    /// guesses are used as leave room for `q0` before the kept-back restarts.
    fn solve_from(
        &mut self,
        problem: &Problem,
        guesses: &[&[f64]],
        q0: &[f64],
        report: &mut SolveReport,
    ) -> Result<()> {
        let restarts = &self.restarts;
        restarts.validate()?;
        let started = Instant::now();
        let attempt = |remaining: bool, repeat: bool| Attempt {
            started,
            repeat,
            resume: false,
            abandon: remaining.then_some(Abandon {
                rule: restarts.stagnation,
                floor: restarts.position_tolerance * restarts.position_tolerance,
            }),
        };
        // The last restarts are kept to let the best abandoned attempts converge, should no
        // attempt meet the tolerances (an unreachable target's closest reach lies in the best
        // of those basins, not in the first one to stagnate).
        let polish = if restarts.max_restarts == 0 { 0 } else { (restarts.max_restarts / 5).clamp(1, POLISH) };
        let explore = restarts.max_restarts - polish;
        // The guesses but the first, and then `q0`, take one exploring restart each: only as
        // many guesses as leave room for `q0` are used (none without exploring restarts).
        let guesses = &guesses[..guesses.len().min(explore)];
        let first = guesses.first().copied().unwrap_or(q0);
        self.inner.solve_attempt(problem, first, report, &attempt(restarts.max_restarts > 0, false))?;
        if restarts.max_restarts == 0 || restarts.is_success(report) {
            return Ok(());
        }
        let initial_cost = report.initial_cost;
        let mut totals = Totals::of(report);
        let mut rng = SplitMix64::new(restarts.seed);
        let (scratch, q_start, q_base) = (&mut self.scratch, &mut self.q_start, &mut self.q_base);
        q_base.clear();
        q_base.extend_from_slice(q0); // checked by the first attempt, or with the guesses
        problem.bounds().project(q_base);
        q_start.clear();
        q_start.resize(problem.dof(), 0.0);
        // Sized here, not at its first use, so a warm solve never grows it.
        self.keep.clear();
        self.keep.resize(problem.dof(), false);
        let out_of_time = || self.time_budget.is_some_and(|b| started.elapsed() >= b);
        let tops = &mut self.tops;
        tops.clear_candidates(problem.dof());
        tops.offer(report);
        let mut used = 0;
        // With guesses, the other guesses and then the caller's own start are the first
        // restarts (before any kept back).
        let offset = guesses.len();
        for k in 1..=offset {
            if restarts.is_success(report) || out_of_time() {
                break;
            }
            used += 1; // ≤ offset ≤ explore < max_restarts: restarts remain
            match guesses.get(k) {
                Some(g) => {
                    q_start.copy_from_slice(g);
                    problem.bounds().project(q_start);
                }
                None => q_start.copy_from_slice(q_base),
            }
            self.inner.solve_attempt(problem, q_start, scratch, &attempt(true, true))?;
            tops.offer(scratch);
            totals.absorb(restarts, scratch, report);
        }
        let keep = &mut self.keep;
        while used < explore && !restarts.is_success(report) && !out_of_time() {
            used += 1;
            // The k-th sampled restart (k from 1), whatever came before it.
            let k = used - offset.min(used - 1);
            restart_start(restarts.order, k, q_base, problem.bounds(), &mut rng, q_start);
            // Two restarts in three are limb-wise: the best attempt's parameters that only the
            // goals it met depend on are kept, the rest start afresh (a humanoid whose one foot
            // missed keeps its hands and other foot); the third is a fresh start throughout.
            if !k.is_multiple_of(3) {
                keep_met_limbs(problem, restarts, report, keep, q_start);
            }
            self.inner.solve_attempt(problem, q_start, scratch, &attempt(true, true))?;
            tops.offer(scratch);
            totals.absorb(restarts, scratch, report);
        }
        let mut k = 0;
        while used < restarts.max_restarts && !restarts.is_success(report) && !out_of_time() && k < tops.len() {
            used += 1;
            q_start.copy_from_slice(tops.q(k));
            k += 1;
            self.inner.solve_attempt(problem, q_start, scratch, &Attempt { resume: true, ..attempt(false, true) })?;
            totals.absorb(restarts, scratch, report);
        }
        // Kept-back restarts that found no abandoned attempt to continue (a solver that never
        // abandons, such as CCD or a backend) are ordinary fresh restarts, the last one run to
        // its end.
        while used < restarts.max_restarts && !restarts.is_success(report) && !out_of_time() {
            used += 1;
            let last = used == restarts.max_restarts;
            restart_start(restarts.order, used - offset.min(used - 1), q_base, problem.bounds(), &mut rng, q_start);
            self.inner.solve_attempt(problem, q_start, scratch, &attempt(!last, true))?;
            totals.absorb(restarts, scratch, report);
        }
        if !restarts.is_success(report) && out_of_time() {
            report.termination = Termination::TimeBudget;
        }
        report.initial_cost = initial_cost;
        totals.write(report);
        report.restarts = used;
        report.elapsed = started.elapsed();
        Ok(())
    }
}

/// The work of every attempt of a solve, summed: the report keeps the best attempt's θ and
/// history, and these totals.
struct Totals {
    iterations: usize,
    residual_evaluations: usize,
    jacobian_evaluations: usize,
}

impl Totals {
    fn of(r: &SolveReport) -> Self {
        Totals {
            iterations: r.iterations,
            residual_evaluations: r.residual_evaluations,
            jacobian_evaluations: r.jacobian_evaluations,
        }
    }

    /// Adds `attempt`'s work, and swaps it into `best` if it is better.
    fn absorb(&mut self, restarts: &RestartOptions, attempt: &mut SolveReport, best: &mut SolveReport) {
        self.iterations += attempt.iterations;
        self.residual_evaluations += attempt.residual_evaluations;
        self.jacobian_evaluations += attempt.jacobian_evaluations;
        if better(restarts, attempt, best) {
            std::mem::swap(best, attempt);
        }
    }

    fn write(&self, r: &mut SolveReport) {
        r.iterations = self.iterations;
        r.residual_evaluations = self.residual_evaluations;
        r.jacobian_evaluations = self.jacobian_evaluations;
    }
}

/// Limb-wise restart: where every goal's rows have known columns (`RowStructure::column_blocks`)
/// and `best` met some goals but not all, copies into `q` the parameters of `best` that only met
/// goals depend on (a parameter an unmet goal depends on is left as sampled). Returns whether it
/// kept any. `keep` is scratch (no allocation once it has the capacity).
fn keep_met_limbs(
    problem: &Problem,
    restarts: &RestartOptions,
    best: &SolveReport,
    keep: &mut Vec<bool>,
    q: &mut [f64],
) -> bool {
    let n = problem.dof();
    let Some(blocks) = problem.structure().column_blocks() else { return false };
    if blocks.len() < 2
        || blocks.len() != problem.goal_count()
        || best.goal_errors.len() != blocks.len()
        || best.q.len() != n
    {
        return false;
    }
    let met =
        |e: &crate::GoalError| e.position <= restarts.position_tolerance && e.rotation <= restarts.rotation_tolerance;
    let met_count = best.goal_errors.iter().filter(|e| met(e)).count();
    if met_count == 0 || met_count == blocks.len() {
        return false;
    }
    keep.clear();
    keep.resize(n, false);
    for (b, e) in blocks.iter().zip(&best.goal_errors) {
        if met(e) {
            for &c in &b.columns {
                keep[c] = true;
            }
        }
    }
    for (b, e) in blocks.iter().zip(&best.goal_errors) {
        if !met(e) {
            for &c in &b.columns {
                keep[c] = false;
            }
        }
    }
    let mut kept = false;
    for ((x, &k), &b) in q.iter_mut().zip(keep.iter()).zip(&best.q) {
        if k {
            *x = b;
            kept = true;
        }
    }
    kept
}

/// How many of the best abandoned attempts are let converge at most (docs/benchmarks.md,
/// "Robust defaults", has the measurement that chose it).
const POLISH: usize = 10;

/// The end points of the best abandoned attempts of a solve, by final cost (buffers reused).
#[derive(Debug, Clone, Default)]
struct Candidates {
    costs: Vec<f64>,
    qs: Vec<Vec<f64>>,
    len: usize,
}

impl Candidates {
    /// Empties the list, with every slot able to hold an n-vector: the slots are filled in
    /// whatever order a solve's attempts give, so each is sized up front, once, rather than at
    /// its first use (which a warm solve could be).
    fn clear_candidates(&mut self, n: usize) {
        self.len = 0;
        if self.qs.len() < POLISH {
            self.qs.resize_with(POLISH, Vec::new);
            self.costs.resize(POLISH, f64::INFINITY);
        }
        for q in &mut self.qs {
            q.reserve(n.saturating_sub(q.len()));
        }
    }

    fn len(&self) -> usize {
        self.len
    }

    fn q(&self, k: usize) -> &[f64] {
        &self.qs[k]
    }

    /// Keeps `r`'s end point if it was abandoned and is among the `POLISH` cheapest so far.
    fn offer(&mut self, r: &SolveReport) {
        if r.termination != Termination::Abandoned || !r.final_cost.is_finite() {
            return;
        }
        let at = self.costs[..self.len].iter().position(|&c| r.final_cost < c).unwrap_or(self.len);
        if at >= POLISH {
            return;
        }
        let end = self.len.min(POLISH - 1);
        // Shift the worse ones down by one slot (the last falls off), reusing its buffer.
        self.qs[at..=end].rotate_right(1);
        self.costs.copy_within(at..end, at + 1);
        self.costs[at] = r.final_cost;
        self.qs[at].clear();
        self.qs[at].extend_from_slice(&r.q);
        self.len = (self.len + 1).min(POLISH);
    }
}

/// Whether `candidate` is better than `best`: it meets the tolerances and `best` does not, or
/// both or neither do and it costs less.
fn better(restarts: &RestartOptions, candidate: &SolveReport, best: &SolveReport) -> bool {
    match (restarts.is_success(candidate), restarts.is_success(best)) {
        (true, false) => true,
        (false, true) => false,
        _ => candidate.final_cost < best.final_cost,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Goal, GoalError, JointKind, JointSpec, RigBuilder};

    /// A trunk joint and two arms of two joints each off it: goal 0 on the left tip (trunk and
    /// left arm), goal 1 on the right tip (trunk and right arm).
    fn two_arms() -> Problem {
        let z = || JointKind::revolute(nalgebra::Vector3::z());
        let rig = RigBuilder::new("base")
            .joint(JointSpec::new("trunk", "base", "torso", z()).at(0.0, 0.0, 0.5))
            .joint(JointSpec::new("l1", "torso", "l_upper", z()).at(0.0, 0.2, 0.0))
            .joint(JointSpec::new("l2", "l_upper", "l_tip", z()).at(0.3, 0.0, 0.0))
            .joint(JointSpec::new("r1", "torso", "r_upper", z()).at(0.0, -0.2, 0.0))
            .joint(JointSpec::new("r2", "r_upper", "r_tip", z()).at(0.3, 0.0, 0.0))
            .build()
            .unwrap();
        let mut p = Problem::new(rig.clone());
        for tip in ["l_tip", "r_tip"] {
            p.add_goal(Goal::position(rig.link_id(tip).unwrap(), Default::default())).unwrap();
        }
        p
    }

    fn best(errors: [f64; 2]) -> SolveReport {
        SolveReport {
            q: vec![10.0, 11.0, 12.0, 13.0, 14.0],
            goal_errors: errors.iter().map(|&e| GoalError { position: e, rotation: 0.0 }).collect(),
            ..Default::default()
        }
    }

    /// The kept parameters are those only met goals move (from the rig's structure: the left
    /// arm when the left goal is met), never a parameter an unmet goal moves (the trunk), and
    /// nothing when no goal or every goal is met, or when a term's columns are unknown.
    #[test]
    fn a_limb_wise_restart_keeps_exactly_the_met_goals_own_parameters() {
        let p = two_arms();
        let opts = RestartOptions::default();
        let mut keep = Vec::new();
        let sampled = [0.0; 5];
        let mut q = sampled;
        assert!(keep_met_limbs(&p, &opts, &best([0.0, 1.0]), &mut keep, &mut q));
        assert_eq!(q, [0.0, 11.0, 12.0, 0.0, 0.0], "left arm kept, trunk and right arm resampled");
        let mut q = sampled;
        assert!(keep_met_limbs(&p, &opts, &best([1.0, 0.0]), &mut keep, &mut q));
        assert_eq!(q, [0.0, 0.0, 0.0, 13.0, 14.0]);
        for errors in [[1.0, 1.0], [0.0, 0.0]] {
            let mut q = sampled;
            assert!(!keep_met_limbs(&p, &opts, &best(errors), &mut keep, &mut q));
            assert_eq!(q, sampled);
        }
        // A term of unknown columns (a one-sided penalty on a link's height would be one; here
        // a user term that declares nothing): no limb-wise restart.
        #[derive(Debug)]
        struct Opaque;
        impl crate::Term for Opaque {
            fn label(&self) -> &str {
                "opaque"
            }
            fn dim(&self) -> usize {
                1
            }
            fn evaluate(
                &self,
                _: &crate::EvalContext<'_>,
                r: &mut [f64],
                _: Option<&mut nalgebra::DMatrixViewMut<'_, f64>>,
            ) {
                r[0] = 0.0;
            }
        }
        let mut p = two_arms();
        p.add_term(Opaque).unwrap();
        let mut q = sampled;
        assert!(!keep_met_limbs(&p, &opts, &best([0.0, 1.0]), &mut keep, &mut q));
    }
}
