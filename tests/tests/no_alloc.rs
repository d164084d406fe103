//! A counting global allocator shows that a warm native solve — same solver, same report, new
//! target — allocates nothing, with and without restarts, in the primal and dual (m×m) forms,
//! and so does a tracker frame.

use kinetik_core::nalgebra::Isometry3;
use kinetik_core::{
    Goal, Problem, Regularization, RestartOptions, Restarting, SolveReport, Solver, SolverOptions, rigs,
};
use kinetik_testkit::allocations_in;
use kinetik_tests::reachable_targets;

#[global_allocator]
static GLOBAL: kinetik_testkit::CountingAllocator = kinetik_testkit::CountingAllocator;

fn native(restarts: usize) -> Vec<(&'static str, Box<dyn Solver>)> {
    let restarts = RestartOptions { max_restarts: restarts, seed: 3, ..Default::default() };
    let solver = SolverOptions { record_history: true, ..Default::default() };
    let lm =
        kinetik::lm::LevenbergMarquardt::new(kinetik::lm::LmOptions { solver: solver.clone(), ..Default::default() });
    let gn = kinetik::gauss_newton::GaussNewton::new(kinetik::gauss_newton::GaussNewtonOptions {
        solver,
        ..Default::default()
    });
    vec![
        ("lm", Box::new(Restarting::new(lm, restarts.clone(), None))),
        ("gauss-newton", Box::new(Restarting::new(gn, restarts, None))),
    ]
}

#[test]
fn counter_sees_allocations() {
    assert!(allocations_in(|| drop(std::hint::black_box(vec![1u8; 10]))) >= 1);
}

#[test]
fn warm_native_solves_allocate_nothing() {
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tip, Isometry3::identity())).unwrap();
    let reg = p.add_term(Regularization::toward_zero(7, 1e-9)).unwrap();
    let targets = reachable_targets(&rig, p.bounds(), tip, 40, 5);
    let q0 = rig.zero_pose();
    for restarts in [0, 20] {
        for (name, mut s) in native(restarts) {
            let mut report = SolveReport::default();
            // Warm-up: buffers grow to their final size (history capacity included).
            for t in &targets {
                p.set_goal_target(g, *t).unwrap();
                s.solve_into(&p, &q0, &mut report).unwrap();
            }
            let mut iterations = 0;
            let n = allocations_in(|| {
                for t in &targets {
                    p.set_goal_target(g, *t).unwrap();
                    p.set_regularization_reference(reg, &q0).unwrap();
                    s.solve_into(&p, &q0, &mut report).unwrap();
                    iterations += report.iterations;
                }
            });
            assert!(iterations > 0);
            assert_eq!(n, 0, "{name} (restarts {restarts}) allocated {n} times in 40 warm solves");
        }
    }
}

/// The dual (m×m) form with pinned steps: the humanoid with four position goals (12 rows, 29
/// parameters), with restarts.
#[test]
fn warm_dual_form_solves_allocate_nothing() {
    let rig = rigs::humanoid();
    let links: Vec<_> = rigs::HUMANOID_EFFECTORS[..4].iter().map(|n| rig.link_id(n).unwrap()).collect();
    let mut p = Problem::new(rig.clone());
    let ids: Vec<_> = links
        .iter()
        .map(|l| p.add_goal(Goal::position(*l, kinetik_core::nalgebra::Point3::origin())).unwrap())
        .collect();
    let mut k = kinetik_core::Kinematics::new(&rig);
    let mut rng = kinetik_core::sampling::SplitMix64::new(9);
    let mut q = vec![0.0; rig.dof()];
    let targets: Vec<Vec<Isometry3<f64>>> = (0..20)
        .map(|_| {
            kinetik_core::sampling::sample_within(p.bounds(), &mut rng, &mut q);
            k.update(&rig, &q).unwrap();
            links.iter().map(|l| *k.frame(*l)).collect()
        })
        .collect();
    let q0 = rig.mid_pose();
    for (name, mut s) in native(10) {
        let mut report = SolveReport::default();
        let run = |s: &mut Box<dyn Solver>, report: &mut SolveReport, p: &mut Problem| {
            for t in &targets {
                for (id, x) in ids.iter().zip(t) {
                    p.set_goal_target(*id, *x).unwrap();
                }
                s.solve_into(p, &q0, report).unwrap();
            }
        };
        run(&mut s, &mut report, &mut p);
        let n = allocations_in(|| run(&mut s, &mut report, &mut p));
        assert_eq!(n, 0, "{name} allocated {n} times in 20 warm humanoid solves");
    }
}

/// Tracking, where each frame starts from the frames the last one kept.
#[test]
fn tracker_frames_allocate_nothing() {
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mid = rig.mid_pose();
    let path: Vec<Isometry3<f64>> = (0..60)
        .map(|f| {
            let q: Vec<f64> =
                mid.iter().enumerate().map(|(i, m)| m + 0.2 * (0.05 * f as f64 + i as f64).sin()).collect();
            kinetik_core::kinematics::link_pose(&rig, tip, &q).unwrap()
        })
        .collect();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tip, path[0])).unwrap();
    let lm = kinetik::lm::LevenbergMarquardt::new(kinetik::lm::LmOptions {
        solver: SolverOptions {
            goal_tolerance: Some(kinetik_core::GoalTolerance { position: 1e-5, rotation: 1e-4 }),
            ..Default::default()
        },
        ..Default::default()
    });
    let mut tracker = kinetik_core::Tracker::new(p, lm, &mid, 1e-6).unwrap();
    for t in &path[..30] {
        tracker.set_target(g, *t).unwrap();
        tracker.step().unwrap();
    }
    let n = allocations_in(|| {
        for t in &path[30..] {
            tracker.set_target(g, *t).unwrap();
            tracker.step().unwrap();
        }
    });
    assert_eq!(n, 0, "tracker allocated {n} times in 30 frames");
}

/// Batch solves from nearby solutions: the memory's search and insert, and a restarting solve
/// from guesses, allocate nothing once set up.
#[test]
fn nearest_starts_allocate_nothing() {
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tip, Isometry3::identity())).unwrap();
    let targets = reachable_targets(&rig, p.bounds(), tip, 40, 9);
    let q0 = rig.zero_pose();
    let mut memory = kinetik::nearest::NearestSolutions::new(1, rig.dof(), 16, true);
    let (mut s, _) = native(20).into_iter().map(|(n, s)| (s, n)).next().unwrap();
    let mut report = SolveReport::default();
    let mut pass = |memory: &mut kinetik::nearest::NearestSolutions, report: &mut SolveReport| {
        let mut tried = 0;
        for t in &targets {
            p.set_goal_target(g, *t).unwrap();
            let mut starts = [&[][..]; kinetik::nearest::GUESSES];
            let n = memory.nearest_into(std::slice::from_ref(t), &mut starts);
            tried += n;
            s.solve_with_guesses(&p, &starts[..n], &q0, report).unwrap();
            let q: [f64; 7] = report.q[..].try_into().unwrap();
            memory.remember(std::slice::from_ref(t), &q);
        }
        tried
    };
    pass(&mut memory, &mut report); // warm-up
    let mut tried = 0;
    let n = allocations_in(|| tried = pass(&mut memory, &mut report));
    assert!(tried > 40, "the guesses were not used");
    assert_eq!(n, 0, "{n} allocations in 40 solves from nearest starts");
}
