//! Starts from the solutions of nearby targets, for batches of independent targets.
//!
//! A batch of targets in one workspace (a shelf, a bin, a table) is solved faster when each
//! target starts from the solution of the nearest target solved before it: a nearby solution
//! is usually in the basin of a solution of the new target, and in clutter it is on a branch
//! that clears the obstacles, which a sampled restart finds only after several tries
//! (docs/design.md, "Nearest starts", has the measurements). The caller's own start is still
//! tried, right after the guesses ([`Solver::solve_with_guesses`](crate::Solver::solve_with_guesses)),
//! so a target the guesses do not suit costs a few attempts more, not its success.
//!
//! The memory is bounded (the oldest entry gives way when it is full) and allocates nothing
//! after [`NearestSolutions::new`]; the search is a linear scan, cheap next to a solve at the
//! sizes the CLI and Python use.

use kinetik_core::nalgebra::Isometry3;

/// How many metres one radian of a goal's rotation counts as, when comparing targets.
pub const ROTATION_LENGTH: f64 = 0.1;

/// Solutions of earlier targets, searched by the distance between targets.
///
/// Two targets' distance is Σ over goals of ‖Δp‖² + L²·16 sin²(θ/4), θ the angle between the
/// goals' rotations (≈ ‖Δp‖² + L²θ² for small θ; computed from the quaternions' dot product
/// without a trigonometric call), L = [`ROTATION_LENGTH`], or 0 for position goals.
#[derive(Debug, Clone)]
pub struct NearestSolutions {
    goals: usize,
    dof: usize,
    capacity: usize,
    rotation_length: f64,
    /// Per goal, per component (x, y, z, qw, qx, qy, qz), per entry: a column of `capacity`
    /// values for each of the `7 · goals` components, so the scan runs down columns (and the
    /// compiler can vectorise it).
    poses: Vec<f64>,
    /// Per entry: the solution.
    qs: Vec<f64>,
    len: usize,
    /// The slot the next entry overwrites once full (the oldest).
    next: usize,
}

impl NearestSolutions {
    /// Room for `capacity` solutions of `dof` parameters to problems of `goals` goals; rotations
    /// count when `with_rotation` (pose goals).
    pub fn new(goals: usize, dof: usize, capacity: usize, with_rotation: bool) -> Self {
        let capacity = capacity.max(1);
        NearestSolutions {
            goals,
            dof,
            capacity,
            rotation_length: if with_rotation { ROTATION_LENGTH } else { 0.0 },
            poses: vec![0.0; capacity * goals * 7],
            qs: vec![0.0; capacity * dof],
            len: 0,
            next: 0,
        }
    }

    /// Forgets every solution (a new block of targets).
    pub fn clear(&mut self) {
        self.len = 0;
        self.next = 0;
    }

