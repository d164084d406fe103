//! Frame-to-frame IK for animation and interactive use (the notes' eq. 23).
//!
//! A [`Tracker`] owns a problem, a solver and the last solution θ_old. Every frame the caller
//! moves the goal targets; [`Tracker::step`] moves the regularisation reference to θ_old, solves
//! warm-started from the pose the last two frames predict (θ_old plus the last frame's change,
//! [`predicted_start`]), and keeps the result. Warm starts plus `ε‖θ − θ_old‖²` keep the joint
//! path continuous: a smoothly moving target does not make the solution jump to another branch.
//! The solver's scratch and the report are reused, so a frame allocates nothing; GN and LM also
//! keep the link frames the last frame ended with, so a frame's start costs no FK, and a frame
//! that meets its goal tolerance after one step computes one Jacobian (Panda: 0.9 µs a frame,
//! `docs/benchmarks.md`).

use nalgebra::Isometry3;

use crate::error::Result;
use crate::problem::{GoalId, Problem, TermId};
use crate::report::SolveReport;
use crate::solver::Solver;
use crate::terms::Regularization;

/// ε of eq. 23's `ε‖θ − θ_old‖²` in kinetik's tracking defaults (the facade's
/// `SolverKind::tracker`, `kinetik solve --init previous`): small enough that the regularised
/// minimum lies within the goal tolerance.
pub const TRACKING_SMOOTHING: f64 = 1e-6;

/// Weight of the pull `w‖θ − θ_mid‖²` towards the middle of the limits in kinetik's tracking
/// defaults ([`Tracker::with_rest_pose`]): it keeps a redundant rig tracked over many frames
/// from drifting onto a limit, where the warm solve fails and the nearest restart that works is
/// on another branch. Chosen by measurement on long humanoid, NAO and Panda tracks
/// (docs/benchmarks.md, "Tracking never jumps"); the goal-priority stage keeps it from costing
/// a goal its tolerance.
pub const TRACKING_REST_PULL: f64 = 4e-8;

/// The largest change of any parameter between the last two frames for which a frame's start is
/// predicted from them ([`predicted_start`]): 0.1 (rad, or length units), about ten times the
/// largest per-frame change of the smooth test tracks. A larger change is a cut or a jump,
/// which a prediction would only repeat.
pub const PREDICTION_LIMIT: f64 = 0.1;

/// A frame's start from the last two solutions: `2θ_old − θ_older` (the last frame's change
/// again, a constant-velocity prediction) into `start`, or θ_old itself if some parameter
/// changed by more than [`PREDICTION_LIMIT`]. On a smooth track the prediction is within the
/// path's second difference of the frame's solution, so a frame needs about one step instead
/// of two (docs/benchmarks.md, "Predicted starts for tracking"). Eq. 23's reference stays θ_old.
pub fn predicted_start(old: &[f64], older: &[f64], start: &mut [f64]) {
    debug_assert!(old.len() == older.len() && old.len() == start.len());
    let smooth = old.iter().zip(older).all(|(a, b)| (a - b).abs() <= PREDICTION_LIMIT);
    for ((s, a), b) in start.iter_mut().zip(old).zip(older) {
        *s = if smooth { 2.0 * a - b } else { *a };
    }
}

/// Frame-to-frame solving: see the [module docs](crate::tracker).
#[derive(Debug)]
pub struct Tracker<S> {
    problem: Problem,
    solver: S,
    smoothing: Option<TermId>,
    q: Vec<f64>,
    /// The pose before θ_old (the start or the last reset's pose, then the frame before; valid
    /// once a frame is solved since either), and the start [`step`](Self::step) predicts from
    /// the two.
    older: Vec<f64>,
    has_older: bool,
    start: Vec<f64>,
    predict: bool,
    report: SolveReport,
}

impl<S: Solver> Tracker<S> {
    /// Tracks `problem` with `solver` from the pose `q0` (brought into the bounds), adding the
    /// regulariser `ε‖θ − θ_old‖²` with ε = `smoothing` (none if 0). A small ε (1e-4 to 1e-2)
    /// trades a little accuracy for continuity; see `docs/design.md` ("Tracking").
    pub fn new(problem: Problem, solver: S, q0: &[f64], smoothing: f64) -> Result<Self> {
        crate::error::check_weight(|| "tracker smoothing".into(), smoothing)?;
        let n = problem.rig().dof();
        Self::with_smoothing_weights(problem, solver, q0, vec![smoothing; n])
    }

