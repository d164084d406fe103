//! Gauss-Newton with bounds for kinetik IK problems.
//!
//! Each iteration linearises the stacked residual, `‖r + J s‖²`, and solves the normal equations
//! `(JᵀJ) s = −Jᵀr` over the parameters that are not held at a bound (the active set, see
//! [`kinetik_core::normal`]) by a pivoted Cholesky factorisation, which is rank-revealing: at a
//! singular pose (a stretched arm, coincident axes) it still returns an exact least-squares step
//! instead of NaN. The step is projected onto the box and shortened by Armijo backtracking along
//! the projected path until f decreases sufficiently, so θ never leaves the limits and f never
//! increases.
//!
//! The backends behind the `argmin` feature ([`argmin_backend`]) put argmin's solvers on the same
//! problem for comparison.

use std::time::Instant;

use kinetik_core::normal::{LsqAttempt, LsqBuffers, LsqScratch, run_bounded_lsq};
use kinetik_core::{Problem, RestartOptions, Result, SolveReport, Solver, SolverOptions};

#[cfg(feature = "argmin")]
pub mod argmin_backend;

/// Options of [`GaussNewton`].
#[derive(Debug, Clone, PartialEq)]
pub struct GaussNewtonOptions {
    /// Shared iteration limits and tolerances.
    pub solver: SolverOptions,
    /// Armijo sufficient-decrease constant c₁ in `f(θ(α)) ≤ f(θ) + c₁ ∇fᵀ(θ(α) − θ)`. Default 1e-4.
    pub armijo: f64,
    /// Backtracking factor for the step length. Default 0.5.
    pub backtrack: f64,
    /// Backtracking steps before the iteration is declared stalled. Default 40.
    pub max_backtracks: usize,
    /// Relative pivot tolerance of the rank-revealing solve. Default 1e-12.
    pub rank_tolerance: f64,
    /// Random restarts (off by default).
    pub restarts: RestartOptions,
}

impl Default for GaussNewtonOptions {
    fn default() -> Self {
        GaussNewtonOptions {
            solver: SolverOptions::default(),
            armijo: 1e-4,
            backtrack: 0.5,
            max_backtracks: 40,
            rank_tolerance: 1e-12,
            restarts: RestartOptions::default(),
        }
    }
}

impl GaussNewtonOptions {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        self.solver.validate()?;
        self.restarts.validate()?;
        let bad = |name: &'static str| {
            Err(kinetik_core::Error::InvalidOption { name, reason: "must be strictly between 0 and 1".into() })
        };
        if !(self.armijo > 0.0 && self.armijo < 1.0) {
            return bad("armijo");
        }
        if !(self.backtrack > 0.0 && self.backtrack < 1.0) {
            return bad("backtrack");
        }
        if !(self.rank_tolerance > 0.0 && self.rank_tolerance < 1.0) {
            return bad("rank_tolerance");
        }
        Ok(())
    }
}

/// The native Gauss-Newton solver. Owns its scratch; reuse it across solves (no allocation
/// after the first solve of a given problem shape).
#[derive(Debug, Clone, Default)]
pub struct GaussNewton {
    /// Options, read at every solve.
    pub options: GaussNewtonOptions,
    scratch: Option<LsqScratch>,
}

impl GaussNewton {
    /// A solver with the given options.
    pub fn new(options: GaussNewtonOptions) -> Self {
        GaussNewton { options, scratch: None }
    }
}

impl Solver for GaussNewton {
    fn name(&self) -> &'static str {
        "gauss-newton"
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        let started = Instant::now();
        self.options.validate()?;
        kinetik_core::kinematics::check_q(problem.rig(), q0)?;
        let opts = &self.options;
        LsqScratch::ensure(&mut self.scratch, problem)?.solve_with_restarts(
            problem,
            q0,
            &opts.restarts,
            opts.solver.time_budget,
            started,
            report,
            |b, start, rep, may_abandon| solve_once(opts, problem, start, b, rep, started, may_abandon),
        )
    }
}

fn solve_once(
    opts: &GaussNewtonOptions,
    problem: &Problem,
    q0: &[f64],
    b: &mut LsqBuffers,
    report: &mut SolveReport,
    started: Instant,
    may_abandon: bool,
) -> Result<()> {
    let attempt = LsqAttempt {
        name: "gauss-newton",
        options: &opts.solver,
        restarts: &opts.restarts,
        stagnation: kinetik_core::StagnationRule::GAUSS_NEWTON,
        started,
        may_abandon,
    };
    let bounds = problem.bounds();
    run_bounded_lsq(attempt, problem, q0, b, report, |b, f, report| {
        // The Gauss-Newton step on the free parameters (no damping): in the dual form when there
        // are fewer residuals than parameters and J has full row rank, else from JᵀJ. It is
        // projected onto the box, not pinned as LM's is: pinning measured more evaluations for
        // the undamped step (Panda 171 vs 133, humanoid 53.6 vs 41.6 per solve; docs/design.md).
        let dual = b.ne.dual_pays();
        if dual {
            b.ne.assemble_dual(&b.ws);
        }
        if !(dual && b.ne.solve_dual(&b.ws, 0.0, opts.rank_tolerance)) {
            b.ne.assemble_hessian(&b.ws);
            b.ne.solve(|_, _| 0.0, opts.rank_tolerance);
        }
        // Armijo backtracking along the projected path θ(α) = P(θ + α s).
        let mut alpha = 1.0;
        for _ in 0..=opts.max_backtracks {
            for i in 0..b.q.len() {
                b.trial[i] = b.q[i] + alpha * b.ne.step[i];
            }
            bounds.project(&mut b.trial);
            let dir: f64 = (0..b.q.len()).map(|i| b.ne.g[i] * (b.trial[i] - b.q[i])).sum();
            let ft = b.evaluate_trial(problem);
            report.residual_evaluations += 1;
            // ∇f = 2g, so the Armijo condition reads f(θ(α)) ≤ f + c₁·2gᵀ(θ(α) − θ).
            if ft.is_finite() && ft < f && ft <= f + opts.armijo * 2.0 * dir {
                return (Some(ft), 0.0);
            }
            alpha *= opts.backtrack;
        }
        (None, 0.0)
    })
}
