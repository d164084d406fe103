//! The CCD solver on kinetik problems: sweeps, O(goals) substeps, stopping and reporting.

use std::f64::consts::TAU;

use kinetik_core::driver::{Counted, Method, Next, StepRecord, drive};
use kinetik_core::kinematics::joint_value;
use kinetik_core::nalgebra::{Isometry3, Matrix3, Vector3};
use kinetik_core::{
    Actuation, Attempt, Error, EvalContext, Goal, GoalKind, JointKind, Kinematics, Problem, Result, SolveReport,
    Solver, SolverOptions, StagnationRule, Workspace,
};

use crate::line::{Line, LineTol, bracket_and_brent, newton};
use crate::options::{CcdMode, CcdOptions, Evaluation, SweepOrder};

pub(crate) fn line_tol(o: &CcdOptions) -> LineTol {
    LineTol {
        x_abs: o.x_tolerance,
        x_rel: o.x_rel_tolerance,
        fd_step: o.fd_step,
        newton_iterations: o.newton_iterations,
        max_newton_step: o.max_newton_step,
    }
}

/// Which evaluation a substep on a parameter uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SubstepPath {
    /// O(goals): the joint frame and the affected goals' relative frames are precomputed.
    Incremental,
    /// A full FK and problem evaluation per trial value: black-box mode, [`Evaluation::FullFk`],
    /// parameters with mimic followers, or problems with kinematic non-goal terms.
    Full,
}

/// One substep, as passed to the callback of [`Ccd::solve_traced`].
#[derive(Debug, Clone, Copy)]
pub struct SubstepInfo<'a> {
    /// Sweep number, from 1.
    pub sweep: usize,
    /// The parameter changed.
    pub dof: usize,
    /// Its value before the substep.
    pub value_before: f64,
    /// Its value after (equal to `value_before` if the substep was rejected).
    pub value_after: f64,
    /// f before the substep, as the solver tracks it.
    pub cost_before: f64,
    /// f after the substep, as the solver tracks it (O(goals) bookkeeping on the incremental
    /// path, a full evaluation on the full path).
    pub cost_after: f64,
    /// Evaluations of f the substep made.
    pub evaluations: usize,
    /// Whether the new value was accepted (it decreased f).
    pub accepted: bool,
    /// The evaluation path used.
    pub path: SubstepPath,
    /// θ after the substep.
    pub q: &'a [f64],
}

/// Cyclic Coordinate Descent (notes §3.1, eqs. 26–27) behind [`kinetik_core::Solver`].
///
/// Owns its options and scratch; the scratch is sized on the first solve and again only when
/// the problem's shape changes, so warm solves allocate nothing.
///
/// ```
/// use kinetik_ccd::Ccd;
/// use kinetik_core::{rigs, Goal, Problem, Solver};
/// use kinetik_core::nalgebra::Point3;
///
/// let rig = rigs::two_limb(1.0, 0.7)?;
/// let tip = rig.link_id(rigs::TIP)?;
/// let mut problem = Problem::new(rig);
/// problem.add_goal(Goal::position(tip, Point3::new(1.2, 0.5, 0.0)))?;
/// let report = Ccd::default().solve(&problem, &[0.3, 0.4])?;
/// assert!(report.max_position_error() < 1e-6, "{}", report.brief());
/// # Ok::<(), kinetik_core::Error>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct Ccd {
    options: CcdOptions,
    ws: Option<Workspace>,
    s: Scratch,
}

/// Solver scratch, reused across solves.
#[derive(Debug, Clone, Default)]
struct Scratch {
    q: Vec<f64>,
    /// θ at the sweep's start, kept in case the sweep's exact cost comes out above it.
    before: Vec<f64>,
    /// Link frames: FK at the sweep start, updated on the fly (root-to-tip) or for the
    /// joints changed (tip-to-root).
    kin: Kinematics,
    /// Sweeps run in this solve.
    sweep: usize,
    /// Current tool frame (root frame) and cost of each goal.
    goal_frames: Vec<Isometry3<f64>>,
    goal_costs: Vec<f64>,
    /// Per joint, the goals whose link it moves (CSR: `aff[aff_start[j]..aff_start[j + 1]]`).
    aff_start: Vec<usize>,
    aff: Vec<usize>,
    fill: Vec<usize>,
    /// Per affected goal of the current substep: its tool frame relative to the joint's child.
    rel: Vec<Isometry3<f64>>,
    /// Per dof: whether some mimic joint follows it.
    followed: Vec<bool>,
    /// Per dof: the joint that owns it.
    dof_joint: Vec<usize>,
    /// Non-goal blocks that read only θ.
    nonkin: Vec<usize>,
    nonkin_cost: f64,
    /// Whether some non-goal block reads kinematics (forces full evaluations).
    kin_other: bool,
    rbuf: Vec<f64>,
}

