//! Property tests of the substeps over random rigs (chains and trees with revolute, prismatic,
//! fixed and mimic joints), random goals (position, orientation, pose, isotropic or not) and
//! random extra terms (regularisation, pose prior, penalties, a kinematic constraint).
//!
//! Reference values: kinetik-core's full evaluation `Problem::evaluate` (FK over the whole rig,
//! itself checked against an independent DH implementation in core's tests).
#![allow(clippy::field_reassign_with_default)] // options are set field by field, for readability

mod common;

use common::{build_problem, rig_problem_q};
use kinetik_ccd::{Ccd, CcdMode, CcdOptions, Evaluation, SubstepPath, SweepOrder};
use kinetik_core::{SolveReport, Solver};
use proptest::prelude::*;

fn options(mode: u8, root_to_tip: bool) -> CcdOptions {
    let mut o = CcdOptions::default();
    o.solver.max_iterations = 4;
    o.mode = if mode == 2 { CcdMode::BlackBox } else { CcdMode::Fast };
    o.evaluation = if mode == 1 { Evaluation::FullFk } else { Evaluation::Incremental };
    o.order = if root_to_tip { SweepOrder::RootToTip } else { SweepOrder::TipToRoot };
    o
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// f never increases over any substep, in every mode and order: the solver's own tracked f
    /// is non-increasing, the true f (a full evaluation at θ after each substep) is too, and
    /// the two agree (so the O(goals) bookkeeping is the real f). The slack 1e-12·max(1, f)
    /// covers only floating-point rounding of f itself.
    #[test]
    fn f_never_increases_over_any_substep((rig, pd, q0) in rig_problem_q(7, true), mode in 0u8..3, rtt in any::<bool>()) {
        let p = build_problem(&rig, &pd);
        let mut solver = Ccd::new(options(mode, rtt));
        let mut ws = p.workspace();
        let mut report = SolveReport::default();
        let mut last_true = f64::INFINITY;
        let mut failures = Vec::new();
        let mut substeps = 0;
        solver.solve_traced(&p, &q0, &mut report, |s| {
            substeps += 1;
            let f = p.evaluate(s.q, &mut ws, false).unwrap();
            let slack = 1e-12 * f.abs().max(1.0);
            if s.cost_after > s.cost_before + slack {
                failures.push(format!("tracked f rose {} -> {} (dof {}, sweep {})", s.cost_before, s.cost_after, s.dof, s.sweep));
            }
            if f > last_true + slack {
                failures.push(format!("true f rose {last_true} -> {f} (dof {}, sweep {})", s.dof, s.sweep));
            }
            if (f - s.cost_after).abs() > 1e-9 * f.abs().max(1.0) {
                failures.push(format!("tracked {} vs true {f} (dof {}, {:?})", s.cost_after, s.dof, s.path));
            }
            last_true = f;
        }).unwrap();
        prop_assert!(failures.is_empty(), "{failures:#?}");
        prop_assert!(report.final_cost <= report.initial_cost * (1.0 + 1e-12) + 1e-15);
        // A sweep traces no substep only if no parameter can change f: none free, or f does not
        // depend on any (only goals, on links no parameter moves: a case the generator makes).
        let all_frozen = p.bounds().lower().iter().zip(p.bounds().upper()).all(|(l, u)| l >= u);
        let f_depends_on_q = (0..p.block_count()).any(|b| p.goal_of_block(b).is_none())
            || p.goals().iter().any(|g| (0..rig.dof()).any(|d| rig.dof_moves_link(d, g.link())));
        prop_assert!(report.iterations == 0 || substeps > 0 || rig.dof() == 0 || all_frozen || !f_depends_on_q);
    }

    /// Hard bounds are never exceeded, at any substep nor at the end, even when θ₀ starts
    /// outside them and the targets pull outside (random extra bounds, some frozen joints).
    #[test]
    fn hard_limits_are_never_exceeded((rig, pd, q0) in rig_problem_q(7, true), mode in 0u8..3, rtt in any::<bool>(), cut in prop::collection::vec((-1.5f64..0.0, 0.0f64..1.5, 0u8..6), 8)) {
        let mut p = build_problem(&rig, &pd);
        for d in 0..rig.dof() {
            let (l, u, k) = cut[d % cut.len()];
            match k {
                0 => p.set_bounds(d, 0.3, 0.3).unwrap(), // frozen
                1 | 2 => p.set_bounds(d, l, u).unwrap(),
                _ => {}
            }
        }
        let q0: Vec<f64> = q0.iter().map(|x| 2.0 * x).collect();
        let mut solver = Ccd::new(options(mode, rtt));
        let mut report = SolveReport::default();
        let bounds = p.bounds().clone();
        let mut outside = 0;
        solver.solve_traced(&p, &q0, &mut report, |s| {
            if !bounds.contains(s.q, 0.0) {
                outside += 1;
            }
        }).unwrap();
        prop_assert_eq!(outside, 0);
        prop_assert!(bounds.contains(&report.q, 0.0), "{:?}", report.q);
    }

    /// The O(goals) evaluation of a substep equals the full-FK evaluation of the problem to
    /// 1e-12 (relative to max(1, f)), for a random joint and a random new value, on rigs
    /// without mimic joints or kinematic non-goal terms (where it applies).
    #[test]
    fn incremental_evaluation_equals_full_fk((rig, pd, q) in rig_problem_q(8, false), pick in 0usize..1000, value in -6.0f64..6.0) {
        let mut pd = pd;
        pd.kinematic_term = false;
        let p = build_problem(&rig, &pd);
        let dof = pick % rig.dof();
        let mut solver = Ccd::default();
        let (fast, path) = solver.substep_cost(&p, &q, dof, value).unwrap();
        prop_assert_eq!(path, SubstepPath::Incremental);
        let mut q2 = q.clone();
        q2[dof] = value;
        let mut ws = p.workspace();
        let full = p.evaluate(&q2, &mut ws, false).unwrap();
        prop_assert!((fast - full).abs() <= 1e-12 * full.abs().max(1.0), "fast {fast} full {full} diff {:e}", fast - full);
    }
}

