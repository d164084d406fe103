//! The `argmin` backends (Gauss-Newton with line search, L-BFGS) on the shared reachable-target
//! suite.
//!
//! Reference values are independent of any solver: targets are the FK of random configurations
//! within the limits, so they are reachable by construction; the two-limb arm's closest point to
//! an unreachable target is analytic (`docs/design.md`, "The two-limb arm").

#![cfg(feature = "argmin")]

use std::f64::consts::PI;

use kinetik_backends::argmin::{
    ArgminGaussNewton, ArgminGaussNewtonOptions, ArgminLbfgs, ArgminLbfgsOptions, GaussNewtonLineSearch,
};
use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::Point3;
use kinetik_core::{Goal, Problem, Rig, Solver, Termination, rigs};
use kinetik_testkit::suite::{
    Stats, check_report, humanoid_suite, limited_two_limb, pose_suite, singular_cases, two_limb_problem, wrap,
};

fn gn_recording() -> ArgminGaussNewton {
    let mut o = ArgminGaussNewtonOptions::default();
    o.solver.record_history = true;
    ArgminGaussNewton::new(o)
}

fn lbfgs_recording() -> ArgminLbfgs {
    let mut o = ArgminLbfgsOptions::default();
    o.solver.record_history = true;
    ArgminLbfgs::new(o)
}

/// Full-pose targets from FK of `trials` random configurations, solved from the zero pose.
fn arm_suite(solver: &mut dyn Solver, rig: Rig, seed: u64, trials: usize) -> Stats {
    let name = if rig.dof() == 7 { "panda" } else { "ur5" };
    let lbfgs = solver.name() == "argmin-lbfgs";
    let stats = pose_suite(solver, rig, seed, trials, |report| {
        // L-BFGS's (penalised) cost never increases over an iteration. Gauss-Newton's can: argmin's
        // More-Thuente search along its direction sometimes ends above its start (the module
        // docs' limitations), so only its best point is guaranteed not to be worse than θ₀.
        if lbfgs {
            assert!(report.history.iter().all(|h| h.cost_change >= 0.0), "{}", report.full());
        }
        assert_eq!(report.history.len(), report.iterations);
    });
    println!("{name}: success {:.0} %, mean iterations {:.1}", 100.0 * stats.rate(), stats.mean_iterations());
    stats
}

fn humanoid(solver: &mut dyn Solver, trials: usize) -> Stats {
    let stats = humanoid_suite(solver, 3, trials);
    println!(
        "{} humanoid: success {:.0} %, mean iterations {:.1}",
        solver.name(),
        100.0 * stats.rate(),
        stats.mean_iterations()
    );
    stats
}

// Measured success rates (from the zero pose, no restarts, default options) over the seeded
// targets of these tests (the test kit's SplitMix64 suites): 50 full poses per arm, 100 humanoid
// problems. Measured 2026-12-15; on the earlier xorshift sample (30 humanoid problems) the
// humanoid rates were 0.50 and 0.43, so samples of this size differ by about ±0.1.
const GN_PANDA: f64 = 0.16;
const GN_UR5: f64 = 0.56;
const GN_HUMANOID: f64 = 0.33;
const LBFGS_PANDA: f64 = 0.34;
const LBFGS_UR5: f64 = 0.76;
const LBFGS_HUMANOID: f64 = 0.34;

/// The asserted floor: the measured rate less 0.1, but at least half of it (so a low rate can
/// still regress).
fn floor(measured: f64) -> f64 {
    (measured - 0.1).max(0.5 * measured)
}

#[test]
fn gauss_newton_reachable_poses_on_the_panda() {
    let s = arm_suite(&mut gn_recording(), rigs::panda(), 1, 50);
    assert!(s.rate() >= floor(GN_PANDA), "success rate {}", s.rate());
}

#[test]
fn gauss_newton_reachable_poses_on_the_ur5() {
    let s = arm_suite(&mut gn_recording(), rigs::ur5(), 2, 50);
    assert!(s.rate() >= floor(GN_UR5), "success rate {}", s.rate());
}

#[test]
fn gauss_newton_reachable_positions_on_the_humanoid() {
    let s = humanoid(&mut ArgminGaussNewton::default(), 100);
    assert!(s.rate() >= floor(GN_HUMANOID), "success rate {}", s.rate());
}

#[test]
fn lbfgs_reachable_poses_on_the_panda() {
    let s = arm_suite(&mut lbfgs_recording(), rigs::panda(), 1, 50);
    assert!(s.rate() >= floor(LBFGS_PANDA), "success rate {}", s.rate());
}

#[test]
fn lbfgs_reachable_poses_on_the_ur5() {
    let s = arm_suite(&mut lbfgs_recording(), rigs::ur5(), 2, 50);
    assert!(s.rate() >= floor(LBFGS_UR5), "success rate {}", s.rate());
}

