//! Bounded Gauss-Newton-type steps on the normal equations, shared by the GN and LM solvers.
//!
//! At θ with residual r and Jacobian J, the local model is `f(θ + s) ≈ ‖r + J s‖²`, whose
//! minimiser solves `(JᵀJ) s = −Jᵀr`. With bounds, parameters sitting on a bound whose gradient
//! pushes them outwards form the *active set*: they are held at the bound (their rows and columns
//! eliminated) and the step is computed for the free ones — the projected-Newton scheme of
//! Bertsekas (1982) on the Gauss-Newton Hessian. A free parameter whose step would cross a bound
//! is then *pinned* onto it and the others re-solved given that move
//! ([`NormalEquations::solve_in_box`]), so the step stays in the box and is the model's minimiser
//! on the face it reaches; the maths is in `docs/design.md` ("Bounded steps").

use nalgebra::{DMatrix, DVector};

use crate::linalg::{cholesky_solve, dot4 as dot, pivoted_cholesky_solve};
use crate::problem::{Bounds, Workspace};

/// Scratch for one bounded step: `A = JᵀJ`, `g = Jᵀr`, the damped system and the step.
#[derive(Debug, Clone)]
pub struct NormalEquations {
    /// `JᵀJ` at the current point.
    pub a: DMatrix<f64>,
    /// `Jᵀr` at the current point (half the gradient of f).
    pub g: DVector<f64>,
    /// The step of the last [`solve`](Self::solve).
    pub step: DVector<f64>,
    /// `active[i]`: parameter i is held at its bound for this step.
    pub active: Vec<bool>,
    /// `pinned[i]`: parameter i moves exactly onto a bound it would otherwise cross, by
    /// `pinned_step[i]` (see [`solve_in_box`](Self::solve_in_box)).
    pinned: Vec<bool>,
    pinned_step: Vec<f64>,
    h: DMatrix<f64>,
    perm: Vec<usize>,
    /// `J Jᵀ` over all columns (lower triangle, by [`assemble_dual`](Self::assemble_dual)), the
    /// m×m system of the dual form (see [`solve_dual`](Self::solve_dual)), and its right side.
    k_all: DMatrix<f64>,
    k: DMatrix<f64>,
    y: DVector<f64>,
}

impl NormalEquations {
    /// Buffers for n parameters.
    pub fn new(n: usize) -> Self {
        Self::with_residuals(n, 0)
    }

    /// Buffers for n parameters and m residuals (m > 0 enables [`solve_dual`](Self::solve_dual)).
    pub fn with_residuals(n: usize, m: usize) -> Self {
        NormalEquations {
            a: DMatrix::zeros(n, n),
            g: DVector::zeros(n),
            step: DVector::zeros(n),
            active: vec![false; n],
            pinned: vec![false; n],
            pinned_step: vec![0.0; n],
            h: DMatrix::zeros(n, n),
            perm: vec![0; n],
            k_all: DMatrix::zeros(m, m),
            k: DMatrix::zeros(m, m),
            y: DVector::zeros(m),
        }
    }

    /// Whether the dual form is available and cheaper: fewer than half as many residuals as
    /// parameters. (Measured: for the Panda, 6 residuals and 7 parameters, the dual form made a
    /// solve 21 % slower; for the humanoid, 12 and 29, 1.75× faster.)
    pub fn dual_pays(&self) -> bool {
        let m = self.y.len();
        m > 0 && 2 * m < self.dim()
    }

    /// Number of parameters these buffers are for.
    pub fn dim(&self) -> usize {
        self.g.len()
    }

    /// Forms `A = JᵀJ` and `g = Jᵀr` from an evaluation with Jacobian.
    pub fn assemble(&mut self, ws: &Workspace) {
        self.assemble_gradient(ws);
        self.assemble_hessian(ws);
    }

