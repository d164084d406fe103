//! Whole turns (`Bounds::wraps`, docs/design.md "Whole turns"): a revolute joint's own angle
//! whose range spans 2π or more wraps into its range instead of stopping at a limit, while every
//! term of the problem is the same a turn away.

use std::f64::consts::{PI, TAU};

use kinetik::nalgebra::{Isometry3, Vector3};
use kinetik::sampling::{SplitMix64, sample_within};
use kinetik::{
    Goal, JointKind, JointSpec, Problem, Regularization, RestartOptions, RigBuilder, SolveReport, SolverConfig,
    SolverKind, rigs,
};
use proptest::prelude::*;

/// A chain of five joints: revolute ±π (a whole turn), revolute ±3 (less than a turn),
/// revolute ±2π followed by a mimic joint, prismatic ±10, revolute without limits.
fn mixed_rig() -> kinetik::Rig {
    let z = Vector3::z();
    let at = |x: f64| Isometry3::translation(x, 0.0, 0.0);
    RigBuilder::new("l0")
        .joint(JointSpec::new("turn", "l0", "l1", JointKind::revolute(z)).origin(at(0.1)).limits(-PI, PI))
        .joint(JointSpec::new("short", "l1", "l2", JointKind::revolute(z)).origin(at(0.1)).limits(-3.0, 3.0))
        .joint(JointSpec::new("led", "l2", "l3", JointKind::revolute(z)).origin(at(0.1)).limits(-TAU, TAU))
        .joint(JointSpec::new("follower", "l3", "l4", JointKind::revolute(z)).origin(at(0.1)).mimic("led", 0.5, 0.0))
        .joint(JointSpec::new("slide", "l4", "l5", JointKind::prismatic(z)).origin(at(0.1)).limits(-10.0, 10.0))
        .joint(JointSpec::new("free", "l5", "l6", JointKind::revolute(z)).origin(at(0.1)))
        .build()
        .unwrap()
}

fn wrapping(p: &Problem) -> Vec<bool> {
    (0..p.dof()).map(|i| p.bounds().wraps(i)).collect()
}

#[test]
fn only_a_revolute_joints_own_angle_with_a_whole_turn_of_range_wraps() {
    let rig = mixed_rig();
    assert_eq!(rig.dof(), 5, "the mimic joint has no parameter of its own");
    let tip = rig.link_id("l6").unwrap();
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::pose(tip, Isometry3::identity())).unwrap();
    // ±π: a turn exactly; ±3: short of one; ±2π but followed at ratio ½ (FK is not 2π-periodic in
    // it); prismatic; unlimited (nothing to wrap into).
    assert_eq!(wrapping(&p), [true, false, false, false, false]);
    // Narrowed below a turn: it clamps.
    p.set_bounds(0, -3.0, 3.0).unwrap();
    assert_eq!(wrapping(&p), [false; 5]);
    p.set_bounds(0, -PI, PI).unwrap();
    p.set_wrapping(false);
    assert_eq!(wrapping(&p), [false; 5]);
    p.set_wrapping(true);
    assert!(wrapping(&p)[0]);
    // A regulariser measures the angle itself: nothing wraps, whatever is asked.
    p.add_term(Regularization::toward(rig.zero_pose(), 1e-3)).unwrap();
    assert_eq!(wrapping(&p), [false; 5]);
    p.set_wrapping(true);
    assert_eq!(wrapping(&p), [false; 5]);
}

proptest! {
    /// `project` of a wrapping angle: inside the range, a whole number of turns from where it
    /// was, and unchanged if it was inside (the reference: the definition, with the turns
    /// counted by rounding).
    #[test]
    fn projection_moves_a_wrapping_angle_by_whole_turns(
        lower in -10.0f64..10.0,
        extra in 0.0f64..12.0,
        x in -100.0f64..100.0,
    ) {
        let rig = mixed_rig();
        let mut p = Problem::new(rig);
        p.set_bounds(0, lower, lower + TAU + extra).unwrap();
        prop_assert!(p.bounds().wraps(0));
        let (l, u) = (p.bounds().lower()[0], p.bounds().upper()[0]);
        let mut q = [x, 0.0, 0.0, 0.0, 0.0];
        p.bounds().project(&mut q);
        prop_assert!(l <= q[0] && q[0] <= u, "{} outside [{l}, {u}]", q[0]);
        let turns = (q[0] - x) / TAU;
        prop_assert!((turns - turns.round()).abs() < 1e-9, "moved by {turns} turns");
        if l <= x && x <= u {
            prop_assert_eq!(q[0], x);
        }
        // The clamped parameters: `short` ±3 clamps as before.
        let mut r = [0.0, 7.0, 0.0, 0.0, 0.0];
        p.bounds().project(&mut r);
        prop_assert_eq!(r[1], 3.0);
    }
}

/// Success of LM without restarts on UR5 targets from far starts, with the angles wrapping or
/// not; each answer is checked by forward kinematics of the reported angles and against the
/// limits.
fn successes(kind: SolverKind, wrap: bool) -> usize {
    let rig = rigs::ur5();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tip, Isometry3::identity())).unwrap();
    p.set_wrapping(wrap);
    let restarts = RestartOptions { max_restarts: 0, ..Default::default() };
    let (pos_tol, rot_tol) = (restarts.position_tolerance, restarts.rotation_tolerance);
    let mut s = kind.build(&SolverConfig { options: None, restarts }).unwrap();
    let (mut rng, mut q, mut q0) = (SplitMix64::new(99), vec![0.0; 6], vec![0.0; 6]);
    let bounds = p.bounds().clone();
    let mut r = SolveReport::default();
    let mut ok = 0;
    for _ in 0..300 {
        sample_within(&bounds, &mut rng, &mut q);
        sample_within(&bounds, &mut rng, &mut q0);
        let target = kinetik::kinematics::link_pose(&rig, tip, &q).unwrap();
        p.set_goal_target(g, target).unwrap();
        s.solve_into(&p, &q0, &mut r).unwrap();
        assert!(p.bounds().contains(&r.q, 0.0), "outside the limits: {:?}", r.q);
        let x = kinetik::kinematics::link_pose(&rig, tip, &r.q).unwrap();
        let pe = (x.translation.vector - target.translation.vector).norm();
        let re = x.rotation.angle_to(&target.rotation);
        // The report's errors are those of the reported angles (not of an angle a turn away).
        let e = &r.goal_errors[0];
        assert!((e.position - pe).abs() < 1e-9 && (e.rotation - re).abs() < 1e-9, "{e:?} against {pe}, {re}");
        ok += usize::from(pe <= pos_tol && re <= rot_tol);
    }
    ok
}

/// The UR5's elbow spans exactly a turn (±π in the real description; the built-in rig has ±2π
/// everywhere): a step that would cross a limit stopped there and the attempt often stalled.
/// Measured on 1000 targets of the real UR5 file: 53 % from random starts without wrapping,
/// 89 % with it (docs/benchmarks.md, "Whole turns"); here 268 of 300 against 172 (LM) and 96
/// (Gauss-Newton), seeded.
#[test]
fn wrapping_angles_widens_lm_and_gauss_newtons_basin_on_the_ur5() {
    let (on, off) = (successes(SolverKind::Lm, true), successes(SolverKind::Lm, false));
    assert!(on >= off + 50 && on >= 240, "LM: {on} of 300 with wrapping, {off} without");
    let (on, off) = (successes(SolverKind::GaussNewton, true), successes(SolverKind::GaussNewton, false));
    assert!(on >= off + 100, "Gauss-Newton: {on} of 300 with wrapping, {off} without");
}
