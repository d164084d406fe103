//! Compares LM damping rules on the built-in arms: 2000 seeded reachable pose targets each, from
//! the zero pose, without and with restarts, each attempt stopping as the defaults do (every goal
//! within a tenth of the success tolerances); success means 1e-4 m, 1e-3 rad, within limits.
//! The default (`Damping::default()`) is the best rule this measured (docs/benchmarks.md).
//!
//! `cargo run --release -p kinetik-lm --example damping`
use kinetik_core::kinematics::link_pose;
use kinetik_core::sampling::{SplitMix64, sample_within};
use kinetik_core::{
    Goal, GoalTolerance, Problem, RestartOptions, Restarting, SolveReport, Solver, SolverOptions, rigs,
};
use kinetik_lm::{Damping, LevenbergMarquardt, LmOptions};
use std::time::Instant;

fn main() {
    let rules = [
        ("nielsen 1e-3", Damping::Nielsen { tau: 1e-3 }, false, None),
        ("nielsen 1e-1", Damping::Nielsen { tau: 1e-1 }, false, None),
        ("nielsen 1e-1 +M", Damping::Nielsen { tau: 1e-1 }, true, None),
        ("nielsen 1", Damping::Nielsen { tau: 1.0 }, false, None),
        ("chan 0.03", Damping::Chan { scale: 0.03 }, false, None),
        ("chan 0.05", Damping::Chan { scale: 0.05 }, false, None),
        ("chan 0.1", Damping::Chan { scale: 0.1 }, false, None),
        ("chan 0.1 +M", Damping::Chan { scale: 0.1 }, true, None),
        ("chan 0.3", Damping::Chan { scale: 0.3 }, false, None),
        ("chan 1", Damping::Chan { scale: 1.0 }, false, None),
        ("sugihara 1e-3", Damping::Sugihara { bias: 1e-3 }, false, None),
        ("wampler 1e-3", Damping::Wampler { lambda: 1e-3 }, false, None),
        // The slow fixed-λ rules with LM's own stagnation rule instead of their default.
        ("sugihara, LM stag.", Damping::Sugihara { bias: 1e-3 }, false, Some(kinetik_lm::STAGNATION)),
        ("wampler, LM stag.", Damping::Wampler { lambda: 1e-3 }, false, Some(kinetik_lm::STAGNATION)),
    ];

    for (rname, rig) in [("panda", rigs::panda()), ("ur5", rigs::ur5())] {
        let tip = rig.link_id(rigs::TIP).unwrap();
        let mut p = Problem::new(rig.clone());
        let g = p.add_goal(Goal::pose(tip, link_pose(&rig, tip, &rig.mid_pose()).unwrap())).unwrap();
        let mut rng = SplitMix64::new(42);
        let mut targets = vec![];
        let mut q = vec![0.0; rig.dof()];
        for _ in 0..2000 {
            sample_within(p.bounds(), &mut rng, &mut q);
            targets.push(link_pose(&rig, tip, &q).unwrap());
        }
        for restarts in [0usize, 100] {
            for (name, d, sc, stagnation) in rules {
                // The defaults' stop (`SolverKind::options_for`): a tenth of the success tolerances.
                let solver = SolverOptions {
                    goal_tolerance: Some(GoalTolerance { position: 1e-5, rotation: 1e-4 }),
                    ..Default::default()
                };
                let lm = LevenbergMarquardt::new(LmOptions {
                    solver,
                    damping: d,
                    marquardt_scaling: sc,
                    ..Default::default()
                });
                let options = RestartOptions { max_restarts: restarts, seed: 1, stagnation, ..Default::default() };
                let mut s = Restarting::new(lm, options, None);
                let mut rep = SolveReport::default();
                let q0 = rig.zero_pose();
                let mut times = vec![];
                let mut ok = 0;
                let (mut iters, mut evals) = (0, 0);
                for t in &targets {
                    p.set_goal_target(g, *t).unwrap();
                    let st = Instant::now();
                    s.solve_into(&p, &q0, &mut rep).unwrap();
                    times.push(st.elapsed().as_nanos() as f64 / 1000.0);
                    iters += rep.iterations;
                    evals += rep.residual_evaluations;
                    if rep.goals_met(1e-4, 1e-3) && p.bounds().contains(&rep.q, 0.0) {
                        ok += 1;
                    }
                }
                times.sort_by(|a, b| a.partial_cmp(b).unwrap());
                let mean = times.iter().sum::<f64>() / times.len() as f64;
                println!(
                    "{rname:6} restarts {restarts:3} {name:18} success {:6.2}%  median {:7.1} us  p95 {:7.1}  mean {:7.1}  iters {:.1}  evals {:.1}",
                    100.0 * ok as f64 / targets.len() as f64,
                    times[times.len() / 2],
                    times[times.len() * 95 / 100],
                    mean,
                    iters as f64 / targets.len() as f64,
                    evals as f64 / targets.len() as f64
                );
            }
        }
    }
}