#[test]
fn lbfgs_reachable_positions_on_the_humanoid() {
    let s = humanoid(&mut ArgminLbfgs::default(), 100);
    assert!(s.rate() >= floor(LBFGS_HUMANOID), "success rate {}", s.rate());
}

fn solvers() -> [Box<dyn Solver>; 2] {
    [Box::new(ArgminGaussNewton::default()), Box::new(ArgminLbfgs::default())]
}

#[test]
fn unreachable_outside_target_ends_at_the_closest_point() {
    let (tx, ty) = (3.0, 1.0);
    let d = f64::hypot(tx, ty);
    let best = (d - 1.7).powi(2);
    let p = two_limb_problem(tx, ty);
    let report = ArgminLbfgs::default().solve(&p, &[0.0, 0.0]).unwrap();
    check_report(&p, &report);
    // Analytic: θ = atan2(ty, tx), φ = 0, f = (d − a − b)².
    assert!(wrap(report.q[0] - ty.atan2(tx)).abs() < 1e-5, "{:?}", report.q);
    assert!(wrap(report.q[1]).abs() < 1e-5, "{:?}", report.q);
    assert!((report.final_cost - best).abs() < 1e-9, "{}", report.brief());

    // Gauss-Newton only creeps towards it: the residual is large (GN's model misses the
    // curvature term) and J is singular at the minimiser (the stretched arm), so after its 100
    // iterations it is nearer the optimal cost than the start but not at the point. How near
    // depends on rounding: starts 1e-15 apart end between f − f* = 5e-3 and 0.18 (measured
    // with the platform's sine and with kinetik's FK kernel alike; f₀ − f* = 0.55), so the
    // test asks for more than half the way, not for a digit of a chaotic iterate.
    let report = ArgminGaussNewton::default().solve(&p, &[0.0, 0.0]).unwrap();
    check_report(&p, &report);
    assert!(report.final_cost >= best - 1e-12, "not below the analytic minimum: {}", report.brief());
    assert!(report.final_cost - best < 0.5 * (report.initial_cost - best), "{}", report.brief());
}

#[test]
fn unreachable_inner_target_ends_at_the_closest_point() {
    let (tx, ty) = (0.1, 0.1);
    let d = f64::hypot(tx, ty);
    let best = (0.3 - d).powi(2);
    let p = two_limb_problem(tx, ty);
    for mut s in solvers() {
        let report = s.solve(&p, &[0.3, 0.4]).unwrap();
        check_report(&p, &report);
        // Analytic: the folded arm (φ = π) pointing at the target, f = (|a − b| − d)².
        assert!(report.final_cost >= best - 1e-12, "{}", report.brief());
        if s.name() == "argmin-lbfgs" {
            assert!((wrap(report.q[1]).abs() - PI).abs() < 1e-4, "{}: {:?}", s.name(), report.q);
            assert!(wrap(report.q[0] - ty.atan2(tx)).abs() < 1e-4, "{}: {:?}", s.name(), report.q);
            assert!((report.final_cost - best).abs() < 1e-8, "{}", report.brief());
        } else {
            println!("{}", report.brief());
            assert!((report.final_cost - best).abs() < 1e-2, "{}", report.brief());
        }
    }
}

#[test]
fn singular_starts_give_finite_answers() {
    for mut s in solvers() {
        for case in singular_cases() {
            let r = s.solve(&case.problem, &case.start).unwrap();
            check_report(&case.problem, &r);
            assert!(r.final_cost <= r.initial_cost, "{}: {}", case.label, r.brief());
            if case.label == "ur5 pose" {
                assert!(r.final_cost < r.initial_cost, "{}", r.brief());
            }
            // Reachable; L-BFGS gets there, Gauss-Newton from this singular start did not in its
            // 100 iterations (measured 2.4e-2 m).
            if case.label == "chain folded" && s.name() == "argmin-lbfgs" {
                assert!(r.goals_met(1e-4, 1e-3), "{} is reachable: {}", case.label, r.brief());
            }
        }
    }
}

#[test]
fn limits_are_honoured_and_violations_reported() {
    // The limited two-limb arm: the result must be clamped onto φ = 0.5 and say so; the analytic
    // best cost there is `expected` (see `limited_two_limb`).
    let (p, expected) = limited_two_limb();

    let mut gn = ArgminGaussNewton::new(ArgminGaussNewtonOptions { penalty_weight: 1.0, ..Default::default() });
    let r = gn.solve(&p, &[0.0, 0.7]).unwrap();
    check_report(&p, &r);
    assert!(gn.clamp_log().last_bound_violation() > 1e-3, "{}", gn.clamp_log().last_bound_violation());
    assert_eq!((gn.clamp_log().clamped_solves(), r.q[1]), (1, 0.5));
    assert!(r.final_cost >= expected - 1e-12);
    let mut lb = ArgminLbfgs::new(ArgminLbfgsOptions { penalty_weight: 1.0, ..Default::default() });
    let r = lb.solve(&p, &[0.0, 0.7]).unwrap();
    check_report(&p, &r);
    assert!(lb.clamp_log().last_bound_violation() > 1e-3, "{}", lb.clamp_log().last_bound_violation());
    assert_eq!((lb.clamp_log().clamped_solves(), r.q[1]), (1, 0.5));

    let mut gn = ArgminGaussNewton::default();
    let r = gn.solve(&p, &[0.0, 0.7]).unwrap();
    check_report(&p, &r);
    assert!(gn.clamp_log().last_bound_violation() < 1e-3 && (r.final_cost - expected).abs() < 1e-4, "{}", r.brief());
    let mut lb = ArgminLbfgs::default();
    let r = lb.solve(&p, &[0.0, 0.7]).unwrap();
    check_report(&p, &r);
    assert!(lb.clamp_log().last_bound_violation() < 1e-3 && (r.final_cost - expected).abs() < 1e-4, "{}", r.brief());
}

