//! Levenberg-Marquardt with bounds for kinetik IK problems.
//!
//! Each iteration solves the damped normal equations `(JᵀJ + λD) s = −Jᵀr` over the parameters
//! not held at a bound (the active set, see [`kinetik_core::normal`]), keeps the step in the box
//! by pinning the parameters that would cross a bound, and accepts it only if f decreases. `D`
//! is the identity, or `diag(JᵀJ)` with Marquardt scaling. The damping λ follows one of the rules in [`Damping`]: the adaptive gain-ratio rule
//! of Nielsen (1999), or the rules used in IK practice — Chan & Lawrence (λ = c·E, the default,
//! because it measured best, see `docs/benchmarks.md`), Sugihara (λ = E + w̄) and Wampler (fixed
//! λ) — each safeguarded so that a step that would increase f is retried with more damping.
//!
//! The backend behind the `minpack` feature ([`minpack`]) puts the `levenberg-marquardt` crate on
//! the same problem for comparison.

use std::time::Instant;

use kinetik_core::normal::{LsqAttempt, LsqBuffers, LsqScratch, run_bounded_lsq};
use kinetik_core::{Error, Problem, RestartOptions, Result, SolveReport, Solver, SolverOptions};

#[cfg(feature = "minpack")]
pub mod minpack;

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
    /// [`Damping::Chan`] with c = 0.1: the fastest rule at equal success in the measurements of
    /// `docs/benchmarks.md` (Panda and UR5 pose targets from the zero pose, with restarts).
    fn default() -> Self {
        Damping::Chan { scale: 0.1 }
    }
}

/// Options of [`LevenbergMarquardt`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmOptions {
    /// Shared iteration limits and tolerances.
    pub solver: SolverOptions,
    /// The damping rule. Default [`Damping::Chan`] with c = 0.1 (measured best).
    pub damping: Damping,
    /// Scale the damping by `diag(JᵀJ)` (Marquardt 1963) instead of the identity. Default off.
    pub marquardt_scaling: bool,
    /// Rejected trials per iteration before the solve is declared stalled. Default 30.
    pub max_rejections: usize,
    /// Random restarts (off by default).
    pub restarts: RestartOptions,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            solver: SolverOptions::default(),
            damping: Damping::default(),
            marquardt_scaling: false,
            max_rejections: 30,
            restarts: RestartOptions::default(),
        }
    }
}

impl LmOptions {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        self.solver.validate()?;
        self.restarts.validate()?;
        let (name, v) = match self.damping {
            Damping::Nielsen { tau } => ("damping.tau", tau),
            Damping::Chan { scale } => ("damping.scale", scale),
            Damping::Sugihara { bias } => ("damping.bias", bias),
            Damping::Wampler { lambda } => ("damping.lambda", lambda),
        };
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::InvalidOption { name, reason: format!("must be finite and ≥ 0, got {v}") });
        }
        if self.max_rejections == 0 {
            return Err(Error::InvalidOption { name: "max_rejections", reason: "must be ≥ 1".into() });
        }
        Ok(())
    }
}

/// The native Levenberg-Marquardt solver. Owns its scratch; reuse it across solves (no
/// allocation after the first solve of a given problem shape).
#[derive(Debug, Clone, Default)]
pub struct LevenbergMarquardt {
    /// Options, read at every solve.
    pub options: LmOptions,
    scratch: Option<LsqScratch>,
}

impl LevenbergMarquardt {
    /// A solver with the given options.
    pub fn new(options: LmOptions) -> Self {
        LevenbergMarquardt { options, scratch: None }
    }
}

