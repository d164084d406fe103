//! Small dense linear algebra for solvers, in place and allocation-free.
//!
//! nalgebra's `Cholesky` consumes its matrix and drops it on failure, which forces an allocation
//! per factorisation in a solver loop; and it is not rank-revealing. The pivoted Cholesky below
//! works in caller-owned buffers and handles the positive *semi*-definite `JᵀJ` of a singular
//! pose, which is exactly when Gauss-Newton needs care.

use kinetik_core::nalgebra::{DMatrix, DVector};

/// Solves `A x = b` for a symmetric positive semi-definite `A` by Cholesky with diagonal
/// pivoting, overwriting `a` with the factor and `b` with `x`. Returns the numerical rank.
///
/// At step k the largest remaining diagonal is pivoted to the front; the factorisation stops
/// when it falls below `rel_tol · max diag(A)` (or is not positive). With rank r < n, the
/// returned x is a *basic* solution: the r pivot unknowns solve their block exactly and the
/// others are 0. When `b` lies in the range of A — as `Jᵀr` always lies in the range of `JᵀJ` —
/// that x solves `A x = b` exactly, so it is a Gauss-Newton step even at a singular pose; and
/// `bᵀx = x₁ᵀA₁₁x₁ > 0`, so `−x` (for `b = −g`, `x`) is a descent direction.
/// `perm` (length n) is scratch.
pub fn pivoted_cholesky_solve(a: &mut DMatrix<f64>, b: &mut DVector<f64>, perm: &mut [usize], rel_tol: f64) -> usize {
    let n = a.nrows();
    debug_assert!(a.ncols() == n && b.len() == n && perm.len() == n);
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    let max_diag = (0..n).map(|i| a[(i, i)]).fold(0.0f64, f64::max);
    let floor = rel_tol * max_diag;
    let mut rank = n;
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[(i, i)] > a[(p, p)] {
                p = i;
            }
        }
        let d = a[(p, p)];
        if d.is_nan() || d <= floor || d <= 0.0 {
            rank = k;
            break;
        }
        if p != k {
            a.swap_rows(k, p);
            a.swap_columns(k, p);
            perm.swap(k, p);
        }
        let l = d.sqrt();
        a[(k, k)] = l;
        for i in k + 1..n {
            a[(i, k)] /= l;
            a[(k, i)] = a[(i, k)];
        }
        // Keep the whole trailing block symmetric: later pivots swap rows *and* columns.
        for j in k + 1..n {
            let ljk = a[(j, k)];
            for i in k + 1..n {
                a[(i, j)] -= a[(i, k)] * ljk;
            }
        }
    }
    // Permute b into pivot order, in place.
    permute_forward(b, perm);
    // L₁₁ z = b̃₁ (forward), L₁₁ᵀ x̃₁ = z (backward), x̃₂ = 0.
    for i in 0..rank {
        let mut s = b[i];
        for k in 0..i {
            s -= a[(i, k)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    for i in rank..n {
        b[i] = 0.0;
    }
    for i in (0..rank).rev() {
        let mut s = b[i];
        for k in i + 1..rank {
            s -= a[(k, i)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    permute_backward(b, perm);
    rank
}

/// `b ← (b[perm[0]], b[perm[1]], …)` in place, O(n²) worst case but no allocation (n is small).
fn permute_forward(b: &mut DVector<f64>, perm: &[usize]) {
    // Follow each cycle of the permutation once; a position is the start of its cycle when no
    // smaller index is on the same cycle.
    let n = perm.len();
    for start in 0..n {
        let mut j = perm[start];
        while j > start {
            j = perm[j];
        }
        if j < start {
            continue;
        }
        let first = b[start];
        let mut i = start;
        loop {
            let next = perm[i];
            if next == start {
                b[i] = first;
                break;
            }
            b[i] = b[next];
            i = next;
        }
    }
}

/// Inverse of [`permute_forward`]: `x[perm[i]] ← b[i]`.
fn permute_backward(b: &mut DVector<f64>, perm: &[usize]) {
    let n = perm.len();
    for start in 0..n {
        let mut j = perm[start];
        while j > start {
            j = perm[j];
        }
        if j < start {
            continue;
        }
        // Walk the cycle backwards: value at i goes to perm[i].
        let mut carry = b[start];
        let mut i = perm[start];
        loop {
            let tmp = b[i];
            b[i] = carry;
            if i == start {
                break;
            }
            carry = tmp;
            i = perm[i];
        }
    }
}

/// Solves `A x = b` for a symmetric positive definite `A` by the square-root-free Cholesky
/// factorisation `A = Uᵀ D U` (U unit upper triangular, D diagonal), in place: `a` becomes U in
/// its strict upper triangle with `1/D[j]` on the diagonal, `b` becomes x; `A` is read from its
/// upper triangle. Returns `false`, leaving `a` and `b` unusable, as soon as a pivot `D[j]` is
/// not above `rel_tol · max diag(A)`: the matrix is then (numerically) not positive definite and
/// the caller falls back to [`pivoted_cholesky_solve`] on a fresh copy. This is the fast path:
/// no pivot search and no row swaps, on the raw column-major storage.
///
/// `D[j]` equals the square of the plain Cholesky pivot, so the test is the same one. Leaving
/// out the square root shortens the factorisation's critical path, and the one division per
/// column overlaps the next row's products: row j of `D U` is formed before `1/D[j]` is needed.
pub fn cholesky_solve(a: &mut DMatrix<f64>, b: &mut DVector<f64>, rel_tol: f64) -> bool {
    let n = a.nrows();
    debug_assert!(a.ncols() == n && b.len() == n);
    let (h, x) = (a.as_mut_slice(), b.as_mut_slice());
    // Up to 8 parameters, n is passed as a constant, so every loop is unrolled: measured 65 ns
    // against 107 ns for the Panda's 7×7 (the loops' short, varying trip counts dominated).
    match n {
        1 => ldl_small(h, x, 1, rel_tol),
        2 => ldl_small(h, x, 2, rel_tol),
        3 => ldl_small(h, x, 3, rel_tol),
        4 => ldl_small(h, x, 4, rel_tol),
        5 => ldl_small(h, x, 5, rel_tol),
        6 => ldl_small(h, x, 6, rel_tol),
        7 => ldl_small(h, x, 7, rel_tol),
        8 => ldl_small(h, x, 8, rel_tol),
        _ => ldl_large(h, x, n, rel_tol),
    }
}

/// The envelope of a symmetric matrix: column j is zero above row `first[j]`. Also lists, for
/// each column j, the later columns whose envelope reaches row j (row j's entries right of the
/// diagonal), so that forming a system within the envelope writes no entry outside it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Envelope {
    first: Vec<usize>,
    /// Columns i > j with `first[i] ≤ j`, for column j at `reach[start[j]..start[j + 1]]`.
    start: Vec<usize>,
    reach: Vec<usize>,
}

impl Envelope {
    /// The envelope with first rows `first` (`first[j] ≤ j`).
    pub fn new(first: Vec<usize>) -> Self {
        let n = first.len();
        let (mut start, mut reach) = (Vec::with_capacity(n + 1), Vec::new());
        for j in 0..n {
            start.push(reach.len());
            reach.extend((j + 1..n).filter(|&i| first[i] <= j));
        }
        start.push(reach.len());
        Envelope { first, start, reach }
    }

    /// The envelope of `Σ_b J_bᵀ J_b` (plus anything diagonal) for row blocks with the given
    /// columns over n parameters: column j reaches up to the smallest column sharing a block
    /// with it.
    pub fn from_blocks(n: usize, blocks: &[kinetik_core::ColumnBlock]) -> Self {
        let mut first: Vec<usize> = (0..n).collect();
        for b in blocks {
            if let Some(&lo) = b.columns.first() {
                for &c in &b.columns {
                    first[c] = first[c].min(lo);
                }
            }
        }
        Envelope::new(first)
    }

    /// The first row of column j's envelope.
    pub(crate) fn first(&self, j: usize) -> usize {
        self.first[j]
    }

    /// The later columns whose envelope reaches row j (row j's entries right of the diagonal).
    pub(crate) fn reach(&self, j: usize) -> &[usize] {
        &self.reach[self.start[j]..self.start[j + 1]]
    }

    /// Entries of the upper triangle inside the envelope.
    pub fn size(&self) -> usize {
        self.first.iter().enumerate().map(|(j, f)| j - f + 1).sum()
    }

    /// Number of columns (0: no envelope, dense).
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// Whether there is no envelope (the dense factorisation is used).
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }
}

/// [`cholesky_solve`] for a matrix within `envelope`: the factor keeps the envelope (George and
/// Liu, *Computer Solution of Large Sparse Positive Definite Systems*, ch. 4), so the products
/// skip the rows outside it and the columns it does not reach. An empty envelope, or n ≤ 8, is
/// the dense [`cholesky_solve`]. The result equals the dense one but for the order of the (zero)
/// terms left out.
pub fn cholesky_solve_envelope(a: &mut DMatrix<f64>, b: &mut DVector<f64>, envelope: &Envelope, rel_tol: f64) -> bool {
    let n = a.nrows();
    if envelope.len() != n || n <= 8 {
        return cholesky_solve(a, b, rel_tol);
    }
    let first = &envelope.first;
    let (h, x) = (a.as_mut_slice(), b.as_mut_slice());
    let max_diag = (0..n).map(|i| h[i + i * n]).fold(0.0f64, f64::max);
    let floor = rel_tol * max_diag;
    for j in 0..n {
        let fj = first[j];
        let (done, rest) = h.split_at_mut(j * n);
        let col = &mut rest[..n];
        // Column j's W[k][j] for the envelope's rows k, top down (up-looking): A[k][j] less
        // U[l][k] W[l][j] over the rows l both columns' envelopes hold.
        for k in fj + 1..j {
            let lo = first[k].max(fj);
            let (head, tail) = col.split_at_mut(k);
            tail[0] -= dot(&done[k * n + lo..k * n + k], &head[lo..k]);
        }
        if !pivot(done, col, fj, j, n, floor) {
            return false;
        }
    }
    solve_factored_envelope(h, x, n, first);
    true
}

/// [`solve_factored`] within the envelope: column i of U is zero above row `first[i]`, so the
/// forward sweep's dot products start there, and the backward sweep runs by columns
/// (`x[k] −= U[k][i]·x[i]` for the envelope's rows k of column i, contiguous) instead of along
/// the rows of U, which are strided and mostly zero.
#[inline]
fn solve_factored_envelope(h: &[f64], x: &mut [f64], n: usize, first: &[usize]) {
    for i in 0..n {
        let f = first[i];
        let s = dot(&h[i * n + f..i * n + i], &x[f..i]);
        x[i] -= s;
    }
    for (i, xi) in x.iter_mut().enumerate() {
        *xi *= h[i + i * n];
    }
    for i in (0..n).rev() {
        let (f, xi) = (first[i], x[i]);
        for (xk, u) in x[f..i].iter_mut().zip(&h[i * n + f..i * n + i]) {
            *xk -= u * xi;
        }
    }
}

/// Step j of the column LDLᵀ: scales column j's entries `W[k][j]` (rows `from..j`; those above
/// are zero) to `U[k][j]` with the `1/D[k]` on `done`'s diagonal, and stores `1/D[j]`. `false`
/// if the pivot `D[j]` is not above `floor` (or NaN).
#[inline(always)]
fn pivot(done: &[f64], col_j: &mut [f64], from: usize, j: usize, n: usize, floor: f64) -> bool {
    let mut s = 0.0;
    for k in from..j {
        let w = col_j[k];
        let u = w * done[k + k * n]; // 1/D[k]
        s += u * w;
        col_j[k] = u;
    }
    let d = col_j[j] - s;
    if d.is_nan() || d <= floor || d <= 0.0 {
        return false;
    }
    col_j[j] = 1.0 / d;
    true
}

/// [`cholesky_solve`] for small n, in plain index loops that unroll once `n` is a constant.
#[inline(always)]
fn ldl_small(h: &mut [f64], x: &mut [f64], n: usize, rel_tol: f64) -> bool {
    let (h, x) = (&mut h[..n * n], &mut x[..n]);
    let max_diag = (0..n).map(|i| h[i + i * n]).fold(0.0f64, f64::max);
    let floor = rel_tol * max_diag;
    for j in 0..n {
        // Column j holds W[k][j] = D[k]·U[k][j] for k < j: scale it to U, and D[j] follows.
        let mut s = 0.0;
        for k in 0..j {
            let w = h[k + j * n];
            let u = w * h[k + k * n];
            s += u * w;
            h[k + j * n] = u;
        }
        let d = h[j + j * n] - s;
        if d.is_nan() || d <= floor || d <= 0.0 {
            return false;
        }
        h[j + j * n] = 1.0 / d;
        // Row j of D U: W[j][i] = A[j][i] − Σₖ U[k][j]·W[k][i].
        for i in j + 1..n {
            let mut t = h[j + i * n];
            for k in 0..j {
                t -= h[k + j * n] * h[k + i * n];
            }
            h[j + i * n] = t;
        }
    }
    solve_factored(h, x, n);
    true
}

/// [`cholesky_solve`] for larger n, on contiguous column slices (vectorisable dot products).
fn ldl_large(h: &mut [f64], x: &mut [f64], n: usize, rel_tol: f64) -> bool {
    // Column j of the upper triangle, `h[j·n .. j·n + j]`, is contiguous. It first receives row
    // entries W[k][j] = D[k]·U[k][j] (k < j), which step j scales to U[k][j], using that
    // D[j] = A[j][j] − Σₖ W[k][j]·U[k][j] and W[j][i] = A[j][i] − Σₖ U[k][j]·W[k][i].
    let max_diag = (0..n).map(|i| h[i + i * n]).fold(0.0f64, f64::max);
    let floor = rel_tol * max_diag;
    for j in 0..n {
        let (done, rest) = h.split_at_mut(j * n);
        if !pivot(done, &mut rest[..n], 0, j, n, floor) {
            return false;
        }
        for i in j + 1..n {
            let (cj, ci) = rest.split_at_mut((i - j) * n);
            ci[j] -= dot(&cj[..j], &ci[..j]);
        }
    }
    solve_factored(h, x, n);
    true
}

/// Solves `Uᵀ D U x = b` in place (`x` holds b), with U and `1/D` as the factorisations leave them.
#[inline(always)]
fn solve_factored(h: &[f64], x: &mut [f64], n: usize) {
    // Uᵀ z = b (forward, unit diagonal), then y = D⁻¹ z.
    for i in 0..n {
        let col = &h[i * n..i * n + i];
        let s = dot(col, &x[..i]);
        x[i] -= s;
    }
    for (i, xi) in x.iter_mut().enumerate() {
        *xi *= h[i + i * n];
    }
    // U x = y (backward, unit diagonal).
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= h[i + k * n] * x[k];
        }
        x[i] = s;
    }
}

/// `a · b` in one running sum, for the short vectors of a factorisation.
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `a · b` over the shorter length, with four independent partial sums: a single running sum
/// is one chain of dependent additions, four can overlap. For the long column products (JᵀJ
/// and Jᵀr above 8 parameters, the dual form's step).
#[inline]
pub(crate) fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut tail = 0.0;
    for (x, y) in ra.iter().zip(rb) {
        tail += x * y;
    }
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinetik_core::sampling::SplitMix64;

    /// Full rank: the solution satisfies A x = b (residual check, independent of the method).
    /// Rank deficient (A = JᵀJ with J of rank r, b = Jᵀ y): A x = b still holds exactly.
    #[test]
    fn solves_full_rank_and_rank_deficient_systems() {
        let mut seed = SplitMix64::new(7);
        for n in 1..9 {
            for rank_def in 0..n.min(3) {
                let m = n + 2;
                let r = n - rank_def;
                // J = U Vᵀ with U m×r, V n×r random: rank r.
                let u = DMatrix::from_fn(m, r, |_, _| seed.uniform(-0.5, 0.5));
                let v = DMatrix::from_fn(n, r, |_, _| seed.uniform(-0.5, 0.5));
                let j = &u * v.transpose();
                let y = DVector::from_fn(m, |_, _| seed.uniform(-0.5, 0.5));
                let a0 = j.transpose() * &j;
                let b0 = j.transpose() * &y;
                let mut a = a0.clone();
                let mut x = b0.clone();
                let mut perm = vec![0; n];
                let rank = pivoted_cholesky_solve(&mut a, &mut x, &mut perm, 1e-12);
                assert_eq!(rank, r, "n {n} rank {r}");
                let res = (&a0 * &x - &b0).amax();
                assert!(res < 1e-9 * b0.amax().max(1.0), "n {n} r {r}: residual {res}");
            }
        }
    }

    /// The fast path solves SPD systems (residual check) and refuses a singular one.
    #[test]
    fn plain_cholesky_solves_spd_and_refuses_singular() {
        let mut seed = SplitMix64::new(11);
        for n in 1..14 {
            let j = DMatrix::from_fn(n + 3, n, |_, _| seed.uniform(-0.5, 0.5));
            let a0 = j.transpose() * &j + DMatrix::identity(n, n) * 1e-3;
            let b0 = DVector::from_fn(n, |_, _| seed.uniform(-0.5, 0.5));
            let (mut a, mut x) = (a0.clone(), b0.clone());
            assert!(cholesky_solve(&mut a, &mut x, 1e-14));
            assert!((&a0 * &x - &b0).amax() < 1e-10, "n {n}");
        }
        let j = DMatrix::from_fn(4, 3, |i, _| i as f64); // rank 1
        let mut a = j.transpose() * &j;
        let mut b = DVector::from_element(3, 1.0);
        assert!(!cholesky_solve(&mut a, &mut b, 1e-12));
    }

    #[test]
    fn permutations_round_trip() {
        let perm = [3usize, 0, 4, 1, 2, 5];
        let mut b = DVector::from_vec(vec![10.0, 11.0, 12.0, 13.0, 14.0, 15.0]);
        permute_forward(&mut b, &perm);
        assert_eq!(b.as_slice(), &[13.0, 10.0, 14.0, 11.0, 12.0, 15.0]);
        permute_backward(&mut b, &perm);
        assert_eq!(b.as_slice(), &[10.0, 11.0, 12.0, 13.0, 14.0, 15.0]);
    }
}