    /// How many solutions it holds.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Keeps `q` as the solution for `targets` (one per goal). Ignored when the lengths do not
    /// match the memory's, or a value of either is not finite (so a bad row never becomes a
    /// start, and no distance is NaN).
    pub fn remember(&mut self, targets: &[Isometry3<f64>], q: &[f64]) {
        let finite = |t: &Isometry3<f64>| {
            let r = t.rotation.quaternion();
            t.translation.vector.iter().chain([r.w, r.i, r.j, r.k].iter()).all(|x| x.is_finite())
        };
        if targets.len() != self.goals
            || q.len() != self.dof
            || !q.iter().all(|x| x.is_finite())
            || !targets.iter().all(finite)
        {
            return;
        }
        let k = self.next;
        for (g, t) in targets.iter().enumerate() {
            let r = t.rotation.quaternion();
            let values = [t.translation.x, t.translation.y, t.translation.z, r.w, r.i, r.j, r.k];
            for (c, v) in values.into_iter().enumerate() {
                self.poses[(g * 7 + c) * self.capacity + k] = v;
            }
        }
        self.qs[k * self.dof..][..self.dof].copy_from_slice(q);
        self.next = (k + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
    }

    /// The remembered solution whose targets lie nearest `targets`, if any.
    pub fn nearest(&self, targets: &[Isometry3<f64>]) -> Option<&[f64]> {
        let mut one = [&[][..]; 1];
        let n = self.nearest_into(targets, &mut one);
        (n == 1).then_some(one[0])
    }

    /// The remembered solutions whose targets lie nearest `targets`, nearest first, into `out`
    /// (as many as fit, up to 8); returns how many were written.
    pub fn nearest_into<'a>(&'a self, targets: &[Isometry3<f64>], out: &mut [&'a [f64]]) -> usize {
        const K: usize = 8;
        if targets.len() != self.goals || out.is_empty() {
            return 0;
        }
        let want = out.len().min(K);
        let l2 = 16.0 * self.rotation_length * self.rotation_length;
        // The `want` best so far, sorted by distance (insertion into a short array).
        let mut best = [(f64::INFINITY, 0usize); K];
        let mut found = 0;
        let mut consider = |k: usize, d: f64| {
            if found < want || d < best[want - 1].0 {
                let mut i = found.min(want - 1);
                while i > 0 && best[i - 1].0 > d {
                    best[i] = best[i - 1];
                    i -= 1;
                }
                best[i] = (d, k);
                found = (found + 1).min(want);
            }
        };
        // The distances of a chunk of entries, a goal at a time (the sum over goals in goal
        // order, each goal's share in one expression, as the docs' formula reads). For unit
        // quaternions |⟨q, q'⟩| = cos(θ/2), and 1 − cos(θ/2) = 2 sin²(θ/4): 16 sin²(θ/4) is
        // 8(1 − |⟨q, q'⟩|).
        const CHUNK: usize = 64;
        let mut d = [0.0f64; CHUNK];
        let column =
            |g: usize, c: usize, start: usize, m: usize| &self.poses[(g * 7 + c) * self.capacity + start..][..m];
        let mut start = 0;
        while start < self.len {
            let m = CHUNK.min(self.len - start);
            let d = &mut d[..m];
            d.fill(0.0);
            for (g, t) in targets.iter().enumerate() {
                let r = t.rotation.quaternion();
                let (tx, ty, tz) = (t.translation.x, t.translation.y, t.translation.z);
                let [x, y, z, w, i, j, k] = std::array::from_fn(|c| column(g, c, start, m));
                for e in 0..m {
                    let (dx, dy, dz) = (tx - x[e], ty - y[e], tz - z[e]);
                    let c = (r.w * w[e] + r.i * i[e] + r.j * j[e] + r.k * k[e]).abs().min(1.0);
                    d[e] += dx * dx + dy * dy + dz * dz + l2 * 0.5 * (1.0 - c);
                }
            }
            for (e, &de) in d.iter().enumerate() {
                consider(start + e, de);
            }
            start += m;
        }
        for (o, &(_, k)) in out.iter_mut().zip(&best[..found]) {
            *o = &self.qs[k * self.dof..][..self.dof];
        }
        found
    }
}

/// `map_nearest` searches the earlier rows of a block this long: blocks, not the whole batch,
/// so that the results do not depend on how many threads share the blocks out.
pub const BLOCK: usize = 256;

/// How many nearest solutions `map_nearest` offers a row.
pub const GUESSES: usize = 3;

/// The starts a row is given by `map_nearest`.
#[derive(Debug, Clone, Copy)]
pub struct Guess<'a> {
    starts: [&'a [f64]; GUESSES],
    len: usize,
    /// How long the search took (part of the row's solve time).
    pub search: std::time::Duration,
}

impl<'a> Guess<'a> {
    /// The solutions of the nearest earlier targets of the block that succeeded, nearest first
    /// (fewer than [`GUESSES`] near a block's start, none for its first row).
    pub fn starts(&self) -> &[&'a [f64]] {
        &self.starts[..self.len]
    }
}

/// Solves every row of `targets` (one isometry per goal) on `threads` threads, each row given
/// the solutions of the [`GUESSES`] nearest earlier rows of its [`BLOCK`] that succeeded, as a
/// [`Guess`]. `init` makes each
/// thread's state, `solve` solves row `i` from its guess, and `solved` returns a row's solution
/// if it succeeded (only those are remembered). Results are in row order, the same on any
/// number of threads; the first error (in row order) is returned instead. A batch of at most
/// one block runs on one thread whatever `threads` says: its rows depend on each other.
#[cfg(feature = "parallel")]
pub fn map_nearest<S, R: Send, E: Send>(
    targets: &[Vec<Isometry3<f64>>],
    dof: usize,
    with_rotation: bool,
    threads: usize,
    init: impl Fn() -> S + Sync,
    solve: impl Fn(&mut S, usize, Guess<'_>) -> Result<R, E> + Sync,
    solved: impl Fn(&R) -> Option<&[f64]> + Sync,
) -> Result<Vec<R>, E> {
    let goals = targets.first().map_or(0, Vec::len);
    let blocks: Vec<std::ops::Range<usize>> =
        (0..targets.len()).step_by(BLOCK).map(|lo| lo..(lo + BLOCK).min(targets.len())).collect();
    let per_block = crate::batch::map_chunks(
        &blocks,
        threads,
        || (init(), NearestSolutions::new(goals, dof, BLOCK, with_rotation)),
        |(state, memory), _, block| -> Result<Vec<R>, E> {
            memory.clear();
            let mut rows = Vec::with_capacity(block.len());
            for i in block.clone() {
                let t0 = std::time::Instant::now();
                let mut starts = [&[][..]; GUESSES];
                let len = memory.nearest_into(&targets[i], &mut starts);
                let guess = Guess { starts, len, search: t0.elapsed() };
                let r = solve(state, i, guess)?;
                if let Some(q) = solved(&r) {
                    memory.remember(&targets[i], q);
                }
                rows.push(r);
            }
            Ok(rows)
        },
    );
    let mut out = Vec::with_capacity(targets.len());
    for b in per_block {
        out.extend(b?);
    }
    Ok(out)
}
