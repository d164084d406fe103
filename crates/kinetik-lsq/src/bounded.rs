//! Bounds on the step: the active set, the damped solve over the free parameters, and pinning
//! the parameters a step would carry across a bound (Bertsekas 1982, projected Newton on the
//! Gauss-Newton Hessian; the maths is in `docs/design.md`, "Bounded steps").

use kinetik_core::Bounds;

use crate::linalg::{cholesky_solve_envelope, pivoted_cholesky_solve};
use crate::normal::NormalEquations;

impl NormalEquations {
    /// Marks the active set at `q` and returns the max-norm of the projected gradient of f
    /// (`∇f = 2g` with active components zeroed): 0 at a constrained stationary point.
    pub fn update_active_set(&mut self, q: &[f64], bounds: &Bounds) -> f64 {
        let n = q.len();
        let (g, active) = (&self.g.as_slice()[..n], &mut self.active[..n]);
        let mut pg = 0.0f64;
        for i in 0..n {
            // An angle that wraps is never held at a bound (`Bounds::step_range`).
            let (l, u) = bounds.step_range(i);
            let (qi, gi) = (q[i], g[i]);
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
        // Fast path: plain Cholesky; a singular system falls back to the pivoted factorisation.
        let solved = if self.place.is_empty() {
            self.form_system(&damping);
            cholesky_solve_envelope(&mut self.h, &mut self.step, &self.envelope, rel_tol)
        } else {
            // The envelope's order (trunk last): the system formed permuted, solved, put back.
            self.form_placed(&damping);
            let ok = cholesky_solve_envelope(&mut self.h, &mut self.placed, &self.envelope, rel_tol);
            for (s, &p) in self.step.iter_mut().zip(&self.place) {
                *s = self.placed[p];
            }
            ok
        };
        let rank = if solved {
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
    /// the model's minimiser, so the model no longer predicts the trial and steps get rejected
    /// (the measurements are in docs/design.md, "Bounded steps").
    #[inline]
    pub fn solve_in_box(&mut self, q: &[f64], bounds: &Bounds, mut solve_once: impl FnMut(&mut Self)) {
        self.pinned.fill(false);
        self.pin_and_resolve(q, bounds, &mut solve_once);
        self.pinned_any = self.pinned.iter().any(|&p| p);
        // The pins belong to this step only: `solve` and `solve_dual` called on their own never
        // see them.
        self.pinned.fill(false);
    }

    #[inline]
    fn pin_and_resolve(&mut self, q: &[f64], bounds: &Bounds, solve_once: &mut impl FnMut(&mut Self)) {
        solve_once(self);
        for _ in 0..self.dim() {
            let mut crossed = false;
            for (i, &qi) in q.iter().enumerate() {
                if self.active[i] || self.pinned[i] {
                    continue;
                }
                let (l, u) = bounds.step_range(i);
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
}

impl NormalEquations {
    /// [`form_system`](Self::form_system) with parameter i at position `place[i]` of the
    /// system (`h`, and the right side in `placed`): the envelope's fill-reducing order. Only
    /// the envelope of the upper triangle is written, all the factorisation reads.
    fn form_placed(&mut self, damping: &impl Fn(usize, f64) -> f64) {
        let n = self.dim();
        let (h, a, x, g) = (self.h.as_mut_slice(), self.a.as_slice(), self.placed.as_mut_slice(), self.g.as_slice());
        let (active, pinned, pinned_step) = (&self.active, &self.pinned, &self.pinned_step);
        let (place, order, env) = (&self.place, &self.order, &self.envelope);
        for (p, &k) in order.iter().enumerate() {
            let col = &a[k * n..(k + 1) * n];
            for r in env.first(p)..=p {
                h[r + p * n] = col[order[r]];
            }
        }
        for (i, &pi) in place.iter().enumerate() {
            x[pi] = -g[i];
        }
        for j in 0..n {
            if pinned[j] {
                let sj = pinned_step[j];
                for (&aij, &pi) in a[j * n..(j + 1) * n].iter().zip(place) {
                    x[pi] -= aij * sj;
                }
            }
        }
        for i in 0..n {
            let p = place[i];
            if active[i] || pinned[i] {
                h[p * n + env.first(p)..p * n + p].fill(0.0);
                for &k in env.reach(p) {
                    h[p + k * n] = 0.0;
                }
                h[p + p * n] = 1.0;
                x[p] = if pinned[i] { pinned_step[i] } else { 0.0 };
            } else {
                h[p + p * n] += damping(i, a[i + i * n]);
            }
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