#[inline]
fn goal_cost(goal: &Goal, x: &Isometry3<f64>) -> f64 {
    let mut r = [0.0; 6];
    goal.residual_of(x, &mut r);
    r.iter().map(|v| v * v).sum()
}

fn nonkin_cost(problem: &Problem, blocks: &[usize], q: &[f64], ws: &Workspace, rbuf: &mut [f64]) -> f64 {
    let ctx = EvalContext { rig: problem.rig(), q, kinematics: &ws.kinematics };
    let mut s = 0.0;
    for t in blocks.iter().filter_map(|&b| problem.term(b)) {
        let r = &mut rbuf[..t.dim()];
        t.evaluate(&ctx, r, None);
        s += r.iter().map(|v| v * v).sum::<f64>();
    }
    s
}

/// The goals' surrogate along one parameter, relative to its current value (δ = v − v_c):
/// `B cos δ + C sin δ` (revolute) or `α δ² + β δ` (prismatic), plus whether it is exact.
#[derive(Debug, Clone, Copy)]
struct Surrogate {
    revolute: bool,
    b: f64,
    c: f64,
    exact: bool,
}

impl Surrogate {
    fn value(&self, d: f64) -> f64 {
        if self.revolute { self.b * d.cos() + self.c * d.sin() } else { self.b * d * d + self.c * d }
    }

    /// The minimiser of the surrogate over `[lo, hi]`, as a parameter value, or `None` if it is
    /// flat.
    fn minimiser(&self, vc: f64, lo: f64, hi: f64) -> Option<f64> {
        if self.revolute {
            if self.b * self.b + self.c * self.c <= 1e-300 {
                return None;
            }
            let d = (-self.c).atan2(-self.b);
            let best = [d, d - TAU, d + TAU]
                .into_iter()
                .map(|d| vc + d)
                .filter(|v| *v >= lo && *v <= hi)
                .min_by(|a, b| (a - vc).abs().total_cmp(&(b - vc).abs()));
            match best {
                Some(v) => Some(v),
                None => {
                    // No stationary minimum inside: the lower end (a sinusoid on an interval
                    // shorter than its period has its minimum at a minimiser or an end).
                    let (l, u) = (lo.max(vc - TAU), hi.min(vc + TAU));
                    Some(if self.value(l - vc) <= self.value(u - vc) { l } else { u })
                }
            }
        } else if self.b > 0.0 {
            Some((vc - self.c / (2.0 * self.b)).clamp(lo, hi))
        } else {
            None
        }
    }
}

impl Ccd {
    /// A solver with the given options (checked at each solve).
    pub fn new(options: CcdOptions) -> Self {
        Ccd { options, ws: None, s: Scratch::default() }
    }

    /// The options.
    pub fn options(&self) -> &CcdOptions {
        &self.options
    }

    /// The options, to change between solves.
    pub fn options_mut(&mut self) -> &mut CcdOptions {
        &mut self.options
    }

