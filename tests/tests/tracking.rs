//! Tracking (eq. 23): smooth target paths give continuous joint paths — no jump to another
//! solution branch while the target moves smoothly.
//!
//! Reference: the target path is FK of a smooth joint path q*(t), so at every frame the tracked
//! solution could stay within the target's motion times the arm's local inverse gain; a branch
//! jump shows as one frame whose joint change is far larger than the target's motion. The bound
//! asserted, max|Δθ| ≤ K·(Σ‖Δp‖ + Σ‖Δr‖) with K = 5 rad per (m + rad), about 3× the largest ratio measured (1.6, UR5), is documented in
//! docs/design.md ("Tracking").

use kinetik::kinematics::Kinematics;
use kinetik::nalgebra::{Isometry3, Point3};
use kinetik::{Goal, LinkId, Problem, Rig, Tracker, rigs};

const K: f64 = 5.0;

fn path(rig: &Rig, frames: usize) -> Vec<Vec<f64>> {
    let mid = rig.mid_pose();
    let n = rig.dof();
    (0..frames)
        .map(|t| {
            let mut q: Vec<f64> =
                (0..n).map(|i| mid[i] + 0.4 * (0.02 * t as f64 * (1.0 + 0.13 * i as f64) + i as f64).sin()).collect();
            rig.clamp(&mut q);
            q
        })
        .collect()
}

/// Tracks a smooth path; returns the largest joint change per unit of target motion and the
/// iterations per frame.
fn track(name: &str, rig: Rig, goals: Vec<(LinkId, bool)>, predict: bool) -> (f64, f64) {
    let frames = path(&rig, 300);
    let mut k = Kinematics::new(&rig);
    let targets: Vec<Vec<Isometry3<f64>>> = frames
        .iter()
        .map(|q| {
            k.update(&rig, q).unwrap();
            goals.iter().map(|(l, _)| *k.frame(*l)).collect()
        })
        .collect();
    let mut p = Problem::new(rig.clone());
    let ids: Vec<_> = goals
        .iter()
        .zip(&targets[0])
        .map(|((l, pose), t)| {
            p.add_goal(if *pose { Goal::pose(*l, *t) } else { Goal::position(*l, Point3::from(t.translation.vector)) })
                .unwrap()
        })
        .collect();
    // Each frame stops once every goal is within 1e-5 m and 1e-4 rad (ten times tighter than the
    // success tolerances of the benchmarks).
    let lm = kinetik::lm::LevenbergMarquardt::new(kinetik::lm::LmOptions {
        solver: kinetik::SolverOptions {
            goal_tolerance: Some(kinetik::GoalTolerance { position: 1e-5, rotation: 1e-4 }),
            ..Default::default()
        },
        ..Default::default()
    });
    let mut tr = Tracker::new(p, lm, &frames[0], 1e-6).unwrap().with_prediction(predict);
    let mut worst: f64 = 0.0;
    let mut prev = tr.q().to_vec();
    let (mut iters, mut evals) = (0, 0);
    for f in 1..frames.len() {
        for (id, t) in ids.iter().zip(&targets[f]) {
            tr.set_target(*id, *t).unwrap();
        }
        let r = tr.step().unwrap();
        iters += r.iterations;
        evals += r.residual_evaluations;
        // ε‖θ − θ_old‖² pulls against the goals, so a frame may also end at the regularised
        // minimum, a little short of the goal tolerance: check the success tolerances.
        assert!(r.max_position_error() <= 1e-4 && r.max_rotation_error() <= 1e-3, "{name} frame {f}: {}", r.brief());
        let motion: f64 = targets[f]
            .iter()
            .zip(&targets[f - 1])
            .zip(&goals)
            .map(|((a, b), (_, pose))| {
                (a.translation.vector - b.translation.vector).norm()
                    + if *pose { a.rotation.angle_to(&b.rotation) } else { 0.0 }
            })
            .sum();
        let dq = tr.q().iter().zip(&prev).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        worst = worst.max(dq / motion.max(1e-12));
        prev.copy_from_slice(tr.q());
    }
    let n = (frames.len() - 1) as f64;
    println!(
        "{name}: largest joint change per unit of target motion {worst:.2}; {:.1} iterations, {:.1} evaluations per frame",
        iters as f64 / n,
        evals as f64 / n
    );
    assert!(worst <= K, "{name}: a frame moved the joints {worst} × the target motion");
    (worst, iters as f64 / n)
}

