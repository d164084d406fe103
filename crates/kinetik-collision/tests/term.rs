//! The clearance term's Jacobian against central differences, its rows against the geometry,
//! and its evaluation allocation-free.
//!
//! The rig is a spatial 5-joint chain (`rigs::serial_chain`, links 0.3 m along x, axes z, y, x,
//! …) with a capsule along every link and obstacles of every shape around it, so that with a
//! large margin many obstacle and self pairs are active at once.

use std::sync::Arc;

use kinetik_collision::{Body, Capsule, ClearanceTerm, CollisionModel, MAX_ROWS, Obstacle, ObstacleShape};
use kinetik_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use kinetik_core::{Problem, Rig, Term, rigs};
#[global_allocator]
static ALLOC: kinetik_testkit::CountingAllocator = kinetik_testkit::CountingAllocator;

const L: f64 = 0.3;

fn rig() -> Rig {
    rigs::serial_chain(5, L, false).unwrap()
}

/// A capsule of radius 0.04 along each link (x from 0 to L), on `link1` … `link5`.
fn bodies(rig: &Rig) -> Vec<Body> {
    (1..=5)
        .map(|i| {
            let link = format!("link{i}");
            Body {
                anchor: rig.link_id(&link).unwrap(),
                link,
                capsule: Capsule { a: Point3::new(0.03, 0.0, 0.0), b: Point3::new(L - 0.03, 0.0, 0.0), radius: 0.04 },
            }
        })
        .collect()
}

fn obstacles() -> Vec<Obstacle> {
    let at = |x: f64, y: f64, z: f64, r: f64, p: f64| {
        Isometry3::from_parts(Vector3::new(x, y, z).into(), UnitQuaternion::from_euler_angles(r, p, 0.3))
    };
    vec![
        Obstacle {
            pose: at(0.6, 0.3, 0.1, 0.2, 0.1),
            shape: ObstacleShape::Box { half: Vector3::new(0.1, 0.2, 0.05) },
        },
        Obstacle { pose: at(0.4, -0.4, 0.2, 0.0, 0.0), shape: ObstacleShape::Sphere { radius: 0.12 } },
        Obstacle {
            pose: at(0.9, 0.0, -0.2, 0.5, 0.4),
            shape: ObstacleShape::Cylinder { radius: 0.08, half_length: 0.25 },
        },
        Obstacle {
            pose: at(0.2, 0.5, -0.3, 1.0, 0.2),
            shape: ObstacleShape::Capsule { radius: 0.06, half_length: 0.2 },
        },
        Obstacle { pose: at(0.0, 0.0, -0.5, 0.1, -0.1), shape: ObstacleShape::HalfSpace },
    ]
}

fn model(self_collision: bool) -> CollisionModel {
    let rig = rig();
    CollisionModel::new(&rig, bodies(&rig), obstacles(), self_collision, &[], |_, _| false)
}

/// Σ r² of the term at q, and its gradient 2Jᵀr.
fn cost_and_gradient(p: &Problem, q: &[f64]) -> (f64, Vec<f64>) {
    let mut ws = p.workspace();
    let f = p.evaluate(q, &mut ws, true).unwrap();
    let g = (0..q.len()).map(|j| 2.0 * ws.jacobian().column(j).dot(ws.residual())).collect();
    (f, g)
}

fn problem(margin: f64, self_collision: bool) -> Problem {
    let term = ClearanceTerm::new(Arc::new(model(self_collision)), margin, 1e-2).unwrap();
    let mut p = Problem::new(rig());
    p.add_term(term).unwrap();
    p
}

