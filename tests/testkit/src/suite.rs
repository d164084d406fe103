//! The seeded reachable-target suite and the report checks the solver tests share.
//!
//! Targets are the FK of configurations drawn within the limits, so they are reachable by
//! construction: the reference is independent of every solver.

use std::f64::consts::PI;

use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::Isometry3;
use kinetik_core::sampling::SplitMix64;
use kinetik_core::{Goal, Problem, Rig, SolveReport, Solver, Termination, rigs};

/// A configuration uniformly within the rig's limits (unlimited joints in [−π, π]).
pub fn random_q(rig: &Rig, rng: &mut SplitMix64) -> Vec<f64> {
    rig.limits()
        .iter()
        .map(|l| {
            rng.uniform(if l.lower.is_finite() { l.lower } else { -PI }, if l.upper.is_finite() { l.upper } else { PI })
        })
        .collect()
}

/// Checks the invariants every report must satisfy, whatever the outcome: finite θ inside the
/// bounds, finite costs, a termination, one error per goal, a Jacobian per iteration.
pub fn check_report(problem: &Problem, report: &SolveReport) {
    assert!(report.q.iter().all(|x| x.is_finite()), "NaN in θ: {}", report.brief());
    assert!(problem.bounds().contains(&report.q, 0.0), "θ outside the bounds: {:?}", report.q);
    assert!(report.final_cost.is_finite() && report.initial_cost.is_finite(), "{}", report.brief());
    assert!(report.termination != Termination::NotStarted);
    assert_eq!(report.goal_errors.len(), problem.goal_count());
    assert!(report.jacobian_evaluations >= report.iterations);
}

/// Successes and iterations over a suite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    /// Solves that met 1e-4 m and 1e-3 rad.
    pub successes: usize,
    /// Solves run.
    pub trials: usize,
    /// Iterations over all solves.
    pub iterations: usize,
}

impl Stats {
    /// The success rate.
    pub fn rate(&self) -> f64 {
        self.successes as f64 / self.trials as f64
    }

    /// Mean iterations per solve.
    pub fn mean_iterations(&self) -> f64 {
        self.iterations as f64 / self.trials as f64
    }

    /// Counts one finished solve.
    pub fn add(&mut self, report: &SolveReport) {
        self.trials += 1;
        self.iterations += report.iterations;
        self.successes += usize::from(report.goals_met(1e-4, 1e-3));
    }
}

/// Full-pose targets on `rig`'s tip from FK of `trials` seeded configurations, solved by
/// `solver` from the zero pose. Every report passes [`check_report`], never ends above its
/// initial cost, and then goes to `each` for the solver's own checks.
pub fn pose_suite(
    solver: &mut dyn Solver,
    rig: Rig,
    seed: u64,
    trials: usize,
    mut each: impl FnMut(&SolveReport),
) -> Stats {
    let tip = rig.link_id(rigs::TIP).expect("built-in arm rigs have a tip");
    let start = rig.zero_pose();
    let mut rng = SplitMix64::new(seed);
    let mut report = SolveReport::default();
    let mut stats = Stats { successes: 0, trials: 0, iterations: 0 };
    let mut problem = Problem::new(rig.clone());
    let goal = problem.add_goal(Goal::pose(tip, Isometry3::identity())).expect("tip goal");
    for _ in 0..trials {
        let q = random_q(&rig, &mut rng);
        problem.set_goal_target(goal, link_pose(&rig, tip, &q).expect("FK of a valid q")).expect("finite target");
        solver.solve_into(&problem, &start, &mut report).expect("a valid problem solves");
        check_report(&problem, &report);
        assert!(report.final_cost <= report.initial_cost, "{}", report.brief());
        each(&report);
        stats.add(&report);
    }
    stats
}

