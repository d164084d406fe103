//! The normal equations `JᵀJ s = −Jᵀr` of the linearised residual, and the dual (m×m) form.
//!
//! At θ with residual r and Jacobian J, the local model is `f(θ + s) ≈ ‖r + J s‖²`, whose
//! minimiser solves `(JᵀJ) s = −Jᵀr`. With bounds, parameters sitting on a bound whose gradient
//! pushes them outwards form the *active set*: they are held at the bound (their rows and columns
//! eliminated) and the step is computed for the free ones — the projected-Newton scheme of
//! Bertsekas (1982) on the Gauss-Newton Hessian. A free parameter whose step would cross a bound
//! is then *pinned* onto it and the others re-solved given that move
//! ([`NormalEquations::solve_in_box`]), so the step stays in the box and is the model's minimiser
//! on the face it reaches; the maths is in `docs/design.md` ("Bounded steps").

use kinetik_core::Workspace;
use kinetik_core::nalgebra::{DMatrix, DVector};

use crate::linalg::{cholesky_solve, dot4 as dot};

/// Scratch for one bounded step: `A = JᵀJ`, `g = Jᵀr`, the damped system and the step.
#[derive(Debug, Clone)]
pub struct NormalEquations {
    /// `JᵀJ` at the current point. Written by the `assemble` methods only: with column blocks
    /// ([`uses_column_blocks`](Self::uses_column_blocks)) the entries outside the blocks are
    /// left as they are, zero since creation.
    pub a: DMatrix<f64>,
    /// `Jᵀr` at the current point (half the gradient of f).
    pub g: DVector<f64>,
    /// The step of the last [`solve`](Self::solve).
    pub step: DVector<f64>,
    /// `active[i]`: parameter i is held at its bound for this step.
    pub active: Vec<bool>,
    /// `pinned[i]`: parameter i moves exactly onto a bound it would otherwise cross, by
    /// `pinned_step[i]` (see [`solve_in_box`](Self::solve_in_box)).
    pub(crate) pinned: Vec<bool>,
    pub(crate) pinned_step: Vec<f64>,
    /// Whether the last [`solve_in_box`](Self::solve_in_box) pinned any parameter.
    pub(crate) pinned_any: bool,
    pub(crate) h: DMatrix<f64>,
    pub(crate) perm: Vec<usize>,
    /// `J Jᵀ` over all columns (lower triangle, by [`assemble_dual`](Self::assemble_dual)), the
    /// m×m system of the dual form (see [`solve_dual`](Self::solve_dual)), and its right side.
    pub(crate) k_all: DMatrix<f64>,
    pub(crate) k: DMatrix<f64>,
    pub(crate) y: DVector<f64>,
    /// The Woodbury form, for problems with diagonal blocks (regularisers, priors on θ): the
    /// dense rows' indices, `Σ J[d+i][i]²` per column over the diagonal blocks, and the
    /// m_d×m_d system with its right side and the n-vector `z = E⁻¹b` (see
    /// [`solve_dual`](Self::solve_dual)). Empty without diagonal blocks.
    pub(crate) dense_rows: Vec<usize>,
    /// The columns the dense rows can be nonzero in (every column if some block's columns are
    /// unknown), increasing, and the same as a mask: the Woodbury products skip the others,
    /// whose dense entries are zero (a retarget's arms and spine, off the pinned legs).
    pub(crate) dense_cols: Vec<usize>,
    pub(crate) touches: Vec<bool>,
    pub(crate) ediag: Vec<f64>,
    pub(crate) kw: DMatrix<f64>,
    pub(crate) yw: DVector<f64>,
    pub(crate) zw: Vec<f64>,
    /// For more than 8 parameters whose dense row blocks all know their columns (goals, read
    /// from the workspace's structure): the envelope of `A` (the factorisation keeps it:
    /// docs/design.md, "Sparse normal equations"). Empty otherwise (dense).
    pub(crate) envelope: crate::linalg::Envelope,
    /// With the envelope: parameter i's position in the factorisation's order, which puts the
    /// columns shared by the most blocks last (a humanoid's trunk, shared by both arms' goals:
    /// then neither arm's envelope spans the other's columns), and the right side and solution
    /// in that order (`order` is the inverse map: the parameter at each position). Empty when
    /// the parameters' own order is kept.
    pub(crate) place: Vec<usize>,
    pub(crate) order: Vec<usize>,
    pub(crate) placed: DVector<f64>,
    /// A fingerprint of the column blocks the buffers were made for: the block path writes only
    /// their entries of `A`, so a workspace of another layout would leave stale ones (checked in
    /// debug builds; the solvers pair buffers and workspace through `Problem::check`).
    pub(crate) blocks_seen: u64,
}