/// ∇(Σ r²) = 2Jᵀr against central differences of Σ r² (independent of the rows' order), at
/// 400 seeded configurations with and without self pairs. Where the function has a kink (an
/// active pair changing feature, a pair entering the top rows) the one-sided differences
/// disagree and that coordinate is not compared; at least 90 % of the nonzero coordinates are.
#[test]
fn gradient_matches_central_differences() {
    let mut rng = kinetik_core::sampling::SplitMix64::new(11);
    let (mut compared, mut kinks) = (0, 0);
    for case in 0..400 {
        let self_collision = case % 2 == 0;
        let p = problem(0.25, self_collision);
        let q: Vec<f64> = (0..5).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let (f, g) = cost_and_gradient(&p, &q);
        let mut ws = p.workspace();
        let h = 1e-6;
        for j in 0..q.len() {
            let mut qp = q.clone();
            qp[j] += h;
            let mut qm = q.clone();
            qm[j] -= h;
            let (fp, fm) = (p.cost(&qp, &mut ws).unwrap(), p.cost(&qm, &mut ws).unwrap());
            if f == 0.0 && fp == 0.0 && fm == 0.0 {
                continue;
            }
            let (fwd, bwd) = ((fp - f) / h, (f - fm) / h);
            let scale = 1.0 + g[j].abs();
            if (fwd - bwd).abs() > 1e-3 * scale {
                kinks += 1;
                continue;
            }
            let central = (fp - fm) / (2.0 * h);
            assert!(
                (central - g[j]).abs() < 1e-5 * scale,
                "q {q:?} dof {j}: analytic {} central {central} (f {f})",
                g[j]
            );
            compared += 1;
        }
    }
    eprintln!("compared {compared} kinks {kinks}");
    assert!(compared > 500 && kinks * 10 < compared, "compared {compared}, kinks {kinks}");
}

/// Each row is `(1/√μ)(d − margin)` for the closest pairs within the margin, closest first, as
/// the model's own approach distances say; rows beyond them are zero. With the margin at the
/// whole workspace every pair is within it and the rows are the MAX_ROWS smallest.
#[test]
fn rows_are_the_closest_pairs_within_the_margin() {
    let m = model(true);
    let rig = rig();
    let mut k = kinetik_core::Kinematics::new(&rig);
    let q = [0.3, -0.8, 1.1, 0.4, -0.6];
    k.update(&rig, &q).unwrap();
    let mut d: Vec<f64> = (0..m.pairs().len()).map(|i| m.approach(&k, i).distance).collect();
    d.sort_by(f64::total_cmp);
    assert!(m.pairs().len() > MAX_ROWS, "the test needs more pairs than rows");
    for margin in [0.05, 0.3, 10.0] {
        let p = problem(margin, true);
        let mut ws = p.workspace();
        p.evaluate(&q, &mut ws, false).unwrap();
        let within: Vec<f64> = d.iter().copied().filter(|&x| x < margin).take(MAX_ROWS).collect();
        let r = ws.residual();
        assert_eq!(r.len(), MAX_ROWS);
        for (i, x) in r.iter().enumerate() {
            let expected = within.get(i).map_or(0.0, |di| 10.0 * (di - margin));
            assert!((x - expected).abs() < 1e-12, "margin {margin} row {i}: {x} vs {expected}");
        }
    }
}

/// The slack is the smallest clearance of all pairs (the pruned search finds the brute-force
/// minimum), and evaluating the term allocates nothing.
#[test]
fn slack_is_the_smallest_clearance_and_evaluation_does_not_allocate() {
    let m = Arc::new(model(true));
    let rig = rig();
    let term = ClearanceTerm::new(m.clone(), 0.05, 1e-4).unwrap();
    let mut k = kinetik_core::Kinematics::new(&rig);
    let mut rng = kinetik_core::sampling::SplitMix64::new(3);
    for _ in 0..200 {
        let q: Vec<f64> = (0..5).map(|_| rng.uniform(-3.0, 3.0)).collect();
        k.update(&rig, &q).unwrap();
        let brute = (0..m.pairs().len()).map(|i| m.approach(&k, i).distance).fold(f64::INFINITY, f64::min);
        let ctx = kinetik_core::EvalContext { rig: &rig, q: &q, kinematics: &k };
        let s = term.slack(&ctx).unwrap();
        assert_eq!(s.value, brute);
        assert_eq!(m.approach(&k, s.at).distance, brute);
    }
    let mut p = Problem::new(rig);
    p.add_term(term).unwrap();
    let mut ws = p.workspace();
    let q = [0.3, -0.8, 1.1, 0.4, -0.6];
    p.evaluate(&q, &mut ws, true).unwrap();
    let n = kinetik_testkit::alloc::allocations_in(|| {
        for _ in 0..100 {
            p.evaluate_unchecked(&q, &mut ws, true);
            let _ = p.slack(&q, &ws.kinematics);
        }
    });
    assert_eq!(n, 0, "evaluating the clearance term allocated");
}