#[test]
fn smooth_targets_give_continuous_joint_paths() {
    let panda = rigs::panda();
    let tip = panda.link_id(rigs::TIP).unwrap();
    track("panda", panda, vec![(tip, true)], true);
    let ur5 = rigs::ur5();
    let tip = ur5.link_id(rigs::TIP).unwrap();
    track("ur5", ur5, vec![(tip, true)], true);
    let h = rigs::humanoid();
    let goals = rigs::HUMANOID_EFFECTORS[..4].iter().map(|n| (h.link_id(n).unwrap(), false)).collect();
    track("humanoid", h, goals, true);
}

/// `Tracker::step`'s predicted start (`predicted_start`): on the same smooth paths a frame
/// takes fewer iterations than from θ_old, and the joint path stays as continuous (`track`'s
/// bound). Reference for the saving: a frame from θ_old starts a whole frame's motion from its
/// solution, a predicted one only the path's second difference away, so LM's first step lands
/// within the goal tolerance more often (measured: 1.9–2.1 steps per frame from θ_old).
#[test]
fn predicted_starts_save_iterations_on_smooth_paths() {
    let panda = rigs::panda();
    let ur5 = rigs::ur5();
    let h = rigs::humanoid();
    type Case = (&'static str, Rig, Vec<(LinkId, bool)>);
    let cases: Vec<Case> = vec![
        ("panda", panda.clone(), vec![(panda.link_id(rigs::TIP).unwrap(), true)]),
        ("ur5", ur5.clone(), vec![(ur5.link_id(rigs::TIP).unwrap(), true)]),
        ("humanoid", h.clone(), rigs::HUMANOID_EFFECTORS[..4].iter().map(|n| (h.link_id(n).unwrap(), false)).collect()),
    ];
    for (name, rig, goals) in cases {
        let (_, plain) = track(name, rig.clone(), goals.clone(), false);
        let (_, predicted) = track(name, rig, goals, true);
        assert!(
            predicted <= 0.8 * plain,
            "{name}: {predicted:.2} iterations per frame predicted, {plain:.2} from θ_old"
        );
    }
}

/// `predicted_start` against its definition: `2a − b` while every parameter moved by at most
/// `PREDICTION_LIMIT`, `a` once one moved more (a cut).
#[test]
fn predicted_start_repeats_small_changes_only() {
    let (a, b) = ([0.5, -0.2, 1.0], [0.45, -0.25, 1.08]);
    let mut s = [0.0; 3];
    kinetik::predicted_start(&a, &b, &mut s);
    for k in 0..3 {
        assert!((s[k] - (2.0 * a[k] - b[k])).abs() < 1e-15, "{s:?}");
    }
    let cut = [0.45, -0.25, 1.0 - 1.5 * kinetik::PREDICTION_LIMIT];
    kinetik::predicted_start(&a, &cut, &mut s);
    assert_eq!(s, a, "after a change above the limit the start is the last solution");
}

/// `reset` jumps to a pose clamped into the bounds (reference: `Rig::clamp` of the same pose),
/// `problem_mut` moves another term's reference between frames, and a frame after a cut still
/// meets its goal.
#[test]
fn reset_and_problem_mut_between_frames() {
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let q_star = rig.mid_pose();
    let target = kinetik::kinematics::link_pose(&rig, tip, &q_star).unwrap();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tip, target)).unwrap();
    let reg = p.add_term(kinetik::Regularization::toward(rig.zero_pose(), 1e-9)).unwrap();
    let lm = kinetik::lm::LevenbergMarquardt::default();
    let mut tr = Tracker::new(p, lm, &rig.zero_pose(), 1e-6).unwrap();
    let far = vec![10.0; 7];
    tr.reset(&far).unwrap();
    let mut expected = far.clone();
    rig.clamp(&mut expected);
    assert_eq!(tr.q(), expected.as_slice());
    assert!(tr.reset(&[0.0; 3]).is_err(), "a wrong length is an error");
    // Regression: a refused reset emptied θ_old, and the next frame panicked.
    assert_eq!(tr.q(), expected.as_slice(), "a refused reset leaves θ_old as it was");
    tr.step().unwrap();
    tr.problem_mut().set_regularization_reference(reg, &q_star).unwrap();
    tr.set_target(g, target).unwrap();
    tr.reset(&q_star).unwrap();
    let r = tr.step().unwrap();
    assert!(r.max_position_error() < 1e-6 && r.max_rotation_error() < 1e-6, "{}", r.brief());
}

