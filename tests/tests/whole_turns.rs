//! Whole turns (`Bounds::wraps`, docs/design.md "Whole turns"): a revolute joint's own angle
//! whose range spans 2π or more wraps into its range instead of stopping at a limit, while every
//! term of the problem is the same a turn away.

use std::f64::consts::{PI, TAU};

use kinetik::nalgebra::{Isometry3, Vector3};
use kinetik::sampling::{SplitMix64, sample_within};
use kinetik::{
    Goal, JointKind, JointSpec, Problem, Regularization, RestartOptions, RigBuilder, SolveReport, SolverConfig,
    SolverKind, Tracker, rigs,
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

/// One revolute joint about z, limits ±π, a tip 0.5 m out along x: its pose fixes the angle.
fn dial() -> (kinetik::Rig, kinetik::LinkId) {
    let rig = RigBuilder::new("base")
        .joint(JointSpec::new("dial", "base", "arm", JointKind::revolute(Vector3::z())).limits(-PI, PI))
        .joint(JointSpec::new("tip", "arm", "tip", JointKind::Fixed).origin(Isometry3::translation(0.5, 0.0, 0.0)))
        .build()
        .unwrap();
    let tip = rig.link_id("tip").unwrap();
    (rig, tip)
}

/// Regression (review of the change): a `Tracker` without smoothing has goals only, so its
/// angles wrapped, and a target crossing the limit made the warm solve jump a whole turn between
/// frames (3.13 → −3.08 rad). A tracked joint's warm solve stops at its limit instead.
#[test]
fn a_tracker_never_jumps_a_turn() {
    let (rig, tip) = dial();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tip, Isometry3::identity())).unwrap();
    // Without restarts: a sampled restart may land on the other side on its own (as before the
    // change); the warm solve itself must not cross.
    let restarts = RestartOptions { max_restarts: 0, ..Default::default() };
    let solver = SolverKind::Lm.build(&SolverConfig { options: None, restarts }).unwrap();
    let mut t = Tracker::new(p, solver, &[3.0], 0.0).unwrap();
    assert!(!t.problem().bounds().wraps(0));
    let mut last = t.q()[0];
    for k in 0..8 {
        let a = 3.0 + 0.05 * k as f64;
        t.set_target(g, kinetik::kinematics::link_pose(&rig, tip, &[a]).unwrap()).unwrap();
        let q = t.step().unwrap().q[0];
        assert!((q - last).abs() < 0.1, "frame {k}: {last} → {q}");
        assert!((-PI..=PI).contains(&q));
        last = q;
    }
    // Past π the target is out of reach for the joint: it rests on the limit.
    assert!((last - PI).abs() < 1e-9, "ended at {last}");
}

/// The history's step norm is the move taken, less whole turns: a step across the seam at ±π
/// records its length (about 0.1 rad), not 2π less it (review of the change).
#[test]
fn the_step_norm_across_the_seam_is_the_move() {
    let (rig, tip) = dial();
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::pose(tip, kinetik::kinematics::link_pose(&rig, tip, &[-3.1]).unwrap())).unwrap();
    assert!(p.bounds().wraps(0));
    let options = kinetik::SolverOptions { record_history: true, ..Default::default() };
    let restarts = RestartOptions { max_restarts: 0, ..Default::default() };
    let mut s = SolverKind::Lm.build(&SolverConfig { options: Some(options), restarts }).unwrap();
    let mut r = SolveReport::default();
    s.solve_into(&p, &[3.1], &mut r).unwrap();
    // The answer is −3.1, reached across π (3.1 + 0.083 ≡ −3.1).
    assert!((r.q[0] + 3.1).abs() < 1e-4, "{:?}", r.q);
    assert!(!r.history.is_empty());
    let total: f64 = r.history.iter().filter(|h| h.accepted).map(|h| h.step_norm).sum();
    assert!(total < 0.2, "steps {:?}", r.history.iter().map(|h| h.step_norm).collect::<Vec<_>>());
}

/// Limits written ±3.14159 (short of π by 2.7e-6) still wrap; ±3.14 do not.
#[test]
#[allow(clippy::approx_constant)] // the limits as URDF files write them
fn limits_written_a_little_short_of_pi_wrap() {
    let (rig, tip) = dial();
    let mut p = Problem::new(rig);
    p.add_goal(Goal::pose(tip, Isometry3::identity())).unwrap();
    p.set_bounds(0, -3.14159, 3.14159).unwrap();
    assert!(p.bounds().wraps(0));
    let mut q = [3.2];
    p.bounds().project(&mut q);
    assert!((q[0] - (3.2 - TAU)).abs() < 1e-12, "{q:?}");
    p.set_bounds(0, -3.14, 3.14).unwrap();
    assert!(!p.bounds().wraps(0));
}