    /// Sizes the scratch for `problem` (allocating only if it grew) and derives the per-joint
    /// lists of affected goals, the mimic flags and the term classes.
    fn setup(&mut self, problem: &Problem) {
        let rig = problem.rig();
        let ws_ok = self.ws.as_ref().is_some_and(|ws| {
            ws.residual().len() == problem.residual_dim()
                && ws.jacobian().ncols() == problem.dof()
                && ws.kinematics.frames().len() == rig.link_count()
                && ws.kinematics.is_complete()
        });
        if !ws_ok {
            // Every frame: a sweep copies them all and updates those below each joint it moves.
            let mut ws = problem.workspace();
            ws.kinematics = Kinematics::new(rig);
            self.ws = Some(ws);
        }
        let s = &mut self.s;
        let (nj, ng) = (rig.joints().len(), problem.goal_count());
        if s.kin.frames().len() != rig.link_count() {
            s.kin = Kinematics::new(rig);
        }
        s.nonkin.clear();
        s.kin_other = false;
        let mut max_dim = 0;
        for (i, t) in problem.terms().enumerate() {
            max_dim = max_dim.max(t.dim());
            if problem.goal_of_block(i).is_some() {
                continue;
            }
            if t.uses_kinematics() {
                s.kin_other = true;
            } else {
                s.nonkin.push(i);
            }
        }
        s.rbuf.resize(max_dim, 0.0);
        s.goal_frames.resize(ng, Isometry3::identity());
        s.goal_costs.resize(ng, 0.0);
        s.rel.resize(ng, Isometry3::identity());
        // Affected goals per joint: walk each goal's parent chain (count, prefix-sum, fill).
        s.aff_start.clear();
        s.aff_start.resize(nj + 1, 0);
        for goal in problem.goals() {
            let mut link = goal.link();
            while let Some(j) = rig.links()[link.index()].parent_joint {
                s.aff_start[j.index() + 1] += 1;
                link = rig.joints()[j.index()].parent;
            }
        }
        for j in 0..nj {
            s.aff_start[j + 1] += s.aff_start[j];
        }
        s.aff.resize(s.aff_start[nj], 0);
        s.fill.clear();
        s.fill.extend_from_slice(&s.aff_start[..nj]);
        for (g, goal) in problem.goals().iter().enumerate() {
            let mut link = goal.link();
            while let Some(j) = rig.links()[link.index()].parent_joint {
                s.aff[s.fill[j.index()]] = g;
                s.fill[j.index()] += 1;
                link = rig.joints()[j.index()].parent;
            }
        }
        s.followed.clear();
        s.followed.resize(rig.dof(), false);
        s.dof_joint.clear();
        s.dof_joint.resize(rig.dof(), 0);
        for (j, joint) in rig.joints().iter().enumerate() {
            match joint.actuation {
                Actuation::Mimic { dof, .. } => s.followed[dof] = true,
                Actuation::Dof(d) => s.dof_joint[d] = j,
                Actuation::None => {}
            }
        }
    }

    /// Recomputes every goal's tool frame and cost, and the θ-only terms' cost, from `frames`.
    fn refresh_goals(&mut self, problem: &Problem) {
        let s = &mut self.s;
        for (g, goal) in problem.goals().iter().enumerate() {
            let x = s.kin.frames()[goal.link().index()] * goal.tool();
            s.goal_frames[g] = x;
            s.goal_costs[g] = goal_cost(goal, &x);
        }
        let ws = self.ws.as_ref().expect("workspace made in setup");
        s.nonkin_cost = nonkin_cost(problem, &s.nonkin, &s.q, ws, &mut s.rbuf);
    }

    fn path(&self, dof: usize) -> SubstepPath {
        let s = &self.s;
        if self.options.mode == CcdMode::BlackBox
            || self.options.evaluation == Evaluation::FullFk
            || s.kin_other
            || s.followed[dof]
        {
            SubstepPath::Full
        } else {
            SubstepPath::Incremental
        }
    }

