//! The `levenberg-marquardt` crate (a port of MINPACK's `lmder`) as a kinetik [`Solver`], for
//! comparison with the native Levenberg-Marquardt solver on the same [`Problem`].
//!
//! # How the problem is handed over
//!
//! The crate minimises `½‖r‖²` over an unconstrained `θ ∈ ℝⁿ`; kinetik's `f = ‖r‖²` has the same
//! minimisers. It has no bounds, so the joint limits enter as `n` extra penalty rows appended to
//! the problem's residual and Jacobian:
//!
//! ```text
//! r_{m+i} = k · ((lᵢ − θᵢ)⁺ + (θᵢ − uᵢ)⁺),   ∂r_{m+i}/∂θᵢ = −k below lᵢ, +k above uᵢ, 0 inside,
//! ```
//!
//! with `k` = [`MinpackLmOptions::penalty_weight`] (so a violation `v` costs `k²v²`). Infinite
//! bounds give a zero row. The penalty is soft: the crate's θ may end slightly outside the limits
//! (by about `‖∇f_goal‖ / (2k²)` when a goal pulls against a limit, more when it stopped early).
//! The returned θ is therefore **clamped into the bounds**, the final cost and goal errors are
//! computed at the clamped θ (by [`SolveReport::finish`]), and how far the unclamped θ was
//! outside is reported by the solver's [`ClampLog`] ([`MinpackLm::clamp_log`]);
//! `SolveReport` has no field for it.
//!
//! # Options mapping
//!
//! | [`SolverOptions`] | the crate | note |
//! |---|---|---|
//! | `cost_decrease_tolerance` | `ftol` | both are the relative decrease of `‖r‖²` in a step; the crate also asks the predicted decrease to be that small |
//! | `step_tolerance` | `xtol` | the crate tests its trust-region radius `Δ ≤ xtol·‖Dθ‖` (scaled), not the step itself |
//! | `gradient_tolerance` | `gtol` | the crate's test is the scale-free cosine `max_i |Jᵢᵀr| / (‖Jᵢ‖‖r‖)`, not a gradient norm |
//! | `max_iterations` | enforced by this adapter | an iteration is one Jacobian evaluation (the crate computes J once per accepted step) |
//! | `cost_tolerance` | enforced by this adapter | tested (on the penalised cost) at every accepted point |
//! | `time_budget` | enforced by this adapter | checked once an iteration |
//! | [`MinpackLmOptions::max_evaluations`] | `patience` | the crate stops after `patience·(n + 1)` residual evaluations; `patience = ⌈max_evaluations / (n + 1)⌉` |
//!
//! The adapter enforces its tests by declining to compute the next Jacobian (the crate then
//! stops with `TerminationReason::User`, at its last accepted point).
//!
//! # Termination mapping
//!
//! | the crate's `TerminationReason` | [`Termination`] |
//! |---|---|
//! | `ResidualsZero` | `CostTolerance` |
//! | `Orthogonal` (gtol) | `GradientTolerance` |
//! | `Converged { ftol: true, .. }` | `CostDecreaseTolerance` |
//! | `Converged { xtol: true, ftol: false }` | `StepTolerance` |
//! | `NoImprovementPossible("ftol" / "xtol" / "gtol")` (the test passed at machine precision) | `CostDecreaseTolerance` / `StepTolerance` / `GradientTolerance` |
//! | `LostPatience` (evaluation cap) | `MaxIterations` |
//! | `Numerical(_)` (NaN or ∞) | `NumericalFailure` |
//! | `User(_)` (this adapter's tests) | `CostTolerance`, `MaxIterations` or `TimeBudget`, whichever stopped it |
//! | `NoParameters`, `NoResiduals`, `WrongDimensions(_)` (cannot happen after the checks) | `Stalled` |
//!
//! # Counts and history
//!
//! `iterations` counts Jacobian evaluations (outer iterations). `residual_evaluations` counts
//! this adapter's residual-only evaluations (the crate's `number_of_evaluations`, plus one for
//! `initial_cost` and one in `finish`); `jacobian_evaluations` counts evaluations with the
//! Jacobian. The history has one record per iteration, costs being penalised costs: every
//! iteration but the last ends with an accepted step; the last one is `accepted` if θ moved in
//! it (its `gradient_norm` is NaN). The crate does not expose its rejected trial steps or its
//! damping λ (recorded as NaN); `gradient_norm` is the max-norm of the penalised `2Jᵀr`.
//!
//! Every solve allocates (the crate returns owned vectors and matrices from each evaluation).

