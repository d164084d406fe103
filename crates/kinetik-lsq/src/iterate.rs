//! The bounded least-squares iteration: [`LeastSquares`] runs any [`StepRule`] (Gauss-Newton,
//! Levenberg-Marquardt) on kinetik's [driver](kinetik_core::driver).
//!
//! Each iteration completes the Jacobian at the current point if it was accepted without one,
//! forms `g = Jᵀr`, marks the active set and tests the projected gradient; the step rule then
//! finds an accepted trial (or none), and the trial becomes the current point.

use std::sync::Arc;

use kinetik_core::driver::{Counted, Method, Next, StepRecord, drive};
use kinetik_core::{
    Attempt, Problem, Result, Rig, SolveReport, Solver, SolverOptions, StagnationRule, Termination, Workspace,
};

use crate::normal::NormalEquations;

/// Everything a bounded least-squares solver needs between iterations: two evaluation
/// workspaces (current point and trial point, swapped on acceptance, so an accepted trial's
/// frames are never recomputed), the normal equations, and θ buffers.
///
/// Trials are evaluated without their Jacobian ([`evaluate_trial`](Self::evaluate_trial)): a
/// rejected trial never needs it, nor does the last accepted one when the solve stops there
/// (in tracking, one step per frame, that is every other Jacobian). The iteration completes `J`
/// from the kept frames, without FK, only when it takes another step.
#[derive(Debug, Clone)]
pub struct LsqBuffers {
    /// Evaluation at the current point.
    pub ws: Workspace,
    /// Evaluation at the trial point.
    pub trial_ws: Workspace,
    /// Normal equations at the current point.
    pub ne: NormalEquations,
    /// Current θ.
    pub q: Vec<f64>,
    /// Trial θ.
    pub trial: Vec<f64>,
    /// Whether `ws` holds the Jacobian at `q` (else only r and the frames).
    ws_has_jacobian: bool,
    /// Whether `trial_ws` holds J too (trials of problems with required terms, below).
    trial_has_jacobian: bool,
    /// The rig whose frames at `q` are in `ws`, if they are: set when an attempt ends, so the
    /// next solve from that same θ (a tracker's next frame) skips its first FK. Holding the
    /// `Arc` makes pointer equality a sound identity test (the rig is immutable).
    frames_of: Option<Arc<Rig>>,
    /// Whether `frames_of` and `q` still describe `ws`'s frames.
    frames_valid: bool,
    /// Residual rows the buffers were made for.
    rows: usize,
    /// Geodesic acceleration's scratch (see [`geodesic_correction`](Self::geodesic_correction)):
    /// the velocity step v, the point θ + h·v, the directional second derivative r''_v (m) and
    /// `Jᵀ r''_v` (n).
    velocity: Vec<f64>,
    probe: Vec<f64>,
    second: Vec<f64>,
    second_g: kinetik_core::nalgebra::DVector<f64>,
}

impl LsqBuffers {
    /// Buffers sized for `p`.
    pub fn new(p: &Problem) -> Self {
        let n = p.dof();
        let ws = p.workspace();
        let ne = NormalEquations::with_structure(n, p.residual_dim(), ws.structure());
        LsqBuffers {
            ws,
            trial_ws: p.workspace(),
            ne,
            q: Vec::with_capacity(n),
            trial: vec![0.0; n],
            ws_has_jacobian: false,
            trial_has_jacobian: false,
            frames_of: None,
            frames_valid: false,
            rows: p.residual_dim(),
            velocity: vec![0.0; n],
            probe: vec![0.0; n],
            second: vec![0.0; p.residual_dim()],
            second_g: kinetik_core::nalgebra::DVector::zeros(n),
        }
    }

    /// Accepts the trial point: swaps it (and its evaluation) in as the current one.
    pub fn accept(&mut self) {
        std::mem::swap(&mut self.ws, &mut self.trial_ws);
        std::mem::swap(&mut self.q, &mut self.trial);
        self.ws_has_jacobian = self.trial_has_jacobian;
    }

    /// Evaluates the residual at `trial` into `trial_ws` (FK and r), counted, and returns its
    /// cost. With [required](kinetik_core::Term::required) terms the Jacobian comes too: their
    /// distance queries are most of an evaluation, and most trials are accepted, so computing J
    /// with r saves the second pass an accepted step would need (docs/benchmarks.md,
    /// "Collision").
    pub fn evaluate_trial(&mut self, p: &mut Counted<'_>) -> f64 {
        self.trial_has_jacobian = p.problem().has_required_terms();
        p.evaluate(&self.trial, &mut self.trial_ws, self.trial_has_jacobian)
    }

    /// `‖trial − q‖`, where an angle that wraps counts its move less whole turns (the trial
    /// was brought into the bounds by them: `Bounds::project`).
    pub fn step_norm(&self, bounds: &kinetik_core::Bounds) -> f64 {
        // Within half a turn the rounding is to zero turns: the common case skips libm's round.
        let turns = |i: usize, d: f64| {
            if d.abs() > std::f64::consts::PI && bounds.wraps(i) {
                d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round()
            } else {
                d
            }
        };
        self.q.iter().zip(&self.trial).enumerate().map(|(i, (a, b))| turns(i, b - a).powi(2)).sum::<f64>().sqrt()
    }

