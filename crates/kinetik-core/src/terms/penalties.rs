//! Penalties: soft constraints `C(θ) ≥ 0` as the residual `C⁻/√μ` (eqs. 18–19 and 25).

use std::fmt;

use nalgebra::DMatrixViewMut;

use super::{EvalContext, Term};
use crate::error::{Error, Result, check_finite};
use crate::rig::Rig;

fn check_mu(what: &str, mu: f64) -> Result<()> {
    if mu.is_finite() && mu > 0.0 { Ok(()) } else { Err(Error::InvalidMu { what: what.into(), mu }) }
}

/// Which side of a bound a [`OneSidedPenalty`] keeps a parameter on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// θᵢ ≥ bound.
    AtLeast,
    /// θᵢ ≤ bound.
    AtMost,
}

/// Eqs. 18–19: `(1/μ)·(c⁻)²` with `c = θᵢ − b` (or `b − θᵢ`) and `c⁻ = max(0, −c)`.
/// With `b = 0`, [`Side::AtLeast`] this is the notes' φ ≥ 0 penalty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneSidedPenalty {
    dof: usize,
    bound: f64,
    side: Side,
    inv_sqrt_mu: f64,
    mu: f64,
}

impl OneSidedPenalty {
    /// Penalises `θ[dof]` for being on the wrong side of `bound`, with parameter μ > 0.
    pub fn new(dof: usize, side: Side, bound: f64, mu: f64) -> Self {
        OneSidedPenalty { dof, bound, side, inv_sqrt_mu: 1.0 / mu.sqrt(), mu }
    }
}

impl Term for OneSidedPenalty {
    fn label(&self) -> &str {
        "one-sided penalty"
    }
    fn dim(&self) -> usize {
        1
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_mu("one-sided penalty", self.mu)?;
        check_finite(|| "one-sided penalty bound".into(), self.bound)?;
        if self.dof >= rig.dof() {
            return Err(Error::IdOutOfRange { what: "dof", id: self.dof, len: rig.dof() });
        }
        Ok(())
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let (c, dc) = match self.side {
            Side::AtLeast => (ctx.q[self.dof] - self.bound, 1.0),
            Side::AtMost => (self.bound - ctx.q[self.dof], -1.0),
        };
        // r = c⁻/√μ = −min(c, 0)/√μ; dr/dθ = −dc/√μ where c < 0.
        r[0] = if c < 0.0 { -c * self.inv_sqrt_mu } else { 0.0 };
        if let (Some(j), true) = (jacobian, c < 0.0) {
            j[(0, self.dof)] = -dc * self.inv_sqrt_mu;
        }
    }
}

/// Soft joint limits: `(1/μ) Σ ((lᵢ − θᵢ)⁺ + (θᵢ − uᵢ)⁺)²`, one row per parameter: eq. 25 with
/// C(θ) = (θ − l, u − θ). For rigs whose hard bounds are switched off, or as a margin inside them.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimitPenalty {
    lower: Vec<f64>,
    upper: Vec<f64>,
    inv_sqrt_mu: f64,
    mu: f64,
}

impl JointLimitPenalty {
    /// Penalises leaving the rig's own limits.
    pub fn from_rig(rig: &Rig, mu: f64) -> Self {
        let (lower, upper) = rig.limits().iter().map(|l| (l.lower, l.upper)).unzip();
        Self::new(lower, upper, mu)
    }

    /// Penalises leaving `[lower, upper]` (infinite ends are never violated).
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, mu: f64) -> Self {
        JointLimitPenalty { lower, upper, inv_sqrt_mu: 1.0 / mu.sqrt(), mu }
    }
}

impl Term for JointLimitPenalty {
    fn diagonal(&self) -> bool {
        true // n rows, row i on θᵢ alone (checked by validate)
    }
    fn label(&self) -> &str {
        "joint limit penalty"
    }
    fn dim(&self) -> usize {
        self.lower.len()
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_mu("joint limit penalty", self.mu)?;
        for (what, v) in [("lower", &self.lower), ("upper", &self.upper)] {
            if v.len() != rig.dof() {
                return Err(Error::WrongLength {
                    what: format!("joint limit penalty {what} limits"),
                    expected: rig.dof(),
                    got: v.len(),
                });
            }
        }
        for (i, (l, u)) in self.lower.iter().zip(&self.upper).enumerate() {
            if !crate::error::valid_interval(*l, *u) {
                return Err(Error::InvalidLimits { joint: format!("dof {i}"), lower: *l, upper: *u });
            }
        }
        Ok(())
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let s = self.inv_sqrt_mu;
        let mut jac = jacobian;
        for i in 0..self.lower.len() {
            let (v, d) = crate::Bounds::violation(ctx.q[i], self.lower[i], self.upper[i]);
            r[i] = s * v;
            if let Some(j) = jac.as_deref_mut() {
                j[(i, i)] = s * d;
            }
        }
    }
}

/// A user constraint `C(θ) ≥ 0` (vector valued) with its Jacobian, for eq. 25.
pub trait Constraint: Send + Sync + fmt::Debug {
    /// Number of components of C.
    fn dim(&self) -> usize;
    /// Checks the constraint against the rig.
    fn validate(&self, rig: &Rig) -> Result<()> {
        let _ = rig;
        Ok(())
    }
    /// Writes `C(θ)` into `c` and, if asked, `∂C/∂θ` (`dim × n`, pre-zeroed) into `jacobian`.
    fn evaluate(&self, ctx: &EvalContext<'_>, c: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>);
}

/// Eq. 25: the soft-constraint penalty `(1/μ)‖C(θ)⁻‖²` of a user [`Constraint`].
#[derive(Debug)]
pub struct ConstraintPenalty {
    constraint: Box<dyn Constraint>,
    inv_sqrt_mu: f64,
    mu: f64,
}

impl ConstraintPenalty {
    /// Penalises violations of `constraint` with parameter μ > 0 (smaller μ, stiffer).
    pub fn new(constraint: Box<dyn Constraint>, mu: f64) -> Self {
        ConstraintPenalty { constraint, inv_sqrt_mu: 1.0 / mu.sqrt(), mu }
    }
}

impl Term for ConstraintPenalty {
    fn label(&self) -> &str {
        "constraint penalty"
    }
    fn dim(&self) -> usize {
        self.constraint.dim()
    }
    fn validate(&self, rig: &Rig) -> Result<()> {
        check_mu("constraint penalty", self.mu)?;
        self.constraint.validate(rig)
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        // C and ∂C/∂θ are written in place, then turned into r = C⁻/√μ and its Jacobian:
        // where Cᵢ < 0, rᵢ = −Cᵢ/√μ and ∂rᵢ = −∂Cᵢ/√μ; elsewhere both are 0.
        let s = self.inv_sqrt_mu;
        match jacobian {
            Some(j) => {
                self.constraint.evaluate(ctx, r, Some(&mut *j));
                for (i, ri) in r.iter_mut().enumerate() {
                    let f = if *ri < 0.0 { -s } else { 0.0 };
                    j.row_mut(i).scale_mut(f);
                    *ri = if *ri < 0.0 { -*ri * s } else { 0.0 };
                }
            }
            None => {
                self.constraint.evaluate(ctx, r, None);
                for ri in r.iter_mut() {
                    *ri = if *ri < 0.0 { -*ri * s } else { 0.0 };
                }
            }
        }
    }
}