    /// Computes the affected goals' relative frames for joint `j` (frame before motion `jf`) and
    /// the goals' surrogate along its parameter.
    fn prepare(&mut self, problem: &Problem, j: usize, jf: &Isometry3<f64>, vc: f64) -> Option<Surrogate> {
        let rig = problem.rig();
        let joint = &rig.joints()[j];
        let s = &mut self.s;
        let child = jf * joint.kind.motion(vc);
        let aff = &s.aff[s.aff_start[j]..s.aff_start[j + 1]];
        let (revolute, axis) = match joint.kind {
            JointKind::Revolute { axis } => (true, jf.rotation * axis.into_inner()),
            JointKind::Prismatic { axis } => (false, jf.rotation * axis.into_inner()),
            JointKind::Fixed => return None,
        };
        let o = jf.translation.vector;
        let mut sur = Surrogate { revolute, b: 0.0, c: 0.0, exact: true };
        for (k, &g) in aff.iter().enumerate() {
            let gf = s.goal_frames[g];
            s.rel[k] = child.inv_mul(&gf);
            let goal = &problem.goals()[g];
            let target = goal.target();
            let kind = goal.kind();
            if kind != GoalKind::Orientation {
                let w = goal.sqrt_position_weights().map(|x| x * x);
                let wdot = |x: &Vector3<f64>, y: &Vector3<f64>| w.component_mul(x).dot(y);
                let p = gf.translation.vector;
                let ps = target.translation.vector;
                if revolute {
                    // p(δ) − p* = c + cos δ u + sin δ (a × u), with u ⊥ a.
                    let d = p - o;
                    let par = axis * axis.dot(&d);
                    let u = d - par;
                    let c = o + par - ps;
                    sur.b += 2.0 * wdot(&c, &u);
                    sur.c += 2.0 * wdot(&c, &axis.cross(&u));
                    sur.exact &= w.x == w.y && w.y == w.z;
                } else {
                    // p(δ) − p* = c + δ a: exactly quadratic.
                    let c = p - ps;
                    sur.b += wdot(&axis, &axis);
                    sur.c += 2.0 * wdot(&c, &axis);
                }
            }
            if kind != GoalKind::Position && revolute {
                // Chordal surrogate w̄ (3 − tr(R_a(δ) M)), M = R_c R*ᵀ.
                let wr = goal.sqrt_rotation_weights().map(|x| x * x);
                let wbar = (wr.x + wr.y + wr.z) / 3.0;
                let m: Matrix3<f64> = (gf.rotation * target.rotation.inverse()).to_rotation_matrix().into_inner();
                let ama = axis.dot(&(m * axis));
                let t2 = axis.x * (m[(1, 2)] - m[(2, 1)])
                    + axis.y * (m[(2, 0)] - m[(0, 2)])
                    + axis.z * (m[(0, 1)] - m[(1, 0)]);
                sur.b -= wbar * (m.trace() - ama);
                sur.c -= wbar * t2;
                sur.exact = false;
            }
        }
        sur.exact &= s.nonkin.is_empty();
        Some(sur)
    }

    /// The θ-dependent part of f (affected goals plus θ-only terms) at `q[dof] = v`, by the
    /// O(goals) path. `prepare` must have run for this joint.
    #[inline]
    fn eval_incremental(
        s: &mut Scratch,
        ws: &Workspace,
        problem: &Problem,
        j: usize,
        dof: usize,
        jf: &Isometry3<f64>,
        v: f64,
    ) -> f64 {
        s.q[dof] = v;
        let joint = &problem.rig().joints()[j];
        let child = jf * joint.kind.motion(v);
        let mut f = 0.0;
        for (k, &g) in s.aff[s.aff_start[j]..s.aff_start[j + 1]].iter().enumerate() {
            f += goal_cost(&problem.goals()[g], &(child * s.rel[k]));
        }
        if !s.nonkin.is_empty() {
            f += nonkin_cost(problem, &s.nonkin, &s.q, ws, &mut s.rbuf);
        }
        f
    }

