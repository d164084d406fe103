//! Levenberg-Marquardt with bounds for kinetik IK problems.
//!
//! Each iteration solves the damped normal equations `(JᵀJ + λD) s = −Jᵀr` over the parameters
//! not held at a bound (the active set, see [`kinetik_lsq::bounded`]), keeps the step in the box
//! by pinning the parameters that would cross a bound, and accepts it only if f decreases. `D`
//! is the identity, or `diag(JᵀJ)` with Marquardt scaling. The damping λ follows one of the rules
//! in [`Damping`]: the adaptive gain-ratio rule of Nielsen (1999), or the rules used in IK practice — Chan & Lawrence (λ = c·E, the default,
//! because it measured best, see `docs/benchmarks.md`), Sugihara (λ = E + w̄) and Wampler (fixed
//! λ) — each safeguarded so that a step that would increase f is retried with more damping.
//!
//! The solver is [`LevenbergMarquardt`], the bounded least-squares iteration of `kinetik-lsq`
//! with [`LmOptions`] as its step rule. `kinetik-backends` puts the `levenberg-marquardt` crate
//! on the same problems for comparison.

use kinetik_core::driver::Counted;
use kinetik_core::{Error, Result, SolverOptions, StagnationRule, nonneg};
use kinetik_lsq::{LeastSquares, LsqBuffers, StepRule};

/// How the damping λ is chosen. `E = f/2 = ½‖r‖²` below, the error energy of Sugihara (2011).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// Adaptive, by the gain ratio ρ = (actual decrease)/(predicted decrease) (Nielsen 1999;
    /// Madsen, Nielsen & Tingleff 2004, §3.2): λ₀ = τ·max diag(JᵀJ); on ρ > 0 accept and
    /// λ ← λ·max(⅓, 1 − (2ρ − 1)³), ν ← 2; otherwise reject and λ ← λν, ν ← 2ν.
    Nielsen {
        /// τ, the initial damping relative to the largest diagonal of JᵀJ.
        tau: f64,
    },
    /// λ = c·E (Chan & Lawrence 1988): damping vanishes as the goals are met.
    Chan {
        /// c.
        scale: f64,
    },
    /// λ = E + w̄ (Sugihara 2011): as Chan, plus a small bias that keeps the system regular at
    /// singular poses and for unreachable targets.
    Sugihara {
        /// w̄.
        bias: f64,
    },
    /// A fixed λ: damped least squares (Wampler 1986).
    Wampler {
        /// λ.
        lambda: f64,
    },
}

impl Default for Damping {
    /// [`Damping::Chan`] with c = 0.05: the fastest rule at equal success in the measurements of
    /// `docs/benchmarks.md` (arm pose targets from the zero pose, with restarts, stopping at the
    /// defaults' goal tolerance).
    fn default() -> Self {
        Damping::Chan { scale: 0.05 }
    }
}

/// Options of [`LevenbergMarquardt`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmOptions {
    /// Shared iteration limits and tolerances.
    pub solver: SolverOptions,
    /// The damping rule. Default [`Damping::Chan`] with c = 0.05 (measured best).
    pub damping: Damping,
    /// Scale the damping by `diag(JᵀJ)` (Marquardt 1963) instead of the identity. Default off.
    pub marquardt_scaling: bool,
    /// Rejected trials per iteration before the solve is declared stalled. Default 30.
    pub max_rejections: usize,
    /// Geodesic acceleration (Transtrum & Sethna 2012): correct each step for the residual's
    /// curvature along it, at one more residual evaluation per trial. It pays where weak
    /// regularisation leaves a curved valley of near-exact solutions (a retarget's pinned legs,
    /// whose null space only a faint pull towards the clip decides): there the plain step
    /// leaves the valley to second order, is rejected or shortened, and LM crawls. Where goals
    /// alone decide the answer it only costs. Default off: on the real retarget clip it paid
    /// from the previous frame's solution but not from the retarget's predicted start, except
    /// under very weak pulls (docs/benchmarks.md, "Retargeting a real clip").
    pub geodesic_acceleration: bool,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            solver: SolverOptions::default(),
            damping: Damping::default(),
            marquardt_scaling: false,
            max_rejections: 30,
            geodesic_acceleration: false,
        }
    }
}

