//! What every solver promises on any finite input (docs/reliability.md), checked on degenerate
//! rigs, singular poses, unreachable and far targets, extreme weights and time budgets:
//!
//! - θ and the cost are finite, and θ is inside the problem's bounds;
//! - the final cost is never above the initial one (and accepted steps never raise it, for the
//!   solvers that promise that: [`Candidate::monotone`]);
//! - iterations stay within the caps (per attempt, over the attempts run);
//! - the report is honest: its final cost is the cost of its θ, its goal errors are those of an
//!   independent FK of its θ on a fresh copy of the rig, so a reported success is a real one;
//! - a time budget is kept.
//!
//! Every candidate of `kinetik_tests::candidates()` runs every case. Restarts are reduced to 2
//! here (the suite's 50 would make an unreachable target cost 51 attempts per solver) except in
//! `the_suites_configuration_keeps_its_promises`, which uses `Candidate::make` as it is. The
//! case counts are small so that the file runs in well under a minute in debug; `PROPTEST_CASES`
//! raises them (scripts/fuzz.sh).

use std::time::{Duration, Instant};

use kinetik::{RestartOptions, Solver, SolverConfig, SolverKind, SolverOptions, Termination};
use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::{
    Goal, GoalKind, JointKind, JointLimitPenalty, JointSpec, OneSidedPenalty, PosePrior, Problem, Regularization, Rig,
    RigBuilder, Side, SolveReport, rigs,
};
use kinetik_tests::{Candidate, candidates};
use proptest::prelude::*;

/// `PROPTEST_CASES` if set, else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// A solver of `c`'s kind with the suite's options and `restarts` restarts.
fn solver(c: &Candidate, options: SolverOptions, restarts: usize) -> Box<dyn Solver + Send> {
    let config = SolverConfig {
        options: Some(options),
        restarts: RestartOptions { max_restarts: restarts, seed: 3, ..Default::default() },
    };
    c.kind.build(&config).expect("every kind is compiled into the suite")
}

// ---------------------------------------------------------------------------------------------
// Degenerate rigs
// ---------------------------------------------------------------------------------------------

/// How one joint of a generated chain is degenerate (or not).
#[derive(Debug, Clone)]
struct JointGen {
    /// 0 revolute, 1 prismatic, 2 fixed.
    kind: u8,
    axis: [f64; 3],
    /// 0 random, 1 z (parallel to other z joints), 2 the previous joint's axis (with a zero
    /// offset: coincident axes).
    axis_mode: u8,
    offset: [f64; 3],
    /// 0 random, 1 zero length (coincident joints), 2 long (10 m).
    offset_mode: u8,
    /// 0 bounded, 1 frozen (lower == upper), 2 unlimited, 3 one-sided.
    limit_mode: u8,
    lo: f64,
    hi: f64,
    /// Mimic the previous movable joint.
    mimic: bool,
}