    /// Forms `g = Jᵀr` only (what the active set and the gradient test need).
    pub fn assemble_gradient(&mut self, ws: &Workspace) {
        let (j, r) = (ws.jacobian(), ws.residual());
        let m = j.nrows();
        let (js, rs) = (j.as_slice(), r.as_slice());
        let structure = ws.structure();
        let g = self.g.as_mut_slice();
        match g.len() {
            1 => gradient_by_rows(js, rs, m, 1, structure, g),
            2 => gradient_by_rows(js, rs, m, 2, structure, g),
            3 => gradient_by_rows(js, rs, m, 3, structure, g),
            4 => gradient_by_rows(js, rs, m, 4, structure, g),
            5 => gradient_by_rows(js, rs, m, 5, structure, g),
            6 => gradient_by_rows(js, rs, m, 6, structure, g),
            7 => gradient_by_rows(js, rs, m, 7, structure, g),
            8 => gradient_by_rows(js, rs, m, 8, structure, g),
            _ => self.gradient_by_columns(ws),
        }
    }

    fn gradient_by_columns(&mut self, ws: &Workspace) {
        let (j, r) = (ws.jacobian(), ws.residual());
        let m = j.nrows();
        let (js, rs) = (j.as_slice(), r.as_slice());
        let structure = ws.structure();
        for i in 0..j.ncols() {
            let col = &js[i * m..(i + 1) * m];
            let mut v = 0.0;
            for &(a, b) in structure.dense_ranges() {
                v += dot(&col[a..b], &rs[a..b]);
            }
            for &d in structure.diagonal_blocks() {
                v += col[d + i] * rs[d + i];
            }
            self.g[i] = v;
        }
    }

    /// Forms `A = JᵀJ` (for [`solve`](Self::solve) and [`predicted_decrease`](Self::predicted_decrease)).
    pub fn assemble_hessian(&mut self, ws: &Workspace) {
        let (m, n) = (ws.jacobian().nrows(), ws.jacobian().ncols());
        // Up to 8 parameters, n as a constant: rank-one updates row by row, fully unrolled
        // (measured 60 ns against 120 ns by column dot products for the Panda's 13×7 J).
        let (js, a, st) = (ws.jacobian().as_slice(), self.a.as_mut_slice(), ws.structure());
        match n {
            1 => hessian_by_rows(js, m, 1, st, a),
            2 => hessian_by_rows(js, m, 2, st, a),
            3 => hessian_by_rows(js, m, 3, st, a),
            4 => hessian_by_rows(js, m, 4, st, a),
            5 => hessian_by_rows(js, m, 5, st, a),
            6 => hessian_by_rows(js, m, 6, st, a),
            7 => hessian_by_rows(js, m, 7, st, a),
            8 => hessian_by_rows(js, m, 8, st, a),
            _ => self.hessian_by_columns(ws),
        }
    }

    fn hessian_by_columns(&mut self, ws: &Workspace) {
        let j = ws.jacobian();
        let (m, n) = (j.nrows(), j.ncols());
        // Columns of J are contiguous: A[i][k] = colᵢ·colₖ over the dense rows, computed once per
        // pair (A is symmetric); the diagonal blocks add to the diagonal only.
        let js = j.as_slice();
        let structure = ws.structure();
        for i in 0..n {
            let ci = &js[i * m..(i + 1) * m];
            for k in i..n {
                let ck = &js[k * m..(k + 1) * m];
                let mut v = 0.0;
                for &(a, b) in structure.dense_ranges() {
                    v += dot(&ci[a..b], &ck[a..b]);
                }
                self.a[(i, k)] = v;
                self.a[(k, i)] = v;
            }
            for &d in structure.diagonal_blocks() {
                self.a[(i, i)] += ci[d + i] * ci[d + i];
            }
        }
    }

    /// Forms `J Jᵀ` (m×m) over all columns, for [`solve_dual`](Self::solve_dual): once per
    /// iteration, as [`assemble_hessian`](Self::assemble_hessian) is for the primal form.
    pub fn assemble_dual(&mut self, ws: &Workspace) {
        let j = ws.jacobian();
        let (m, n) = (j.nrows(), j.ncols());
        let (js, k) = (j.as_slice(), self.k_all.as_mut_slice());
        k.fill(0.0);
        for c in 0..n {
            add_outer_lower(k, &js[c * m..(c + 1) * m], 1.0);
        }
    }