/// The two-limb arm (a = 1, b = 0.5) with a position goal at its tip's place at q₀ = (0.3, 0.8),
/// and the next frame's target: the tip at q₁ = (0.5, 0.6), so q₁ solves it exactly.
fn two_limb_frames() -> (Problem, kinetik::GoalId, [f64; 2], [f64; 2], Isometry3<f64>) {
    let rig = rigs::two_limb(1.0, 0.5).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let (q0, q1) = ([0.3, 0.8], [0.5, 0.6]);
    let at = |q: &[f64]| Point3::from(kinetik::kinematics::link_pose(&rig, tip, q).unwrap().translation.vector);
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::position(tip, at(&q0))).unwrap();
    let next = Isometry3::from_parts(at(&q1).coords.into(), Default::default());
    (p, g, q0, q1, next)
}

/// `Tracker::with_smoothing_weights`: eq. 23 with one weight per parameter. From the frame's
/// solution the cost is `Σ εᵢ (θᵢ − θ_old,i)²` alone, computed here by hand with two weights a
/// thousand times apart (a scalar ε would weigh both moves alike); bad weights are refused.
#[test]
fn per_parameter_smoothing_weighs_each_parameter_by_its_own_weight() {
    let problem = || two_limb_frames().0;
    let (p, g, q0, q1, next) = two_limb_frames();
    let w = [1e-7, 1e-10];
    let lm = kinetik::lm::LevenbergMarquardt::default;
    let mut tr = Tracker::with_smoothing_weights(p, lm(), &q0, w.to_vec()).unwrap();
    tr.step().unwrap();
    let last = tr.q().to_vec();
    tr.set_target(g, next).unwrap();
    let r = tr.step_from(&q1).unwrap().clone();
    let expected = w[0] * (r.q[0] - last[0]).powi(2) + w[1] * (r.q[1] - last[1]).powi(2);
    assert!((r.final_cost - expected).abs() < 1e-3 * expected, "cost {:e}, Σ εᵢ Δθᵢ² = {expected:e}", r.final_cost);
    let scalar = w[0] * ((r.q[0] - last[0]).powi(2) + (r.q[1] - last[1]).powi(2));
    assert!((r.final_cost - scalar).abs() > 0.1 * scalar, "the second weight counts: {:e} vs {scalar:e}", r.final_cost);
    // All zero: no term (the cost at the solution is the goal's alone, zero).
    let mut none = Tracker::with_smoothing_weights(problem(), lm(), &q0, vec![0.0, 0.0]).unwrap();
    none.step().unwrap();
    none.set_target(g, next).unwrap();
    assert!(none.step_from(&q1).unwrap().final_cost < 1e-20);
    for bad in [vec![-1.0, 0.0], vec![f64::NAN, 0.0], vec![1.0], vec![0.0], vec![1.0, 1.0, 1.0]] {
        assert!(Tracker::with_smoothing_weights(problem(), lm(), &q0, bad.clone()).is_err(), "{bad:?} accepted");
    }
}

/// `Tracker::step_from`: the frame starts where the caller says, while eq. 23's reference stays
/// the last frame's solution. Two-limb arm (a = 1, b = 0.5), smoothing ε: from the exact
/// solution q₁ of the new target, the solve ends there (its goal residual is zero and ε is too
/// small to move it measurably), and its cost is then ε‖q₁ − q₀‖² with q₀ the last solution —
/// computed here by hand. Were the reference the start, the cost would be 0.
#[test]
fn step_from_starts_where_told_and_smooths_towards_the_last_frame() {
    let (p, g, q0, q1, next) = two_limb_frames();
    let eps = 1e-10;
    let mut tr = Tracker::new(p, kinetik::lm::LevenbergMarquardt::default(), &q0, eps).unwrap();
    tr.step().unwrap();
    let last = tr.q().to_vec();
    assert!((last[0] - q0[0]).abs() < 1e-6 && (last[1] - q0[1]).abs() < 1e-6, "{last:?}");
    tr.set_target(g, next).unwrap();
    let r = tr.step_from(&q1).unwrap().clone();
    for (k, (got, want)) in r.q.iter().zip(q1).enumerate() {
        assert!((got - want).abs() < 1e-6, "θ[{k}] = {got}, started at the solution {want}");
    }
    let expected = eps * ((q1[0] - last[0]).powi(2) + (q1[1] - last[1]).powi(2));
    assert!((r.final_cost - expected).abs() < 1e-3 * expected, "cost {:e}, ε‖q₁ − q₀‖² = {expected:e}", r.final_cost);
    assert_eq!(tr.q(), r.q.as_slice(), "the solution is the next frame's θ_old");
}