use std::cell::RefCell;
use std::time::Instant;

use kinetik_core::nalgebra::storage::Owned;
use kinetik_core::nalgebra::{DMatrix, DVector, Dyn};
use kinetik_core::{
    Error, IterationRecord, Problem, Result, SolveReport, Solver, SolverOptions, StopRule, Termination, Workspace,
    positive,
};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};

use crate::common::{ClampLog, finish_clamped, penalty_cost, penalty_row, start};

/// Options of [`MinpackLm`].
#[derive(Debug, Clone, PartialEq)]
pub struct MinpackLmOptions {
    /// The shared options, mapped onto the crate as in the [module docs](self). Default
    /// [`SolverOptions::default`].
    pub solver: SolverOptions,
    /// Weight `k` of the joint-limit penalty rows `k·((l − θ)⁺ + (θ − u)⁺)`. Default `100`: a
    /// violation of 1 mrad costs as much as a goal error of 0.1 m, and a goal pulling with unit
    /// gradient against a limit leaves θ about `5e-5` outside before the final clamp. For a
    /// reachable target within the limits the penalty is zero at the solution, so `k` only
    /// shapes the path: larger `k` made the problem stiffer and the crate slower (Panda, 200
    /// seeded full-pose targets from the zero pose: 64 % success at `k = 100`, 62 % at 300,
    /// 57 % at 1000; UR5 unchanged at 84 %).
    pub penalty_weight: f64,
    /// Cap on residual evaluations, mapped onto the crate's `patience`. Default `None`:
    /// `10 · max_iterations`.
    pub max_evaluations: Option<usize>,
    /// The crate's initial trust-region factor (`stepbound`, its default `100`). Default `1`:
    /// the first step is then at most `‖Dθ₀‖` (or 1 rad at θ₀ = 0) instead of 100 times that,
    /// which with `scale_diag` on kept the UR5 from jumping to far basins (72 % → 84 %).
    pub stepbound: f64,
    /// The crate's variable rescaling by the Jacobian's column norms (`scale_diag`, its default
    /// `true`). Default `false`: MINPACK only ever *grows* the scale of a variable, so once a
    /// penalty row (of weight `k`) has been active for a joint, that joint's trust region stays
    /// `k` times smaller for the rest of the solve and it all but freezes (Panda: 22 % success
    /// with scaling, 57 % without, at `k = 1000`).
    pub scale_diag: bool,
}

impl Default for MinpackLmOptions {
    fn default() -> Self {
        MinpackLmOptions {
            solver: SolverOptions::default(),
            penalty_weight: 100.0,
            max_evaluations: None,
            stepbound: 1.0,
            scale_diag: false,
        }
    }
}

impl MinpackLmOptions {
    /// Checks every field is in range (the crate panics on some out-of-range values).
    pub fn validate(&self) -> Result<()> {
        self.solver.validate()?;
        positive("penalty_weight", self.penalty_weight)?;
        positive("stepbound", self.stepbound)?;
        if self.max_evaluations == Some(0) {
            return Err(Error::InvalidOption { name: "max_evaluations", reason: "must be ≥ 1".into() });
        }
        Ok(())
    }
}

/// The `levenberg-marquardt` crate's MINPACK-style LM as a [`Solver`] (name `"minpack-lm"`).
///
/// Joint limits are penalty rows and the result is clamped; see the [module docs](self).
#[derive(Debug, Clone, Default)]
pub struct MinpackLm {
    /// The options.
    pub options: MinpackLmOptions,
    log: ClampLog,
}

impl MinpackLm {
    /// A solver with the given options.
    pub fn new(options: MinpackLmOptions) -> Self {
        MinpackLm { options, log: ClampLog::default() }
    }

    /// How far the crate's θ left the bounds before it was clamped.
    pub fn clamp_log(&self) -> ClampLog {
        self.log
    }
}

/// What stopped the solve from inside the adapter.
#[derive(Debug, Clone, Copy)]
enum AdapterStop {
    Cost,
    Budget(Termination),
}