    /// The same step as [`solve`](Self::solve) with `damping = λ` (D = I), computed in the dual
    /// form `s_F = J_Fᵀ y`, `(J_F J_Fᵀ + λI) y = −r − J_P s_P`, where `J_F` is J without the
    /// active and pinned columns and `J_P s_P` the pinned moves: an m×m system instead of n×n,
    /// cheaper whenever m < n (a 29-DOF humanoid with four position goals: 12 × 12 instead of
    /// 29 × 29). The two are equal by the push-through identity `(JᵀJ + λI)⁻¹Jᵀ = Jᵀ(JJᵀ + λI)⁻¹`
    /// (derivation in docs/design.md). `J_F J_Fᵀ` is [`assemble_dual`](Self::assemble_dual)'s
    /// `J Jᵀ` less the fixed columns' outer products (or summed afresh when most columns are
    /// fixed), so a new λ or a new pin costs an m×m factorisation, not a new product. Returns
    /// `false` when the m×m system is not numerically positive definite (λ = 0 at a singular
    /// pose); the caller then uses the primal [`solve`](Self::solve), whose pivoted fallback
    /// handles it.
    pub fn solve_dual(&mut self, ws: &Workspace, lambda: f64, rel_tol: f64) -> bool {
        let (j, r) = (ws.jacobian(), ws.residual());
        let (m, n) = (j.nrows(), j.ncols());
        debug_assert_eq!(self.y.len(), m);
        let js = j.as_slice();
        let fixed = |c: usize| self.active[c] || self.pinned[c];
        let n_fixed = (0..n).filter(|&c| fixed(c)).count();
        let k = self.k.as_mut_slice();
        if 2 * n_fixed <= n {
            k.copy_from_slice(self.k_all.as_slice());
            for c in (0..n).filter(|&c| fixed(c)) {
                add_outer_lower(k, &js[c * m..(c + 1) * m], -1.0);
            }
        } else {
            k.fill(0.0);
            for c in (0..n).filter(|&c| !fixed(c)) {
                add_outer_lower(k, &js[c * m..(c + 1) * m], 1.0);
            }
        }
        for b in 0..m {
            k[b + b * m] += lambda;
            for a in b + 1..m {
                k[b + a * m] = k[a + b * m];
            }
        }
        // Pinned columns move by their fixed step: the free ones then see r + J_P s_P.
        for (b, y) in self.y.iter_mut().enumerate() {
            *y = -r[b];
        }
        for c in (0..n).filter(|&c| self.pinned[c]) {
            for (y, &jc) in self.y.iter_mut().zip(&js[c * m..(c + 1) * m]) {
                *y -= jc * self.pinned_step[c];
            }
        }
        if !cholesky_solve(&mut self.k, &mut self.y, rel_tol) {
            return false;
        }
        let ys = self.y.as_slice();
        for c in 0..n {
            self.step[c] = if self.pinned[c] {
                self.pinned_step[c]
            } else if self.active[c] {
                0.0
            } else {
                dot(&js[c * m..(c + 1) * m], ys)
            };
        }
        true
    }

    /// The model's predicted decrease for a step s from the Jacobian itself:
    /// `‖r‖² − ‖r + J s‖² = −2gᵀs − ‖J s‖²` (no `A` needed, for the dual form).
    pub fn predicted_decrease_from(&self, ws: &Workspace, s: &[f64]) -> f64 {
        let j = ws.jacobian();
        let m = j.nrows();
        let js = j.as_slice();
        let mut jss = 0.0;
        for a in 0..m {
            let v: f64 = s.iter().enumerate().map(|(c, sc)| js[c * m + a] * sc).sum();
            jss += v * v;
        }
        -2.0 * self.g_dot(s) - jss
    }

    /// Marks the active set at `q` and returns the max-norm of the projected gradient of f
    /// (`∇f = 2g` with active components zeroed): 0 at a constrained stationary point.
    pub fn update_active_set(&mut self, q: &[f64], bounds: &Bounds) -> f64 {
        let n = q.len();
        let (lower, upper) = (&bounds.lower()[..n], &bounds.upper()[..n]);
        let (g, active) = (&self.g.as_slice()[..n], &mut self.active[..n]);
        let mut pg = 0.0f64;
        for i in 0..n {
            let (qi, gi, l, u) = (q[i], g[i], lower[i], upper[i]);
            let fixed = (qi <= l && gi > 0.0) || (qi >= u && gi < 0.0) || l == u;
            active[i] = fixed;
            if !fixed {
                pg = pg.max(2.0 * gi.abs());
            }
        }
        pg
    }