#[test]
fn unregularised_gauss_newton_stalls_on_a_singular_normal_matrix() {
    // The humanoid with one hand goal: most parameters move no goal, so JᵀJ has exactly zero
    // columns and argmin's LU inverse fails; the adapter reports it as a stall at θ₀.
    let rig = rigs::humanoid();
    let hand = rig.link_id("left_hand").unwrap();
    let mut q = rig.zero_pose();
    q[rig.dof_of("left_elbow").unwrap()] = 1.0;
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::position(hand, Point3::from(link_pose(&rig, hand, &q).unwrap().translation.vector))).unwrap();
    let mut raw = ArgminGaussNewton::new(ArgminGaussNewtonOptions { regularization: 0.0, ..Default::default() });
    let r = raw.solve(&p, &rig.zero_pose()).unwrap();
    check_report(&p, &r);
    assert_eq!(r.termination, Termination::Stalled, "{}", r.brief());
    assert_eq!(r.final_cost, r.initial_cost);
    // The default regularisation makes it solvable.
    let r = ArgminGaussNewton::default().solve(&p, &rig.zero_pose()).unwrap();
    assert!(r.goals_met(1e-4, 1e-3), "{}", r.brief());
    // So does the other line search.
    let o = ArgminGaussNewtonOptions { line_search: GaussNewtonLineSearch::Backtracking, ..Default::default() };
    let r = ArgminGaussNewton::new(o).solve(&p, &rig.zero_pose()).unwrap();
    assert!(r.goals_met(1e-4, 1e-3), "{}", r.brief());
}

#[test]
fn options_are_validated_and_budgets_mapped() {
    let p = two_limb_problem(1.2, 0.5);
    assert!(
        ArgminGaussNewton::new(ArgminGaussNewtonOptions { penalty_weight: 0.0, ..Default::default() })
            .solve(&p, &[0.0, 0.0])
            .is_err()
    );
    assert!(
        ArgminGaussNewton::new(ArgminGaussNewtonOptions { regularization: -1.0, ..Default::default() })
            .solve(&p, &[0.0, 0.0])
            .is_err()
    );
    assert!(ArgminLbfgs::new(ArgminLbfgsOptions { memory: 0, ..Default::default() }).solve(&p, &[0.0, 0.0]).is_err());
    for mut s in solvers() {
        assert!(s.solve(&p, &[0.0]).is_err());
        assert!(s.solve(&p, &[f64::NAN, 0.0]).is_err());
    }

    let mut g = ArgminGaussNewtonOptions::default();
    g.solver.max_iterations = 1;
    g.solver.record_history = true;
    let mut l = ArgminLbfgsOptions::default();
    l.solver.max_iterations = 1;
    l.solver.record_history = true;
    let budgeted: [Box<dyn Solver>; 2] = [Box::new(ArgminGaussNewton::new(g)), Box::new(ArgminLbfgs::new(l))];
    for mut s in budgeted {
        let r = s.solve(&p, &[0.0, 0.0]).unwrap();
        assert_eq!(r.termination, Termination::MaxIterations, "{}", r.full());
        assert_eq!((r.iterations, r.history.len()), (1, 1));
        assert!(r.history[0].cost_change > 0.0 && r.history[0].step_norm > 0.0, "{}", r.full());
    }

    // A reachable target: Gauss-Newton (unregularised: the two-limb arm is square) reaches the
    // cost tolerance; L-BFGS converges by one of its tests.
    let mut raw = ArgminGaussNewton::new(ArgminGaussNewtonOptions { regularization: 0.0, ..Default::default() });
    let r = raw.solve(&p, &[0.0, 0.5]).unwrap();
    assert_eq!(r.termination, Termination::CostTolerance, "{}", r.full());
    assert_eq!(r.solver, "argmin-gauss-newton");
    let r = ArgminLbfgs::default().solve(&p, &[0.0, 0.5]).unwrap();
    assert!(r.termination.converged() && r.goals_met(1e-6, 1e-6), "{}", r.full());
    assert_eq!(r.solver, "argmin-lbfgs");
}
