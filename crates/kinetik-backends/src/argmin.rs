//! argmin 0.11's Gauss-Newton with line search and L-BFGS as kinetik [`Solver`]s, for comparison
//! with the native Gauss-Newton solver on the same [`Problem`].
//!
//! - [`ArgminGaussNewton`] (`"argmin-gauss-newton"`): argmin's `GaussNewtonLS` (the step
//!   `(JᵀJ)⁻¹Jᵀr`, then a More-Thuente line search on `‖r‖`) on the stacked residual.
//! - [`ArgminLbfgs`] (`"argmin-lbfgs"`): argmin's `LBFGS` with a `MoreThuenteLineSearch` on
//!   `f = ‖r‖²` and its gradient `2Jᵀr`.
//!
//! Parameters are nalgebra `DVector<f64>` (argmin-math's `nalgebra_v0_34` implementations).
//!
//! # Joint limits
//!
//! Both argmin solvers are unconstrained, so the limits enter as `n` penalty rows appended to the
//! residual and Jacobian, `r_{m+i} = k·((lᵢ − θᵢ)⁺ + (θᵢ − uᵢ)⁺)` (derivative `∓k` outside, 0
//! inside; infinite bounds give a zero row), with `k` the `penalty_weight` option. The returned
//! θ is **clamped into the bounds**, the final cost and goal errors are those at the clamped θ
//! ([`SolveReport::finish`]), and how far argmin's θ was outside is reported by
//! each solver's [`ClampLog`] (`clamp_log()`; `SolveReport` has no field for it).
//!
//! # Options mapping
//!
//! argmin's tests are absolute where kinetik's are relative, and it has no step test:
//!
//! | [`SolverOptions`] | Gauss-Newton (`GaussNewtonLS`) | L-BFGS |
//! |---|---|---|
//! | `max_iterations` | `max_iters` | `max_iters` |
//! | `cost_tolerance` | `target_cost = √cost_tolerance` (its cost is `‖r‖`) | `target_cost = cost_tolerance` |
//! | `cost_decrease_tolerance` `c` | `tol = ½·c·‖r(θ₀)‖` on `|Δ‖r‖|` (`Δf/f ≈ 2Δ‖r‖/‖r‖`, taken at θ₀) | `tol_cost = c·f(θ₀)` on `|Δf|` |
//! | `gradient_tolerance` | not mapped (no gradient test) | `tol_grad` on `‖∇f‖₂` (≥ the max-norm kinetik tests) |
//! | `step_tolerance` | not mapped (no step test) | not mapped |
//! | `time_budget` | `Executor::timeout` (checked after each iteration) | same |
//!
//! Costs here are penalised (and, for Gauss-Newton, regularised) costs, i.e. argmin's.
//!
//! # Termination mapping
//!
//! | argmin | [`Termination`] |
//! |---|---|
//! | `MaxItersReached` | `MaxIterations` |
//! | `TargetCostReached` | `CostTolerance` |
//! | `SolverConverged` | Gauss-Newton: `CostDecreaseTolerance`; L-BFGS: `GradientTolerance` if `‖∇f‖₂ < tol_grad`, else `CostDecreaseTolerance` |
//! | `Timeout` | `TimeBudget` |
//! | `SolverExit(_)` (L-BFGS: its line search failed) | `Stalled` |
//! | `Interrupt` (cannot happen: Ctrl-C handling is off) | `Stalled` |
//! | `run()` returned `Err` after a NaN/∞ evaluation | `NumericalFailure` |
//! | `run()` returned `Err` otherwise (Gauss-Newton: `JᵀJ` not invertible, or the line search got an ascent direction) | `GradientTolerance` if the penalised gradient's max-norm at the best point is ≤ `gradient_tolerance`, else `Stalled` |
//!
//! On `Ok` the returned θ is argmin's best parameter; on `Err` argmin's state is lost, and θ is
//! the lowest-cost point this adapter evaluated.
//!
//! # Counts and history
//!
//! `iterations` is argmin's iteration count. `residual_evaluations` and `jacobian_evaluations`
//! count this adapter's actual evaluations of the problem (argmin asks for `r` and `J` at the
//! same point separately; the adapter caches the last point, so repeated requests are free);
//! each includes one evaluation for `initial_cost` and one in `finish`. The history, if asked
//! for, has one record per argmin iteration (always `accepted`: argmin's iterations are line
//! search results), with argmin's cost (`‖r‖²` for both solvers here), the step `‖θₖ − θₖ₋₁‖`,
//! and for L-BFGS the max-norm of its gradient (NaN for Gauss-Newton); damping is 0. For
//! Gauss-Newton `cost_change` can be negative (see below).
//!
//! Every solve allocates (argmin works on owned vectors and matrices).
//!
//! # Limitations found in argmin 0.11 (measured in `tests/argmin.rs`)
//!
//! - `GaussNewtonLS` computes its direction with `(JᵀJ).inv()`, which fails on an exactly
//!   singular matrix (a parameter that moves no goal) and gives garbage on a numerically singular
//!   one (a redundant arm, position-only goals): hence the `regularization` rows.
//! - Its line-search subproblem is inconsistent: the cost is `‖r‖` but the gradient passed is
//!   `Jᵀr` (that of `½‖r‖²`), so More-Thuente's interpolation works with slopes off by a factor
//!   `‖r‖`. It takes ~15–20 evaluations per iteration and sometimes returns a point above its
//!   start, so argmin's cost is not monotone (the returned θ is argmin's best point, which is).
//! - There is no damping or trust region: from the zero pose the full Gauss-Newton step often
//!   leaves the limits or the basin of the target, and near singular or large-residual minima
//!   (an unreachable target with the arm stretched) it converges only slowly.
//! - Neither solver has a step test, and the cost tests are absolute (see the mapping).