fn joint_gen() -> impl Strategy<Value = JointGen> {
    (
        prop_oneof![4 => Just(0u8), 2 => Just(1u8), 1 => Just(2u8)],
        [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
        0u8..3,
        [-0.6f64..0.6, -0.6..0.6, -0.6..0.6],
        prop_oneof![3 => Just(0u8), 2 => Just(1u8), 1 => Just(2u8)],
        0u8..4,
        -3.0f64..0.0,
        0.0f64..3.0,
        prop::bool::weighted(0.1),
    )
        .prop_map(|(kind, axis, axis_mode, offset, offset_mode, limit_mode, lo, hi, mimic)| JointGen {
            kind,
            axis,
            axis_mode,
            offset,
            offset_mode,
            limit_mode,
            lo,
            hi,
            mimic,
        })
}

/// A chain (sometimes with a side branch) of revolute, prismatic and fixed joints with
/// degenerate geometry and limits; always at least one movable joint.
fn degenerate_rig() -> impl Strategy<Value = Rig> {
    (prop::collection::vec(joint_gen(), 1..7), any::<bool>()).prop_map(|(joints, branch)| {
        let mut b = RigBuilder::new("l0");
        let mut prev_axis = Vector3::z();
        let mut last_movable: Option<String> = None;
        let n = joints.len();
        for (i, g) in joints.into_iter().enumerate() {
            let mut axis = match g.axis_mode {
                1 => Vector3::z(),
                2 => prev_axis,
                _ => Vector3::from(g.axis),
            };
            if axis.norm() < 1e-3 {
                axis = Vector3::x();
            }
            prev_axis = axis;
            let offset = match (g.axis_mode, g.offset_mode) {
                (2, _) | (_, 1) => Vector3::zeros(),
                (_, 2) => Vector3::new(10.0, 0.0, 0.0),
                _ => Vector3::from(g.offset),
            };
            // The last joint is always movable, so the rig has a parameter.
            let kind = match (g.kind, i + 1 == n) {
                (1, _) => JointKind::prismatic(axis),
                (2, false) => JointKind::Fixed,
                _ => JointKind::revolute(axis),
            };
            let name = format!("j{i}");
            let parent = if branch && i == n - 1 && i >= 2 { format!("l{}", i - 1) } else { format!("l{i}") };
            let mut spec = JointSpec::new(name.clone(), parent, format!("l{}", i + 1), kind)
                .origin(Isometry3::from_parts(Translation3::from(offset), UnitQuaternion::identity()));
            spec = match g.limit_mode {
                0 => spec.limits(g.lo, g.hi),
                1 => spec.limits(g.lo, g.lo),
                2 => spec,
                _ => spec.limits(g.lo, f64::INFINITY),
            };
            let movable = kind.is_movable();
            match (&last_movable, g.mimic && movable && i + 1 != n) {
                (Some(of), true) => spec = spec.mimic(of.clone(), -1.5, 0.25),
                _ if movable => last_movable = Some(name),
                _ => {}
            }
            b.push(spec);
        }
        b.build().expect("generated rigs are valid")
    })
}

/// Magnitudes from tiny to huge, for targets and weights.
fn log_uniform(lo_exp: i32, hi_exp: i32) -> impl Strategy<Value = f64> {
    (lo_exp..=hi_exp).prop_map(|e| 10f64.powi(e))
}

// ---------------------------------------------------------------------------------------------
// The promises
// ---------------------------------------------------------------------------------------------

/// The promises of one report, for the problem it solved. `restarts` is the configured maximum.
fn check_report(c: &Candidate, p: &Problem, options: &SolverOptions, restarts: usize, r: &SolveReport) {
    let name = c.name;
    assert_ne!(r.termination, Termination::NotStarted, "{name}: the report was not filled");
    assert_eq!(r.q.len(), p.dof(), "{name}: θ length");
    assert!(r.q.iter().all(|x| x.is_finite()), "{name}: non-finite θ {:?}", r.q);
    assert!(p.bounds().contains(&r.q, 0.0), "{name}: θ {:?} outside the bounds {:?}", r.q, p.bounds());
    assert!(r.initial_cost.is_finite(), "{name}: initial cost {}", r.initial_cost);
    assert!(r.final_cost.is_finite(), "{name}: final cost {}", r.final_cost);
    assert!(r.final_cost <= r.initial_cost, "{name}: cost rose {:e} -> {:e}", r.initial_cost, r.final_cost);
    let mut prev = if r.restarts == 0 { r.initial_cost } else { f64::INFINITY };
    for h in r.history.iter().filter(|h| h.accepted && c.monotone) {
        assert!(h.cost <= prev * (1.0 + 1e-14), "{name}: accepted step raised the cost {prev:e} -> {:e}", h.cost);
        prev = h.cost;
    }
    assert!(r.restarts <= restarts, "{name}: {} restarts, at most {restarts}", r.restarts);
    let cap = options.max_iterations * (1 + r.restarts);
    assert!(r.iterations <= cap, "{name}: {} iterations, cap {cap}", r.iterations);
    // The report's cost is the cost of its θ.
    let mut ws = p.workspace();
    let f = p.cost(&r.q, &mut ws).unwrap();
    assert!(
        (f - r.final_cost).abs() <= 1e-9 * f.max(1e-300) + 1e-300,
        "{name}: reported cost {:e}, cost of θ {f:e}",
        r.final_cost
    );
    check_goal_errors(name, p, r);
}

/// The report's goal errors against an independent FK of its θ on a fresh copy of the rig (so
/// no cached frame of the solver can leak in), and "a reported success is a real one".
fn check_goal_errors(name: &str, p: &Problem, r: &SolveReport) {
    let rig: Rig = p.rig().clone();
    assert_eq!(r.goal_errors.len(), p.goal_count(), "{name}: one error per goal");
    let mut real_ok = true;
    for (g, e) in p.goals().iter().zip(&r.goal_errors) {
        let x = link_pose(&rig, g.link(), &r.q).unwrap() * g.tool();
        let t = g.target();
        let pos =
            if g.kind() == GoalKind::Orientation { 0.0 } else { (x.translation.vector - t.translation.vector).norm() };
        let rot = if g.kind() == GoalKind::Position { 0.0 } else { x.rotation.angle_to(&t.rotation) };
        let scale = 1.0 + t.translation.vector.norm() + x.translation.vector.norm();
        assert!(
            (e.position - pos).abs() <= 1e-12 * scale,
            "{name}: reported position error {:e}, FK says {pos:e}",
            e.position
        );
        // nalgebra's angle is 2·acos(|w|), which loses half the digits near 0: 1e-7 rad is that.
        assert!((e.rotation - rot).abs() <= 1e-7, "{name}: reported rotation error {:e}, FK says {rot:e}", e.rotation);
        real_ok &= pos <= 1e-4 + 1e-12 && rot <= 1e-3 + 1e-7;
    }
    if r.goals_met(1e-4, 1e-3) {
        assert!(real_ok, "{name}: the report claims success ({:?}) but FK of θ disagrees", r.goal_errors);
    }
}

/// A problem over `rig`: one goal on its last link (tool offset sometimes), plus the chosen
/// extra terms.
#[derive(Debug, Clone)]
struct Extras {
    goal_kind: u8,
    goal_weight: f64,
    reg_weight: Option<f64>,
    penalty_mu: Option<f64>,
    prior_weight: Option<f64>,
    tool: bool,
}

fn extras() -> impl Strategy<Value = Extras> {
    (
        0u8..3,
        log_uniform(-12, 12),
        prop::option::weighted(0.5, log_uniform(-12, 12)),
        prop::option::weighted(0.3, log_uniform(-12, 12)),
        prop::option::weighted(0.2, log_uniform(-12, 12)),
        prop::bool::weighted(0.3),
    )
        .prop_map(|(goal_kind, goal_weight, reg_weight, penalty_mu, prior_weight, tool)| Extras {
            goal_kind,
            goal_weight,
            reg_weight,
            penalty_mu,
            prior_weight,
            tool,
        })
}

fn build_problem(rig: &Rig, target: Isometry3<f64>, e: &Extras) -> Problem {
    let tip = rig.link_ids().last().unwrap();
    let n = rig.dof();
    let mut p = Problem::new(rig.clone());
    let goal = match e.goal_kind {
        0 => Goal::position(tip, Point3::from(target.translation.vector)),
        1 => Goal::orientation(tip, target.rotation),
        _ => Goal::pose(tip, target),
    };
    let goal = if e.tool { goal.with_tool(Isometry3::translation(0.0, 0.1, 0.0)) } else { goal };
    p.add_goal(goal.with_weight(e.goal_weight)).unwrap();
    if let Some(w) = e.reg_weight {
        p.add_term(Regularization::toward(vec![0.3; n], w)).unwrap();
    }
    if let Some(mu) = e.penalty_mu {
        // Soft limits inside the hard ones, and an eq. 19 one-sided penalty on θ₀.
        let lower = rig.limits().iter().map(|l| if l.lower.is_finite() { l.lower + 0.1 } else { -2.0 }).collect();
        let upper: Vec<f64> =
            rig.limits().iter().map(|l| if l.upper.is_finite() { l.upper - 0.1 } else { 2.0 }).collect();
        let lower: Vec<f64> = lower;
        let (lower, upper) =
            lower.into_iter().zip(upper).map(|(l, u): (f64, f64)| if l <= u { (l, u) } else { (l, l) }).unzip();
        p.add_term(JointLimitPenalty::new(lower, upper, mu)).unwrap();
        p.add_term(OneSidedPenalty::new(0, Side::AtLeast, 0.0, mu)).unwrap();
    }
    if let Some(w) = e.prior_weight {
        p.add_term(PosePrior::nearest(vec![vec![0.0; n], vec![0.5; n]], w)).unwrap();
    }
    p
}

fn target_frame(dir: [f64; 3], scale: f64, rot: [f64; 3]) -> Isometry3<f64> {
    let d = Vector3::from(dir);
    let d = if d.norm() < 1e-6 { Vector3::x() } else { d / d.norm() };
    Isometry3::from_parts(Translation3::from(d * scale), UnitQuaternion::from_scaled_axis(Vector3::from(rot)))
}

/// Solves `p` from `start` with every candidate and checks the promises.
fn solve_all(p: &Problem, start: &[f64], restarts: usize) {
    for c in candidates() {
        let options = c.options();
        let mut s = solver(&c, options.clone(), restarts);
        let mut r = SolveReport::default();
        s.solve_into(p, start, &mut r).unwrap_or_else(|e| panic!("{}: solve failed: {e}", c.name));
        check_report(&c, p, &options, restarts, &r);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64), failure_persistence: None, ..ProptestConfig::default() })]

    /// Degenerate rigs, targets from the base out to 1e6 m, weights 1e-12..1e12 on goals,
    /// regularisation, penalties and priors, starts anywhere (clamped into the bounds).
    #[test]
    fn degenerate_problems_keep_the_promises(
        rig in degenerate_rig(),
        dir in [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
        scale in prop_oneof![Just(0.0), log_uniform(-6, 6), 0.0f64..2.0],
        rot in [-3.2f64..3.2, -3.2..3.2, -3.2..3.2],
        start in prop::collection::vec(prop_oneof![Just(0.0), -6.0f64..6.0], 7),
        e in extras(),
    ) {
        let p = build_problem(&rig, target_frame(dir, scale, rot), &e);
        solve_all(&p, &start[..rig.dof()], 2);
    }

    /// Singular starts: fully stretched chains (all joints zero, parallel or coincident axes)
    /// pulled along their own line, pushed into their base, or aimed at a point on an axis.
    #[test]
    fn singular_poses_keep_the_promises(
        n in 1usize..7,
        planar in any::<bool>(),
        along in prop_oneof![Just(0.0), Just(0.5), Just(1.0), Just(3.0), Just(1e6)],
        pose in any::<bool>(),
        weight in log_uniform(-12, 12),
    ) {
        let rig = rigs::serial_chain(n, 1.0 / n as f64, planar).unwrap();
        let tip = rig.link_id(rigs::TIP).unwrap();
        let mut p = Problem::new(rig.clone());
        let t = Isometry3::translation(along, 0.0, 0.0);
        let goal = if pose { Goal::pose(tip, t) } else { Goal::position(tip, Point3::new(along, 0.0, 0.0)) };
        p.add_goal(goal.with_weight(weight)).unwrap();
        solve_all(&p, &vec![0.0; n], 2);
    }
}

