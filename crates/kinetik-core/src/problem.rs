//! The IK problem: a stateless stack of residual blocks over one rig, plus hard bounds.
//!
//! `f(θ) = ‖r(θ)‖²` (eq. 21) with `r` the blocks' residuals stacked in the order they were
//! added; the hard box `l ≤ θ ≤ u` (eq. 24) is a property of the problem that every solver
//! honours. Evaluation takes θ by argument and writes into a caller-owned [`Workspace`], so one
//! problem can be shared by many threads and solvers, and evaluation allocates nothing.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Isometry3};

use crate::error::{Error, Result};
use crate::kinematics::{Kinematics, check_q};
use crate::rig::{JointKind, Rig};
use crate::terms::{EvalContext, Goal, GoalError, Regularization, Slack, Term};

/// Id of a goal in a [`Problem`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GoalId(usize);

impl GoalId {
    /// The id of the `index`-th goal added (checked wherever it is used).
    pub fn from_index(index: usize) -> GoalId {
        GoalId(index)
    }

    /// Position of this goal among the problem's goals (the order of [`SolveReport::goal_errors`](crate::SolveReport)).
    pub fn index(self) -> usize {
        self.0
    }
}

/// Id of a block (a term added by [`Problem::add_term`]) in a [`Problem`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TermId(usize);

impl TermId {
    /// Position of this block among the problem's blocks, in residual order.
    pub fn index(self) -> usize {
        self.0
    }
}

/// One residual block: a goal (kept apart, so solvers and reports read goals without a
/// downcast) or any other term.
#[derive(Debug)]
enum Block {
    Goal(usize),
    Term(Box<dyn Term>),
}

/// Hard box constraints `lower ≤ θ ≤ upper` (eq. 24). Infinite ends are unbounded.
///
/// A revolute joint's own angle whose range spans a whole turn (2π) or more *wraps* in a
/// problem whose every term is the same at θ and θ ± 2π (goals and clearances, which read
/// forward kinematics only): every pose of that joint has an angle in the range, so the box
/// does not stop a step there; [`project`](Self::project) brings the angle back into the
/// range by whole turns instead of clamping it, which changes no term. A solve then never
/// stalls against such a limit (a UR5's elbow at ±π), and its answer is still within the
/// limits (docs/design.md, "Whole turns").
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Per parameter: a revolute joint's own angle that no other joint follows (forward
    /// kinematics is the same at θ and θ ± 2π).
    turns: Vec<bool>,
    /// Whether the parameters that can wrap do (the problem's terms allow it).
    wrapping: bool,
    /// Per parameter: whether it wraps (`turns`, `wrapping`, and a range of a turn or more).
    wraps: Vec<bool>,
    /// Whether any parameter wraps (else [`project`](Self::project) only clamps).
    any_wraps: bool,
}

/// A range at least this wide counts as a whole turn: 2π less 1e-5 rad, so that limits written
/// ±3.14159 (2π less 5.3e-6) wrap too; an angle that lands in the gap is then clamped by at
/// most that much, and the solvers evaluate the point they hold.
const TURN_WITHIN_LIMITS: f64 = std::f64::consts::TAU - 1e-5;

/// `x` brought into `[lower, upper]` by whole turns, for a range of (nearly) 2π or more (then
/// clamped, for rounding and for a range a little short of a turn); a non-finite `x` is clamped.
#[inline]
fn wrap_into(x: f64, lower: f64, upper: f64) -> f64 {
    use std::f64::consts::TAU;
    let y = if !x.is_finite() {
        x
    } else if x < lower {
        x + TAU * ((lower - x) / TAU).ceil()
    } else if x > upper {
        x - TAU * ((x - upper) / TAU).ceil()
    } else {
        return x;
    };
    y.clamp(lower, upper)
}