use std::cell::RefCell;
use std::rc::Rc;
use std::time::Instant;

use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{
    CostFunction, Error as ArgminError, Executor, Gradient, IterState, Jacobian, KV, Operator, State, TerminationReason,
};
use argmin::solver::gaussnewton::GaussNewtonLS;
use argmin::solver::linesearch::condition::ArmijoCondition;
use argmin::solver::linesearch::{BacktrackingLineSearch, MoreThuenteLineSearch};
use argmin::solver::quasinewton::LBFGS;
use kinetik_core::nalgebra::{DMatrix, DVector};
use kinetik_core::{
    Error, IterationRecord, Problem, Result, SolveReport, Solver, SolverOptions, Termination, Workspace, nonneg,
    positive,
};

use crate::common::{ClampLog, finish_clamped, penalty_row, start};

/// Options of [`ArgminGaussNewton`].
#[derive(Debug, Clone, PartialEq)]
pub struct ArgminGaussNewtonOptions {
    /// The shared options, mapped onto argmin as in the [module docs](self). Default
    /// [`SolverOptions::default`].
    pub solver: SolverOptions,
    /// Weight `k` of the joint-limit penalty rows. Default `100` (as the `minpack` backend): a
    /// violation of 1 mrad costs as much as a goal error of 0.1 m.
    pub penalty_weight: f64,
    /// ε of extra rows `√ε (θ − θ₀)` (θ₀ the clamped start). Default `1e-8`; `0` disables them.
    ///
    /// argmin's Gauss-Newton inverts `JᵀJ` with an LU factorisation and fails when it is
    /// singular, which for IK is the rule, not the exception: a redundant arm (the Panda: 7
    /// parameters, 6 pose rows), position-only goals, or parameters that move no goal (exactly
    /// zero columns) all make `JᵀJ` singular. These rows make it `JᵀJ + εI`. They change the
    /// problem slightly (the minimum-norm solution from θ₀ is preferred, and a reachable goal is
    /// met to about `ε‖θ − θ₀‖/σ_min(J)` instead of exactly); the report's costs and goal
    /// errors are those of the original problem.
    pub regularization: f64,
    /// The line search along the Gauss-Newton direction. Default
    /// [`GaussNewtonLineSearch::MoreThuente`].
    pub line_search: GaussNewtonLineSearch,
}