impl LmOptions {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        self.solver.validate()?;
        match self.damping {
            Damping::Nielsen { tau } => nonneg("damping.tau", tau)?,
            Damping::Chan { scale } => nonneg("damping.scale", scale)?,
            Damping::Sugihara { bias } => nonneg("damping.bias", bias)?,
            Damping::Wampler { lambda } => nonneg("damping.lambda", lambda)?,
        }
        if self.max_rejections == 0 {
            return Err(Error::InvalidOption { name: "max_rejections", reason: "must be ≥ 1".into() });
        }
        Ok(())
    }
}

/// The native Levenberg-Marquardt solver: the bounded least-squares iteration with LM's damped
/// step rule. Owns its scratch; reuse it across solves (no allocation after the first solve of a
/// given problem shape). Restarts come from [`kinetik_core::Restarting`].
pub type LevenbergMarquardt = LeastSquares<LmOptions>;

/// LM's rule for abandoning a stagnating attempt while restarts remain, with the Chan and
/// Nielsen dampings: 2 iterations, 0.7 (less than 30 % decrease), the best of the windows and
/// ratios measured (docs/benchmarks.md, "Restart and safeguard settings").
pub const STAGNATION: StagnationRule = StagnationRule { window: 2, ratio: 0.7 };

/// The rule for the slow fixed-λ dampings (Sugihara, Wampler): Gauss-Newton's more patient
/// 4 iterations and 0.9; with [`STAGNATION`] they lost successes (docs/benchmarks.md).
pub const STAGNATION_FIXED_DAMPING: StagnationRule = StagnationRule { window: 4, ratio: 0.9 };

/// What LM carries from one iteration to the next within an attempt.
#[derive(Debug, Clone)]
pub struct LmState {
    /// Nielsen's λ (set from JᵀJ at the first iteration) and ν.
    lambda: f64,
    nu: f64,
    /// Fixed rules: the safeguard factor an iteration starts from (see `BOOST_DECAY`).
    boost: f64,
}

impl Default for LmState {
    fn default() -> Self {
        LmState { lambda: f64::NAN, nu: 2.0, boost: 1.0 }
    }
}

/// Factor on the fixed rules' λ after each rejected trial: the best of the factors measured
/// (docs/benchmarks.md, "Restart and safeguard settings").
const SAFEGUARD_BOOST: f64 = 5.0;

/// The next iteration starts from the accepted safeguard factor divided by this (never below
/// 1), instead of from 1: where the rule's λ is too small (near a constrained or singular
/// solution), every iteration would otherwise repeat the same rejections. The best of the
/// decays measured (docs/benchmarks.md, "Restart and safeguard settings").
const BOOST_DECAY: f64 = 2.0;

/// Geodesic acceleration's finite-difference step h (relative to the step) and its largest
/// accepted `2‖a‖/‖v‖`: the values Transtrum & Sethna (2012) recommend.
const GEODESIC_H: f64 = 0.1;
const GEODESIC_ALPHA: f64 = 0.75;

/// Floor of a Marquardt scale entry relative to the largest diagonal, so a parameter that does
/// not move any residual (a zero column of J) is still damped.
const SCALE_FLOOR: f64 = 1e-9;

impl StepRule for LmOptions {
    type State = LmState;