    /// Geodesic acceleration (Transtrum & Sethna 2012; docs/design.md, "Geodesic
    /// acceleration"). With the velocity step v in `ne.step`, estimates the second directional
    /// derivative of the dense rows, `r''_v ≈ (2/h)((r(θ + h v) − r(θ))/h − J v)`, by one
    /// residual evaluation, solves the same damped system (`solve`, which reads its right side
    /// from `ne.g` and writes `ne.step`) for the acceleration `a = −(JᵀJ + λD)⁻¹ Jᵀ r''_v`, and
    /// leaves `v + a/2` in `ne.step` when `2‖a‖/‖v‖ ≤ alpha`, else v. Returns that ratio (NaN
    /// if the solve failed). Diagonal rows count as linear (r'' = 0): kinetik's are linear or
    /// piecewise linear in θ.
    pub fn geodesic_correction(
        &mut self,
        p: &mut Counted<'_>,
        h: f64,
        alpha: f64,
        solve: impl FnOnce(&mut NormalEquations, &Workspace) -> bool,
    ) -> f64 {
        let n = self.q.len();
        self.velocity.copy_from_slice(&self.ne.step.as_slice()[..n]);
        for i in 0..n {
            self.probe[i] = self.q[i] + h * self.velocity[i];
        }
        p.evaluate(&self.probe, &mut self.trial_ws, false);
        let (j, r, rh) = (self.ws.jacobian(), self.ws.residual(), self.trial_ws.residual());
        let m = j.nrows();
        let js = j.as_slice();
        let ranges = self.ws.structure().dense_ranges();
        let cols: &[usize] = &self.ne.dense_cols;
        let all = cols.is_empty();
        let columns = || (0..if all { n } else { cols.len() }).map(|k| if all { k } else { cols[k] });
        let (v, second) = (&self.velocity, &mut self.second);
        // J v on the dense rows.
        for &(a, b) in ranges {
            second[a..b].fill(0.0);
        }
        for c in columns() {
            let col = &js[c * m..(c + 1) * m];
            for &(a, b) in ranges {
                for row in a..b {
                    second[row] += col[row] * v[c];
                }
            }
        }
        for &(a, b) in ranges {
            for row in a..b {
                second[row] = (2.0 / h) * ((rh[row] - r[row]) / h - second[row]);
            }
        }
        // Jᵀ r'' in place of g, for the same solve as v's.
        let gs = self.second_g.as_mut_slice();
        gs.fill(0.0);
        for c in columns() {
            let col = &js[c * m..(c + 1) * m];
            gs[c] = ranges.iter().map(|&(a, b)| (a..b).map(|row| col[row] * second[row]).sum::<f64>()).sum();
        }
        std::mem::swap(&mut self.ne.g, &mut self.second_g);
        let ok = solve(&mut self.ne, &self.ws);
        std::mem::swap(&mut self.ne.g, &mut self.second_g);
        let step = &mut self.ne.step.as_mut_slice()[..n];
        if !ok {
            step.copy_from_slice(v);
            return f64::NAN;
        }
        let norm = |x: &[f64]| x.iter().map(|x| x * x).sum::<f64>().sqrt();
        let ratio = 2.0 * norm(step) / norm(v);
        for (s, vi) in step.iter_mut().zip(v) {
            *s = if ratio <= alpha { vi + 0.5 * *s } else { *vi };
        }
        ratio
    }

    fn frames_of_rig(&self, problem: &Problem) -> bool {
        self.frames_of.as_ref().is_some_and(|r| Arc::ptr_eq(r, problem.rig_arc()))
    }

    fn fits(&self, problem: &Problem) -> bool {
        self.rows == problem.residual_dim()
            && self.ne.dim() == problem.dof()
            && problem.check(&self.trial, &self.ws).is_ok()
    }
}

/// A rule for the trial step of a bounded least-squares iteration: Gauss-Newton's line search,
/// Levenberg-Marquardt's damping. Implemented by the solvers' options types, so that
/// `LeastSquares<Options>` is the solver.
pub trait StepRule {
    /// State carried from one iteration to the next within an attempt (LM's λ), reset at each
    /// attempt's start.
    type State: Default + Clone + std::fmt::Debug;

    /// The solver's name, for reports.
    fn name(&self) -> &'static str;

    /// The shared options.
    fn solver_options(&self) -> &SolverOptions;

    /// Checks every option.
    fn validate(&self) -> Result<()>;

    /// The measured rule for abandoning a stagnating attempt while restarts remain.
    fn stagnation(&self) -> StagnationRule;

