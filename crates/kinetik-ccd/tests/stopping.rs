//! Stopping rules and reporting (iterations = sweeps), setup errors, and trees with several
//! goals. Reference values: targets are FK of known configurations (reachable by construction).
#![allow(clippy::field_reassign_with_default)] // options are set field by field, for readability

mod common;

use std::time::Duration;

use common::{Rng, random_q};
use kinetik_ccd::{Ccd, CcdOptions};
use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::Point3;
use kinetik_core::{Goal, Problem, Solver, Termination, rigs};

fn chain_problem(n: usize) -> (Problem, Vec<f64>) {
    let rig = rigs::serial_chain(n, 1.0 / n as f64, false).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let qt: Vec<f64> = (0..n).map(|i| 0.4 * ((i as f64) * 0.7).sin()).collect();
    let t = link_pose(&rig, tip, &qt).unwrap().translation.vector;
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::from(t))).unwrap();
    let q0 = (0..n).map(|i| 0.1 * ((i as f64) * 1.3).cos()).collect();
    (p, q0)
}

#[test]
fn each_stopping_rule_is_reported() {
    let (p, q0) = chain_problem(12);
    let mut o = CcdOptions::default();
    o.solver.record_history = true;
    o.solver.max_iterations = 3000;
    let r = Ccd::new(o.clone()).solve(&p, &q0).unwrap();
    assert_eq!(r.solver, "ccd");
    assert_eq!(r.termination, Termination::CostTolerance, "{}", r.brief());
    assert!(r.final_cost <= o.solver.cost_tolerance);
    assert_eq!(r.history.len(), r.iterations);
    for w in r.history.windows(2) {
        assert!(w[1].cost <= w[0].cost * (1.0 + 1e-12), "per-sweep cost rose");
    }
    assert!(r.history.iter().all(|h| h.cost_change >= -1e-15 && h.gradient_norm.is_nan()));

    o.solver.max_iterations = 3;
    let r = Ccd::new(o.clone()).solve(&p, &q0).unwrap();
    assert_eq!((r.termination, r.iterations), (Termination::MaxIterations, 3));

    o.solver.max_iterations = 3000;
    o.solver.cost_tolerance = 0.0;
    o.solver.cost_decrease_tolerance = 0.5;
    let r = Ccd::new(o.clone()).solve(&p, &q0).unwrap();
    assert_eq!(r.termination, Termination::CostDecreaseTolerance, "{}", r.brief());
    let last = r.history.last().unwrap();
    assert!(last.cost_change <= 0.5 * (last.cost + last.cost_change));

    o.solver.cost_decrease_tolerance = 0.0;
    o.solver.step_tolerance = 0.0;
    o.solver.max_iterations = usize::MAX;
    o.solver.time_budget = Some(Duration::from_nanos(1));
    let r = Ccd::new(o).solve(&p, &q0).unwrap();
    assert_eq!((r.termination, r.iterations), (Termination::TimeBudget, 1), "{}", r.brief());
}

#[test]
fn setup_mistakes_are_errors_and_nonconvergence_is_not() {
    let (p, q0) = chain_problem(4);
    let mut s = Ccd::default();
    assert!(s.solve(&p, &q0[..3]).is_err());
    assert!(s.solve(&p, &[f64::NAN, 0.0, 0.0, 0.0]).is_err());
    let mut o = CcdOptions::default();
    o.solver.max_iterations = 0;
    assert!(Ccd::new(o).solve(&p, &q0).is_err());
    // An unreachable target (eq. 17): Ok, with the closest point's cost.
    let rig = rigs::two_limb(1.0, 0.7).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::new(3.0, 0.0, 0.0))).unwrap();
    let r = s.solve(&p, &[0.3, 0.4]).unwrap();
    // docs/design.md: closest reachable point (a + b) t/d, f = (d − a − b)² = 1.3².
    assert!((r.final_cost - 1.3f64.powi(2)).abs() < 1e-9, "{}", r.brief());
    assert!(r.termination.converged());
}

/// A tree with five goals (the humanoid's hands, toes and head): each joint sees the goals
/// below it. Targets are FK of one random in-limit configuration, so all are reachable at once;
/// with the hard joint limits CCD can still end in a coordinate-wise minimum (a KKT point of the
/// box-constrained problem) short of them, so the rate is reported and floored (docs/ccd.md).
#[test]
fn reaches_several_goals_on_a_tree() {
    let rig = rigs::humanoid();
    let mut rng = Rng::new(99);
    let mut ok = 0;
    let trials = 20;
    for _ in 0..trials {
        let qt = random_q(&rig, &mut rng);
        let mut p = Problem::new(rig.clone());
        for name in rigs::HUMANOID_EFFECTORS {
            let l = rig.link_id(name).unwrap();
            p.add_goal(Goal::position(l, Point3::from(link_pose(&rig, l, &qt).unwrap().translation.vector))).unwrap();
        }
        let mut o = CcdOptions::default();
        o.solver.max_iterations = 3000;
        let r = Ccd::new(o).solve(&p, &rig.mid_pose()).unwrap();
        if r.goals_met(1e-4, f64::INFINITY) {
            ok += 1;
        }
    }
    println!("humanoid, 5 position goals: {ok}/{trials} reached");
    assert!(ok >= 8, "{ok}/{trials}");
}
