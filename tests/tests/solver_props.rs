//! Properties every solver keeps on arbitrary chains, limits, targets and starts: θ finite and
//! within the bounds, the cost never above the initial cost, accepted steps never raising it,
//! and the iteration budget respected.

use kinetik_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::{Goal, JointKind, JointSpec, Problem, Regularization, Rig, RigBuilder, SolveReport};
use kinetik_tests::candidates;
use proptest::prelude::*;

/// A chain of revolute and prismatic joints with random axes, offsets and limits (some
/// degenerate: coincident joints at zero offset, parallel axes, zero-width limits).
fn chain() -> impl Strategy<Value = Rig> {
    prop::collection::vec(
        (
            any::<bool>(),
            [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
            [-0.5f64..0.5, -0.5..0.5, -0.5..0.5],
            -3.0f64..0.0,
            0.0f64..3.0,
            0u8..4,
        ),
        1..8,
    )
    .prop_map(|joints| {
        let mut b = RigBuilder::new("l0");
        for (i, (prismatic, axis, t, lo, hi, special)) in joints.into_iter().enumerate() {
            let mut axis = Vector3::from(axis);
            if axis.norm() < 1e-3 || special == 1 {
                axis = Vector3::z(); // parallel axes
            }
            let t = if special == 2 { Vector3::zeros() } else { Vector3::from(t) }; // coincident joints
            let (lo, hi) = if special == 3 { (lo * 0.0 + 0.1, 0.1) } else { (lo, hi) }; // frozen joint
            let kind = if prismatic { JointKind::prismatic(axis) } else { JointKind::revolute(axis) };
            b.push(
                JointSpec::new(format!("j{i}"), format!("l{i}"), format!("l{}", i + 1), kind)
                    .origin(Isometry3::from_parts(Translation3::from(t), UnitQuaternion::identity()))
                    .limits(lo, hi),
            );
        }
        b.build().unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(60))]

    #[test]
    fn solvers_keep_their_promises(
        rig in chain(),
        target in [-3.0f64..3.0, -3.0..3.0, -3.0..3.0],
        rot in [-3.0f64..3.0, -3.0..3.0, -3.0..3.0],
        start in prop::collection::vec(-5.0f64..5.0, 8),
        weight in prop_oneof![Just(1e-8), Just(1.0), Just(1e8)],
        reg in prop_oneof![Just(0.0), Just(1e-3)],
    ) {
        let tip = rig.link_ids().last().unwrap();
        let n = rig.dof();
        let mut p = Problem::new(rig.clone());
        let t = Isometry3::from_parts(Translation3::from(Vector3::from(target)), UnitQuaternion::from_scaled_axis(Vector3::from(rot)));
        p.add_goal(Goal::pose(tip, t).with_weight(weight)).unwrap();
        if reg > 0.0 {
            p.add_term(Regularization::toward_zero(n, reg)).unwrap();
        }
        for c in candidates() {
            let mut s = c.make();
            let mut r = SolveReport::default();
            s.solve_into(&p, &start[..n], &mut r).unwrap();
            prop_assert!(r.q.iter().all(|x| x.is_finite()), "{}: {:?}", c.name, r.q);
            prop_assert!(p.bounds().contains(&r.q, 0.0), "{}: outside bounds {:?}", c.name, r.q);
            prop_assert!(r.final_cost.is_finite() && r.final_cost <= r.initial_cost, "{}: {} -> {}", c.name, r.initial_cost, r.final_cost);
            // The history is the best attempt's; after a restart it starts from its own sample. The
    // slack of 1e-14 (relative) is rounding: minpack once accepted a rise of one ulp.
            let mut prev = if r.restarts == 0 { r.initial_cost } else { f64::INFINITY };
            for h in r.history.iter().filter(|h| h.accepted && c.monotone) {
                prop_assert!(h.cost <= prev * (1.0 + 1e-14), "{}: accepted step raised the cost {prev:e} -> {:e}", c.name, h.cost);
                prev = h.cost;
            }
            // The iteration cap holds per attempt, over at most 51 attempts.
            let cap = c.options().max_iterations * (1 + r.restarts);
            prop_assert!(r.iterations <= cap, "{}: {} iterations, cap {cap}", c.name, r.iterations);
        }
    }
}