    /// Solves `(A + diag(d)) s = −g` over the free parameters (active ones get `s = 0`), with
    /// `d[i] = damping(i, A[i][i])`, into [`step`](Self::step). Returns the numerical rank of the
    /// free system (pivoted Cholesky, so a singular `JᵀJ` still yields a least-squares step).
    pub fn solve(&mut self, damping: impl Fn(usize, f64) -> f64, rel_tol: f64) -> usize {
        let n = self.dim();
        self.form_system(&damping);
        // Fast path: plain Cholesky; a singular system falls back to the pivoted factorisation.
        let rank = if cholesky_solve(&mut self.h, &mut self.step, rel_tol) {
            n
        } else {
            self.form_system(&damping);
            pivoted_cholesky_solve(&mut self.h, &mut self.step, &mut self.perm, rel_tol)
        };
        let fixed = (0..n).filter(|&i| self.active[i] || self.pinned[i]).count();
        rank - fixed.min(rank)
    }

    /// Makes the step stay in the box without projecting it afterwards. `solve_once` fills
    /// [`step`](Self::step) (by [`solve`](Self::solve) or [`solve_dual`](Self::solve_dual));
    /// every free parameter whose step would cross a bound is then *pinned*: moved exactly onto
    /// that bound, while the others are solved again given that move (the same damped model,
    /// restricted to the face of the box the step reaches). Repeats until no free parameter
    /// crosses (at most n rounds). Clipping the step after the fact instead bends it away from
    /// the model's minimiser, so the model no longer predicts the trial and steps get rejected:
    /// measured on the Panda from the zero pose (joint 4 starts on its upper limit), with 50
    /// restarts over 5000 targets, pinning took LM's mean evaluations per solve from 27.5 to 22.4
    /// (median 16 → 15) at the same success (docs/design.md, "Bounded steps").
    pub fn solve_in_box(&mut self, q: &[f64], bounds: &Bounds, mut solve_once: impl FnMut(&mut Self)) {
        self.pinned.fill(false);
        self.pin_and_resolve(q, bounds, &mut solve_once);
        // The pins belong to this step only: `solve` and `solve_dual` called on their own never
        // see them.
        self.pinned.fill(false);
    }

    fn pin_and_resolve(&mut self, q: &[f64], bounds: &Bounds, solve_once: &mut impl FnMut(&mut Self)) {
        solve_once(self);
        for _ in 0..self.dim() {
            let mut crossed = false;
            for (i, &qi) in q.iter().enumerate() {
                if self.active[i] || self.pinned[i] {
                    continue;
                }
                let (l, u) = (bounds.lower()[i], bounds.upper()[i]);
                let t = qi + self.step[i];
                if t < l || t > u {
                    self.pinned[i] = true;
                    self.pinned_step[i] = if t < l { l - qi } else { u - qi };
                    crossed = true;
                }
            }
            if !crossed {
                return;
            }
            solve_once(self);
        }
    }

    /// `h = A + diag(d)` with active and pinned parameters eliminated, and the right side
    /// `−g − A_{·P} s_P` (the pinned moves' effect on the free parameters); the eliminated rows
    /// are identity rows whose solution is their fixed step (0 where active).
    fn form_system(&mut self, damping: &impl Fn(usize, f64) -> f64) {
        let parts = SystemParts {
            h: self.h.as_mut_slice(),
            a: self.a.as_slice(),
            step: self.step.as_mut_slice(),
            g: self.g.as_slice(),
            active: &self.active,
            pinned: &self.pinned,
            pinned_step: &self.pinned_step,
        };
        // n as a constant up to 8, as for the factorisation (the loops unroll).
        match self.g.len() {
            1 => parts.form(1, damping),
            2 => parts.form(2, damping),
            3 => parts.form(3, damping),
            4 => parts.form(4, damping),
            5 => parts.form(5, damping),
            6 => parts.form(6, damping),
            7 => parts.form(7, damping),
            8 => parts.form(8, damping),
            n => parts.form(n, damping),
        }
    }