    /// One trial from the current point (cost `f`): `b.ne` holds `g` and the active set there
    /// (call [`NormalEquations::assemble_hessian`] or [`NormalEquations::assemble_dual`] for the
    /// system). The rule leaves its last trial point in `b.trial`, evaluated into `b.trial_ws`
    /// by [`LsqBuffers::evaluate_trial`], and returns that trial's cost if it is accepted, with
    /// the damping used (for the history).
    fn trial(&self, state: &mut Self::State, b: &mut LsqBuffers, f: f64, p: &mut Counted<'_>) -> (Option<f64>, f64);
}

/// A bounded least-squares solver with step rule `R`: `kinetik_gauss_newton::GaussNewton` is
/// `LeastSquares<GaussNewtonOptions>`, `kinetik_lm::LevenbergMarquardt` is
/// `LeastSquares<LmOptions>`. Owns its scratch; reuse it across solves (no allocation after the
/// first solve of a given problem shape).
#[derive(Debug, Clone, Default)]
pub struct LeastSquares<R: StepRule> {
    /// Options (the step rule), read at every solve.
    pub options: R,
    state: R::State,
    buffers: Option<LsqBuffers>,
}

impl<R: StepRule> LeastSquares<R> {
    /// A solver with the given options.
    pub fn new(options: R) -> Self {
        LeastSquares { options, state: R::State::default(), buffers: None }
    }

    fn b(&self) -> &LsqBuffers {
        self.buffers.as_ref().expect("prepare made the buffers")
    }

    fn b_mut(&mut self) -> &mut LsqBuffers {
        self.buffers.as_mut().expect("prepare made the buffers")
    }
}

impl<R: StepRule> Method for LeastSquares<R> {
    fn name(&self) -> &'static str {
        self.options.name()
    }

    fn options(&self) -> &SolverOptions {
        self.options.solver_options()
    }

    fn validate(&self) -> Result<()> {
        self.options.validate()
    }

    fn stagnation(&self) -> StagnationRule {
        self.options.stagnation()
    }

    fn prepare(&mut self, problem: &Problem, repeat: bool) -> Result<()> {
        if !self.buffers.as_ref().is_some_and(|b| repeat || b.fits(problem)) {
            let b = LsqBuffers::new(problem);
            problem.check(&b.trial, &b.ws)?;
            self.buffers = Some(b);
        }
        self.state = R::State::default();
        Ok(())
    }

    fn start_point(&mut self) -> &mut Vec<f64> {
        &mut self.b_mut().trial
    }

    fn start_frames(&mut self, problem: &Problem) {
        let b = self.b_mut();
        // A start where the last attempt ended (tracking: θ_old) still has its frames in `ws`.
        let same_frames = std::mem::take(&mut b.frames_valid) && b.frames_of_rig(problem) && b.q == b.trial;
        std::mem::swap(&mut b.q, &mut b.trial);
        b.trial.resize(b.q.len(), 0.0); // within its capacity: no allocation
        if !same_frames {
            b.ws.kinematics.update_unchecked(problem.rig(), &b.q);
        }
    }

    fn start_cost(&mut self, p: &mut Counted<'_>, with_jacobian: bool) -> f64 {
        let b = self.b_mut();
        b.ws_has_jacobian = with_jacobian;
        p.evaluate_terms(&b.q, &mut b.ws, with_jacobian)
    }

    fn next_iter(&mut self, p: &mut Counted<'_>, f: f64) -> Next {
        let gradient_tolerance = self.options.solver_options().gradient_tolerance;
        let LeastSquares { options, state, buffers } = self;
        let b = buffers.as_mut().expect("prepare made the buffers");
        if !b.ws_has_jacobian {
            p.complete_jacobian(&b.q, &mut b.ws);
            b.ws_has_jacobian = true;
        }
        // g only: the step rule forms JᵀJ itself if it needs it (the dual form does not).
        b.ne.assemble_gradient(&b.ws);
        let pg = b.ne.update_active_set(&b.q, p.problem().bounds());
        if pg <= gradient_tolerance {
            return Next::Stop(Termination::GradientTolerance);
        }
        let (accepted, damping) = options.trial(state, b, f, p);
        let step_norm = b.step_norm(p.problem().bounds());
        match accepted {
            Some(cost) => {
                b.accept();
                Next::Moved(StepRecord { cost, step_norm, gradient_norm: pg, damping })
            }
            None => Next::Stalled(StepRecord { cost: f, step_norm, gradient_norm: pg, damping }),
        }
    }

    fn q(&self) -> &[f64] {
        &self.b().q
    }

    fn workspace(&self) -> &Workspace {
        &self.b().ws
    }

    fn workspace_mut(&mut self) -> &mut Workspace {
        let b = self.b_mut();
        b.ws_has_jacobian = false; // the caller overwrites r (and J) there
        &mut b.ws
    }

    fn end(&mut self, problem: &Problem) {
        let b = self.b_mut();
        if !b.frames_of_rig(problem) {
            b.frames_of = Some(problem.rig_arc().clone());
        }
        b.frames_valid = true;
    }
}

impl<R: StepRule> Solver for LeastSquares<R> {
    fn name(&self) -> &'static str {
        self.options.name()
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        drive(self, problem, q0, report, &Attempt::single())
    }

    fn solve_attempt(
        &mut self,
        problem: &Problem,
        q0: &[f64],
        report: &mut SolveReport,
        attempt: &Attempt,
    ) -> Result<()> {
        drive(self, problem, q0, report, attempt)
    }
}