    /// f at `q` with `q[dof] = value`, through the same evaluation a substep on `dof` would use
    /// (the O(goals) path where it applies), after one FK at `q` to set it up. For tests and
    /// diagnostics: compare with [`Problem::evaluate`].
    pub fn substep_cost(&mut self, problem: &Problem, q: &[f64], dof: usize, value: f64) -> Result<(f64, SubstepPath)> {
        if dof >= problem.dof() {
            return Err(Error::IdOutOfRange { what: "dof", id: dof, len: problem.dof() });
        }
        self.setup(problem);
        let ws = self.ws.as_mut().expect("workspace made in setup");
        problem.check(q, ws)?;
        self.s.q.clear();
        self.s.q.extend_from_slice(q);
        self.s.kin.update_unchecked(problem.rig(), q);
        self.refresh_goals(problem);
        let path = self.path(dof);
        let ws = self.ws.as_mut().expect("workspace made in setup");
        if path == SubstepPath::Full {
            self.s.q[dof] = value;
            return Ok((problem.evaluate_unchecked(&self.s.q, ws, false), path));
        }
        let j = self.s.dof_joint[dof];
        let joint = &problem.rig().joints()[j];
        let jf = self.s.kin.frames()[joint.parent.index()] * joint.origin;
        self.prepare(problem, j, &jf, q[dof]);
        let s = &mut self.s;
        let aff = &s.aff[s.aff_start[j]..s.aff_start[j + 1]];
        let constant: f64 = (0..s.goal_costs.len()).filter(|g| !aff.contains(g)).map(|g| s.goal_costs[g]).sum();
        let ws = self.ws.as_ref().expect("workspace made in setup");
        let var = Self::eval_incremental(s, ws, problem, j, dof, &jf, value);
        Ok((constant + var, path))
    }

