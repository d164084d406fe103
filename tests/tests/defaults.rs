//! What a user gets with the defaults (`SolverConfig::default()`, no tuning), counted, not
//! timed: success floors on the arms and the humanoid from the zero pose, tracking without
//! branch jumps, and determinism.
//!
//! Success is checked by an FK that shares nothing with kinetik's: the published DH tables
//! multiplied out as plain 4×4 arrays (Franka's modified DH for the Panda, Universal Robots'
//! standard DH for the UR5; the same numbers as `crates/kinetik-core/tests/reference/fk_arms.py`,
//! whose sources that script cites). A report that says "met" but misses by this FK fails the
//! test: no false successes.

use std::f64::consts::FRAC_PI_2;

use kinetik::kinematics::link_pose;
use kinetik::nalgebra::{Isometry3, Point3};
use kinetik::sampling::{SplitMix64, reachable_targets, sample_within};
use kinetik::{
    Goal, Problem, RestartOptions, RestartOrder, Rig, SolveReport, Solver, SolverConfig, SolverKind, Tracker, rigs,
};
use proptest::prelude::*;

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn rot_x(t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    [[1.0, 0.0, 0.0, 0.0], [0.0, c, -s, 0.0], [0.0, s, c, 0.0], [0.0, 0.0, 0.0, 1.0]]
}

fn rot_z(t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    [[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
}

fn trans(x: f64, z: f64) -> M4 {
    [[1.0, 0.0, 0.0, x], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, z], [0.0, 0.0, 0.0, 1.0]]
}

/// Panda flange pose: Craig's modified DH, `RotX(α) TransX(a) RotZ(θ) TransZ(d)` per joint,
/// then the flange row (d = 0.107). Franka docs, "Robot and interface specifications".
fn panda_fk(q: &[f64]) -> M4 {
    const A: [f64; 8] = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088, 0.0];
    const D: [f64; 8] = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0, 0.107];
    const AL: [f64; 8] = [0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, 0.0];
    let mut t = trans(0.0, 0.0);
    for i in 0..8 {
        let th = if i < 7 { q[i] } else { 0.0 };
        t = mul(&t, &mul(&mul(&rot_x(AL[i]), &trans(A[i], 0.0)), &mul(&rot_z(th), &trans(0.0, D[i]))));
    }
    t
}

/// UR5 tool pose: standard DH, `RotZ(θ) TransZ(d) TransX(a) RotX(α)` per joint. Universal
/// Robots' published UR5 (CB3) table.
fn ur5_fk(q: &[f64]) -> M4 {
    const D: [f64; 6] = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
    const A: [f64; 6] = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
    const AL: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let mut t = trans(0.0, 0.0);
    for i in 0..6 {
        t = mul(&t, &mul(&mul(&rot_z(q[i]), &trans(0.0, D[i])), &mul(&trans(A[i], 0.0), &rot_x(AL[i]))));
    }
    t
}

/// Position error (m) and rotation error (rad) of `t` against the target `x`.
fn errors(t: &M4, x: &Isometry3<f64>) -> (f64, f64) {
    let p = x.translation.vector;
    let dp = ((t[0][3] - p.x).powi(2) + (t[1][3] - p.y).powi(2) + (t[2][3] - p.z).powi(2)).sqrt();
    let r = x.rotation.to_rotation_matrix();
    // angle of R_t R_xᵀ from its trace
    let tr: f64 = (0..3).map(|i| (0..3).map(|k| t[i][k] * r[(i, k)]).sum::<f64>()).sum();
    (dp, ((tr - 1.0) / 2.0).clamp(-1.0, 1.0).acos())
}

const POS_TOL: f64 = 1e-4;
const ROT_TOL: f64 = 1e-3;

/// Solves `count` seeded reachable targets on an arm with the defaults from the zero pose;
/// returns the successes, each confirmed by the independent FK (a reported success the FK
/// refutes fails the test).
fn arm_successes(rig: Rig, fk: fn(&[f64]) -> M4, position: bool, count: usize, seed: u64) -> usize {
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    let targets = reachable_targets(&rig, p.bounds(), tip, count, seed);
    let goal = |t: &Isometry3<f64>| {
        if position { Goal::position(tip, Point3::from(t.translation.vector)) } else { Goal::pose(tip, *t) }
    };
    let id = p.add_goal(goal(&targets[0])).unwrap();
    let mut solver = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let mut report = SolveReport::default();
    let mut ok = 0;
    for t in &targets {
        p.set_goal_target(id, *t).unwrap();
        solver.solve_into(&p, &rig.zero_pose(), &mut report).unwrap();
        assert!(p.bounds().contains(&report.q, 0.0), "θ outside the limits");
        let (dp, dr) = errors(&fk(&report.q), t);
        let met = dp <= POS_TOL && (position || dr <= ROT_TOL);
        if report.goals_met(POS_TOL, if position { f64::INFINITY } else { ROT_TOL }) {
            assert!(met, "false success: the independent FK gives {dp:.3e} m, {dr:.3e} rad ({})", report.brief());
        }
        ok += usize::from(met);
    }
    ok
}

