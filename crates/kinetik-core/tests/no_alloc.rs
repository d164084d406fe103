//! A counting global allocator shows that FK, Jacobians and residual evaluation allocate nothing
//! once the workspace exists.

use kinetik_core::nalgebra::{DMatrix, Isometry3, Point3, Vector3};
use kinetik_core::{
    Goal, JointLimitPenalty, Kinematics, OneSidedPenalty, PosePrior, Problem, Regularization, Side, rigs,
};
use kinetik_testkit::allocations_in;

#[global_allocator]
static GLOBAL: kinetik_testkit::CountingAllocator = kinetik_testkit::CountingAllocator;

#[test]
fn counter_sees_allocations() {
    // The counter itself must be able to fail the tests below.
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1u8; 10]))) >= 1);
}

#[test]
fn fk_jacobian_and_residuals_allocate_nothing_after_setup() {
    for rig in [rigs::panda(), rigs::humanoid()] {
        let n = rig.dof();
        let tip = rig.link_ids().last().unwrap();
        let mut p = Problem::new(rig.clone());
        let id = p.add_goal(Goal::pose(tip, Isometry3::translation(0.3, 0.1, 0.5))).unwrap();
        p.add_goal(Goal::position(rig.link_ids().nth(3).unwrap(), Point3::new(0.1, 0.0, 0.2))).unwrap();
        let reg = p.add_term(Regularization::toward_zero(n, 1e-3)).unwrap();
        p.add_term(PosePrior::nearest(vec![vec![0.1; n], vec![-0.1; n]], 1e-3)).unwrap();
        p.add_term(JointLimitPenalty::from_rig(&rig, 1e-2)).unwrap();
        p.add_term(OneSidedPenalty::new(0, Side::AtLeast, 0.0, 1e-3)).unwrap();
        let mut ws = p.workspace();
        let mut k = Kinematics::new(&rig);
        let mut j6 = DMatrix::zeros(6, n);
        let mut grad = vec![0.0; n];
        let mut errs = Vec::with_capacity(p.goal_count());
        let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.3).collect();
        let q_old = vec![0.05; n];
        let count = allocations_in(|| {
            for _ in 0..10 {
                k.update(&rig, &q).unwrap();
                k.jacobian(&rig, tip, &Vector3::new(0.0, 0.0, 0.1), &mut j6).unwrap();
                p.evaluate(&q, &mut ws, true).unwrap();
                p.cost(&q, &mut ws).unwrap();
                p.gradient(&q, &mut ws, &mut grad).unwrap();
                p.goal_errors(&q, &mut ws, &mut errs).unwrap();
            }
        });
        assert_eq!(count, 0, "allocations during evaluation");
        // Per-frame updates of targets and θ_old (eq. 23) allocate nothing either.
        let count = allocations_in(|| {
            p.set_goal_target(id, Isometry3::translation(0.2, 0.2, 0.4)).unwrap();
            p.set_regularization_reference(reg, &q_old).unwrap();
        });
        assert_eq!(count, 0, "allocations during per-frame updates");
    }
}
