//! A counting global allocator shows that a warm solve (the second with the same solver and
//! report) allocates nothing, in every mode and order, with goals, θ-only terms and mimic joints.
#![allow(clippy::field_reassign_with_default)] // options are set field by field, for readability

use kinetik_ccd::{Ccd, CcdMode, CcdOptions, Evaluation, SweepOrder, minimize_black_box};
use kinetik_core::nalgebra::{Isometry3, Point3};
use kinetik_core::{Goal, JointLimitPenalty, PosePrior, Problem, Regularization, SolveReport, Solver, rigs};
use kinetik_testkit::allocations_in;

#[global_allocator]
static GLOBAL: kinetik_testkit::CountingAllocator = kinetik_testkit::CountingAllocator;

#[test]
fn counter_sees_allocations() {
    // The counter itself must be able to fail the tests below.
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1u8; 10]))) >= 1);
    // And a first solve (which sizes the scratch) is seen to allocate.
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::position(tip, Point3::new(0.3, 0.2, 0.5))).unwrap();
    let mut s = Ccd::default();
    let mut r = SolveReport::default();
    assert!(allocations_in(|| s.solve_into(&p, &rig.mid_pose(), &mut r).unwrap()) > 0);
}

#[test]
fn warm_solve_allocates_nothing() {
    for rig in [rigs::panda(), rigs::humanoid()] {
        let n = rig.dof();
        let tip = rig.link_ids().last().unwrap();
        let mut p = Problem::new(rig.clone());
        p.add_goal(Goal::pose(tip, Isometry3::translation(0.3, 0.1, 0.5))).unwrap();
        p.add_goal(Goal::position(rig.link_ids().nth(3).unwrap(), Point3::new(0.1, 0.0, 0.2))).unwrap();
        p.add_term(Regularization::toward_zero(n, 1e-3)).unwrap();
        p.add_term(PosePrior::nearest(vec![vec![0.1; n], vec![-0.1; n]], 1e-3)).unwrap();
        p.add_term(JointLimitPenalty::from_rig(&rig, 1e-2)).unwrap();
        let q0 = rig.mid_pose();
        for mode in [CcdMode::Fast, CcdMode::BlackBox] {
            for order in [SweepOrder::TipToRoot, SweepOrder::RootToTip] {
                for evaluation in [Evaluation::Incremental, Evaluation::FullFk] {
                    let mut o = CcdOptions::default();
                    o.solver.max_iterations = 20;
                    o.solver.record_history = true;
                    (o.mode, o.order, o.evaluation) = (mode, order, evaluation);
                    let mut s = Ccd::new(o);
                    let mut r = SolveReport::default();
                    s.solve_into(&p, &q0, &mut r).unwrap();
                    let count = allocations_in(|| s.solve_into(&p, &q0, &mut r).unwrap());
                    assert_eq!(count, 0, "{mode:?} {order:?} {evaluation:?}: {}", r.brief());
                    assert_eq!(r.iterations, r.history.len());
                }
            }
        }
    }
}

#[test]
fn black_box_closure_allocates_nothing() {
    let mut q = vec![0.5; 6];
    let (lo, hi) = (vec![-2.0; 6], vec![2.0; 6]);
    let o = CcdOptions::default();
    let count = allocations_in(|| {
        minimize_black_box(|x: &[f64]| x.iter().map(|v| (v - 0.3).powi(2)).sum(), &mut q, &lo, &hi, &o).unwrap();
    });
    assert_eq!(count, 0);
}