    /// The model's predicted decrease of f for a step s: `‖r‖² − ‖r + J s‖² = −2gᵀs − sᵀAs`.
    pub fn predicted_decrease(&self, s: &[f64]) -> f64 {
        let n = self.dim();
        let mut gs = 0.0;
        let mut sas = 0.0;
        for i in 0..n {
            gs += self.g[i] * s[i];
            let row: f64 = s.iter().enumerate().map(|(j, sj)| self.a[(i, j)] * sj).sum();
            sas += s[i] * row;
        }
        -2.0 * gs - sas
    }

    /// `gᵀs` (half the directional derivative of f along s).
    pub fn g_dot(&self, s: &[f64]) -> f64 {
        self.g.iter().zip(s).map(|(a, b)| a * b).sum()
    }
}

/// `k += sign · col colᵀ` on the lower triangle of the column-major m×m `k` (m = `col.len()`).
#[inline]
fn add_outer_lower(k: &mut [f64], col: &[f64], sign: f64) {
    let m = col.len();
    for (b, &cb) in col.iter().enumerate() {
        if cb == 0.0 {
            continue;
        }
        let w = sign * cb;
        for (kab, &ca) in k[b * m + b..(b + 1) * m].iter_mut().zip(&col[b..]) {
            *kab += ca * w;
        }
    }
}

/// The buffers [`NormalEquations::form_system`] reads and writes, borrowed apart.
struct SystemParts<'a> {
    h: &'a mut [f64],
    a: &'a [f64],
    step: &'a mut [f64],
    g: &'a [f64],
    active: &'a [bool],
    pinned: &'a [bool],
    pinned_step: &'a [f64],
}

impl SystemParts<'_> {
    #[inline(always)]
    fn form(self, n: usize, damping: &impl Fn(usize, f64) -> f64) {
        let (h, a, step, g) = (&mut self.h[..n * n], &self.a[..n * n], &mut self.step[..n], &self.g[..n]);
        let (active, pinned, pinned_step) = (&self.active[..n], &self.pinned[..n], &self.pinned_step[..n]);
        h.copy_from_slice(a);
        for (s, gi) in step.iter_mut().zip(g) {
            *s = -gi;
        }
        // The pinned moves' effect on the free parameters, a column of A at a time.
        for j in 0..n {
            if pinned[j] {
                let sj = pinned_step[j];
                for (s, aij) in step.iter_mut().zip(&a[j * n..(j + 1) * n]) {
                    *s -= aij * sj;
                }
            }
        }
        for i in 0..n {
            if active[i] || pinned[i] {
                for k in 0..n {
                    h[i + k * n] = 0.0;
                    h[k + i * n] = 0.0;
                }
                h[i + i * n] = 1.0;
                step[i] = if pinned[i] { pinned_step[i] } else { 0.0 };
            } else {
                h[i + i * n] += damping(i, a[i + i * n]);
            }
        }
    }
}

/// `a = JᵀJ` (n×n, column-major) for n ≤ 8 from the column-major m×n `js`: a sum of rank-one
/// updates over the dense rows (upper triangle, then mirrored) plus the diagonal blocks.
#[inline(always)]
fn hessian_by_rows(js: &[f64], m: usize, n: usize, st: &crate::RowStructure, a: &mut [f64]) {
    let (js, a) = (&js[..m * n], &mut a[..n * n]);
    a.fill(0.0);
    let mut row = [0.0f64; 8];
    for &(s, e) in st.dense_ranges() {
        for r in s..e {
            for (i, x) in row[..n].iter_mut().enumerate() {
                *x = js[r + i * m];
            }
            for k in 0..n {
                for i in 0..=k {
                    a[i + k * n] += row[i] * row[k];
                }
            }
        }
    }
    for i in 0..n {
        for &d in st.diagonal_blocks() {
            let x = js[d + i + i * m];
            a[i + i * n] += x * x;
        }
        for k in i + 1..n {
            a[k + i * n] = a[i + k * n];
        }
    }
}