impl Bounds {
    /// The rig's joint limits; angles wrap where they can (see [`Bounds`]) until
    /// [`set_wrapping`](Self::set_wrapping) says otherwise.
    pub fn from_rig(rig: &Rig) -> Self {
        let (lower, upper) = rig.limits().iter().map(|l| (l.lower, l.upper)).unzip();
        let mut turns = vec![false; rig.dof()];
        for j in rig.joints() {
            if let (crate::Actuation::Dof(d), JointKind::Revolute { .. }) = (j.actuation, j.kind) {
                turns[d] = true;
            }
        }
        // A joint that follows another's angle times a ratio is not periodic in it.
        for j in rig.joints() {
            if let crate::Actuation::Mimic { dof, .. } = j.actuation {
                turns[dof] = false;
            }
        }
        let mut b = Bounds { lower, upper, wraps: vec![false; turns.len()], turns, wrapping: true, any_wraps: false };
        b.refresh();
        b
    }

    /// Recomputes which parameters wrap (after the limits or `wrapping` changed).
    fn refresh(&mut self) {
        for (i, w) in self.wraps.iter_mut().enumerate() {
            let (l, u) = (self.lower[i], self.upper[i]);
            *w = self.wrapping && self.turns[i] && l.is_finite() && u.is_finite() && u - l >= TURN_WITHIN_LIMITS;
        }
        self.any_wraps = self.wraps.iter().any(|&w| w);
    }

    /// Whether angles that can wrap do (see [`Bounds`]). [`Problem`] turns it off when a term
    /// that is not the same at θ and θ ± 2π is added (a regulariser or a prior: they measure
    /// the angle itself), or when asked to ([`Problem::set_wrapping`]).
    pub fn set_wrapping(&mut self, on: bool) {
        self.wrapping = on;
        self.refresh();
    }

    /// Whether parameter `i` wraps (see [`Bounds`]).
    #[inline]
    pub fn wraps(&self, i: usize) -> bool {
        self.wraps.get(i).copied().unwrap_or(false)
    }

    /// Lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The interval a step of parameter `i` must stay in: its bounds, or the whole line where
    /// it [wraps](Self::wraps).
    #[inline]
    pub fn step_range(&self, i: usize) -> (f64, f64) {
        if self.any_wraps && self.wraps[i] {
            (f64::NEG_INFINITY, f64::INFINITY)
        } else {
            (self.lower[i], self.upper[i])
        }
    }

    /// Brings `q` into the box, in place: clamped, or by whole turns where a parameter
    /// [wraps](Self::wraps).
    #[inline]
    pub fn project(&self, q: &mut [f64]) {
        if !self.any_wraps {
            for ((x, l), u) in q.iter_mut().zip(&self.lower).zip(&self.upper) {
                *x = x.clamp(*l, *u);
            }
            return;
        }
        for (((x, l), u), &w) in q.iter_mut().zip(&self.lower).zip(&self.upper).zip(&self.wraps) {
            *x = if w { wrap_into(*x, *l, *u) } else { x.clamp(*l, *u) };
        }
    }

    /// How far `x` is outside `[lower, upper]`, and the derivative of that distance:
    /// `(lower − x, −1)` below, `(x − upper, 1)` above, `(0, 0)` inside. The residual of a soft
    /// limit (eq. 25 with C = (θ − l, u − θ)), shared by [`JointLimitPenalty`](crate::JointLimitPenalty) and the backends
    /// that have no bounds of their own.
    #[inline]
    pub fn violation(x: f64, lower: f64, upper: f64) -> (f64, f64) {
        if x < lower {
            (lower - x, -1.0)
        } else if x > upper {
            (x - upper, 1.0)
        } else {
            (0.0, 0.0)
        }
    }

    /// The largest distance of an entry of `q` outside its bounds (0 inside).
    pub fn max_violation(&self, q: &[f64]) -> f64 {
        q.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .map(|(&x, (&l, &u))| Self::violation(x, l, u).0)
            .fold(0.0, f64::max)
    }

    /// Whether every entry of `q` is within the box (with slack `tol`).
    pub fn contains(&self, q: &[f64], tol: f64) -> bool {
        q.len() == self.lower.len()
            && q.iter().zip(&self.lower).zip(&self.upper).all(|((x, l), u)| *x >= *l - tol && *x <= *u + tol)
    }
}