/// Mutable state behind the crate's `&self` evaluation methods.
struct Inner<'h> {
    ws: Workspace,
    residual_evaluations: usize,
    jacobian_evaluations: usize,
    /// Penalised cost and θ at the previous Jacobian evaluation (the last accepted point).
    last: Option<(f64, Vec<f64>)>,
    /// Best finite point evaluated (penalised cost, θ), a fallback if the crate's θ is not finite.
    best: (f64, Vec<f64>),
    stop: Option<AdapterStop>,
    history: Option<&'h mut Vec<IterationRecord>>,
}

struct Adapter<'a, 'h> {
    problem: &'a Problem,
    params: DVector<f64>,
    weight: f64,
    rule: StopRule<'a>,
    cost_tolerance: f64,
    inner: RefCell<Inner<'h>>,
}

impl Adapter<'_, '_> {
    fn rows(&self) -> usize {
        self.problem.residual_dim() + self.problem.dof()
    }

    /// Evaluates the problem at `params` into the workspace; returns the penalised cost.
    fn eval(&self, inner: &mut Inner<'_>, with_jacobian: bool) -> f64 {
        let q = self.params.as_slice();
        let f = self.problem.evaluate_unchecked(q, &mut inner.ws, with_jacobian);
        let fp = f + penalty_cost(self.problem.bounds(), self.weight, q);
        if fp.is_finite() && fp < inner.best.0 {
            inner.best.0 = fp;
            inner.best.1.clear();
            inner.best.1.extend_from_slice(q);
        }
        fp
    }
}

impl Adapter<'_, '_> {
    /// The crate stopped inside an iteration, which the Jacobian hook never saw end: records it
    /// (accepted if θ moved; `gradient_norm` NaN, as no Jacobian is computed for it).
    fn record_last_iteration(&self) {
        let mut guard = self.inner.borrow_mut();
        let inner = &mut *guard;
        let Some((before, prev)) = inner.last.take() else { return };
        let q = self.params.as_slice();
        let fp = self.eval(inner, false);
        inner.residual_evaluations += 1;
        let step = prev.iter().zip(q).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        if let Some(h) = inner.history.as_deref_mut() {
            h.push(IterationRecord {
                iteration: inner.jacobian_evaluations,
                cost: fp,
                cost_change: before - fp,
                gradient_norm: f64::NAN,
                step_norm: step,
                damping: f64::NAN,
                accepted: step > 0.0,
            });
        }
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Adapter<'_, '_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.params.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.params.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let mut inner = self.inner.borrow_mut();
        self.eval(&mut inner, false);
        inner.residual_evaluations += 1;
        let m = self.problem.residual_dim();
        let b = self.problem.bounds();
        let mut r = DVector::zeros(self.rows());
        r.rows_mut(0, m).copy_from(inner.ws.residual());
        for (i, &x) in self.params.iter().enumerate() {
            r[m + i] = penalty_row(b, self.weight, i, x).0;
        }
        Some(r)
    }

    /// Also the adapter's once-an-iteration hook: the crate asks for J at θ₀ and after every
    /// accepted step, so this records the step that led here and runs the tests the crate lacks.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let mut guard = self.inner.borrow_mut();
        let inner = &mut *guard;
        let fp = self.eval(inner, true);
        inner.jacobian_evaluations += 1;
        let (m, n) = (self.problem.residual_dim(), self.problem.dof());
        let b = self.problem.bounds();
        let mut jac = DMatrix::zeros(m + n, n);
        jac.rows_mut(0, m).copy_from(inner.ws.jacobian());
        for (i, &x) in self.params.iter().enumerate() {
            jac[(m + i, i)] = penalty_row(b, self.weight, i, x).1;
        }
        let q = self.params.as_slice();
        if let Some((before, prev)) = inner.last.as_mut() {
            // The (jacobian_evaluations − 1)-th iteration just ended with an accepted step.
            let iteration = inner.jacobian_evaluations - 1;
            if let Some(h) = inner.history.as_deref_mut() {
                let step = prev.iter().zip(q).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
                let mut grad = 0.0f64;
                let r = inner.ws.residual();
                for j in 0..n {
                    let mut g = inner.ws.jacobian().column(j).dot(r);
                    g += jac[(m + j, j)] * penalty_row(b, self.weight, j, q[j]).0;
                    grad = grad.max((2.0 * g).abs());
                }
                h.push(IterationRecord {
                    iteration,
                    cost: fp,
                    cost_change: *before - fp,
                    gradient_norm: grad,
                    step_norm: step,
                    damping: f64::NAN,
                    accepted: true,
                });
            }
            *before = fp;
            prev.clear();
            prev.extend_from_slice(q);
            if fp <= self.cost_tolerance {
                inner.stop = Some(AdapterStop::Cost);
                return None;
            }
            if let Some(t) = self.rule.budget(iteration) {
                inner.stop = Some(AdapterStop::Budget(t));
                return None;
            }
        } else {
            inner.last = Some((fp, q.to_vec()));
            if fp <= self.cost_tolerance {
                inner.stop = Some(AdapterStop::Cost);
                return None;
            }
        }
        Some(jac)
    }
}