#[test]
fn the_independent_fk_matches_kinetiks_rigs() {
    // Without this, a disagreement in convention would make every success look false.
    let mut rng = SplitMix64::new(4);
    for (rig, fk) in [(rigs::panda(), panda_fk as fn(&[f64]) -> M4), (rigs::ur5(), ur5_fk)] {
        let tip = rig.link_id(rigs::TIP).unwrap();
        let b = Problem::new(rig.clone()).bounds().clone();
        let mut q = vec![0.0; rig.dof()];
        for _ in 0..20 {
            sample_within(&b, &mut rng, &mut q);
            let (dp, dr) = errors(&fk(&q), &link_pose(&rig, tip, &q).unwrap());
            assert!(dp < 1e-12 && dr < 1e-6, "{dp} {dr}");
        }
    }
}

// Floors: the measured rates with the defaults (docs/benchmarks.md, "Robust defaults": 100 % of
// 2000 targets each), less a margin of one failure per 400 targets for other target sets.
const ARM_TARGETS: usize = 400;
const ARM_FLOOR: usize = ARM_TARGETS - 1;

#[test]
fn defaults_solve_panda_poses_from_the_zero_pose() {
    let ok = arm_successes(rigs::panda(), panda_fk, false, ARM_TARGETS, 11);
    assert!(ok >= ARM_FLOOR, "{ok}/{ARM_TARGETS}");
}

#[test]
fn defaults_solve_panda_positions_from_the_zero_pose() {
    let ok = arm_successes(rigs::panda(), panda_fk, true, ARM_TARGETS, 12);
    assert!(ok >= ARM_FLOOR, "{ok}/{ARM_TARGETS}");
}

#[test]
fn defaults_solve_ur5_poses_and_positions_from_the_zero_pose() {
    let ok = arm_successes(rigs::ur5(), ur5_fk, false, ARM_TARGETS, 13);
    assert!(ok >= ARM_FLOOR, "poses: {ok}/{ARM_TARGETS}");
    let ok = arm_successes(rigs::ur5(), ur5_fk, true, ARM_TARGETS, 14);
    assert!(ok >= ARM_FLOOR, "positions: {ok}/{ARM_TARGETS}");
}

const HUMANOID_TIPS: [&str; 4] = ["left_hand", "right_hand", "left_toe", "right_toe"];

/// Moves the tracker's four humanoid goals to the FK of `q` and solves the frame.
fn humanoid_frame<'t, S: Solver>(tracker: &'t mut Tracker<S>, rig: &Rig, q: &[f64]) -> &'t SolveReport {
    for (g, tip) in HUMANOID_TIPS.iter().enumerate() {
        let link = rig.link_id(tip).unwrap();
        tracker.set_target(kinetik::GoalId::from_index(g), link_pose(rig, link, q).unwrap()).unwrap();
    }
    tracker.step().unwrap()
}

/// The humanoid with pose goals on hands and feet at FK of `q`.
fn humanoid_problem(rig: &Rig, q: &[f64]) -> Problem {
    let mut p = Problem::new(rig.clone());
    for tip in HUMANOID_TIPS {
        let link = rig.link_id(tip).unwrap();
        p.add_goal(Goal::pose(link, link_pose(rig, link, q).unwrap())).unwrap();
    }
    p
}