/// Where the rows of `J` are structurally diagonal: the blocks whose terms say so
/// ([`Term::diagonal`]: regularisation, the nearest-pose prior, soft limits) have n rows, row i
/// depending on θᵢ alone. Solvers use it to form `JᵀJ` and `Jᵀr` from the other ("dense") rows plus a
/// diagonal, instead of n-long dot products over mostly zero rows (the Panda with eq. 23's
/// regulariser: 6 dense rows of 13). `J` itself is always stored in full.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RowStructure {
    dense: Vec<(usize, usize)>,
    diagonal: Vec<usize>,
    rows: usize,
    /// Each dense block with the columns its rows can be nonzero in, while every dense block's
    /// are known (goals: the parameters that move their link).
    blocks: Vec<ColumnBlock>,
    /// Whether a dense block of unknown columns was pushed (then `blocks` means nothing).
    unknown_columns: bool,
}

/// A dense row block and the only columns of `J` its rows can be nonzero in: a goal's rows
/// depend only on the parameters that move its link (a humanoid's foot goal on its leg's six).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnBlock {
    /// Half-open row range `[start, end)`.
    pub rows: (usize, usize),
    /// The columns, increasing.
    pub columns: Vec<usize>,
}

impl RowStructure {
    /// All `m` rows dense.
    pub fn dense(m: usize) -> Self {
        let mut s = RowStructure::default();
        s.push(m, false, None);
        s
    }

    /// Appends a block of `dim` rows (diagonal: n rows, row i on θᵢ only), with the columns its
    /// rows can be nonzero in if known.
    fn push(&mut self, dim: usize, diagonal: bool, columns: Option<Vec<usize>>) {
        let start = self.rows;
        if diagonal {
            self.diagonal.push(start);
        } else if dim > 0 {
            match self.dense.last_mut() {
                Some(last) if last.1 == start => last.1 += dim,
                _ => self.dense.push((start, start + dim)),
            }
            match columns {
                Some(columns) => self.blocks.push(ColumnBlock { rows: (start, start + dim), columns }),
                None => self.unknown_columns = true,
            }
        }
        self.rows += dim;
    }

    /// Every dense block with the columns it can be nonzero in, if all are known: `JᵀJ` is then
    /// the sum of the blocks' products over their own columns (docs/design.md, "Sparse
    /// normal equations"). `None` if some dense block's columns are not known.
    pub fn column_blocks(&self) -> Option<&[ColumnBlock]> {
        if self.unknown_columns { None } else { Some(&self.blocks) }
    }

    /// Half-open row ranges `[start, end)` of the dense rows, in order.
    pub fn dense_ranges(&self) -> &[(usize, usize)] {
        &self.dense
    }

    /// First rows of the diagonal blocks (each n rows long).
    pub fn diagonal_blocks(&self) -> &[usize] {
        &self.diagonal
    }
}

/// Caller-owned buffers for evaluating a [`Problem`]: link frames, `r` and `J`.
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Link frames of the last evaluation.
    pub kinematics: Kinematics,
    residual: DVector<f64>,
    jacobian: DMatrix<f64>,
    structure: RowStructure,
}

impl Workspace {
    /// The residual vector of the last evaluation.
    pub fn residual(&self) -> &DVector<f64> {
        &self.residual
    }

    /// The Jacobian `∂r/∂θ` of the last evaluation that asked for it.
    pub fn jacobian(&self) -> &DMatrix<f64> {
        &self.jacobian
    }

    /// Which rows of the Jacobian are diagonal blocks.
    pub fn structure(&self) -> &RowStructure {
        &self.structure
    }
}

/// Which blocks an evaluation keeps ([`Problem::evaluate_terms_with`]); the others' rows are
/// zero. For the driver's stages (docs/design.md, "Defaults").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mask {
    /// Every block.
    #[default]
    All,
    /// The goals and the [required](Term::required) terms: the goal-priority stage.
    GoalsAndRequired,
    /// Every block but the required terms: the first stage of a problem that has them, which
    /// reaches the goals before the clearances push the solution off obstacles.
    WithoutRequired,
}