    fn name(&self) -> &'static str {
        "lm"
    }

    fn solver_options(&self) -> &SolverOptions {
        &self.solver
    }

    fn validate(&self) -> Result<()> {
        LmOptions::validate(self)
    }

    fn stagnation(&self) -> StagnationRule {
        match self.damping {
            Damping::Sugihara { .. } | Damping::Wampler { .. } => STAGNATION_FIXED_DAMPING,
            Damping::Chan { .. } | Damping::Nielsen { .. } => STAGNATION,
        }
    }

    fn trial(&self, st: &mut LmState, b: &mut LsqBuffers, f: f64, p: &mut Counted<'_>) -> (Option<f64>, f64) {
        let opts = self;
        let bounds = p.problem().bounds();
        // With D = I and fewer residuals than parameters, the damped step is solved in the dual
        // (m×m) form; JᵀJ is then never formed.
        let dual = !opts.marquardt_scaling && b.ne.dual_pays();
        if dual {
            b.ne.assemble_dual(&b.ws);
        } else {
            b.ne.assemble_hessian(&b.ws);
        }
        let mut hessian_ready = !dual;
        // max diag(JᵀJ) = the largest squared column norm of J.
        let max_diag = if dual {
            b.ne.max_column_norm2(&b.ws)
        } else {
            (0..b.ne.dim()).map(|i| b.ne.a[(i, i)]).fold(0.0f64, f64::max)
        };
        if st.lambda.is_nan() {
            st.lambda = match opts.damping {
                Damping::Nielsen { tau } => tau * max_diag.max(f64::MIN_POSITIVE),
                _ => 0.0,
            };
        }
        // Fixed rules: λ from the rule, times a safeguard factor raised on every rejection.
        let energy = 0.5 * f;
        let (mut boost, mut extra) = (st.boost, 0.0);
        let mut used_lambda = 0.0;
        for _ in 0..opts.max_rejections {
            let lam = match opts.damping {
                Damping::Nielsen { .. } => st.lambda,
                Damping::Chan { scale } => boost * scale * energy + extra,
                Damping::Sugihara { bias } => boost * (energy + bias) + extra,
                Damping::Wampler { lambda } => boost * lambda + extra,
            };
            used_lambda = lam;
            let scaling = opts.marquardt_scaling;
            let floor = SCALE_FLOOR * max_diag;
            let ws = &b.ws;
            b.ne.solve_in_box(&b.q, bounds, |ne| {
                if !(dual && ne.solve_dual(ws, lam, 1e-14)) {
                    if dual && !hessian_ready {
                        ne.assemble_hessian(ws); // λ = 0 at a singular pose: the pivoted primal
                        hessian_ready = true;
                    }
                    ne.solve(|_, aii| if scaling { lam * aii.max(floor) } else { lam }, 1e-14);
                }
            });
            // Geodesic acceleration, for an unpinned step (a pinned one has left the model's
            // free minimiser) whose solve reads its right side from g.
            if opts.geodesic_acceleration && !b.ne.pinned_any() && (!dual || b.ne.dual_reads_g()) {
                let primal = !dual;
                b.geodesic_correction(p, GEODESIC_H, GEODESIC_ALPHA, |ne, ws| {
                    if primal {
                        ne.solve(|_, aii| if scaling { lam * aii.max(floor) } else { lam }, 1e-14);
                        true
                    } else {
                        ne.solve_dual(ws, lam, 1e-14)
                    }
                });
            }
            for i in 0..b.q.len() {
                b.trial[i] = b.q[i] + b.ne.step[i];
            }
            bounds.project(&mut b.trial);
            for i in 0..b.q.len() {
                // Reuse `step` to hold the projected step s = trial − q for the model (a wrapped
                // angle keeps its step: the whole turns change no term).
                if !bounds.wraps(i) {
                    b.ne.step[i] = b.trial[i] - b.q[i];
                }
            }
            let ft = b.evaluate_trial(p);
            let decreased = ft.is_finite() && ft < f;
            match opts.damping {
                Damping::Nielsen { .. } => {
                    let pred = b.ne.predicted_decrease_from(&b.ws, b.ne.step.as_slice());
                    let rho = if pred > 0.0 { (f - ft) / pred } else { -1.0 };
                    if decreased && rho > 0.0 {
                        st.lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                        st.nu = 2.0;
                        return (Some(ft), used_lambda);
                    }
                    st.lambda *= st.nu;
                    st.nu *= 2.0;
                    if st.lambda == 0.0 {
                        st.lambda = max_diag.max(1.0) * 1e-12;
                    }
                }
                _ => {
                    if decreased {
                        st.boost = (boost / BOOST_DECAY).max(1.0);
                        return (Some(ft), used_lambda);
                    }
                    // Safeguard: more damping, and some even where the rule gives λ = 0.
                    boost *= SAFEGUARD_BOOST;
                    extra = if extra == 0.0 { 1e-9 * max_diag.max(1e-12) } else { extra * 10.0 };
                }
            }
            if !st.lambda.is_finite() {
                break;
            }
        }
        (None, used_lambda)
    }
}