/// Which argmin line search [`ArgminGaussNewton`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GaussNewtonLineSearch {
    /// `MoreThuenteLineSearch` with argmin's defaults (c₁ = 1e-4, c₂ = 0.9, first trial α = 1).
    MoreThuente,
    /// `BacktrackingLineSearch` with an Armijo condition (c = 1e-4, halving from α = 1).
    Backtracking,
}

impl Default for ArgminGaussNewtonOptions {
    fn default() -> Self {
        ArgminGaussNewtonOptions {
            solver: SolverOptions::default(),
            penalty_weight: 100.0,
            regularization: 1e-8,
            line_search: GaussNewtonLineSearch::MoreThuente,
        }
    }
}

impl ArgminGaussNewtonOptions {
    /// Checks every field is in range.
    pub fn validate(&self) -> Result<()> {
        self.solver.validate()?;
        positive("penalty_weight", self.penalty_weight)?;
        nonneg("regularization", self.regularization)
    }
}

/// Options of [`ArgminLbfgs`].
#[derive(Debug, Clone, PartialEq)]
pub struct ArgminLbfgsOptions {
    /// The shared options, mapped onto argmin as in the [module docs](self). Default
    /// [`SolverOptions::default`].
    pub solver: SolverOptions,
    /// Weight `k` of the joint-limit penalty rows. Default `100` (as the other backends).
    pub penalty_weight: f64,
    /// Number of correction pairs L-BFGS keeps. Default `7`.
    pub memory: usize,
}

impl Default for ArgminLbfgsOptions {
    fn default() -> Self {
        ArgminLbfgsOptions { solver: SolverOptions::default(), penalty_weight: 100.0, memory: 7 }
    }
}

impl ArgminLbfgsOptions {
    /// Checks every field is in range.
    pub fn validate(&self) -> Result<()> {
        self.solver.validate()?;
        positive("penalty_weight", self.penalty_weight)?;
        if self.memory == 0 {
            return Err(Error::InvalidOption { name: "memory", reason: "must be ≥ 1".into() });
        }
        Ok(())
    }
}

/// argmin's `GaussNewtonLS` with a `MoreThuenteLineSearch`, as a [`Solver`] (name
/// `"argmin-gauss-newton"`). Limits are penalty rows and the result is clamped; see the
/// [module docs](self).
#[derive(Debug, Clone, Default)]
pub struct ArgminGaussNewton {
    /// The options.
    pub options: ArgminGaussNewtonOptions,
    log: ClampLog,
}

impl ArgminGaussNewton {
    /// A solver with the given options.
    pub fn new(options: ArgminGaussNewtonOptions) -> Self {
        ArgminGaussNewton { options, log: ClampLog::default() }
    }

    /// How far argmin's θ left the bounds before it was clamped.
    pub fn clamp_log(&self) -> ClampLog {
        self.log
    }
}

/// argmin's `LBFGS` with a `MoreThuenteLineSearch` on `f = ‖r‖²`, as a [`Solver`] (name
/// `"argmin-lbfgs"`). Limits are penalty rows and the result is clamped; see the
/// [module docs](self).
#[derive(Debug, Clone, Default)]
pub struct ArgminLbfgs {
    /// The options.
    pub options: ArgminLbfgsOptions,
    log: ClampLog,
}

impl ArgminLbfgs {
    /// A solver with the given options.
    pub fn new(options: ArgminLbfgsOptions) -> Self {
        ArgminLbfgs { options, log: ClampLog::default() }
    }

    /// How far argmin's θ left the bounds before it was clamped.
    pub fn clamp_log(&self) -> ClampLog {
        self.log
    }
}