/// The IK problem: a stateless stack of residual blocks over one rig, plus hard bounds.
///
/// `f(θ) = ‖r(θ)‖²` (eq. 21) with `r` the blocks' residuals stacked in the order they were
/// added; the box `l ≤ θ ≤ u` (eq. 24) is honoured by every solver. Evaluation takes θ by
/// argument and writes into a caller-owned [`Workspace`], so a problem can be shared by threads
/// and solvers, and evaluation allocates nothing.
#[derive(Debug)]
pub struct Problem {
    rig: Arc<Rig>,
    blocks: Vec<Block>,
    offsets: Vec<usize>,
    goals: Vec<Goal>,
    goal_blocks: Vec<usize>,
    /// Blocks whose term is [required](Term::required).
    required: Vec<usize>,
    rows: usize,
    bounds: Bounds,
    structure: RowStructure,
    /// The joints FK computes for this problem's terms (every joint if a term does not list
    /// the links it reads): see [`Term::links`].
    plan: Kinematics,
}

impl Problem {
    /// An empty problem over `rig`, with the rig's joint limits as hard bounds.
    pub fn new(rig: impl Into<Arc<Rig>>) -> Self {
        let rig = rig.into();
        let bounds = Bounds::from_rig(&rig);
        Problem {
            blocks: Vec::new(),
            offsets: Vec::new(),
            goals: Vec::new(),
            goal_blocks: Vec::new(),
            required: Vec::new(),
            rows: 0,
            bounds,
            structure: RowStructure::default(),
            plan: Kinematics::for_links(&rig, []),
            rig,
        }
    }

    /// Recomputes [`plan`](Self::plan) from the blocks' links (at setup, when a block is added).
    fn replan(&mut self) {
        let mut links = Vec::new();
        for block in &self.blocks {
            match self.block_term(block).links() {
                Some(l) => links.extend_from_slice(l),
                None => {
                    self.plan = Kinematics::new(&self.rig);
                    return;
                }
            }
        }
        self.plan = Kinematics::for_links(&self.rig, links);
    }

    /// The rig.
    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// A shared handle to the rig.
    pub fn rig_arc(&self) -> &Arc<Rig> {
        &self.rig
    }

    /// Number of parameters n.
    pub fn dof(&self) -> usize {
        self.rig.dof()
    }

    /// Number of residual rows m.
    pub fn residual_dim(&self) -> usize {
        self.rows
    }

    /// Number of blocks (goals and other terms).
    pub fn block_count(&self) -> usize {
        self.blocks.len()
    }

    /// The term of block `index` (in residual order), goals included.
    pub fn term(&self, index: usize) -> Option<&dyn Term> {
        self.blocks.get(index).map(|b| self.block_term(b))
    }