    /// [`Solver::solve_into`] with a callback after every substep (for tests and plots; the
    /// plain solve passes a no-op, which compiles away).
    pub fn solve_traced(
        &mut self,
        problem: &Problem,
        q0: &[f64],
        report: &mut SolveReport,
        trace: impl FnMut(&SubstepInfo<'_>),
    ) -> Result<()> {
        drive(&mut Traced { ccd: self, trace }, problem, q0, report, &Attempt::single())
    }

    /// One sweep from θ = `self.s.q` with `ws.kinematics` holding FK at θ and f = `f0`.
    /// Returns (‖Δθ‖², evaluations).
    fn sweep(
        &mut self,
        problem: &Problem,
        sweep: usize,
        f0: f64,
        trace: &mut impl FnMut(&SubstepInfo<'_>),
    ) -> (f64, usize) {
        let rig = problem.rig();
        let ws = self.ws.as_ref().expect("workspace made in setup");
        self.s.kin.frames_mut().copy_from_slice(ws.kinematics.frames());
        self.refresh_goals(problem);
        let nj = rig.joints().len();
        let (mut step2, mut evals, mut f) = (0.0, 0usize, f0);
        let order = self.options.order;
        for k in 0..nj {
            let j = match order {
                SweepOrder::TipToRoot => nj - 1 - k,
                SweepOrder::RootToTip => k,
            };
            let joint = &rig.joints()[j];
            if let Actuation::Dof(d) = joint.actuation {
                let (lo, hi) = (problem.bounds().lower()[d], problem.bounds().upper()[d]);
                if lo < hi {
                    let (ds2, e, f_new) = self.substep(problem, sweep, j, d, f, trace);
                    step2 += ds2;
                    evals += e;
                    f = f_new;
                }
            }
            if order == SweepOrder::RootToTip {
                // Rebuild this joint's child frame from its (already current) parent: O(1).
                let jf = self.s.kin.frames()[joint.parent.index()] * joint.origin;
                self.s.kin.frames_mut()[j + 1] = jf * joint.kind.motion(joint_value(joint.actuation, &self.s.q));
            }
        }
        (step2, evals)
    }

    /// One substep on parameter `d` (owned by joint `j`). Returns (Δθ², evaluations, f after).
    fn substep(
        &mut self,
        problem: &Problem,
        sweep: usize,
        j: usize,
        d: usize,
        f_before: f64,
        trace: &mut impl FnMut(&SubstepInfo<'_>),
    ) -> (f64, usize, f64) {
        let rig = problem.rig();
        let joint = &rig.joints()[j];
        let path = self.path(d);
        let o = &self.options;
        let (fast, evaluation, window) = (o.mode == CcdMode::Fast, o.evaluation, o.revolute_window);
        let (max_evals, newton_on, bstep) = (o.max_line_evaluations, o.newton_iterations > 0, o.bracket_step);
        let tol = line_tol(o);
        if fast && evaluation == Evaluation::FullFk {
            // The naive baseline: a full FK before every substep, as well as for every trial.
            self.s.kin.update_unchecked(rig, &self.s.q);
            self.refresh_goals(problem);
        }
        let n_aff = self.s.aff_start[j + 1] - self.s.aff_start[j];
        if path == SubstepPath::Incremental && n_aff == 0 && self.s.nonkin.is_empty() {
            return (0.0, 0, f_before); // f does not depend on this parameter
        }
        let vc = self.s.q[d];
        let (lo, hi) = (problem.bounds().lower()[d], problem.bounds().upper()[d]);
        let (wlo, whi) = match joint.kind {
            JointKind::Revolute { .. } => (lo.max(vc - window), hi.min(vc + window)),
            _ => (lo, hi),
        };
        let jf = self.s.kin.frames()[joint.parent.index()] * joint.origin;
        let sur = if fast && !self.s.followed[d] { self.prepare(problem, j, &jf, vc) } else { None };
        // The closed form is the exact minimiser: skip the refinement.
        let exact = sur.is_some_and(|x| x.exact) && !self.s.kin_other;
        let ws = self.ws.as_mut().expect("workspace made in setup");
        let s = &mut self.s;
        let (fc, bx, bf, evals) = {
            let phi = |v: f64| match path {
                SubstepPath::Incremental => Self::eval_incremental(s, ws, problem, j, d, &jf, v),
                SubstepPath::Full => {
                    s.q[d] = v;
                    problem.evaluate_unchecked(&s.q, ws, false)
                }
            };
            let mut line = Line::new(phi, max_evals);
            let fc = line.eval(vc).unwrap_or(f64::INFINITY);
            let (mut bx, mut bf) = (vc, fc);
            if fast {
                if let Some(vs) = sur.and_then(|x| x.minimiser(vc, lo, hi))
                    && vs != vc
                    && let Some(fs) = line.eval(vs)
                    && fs < bf
                {
                    (bx, bf) = (vs, fs);
                }
                if !exact && newton_on {
                    let out = newton(&mut line, bx, bf, lo, hi, &tol);
                    (bx, bf) = (out.x, out.f);
                    if out.concave {
                        (bx, bf) = bracket_and_brent(&mut line, bx, bf, wlo.min(bx), whi.max(bx), bstep, &tol);
                    }
                } else if !exact {
                    (bx, bf) = bracket_and_brent(&mut line, bx, bf, wlo.min(bx), whi.max(bx), bstep, &tol);
                }
            } else {
                (bx, bf) = bracket_and_brent(&mut line, vc, fc, wlo, whi, bstep, &tol);
            }
            (fc, bx, bf, line.evals)
        };
        let accepted = bf < fc;
        let v_new = if accepted { bx } else { vc };
        s.q[d] = v_new;
        let f_after = match (path, accepted) {
            (_, false) => f_before,
            (SubstepPath::Incremental, true) => {
                let child = jf * joint.kind.motion(v_new);
                for (k, &g) in s.aff[s.aff_start[j]..s.aff_start[j + 1]].iter().enumerate() {
                    let x = child * s.rel[k];
                    s.goal_frames[g] = x;
                    s.goal_costs[g] = goal_cost(&problem.goals()[g], &x);
                }
                if !s.nonkin.is_empty() {
                    s.nonkin_cost = nonkin_cost(problem, &s.nonkin, &s.q, ws, &mut s.rbuf);
                }
                s.kin.frames_mut()[j + 1] = child;
                s.goal_costs.iter().sum::<f64>() + s.nonkin_cost
            }
            (SubstepPath::Full, true) => bf,
        };
        if accepted && path == SubstepPath::Full && evaluation == Evaluation::Incremental {
            // A mimic or kinematic term may have moved any frame: refresh them all (O(n), as
            // was every trial of this substep).
            self.s.kin.update_unchecked(rig, &self.s.q);
            self.refresh_goals(problem);
        }
        trace(&SubstepInfo {
            sweep,
            dof: d,
            value_before: vc,
            value_after: v_new,
            cost_before: f_before,
            cost_after: f_after,
            evaluations: evals,
            accepted,
            path,
            q: &self.s.q,
        });
        ((v_new - vc) * (v_new - vc), evals, f_after)
    }
}

/// CCD with a substep callback, as the driver runs it: a sweep is one iteration, followed by
/// one full evaluation (the exact f for the stopping tests, and the FK the next sweep starts
/// from; it also discards the O(goals) bookkeeping's rounding).
struct Traced<'a, F> {
    ccd: &'a mut Ccd,
    trace: F,
}

impl<F: FnMut(&SubstepInfo<'_>)> Method for Traced<'_, F> {
    fn name(&self) -> &'static str {
        "ccd"
    }

    fn options(&self) -> &SolverOptions {
        &self.ccd.options.solver
    }

    fn validate(&self) -> Result<()> {
        self.ccd.options.validate()
    }

    fn stagnation(&self) -> StagnationRule {
        StagnationRule::OFF // sweeps are cheap and CCD's progress uneven: never abandoned early
    }

    fn prepare(&mut self, problem: &Problem, repeat: bool) -> Result<()> {
        let ccd = &mut *self.ccd;
        ccd.s.sweep = 0;
        if repeat && ccd.ws.is_some() {
            return Ok(()); // set up for this problem by the attempt before
        }
        ccd.setup(problem);
        ccd.s.q.clear();
        ccd.s.q.resize(problem.dof(), 0.0);
        ccd.s.before.clear();
        ccd.s.before.resize(problem.dof(), 0.0);
        problem.check(&ccd.s.q, ccd.ws.as_ref().expect("workspace made in setup"))
    }

    fn start_point(&mut self) -> &mut Vec<f64> {
        &mut self.ccd.s.q
    }

    fn start_frames(&mut self, problem: &Problem) {
        let ccd = &mut *self.ccd;
        let ws = ccd.ws.as_mut().expect("workspace made in setup");
        ws.kinematics.update_unchecked(problem.rig(), &ccd.s.q);
    }

    fn start_cost(&mut self, p: &mut Counted<'_>, _with_jacobian: bool) -> f64 {
        let ccd = &mut *self.ccd;
        let ws = ccd.ws.as_mut().expect("workspace made in setup");
        p.evaluate_terms(&ccd.s.q, ws, false) // CCD never needs J
    }

    fn next_iter(&mut self, p: &mut Counted<'_>, f: f64) -> Next {
        let ccd = &mut *self.ccd;
        ccd.s.sweep += 1;
        ccd.s.before.copy_from_slice(&ccd.s.q);
        let (step2, evals) = ccd.sweep(p.problem(), ccd.s.sweep, f, &mut self.trace);
        p.count_residuals(evals);
        let ws = ccd.ws.as_mut().expect("workspace made in setup");
        let cost = p.evaluate(&ccd.s.q, ws, false);
        if cost > f {
            // The substeps accept on their own running costs; where their decreases are below
            // rounding, the sweep's exact cost can come out an ulp above f (seen with a frozen
            // chain and a soft limit). Then the sweep made no progress: keep its start.
            ccd.s.q.copy_from_slice(&ccd.s.before);
            let cost = p.evaluate(&ccd.s.q, ws, false);
            return Next::Stalled(StepRecord { cost, step_norm: 0.0, gradient_norm: f64::NAN, damping: 0.0 });
        }
        Next::Moved(StepRecord { cost, step_norm: step2.sqrt(), gradient_norm: f64::NAN, damping: 0.0 })
    }

    fn q(&self) -> &[f64] {
        &self.ccd.s.q
    }

    fn workspace(&self) -> &Workspace {
        self.ccd.ws.as_ref().expect("workspace made in setup")
    }

    fn workspace_mut(&mut self) -> &mut Workspace {
        self.ccd.ws.as_mut().expect("workspace made in setup")
    }

    fn honours_goals_only(&self) -> bool {
        false // the O(goals) substeps cost the θ-only terms themselves
    }
}

impl Solver for Ccd {
    fn name(&self) -> &'static str {
        "ccd"
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        self.solve_traced(problem, q0, report, |_| {})
    }

    fn solve_attempt(
        &mut self,
        problem: &Problem,
        q0: &[f64],
        report: &mut SolveReport,
        attempt: &Attempt,
    ) -> Result<()> {
        drive(&mut Traced { ccd: self, trace: |_: &SubstepInfo<'_>| {} }, problem, q0, report, attempt)
    }
}
