//! The `minpack` backend (the `levenberg-marquardt` crate) on the shared reachable-target suite.
//!
//! Reference values are independent of any solver: targets are the FK of random configurations
//! within the limits, so they are reachable by construction; the two-limb arm's closest point to
//! an unreachable target is analytic (`docs/design.md`, "The two-limb arm").

#![cfg(feature = "minpack")]

use std::f64::consts::PI;

use kinetik_backends::minpack::{MinpackLm, MinpackLmOptions};
use kinetik_core::{Rig, Solver, Termination, rigs};
use kinetik_testkit::suite::{
    Stats, check_report, humanoid_suite, limited_two_limb, pose_suite, singular_cases, two_limb_problem, wrap,
};

/// The shared reachable-pose suite with a recording solver.
fn arm_suite(rig: Rig, seed: u64, trials: usize) -> Stats {
    let mut options = MinpackLmOptions::default();
    options.solver.record_history = true;
    pose_suite(&mut MinpackLm::new(options), rig, seed, trials, |report| {
        // The (penalised) cost never increases over an accepted step.
        assert!(report.history.iter().all(|h| !h.accepted || h.cost_change >= 0.0), "{}", report.full());
        assert_eq!(report.history.len(), report.iterations);
    })
}

#[test]
fn reachable_poses_on_the_panda() {
    let s = arm_suite(rigs::panda(), 1, 50);
    println!("minpack-lm panda: success {:.0} %, mean iterations {:.1}", 100.0 * s.rate(), s.mean_iterations());
    assert!(s.rate() >= MEASURED_PANDA - 0.1, "success rate {}", s.rate());
}

#[test]
fn reachable_poses_on_the_ur5() {
    let s = arm_suite(rigs::ur5(), 2, 50);
    println!("minpack-lm ur5: success {:.0} %, mean iterations {:.1}", 100.0 * s.rate(), s.mean_iterations());
    assert!(s.rate() >= MEASURED_UR5 - 0.1, "success rate {}", s.rate());
}

/// Measured success rates over the test kit's 50 seeded targets (from the zero pose, no
/// restarts), 2026-12-15. (On the earlier xorshift sample: 0.56 and 0.96.)
const MEASURED_PANDA: f64 = 0.56;
const MEASURED_UR5: f64 = 0.90;
/// Over the 100 seeded humanoid problems below (0.60 on the earlier sample of 30).
const MEASURED_HUMANOID: f64 = 0.44;

#[test]
fn reachable_positions_on_the_humanoid() {
    let stats = humanoid_suite(&mut MinpackLm::default(), 3, 100);
    println!(
        "minpack-lm humanoid: success {:.0} %, mean iterations {:.1}",
        100.0 * stats.rate(),
        stats.mean_iterations()
    );
    assert!(stats.rate() >= MEASURED_HUMANOID - 0.1, "success rate {}", stats.rate());
}

#[test]
fn unreachable_outside_target_ends_at_the_closest_point() {
    let (tx, ty) = (3.0, 1.0);
    let d = f64::hypot(tx, ty);
    let p = two_limb_problem(tx, ty);
    let report = MinpackLm::default().solve(&p, &[0.0, 0.0]).unwrap();
    check_report(&p, &report);
    // Analytic: θ = atan2(ty, tx), φ = 0, f = (d − a − b)².
    assert!(wrap(report.q[0] - ty.atan2(tx)).abs() < 1e-6, "{:?}", report.q);
    assert!(wrap(report.q[1]).abs() < 1e-6, "{:?}", report.q);
    assert!((report.final_cost - (d - 1.7).powi(2)).abs() < 1e-10, "{}", report.brief());
    assert!((report.max_position_error() - (d - 1.7)).abs() < 1e-6);
}

