//! The notes' two-limb arm (eq. 2) and the least-squares problems of eqs. 17 and 19.
//!
//! Reference values are analytic: for a target at distance d, the reachable set is the annulus
//! |a − b| ≤ ρ ≤ a + b, so the closest reachable point to an outside target is (a + b)·t/d with
//! φ = 0, and to a target inside the hole it is |a − b|·t/d with φ = π (`docs/design.md`,
//! "The two-limb arm"). Inside the annulus the law of cosines gives the two elbow solutions
//! φ = ±acos((d² − a² − b²)/(2ab)), θ = atan2(ty, tx) − atan2(b sin φ, a + b cos φ).
//! Global minimality is checked against a brute-force grid over (θ, φ), which needs no solver.

use std::f64::consts::PI;

use kinetik_core::nalgebra::Point3;
use kinetik_core::{Goal, OneSidedPenalty, Problem, Side, rigs};

const A: f64 = 1.0;
const B: f64 = 0.7;

fn problem(tx: f64, ty: f64) -> Problem {
    let rig = rigs::two_limb(A, B).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::new(tx, ty, 0.0))).unwrap();
    p
}

/// Minimum of f over a grid of `n × n` points in [−π, π)², with its argmin.
fn grid_min(p: &Problem, n: usize, phi_filter: impl Fn(f64) -> bool) -> (f64, [f64; 2]) {
    let mut ws = p.workspace();
    let mut best = (f64::INFINITY, [0.0; 2]);
    for i in 0..n {
        for j in 0..n {
            let q = [-PI + 2.0 * PI * i as f64 / n as f64, -PI + 2.0 * PI * j as f64 / n as f64];
            if !phi_filter(q[1]) {
                continue;
            }
            let f = p.cost(&q, &mut ws).unwrap();
            if f < best.0 {
                best = (f, q);
            }
        }
    }
    best
}

fn gradient(p: &Problem, q: &[f64; 2]) -> [f64; 2] {
    let mut ws = p.workspace();
    let mut g = [0.0; 2];
    p.gradient(q, &mut ws, &mut g).unwrap();
    g
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

#[test]
fn unreachable_outside_target_gives_the_closest_reach() {
    let (tx, ty) = (3.0, 1.0);
    let d = f64::hypot(tx, ty);
    let p = problem(tx, ty);
    let best = [ty.atan2(tx), 0.0];
    let expected = (d - (A + B)).powi(2);
    let mut ws = p.workspace();
    assert!((p.cost(&best, &mut ws).unwrap() - expected).abs() < 1e-12);
    let g = gradient(&p, &best);
    assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12, "stationary: {g:?}");
    // No grid point does better, and the grid's best is next to the analytic minimiser.
    let (f, q) = grid_min(&p, 360, |_| true);
    assert!(f >= expected - 1e-12);
    assert!(wrap(q[0] - best[0]).abs() < 0.02 && wrap(q[1]).abs() < 0.02, "grid argmin {q:?}");
}

#[test]
fn unreachable_inner_target_gives_the_closest_reach() {
    let (tx, ty) = (0.1, 0.1);
    let d = f64::hypot(tx, ty);
    let p = problem(tx, ty);
    // Folded arm (φ = π) pointing at the target: the tip is at |a − b| along t/d.
    let best = [ty.atan2(tx), PI];
    let expected = ((A - B) - d).powi(2);
    let mut ws = p.workspace();
    assert!((p.cost(&best, &mut ws).unwrap() - expected).abs() < 1e-12);
    let g = gradient(&p, &best);
    assert!(g[0].abs() < 1e-12 && g[1].abs() < 1e-12, "stationary: {g:?}");
    let (f, _) = grid_min(&p, 360, |_| true);
    assert!(f >= expected - 1e-12);
}

#[test]
fn phi_penalty_selects_the_positive_elbow_branch() {
    let (tx, ty) = (0.9, 0.8);
    let d2 = tx * tx + ty * ty;
    let phi = ((d2 - A * A - B * B) / (2.0 * A * B)).acos();
    let sol = |phi: f64| [ty.atan2(tx) - (B * phi.sin()).atan2(A + B * phi.cos()), phi];
    let (up, down) = (sol(phi), sol(-phi));

    // Unpenalised (eq. 17): both branches are exact solutions, so there are two minimisers.
    let p = problem(tx, ty);
    let mut ws = p.workspace();
    assert!(p.cost(&up, &mut ws).unwrap() < 1e-24);
    assert!(p.cost(&down, &mut ws).unwrap() < 1e-24);
    let (f_pos, _) = grid_min(&p, 360, |f| f > 0.0);
    let (f_neg, _) = grid_min(&p, 360, |f| f < 0.0);
    assert!(f_pos < 1e-4 && f_neg < 1e-4, "two basins: {f_pos} {f_neg}");

    // Eq. 19 with ε = 1e-3: the φ < 0 branch now costs φ²/ε, the φ ≥ 0 branch still 0, and the
    // global minimiser over the grid has φ > 0.
    let mut p = problem(tx, ty);
    p.add_term(OneSidedPenalty::new(1, Side::AtLeast, 0.0, 1e-3)).unwrap();
    let mut ws = p.workspace();
    assert!(p.cost(&up, &mut ws).unwrap() < 1e-24);
    assert!((p.cost(&down, &mut ws).unwrap() - phi * phi / 1e-3).abs() < 1e-9);
    let g = gradient(&p, &up);
    assert!(g[0].abs() < 1e-10 && g[1].abs() < 1e-10);
    let (f, q) = grid_min(&p, 360, |_| true);
    assert!(q[1] > 0.0 && f < 1e-4, "grid argmin {q:?} with f = {f}");
    assert!(wrap(q[0] - up[0]).abs() < 0.02 && (q[1] - up[1]).abs() < 0.02);
}