#[test]
fn defaults_solve_the_humanoid_cold_from_straight_limbs() {
    // The zero pose has straight knees and elbows, on their limits: the singular start that
    // stalled local methods (measured with the defaults: 999 of 1000 such targets solved).
    let rig = rigs::humanoid();
    let zero = rig.zero_pose();
    let b = Problem::new(rig.clone()).bounds().clone();
    assert!((0..rig.dof()).any(|i| zero[i] <= b.lower()[i] || zero[i] >= b.upper()[i]), "a limb on its limit");
    let mut rng = SplitMix64::new(20261215);
    let mut q = vec![0.0; rig.dof()];
    let mut solver = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let (trials, mut ok) = (60, 0);
    for _ in 0..trials {
        sample_within(&b, &mut rng, &mut q);
        let p = humanoid_problem(&rig, &q);
        let r = solver.solve(&p, &zero).unwrap();
        ok += usize::from(r.goals_met(POS_TOL, ROT_TOL) && p.bounds().contains(&r.q, 0.0));
    }
    assert!(ok >= trials - 2, "{ok}/{trials}");
}

#[test]
fn tracking_the_humanoid_never_jumps_branches() {
    // A smooth 120-frame path in joint space; targets are its FK. The tracker (eq. 23) with
    // restarts near the last solution (RestartOrder::Near) must meet every frame, and no frame
    // may move a joint by more than three times the path's largest step (a jump to another
    // branch moves joints by about a radian: hundreds of times the path's 0.05 rad).
    let rig = rigs::humanoid();
    let (path, path_step) = laps_path(&rig, 5, 120, 1);
    let p = humanoid_problem(&rig, &path[0]);
    let restarts = RestartOptions { order: RestartOrder::Near, ..Default::default() };
    let solver = SolverKind::Lm.build(&SolverConfig { restarts, options: None }).unwrap();
    let mut tracker = Tracker::new(p, solver, &path[0], 1e-6).unwrap();
    let mut prev = path[0].clone();
    for (k, q) in path.iter().enumerate().skip(1) {
        let r = humanoid_frame(&mut tracker, &rig, q);
        assert!(r.goals_met(POS_TOL, ROT_TOL), "frame {k}: {}", r.brief());
        let dq = r.q.iter().zip(&prev).map(|(a, c)| (a - c).abs()).fold(0.0, f64::max);
        assert!(
            dq <= 3.0 * path_step,
            "frame {k}: a joint moved {dq:.3} rad, the path's largest step is {path_step:.3}"
        );
        prev.clone_from(&r.q);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, failure_persistence: None, ..ProptestConfig::default() })]

    /// The same input gives the same output: two solvers built from the defaults, and the
    /// parallel batch on 1 and 2 threads, agree to the bit.
    #[test]
    fn defaults_are_deterministic(seed in any::<u64>(), count in 1usize..12) {
        let rig = rigs::panda();
        let tip = rig.link_id(rigs::TIP).unwrap();
        let bounds = Problem::new(rig.clone()).bounds().clone();
        let targets = reachable_targets(&rig, &bounds, tip, count, seed);
        let solve_all = || {
            let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
            targets.iter().map(|t| {
                let mut p = Problem::new(rig.clone());
                p.add_goal(Goal::pose(tip, *t)).unwrap();
                s.solve(&p, &rig.zero_pose()).unwrap().q
            }).collect::<Vec<_>>()
        };
        let (a, b) = (solve_all(), solve_all());
        prop_assert_eq!(&a, &b);
        let batch = |threads: usize| {
            let init = || {
                let mut p = Problem::new(rig.clone());
                let id = p.add_goal(Goal::pose(tip, targets[0])).unwrap();
                (p, id, SolverKind::Lm.build(&SolverConfig::default()).unwrap())
            };
            kinetik::batch::map_chunks(&targets, threads, init, |(p, id, s), _, t| {
                p.set_goal_target(*id, *t).unwrap();
                s.solve(p, &rig.zero_pose()).unwrap().q
            })
        };
        prop_assert_eq!(&batch(1), &a);
        prop_assert_eq!(&batch(2), &a);
    }
}

/// Reference poses for the prior tests: a smooth family of Panda configurations inside the
/// limits (the middle of each range plus a slow sinusoid).
fn prior_poses(rig: &Rig) -> Vec<Vec<f64>> {
    let b = Problem::new(rig.clone()).bounds().clone();
    (0..40)
        .map(|k| {
            (0..rig.dof())
                .map(|i| {
                    let (l, u) = kinetik::sampling::sampling_range(&b, i);
                    0.5 * (l + u) + 0.3 * 0.5 * (u - l) * (0.15 * k as f64 + i as f64).sin()
                })
                .collect()
        })
        .collect()
}