/// The adapter's evaluation cache and counters (behind argmin's `&self` methods).
struct Cache {
    ws: Workspace,
    /// θ of `r` (and of `jac` if `has_jacobian`).
    q: Vec<f64>,
    valid: bool,
    has_jacobian: bool,
    /// Augmented residual `[r; penalty; regularisation]`.
    r: DVector<f64>,
    /// Its Jacobian.
    jac: DMatrix<f64>,
    residual_evaluations: usize,
    jacobian_evaluations: usize,
    non_finite: bool,
    /// Lowest augmented cost evaluated, and where.
    best: (f64, Vec<f64>),
}

/// The problem as argmin sees it: `r`, `J`, `f = ‖r‖²`, `∇f = 2Jᵀr` of the augmented residual.
/// `Copy`: argmin takes its problem by value, and the cache is shared.
#[derive(Clone, Copy)]
struct Adapter<'a> {
    problem: &'a Problem,
    weight: f64,
    /// `(√ε, θ₀)` of the regularisation rows, if any.
    reg: Option<(f64, &'a [f64])>,
    cache: &'a RefCell<Cache>,
}

impl Adapter<'_> {
    fn new_cache(ws: Workspace, problem: &Problem, rows: usize, q0: &[f64]) -> Cache {
        Cache {
            ws,
            q: q0.to_vec(),
            valid: false,
            has_jacobian: false,
            r: DVector::zeros(rows),
            jac: DMatrix::zeros(rows, problem.dof()),
            residual_evaluations: 0,
            jacobian_evaluations: 0,
            non_finite: false,
            best: (f64::INFINITY, q0.to_vec()),
        }
    }

    /// Makes the cache hold `r` (and `J` if asked) at `p`; `Err` if they are not finite.
    fn ensure(&self, p: &DVector<f64>, with_jacobian: bool) -> std::result::Result<(), ArgminError> {
        let mut guard = self.cache.borrow_mut();
        let c = &mut *guard;
        let q = p.as_slice();
        if !(c.valid && c.q == q && (c.has_jacobian || !with_jacobian)) {
            let (m, n) = (self.problem.residual_dim(), self.problem.dof());
            if q.iter().any(|x| !x.is_finite()) {
                c.non_finite = true;
                return Err(ArgminError::msg("non-finite parameter"));
            }
            self.problem.evaluate_unchecked(q, &mut c.ws, with_jacobian);
            if with_jacobian {
                c.jacobian_evaluations += 1;
            } else {
                c.residual_evaluations += 1;
            }
            let b = self.problem.bounds();
            c.r.rows_mut(0, m).copy_from(c.ws.residual());
            if with_jacobian {
                c.jac.fill(0.0);
                c.jac.rows_mut(0, m).copy_from(c.ws.jacobian());
            }
            for (i, &x) in q.iter().enumerate() {
                let (v, d) = penalty_row(b, self.weight, i, x);
                c.r[m + i] = v;
                if with_jacobian {
                    c.jac[(m + i, i)] = d;
                }
            }
            if let Some((s, q0)) = self.reg {
                for (i, (&x, &x0)) in q.iter().zip(q0).enumerate() {
                    c.r[m + n + i] = s * (x - x0);
                    if with_jacobian {
                        c.jac[(m + n + i, i)] = s;
                    }
                }
            }
            c.q.clear();
            c.q.extend_from_slice(q);
            c.valid = true;
            c.has_jacobian = with_jacobian;
            let f = c.r.norm_squared();
            if !f.is_finite() || (with_jacobian && c.jac.iter().any(|x| !x.is_finite())) {
                c.non_finite = true;
                c.valid = false;
                return Err(ArgminError::msg("non-finite residual or Jacobian"));
            }
            if f < c.best.0 {
                c.best.0 = f;
                c.best.1.clear();
                c.best.1.extend_from_slice(q);
            }
        }
        Ok(())
    }
}

