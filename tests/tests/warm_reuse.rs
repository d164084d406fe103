//! GN and LM keep the last attempt's link frames and reuse them when the next solve starts at
//! that same θ on the same rig (a tracker's next frame), and they complete Jacobians lazily.
//! These tests check that the shortcuts never change an answer.
//!
//! References: a fresh evaluation of the problem at the start (its own workspace) for the
//! reported initial cost, and a fresh solver (nothing kept) for the whole result, which must be
//! identical bit for bit, since the kept frames are exactly the frames FK would recompute.

use kinetik::gauss_newton::GaussNewton;
use kinetik::kinematics::link_pose;
use kinetik::lm::LevenbergMarquardt;
use kinetik::{Goal, GoalTolerance, LinkId, Problem, Rig, SolveReport, Solver, SolverOptions, rigs};

fn options() -> SolverOptions {
    SolverOptions { goal_tolerance: Some(GoalTolerance { position: 1e-6, rotation: 1e-5 }), ..Default::default() }
}

/// A way to make a solver with nothing kept.
type Make = Box<dyn Fn() -> Box<dyn Solver>>;

fn solvers() -> Vec<(&'static str, Make)> {
    vec![
        (
            "lm",
            Box::new(|| {
                Box::new(LevenbergMarquardt::new(kinetik::lm::LmOptions { solver: options(), ..Default::default() }))
            }),
        ),
        (
            "gauss-newton",
            Box::new(|| {
                Box::new(GaussNewton::new(kinetik::gauss_newton::GaussNewtonOptions {
                    solver: options(),
                    ..Default::default()
                }))
            }),
        ),
    ]
}

fn pose_problem(rig: &Rig, q_target: &[f64]) -> (Problem, LinkId) {
    let tip = LinkId::new(rig.link_count() - 1);
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::pose(tip, link_pose(rig, tip, q_target).unwrap())).unwrap();
    p.add_term(kinetik::Regularization::toward_zero(rig.dof(), 1e-6)).unwrap();
    (p, tip)
}

fn fresh_cost(p: &Problem, q: &[f64]) -> f64 {
    p.cost(q, &mut p.workspace()).unwrap()
}

/// Two 7-joint chains with the same shape (so the solver keeps its scratch) but different link
/// lengths: starting the second where the first ended must not read the first rig's frames.
#[test]
fn kept_frames_are_never_read_for_another_rig() {
    let a = rigs::serial_chain(7, 0.1, false).unwrap();
    let b = rigs::serial_chain(7, 0.25, false).unwrap();
    let q_target: Vec<f64> = (0..7).map(|i| 0.3 + 0.1 * i as f64).collect();
    for (name, make) in solvers() {
        let mut solver = make();
        let mut report = SolveReport::default();
        let (pa, _) = pose_problem(&a, &q_target);
        solver.solve_into(&pa, &[0.1; 7], &mut report).unwrap();
        let end = report.q.clone();
        let (pb, tip) = pose_problem(&b, &q_target);
        solver.solve_into(&pb, &end, &mut report).unwrap();
        let expected = fresh_cost(&pb, &end);
        assert_eq!(report.initial_cost, expected, "{name}: initial cost from another rig's frames");
        // The claimed errors are those of an independent FK of the answer.
        let x = link_pose(&b, tip, &report.q).unwrap();
        let e = pb.goal(kinetik::GoalId::from_index(0)).unwrap().error_of(&x);
        assert_eq!(report.goal_errors[0], e, "{name}");
    }
}

/// A tracked path: each frame starts where the last ended (frames kept and reused, targets
/// moved); every result equals that of a fresh solver from the same start, bit for bit.
#[test]
fn reuse_gives_the_same_answers_as_a_fresh_solver() {
    let rig = rigs::panda();
    let mid = rig.mid_pose();
    for (name, make) in solvers() {
        let mut kept = make();
        let (mut p, _) = pose_problem(&rig, &mid);
        let id = kinetik::GoalId::from_index(0);
        let tip = rig.link_id(rigs::TIP).unwrap();
        let mut q = mid.clone();
        let mut report = SolveReport::default();
        let mut fresh_report = SolveReport::default();
        for f in 0..40 {
            let mut qt: Vec<f64> =
                mid.iter().enumerate().map(|(i, m)| m + 0.2 * (0.1 * f as f64 + i as f64).sin()).collect();
            rig.clamp(&mut qt);
            // Every fifth frame moves the arm's tip to a pose of the same rig from a different θ,
            // and every seventh starts from elsewhere (no reuse possible).
            p.set_goal_target(id, link_pose(&rig, tip, &qt).unwrap()).unwrap();
            if f % 7 == 3 {
                q = rig.zero_pose();
            }
            kept.solve_into(&p, &q, &mut report).unwrap();
            make().solve_into(&p, &q, &mut fresh_report).unwrap();
            assert_eq!(report.initial_cost, fresh_cost(&p, &q), "{name} frame {f}");
            assert_eq!(report.q, fresh_report.q, "{name} frame {f}");
            assert_eq!(report.final_cost, fresh_report.final_cost, "{name} frame {f}");
            assert_eq!(report.iterations, fresh_report.iterations, "{name} frame {f}");
            assert_eq!(report.termination, fresh_report.termination, "{name} frame {f}");
            q = report.q.clone();
        }
    }
}