/// `g = Jᵀr` for n ≤ 8, like [`hessian_by_rows`]: row by row over the dense rows, then the
/// diagonal blocks.
#[inline(always)]
fn gradient_by_rows(js: &[f64], rs: &[f64], m: usize, n: usize, st: &crate::RowStructure, g: &mut [f64]) {
    let (js, rs, g) = (&js[..m * n], &rs[..m], &mut g[..n]);
    g.fill(0.0);
    for &(s, e) in st.dense_ranges() {
        for r in s..e {
            let x = rs[r];
            for (i, gi) in g.iter_mut().enumerate() {
                *gi += js[r + i * m] * x;
            }
        }
    }
    for &d in st.diagonal_blocks() {
        for (i, gi) in g.iter_mut().enumerate() {
            *gi += js[d + i + i * m] * rs[d + i];
        }
    }
}

/// Everything a bounded least-squares solver (GN, LM) needs between iterations: two evaluation
/// workspaces (current point and trial point, swapped on acceptance, so an accepted trial's
/// frames are never recomputed), the normal equations, and θ buffers.
///
/// Trials are evaluated without their Jacobian ([`evaluate_trial`](Self::evaluate_trial)): a
/// rejected trial never needs it, nor does the last accepted one when the solve stops there
/// (in tracking, one step per frame, that is every other Jacobian). The driver completes `J`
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
    /// The rig whose frames at `q` are in `ws`, if they are: set when an attempt ends, so the
    /// next solve from that same θ (a tracker's next frame) skips its first FK. Holding the
    /// `Arc` makes pointer equality a sound identity test (the rig is immutable).
    frames_of: Option<std::sync::Arc<crate::Rig>>,
    /// Whether `frames_of` and `q` still describe `ws`'s frames.
    frames_valid: bool,
}

impl LsqBuffers {
    /// Accepts the trial point: swaps it (and its evaluation) in as the current one.
    pub fn accept(&mut self) {
        std::mem::swap(&mut self.ws, &mut self.trial_ws);
        std::mem::swap(&mut self.q, &mut self.trial);
        self.ws_has_jacobian = false;
    }

    /// Evaluates the residual at `trial` into `trial_ws` (FK and r, no Jacobian) and returns its
    /// cost.
    pub fn evaluate_trial(&mut self, problem: &crate::Problem) -> f64 {
        problem.evaluate_unchecked(&self.trial, &mut self.trial_ws, false)
    }

    fn frames_of_rig(&self, problem: &crate::Problem) -> bool {
        self.frames_of.as_ref().is_some_and(|r| std::sync::Arc::ptr_eq(r, problem.rig_arc()))
    }

    /// Makes sure `ws` holds the Jacobian at `q`, completing it from the kept frames (no FK) if
    /// the point was accepted without it. Returns whether it had to be computed.
    fn ensure_jacobian(&mut self, problem: &crate::Problem) -> bool {
        if self.ws_has_jacobian {
            return false;
        }
        problem.evaluate_terms_unchecked(&self.q, &mut self.ws, true);
        self.ws_has_jacobian = true;
        true
    }

    /// `‖trial − q‖`.
    pub fn step_norm(&self) -> f64 {
        self.q.iter().zip(&self.trial).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt()
    }
}

/// A solver's scratch: [`LsqBuffers`] plus the buffers random restarts need. Sized for one
/// problem shape; [`LsqScratch::ensure`] rebuilds it only when the shape changes.
#[derive(Debug, Clone)]
pub struct LsqScratch {
    /// The per-iteration buffers.
    pub buffers: LsqBuffers,
    restart_q: Vec<f64>,
    restart_report: crate::SolveReport,
    rows: usize,
}

impl LsqScratch {
    fn new(p: &crate::Problem) -> Self {
        let n = p.dof();
        LsqScratch {
            buffers: LsqBuffers {
                ws: p.workspace(),
                trial_ws: p.workspace(),
                ne: NormalEquations::with_residuals(n, p.residual_dim()),
                q: Vec::with_capacity(n),
                trial: vec![0.0; n],
                ws_has_jacobian: false,
                frames_of: None,
                frames_valid: false,
            },
            restart_q: Vec::with_capacity(n),
            restart_report: crate::SolveReport::default(),
            rows: p.residual_dim(),
        }
    }

