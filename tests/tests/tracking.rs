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

fn track(name: &str, rig: Rig, goals: Vec<(LinkId, bool)>) -> f64 {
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
    let mut tr = Tracker::new(p, lm, &frames[0], 1e-6).unwrap();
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
    worst
}

#[test]
fn smooth_targets_give_continuous_joint_paths() {
    let panda = rigs::panda();
    let tip = panda.link_id(rigs::TIP).unwrap();
    track("panda", panda, vec![(tip, true)]);
    let ur5 = rigs::ur5();
    let tip = ur5.link_id(rigs::TIP).unwrap();
    track("ur5", ur5, vec![(tip, true)]);
    let h = rigs::humanoid();
    let goals = rigs::HUMANOID_EFFECTORS[..4].iter().map(|n| (h.link_id(n).unwrap(), false)).collect();
    track("humanoid", h, goals);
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
    tr.problem_mut().set_regularization_reference(reg, &q_star).unwrap();
    tr.set_target(g, target).unwrap();
    tr.reset(&q_star).unwrap();
    let r = tr.step().unwrap();
    assert!(r.max_position_error() < 1e-6 && r.max_rotation_error() < 1e-6, "{}", r.brief());
}
