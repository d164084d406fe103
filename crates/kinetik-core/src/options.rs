//! The options every solver understands, and the check every option of a number goes through.

use std::time::Duration;

use crate::error::{Error, Result};

/// Checks that option `name` is finite and ≥ 0 (tolerances, weights, damping constants): the one
/// form of that check for every solver's options.
pub fn nonneg(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidOption { name, reason: format!("must be finite and ≥ 0, got {v}") })
    }
}

/// Checks that option `name` is finite and > 0 (penalty weights, step bounds).
pub fn positive(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidOption { name, reason: format!("must be finite and > 0, got {v}") })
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
    /// Record one [`IterationRecord`](crate::IterationRecord) per iteration in the report. Default off (no allocation).
    pub record_history: bool,
    /// Stop as soon as every goal is within these errors, whatever the rest of the cost
    /// (regularisation, priors) still says. Default none: converge fully. Frame-to-frame
    /// tracking uses it so that a frame costs one or two steps.
    pub goal_tolerance: Option<GoalTolerance>,
    /// Compute the report's `initial_cost` where it takes an evaluation of its own: with
    /// [required](crate::Term::required) terms, whose first stage runs without them, f(θ₀)
    /// means a clearance search at θ₀ that nothing else needs. Default on; off, that
    /// `initial_cost` is NaN. The CLI and the Python bindings, which show no initial cost,
    /// turn it off.
    pub record_initial_cost: bool,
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
            record_initial_cost: true,
        }
    }
}

impl SolverOptions {
    /// Checks every field is in range.
    pub fn validate(&self) -> Result<()> {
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