    /// The scratch in `slot`, (re)built if it does not fit `problem`; also runs
    /// [`Problem::check`](crate::Problem::check)'s shape test once.
    pub fn ensure<'a>(slot: &'a mut Option<LsqScratch>, problem: &crate::Problem) -> crate::Result<&'a mut LsqScratch> {
        let fits = slot.as_ref().is_some_and(|s| {
            s.rows == problem.residual_dim()
                && s.buffers.ne.dim() == problem.dof()
                && problem.check(&s.buffers.trial, &s.buffers.ws).is_ok()
        });
        if !fits {
            let s = LsqScratch::new(problem);
            problem.check(&s.buffers.trial, &s.buffers.ws)?;
            *slot = Some(s);
        }
        Ok(slot.as_mut().expect("scratch fits or was just created"))
    }

    /// Runs `once` with restarts (see [`solve_with_restarts`](crate::solve_with_restarts)).
    #[allow(clippy::too_many_arguments)] // the restart driver's inputs, passed through as they are
    pub fn solve_with_restarts(
        &mut self,
        problem: &crate::Problem,
        q0: &[f64],
        restarts: &crate::RestartOptions,
        time_budget: Option<std::time::Duration>,
        started: std::time::Instant,
        report: &mut crate::SolveReport,
        mut once: impl FnMut(&mut LsqBuffers, &[f64], &mut crate::SolveReport, bool) -> crate::Result<()>,
    ) -> crate::Result<()> {
        let LsqScratch { buffers, restart_q, restart_report, .. } = self;
        crate::solve_with_restarts(
            problem,
            q0,
            restarts,
            time_budget,
            started,
            report,
            restart_report,
            restart_q,
            |start, rep, may_abandon| once(buffers, start, rep, may_abandon),
        )
    }
}

/// What a bounded least-squares attempt needs besides the problem: the solver's name and
/// options, when it started, and whether restarts remain (so it may be abandoned).
#[derive(Debug, Clone, Copy)]
pub struct LsqAttempt<'a> {
    /// The solver's name, for the report.
    pub name: &'static str,
    /// Shared options.
    pub options: &'a crate::SolverOptions,
    /// Restart options (for the stagnation test).
    pub restarts: &'a crate::RestartOptions,
    /// The solver's own stagnation rule, used where `restarts.stagnation` is `None`.
    pub stagnation: crate::StagnationRule,
    /// When the whole solve started.
    pub started: std::time::Instant,
    /// Whether restarts remain.
    pub may_abandon: bool,
}

/// One trial of a step rule: `b.ne` holds g and the active set at the current point (cost `f`;
/// call [`NormalEquations::assemble_hessian`] for JᵀJ), and the rule must leave
/// the trial point in `b.trial` with its evaluation in `b.trial_ws` (by [`LsqBuffers::evaluate_trial`]); it returns the trial's cost
/// if the step is accepted, and the damping used (for the history). It counts its evaluations in
/// the report it is given.
pub type StepOutcome = (Option<f64>, f64);