impl Operator for Adapter<'_> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;

    fn apply(&self, p: &DVector<f64>) -> std::result::Result<DVector<f64>, ArgminError> {
        self.ensure(p, false)?;
        Ok(self.cache.borrow().r.clone())
    }
}

impl Jacobian for Adapter<'_> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;

    fn jacobian(&self, p: &DVector<f64>) -> std::result::Result<DMatrix<f64>, ArgminError> {
        self.ensure(p, true)?;
        Ok(self.cache.borrow().jac.clone())
    }
}

impl CostFunction for Adapter<'_> {
    type Param = DVector<f64>;
    type Output = f64;

    fn cost(&self, p: &DVector<f64>) -> std::result::Result<f64, ArgminError> {
        self.ensure(p, false)?;
        Ok(self.cache.borrow().r.norm_squared())
    }
}

impl Gradient for Adapter<'_> {
    type Param = DVector<f64>;
    type Gradient = DVector<f64>;

    fn gradient(&self, p: &DVector<f64>) -> std::result::Result<DVector<f64>, ArgminError> {
        self.ensure(p, true)?;
        let c = self.cache.borrow();
        Ok(c.jac.tr_mul(&c.r) * 2.0)
    }
}

/// Counts argmin's iterations and, if asked, records them (an observer must be `'static`, hence
/// the shared handle).
#[derive(Clone)]
struct Recorder {
    inner: Rc<RefCell<RecorderData>>,
}

struct RecorderData {
    iterations: usize,
    record: bool,
    /// Whether argmin's cost is `‖r‖` (Gauss-Newton) rather than `‖r‖²`.
    cost_is_norm: bool,
    history: Vec<IterationRecord>,
    /// θ after the previous iteration (argmin's state drops it for Gauss-Newton).
    prev: Option<DVector<f64>>,
    /// argmin's cost (as `‖r‖²`) after the previous iteration (Gauss-Newton's state has none
    /// before its first).
    prev_cost: f64,
}

impl<J> Observe<IterState<DVector<f64>, DVector<f64>, J, (), (), f64>> for Recorder {
    fn observe_iter(
        &mut self,
        state: &IterState<DVector<f64>, DVector<f64>, J, (), (), f64>,
        _kv: &KV,
    ) -> std::result::Result<(), ArgminError> {
        let mut d = self.inner.borrow_mut();
        d.iterations += 1;
        if d.record {
            let cost = if d.cost_is_norm { state.get_cost().powi(2) } else { state.get_cost() };
            let prev = std::mem::replace(&mut d.prev_cost, cost);
            let step = match (state.get_param(), &d.prev) {
                (Some(a), Some(b)) => (a - b).norm(),
                _ => f64::NAN,
            };
            d.prev = state.get_param().cloned();
            let gradient_norm = state.get_gradient().map_or(f64::NAN, |g| g.amax());
            let iteration = d.iterations;
            d.history.push(IterationRecord {
                iteration,
                cost,
                cost_change: prev - cost,
                gradient_norm,
                step_norm: step,
                damping: 0.0,
                accepted: true,
            });
        }
        Ok(())
    }
}

/// What a run of either solver hands back to [`finish_solve`].
struct RunOutcome {
    termination: Option<Termination>,
    param: Option<DVector<f64>>,
}