/// A fingerprint of column blocks (rows and columns), for [`NormalEquations::blocks_seen`].
fn fingerprint(blocks: &[kinetik_core::ColumnBlock]) -> u64 {
    let mix = |h: u64, x: usize| h.wrapping_mul(0x100_0000_01b3).wrapping_add(x as u64 + 1);
    blocks
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, b| b.columns.iter().fold(mix(mix(h, b.rows.0), b.rows.1), |h, &c| mix(h, c)))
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
            pinned_any: false,
            h: DMatrix::zeros(n, n),
            perm: vec![0; n],
            k_all: DMatrix::zeros(m, m),
            k: DMatrix::zeros(m, m),
            y: DVector::zeros(m),
            dense_rows: Vec::new(),
            dense_cols: Vec::new(),
            touches: Vec::new(),
            ediag: Vec::new(),
            kw: DMatrix::zeros(0, 0),
            yw: DVector::zeros(0),
            zw: Vec::new(),
            envelope: Default::default(),
            place: Vec::new(),
            order: Vec::new(),
            placed: DVector::zeros(0),
            blocks_seen: 0,
        }
    }

    /// Buffers for n parameters and the m rows of `structure`: with diagonal blocks the dual
    /// form is the Woodbury form over the dense rows (see [`solve_dual`](Self::solve_dual)).
    pub fn with_structure(n: usize, m: usize, structure: &kinetik_core::RowStructure) -> Self {
        let mut ne = Self::with_sparsity(n, if structure.diagonal_blocks().is_empty() { m } else { 0 }, structure);
        if structure.diagonal_blocks().is_empty() {
            return ne;
        }
        {
            ne.dense_rows = structure.dense_ranges().iter().flat_map(|&(a, b)| a..b).collect();
            ne.touches = match structure.column_blocks() {
                Some(blocks) => {
                    let mut t = vec![false; n];
                    for &c in blocks.iter().flat_map(|b| &b.columns) {
                        t[c] = true;
                    }
                    t
                }
                None => vec![true; n],
            };
            ne.dense_cols = (0..n).filter(|&c| ne.touches[c]).collect();
            let md = ne.dense_rows.len();
            ne.ediag = vec![0.0; n];
            ne.kw = DMatrix::zeros(md, md);
            ne.yw = DVector::zeros(md);
            ne.zw = vec![0.0; n];
        }
        ne
    }

    /// [`with_residuals`](Self::with_residuals), with the column blocks of `structure` kept
    /// where they pay: above 8 parameters (the unrolled dense kernels below) and when the
    /// envelope of `A` holds at most half of its upper triangle.
    fn with_sparsity(n: usize, m: usize, structure: &kinetik_core::RowStructure) -> Self {
        let mut ne = Self::with_residuals(n, m);
        let Some(blocks) = structure.column_blocks() else { return ne };
        if n <= 8 {
            return ne;
        }
        let mut envelope = crate::linalg::Envelope::from_blocks(n, blocks);
        // The order with the columns in the fewest blocks first (ties in their own order), if
        // its envelope is smaller: docs/design.md, "Sparse normal equations".
        let mut count = vec![0usize; n];
        for b in blocks {
            for &c in &b.columns {
                count[c] += 1;
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&c| (count[c], c));
        let mut place = vec![0; n];
        for (p, &c) in order.iter().enumerate() {
            place[c] = p;
        }
        let placed_blocks: Vec<kinetik_core::ColumnBlock> = blocks
            .iter()
            .map(|b| {
                let mut columns: Vec<usize> = b.columns.iter().map(|&c| place[c]).collect();
                columns.sort_unstable();
                kinetik_core::ColumnBlock { rows: b.rows, columns }
            })
            .collect();
        let reordered = crate::linalg::Envelope::from_blocks(n, &placed_blocks);
        let reorder = reordered.size() < envelope.size();
        if reorder {
            envelope = reordered;
        }
        if 2 * envelope.size() <= n * (n + 1) / 2 {
            ne.envelope = envelope;
            ne.blocks_seen = fingerprint(blocks);
            if reorder {
                ne.place = place;
                ne.order = order;
                ne.placed = DVector::zeros(n);
            }
        }
        ne
    }

    /// Whether `JᵀJ`, `Jᵀr` and the factorisation use the rows' column blocks (see
    /// [`RowStructure::column_blocks`](kinetik_core::RowStructure::column_blocks)).
    pub fn uses_column_blocks(&self) -> bool {
        !self.envelope.is_empty()
    }

    /// Whether the envelope factorisation runs in its own parameter order, the columns shared
    /// by the most row blocks last (docs/design.md, "Sparse normal equations").
    pub fn reorders(&self) -> bool {
        !self.place.is_empty()
    }

    /// Whether the last [`solve_in_box`](Self::solve_in_box) pinned a parameter onto a bound.
    pub fn pinned_any(&self) -> bool {
        self.pinned_any
    }

    /// Whether the dual form reads its right side from `g` (the Woodbury form), not from `r`.
    pub fn dual_reads_g(&self) -> bool {
        self.woodbury()
    }

    /// Whether the Woodbury form (diagonal blocks present) is the dual form of these buffers.
    fn woodbury(&self) -> bool {
        !self.ediag.is_empty()
    }

    /// Whether the dual form is available and cheaper: fewer than half as many residuals as
    /// parameters (the threshold measured in docs/design.md, "Dual form").
    pub fn dual_pays(&self) -> bool {
        let m = if self.woodbury() { self.dense_rows.len() } else { self.y.len() };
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
        if one_dense_block(structure, m) && gradient_fixed(js, rs, m, g) {
            return;
        }
        match g.len() {
            1 => gradient_by_rows(js, rs, m, 1, structure, g),
            2 => gradient_by_rows(js, rs, m, 2, structure, g),
            3 => gradient_by_rows(js, rs, m, 3, structure, g),
            4 => gradient_by_rows(js, rs, m, 4, structure, g),
            5 => gradient_by_rows(js, rs, m, 5, structure, g),
            6 => gradient_by_rows(js, rs, m, 6, structure, g),
            7 => gradient_by_rows(js, rs, m, 7, structure, g),
            8 => gradient_by_rows(js, rs, m, 8, structure, g),
            _ if self.uses_column_blocks() => self.gradient_by_blocks(ws),
            _ => self.gradient_by_columns(ws),
        }
    }

    /// `g = Jᵀr` over each dense block's own columns, plus the diagonal blocks.
    fn gradient_by_blocks(&mut self, ws: &Workspace) {
        let (j, r) = (ws.jacobian(), ws.residual());
        let m = j.nrows();
        let (js, rs) = (j.as_slice(), r.as_slice());
        let g = self.g.as_mut_slice();
        g.fill(0.0);
        let blocks = ws.structure().column_blocks().unwrap_or_default();
        for b in blocks {
            let (s, e) = b.rows;
            let r = &rs[s..e];
            if let Ok(r6) = <&[f64; 6]>::try_from(r) {
                // A pose goal's 6 rows as a constant, as in `block_products`.
                for &i in &b.columns {
                    let c: &[f64; 6] = js[i * m + s..i * m + e].try_into().expect("6 rows");
                    let mut v = 0.0;
                    for (p, q) in c.iter().zip(r6) {
                        v += p * q;
                    }
                    g[i] += v;
                }
            } else {
                for &i in &b.columns {
                    g[i] += dot(&js[i * m + s..i * m + e], r);
                }
            }
        }
        for &d in ws.structure().diagonal_blocks() {
            for (i, gi) in g.iter_mut().enumerate() {
                *gi += js[d + i + i * m] * rs[d + i];
            }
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
        // (faster than column dot products: docs/design.md, "Cost of an iteration").
        let (js, a, st) = (ws.jacobian().as_slice(), self.a.as_mut_slice(), ws.structure());
        if one_dense_block(st, m) && hessian_fixed(js, m, n, a) {
            return;
        }
        match n {
            1 => hessian_by_rows(js, m, 1, st, a),
            2 => hessian_by_rows(js, m, 2, st, a),
            3 => hessian_by_rows(js, m, 3, st, a),
            4 => hessian_by_rows(js, m, 4, st, a),
            5 => hessian_by_rows(js, m, 5, st, a),
            6 => hessian_by_rows(js, m, 6, st, a),
            7 => hessian_by_rows(js, m, 7, st, a),
            8 => hessian_by_rows(js, m, 8, st, a),
            _ if self.uses_column_blocks() => self.hessian_by_blocks(ws),
            _ => self.hessian_by_columns(ws),
        }
    }

    /// `A = JᵀJ` as the sum of each dense block's product over its own columns (a humanoid's
    /// limbs share only the trunk's columns), plus the diagonal blocks; then mirrored. Only the
    /// blocks' entries and the diagonal are written: the others are zero from the buffers'
    /// creation on (and clearing all n² entries was a quarter of this on the G1-like humanoid).
    fn hessian_by_blocks(&mut self, ws: &Workspace) {
        let j = ws.jacobian();
        let (m, n) = (j.nrows(), j.ncols());
        let js = j.as_slice();
        let blocks = ws.structure().column_blocks().unwrap_or_default();
        debug_assert_eq!(fingerprint(blocks), self.blocks_seen, "a workspace of another layout than these buffers'");
        let a = self.a.as_mut_slice();
        for b in blocks {
            for (x, &i) in b.columns.iter().enumerate() {
                for &k in &b.columns[x..] {
                    a[i + k * n] = 0.0;
                }
            }
        }
        for i in 0..n {
            a[i + i * n] = 0.0;
        }
        for b in blocks {
            let (s, e) = b.rows;
            // A goal's 3 or 6 rows as a constant: each product unrolls.
            match e - s {
                6 => block_products::<6>(js, m, n, s, &b.columns, a),
                3 => block_products::<3>(js, m, n, s, &b.columns, a),
                _ => {
                    for (x, &i) in b.columns.iter().enumerate() {
                        let ci = &js[i * m + s..i * m + e];
                        for &k in &b.columns[x..] {
                            // Upper triangle: A[i][k], i ≤ k, column-major.
                            a[i + k * n] += dot(ci, &js[k * m + s..k * m + e]);
                        }
                    }
                }
            }
        }
        for &d in ws.structure().diagonal_blocks() {
            for i in 0..n {
                let x = js[d + i + i * m];
                a[i + i * n] += x * x;
            }
        }
        // Mirror the blocks' entries only: the rest of A is zero on both sides.
        for b in blocks {
            for (x, &i) in b.columns.iter().enumerate() {
                for &k in &b.columns[x + 1..] {
                    a[k + i * n] = a[i + k * n];
                }
            }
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
        if self.woodbury() {
            // E's part that does not depend on λ: the diagonal blocks' squares per column.
            let js = j.as_slice();
            for (i, e) in self.ediag.iter_mut().enumerate() {
                *e = ws.structure().diagonal_blocks().iter().map(|&d| js[i * m + d + i].powi(2)).sum();
            }
            return;
        }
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
    ///
    /// With diagonal blocks (regularisers and priors on θ, one row per parameter) J has more rows
    /// than parameters, but `JᵀJ = GᵀG + Δ` with G the m_d dense rows and Δ diagonal, so the
    /// damped system `(G_FᵀG_F + E) s_F = b`, `E = Δ + λI`, `b = −g_F − G_FᵀG_P s_P`, is solved
    /// by the Woodbury identity: `s_F = z − E⁻¹G_Fᵀ y`, `z = E⁻¹b`,
    /// `(I + G_F E⁻¹ G_Fᵀ) y = G_F z`, an m_d×m_d system (a retargeted 72-parameter clip with
    /// two pins: 6 × 6 instead of 72 × 72). It needs E > 0 on every free column; where a column
    /// has no diagonal row and λ = 0 it returns `false` for the primal fallback.
    pub fn solve_dual(&mut self, ws: &Workspace, lambda: f64, rel_tol: f64) -> bool {
        if self.woodbury() {
            return self.solve_woodbury(ws, lambda, rel_tol);
        }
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
        set_step(&mut self.step, &self.active, &self.pinned, &self.pinned_step, |c| dot(&js[c * m..(c + 1) * m], ys));
        true
    }

    /// `max diag(JᵀJ)`, the largest squared column norm of J, without forming JᵀJ: after
    /// [`assemble_dual`](Self::assemble_dual), over the dense rows plus the diagonal blocks'
    /// squares in the Woodbury form (m_d·n products instead of m·n: a third of a retarget's
    /// time went to summing the diagonal rows' zeros).
    pub fn max_column_norm2(&self, ws: &Workspace) -> f64 {
        let j = ws.jacobian();
        let m = j.nrows();
        let js = j.as_slice();
        if self.woodbury() {
            let dense = |c: usize| self.dense_rows.iter().map(|&r| js[c * m + r].powi(2)).sum::<f64>();
            (0..j.ncols()).map(|c| self.ediag[c] + if self.touches[c] { dense(c) } else { 0.0 }).fold(0.0, f64::max)
        } else {
            js.chunks(m.max(1)).map(|c| c.iter().map(|x| x * x).sum::<f64>()).fold(0.0, f64::max)
        }
    }

    fn solve_woodbury(&mut self, ws: &Workspace, lambda: f64, rel_tol: f64) -> bool {
        let j = ws.jacobian();
        let (m, n) = (j.nrows(), j.ncols());
        let js = j.as_slice();
        let md = self.dense_rows.len();
        let (rows, dense_cols, touches) = (&self.dense_rows, &self.dense_cols, &self.touches);
        let fixed = |c: usize| self.active[c] || self.pinned[c];
        // G_P s_P over the dense rows (the pinned moves' effect), in yw for now. Only the
        // columns the dense rows touch contribute here and to K, w and G_Fᵀy below; the others
        // are zero there, and their step is z alone.
        let gp = self.yw.as_mut_slice();
        gp.fill(0.0);
        for &c in dense_cols.iter().filter(|&&c| self.pinned[c]) {
            for (v, &r) in gp.iter_mut().zip(rows) {
                *v += js[c * m + r] * self.pinned_step[c];
            }
        }
        // z = E⁻¹ b over the free columns.
        for c in 0..n {
            if fixed(c) {
                self.zw[c] = 0.0;
                continue;
            }
            let e = self.ediag[c] + lambda;
            if !(e > 0.0 && e.is_finite()) {
                return false;
            }
            let mut b = -self.g[c];
            if touches[c] {
                let col = &js[c * m..(c + 1) * m];
                for (v, &r) in gp.iter().zip(rows) {
                    b -= col[r] * v;
                }
            }
            self.zw[c] = b / e;
        }
        // K = I + G_F E⁻¹ G_Fᵀ (lower triangle) and w = G_F z, into kw and yw.
        let k = self.kw.as_mut_slice();
        k.fill(0.0);
        let w = self.yw.as_mut_slice();
        w.fill(0.0);
        for &c in dense_cols.iter().filter(|&&c| !fixed(c)) {
            let col = &js[c * m..(c + 1) * m];
            let inv = 1.0 / (self.ediag[c] + lambda);
            for (b, &rb) in rows.iter().enumerate() {
                let cb = col[rb];
                w[b] += cb * self.zw[c];
                if cb == 0.0 {
                    continue;
                }
                let t = inv * cb;
                for (a, &ra) in rows.iter().enumerate().skip(b) {
                    k[a + b * md] += col[ra] * t;
                }
            }
        }
        for b in 0..md {
            k[b + b * md] += 1.0;
            for a in b + 1..md {
                k[b + a * md] = k[a + b * md];
            }
        }
        if !cholesky_solve(&mut self.kw, &mut self.yw, rel_tol) {
            return false;
        }
        let (y, zw, ediag) = (self.yw.as_slice(), &self.zw, &self.ediag);
        set_step(&mut self.step, &self.active, &self.pinned, &self.pinned_step, |c| {
            if !touches[c] {
                return zw[c];
            }
            let col = &js[c * m..(c + 1) * m];
            let gy: f64 = rows.iter().zip(y).map(|(&r, yv)| col[r] * yv).sum();
            zw[c] - gy / (ediag[c] + lambda)
        });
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

/// The step of a dual-form solve: pinned parameters move by their fixed step, active ones stay,
/// free ones take `free(c)`.
#[inline]
fn set_step(
    step: &mut DVector<f64>,
    active: &[bool],
    pinned: &[bool],
    pinned_step: &[f64],
    free: impl Fn(usize) -> f64,
) {
    for (c, s) in step.iter_mut().enumerate() {
        *s = if pinned[c] {
            pinned_step[c]
        } else if active[c] {
            0.0
        } else {
            free(c)
        };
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

/// `a = JᵀJ` (n×n, column-major) for n ≤ 8 from the column-major m×n `js`: a sum of rank-one
/// updates over the dense rows (upper triangle, then mirrored) plus the diagonal blocks.
#[inline(always)]
fn hessian_by_rows(js: &[f64], m: usize, n: usize, st: &kinetik_core::RowStructure, a: &mut [f64]) {
    let (js, a) = (&js[..m * n], &mut a[..n * n]);
    a.fill(0.0);
    let mut row = [0.0f64; 8];
    for &(s, e) in st.dense_ranges() {
        for r in s..e {
            for (i, x) in row[..n].iter_mut().enumerate() {
                *x = js[r + i * m];
            }
            // A zero row adds nothing (exactly): most of a clearance term's rows, which are
            // zero for the pairs clear of the margin.
            if row[..n].iter().all(|&x| x == 0.0) {
                continue;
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

/// Adds one block's `J_bᵀ J_b` (its `R` rows from `s`, its columns `cols`) to the upper
/// triangle of `a`.
#[inline(always)]
fn block_products<const R: usize>(js: &[f64], m: usize, n: usize, s: usize, cols: &[usize], a: &mut [f64]) {
    let col = |i: usize| -> &[f64; R] { js[i * m + s..i * m + s + R].try_into().expect("R rows") };
    for (x, &i) in cols.iter().enumerate() {
        let ci = col(i);
        for &k in &cols[x..] {
            let mut v = 0.0;
            for (p, q) in ci.iter().zip(col(k)) {
                v += p * q;
            }
            a[i + k * n] += v;
        }
    }
}

/// Whether the m rows are one dense block (no diagonal blocks): a single goal, the arm's case.
#[inline]
fn one_dense_block(st: &kinetik_core::RowStructure, m: usize) -> bool {
    st.diagonal_blocks().is_empty() && st.dense_ranges() == [(0, m)]
}

/// `A = JᵀJ` with both sizes constants, for one position (3 rows) or pose (6 rows) goal and up
/// to 8 parameters: each entry a column dot product the compiler unrolls and vectorises.
/// Returns `false` (nothing written) for other sizes.
#[inline]
fn hessian_fixed(js: &[f64], m: usize, n: usize, a: &mut [f64]) -> bool {
    macro_rules! dispatch {
        ($($m:literal, $n:literal);*) => {
            match (m, n) {
                $(($m, $n) => gram::<$m, $n>(js, a),)*
                _ => return false,
            }
        };
    }
    dispatch!(3, 1; 3, 2; 3, 3; 3, 4; 3, 5; 3, 6; 3, 7; 3, 8; 6, 1; 6, 2; 6, 3; 6, 4; 6, 5; 6, 6; 6, 7; 6, 8);
    true
}

#[inline(always)]
fn gram<const M: usize, const N: usize>(js: &[f64], a: &mut [f64]) {
    let (cols, _) = js[..M * N].as_chunks::<M>();
    let cols: &[[f64; M]; N] = cols.try_into().expect("N columns");
    let (a, _) = a[..N * N].as_chunks_mut::<N>();
    let a: &mut [[f64; N]; N] = a.try_into().expect("N columns");
    for k in 0..N {
        for i in 0..=k {
            let mut s = 0.0;
            for (x, y) in cols[i].iter().zip(&cols[k]) {
                s += x * y;
            }
            a[k][i] = s;
            a[i][k] = s;
        }
    }
}

/// `g = Jᵀr` with both sizes constants, as [`hessian_fixed`].
#[inline]
fn gradient_fixed(js: &[f64], rs: &[f64], m: usize, g: &mut [f64]) -> bool {
    macro_rules! dispatch {
        ($($m:literal, $n:literal);*) => {
            match (m, g.len()) {
                $(($m, $n) => gradient_of::<$m, $n>(js, rs, g),)*
                _ => return false,
            }
        };
    }
    dispatch!(3, 1; 3, 2; 3, 3; 3, 4; 3, 5; 3, 6; 3, 7; 3, 8; 6, 1; 6, 2; 6, 3; 6, 4; 6, 5; 6, 6; 6, 7; 6, 8);
    true
}

#[inline(always)]
fn gradient_of<const M: usize, const N: usize>(js: &[f64], rs: &[f64], g: &mut [f64]) {
    let (cols, _) = js[..M * N].as_chunks::<M>();
    let r: &[f64; M] = rs[..M].try_into().expect("M rows");
    for (gi, c) in g[..N].iter_mut().zip(cols) {
        let mut s = 0.0;
        for (x, y) in c.iter().zip(r) {
            s += x * y;
        }
        *gi = s;
    }
}

/// `g = Jᵀr` for n ≤ 8, like [`hessian_by_rows`]: row by row over the dense rows, then the
/// diagonal blocks.
#[inline(always)]
fn gradient_by_rows(js: &[f64], rs: &[f64], m: usize, n: usize, st: &kinetik_core::RowStructure, g: &mut [f64]) {
    let (js, rs, g) = (&js[..m * n], &rs[..m], &mut g[..n]);
    let mut acc = [0.0f64; 8]; // registers, as in `hessian_by_rows`
    for &(s, e) in st.dense_ranges() {
        for r in s..e {
            let x = rs[r];
            for (i, gi) in acc[..n].iter_mut().enumerate() {
                *gi += js[r + i * m] * x;
            }
        }
    }
    g.copy_from_slice(&acc[..n]);
    for &d in st.diagonal_blocks() {
        for (i, gi) in g.iter_mut().enumerate() {
            *gi += js[d + i + i * m] * rs[d + i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinetik_core::nalgebra::{Isometry3, Point3};
    use kinetik_core::sampling::SplitMix64;
    use kinetik_core::{Goal, LinkId, Problem, rigs};

    /// The dual step equals the primal step (independent: the primal solves (JᵀJ + λI) s = −Jᵀr
    /// directly), with and without active parameters, on a 9-parameter chain with 3, 6 and 9
    /// goal rows at random configurations.
    #[test]
    fn dual_and_primal_steps_agree() {
        let rig = rigs::serial_chain(9, 0.1, false).unwrap();
        let mut rng = SplitMix64::new(3);
        for goals in 1..=3usize {
            let mut p = Problem::new(rig.clone());
            for g in 0..goals {
                let link = LinkId::new(rig.link_count() - 1 - 2 * g);
                match g {
                    1 => p.add_goal(Goal::pose(link, Isometry3::translation(0.1, 0.2, 0.3))).unwrap(),
                    _ => p.add_goal(Goal::position(link, Point3::new(0.3, -0.2, 0.4))).unwrap(),
                };
            }
            let m = p.residual_dim();
            let mut ws = p.workspace();
            for lambda in [1e-6, 1e-2, 1.0] {
                for with_active in [false, true] {
                    let q: Vec<f64> = (0..9).map(|_| rng.uniform(-2.0, 2.0)).collect();
                    p.evaluate(&q, &mut ws, true).unwrap();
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
