//! Gauss-Newton with bounds for kinetik IK problems.
//!
//! Each iteration linearises the stacked residual, `‖r + J s‖²`, and solves the normal equations
//! `(JᵀJ) s = −Jᵀr` over the parameters that are not held at a bound (the active set, see
//! [`kinetik_lsq::bounded`]) by a pivoted Cholesky factorisation, which is rank-revealing: at a
//! singular pose (a stretched arm, coincident axes) it still returns an exact least-squares step
//! instead of NaN. The step is projected onto the box and shortened by Armijo backtracking along
//! the projected path until f decreases sufficiently, so θ never leaves the limits and f never
//! increases.
//!
//! The solver is [`GaussNewton`], the bounded least-squares iteration of `kinetik-lsq` with
//! [`GaussNewtonOptions`] as its step rule. `kinetik-backends` puts argmin's solvers on the same
//! problems for comparison.

use kinetik_core::driver::Counted;
use kinetik_core::{Result, SolverOptions, StagnationRule};
use kinetik_lsq::{LeastSquares, LsqBuffers, StepRule};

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
}

impl Default for GaussNewtonOptions {
    fn default() -> Self {
        GaussNewtonOptions {
            solver: SolverOptions::default(),
            armijo: 1e-4,
            backtrack: 0.5,
            max_backtracks: 40,
            rank_tolerance: 1e-12,
        }
    }
}

impl GaussNewtonOptions {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        self.solver.validate()?;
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

/// The native Gauss-Newton solver: the bounded least-squares iteration with Gauss-Newton's
/// step rule. Owns its scratch; reuse it across solves (no allocation after the first solve of
/// a given problem shape). Restarts come from [`kinetik_core::Restarting`].
pub type GaussNewton = LeastSquares<GaussNewtonOptions>;

/// Gauss-Newton's rule for abandoning a stagnating attempt while restarts remain: 4 iterations,
/// 0.9 (less than 10 % decrease). It abandons undamped steps' slower progress less eagerly than
/// LM's rule, which cost GN successes (docs/benchmarks.md, "Restart and safeguard settings").
pub const STAGNATION: StagnationRule = StagnationRule { window: 4, ratio: 0.9 };

impl StepRule for GaussNewtonOptions {
    type State = ();

    fn name(&self) -> &'static str {
        "gauss-newton"
    }

    fn solver_options(&self) -> &SolverOptions {
        &self.solver
    }

    fn validate(&self) -> Result<()> {
        GaussNewtonOptions::validate(self)
    }

    fn stagnation(&self) -> StagnationRule {
        STAGNATION
    }

    fn trial(&self, _: &mut (), b: &mut LsqBuffers, f: f64, p: &mut Counted<'_>) -> (Option<f64>, f64) {
        let bounds = p.problem().bounds();
        // The Gauss-Newton step on the free parameters (no damping): in the dual form when there
        // are fewer residuals than parameters and J has full row rank, else from JᵀJ. It is
        // projected onto the box, not pinned as LM's is: pinning measured more evaluations for
        // the undamped step (docs/design.md, "Bounded steps").
        let dual = b.ne.dual_pays();
        if dual {
            b.ne.assemble_dual(&b.ws);
        }
        if !(dual && b.ne.solve_dual(&b.ws, 0.0, self.rank_tolerance)) {
            b.ne.assemble_hessian(&b.ws);
            b.ne.solve(|_, _| 0.0, self.rank_tolerance);
        }
        // Armijo backtracking along the projected path θ(α) = P(θ + α s).
        let mut alpha = 1.0;
        for _ in 0..=self.max_backtracks {
            for i in 0..b.q.len() {
                b.trial[i] = b.q[i] + alpha * b.ne.step[i];
            }
            bounds.project(&mut b.trial);
            // The path's move; a wrapped angle moved by its step, not by the whole turns.
            let moved = |i: usize| if bounds.wraps(i) { alpha * b.ne.step[i] } else { b.trial[i] - b.q[i] };
            let dir: f64 = (0..b.q.len()).map(|i| b.ne.g[i] * moved(i)).sum();
            let ft = b.evaluate_trial(p);
            // ∇f = 2g, so the Armijo condition reads f(θ(α)) ≤ f + c₁·2gᵀ(θ(α) − θ).
            if ft.is_finite() && ft < f && ft <= f + self.armijo * 2.0 * dir {
                return (Some(ft), 0.0);
            }
            alpha *= self.backtrack;
        }
        (None, 0.0)
    }
}