/// Shared end of a solve: picks θ, maps an `Err` run, clamps, counts and finishes the report.
#[allow(clippy::too_many_arguments)]
fn finish_solve(
    adapter: &Adapter<'_>,
    start: &[f64],
    outcome: RunOutcome,
    recorder: &Recorder,
    options: &SolverOptions,
    log: &mut ClampLog,
    report: &mut SolveReport,
    started: Instant,
) {
    let problem = adapter.problem;
    let mut q: Vec<f64> = match &outcome.param {
        Some(p) if p.iter().all(|x| x.is_finite()) => p.as_slice().to_vec(),
        _ => adapter.cache.borrow().best.1.clone(),
    };
    let termination = match outcome.termination {
        Some(t) => t,
        None if adapter.cache.borrow().non_finite => Termination::NumericalFailure,
        None => {
            // argmin gave up with an error; a stationary point is still a convergence.
            let p = DVector::from_column_slice(&q);
            match adapter.gradient(&p) {
                Ok(g) if g.amax() <= options.gradient_tolerance => Termination::GradientTolerance,
                _ => Termination::Stalled,
            }
        }
    };
    let mut rec = recorder.inner.borrow_mut();
    report.termination = termination;
    report.iterations = rec.iterations;
    std::mem::swap(&mut report.history, &mut rec.history);
    let mut cache = adapter.cache.borrow_mut();
    report.residual_evaluations += cache.residual_evaluations;
    report.jacobian_evaluations = cache.jacobian_evaluations;
    finish_clamped(problem, &mut q, start, log, &mut cache.ws, report, started);
}

fn map_reason(reason: Option<&TerminationReason>, converged: Termination) -> Termination {
    match reason {
        Some(TerminationReason::MaxItersReached) => Termination::MaxIterations,
        Some(TerminationReason::TargetCostReached) => Termination::CostTolerance,
        Some(TerminationReason::SolverConverged) => converged,
        Some(TerminationReason::Timeout) => Termination::TimeBudget,
        _ => Termination::Stalled,
    }
}

impl Solver for ArgminGaussNewton {
    fn name(&self) -> &'static str {
        "argmin-gauss-newton"
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        let started = Instant::now();
        self.options.validate()?;
        let (q, ws) = start(problem, q0, report, Solver::name(self))?;
        let o = &self.options;
        let reg = (o.regularization > 0.0).then_some((o.regularization.sqrt(), q.as_slice()));
        let rows = problem.residual_dim() + problem.dof() * if reg.is_some() { 2 } else { 1 };
        let cache = RefCell::new(Adapter::new_cache(ws, problem, rows, &q));
        let adapter = Adapter { problem, weight: o.penalty_weight, reg, cache: &cache };
        let recorder = Recorder {
            inner: Rc::new(RefCell::new(RecorderData {
                iterations: 0,
                record: o.solver.record_history,
                cost_is_norm: true,
                history: std::mem::take(&mut report.history),
                prev: Some(DVector::from_column_slice(&q)),
                prev_cost: f64::NAN,
            })),
        };
        let x0 = DVector::from_column_slice(&q);
        let r0 = match adapter.apply(&x0) {
            Ok(r) => r.norm(),
            Err(_) => f64::NAN,
        };
        recorder.inner.borrow_mut().prev_cost = r0 * r0;
        let tol = (0.5 * o.solver.cost_decrease_tolerance * r0).max(f64::MIN_POSITIVE);
        let outcome = if r0.is_finite() {
            let target = o.solver.cost_tolerance.sqrt();
            match o.line_search {
                GaussNewtonLineSearch::MoreThuente => {
                    let solver = GaussNewtonLS::new(MoreThuenteLineSearch::new());
                    run_gauss_newton(adapter, solver, tol, x0, target, &o.solver, &recorder)
                }
                GaussNewtonLineSearch::Backtracking => {
                    let armijo = ArmijoCondition::new(1e-4).expect("1e-4 is in (0, 1)");
                    let solver = GaussNewtonLS::new(BacktrackingLineSearch::new(armijo));
                    run_gauss_newton(adapter, solver, tol, x0, target, &o.solver, &recorder)
                }
            }
        } else {
            RunOutcome { termination: Some(Termination::NumericalFailure), param: None }
        };
        finish_solve(&adapter, &q, outcome, &recorder, &o.solver, &mut self.log, report, started);
        Ok(())
    }
}

/// argmin's Gauss-Newton state: parameter, gradient and Jacobian types.
type GnState = IterState<DVector<f64>, DVector<f64>, DMatrix<f64>, (), (), f64>;

