//! The clearance term: eq. 25's penalty `(1/μ)‖C(θ)⁻‖²` with `C = d(θ) − margin` over the pairs
//! of a [`CollisionModel`], required for success (docs/collision.md, "The term").

use std::sync::Arc;

use kinetik_core::nalgebra::DMatrixViewMut;
use kinetik_core::{Error, EvalContext, Result, Rig, Slack, Term};

use crate::geometry::Approach;
use crate::model::{CollisionModel, Other};

/// The margin kept by default (m): the solver aims to keep kinetik's geometry this far apart.
pub const DEFAULT_MARGIN: f64 = 0.005;

/// The penalty parameter μ by default: `1/√μ = 100`, so 1 mm inside the margin costs as much as
/// a 10 cm goal error; solutions sit within a few µm of the margin when a goal pulls inwards.
pub const DEFAULT_MU: f64 = 1e-4;

/// How deep an overlap (m) at the goals' solution is beyond rescue: an attempt whose first
/// stage meets the goals with kinetik's geometry more than this far into itself or an obstacle
/// is given up for a restart while restarts remain ([`Term::rescue_limit`]). Measured on the
/// test arm: the whole-problem stage moved none of 1878 such attempts in the shelf out of
/// collision at any depth, and on free targets 3 of 205 deeper than 2 cm (docs/collision.md,
/// "Solving").
pub const RESCUE_DEPTH: f64 = 0.02;

/// Residual rows at most: the most violated pairs (those within the margin, closest first).
pub const MAX_ROWS: usize = 16;

/// Residuals `(1/√μ)·min(0, dₖ − margin)` for the (at most [`MAX_ROWS`]) pairs closest within
/// the margin, with the exact Jacobian `(1/√μ)·n·(J_b − J_a)` from the witness points. Pairs
/// whose bounding boxes are more than the margin apart cost one box test (the broad phase,
/// [`Placed::skips`](crate::Placed::skips)). The term is
/// [required](Term::required): a solve succeeds only where every pair's clearance is ≥ 0
/// (no penetration of kinetik's geometry; the margin is the aim, not the test).
#[derive(Debug, Clone)]
pub struct ClearanceTerm {
    model: Arc<CollisionModel>,
    margin: f64,
    mu: f64,
    scale: f64,
    rows: usize,
}

impl ClearanceTerm {
    /// The term over `model`'s pairs: margin ≥ 0 (m) and μ > 0, both finite.
    pub fn new(model: Arc<CollisionModel>, margin: f64, mu: f64) -> std::result::Result<Self, crate::CollisionError> {
        if !(margin.is_finite() && (0.0..=1e3).contains(&margin)) {
            return Err(crate::CollisionError::Invalid(format!(
                "margin must be a length in [0, 1000] m, got {margin}"
            )));
        }
        if !(mu.is_finite() && mu > 0.0) {
            return Err(crate::CollisionError::Invalid(format!("μ must be finite and > 0, got {mu}")));
        }
        let rows = model.pairs().len().min(MAX_ROWS);
        Ok(ClearanceTerm { model, margin, mu, scale: 1.0 / mu.sqrt(), rows })
    }

    /// The model.
    pub fn model(&self) -> &CollisionModel {
        &self.model
    }

    /// The margin (m).
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// μ.
    pub fn mu(&self) -> f64 {
        self.mu
    }
}

impl Term for ClearanceTerm {
    fn label(&self) -> &str {
        "clearance"
    }

    fn dim(&self) -> usize {
        self.rows
    }

    fn validate(&self, rig: &Rig) -> Result<()> {
        for b in self.model.bodies() {
            rig.check_link(b.anchor)?;
        }
        if !(self.mu.is_finite() && self.mu > 0.0) {
            return Err(Error::InvalidMu { what: "clearance".into(), mu: self.mu });
        }
        Ok(())
    }

    fn required(&self) -> bool {
        true
    }

    /// Clearances read link frames only.
    fn turn_periodic(&self) -> bool {
        true
    }

    fn slack(&self, ctx: &EvalContext<'_>) -> Option<Slack> {
        self.model.clearance(ctx.kinematics).map(|(value, at)| Slack { value, at })
    }

    fn rescue_limit(&self) -> Option<f64> {
        Some(-RESCUE_DEPTH)
    }

    /// Rows come only from pairs closer than the margin.
    fn inactive_above(&self) -> Option<f64> {
        Some(self.margin)
    }

    fn constraints_hold(&self, ctx: &EvalContext<'_>) -> bool {
        !self.model.overlaps(ctx.kinematics)
    }

    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        let k = ctx.kinematics;
        let none = Approach {
            distance: f64::INFINITY,
            point_a: Default::default(),
            point_b: Default::default(),
            normal: Default::default(),
        };
        // The closest pairs within the margin, sorted, on the stack.
        let mut kept = [(0usize, none); MAX_ROWS];
        let mut count = 0;
        let placed = self.model.placed(k);
        placed.candidates(self.margin, |i| {
            let ap = placed.approach(i, self.margin);
            // A NaN distance is kept (and fails the solve's finiteness tests).
            if ap.distance >= self.margin {
                return;
            }
            let d = ap.distance;
            if count == self.rows && d >= kept[count - 1].1.distance {
                return;
            }
            let mut at = count.min(self.rows - 1);
            while at > 0 && (d < kept[at - 1].1.distance || d.is_nan()) {
                kept[at] = kept[at - 1];
                at -= 1;
            }
            kept[at] = (i, ap);
            count = (count + 1).min(self.rows);
        });
        r.fill(0.0);
        for (row, (_, ap)) in kept.iter().enumerate().take(count) {
            r[row] = self.scale * (ap.distance - self.margin);
        }
        let Some(j) = jacobian else { return };
        let rig = ctx.rig;
        for (row, (i, ap)) in kept.iter().enumerate().take(count) {
            let p = self.model.pairs()[*i];
            let s = self.scale;
            // d changes by −n·δ when A's witness moves by δ, by n·δ when B's does.
            let a = self.model.bodies()[p.a].anchor;
            k.for_each_column(rig, a, &ap.point_a.coords, |dof, lin, _| j[(row, dof)] -= s * ap.normal.dot(&lin));
            if let Other::Body(b) = p.b {
                let b = self.model.bodies()[b].anchor;
                k.for_each_column(rig, b, &ap.point_b.coords, |dof, lin, _| j[(row, dof)] += s * ap.normal.dot(&lin));
            }
        }
    }
}