/// Parameters with mimic followers, and problems with kinematic non-goal terms, take the full
/// path; everything else the incremental one.
#[test]
fn full_path_for_mimic_parameters_and_kinematic_terms() {
    use kinetik_core::nalgebra::{Point3, Vector3};
    use kinetik_core::{ConstraintPenalty, Goal, JointKind, JointSpec, Problem, RigBuilder};
    let rig = RigBuilder::new("base")
        .joint(JointSpec::new("a", "base", "l1", JointKind::revolute(Vector3::z())))
        .joint(JointSpec::new("b", "l1", "l2", JointKind::revolute(Vector3::y())).at(0.5, 0.0, 0.0))
        .joint(
            JointSpec::new("c", "l2", "l3", JointKind::revolute(Vector3::y())).at(0.5, 0.0, 0.0).mimic("b", 0.5, 0.0),
        )
        .joint(JointSpec::new("t", "l3", "tip", JointKind::Fixed).at(0.5, 0.0, 0.0))
        .build()
        .unwrap();
    let tip = rig.link_id("tip").unwrap();
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::position(tip, Point3::new(0.5, 0.5, 0.5))).unwrap();
    let mut s = Ccd::default();
    let q = [0.1, 0.2];
    assert_eq!(s.substep_cost(&p, &q, 0, 0.3).unwrap().1, SubstepPath::Incremental);
    assert_eq!(s.substep_cost(&p, &q, 1, 0.3).unwrap().1, SubstepPath::Full);
    p.add_term(ConstraintPenalty::new(Box::new(common::AboveFloor { link: tip, floor: 0.0 }), 1.0)).unwrap();
    assert_eq!(s.substep_cost(&p, &q, 0, 0.3).unwrap().1, SubstepPath::Full);
    // And the mimic rig is still solved (the target is FK of a configuration).
    let target = kinetik_core::kinematics::link_pose(&rig, tip, &[0.7, -0.4]).unwrap().translation.vector;
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::from(target))).unwrap();
    let r = s.solve(&p, &[0.0, 0.1]).unwrap();
    assert!(r.max_position_error() < 1e-6, "{}", r.brief());
}
