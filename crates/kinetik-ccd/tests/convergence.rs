//! Convergence on reachable targets. Reference values: every target is the forward kinematics
//! (kinetik-core's FK, itself checked against an independent DH implementation in core's tests)
//! of a random configuration, so an exact solution exists by construction.
#![allow(clippy::field_reassign_with_default)] // options are set field by field, for readability

mod common;

use common::{Rng, random_q};
use kinetik_ccd::{Ccd, CcdOptions, SweepOrder};
use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::Point3;
use kinetik_core::{Goal, Problem, Rig, Solver, rigs};

const POS_TOL: f64 = 1e-4;
const ROT_TOL: f64 = 1e-3;

fn position_success(n: usize, trials: usize, order: SweepOrder, seed: u64) -> usize {
    let rig = rigs::serial_chain(n, 1.0 / n as f64, false).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut rng = Rng::new(seed);
    let mut opts = CcdOptions::default();
    opts.order = order;
    opts.solver.max_iterations = 3000;
    let mut solver = Ccd::new(opts);
    let mut ok = 0;
    for _ in 0..trials {
        let qt: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let target = link_pose(&rig, tip, &qt).unwrap().translation.vector;
        let mut p = Problem::new(rig.clone());
        p.add_goal(Goal::position(tip, Point3::from(target))).unwrap();
        // A random start: from the straight zero pose, root-to-tip sweeps aim the straight arm at
        // the target, a saddle where every coordinate derivative vanishes (docs/ccd.md).
        let q0: Vec<f64> = (0..n).map(|_| rng.uniform(-0.5, 0.5)).collect();
        let r = solver.solve(&p, &q0).unwrap();
        if r.goals_met(POS_TOL, f64::INFINITY) {
            ok += 1;
        } else {
            eprintln!("chain {n}: {}", r.brief());
        }
    }
    ok
}

/// Position targets on spatial chains of 2 to 200 joints, both sweep orders: every target is
/// reached to 1e-4 m.
#[test]
fn reaches_position_targets_on_chains_of_2_to_200_joints() {
    for (n, trials) in [(2, 10), (3, 10), (5, 10), (10, 10), (30, 6), (100, 4), (200, 3)] {
        for order in [SweepOrder::TipToRoot, SweepOrder::RootToTip] {
            let ok = position_success(n, trials, order, 7 + n as u64);
            println!("chain {n} {order:?}: {ok}/{trials} position targets reached");
            assert_eq!(ok, trials, "chain {n}, {order:?}");
        }
    }
}

fn pose_success_rate(rig: &Rig, trials: usize, seed: u64, from_near: bool) -> f64 {
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut rng = Rng::new(seed);
    let mut opts = CcdOptions::default();
    opts.solver.max_iterations = 2000;
    let mut solver = Ccd::new(opts);
    let mut ok = 0;
    let mut sweeps = 0;
    for _ in 0..trials {
        let qt = random_q(rig, &mut rng);
        let target = link_pose(rig, tip, &qt).unwrap();
        let mut p = Problem::new(rig.clone());
        p.add_goal(Goal::pose(tip, target)).unwrap();
        let q0: Vec<f64> =
            if from_near { qt.iter().map(|x| x + rng.uniform(-0.3, 0.3)).collect() } else { rig.mid_pose() };
        let r = solver.solve(&p, &q0).unwrap();
        sweeps += r.iterations;
        if r.goals_met(POS_TOL, ROT_TOL) {
            ok += 1;
        }
    }
    println!("  mean sweeps {:.0}", sweeps as f64 / trials as f64);
    ok as f64 / trials as f64
}

/// Full-pose targets on the built-in arms. CCD is not expected to match LM here; the floors are
/// the rates measured when this test was written (panda 50 % / 74 %, UR5 66 % / 70 %, see
/// docs/ccd.md) minus a margin. Success: position error < 1e-4 m and rotation < 1e-3 rad.
#[test]
fn full_pose_success_rates_on_builtin_arms() {
    let trials = 50;
    for (name, rig, floor_mid, floor_near) in [("panda", rigs::panda(), 0.35, 0.6), ("ur5", rigs::ur5(), 0.5, 0.55)] {
        let mid = pose_success_rate(&rig, trials, 11, false);
        let near = pose_success_rate(&rig, trials, 13, true);
        println!(
            "{name}: full-pose success {:.0}% from the mid pose, {:.0}% from ±0.3 rad of the target",
            mid * 100.0,
            near * 100.0
        );
        assert!(mid >= floor_mid, "{name}: {mid} from mid pose");
        assert!(near >= floor_near, "{name}: {near} from near start");
    }
}