#[test]
fn frozen_and_unlimited_joints_through_set_bounds() {
    // The UR5 with every other joint frozen by `set_bounds` at a value, and all hard bounds
    // cleared on a second problem: frozen parameters must not move, unlimited ones stay finite.
    let rig = rigs::ur5();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let target = link_pose(&rig, tip, &[0.4, -1.0, 1.2, -0.3, 0.9, 0.1]).unwrap();
    for clear in [false, true] {
        let mut p = Problem::new(rig.clone());
        p.add_goal(Goal::pose(tip, target)).unwrap();
        if clear {
            p.clear_bounds();
        } else {
            for d in (0..6).step_by(2) {
                p.set_bounds(d, 0.2, 0.2).unwrap();
            }
        }
        for c in candidates() {
            let options = c.options();
            let r = solver(&c, options.clone(), 2).solve(&p, &[1.0; 6]).unwrap();
            check_report(&c, &p, &options, 2, &r);
            if !clear {
                for d in (0..6).step_by(2) {
                    assert_eq!(r.q[d], 0.2, "{}: frozen parameter {d} moved", c.name);
                }
            }
        }
    }
}

#[test]
fn far_away_targets_on_the_arms() {
    // Targets a million metres away: the answer is the arm stretched towards it, finite, with a
    // cost of order 1e12, and never a claimed success.
    for rig in [rigs::panda(), rigs::ur5(), rigs::humanoid()] {
        let tip =
            rig.link_id(if rig.link_id(rigs::TIP).is_ok() { rigs::TIP } else { rigs::HUMANOID_EFFECTORS[0] }).unwrap();
        for (pose, w) in [(false, 1.0), (true, 1e12), (true, 1e-12)] {
            let mut p = Problem::new(rig.clone());
            let t = Isometry3::translation(1e6, -3e5, 2e5);
            let g = if pose { Goal::pose(tip, t) } else { Goal::position(tip, Point3::from(t.translation.vector)) };
            p.add_goal(g.with_weight(w)).unwrap();
            for c in candidates() {
                let options = c.options();
                let r = solver(&c, options.clone(), 1).solve(&p, &rig.zero_pose()).unwrap();
                check_report(&c, &p, &options, 1, &r);
                assert!(!r.goals_met(1e-4, 1e-3), "{}: claims to reach a target 1e6 m away", c.name);
            }
        }
    }
}