/// Solves position targets with the defaults, with `prior` (if any) in the problem: the
/// successes (by the independent FK) and the median of `prior`'s own cost at the solutions.
fn with_prior<T: kinetik::Term + Clone>(prior: &T, include: bool) -> (usize, usize, f64) {
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    let targets = reachable_targets(&rig, p.bounds(), tip, 200, 21);
    let id = p.add_goal(Goal::position(tip, Point3::from(targets[0].translation.vector))).unwrap();
    if include {
        p.add_term(prior.clone()).unwrap();
    }
    let mut judge = Problem::new(rig.clone());
    judge.add_term(prior.clone()).unwrap();
    let mut ws = judge.workspace();
    let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let (mut ok, mut costs) = (0, Vec::new());
    for t in &targets {
        p.set_goal_target(id, Isometry3::from_parts(t.translation, Default::default())).unwrap();
        let r = s.solve(&p, &rig.zero_pose()).unwrap();
        ok += usize::from(errors(&panda_fk(&r.q), t).0 <= POS_TOL && p.bounds().contains(&r.q, 0.0));
        costs.push(judge.cost(&r.q, &mut ws).unwrap());
    }
    costs.sort_by(f64::total_cmp);
    (ok, targets.len(), costs[costs.len() / 2])
}

#[test]
fn priors_never_cost_a_reachable_goal_its_tolerance() {
    // With the CLI's default prior weight (1e-3) the whole problem's minimum lies off the goals
    // (0 % met before the goal-priority stage); the stage must meet every reachable goal while
    // the prior still decides where on the goal's solution set the arm ends: its own cost at
    // the solutions must be lower than where the solver lands without it.
    let rig = rigs::panda();
    let poses = prior_poses(&rig);
    let nearest = kinetik::PosePrior::nearest(poses.clone(), 1e-3);
    let gaussian = kinetik::GaussianPrior::from_samples(&poses, 1e-3, 1e-6).unwrap();
    let check = |name: &str, (ok, n, with): (usize, usize, f64), (_, _, without): (usize, usize, f64)| {
        assert!(ok >= n - 1, "{name}: {ok}/{n} reachable goals met");
        assert!(with < 0.5 * without, "{name}: the prior no longer shapes the result ({with:.3e} vs {without:.3e})");
    };
    check("nearest", with_prior(&nearest, true), with_prior(&nearest, false));
    check("gaussian", with_prior(&gaussian, true), with_prior(&gaussian, false));
}

#[test]
fn restarts_sample_huge_finite_limits_without_overflow() {
    // Limits of ±1e308 make hi − lo overflow; the sampler halves before subtracting, so every
    // start (and the result) stays finite.
    let rig = rigs::two_limb(1.0, 0.7).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::new(5.0, 0.0, 0.0))).unwrap(); // unreachable: every restart runs
    for d in 0..2 {
        p.set_bounds(d, -1e308, 1e308).unwrap();
    }
    for order in [RestartOrder::Spread, RestartOrder::Near, RestartOrder::Uniform] {
        let restarts = RestartOptions { order, max_restarts: 12, ..Default::default() };
        let mut s = SolverKind::Lm.build(&SolverConfig { restarts, options: None }).unwrap();
        let r = s.solve(&p, &[0.0, 0.0]).unwrap();
        assert!(r.q.iter().all(|x| x.is_finite()) && r.final_cost.is_finite(), "{order:?}: {}", r.brief());
        // The closest reach of the stretched arm: 5 − 1.7 (docs/design.md, "The two-limb arm").
        assert!((r.max_position_error() - 3.3).abs() < 1e-6, "{order:?}: {}", r.brief());
    }
}

/// The target, ≥ 99 % of them: all 40 (measured with the defaults, 2026-12-15; with
/// fewer attempts kept back for convergence, the others ended in a basin 0.149 mm farther).
const UNREACHABLE_FLOOR: usize = 40;