/// The iteration driver shared by Gauss-Newton and Levenberg-Marquardt: evaluate at θ₀, then
/// repeat — form the normal equations, test the projected gradient, ask `step` for an accepted
/// trial, record the history, accept, and apply the stopping, budget and stagnation tests — and
/// finish the report from the accepted point's evaluation (no evaluation is repeated).
pub fn run_bounded_lsq(
    attempt: LsqAttempt<'_>,
    problem: &crate::Problem,
    q0: &[f64],
    b: &mut LsqBuffers,
    report: &mut crate::SolveReport,
    mut step: impl FnMut(&mut LsqBuffers, f64, &mut crate::SolveReport) -> StepOutcome,
) -> crate::Result<()> {
    use crate::{IterationRecord, Stagnation, StopRule, Termination};
    let opts = attempt.options;
    report.reset(attempt.name);
    crate::initial_point(problem, q0, &mut b.trial)?;
    // A start where the last attempt ended (tracking: θ_old) still has its frames in `ws`.
    let same_frames = std::mem::take(&mut b.frames_valid) && b.frames_of_rig(problem) && b.q == b.trial;
    std::mem::swap(&mut b.q, &mut b.trial);
    b.trial.resize(b.q.len(), 0.0); // within its capacity: no allocation
    let stop = StopRule::new(opts, attempt.started);
    let bounds = problem.bounds();
    if !same_frames {
        b.ws.kinematics.update_unchecked(problem.rig(), &b.q);
    }
    // The goal test reads frames only, so it comes first: a warm start that already meets the
    // goals needs no Jacobian, any other start needs one at once.
    let goals_met_at_start = stop.goals_met(problem, &b.ws.kinematics);
    let mut f = problem.evaluate_terms_unchecked(&b.q, &mut b.ws, !goals_met_at_start);
    b.ws_has_jacobian = !goals_met_at_start;
    report.residual_evaluations += 1;
    report.jacobian_evaluations += usize::from(!goals_met_at_start);
    report.initial_cost = f;
    let mut stagnation = Stagnation::new(attempt.restarts, attempt.stagnation, attempt.may_abandon);
    stagnation.push(f);
    let mut iteration = 0;
    report.termination = if !f.is_finite() {
        Termination::NumericalFailure
    } else if f <= opts.cost_tolerance {
        Termination::CostTolerance
    } else if goals_met_at_start {
        Termination::GoalTolerance
    } else {
        loop {
            if b.ensure_jacobian(problem) {
                report.jacobian_evaluations += 1;
            }
            // g only: the step rule forms JᵀJ itself if it needs it (the dual form does not).
            b.ne.assemble_gradient(&b.ws);
            let pg = b.ne.update_active_set(&b.q, bounds);
            if pg <= opts.gradient_tolerance {
                break Termination::GradientTolerance;
            }
            iteration += 1;
            let (accepted, damping) = step(b, f, report);
            let step_norm = b.step_norm();
            if opts.record_history {
                report.history.push(IterationRecord {
                    iteration,
                    cost: accepted.unwrap_or(f),
                    cost_change: accepted.map_or(0.0, |ft| f - ft),
                    gradient_norm: pg,
                    step_norm,
                    damping,
                    accepted: accepted.is_some(),
                });
            }
            let Some(ft) = accepted else { break Termination::Stalled };
            b.accept();
            if stop.goals_met(problem, &b.ws.kinematics) {
                break Termination::GoalTolerance;
            }
            let q_norm = b.q.iter().map(|x| x * x).sum::<f64>().sqrt();
            let before = f;
            f = ft;
            if let Some(t) = stop.after_step(before, f, step_norm, q_norm, f64::INFINITY) {
                break t;
            }
            if let Some(t) = stop.budget(iteration) {
                break t;
            }
            if stagnation.push(f) {
                break Termination::Stalled;
            }
        }
    };
    report.iterations = iteration;
    // `b.ws` holds the evaluation at the accepted θ, whose cost is `f`.
    report.finish_evaluated(problem, &b.q, f, &b.ws, attempt.started);
    if !b.frames_of_rig(problem) {
        b.frames_of = Some(problem.rig_arc().clone());
    }
    b.frames_valid = true;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Workspace;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / (1u64 << 53) as f64 - 0.5
    }

    /// The dual step equals the primal step (independent: the primal solves (JᵀJ + λI) s = −Jᵀr
    /// directly), with and without active parameters.
    #[test]
    fn dual_and_primal_steps_agree() {
        let rig = crate::rigs::serial_chain(9, 0.1, false).unwrap();
        let mut seed = 3u64;
        for m in [1usize, 3, 6, 8] {
            let mut ws = Workspace::for_test(&rig, m);
            for lambda in [1e-6, 1e-2, 1.0] {
                for with_active in [false, true] {
                    ws.fill_for_test(|| lcg(&mut seed));
                    let mut ne = NormalEquations::with_residuals(9, m);
                    ne.assemble(&ws);
                    for i in 0..9 {
                        ne.active[i] = with_active && i % 4 == 1;
                    }
                    ne.solve(|_, _| lambda, 1e-14);
                    let primal = ne.step.clone();
                    ne.assemble_dual(&ws);
                    assert!(ne.solve_dual(&ws, lambda, 1e-14));
                    let d = (&primal - &ne.step).amax();
                    assert!(d < 1e-9 * primal.amax().max(1.0), "m {m} λ {lambda}: {d}");
                    let pred_a = ne.predicted_decrease(ne.step.as_slice());
                    let pred_j = ne.predicted_decrease_from(&ws, ne.step.as_slice());
                    assert!((pred_a - pred_j).abs() < 1e-9 * pred_a.abs().max(1e-12));
                }
            }
        }
    }
}