#[test]
fn the_suites_configuration_keeps_its_promises() {
    // `Candidate::make` as the other suites use it (50 restarts): unreachable and reachable
    // targets on a degenerate chain with coincident, parallel and prismatic joints.
    let rig = Rig::builder("base")
        .joint(JointSpec::new("a", "base", "l1", JointKind::revolute(Vector3::z())))
        .joint(JointSpec::new("b", "l1", "l2", JointKind::revolute(Vector3::z()))) // coincident with a
        .joint(JointSpec::new("c", "l2", "l3", JointKind::prismatic(Vector3::x())).limits(0.0, 0.5))
        .joint(JointSpec::new("d", "l3", "l4", JointKind::revolute(Vector3::z())).at(0.5, 0.0, 0.0).limits(-1.0, 1.0))
        .joint(JointSpec::new("e", "l4", "l5", JointKind::revolute(Vector3::y())).limits(0.3, 0.3)) // frozen
        .joint(JointSpec::new("tip_fixed", "l5", "tip", JointKind::Fixed).at(0.0, 0.0, 0.0)) // zero length
        .build()
        .unwrap();
    let tip = rig.link_id("tip").unwrap();
    for t in [Point3::new(0.6, 0.2, 0.0), Point3::new(0.0, 0.0, 0.0), Point3::new(50.0, 1.0, 3.0)] {
        let mut p = Problem::new(rig.clone());
        p.add_goal(Goal::position(tip, t)).unwrap();
        for c in candidates() {
            let r = c.make().solve(&p, &[0.0; 5]).unwrap();
            check_report(&c, &p, &c.options(), 50, &r);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Time budgets
// ---------------------------------------------------------------------------------------------

/// The slack allowed past the budget: one iteration, one restart's setup, and a loaded machine.
const SLACK: Duration = Duration::from_millis(50);

/// Solves with `s` and returns the report and the wall time. On this shared 2-core machine a
/// solve is sometimes descheduled for tens of ms, so an overrun counts only if it happens three
/// times in a row (a solver that ignores its budget overruns every time).
fn timed_solve(s: &mut dyn Solver, p: &Problem, q0: &[f64], budget: Duration) -> (SolveReport, Duration) {
    let mut r = SolveReport::default();
    let mut wall = Duration::MAX;
    for _ in 0..3 {
        let started = Instant::now();
        s.solve_into(p, q0, &mut r).unwrap();
        wall = started.elapsed();
        if wall <= budget + SLACK {
            break;
        }
    }
    (r, wall)
}

#[test]
fn time_budgets_are_kept() {
    // Hard problems that would run for far longer than the budget: a 60-DOF chain with an
    // unreachable pose target, iteration caps out of reach, and many restarts (each starts only
    // while the budget lasts).
    let rig = rigs::serial_chain(60, 1.0 / 60.0, false).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::pose(tip, Isometry3::translation(5.0, 1.0, 0.5))).unwrap();
    p.add_term(Regularization::toward_zero(rig.dof(), 1e-9)).unwrap();
    let q0 = vec![0.1; rig.dof()];
    for budget in [Duration::ZERO, Duration::from_millis(2), Duration::from_millis(20)] {
        for c in candidates() {
            let options = SolverOptions {
                max_iterations: 1_000_000,
                cost_tolerance: 0.0,
                cost_decrease_tolerance: 0.0,
                step_tolerance: 0.0,
                gradient_tolerance: 0.0,
                time_budget: Some(budget),
                ..c.options()
            };
            let mut s = solver(&c, options.clone(), 10_000);
            let (r, wall) = timed_solve(&mut *s, &p, &q0, budget);
            println!(
                "{}: budget {budget:?}: {:?} after {} iterations, {} restarts, {wall:?}",
                c.name, r.termination, r.iterations, r.restarts
            );
            assert!(wall <= budget + SLACK, "{}: took {wall:?} for a budget of {budget:?}", c.name);
            assert!(r.elapsed <= wall, "{}: reports {:?}, took {wall:?}", c.name, r.elapsed);
            assert!(
                r.termination == Termination::TimeBudget
                    || r.termination.converged()
                    || r.termination == Termination::Stalled,
                "{}: stopped with {:?} under a time budget",
                c.name,
                r.termination
            );
            check_report(&c, &p, &options, 10_000, &r);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(12), failure_persistence: None, ..ProptestConfig::default() })]

    /// A 2 ms budget on degenerate problems with unbounded iteration caps and many restarts.
    #[test]
    fn time_budget_on_degenerate_problems(
        rig in degenerate_rig(),
        dir in [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
        scale in log_uniform(-3, 6),
        e in extras(),
    ) {
        let p = build_problem(&rig, target_frame(dir, scale, [0.3, -2.0, 1.0]), &e);
        let budget = Duration::from_millis(2);
        for c in candidates() {
            let options = SolverOptions { max_iterations: 1_000_000, time_budget: Some(budget), ..c.options() };
            let mut s = solver(&c, options.clone(), 100_000);
            let (r, wall) = timed_solve(&mut *s, &p, &rig.zero_pose(), budget);
            prop_assert!(wall <= budget + SLACK, "{}: took {wall:?}", c.name);
            check_report(&c, &p, &options, 100_000, &r);
        }
    }
}

#[test]
fn every_kind_is_a_candidate() {
    // The promises above are only as wide as the candidate list.
    let names: Vec<_> = candidates().iter().map(|c| c.kind).collect();
    for k in SolverKind::ALL {
        assert!(names.contains(&k), "{k} is not in candidates()");
    }
}

/// Regression (CI, 2026-12-22): proptest's minimal case of `degenerate_problems_keep_the_promises`
/// where CCD's final cost came out one ulp above the initial one (1.2500734077428893e-3 →
/// …896e-3): a chain whose second and third joints are frozen, a weak position goal at the
/// origin and a soft limit. A sweep's substeps accept on their own running costs; the sweep's
/// exact cost must not be above its start's.
#[test]
fn a_sweep_below_rounding_does_not_raise_the_cost() {
    let at = |x: f64, y: f64| Isometry3::from_parts(Translation3::new(x, y, 0.0), UnitQuaternion::identity());
    let rig = RigBuilder::new("l0")
        .joint(
            JointSpec::new("j0", "l0", "l1", JointKind::revolute(Vector3::z()))
                .origin(at(0.0, 0.0))
                .limits(-0.8195988030469329, 1.0907234506027004),
        )
        .joint(
            JointSpec::new("j1", "l1", "l2", JointKind::prismatic(Vector3::z()))
                .origin(at(10.0, 0.0))
                .limits(-1.4413605129156326, -1.4413605129156326),
        )
        .joint(
            JointSpec::new("j2", "l2", "l3", JointKind::revolute(Vector3::x()))
                .origin(at(0.12908249516878292, 0.5757677067723087))
                .limits(-0.986187626188328, -0.986187626188328),
        )
        .build()
        .unwrap();
    let e = Extras {
        goal_kind: 0,
        goal_weight: 1e-5,
        reg_weight: None,
        penalty_mu: Some(100.0),
        prior_weight: None,
        tool: false,
    };
    let p = build_problem(&rig, target_frame([0.0; 3], 0.0, [0.0; 3]), &e);
    solve_all(&p, &[0.0; 3], 2);
}