impl Solver for LevenbergMarquardt {
    fn name(&self) -> &'static str {
        "lm"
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

/// Factor on the fixed rules' λ after each rejected trial. Measured (docs/benchmarks.md,
/// 2026-12-13, Panda pose targets from the zero pose, 50 restarts, 1000 targets, stagnation rule
/// 2 / 0.7): mean evaluations per solve 26.4 with 5, against 27.7 with 10 and 27.8 with 3
/// (medians 16, 17, 16), at equal success; 30 was worse (29.7, with ratio 0.8).
const SAFEGUARD_BOOST: f64 = 5.0;

/// The next iteration starts from the accepted safeguard factor divided by this (never below
/// 1), instead of from 1: where the rule's λ is too small (near a constrained or singular
/// solution), every iteration would otherwise repeat the same rejections. Measured on 5000
/// Panda targets (seeds 7 and 99), after the bounded steps: 2 took the mean from 22.4 to 21.0
/// and 20.8 evaluations per solve (median 15 → 14 on seed 7); 5 and 25 gained less; ∞ (no
/// memory) is the earlier rule.
const BOOST_DECAY: f64 = 2.0;

/// Floor of a Marquardt scale entry relative to the largest diagonal, so a parameter that does
/// not move any residual (a zero column of J) is still damped.
const SCALE_FLOOR: f64 = 1e-9;

fn solve_once(
    opts: &LmOptions,
    problem: &Problem,
    q0: &[f64],
    b: &mut LsqBuffers,
    report: &mut SolveReport,
    started: Instant,
    may_abandon: bool,
) -> Result<()> {
    let attempt = LsqAttempt {
        name: "lm",
        options: &opts.solver,
        restarts: &opts.restarts,
        // The slow fixed-λ rules keep Gauss-Newton's more patient rule: with LM's they lost
        // successes (Panda, damping example: Sugihara 99.95 → 99.40 %, Wampler 99.90 → 99.60 %).
        stagnation: match opts.damping {
            Damping::Sugihara { .. } | Damping::Wampler { .. } => kinetik_core::StagnationRule::GAUSS_NEWTON,
            Damping::Chan { .. } | Damping::Nielsen { .. } => kinetik_core::StagnationRule::LM,
        },
        started,
        may_abandon,
    };
    let bounds = problem.bounds();
    // Nielsen state: λ (set from JᵀJ at the first iteration) and ν.
    let (mut lambda, mut nu) = (f64::NAN, 2.0);
    // Fixed rules: the safeguard factor an iteration starts from (see `BOOST_DECAY`).
    let mut carried_boost = 1.0f64;
    // With D = I and fewer residuals than parameters, the damped step is solved in the dual
    // (m×m) form; JᵀJ is then never formed.
    let dual = !opts.marquardt_scaling && b.ne.dual_pays();
    run_bounded_lsq(attempt, problem, q0, b, report, |b, f, report| {
        if dual {
            b.ne.assemble_dual(&b.ws);
        } else {
            b.ne.assemble_hessian(&b.ws);
        }
        let mut hessian_ready = !dual;
        // max diag(JᵀJ) = the largest squared column norm of J.
        let max_diag =
            if dual { max_column_norm2(&b.ws) } else { (0..b.ne.dim()).map(|i| b.ne.a[(i, i)]).fold(0.0f64, f64::max) };
        if lambda.is_nan() {
            lambda = match opts.damping {
                Damping::Nielsen { tau } => tau * max_diag.max(f64::MIN_POSITIVE),
                _ => 0.0,
            };
        }
        // Fixed rules: λ from the rule, times a safeguard factor raised on every rejection.
        let energy = 0.5 * f;
        let (mut boost, mut extra) = (carried_boost, 0.0);
        let mut used_lambda = 0.0;
        for _ in 0..opts.max_rejections {
            let lam = match opts.damping {
                Damping::Nielsen { .. } => lambda,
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
            for i in 0..b.q.len() {
                b.trial[i] = b.q[i] + b.ne.step[i];
            }
            bounds.project(&mut b.trial);
            for i in 0..b.q.len() {
                // Reuse `step` to hold the projected step s = trial − q for the model.
                b.ne.step[i] = b.trial[i] - b.q[i];
            }
            let ft = b.evaluate_trial(problem);
            report.residual_evaluations += 1;
            let decreased = ft.is_finite() && ft < f;
            match opts.damping {
                Damping::Nielsen { .. } => {
                    let pred = b.ne.predicted_decrease_from(&b.ws, b.ne.step.as_slice());
                    let rho = if pred > 0.0 { (f - ft) / pred } else { -1.0 };
                    if decreased && rho > 0.0 {
                        lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                        nu = 2.0;
                        return (Some(ft), used_lambda);
                    }
                    lambda *= nu;
                    nu *= 2.0;
                    if lambda == 0.0 {
                        lambda = max_diag.max(1.0) * 1e-12;
                    }
                }
                _ => {
                    if decreased {
                        carried_boost = (boost / BOOST_DECAY).max(1.0);
                        return (Some(ft), used_lambda);
                    }
                    // Safeguard: more damping, and some even where the rule gives λ = 0.
                    boost *= SAFEGUARD_BOOST;
                    extra = if extra == 0.0 { 1e-9 * max_diag.max(1e-12) } else { extra * 10.0 };
                }
            }
            if !lambda.is_finite() {
                break;
            }
        }
        (None, used_lambda)
    })
}

/// The largest squared column norm of J, i.e. max diag(JᵀJ), without forming JᵀJ.
fn max_column_norm2(ws: &kinetik_core::Workspace) -> f64 {
    let j = ws.jacobian();
    let m = j.nrows();
    j.as_slice().chunks(m.max(1)).map(|c| c.iter().map(|x| x * x).sum::<f64>()).fold(0.0, f64::max)
}