#[test]
fn unreachable_targets_end_at_the_closest_reach() {
    // 40 position targets 1.5-1.9 m from the Panda's base (it reaches about 1.2 m), with the
    // closest reach found by tests/reference/closest_reach.py: SciPy's bounded trust-region
    // least squares from 60 starts on an independent DH FK. With the defaults, kinetik's result
    // (its distance by this file's independent FK) must come within 1e-6 m of it.
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/data/panda_closest_reach.csv")).unwrap();
    let mut p = Problem::new(rig.clone());
    let id = p.add_goal(Goal::position(tip, Point3::origin())).unwrap();
    let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let (mut within, mut total, mut worst) = (0, 0, 0.0f64);
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let target = Isometry3::translation(v[0], v[1], v[2]);
        p.set_goal_target(id, target).unwrap();
        let r = s.solve(&p, &rig.zero_pose()).unwrap();
        assert!(p.bounds().contains(&r.q, 0.0));
        let (d, _) = errors(&panda_fk(&r.q), &target);
        assert!(
            d >= v[3] - 1e-9,
            "closer than the reference's best ({d} < {}): the reference is not the minimum",
            v[3]
        );
        worst = worst.max(d - v[3]);
        within += usize::from(d <= v[3] + 1e-6);
        total += 1;
    }
    println!("closest reach: {within}/{total} within 1e-6 m of the reference, worst excess {worst:.3e} m");
    assert!(within >= UNREACHABLE_FLOOR, "{within}/{total} within 1e-6 m; worst excess {worst:.3e} m");
}

/// Loads `file` from kinetik-urdf's test data as the chain `base` → `tip`.
fn urdf_chain(file: &str, base: &str, tip: &str) -> Rig {
    let path = format!("{}/../crates/kinetik-urdf/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    kinetik::urdf::load_file(path, &Default::default()).unwrap().chain(base, tip).unwrap()
}

/// xArm7-like flange pose: the modified-DH table the URDF's comment gives, multiplied out here
/// independently of the URDF's joint origins.
fn xarm7_fk(q: &[f64]) -> M4 {
    const A: [f64; 7] = [0.0, 0.0, 0.0, 0.0525, 0.0775, 0.0, 0.076];
    const D: [f64; 7] = [0.267, 0.0, 0.293, 0.0, 0.3425, 0.0, 0.097];
    const AL: [f64; 7] = [0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2];
    let mut t = trans(0.0, 0.0);
    for i in 0..7 {
        t = mul(&t, &mul(&mul(&rot_x(AL[i]), &trans(A[i], 0.0)), &mul(&rot_z(q[i]), &trans(0.0, D[i]))));
    }
    t
}

#[test]
fn the_xarm7_like_urdf_is_its_dh_table() {
    // The URDF's joint origins were derived from the table by hand: they must agree with it.
    let rig = urdf_chain("xarm7_like.urdf", "link_base", "link_eef");
    let tip = rig.link_id("link_eef").unwrap();
    let b = Problem::new(rig.clone()).bounds().clone();
    let mut rng = SplitMix64::new(8);
    let mut q = vec![0.0; rig.dof()];
    for _ in 0..50 {
        sample_within(&b, &mut rng, &mut q);
        let (dp, dr) = errors(&xarm7_fk(&q), &link_pose(&rig, tip, &q).unwrap());
        assert!(dp < 1e-12 && dr < 1e-6, "{dp} {dr}");
    }
}

#[test]
fn defaults_solve_urdf_arms_with_fixed_flange_and_tool_frames() {
    // Descriptions as real robots are written: fixed world, flange and tool frames around the
    // chain. Targets are FK of seeded configurations within the limits (reachable); success is
    // the report's, within the limits. Measured with the defaults: 2000 of 2000 for each
    // (docs/benchmarks.md, "Robust defaults"); the floor allows one miss in 300.
    for (file, base, tip) in [
        ("panda.urdf", "panda_link0", "panda_hand_tcp"),
        ("ur5.urdf", "base_link", "tool0"),
        ("xarm7_like.urdf", "link_base", "link_tcp"),
    ] {
        let rig = urdf_chain(file, base, tip);
        let link = rig.link_id(tip).unwrap();
        for position in [false, true] {
            let mut p = Problem::new(rig.clone());
            let targets = reachable_targets(&rig, p.bounds(), link, 300, 31);
            let goal = |t: &Isometry3<f64>| {
                if position { Goal::position(link, Point3::from(t.translation.vector)) } else { Goal::pose(link, *t) }
            };
            let id = p.add_goal(goal(&targets[0])).unwrap();
            let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
            let mut ok = 0;
            for t in &targets {
                p.set_goal_target(id, *t).unwrap();
                let r = s.solve(&p, &rig.zero_pose()).unwrap();
                let rot = if position { f64::INFINITY } else { ROT_TOL };
                ok += usize::from(r.goals_met(POS_TOL, rot) && p.bounds().contains(&r.q, 0.0));
            }
            assert!(ok >= 299, "{file} ({}): {ok}/300", if position { "position" } else { "pose" });
        }
    }
}

#[test]
fn the_goal_priority_stage_keeps_the_iteration_cap() {
    // Regression: the stage continued a capped attempt with a fresh budget, so a solve with a
    // prior ran up to twice `max_iterations` per attempt (17 for a cap of 3 × 3 attempts).
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    let targets = reachable_targets(&rig, p.bounds(), tip, 100, 41);
    let id = p.add_goal(Goal::position(tip, Point3::origin())).unwrap();
    p.add_term(kinetik::PosePrior::nearest(prior_poses(&rig), 1e-3)).unwrap();
    let restarts = RestartOptions { max_restarts: 2, ..Default::default() };
    let options = kinetik::SolverOptions { max_iterations: 3, ..SolverKind::Lm.options_for(&restarts) };
    let mut s = SolverKind::Lm.build(&SolverConfig { options: Some(options), restarts }).unwrap();
    for t in &targets {
        p.set_goal_target(id, *t).unwrap();
        let r = s.solve(&p, &rig.zero_pose()).unwrap();
        assert!(
            r.iterations <= 3 * (1 + r.restarts),
            "{} iterations over {} attempts of at most 3",
            r.iterations,
            1 + r.restarts
        );
    }
}

#[test]
fn solvers_that_never_abandon_use_every_restart() {
    // Regression: the restarts kept back to continue abandoned attempts went unused for CCD
    // (which never abandons), so `max_restarts: 2` ran one restart.
    let rig = rigs::two_limb(1.0, 0.7).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::new(5.0, 1.0, 0.0))).unwrap(); // unreachable: never a success
    for restarts in [1, 2, 7] {
        let config =
            SolverConfig { restarts: RestartOptions { max_restarts: restarts, ..Default::default() }, options: None };
        let r = SolverKind::Ccd.build(&config).unwrap().solve(&p, &[0.3, 0.2]).unwrap();
        assert_eq!(r.restarts, restarts, "{}", r.brief());
    }
}