#[test]
fn unreachable_inner_target_ends_at_the_closest_point() {
    let (tx, ty) = (0.1, 0.1);
    let d = f64::hypot(tx, ty);
    let p = two_limb_problem(tx, ty);
    let report = MinpackLm::default().solve(&p, &[0.3, 0.4]).unwrap();
    check_report(&p, &report);
    // Analytic: the folded arm (φ = π) pointing at the target, f = (|a − b| − d)².
    assert!((wrap(report.q[1]).abs() - PI).abs() < 1e-5, "{:?}", report.q);
    assert!(wrap(report.q[0] - ty.atan2(tx)).abs() < 1e-5, "{:?}", report.q);
    assert!((report.final_cost - (0.3 - d).powi(2)).abs() < 1e-10, "{}", report.brief());
}

#[test]
fn singular_starts_give_finite_answers() {
    for case in singular_cases() {
        let r = MinpackLm::default().solve(&case.problem, &case.start).unwrap();
        check_report(&case.problem, &r);
        assert!(r.final_cost <= r.initial_cost, "{}: {}", case.label, r.brief());
        if case.label == "ur5 pose" {
            assert!(r.final_cost < r.initial_cost, "{}", r.brief());
        }
        if case.label == "chain folded" {
            assert!(r.goals_met(1e-4, 1e-3), "{} is reachable: {}", case.label, r.brief());
        }
    }
}

#[test]
fn limits_are_honoured_and_violations_reported() {
    // The limited two-limb arm: the result must be clamped onto φ = 0.5 and say so; the analytic
    // best cost there is `expected` (see `limited_two_limb`).
    let (p, expected) = limited_two_limb();

    let mut weak = MinpackLm::new(MinpackLmOptions { penalty_weight: 1.0, ..Default::default() });
    let r = weak.solve(&p, &[0.0, 0.7]).unwrap();
    check_report(&p, &r);
    assert!(
        weak.clamp_log().last_bound_violation() > 1e-3,
        "a weak penalty leaves φ outside: {}",
        weak.clamp_log().last_bound_violation()
    );
    assert_eq!(weak.clamp_log().clamped_solves(), 1);
    assert_eq!(r.q[1], 0.5, "clamped onto the bound");
    assert!(r.final_cost >= expected - 1e-12, "cost reported at the clamped θ: {}", r.brief());

    let mut strong = MinpackLm::default();
    let r = strong.solve(&p, &[0.0, 0.7]).unwrap();
    check_report(&p, &r);
    assert!(strong.clamp_log().last_bound_violation() < 1e-3, "{}", strong.clamp_log().last_bound_violation());
    assert!((r.final_cost - expected).abs() < 1e-4, "{} vs {expected}", r.brief());
    assert!((r.q[1] - 0.5).abs() < 1e-3, "{:?}", r.q);
}

#[test]
fn options_are_validated_and_budgets_mapped() {
    let p = two_limb_problem(1.2, 0.5);
    for bad in [
        MinpackLmOptions { penalty_weight: 0.0, ..Default::default() },
        MinpackLmOptions { stepbound: f64::NAN, ..Default::default() },
        MinpackLmOptions { max_evaluations: Some(0), ..Default::default() },
    ] {
        assert!(MinpackLm::new(bad).solve(&p, &[0.0, 0.0]).is_err());
    }
    assert!(MinpackLm::default().solve(&p, &[0.0]).is_err());
    assert!(MinpackLm::default().solve(&p, &[f64::NAN, 0.0]).is_err());

    let mut o = MinpackLmOptions::default();
    o.solver.max_iterations = 1;
    o.solver.record_history = true;
    let r = MinpackLm::new(o).solve(&p, &[0.0, 0.0]).unwrap();
    assert_eq!(r.termination, Termination::MaxIterations, "{}", r.full());
    assert_eq!(r.iterations, 1);
    assert_eq!(r.history.len(), 1);
    assert!(r.history[0].cost_change > 0.0);

    let r = MinpackLm::default().solve(&p, &[0.0, 0.0]).unwrap();
    assert!(r.termination.converged(), "{}", r.full());
    assert!(r.final_cost < 1e-14, "{}", r.brief());
    assert_eq!(r.solver, "minpack-lm");
}