fn run_gauss_newton<'a, L>(
    adapter: Adapter<'a>,
    solver: GaussNewtonLS<L, f64>,
    tol: f64,
    x0: DVector<f64>,
    target: f64,
    o: &SolverOptions,
    recorder: &Recorder,
) -> RunOutcome
where
    GaussNewtonLS<L, f64>: argmin::core::Solver<Adapter<'a>, GnState>,
{
    let solver = solver.with_tolerance(tol).expect("a positive tolerance is valid");
    let max_iters = o.max_iterations as u64;
    let mut exec = Executor::new(adapter, solver)
        .configure(|s| s.param(x0).max_iters(max_iters).target_cost(target))
        .ctrlc(false)
        .add_observer(recorder.clone(), ObserverMode::Always);
    if let Some(t) = o.time_budget {
        exec = exec.timeout(t);
    }
    match exec.run() {
        Ok(mut res) => RunOutcome {
            termination: Some(map_reason(res.state.get_termination_reason(), Termination::CostDecreaseTolerance)),
            param: res.state.take_best_param().or_else(|| res.state.take_param()),
        },
        Err(_) => RunOutcome { termination: None, param: None },
    }
}

impl Solver for ArgminLbfgs {
    fn name(&self) -> &'static str {
        "argmin-lbfgs"
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        let started = Instant::now();
        self.options.validate()?;
        let (q, ws) = start(problem, q0, report, Solver::name(self))?;
        let o = &self.options;
        let rows = problem.residual_dim() + problem.dof();
        let cache = RefCell::new(Adapter::new_cache(ws, problem, rows, &q));
        let adapter = Adapter { problem, weight: o.penalty_weight, reg: None, cache: &cache };
        let recorder = Recorder {
            inner: Rc::new(RefCell::new(RecorderData {
                iterations: 0,
                record: o.solver.record_history,
                cost_is_norm: false,
                history: std::mem::take(&mut report.history),
                prev: Some(DVector::from_column_slice(&q)),
                prev_cost: f64::NAN,
            })),
        };
        let x0 = DVector::from_column_slice(&q);
        let f0 = adapter.cost(&x0).unwrap_or(f64::NAN);
        recorder.inner.borrow_mut().prev_cost = f0;
        let outcome = if f0.is_finite() {
            let tol_grad = o.solver.gradient_tolerance;
            let solver = LBFGS::new(MoreThuenteLineSearch::new(), o.memory)
                .with_tolerance_grad(tol_grad)
                .and_then(|s| s.with_tolerance_cost(o.solver.cost_decrease_tolerance * f0))
                .expect("non-negative tolerances are valid");
            let target = o.solver.cost_tolerance;
            let max_iters = o.solver.max_iterations as u64;
            let mut exec = Executor::new(adapter, solver)
                .configure(|s| s.param(x0).max_iters(max_iters).target_cost(target))
                .ctrlc(false)
                .add_observer(recorder.clone(), ObserverMode::Always);
            if let Some(t) = o.solver.time_budget {
                exec = exec.timeout(t);
            }
            match exec.run() {
                Ok(mut res) => {
                    let grad_converged = res.state.get_gradient().is_some_and(|g| g.norm() < tol_grad);
                    let converged = if grad_converged {
                        Termination::GradientTolerance
                    } else {
                        Termination::CostDecreaseTolerance
                    };
                    RunOutcome {
                        termination: Some(map_reason(res.state.get_termination_reason(), converged)),
                        param: res.state.take_best_param().or_else(|| res.state.take_param()),
                    }
                }
                Err(_) => RunOutcome { termination: None, param: None },
            }
        } else {
            RunOutcome { termination: Some(Termination::NumericalFailure), param: None }
        };
        finish_solve(&adapter, &q, outcome, &recorder, &o.solver, &mut self.log, report, started);
        Ok(())
    }
}