/// The NAO-like humanoid URDF (crates/kinetik-urdf/tests/data/nao_like.urdf): torso root, fixed
/// gripper and sole frames, off-chain gripper joints with finger mimics, RHipYawPitch mimicking
/// LHipYawPitch.
const NAO_TIPS: [&str; 4] = ["l_gripper", "r_gripper", "l_sole", "r_sole"];

fn nao() -> Rig {
    let path = format!("{}/../crates/kinetik-urdf/tests/data/nao_like.urdf", env!("CARGO_MANIFEST_DIR"));
    let urdf = kinetik::urdf::load_file(path, &Default::default()).unwrap();
    urdf.chains("torso", &NAO_TIPS).unwrap()
}

/// The four tool frames of the NAO from the published offsets (Kofinas 2012, in metres) and the
/// joint axes, multiplied out here as plain rotations and translations: nothing from the URDF
/// or kinetik's kinematics. θ is in `kinetik joints` order: left arm (5), right arm (5), left leg
/// (6), right leg without its yaw (5); RHipYawPitch = LHipYawPitch.
fn nao_fk(q: &[f64]) -> [Isometry3<f64>; 4] {
    use kinetik::nalgebra::{Translation3, UnitQuaternion, Vector3};
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let chain = |links: &[([f64; 3], [f64; 3], f64)], tool: [f64; 3]| {
        let mut x = Isometry3::identity();
        for (xyz, axis, angle) in links {
            x *= Translation3::new(xyz[0], xyz[1], xyz[2]);
            x *= UnitQuaternion::from_scaled_axis(Vector3::from(*axis) * *angle);
        }
        x * Translation3::new(tool[0], tool[1], tool[2])
    };
    let arm = |s: f64, q: &[f64]| {
        chain(
            &[
                ([0.0, s * 0.098, 0.100], [0.0, 1.0, 0.0], q[0]),
                ([0.0; 3], [0.0, 0.0, 1.0], q[1]),
                ([0.105, s * 0.015, 0.0], [1.0, 0.0, 0.0], q[2]),
                ([0.0; 3], [0.0, 0.0, 1.0], q[3]),
                ([0.05595, 0.0, 0.0], [1.0, 0.0, 0.0], q[4]),
            ],
            [0.05775, 0.0, -0.01231],
        )
    };
    let leg = |s: f64, yaw: f64, q: &[f64]| {
        chain(
            &[
                ([0.0, s * 0.050, -0.085], [0.0, h, -s * h], yaw),
                ([0.0; 3], [1.0, 0.0, 0.0], q[0]),
                ([0.0; 3], [0.0, 1.0, 0.0], q[1]),
                ([0.0, 0.0, -0.100], [0.0, 1.0, 0.0], q[2]),
                ([0.0, 0.0, -0.1029], [0.0, 1.0, 0.0], q[3]),
                ([0.0; 3], [1.0, 0.0, 0.0], q[4]),
            ],
            [0.0, 0.0, -0.04519],
        )
    };
    [arm(1.0, &q[0..5]), arm(-1.0, &q[5..10]), leg(1.0, q[10], &q[11..16]), leg(-1.0, q[10], &q[16..21])]
}