/// Position-only goals on 2–4 of the humanoid's effectors at the FK of `trials` seeded
/// configurations, solved by `solver` from the zero pose; every report passes [`check_report`]
/// and never ends above its initial cost.
pub fn humanoid_suite(solver: &mut dyn Solver, seed: u64, trials: usize) -> Stats {
    let rig = rigs::humanoid();
    let start = rig.zero_pose();
    let mut rng = SplitMix64::new(seed);
    let mut stats = Stats { successes: 0, trials: 0, iterations: 0 };
    for _ in 0..trials {
        let q = random_q(&rig, &mut rng);
        let k = 2 + (rng.next_u64() % 3) as usize;
        let first = (rng.next_u64() % 5) as usize;
        let mut problem = Problem::new(rig.clone());
        for e in 0..k {
            let link = rig.link_id(rigs::HUMANOID_EFFECTORS[(first + e) % 5]).expect("humanoid effector");
            let p = link_pose(&rig, link, &q).expect("FK of a valid q").translation.vector;
            problem.add_goal(Goal::position(link, p.into())).expect("finite target");
        }
        let report = solver.solve(&problem, &start).expect("a valid problem solves");
        check_report(&problem, &report);
        assert!(report.final_cost <= report.initial_cost, "{}", report.brief());
        stats.add(&report);
    }
    stats
}

/// `a` wrapped into [−π, π).
pub fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// The two-limb arm of the notes' eq. 2 (a = 1, b = 0.7) with a position goal at (tx, ty, 0):
/// its closest reachable point is analytic (docs/design.md, "The two-limb arm").
pub fn two_limb_problem(tx: f64, ty: f64) -> Problem {
    let rig = rigs::two_limb(1.0, 0.7).expect("valid lengths");
    let tip = rig.link_id(rigs::TIP).expect("two-limb tip");
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, kinetik_core::nalgebra::Point3::new(tx, ty, 0.0))).expect("finite target");
    p
}

/// A problem that starts at a singular configuration.
#[derive(Debug)]
pub struct SingularCase {
    /// What it is.
    pub label: &'static str,
    /// The problem.
    pub problem: Problem,
    /// The singular start.
    pub start: Vec<f64>,
    /// Whether its goal is reachable from the start by descent.
    pub reachable: bool,
}

/// Starts where J is singular: the UR5's zero pose (shoulder and wrist axes aligned) with a
/// reachable pose and with its own base as the target; a fully stretched spatial chain with
/// targets ahead beyond reach, folded back (reachable), and at the base (on the chain's line,
/// where the gradient is exactly zero).
pub fn singular_cases() -> Vec<SingularCase> {
    use kinetik_core::nalgebra::Point3;
    let ur5 = rigs::ur5();
    let tip = ur5.link_id(rigs::TIP).expect("UR5 tip");
    let target = link_pose(&ur5, tip, &[0.3, -1.2, 1.0, -0.5, 0.8, 0.2]).expect("FK");
    let mut pose = Problem::new(ur5.clone());
    pose.add_goal(Goal::pose(tip, target)).expect("finite target");
    let mut base = Problem::new(ur5.clone());
    base.add_goal(Goal::position(tip, Point3::origin())).expect("finite target");
    let mut cases = vec![
        SingularCase { label: "ur5 pose", problem: pose, start: ur5.zero_pose(), reachable: true },
        SingularCase { label: "ur5 base", problem: base, start: ur5.zero_pose(), reachable: false },
    ];
    let chain = rigs::serial_chain(6, 1.0 / 6.0, false).expect("valid chain");
    let ctip = chain.link_id(rigs::TIP).expect("chain tip");
    for (label, t, reachable) in [
        ("chain ahead", Point3::new(2.0, 0.0, 0.0), false),
        ("chain folded", Point3::new(0.3, 0.2, 0.1), true),
        ("chain base", Point3::origin(), false),
    ] {
        let mut p = Problem::new(chain.clone());
        p.add_goal(Goal::position(ctip, t)).expect("finite target");
        cases.push(SingularCase { label, problem: p, start: chain.zero_pose(), reachable });
    }
    cases
}

/// The two-limb arm with its elbow limited to [0.5, 1.0] and a target at (3, 1), beyond reach:
/// the unbounded optimum is the stretched arm (φ = 0), so a solver that only penalises the
/// limits ends just below 0.5 and must be clamped onto the bound. Returns the problem and the
/// analytic best cost with φ = 0.5: the tip's distance from the base is then
/// ρ = |a + b e^{iφ}|, so the closest point to a target at distance d costs (d − ρ)².
pub fn limited_two_limb() -> (Problem, f64) {
    let (tx, ty) = (3.0, 1.0);
    let mut p = two_limb_problem(tx, ty);
    p.set_bounds(1, 0.5, 1.0).expect("a valid interval");
    let rho = f64::hypot(1.0 + 0.7 * 0.5f64.cos(), 0.7 * 0.5f64.sin());
    (p, (f64::hypot(tx, ty) - rho).powi(2))
}