fn map_termination(reason: &TerminationReason, stop: Option<AdapterStop>) -> Termination {
    match reason {
        TerminationReason::ResidualsZero => Termination::CostTolerance,
        TerminationReason::Orthogonal => Termination::GradientTolerance,
        TerminationReason::Converged { ftol: true, .. } => Termination::CostDecreaseTolerance,
        TerminationReason::Converged { .. } => Termination::StepTolerance,
        TerminationReason::NoImprovementPossible("ftol") => Termination::CostDecreaseTolerance,
        TerminationReason::NoImprovementPossible("xtol") => Termination::StepTolerance,
        TerminationReason::NoImprovementPossible(_) => Termination::GradientTolerance,
        TerminationReason::LostPatience => Termination::MaxIterations,
        TerminationReason::Numerical(_) => Termination::NumericalFailure,
        TerminationReason::User(_) => match stop {
            Some(AdapterStop::Cost) => Termination::CostTolerance,
            Some(AdapterStop::Budget(t)) => t,
            None => Termination::Stalled,
        },
        _ => Termination::Stalled,
    }
}

impl Solver for MinpackLm {
    fn name(&self) -> &'static str {
        "minpack-lm"
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        let started = Instant::now();
        self.options.validate()?;
        let (mut q, ws) = start(problem, q0, report, Solver::name(self))?;
        let q_start = q.clone();

        let o = &self.options;
        let n = problem.dof();
        let max_evaluations = o.max_evaluations.unwrap_or(10 * o.solver.max_iterations);
        let patience = max_evaluations.div_ceil(n + 1).max(1);
        let lm = LevenbergMarquardt::new()
            .with_ftol(o.solver.cost_decrease_tolerance)
            .with_xtol(o.solver.step_tolerance)
            .with_gtol(o.solver.gradient_tolerance)
            .with_patience(patience)
            .with_stepbound(o.stepbound)
            .with_scale_diag(o.scale_diag);

        let mut history = std::mem::take(&mut report.history);
        let record = o.solver.record_history;
        let adapter = Adapter {
            problem,
            params: DVector::from_column_slice(&q),
            weight: o.penalty_weight,
            rule: StopRule::new(&o.solver, started),
            cost_tolerance: o.solver.cost_tolerance,
            inner: RefCell::new(Inner {
                ws,
                residual_evaluations: 0,
                jacobian_evaluations: 0,
                last: None,
                best: (f64::INFINITY, q.clone()),
                stop: None,
                history: if record { Some(&mut history) } else { None },
            }),
        };
        let (adapter, lm_report) = lm.minimize(adapter);
        if record && !termination_was_adapter(&lm_report.termination) {
            adapter.record_last_iteration();
        }
        let Adapter { params, inner, .. } = adapter;
        let inner = inner.into_inner();
        let termination = map_termination(&lm_report.termination, inner.stop);
        let Inner { mut ws, residual_evaluations, jacobian_evaluations, best, .. } = inner;

        q.clear();
        if params.iter().all(|x| x.is_finite()) {
            q.extend_from_slice(params.as_slice());
        } else {
            q.extend_from_slice(&best.1);
        }
        report.history = history;
        report.termination = termination;
        report.residual_evaluations += residual_evaluations;
        report.jacobian_evaluations = jacobian_evaluations;
        // The iteration in progress when the crate stopped counts; one the adapter declined to
        // start does not.
        report.iterations = if termination_was_adapter(&lm_report.termination) {
            jacobian_evaluations.saturating_sub(1)
        } else {
            jacobian_evaluations
        };
        finish_clamped(problem, &mut q, &q_start, &mut self.log, &mut ws, report, started);
        Ok(())
    }
}

fn termination_was_adapter(reason: &TerminationReason) -> bool {
    matches!(reason, TerminationReason::User(_))
}
