//! Cyclic Coordinate Descent on any objective that can only be evaluated (eqs. 26–27 with f a
//! black box): no derivatives, no kinematics.

use std::time::{Duration, Instant};

use kinetik_core::driver::{Iterate, Next, StepRecord, iterate};
use kinetik_core::{Error, Result, Stagnation, StagnationRule, StopRule, Termination};

use crate::line::{Line, bracket_and_brent};
use crate::options::{CcdOptions, SweepOrder};

/// What [`minimize_black_box`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlackBoxReport {
    /// Why it stopped.
    pub termination: Termination,
    /// f at the starting point (after clamping into the bounds).
    pub initial_cost: f64,
    /// f at the returned point.
    pub final_cost: f64,
    /// Sweeps run.
    pub sweeps: usize,
    /// Evaluations of f.
    pub evaluations: usize,
    /// Wall time.
    pub elapsed: Duration,
}

/// Minimises `f(θ)` over the box `lower ≤ θ ≤ upper` by Cyclic Coordinate Descent, starting
/// from (and overwriting) `q`.
///
/// Each substep minimises f along one coordinate with the others fixed (eqs. 26–27): a downhill
/// bracketing search from the current value (first step `options.bracket_step`, growing by the
/// golden ratio, never past a bound), then Brent's method in the bracket. A substep is kept
/// only if it strictly decreases f, so f never increases and `q` never leaves the box.
/// Infinite bounds are allowed. Sweeps stop by `options.solver` (cost tolerance, relative
/// decrease per sweep, step, sweeps, time), as for [`Ccd`](crate::Ccd); `options.order` picks
/// the coordinate order (tip-to-root = last coordinate first). Allocates nothing.
///
/// Errors: mismatched lengths, a non-finite `q`, `lower > upper`, invalid options.
pub fn minimize_black_box(
    mut f: impl FnMut(&[f64]) -> f64,
    q: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    options: &CcdOptions,
) -> Result<BlackBoxReport> {
    let started = Instant::now();
    options.validate()?;
    let n = q.len();
    for (what, len) in [("lower bounds", lower.len()), ("upper bounds", upper.len())] {
        if len != n {
            return Err(Error::WrongLength { what: what.into(), expected: n, got: len });
        }
    }
    for i in 0..n {
        if !q[i].is_finite() {
            return Err(Error::NonFinite { what: format!("θ[{i}]"), value: q[i] });
        }
        if lower[i].is_nan() || upper[i].is_nan() || lower[i] > upper[i] {
            return Err(Error::InvalidLimits { joint: format!("coordinate {i}"), lower: lower[i], upper: upper[i] });
        }
        q[i] = q[i].clamp(lower[i], upper[i]);
    }
    let stop = StopRule::new(&options.solver, started);
    let f0 = f(q);
    let mut sweeps = BlackBoxSweeps { f, q, lower, upper, options, evaluations: 1 };
    let (termination, sweeps_run, final_cost) = if !f0.is_finite() {
        (Termination::NumericalFailure, 0, f0)
    } else if f0 <= options.solver.cost_tolerance {
        (Termination::CostTolerance, 0, f0)
    } else {
        iterate(&mut sweeps, f0, 0, &stop, &mut Stagnation::new(StagnationRule::OFF, 0.0), None)
    };
    Ok(BlackBoxReport {
        termination,
        initial_cost: f0,
        final_cost,
        sweeps: sweeps_run,
        evaluations: sweeps.evaluations,
        elapsed: started.elapsed(),
    })
}

/// The black-box sweeps as the driver's loop runs them: one sweep per iteration.
struct BlackBoxSweeps<'a, F> {
    f: F,
    q: &'a mut [f64],
    lower: &'a [f64],
    upper: &'a [f64],
    options: &'a CcdOptions,
    evaluations: usize,
}

impl<F: FnMut(&[f64]) -> f64> Iterate for BlackBoxSweeps<'_, F> {
    fn next_iter(&mut self, mut fcur: f64) -> Next {
        let BlackBoxSweeps { f, q, lower, upper, options, evaluations } = self;
        let tol = crate::solver::line_tol(options);
        let n = q.len();
        let mut step2 = 0.0;
        for k in 0..n {
            let i = match options.order {
                SweepOrder::TipToRoot => n - 1 - k,
                SweepOrder::RootToTip => k,
            };
            let (lo, hi) = (lower[i], upper[i]);
            if lo >= hi {
                continue;
            }
            let x0 = q[i];
            let (x, fx, evals) = {
                let mut line = Line::new(
                    |x| {
                        q[i] = x;
                        f(q)
                    },
                    options.max_line_evaluations,
                );
                let (x, fx) = bracket_and_brent(&mut line, x0, fcur, lo, hi, options.bracket_step, &tol);
                (x, fx, line.evals)
            };
            *evaluations += evals;
            if fx < fcur {
                q[i] = x;
                step2 += (x - x0) * (x - x0);
                fcur = fx;
            } else {
                q[i] = x0;
            }
        }
        Next::Moved(StepRecord { cost: fcur, step_norm: step2.sqrt(), gradient_norm: f64::NAN, damping: 0.0 })
    }

    fn q(&self) -> &[f64] {
        self.q
    }
}