fn nao_problem(rig: &Rig, q: &[f64]) -> Problem {
    let mut p = Problem::new(rig.clone());
    for (tip, x) in NAO_TIPS.iter().zip(nao_fk(q)) {
        p.add_goal(Goal::pose(rig.link_id(tip).unwrap(), x)).unwrap();
    }
    p
}

/// Whether θ meets all four NAO goals by the independent FK.
fn nao_met(q: &[f64], targets: &[Isometry3<f64>; 4]) -> bool {
    nao_fk(q).iter().zip(targets).all(|(x, t)| {
        (x.translation.vector - t.translation.vector).norm() <= POS_TOL && x.rotation.angle_to(&t.rotation) <= ROT_TOL
    })
}

#[test]
fn the_nao_like_urdf_is_its_published_geometry() {
    let rig = nao();
    assert_eq!(rig.dof(), 21);
    let b = Problem::new(rig.clone()).bounds().clone();
    let mut rng = SplitMix64::new(21);
    let mut q = vec![0.0; rig.dof()];
    for _ in 0..50 {
        sample_within(&b, &mut rng, &mut q);
        for (tip, x) in NAO_TIPS.iter().zip(nao_fk(&q)) {
            let k = link_pose(&rig, rig.link_id(tip).unwrap(), &q).unwrap();
            assert!((k.translation.vector - x.translation.vector).norm() < 1e-12, "{tip}");
            assert!(k.rotation.angle_to(&x.rotation) < 1e-7, "{tip}");
        }
    }
}

/// Issue 11's URDF humanoid target: ≥ 99 % of cold solves with 4 pose goals from the zero pose,
/// where both elbows sit on their limits (straight) and both knees are straight. Measured with the
/// defaults: LM 300 of 300 here (1000 of 1000 through `kinetik solve`, Gauss-Newton 999), checked
/// by the independent FK; the floor is 99 %.
#[test]
fn defaults_solve_the_nao_like_urdf_cold_from_straight_limbs() {
    let rig = nao();
    let zero = rig.zero_pose();
    assert!(zero[3] == -0.0349 && zero[8] == 0.0349, "the elbows start on their limits: {zero:?}");
    let b = Problem::new(rig.clone()).bounds().clone();
    let mut rng = SplitMix64::new(22);
    let mut q = vec![0.0; rig.dof()];
    let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let (mut ok, trials) = (0, 300);
    for _ in 0..trials {
        sample_within(&b, &mut rng, &mut q);
        let p = nao_problem(&rig, &q);
        let r = s.solve(&p, &zero).unwrap();
        let met = nao_met(&r.q, &nao_fk(&q)) && p.bounds().contains(&r.q, 0.0);
        assert!(met || !r.goals_met(POS_TOL, ROT_TOL), "a false success: {}", r.brief());
        ok += usize::from(met);
    }
    assert!(ok >= 297, "{ok}/{trials}");
}

/// A smooth joint path over `laps` laps of `frames` frames, 0.3 of each half-range about the
/// middle of the limits, and its largest per-frame joint step.
fn laps_path(rig: &Rig, seed: u64, frames: usize, laps: usize) -> (Vec<Vec<f64>>, f64) {
    let b = Problem::new(rig.clone()).bounds().clone();
    let mut rng = SplitMix64::new(seed);
    let phase: Vec<f64> = (0..rig.dof()).map(|_| rng.uniform(0.0, std::f64::consts::TAU)).collect();
    let path: Vec<Vec<f64>> = (0..frames * laps)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / frames as f64;
            (0..rig.dof())
                .map(|i| {
                    let (l, u) = kinetik::sampling::sampling_range(&b, i);
                    0.5 * (l + u) + 0.3 * 0.5 * (u - l) * (t + phase[i]).sin()
                })
                .collect()
        })
        .collect();
    let step = path.windows(2).flat_map(|w| w[0].iter().zip(&w[1]).map(|(a, c)| (a - c).abs())).fold(0.0, f64::max);
    (path, step)
}