    /// [`new`](Self::new) with one smoothing weight per parameter: eq. 23 as
    /// `Σ εᵢ (θᵢ − θ_old,i)²`, for parameters of different units (a retarget's root position in
    /// the clip's length unit beside its joint angles). No term if every εᵢ is 0; a weight that
    /// is negative or not finite, or a length other than the rig's dof, is an error.
    pub fn with_smoothing_weights(mut problem: Problem, solver: S, q0: &[f64], smoothing: Vec<f64>) -> Result<Self> {
        // Frame to frame, an angle must not jump a turn where its target crosses the limit:
        // a tracked joint stops at its limits, whatever the terms (docs/design.md, "Whole turns").
        problem.set_wrapping(false);
        let mut q = Vec::new();
        crate::solver::initial_point(&problem, q0, &mut q)?;
        if smoothing.len() != q.len() {
            return Err(crate::Error::WrongLength {
                what: "tracker smoothing weights".into(),
                expected: q.len(),
                got: smoothing.len(),
            });
        }
        for (i, &w) in smoothing.iter().enumerate() {
            crate::error::check_weight(|| format!("tracker smoothing weight {i}"), w)?;
        }
        let smoothing = if smoothing.iter().any(|&w| w > 0.0) {
            Some(problem.add_term(Regularization::new(smoothing, q.clone()))?)
        } else {
            None
        };
        let n = q.len();
        Ok(Tracker {
            problem,
            solver,
            smoothing,
            q,
            older: vec![0.0; n],
            has_older: false,
            start: vec![0.0; n],
            predict: true,
            report: SolveReport::default(),
        })
    }

    /// Adds a pull `weight‖θ − rest‖²` towards a rest pose (the notes' pose prior, e.g. the
    /// rig's [`mid_pose`](crate::Rig::mid_pose) with [`TRACKING_REST_PULL`]), so that long
    /// tracks of a redundant rig stay away from the limits.
    pub fn with_rest_pose(mut self, rest: &[f64], weight: f64) -> Result<Self> {
        self.problem.add_term(Regularization::toward(rest.to_vec(), weight))?;
        Ok(self)
    }

    /// Moves a goal's target for the next frame.
    pub fn set_target(&mut self, goal: GoalId, target: Isometry3<f64>) -> Result<()> {
        self.problem.set_goal_target(goal, target)
    }

    /// Whether [`step`](Self::step) starts from the pose the last two frames predict (the
    /// default) or from θ_old itself.
    pub fn with_prediction(mut self, predict: bool) -> Self {
        self.predict = predict;
        self
    }

    /// Solves the current frame, from the start θ_old and the pose before it predict
    /// ([`predicted_start`]; θ_old for the first frame after `new` or a [`reset`](Self::reset),
    /// or with [`with_prediction(false)`](Self::with_prediction)), and makes the result the new
    /// θ_old.
    pub fn step(&mut self) -> Result<&SolveReport> {
        if self.predict && self.has_older {
            predicted_start(&self.q, &self.older, &mut self.start);
        } else {
            self.start.copy_from_slice(&self.q);
        }
        self.frame(None)
    }

    /// [`step`](Self::step) from the start `q0` instead of θ_old (brought into the bounds by the
    /// solver), with θ_old still the smoothing's reference: for a caller that predicts the
    /// frame's pose better than the last one does (a retarget adds the clip's own motion since
    /// the last frame).
    pub fn step_from(&mut self, q0: &[f64]) -> Result<&SolveReport> {
        self.frame(Some(q0))
    }

    /// One frame from `start` (None: `self.start`).
    fn frame(&mut self, start: Option<&[f64]>) -> Result<&SolveReport> {
        if let Some(id) = self.smoothing {
            self.problem.set_regularization_reference(id, &self.q)?;
        }
        self.solver.solve_into(&self.problem, start.unwrap_or(&self.start), &mut self.report)?;
        self.older.copy_from_slice(&self.q);
        self.q.copy_from_slice(&self.report.q);
        self.has_older = true;
        Ok(&self.report)
    }

    /// θ_old: the last frame's solution (or the start).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Jumps to a pose (a cut in the animation), clamped into the bounds.
    pub fn reset(&mut self, q: &[f64]) -> Result<()> {
        // Into the scratch start first: a refused pose leaves θ_old as it was.
        crate::solver::initial_point(&self.problem, q, &mut self.start)?;
        std::mem::swap(&mut self.q, &mut self.start);
        self.has_older = false;
        Ok(())
    }

    /// The problem (to read goals).
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// The problem, to change it between frames: move other terms' references (e.g. a
    /// regulariser towards an animation clip's pose), or add terms (a new shape rebuilds the
    /// solver's scratch on the next step).
    pub fn problem_mut(&mut self) -> &mut Problem {
        &mut self.problem
    }

    /// The last frame's report.
    pub fn report(&self) -> &SolveReport {
        &self.report
    }

    /// The solver (to change its options between frames).
    pub fn solver_mut(&mut self) -> &mut S {
        &mut self.solver
    }
}