    /// Every block's term, in residual order.
    pub fn terms(&self) -> impl ExactSizeIterator<Item = &dyn Term> + '_ {
        self.blocks.iter().map(|b| self.block_term(b))
    }

    /// The goal that block `index` is, if it is one.
    pub fn goal_of_block(&self, index: usize) -> Option<GoalId> {
        match self.blocks.get(index) {
            Some(Block::Goal(g)) => Some(GoalId(*g)),
            _ => None,
        }
    }

    /// Block `id`'s term as its concrete type `T` (to move a reference or a target between
    /// solves), or [`Error::UnknownTerm`] if it is not a `T`.
    pub fn term_mut<T: Term>(&mut self, id: TermId) -> Result<&mut T> {
        let t: Option<&mut dyn Term> = match self.blocks.get_mut(id.0) {
            Some(Block::Term(t)) => Some(t.as_mut()),
            Some(Block::Goal(g)) => Some(&mut self.goals[*g]),
            None => None,
        };
        t.and_then(|t| (t as &mut dyn std::any::Any).downcast_mut::<T>()).ok_or(Error::UnknownTerm(id.0))
    }

    #[inline]
    fn block_term<'a>(&'a self, b: &'a Block) -> &'a dyn Term {
        match b {
            Block::Goal(g) => &self.goals[*g],
            Block::Term(t) => t.as_ref(),
        }
    }

    /// The first residual row of each block.
    pub fn block_offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// The hard bounds.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// Replaces the bounds of parameter `dof` (e.g. to freeze it with `lower == upper`).
    pub fn set_bounds(&mut self, dof: usize, lower: f64, upper: f64) -> Result<()> {
        if dof >= self.dof() {
            return Err(Error::IdOutOfRange { what: "dof", id: dof, len: self.dof() });
        }
        if !crate::error::valid_interval(lower, upper) {
            let joint = self.rig.dof_joint(dof).map_or_else(|| format!("dof {dof}"), |j| j.name.clone());
            return Err(Error::InvalidLimits { joint, lower, upper });
        }
        self.bounds.lower[dof] = lower;
        self.bounds.upper[dof] = upper;
        self.bounds.refresh();
        Ok(())
    }

    /// Removes every hard bound (soft limits can then take over, see [`JointLimitPenalty`](crate::JointLimitPenalty)).
    pub fn clear_bounds(&mut self) {
        self.bounds.lower.fill(f64::NEG_INFINITY);
        self.bounds.upper.fill(f64::INFINITY);
        self.bounds.refresh();
    }

    /// Whether angles whose range spans a whole turn wrap (see [`Bounds`]): on by default, and
    /// only while every term is the same at θ and θ ± 2π ([`Term::turn_periodic`]). Off, every
    /// limit clamps, as for other parameters.
    pub fn set_wrapping(&mut self, on: bool) {
        self.bounds.set_wrapping(on && self.terms().all(|t| t.turn_periodic()));
    }

    /// Validates a term and appends its rows to the layout.
    fn push_rows(&mut self, term: &dyn Term, columns: Option<Vec<usize>>) -> Result<()> {
        term.validate(&self.rig)?;
        let dim = term.dim();
        let diagonal = term.diagonal() && dim > 0;
        if diagonal && dim != self.dof() {
            return Err(Error::WrongLength {
                what: format!("rows of the diagonal term `{}`", term.label()),
                expected: self.dof(),
                got: dim,
            });
        }
        self.offsets.push(self.rows);
        self.structure.push(dim, diagonal, columns);
        self.rows += dim;
        if !term.turn_periodic() {
            // A term that measures the angle itself (a regulariser, a prior) is not the same a
            // turn away: angles clamp at their limits from now on.
            self.bounds.set_wrapping(false);
        }
        Ok(())
    }

    /// Adds a goal. Errors: unknown link, non-finite target, negative weights.
    pub fn add_goal(&mut self, goal: Goal) -> Result<GoalId> {
        // A goal's rows depend on the parameters that move its link, and on no other (none
        // for an unknown link, which push_rows then refuses).
        let columns = (0..self.dof()).filter(|&d| self.rig.dof_moves_link(d, goal.link())).collect();
        self.push_rows(&goal, Some(columns))?;
        self.goal_blocks.push(self.blocks.len());
        self.blocks.push(Block::Goal(self.goals.len()));
        self.goals.push(goal);
        self.replan();
        Ok(GoalId(self.goals.len() - 1))
    }

    /// Number of goals.
    pub fn goal_count(&self) -> usize {
        self.goals.len()
    }

    /// The goal with the given id.
    pub fn goal(&self, id: GoalId) -> Result<&Goal> {
        self.goals.get(id.0).ok_or(Error::UnknownTerm(id.0))
    }

    /// The goals, in the order they were added.
    pub fn goals(&self) -> &[Goal] {
        &self.goals
    }

    /// Moves a goal's target (every frame, in interactive use) without rebuilding the problem.
    pub fn set_goal_target(&mut self, id: GoalId, target: Isometry3<f64>) -> Result<()> {
        self.goals.get_mut(id.0).ok_or(Error::UnknownTerm(id.0))?.set_target(target)
    }

    /// Adds any term: a regulariser, a prior, a penalty, a user [`Term`]. A [`Goal`] added here
    /// becomes a goal, as by [`add_goal`](Self::add_goal). Errors: the term's own validation
    /// against the rig, and a [diagonal](Term::diagonal) term without n rows.
    pub fn add_term<T: Term>(&mut self, term: T) -> Result<TermId> {
        self.add_boxed_term(Box::new(term))
    }

    /// [`add_term`](Self::add_term) for a term already boxed.
    pub fn add_boxed_term(&mut self, term: Box<dyn Term>) -> Result<TermId> {
        if let Some(goal) = (term.as_ref() as &dyn std::any::Any).downcast_ref::<Goal>() {
            let b = self.blocks.len();
            self.add_goal(goal.clone())?;
            return Ok(TermId(b));
        }
        self.push_rows(term.as_ref(), None)?;
        if term.required() {
            self.required.push(self.blocks.len());
        }
        self.blocks.push(Block::Term(term));
        self.replan();
        Ok(TermId(self.blocks.len() - 1))
    }

    /// Moves θ_ref of a regularisation block (eq. 23's θ_old, updated every frame).
    pub fn set_regularization_reference(&mut self, id: TermId, q: &[f64]) -> Result<()> {
        self.term_mut::<Regularization>(id)?.set_reference(q)
    }

    /// Buffers sized for this problem. Create once, reuse for every evaluation. Its FK computes
    /// the frames the terms read ([`Term::links`]), not necessarily every link's; replace
    /// `kinematics` by [`Kinematics::new`] for all of them.
    pub fn workspace(&self) -> Workspace {
        Workspace {
            kinematics: self.plan.clone(),
            residual: DVector::zeros(self.rows),
            jacobian: DMatrix::zeros(self.rows, self.dof()),
            structure: self.structure.clone(),
        }
    }

    /// Which rows of this problem's Jacobian are diagonal blocks.
    pub fn structure(&self) -> &RowStructure {
        &self.structure
    }

    /// Checks `q` and that `ws` was made for this problem's current shape.
    pub fn check(&self, q: &[f64], ws: &Workspace) -> Result<()> {
        check_q(&self.rig, q)?;
        if self.blocks.is_empty() {
            return Err(Error::EmptyProblem);
        }
        if ws.residual.len() != self.rows
            || ws.jacobian.nrows() != self.rows
            || ws.jacobian.ncols() != self.dof()
            || ws.kinematics.frames().len() != self.rig.link_count()
            || !(ws.kinematics.is_complete() || ws.kinematics.plan() == self.plan.plan())
            || ws.structure != self.structure
        {
            return Err(Error::WorkspaceMismatch {
                ws_rows: ws.residual.len(),
                ws_cols: ws.jacobian.ncols(),
                rows: self.rows,
                cols: self.dof(),
            });
        }
        Ok(())
    }

    /// Evaluates `r(θ)` (and `J(θ)` if `with_jacobian`) into `ws`; returns `f(θ) = ‖r‖²`.
    ///
    /// The cost may be non-finite only if a user term produced NaN or inf; solvers treat such a
    /// point as a rejected step.
    pub fn evaluate(&self, q: &[f64], ws: &mut Workspace, with_jacobian: bool) -> Result<f64> {
        self.check(q, ws)?;
        Ok(self.evaluate_unchecked(q, ws, with_jacobian))
    }

    /// [`evaluate`](Self::evaluate) without the checks, for solvers that ran
    /// [`check`](Self::check) once at setup. Wrong sizes panic (index out of bounds).
    pub fn evaluate_unchecked(&self, q: &[f64], ws: &mut Workspace, with_jacobian: bool) -> f64 {
        ws.kinematics.update_unchecked(&self.rig, q);
        self.evaluate_terms_unchecked(q, ws, with_jacobian)
    }

    /// The terms' part of [`evaluate_unchecked`](Self::evaluate_unchecked): `r` (and `J`) from
    /// the link frames already in `ws`, which must be those of `q` (no FK). A solver that
    /// evaluated a trial point without its Jacobian calls this once it knows it needs `J` there.
    pub fn evaluate_terms_unchecked(&self, q: &[f64], ws: &mut Workspace, with_jacobian: bool) -> f64 {
        self.evaluate_terms_masked(q, ws, with_jacobian, false)
    }

    /// [`evaluate_terms_unchecked`](Self::evaluate_terms_unchecked), with every block's rows but
    /// the goals' and the [required](Term::required) terms' set to zero when `goals_only`: the goals' own least-squares problem on the same
    /// workspace layout, for the driver's goal-priority stage (docs/design.md, "Defaults").
    pub fn evaluate_terms_masked(&self, q: &[f64], ws: &mut Workspace, with_jacobian: bool, goals_only: bool) -> f64 {
        self.evaluate_terms_with(q, ws, with_jacobian, if goals_only { Mask::GoalsAndRequired } else { Mask::All })
    }

    /// [`evaluate_terms_unchecked`](Self::evaluate_terms_unchecked) with the blocks `mask`
    /// leaves out set to zero (their rows, and their Jacobian rows).
    pub fn evaluate_terms_with(&self, q: &[f64], ws: &mut Workspace, with_jacobian: bool, mask: Mask) -> f64 {
        let Workspace { kinematics, residual, jacobian, structure } = ws;
        let ctx = EvalContext { rig: &self.rig, q, kinematics };
        if with_jacobian {
            if structure.diagonal_blocks().is_empty() {
                jacobian.as_mut_slice().fill(0.0); // a memset (DMatrix::fill walks elements)
            } else {
                // A diagonal block writes its diagonal only, and its other entries are zero from
                // the workspace's creation on: clear the dense rows and those diagonals, not the
                // n × n blocks (a retarget's J is mostly such blocks; the memset was 9 % of it).
                let m = jacobian.nrows();
                let js = jacobian.as_mut_slice();
                for (c, col) in js.chunks_mut(m.max(1)).enumerate() {
                    for &(a, b) in structure.dense_ranges() {
                        col[a..b].fill(0.0);
                    }
                    for &d in structure.diagonal_blocks() {
                        col[d + c] = 0.0;
                    }
                }
            }
        }
        for (block, &off) in self.blocks.iter().zip(&self.offsets) {
            let t = self.block_term(block);
            let dim = t.dim();
            let r = &mut residual.as_mut_slice()[off..off + dim];
            let masked = match (mask, block) {
                (Mask::All, _) | (_, Block::Goal(_)) => false,
                (Mask::GoalsAndRequired, Block::Term(t)) => !t.required(),
                (Mask::WithoutRequired, Block::Term(t)) => t.required(),
            };
            if masked {
                r.fill(0.0); // its Jacobian rows were zeroed above
                continue;
            }
            if with_jacobian {
                let mut rows = jacobian.rows_mut(off, dim);
                t.evaluate(&ctx, r, Some(&mut rows));
            } else {
                t.evaluate(&ctx, r, None);
            }
        }
        residual.norm_squared()
    }

    /// `f(θ)`.
    pub fn cost(&self, q: &[f64], ws: &mut Workspace) -> Result<f64> {
        self.evaluate(q, ws, false)
    }

    /// `∇f(θ) = 2 Jᵀ r` into `grad`; returns `f(θ)`.
    pub fn gradient(&self, q: &[f64], ws: &mut Workspace, grad: &mut [f64]) -> Result<f64> {
        if grad.len() != self.dof() {
            return Err(Error::WrongLength { what: "gradient".into(), expected: self.dof(), got: grad.len() });
        }
        let f = self.evaluate(q, ws, true)?;
        for (j, g) in grad.iter_mut().enumerate() {
            *g = 2.0 * ws.jacobian.column(j).dot(&ws.residual);
        }
        Ok(f)
    }

    /// Unweighted error of every goal at θ, in goal order, into `out` (cleared first; no
    /// allocation once `out` has the capacity). Runs FK into `ws`.
    pub fn goal_errors(&self, q: &[f64], ws: &mut Workspace, out: &mut Vec<GoalError>) -> Result<()> {
        ws.kinematics.update(&self.rig, q)?; // checks θ's length and finiteness
        self.goal_errors_from_frames(&ws.kinematics, out);
        Ok(())
    }

    /// Whether every goal is within `position` m and `rotation` rad, from frames already computed
    /// (no allocation).
    pub fn goals_within(&self, k: &Kinematics, position: f64, rotation: f64) -> bool {
        self.goals_within_cos(k, position, crate::terms::goals::cos_half(rotation))
    }

    /// [`goals_within`](Self::goals_within) with the rotation tolerance given as
    /// `cos(rotation / 2)` (see [`Goal::is_within`]).
    pub(crate) fn goals_within_cos(&self, k: &Kinematics, position: f64, cos_half_rotation: f64) -> bool {
        self.goals.iter().all(|g| g.is_within_cos(&g.tool_frame(k.frame(g.link())), position, cos_half_rotation))
    }

    /// How many [required](Term::required) terms the problem has.
    pub(crate) fn required_count(&self) -> usize {
        self.required.len()
    }

    /// Whether the problem has [required](Term::required) terms (collision clearances).
    pub fn has_required_terms(&self) -> bool {
        !self.required.is_empty()
    }

    /// The smallest [`Slack`] over the required terms at `q`, whose frames `k` holds, with the
    /// block it belongs to; `None` without required terms. NaN is returned as the smallest.
    pub fn slack(&self, q: &[f64], k: &Kinematics) -> Option<(usize, Slack)> {
        self.required_state(q, k).slack
    }

    /// The required terms at `q` (frames `k`) in one pass, each term's slack computed once:
    /// what [`slack`](Self::slack), [`beyond_rescue`](Self::beyond_rescue) and
    /// [`constraints_hold`](Self::constraints_hold) would say, and whether every required term
    /// is [inactive](Term::inactive_above) there. The driver's end of a goals-only stage asks
    /// all of them at the same point.
    pub(crate) fn required_state(&self, q: &[f64], k: &Kinematics) -> RequiredState {
        let ctx = EvalContext { rig: &self.rig, q, kinematics: k };
        let mut state = RequiredState { slack: None, beyond_rescue: false, hold: true, inactive: true };
        for &b in &self.required {
            let t = self.block_term(&self.blocks[b]);
            let Some(s) = t.slack(&ctx) else {
                state.inactive = false;
                continue;
            };
            // NaN sorts below every number, so a NaN slack is the one reported.
            let below = |m: &Slack| !m.value.is_nan() && (s.value.is_nan() || s.value < m.value);
            if state.slack.as_ref().is_none_or(|(_, m)| below(m)) {
                state.slack = Some((b, s));
            }
            // NaN is violated, beyond rescue and never inactive.
            state.hold &= s.value >= 0.0;
            state.beyond_rescue |= t.rescue_limit().is_some_and(|limit| s.value.is_nan() || s.value < limit);
            state.inactive &= t.inactive_above().is_some_and(|x| s.value >= x);
        }
        state
    }

    /// Whether some required term's slack at `q` (frames `k`) is below its
    /// [rescue limit](Term::rescue_limit) (or NaN); `false` if none has a limit.
    pub fn beyond_rescue(&self, q: &[f64], k: &Kinematics) -> bool {
        self.required_state(q, k).beyond_rescue
    }

    /// Whether every required term's constraints hold (slack ≥ 0) at `q` with frames `k`;
    /// `true` without required terms.
    pub fn constraints_hold(&self, q: &[f64], k: &Kinematics) -> bool {
        let ctx = EvalContext { rig: &self.rig, q, kinematics: k };
        self.required.iter().all(|&b| self.block_term(&self.blocks[b]).constraints_hold(&ctx))
    }

    /// Like [`goal_errors`](Self::goal_errors), from frames already computed for θ.
    pub fn goal_errors_from_frames(&self, k: &Kinematics, out: &mut Vec<GoalError>) {
        out.clear();
        for g in &self.goals {
            out.push(g.error_of(&g.tool_frame(k.frame(g.link()))));
        }
    }
}

/// The required terms at one point ([`Problem::required_state`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RequiredState {
    /// The smallest slack and its block ([`Problem::slack`]).
    pub slack: Option<(usize, Slack)>,
    /// Some term's slack is below its rescue limit ([`Problem::beyond_rescue`]).
    pub beyond_rescue: bool,
    /// Every term's slack is ≥ 0 ([`Problem::constraints_hold`]).
    pub hold: bool,
    /// Every term's slack is at or above its [`Term::inactive_above`]: their residuals are zero.
    pub inactive: bool,
}