/// Long tracks (issue 11, item 3): the facade's tracking defaults (`SolverKind::tracker`: Near
/// restarts, eq. 23, and the pull towards the middle of the limits) on five laps of a smooth
/// humanoid path, cold from the zero pose. Every frame meets its goals, and after the first
/// frame's posture has settled (30 frames) no frame moves a joint by more than three times the
/// path's largest step. Without the pull (eq. 23 alone) a joint drifts onto a limit in the
/// first lap and the track jumps 0.63 rad (38× the step; measured 2026-12-17).
#[test]
fn long_humanoid_tracks_do_not_drift_into_a_jump() {
    let rig = rigs::humanoid();
    let (path, step) = laps_path(&rig, 5, 240, 5);
    let mut tracker = SolverKind::Lm.tracker(humanoid_problem(&rig, &path[0]), &rig.zero_pose()).unwrap();
    let mut prev = rig.zero_pose();
    for (k, q) in path.iter().enumerate() {
        let r = humanoid_frame(&mut tracker, &rig, q);
        assert!(r.goals_met(POS_TOL, ROT_TOL), "frame {k}: {}", r.brief());
        let dq = r.q.iter().zip(&prev).map(|(a, c)| (a - c).abs()).fold(0.0, f64::max);
        assert!(k < 30 || dq <= 3.0 * step, "frame {k}: a joint moved {dq:.3} rad; the path's step is {step:.4}");
        prev.clone_from(&r.q);
    }
}

/// The NAO-like URDF tracking five laps warm from the path's first pose: every frame met (by the
/// independent FK), no frame above three times the path's step.
#[test]
fn the_nao_like_urdf_tracks_long_paths_without_jumps() {
    let rig = nao();
    let (path, step) = laps_path(&rig, 23, 240, 5);
    let mut tracker = SolverKind::Lm.tracker(nao_problem(&rig, &path[0]), &path[0]).unwrap();
    let mut prev = path[0].clone();
    for (k, q) in path.iter().enumerate().skip(1) {
        let targets = nao_fk(q);
        for (g, t) in targets.iter().enumerate() {
            tracker.set_target(kinetik::GoalId::from_index(g), *t).unwrap();
        }
        let r = tracker.step().unwrap();
        assert!(nao_met(&r.q, &targets), "frame {k}: {}", r.brief());
        let dq = r.q.iter().zip(&prev).map(|(a, c)| (a - c).abs()).fold(0.0, f64::max);
        assert!(dq <= 3.0 * step, "frame {k}: a joint moved {dq:.3} rad; the path's step is {step:.4}");
        prev.clone_from(&r.q);
    }
}

/// Regression (found by an adversarial pass): a Gaussian prior fitted to three poses, two of them
/// equal, is nearly singular (ridge 1e-6), so at weight 1e-3 it pins five directions of θ with a
/// stiffness of about 1e3. Every attempt's first stage ended at the same compromise, and the
/// goal-priority stage from there fell into a local minimum of the goals 5.3 mm off, so restarts
/// could not help: 0 % on a target the same solver meets without the prior. The goal stage now
/// also runs the goals alone from the attempt's own start. Target: the Panda's FK at the zero
/// pose (x 0.088, z 0.926, flange down), reachable within the limits (solved without the prior).
#[test]
fn a_near_singular_gaussian_prior_does_not_cost_a_reachable_goal() {
    use kinetik::nalgebra::{Quaternion, Translation3, UnitQuaternion};
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let t = Isometry3::from_parts(
        Translation3::new(0.088, 0.0, 0.926),
        UnitQuaternion::from_quaternion(Quaternion::new(0.0, 1.0, 0.0, 0.0)),
    );
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::pose(tip, t)).unwrap();
    let poses =
        vec![vec![0., 0., 0., -1., 0., 1., 0.], vec![0., 0., 0., -1., 0., 1., 0.], vec![0., 0., 0., -0.1, 0., 0., 0.]];
    p.add_term(kinetik::GaussianPrior::from_samples(&poses, 1e-3, 1e-6).unwrap()).unwrap();
    let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let r = s.solve(&p, &rig.zero_pose()).unwrap();
    let (dp, dr) = errors(&panda_fk(&r.q), &t);
    assert!(dp <= POS_TOL && dr <= ROT_TOL, "{dp:.3e} m, {dr:.3e} rad: {}", r.brief());
}
