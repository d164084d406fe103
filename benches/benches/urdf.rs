//! Real-robot descriptions (issue 14): per-solve time of LM on the Panda, UR5 and xArm7-like
//! URDFs (fixed flange and tool frames included), from the zero pose, with the library's
//! defaults and with the 100 restarts of the comparison; and a warm tracking frame of
//! the NAO-like and G1-like humanoid URDFs and the G1 with Dex3-1 hands (33 joints on the goal
//! chains) with four pose goals (a small step along a smooth path).
//!
//! `cargo bench -p kinetik-benches --bench urdf`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use kinetik::Problem;
use kinetik::kinematics::link_pose;
use kinetik::{GoalId, RestartOptions, SolveReport, SolverConfig, SolverKind};
use kinetik_benches::{g1_dex3_problem, g1_problem, nao_problem, urdf_arm_cases};

fn arms(c: &mut Criterion) {
    let mut group = c.benchmark_group("urdf");
    group.sample_size(20).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    let configs = [
        ("defaults", SolverConfig::default()),
        (
            "restarts100",
            SolverConfig { options: None, restarts: RestartOptions { max_restarts: 100, ..Default::default() } },
        ),
    ];
    for mut case in urdf_arm_cases(256) {
        for (label, config) in &configs {
            let mut solver = SolverKind::Lm.build(config).expect("LM is compiled in");
            let mut report = SolveReport::default();
            let mut k = 0;
            group.bench_function(format!("{}/lm/{label}", case.name), |b| {
                b.iter(|| {
                    let t = case.targets[k % case.targets.len()];
                    k += 1;
                    case.problem.set_goal_target(case.goal, t).expect("finite target");
                    solver.solve_into(&case.problem, black_box(&case.q0), &mut report).expect("valid problem");
                    black_box(report.final_cost)
                })
            });
        }
    }
    group.finish();
}

fn humanoid_frame(c: &mut Criterion) {
    for (name, problem) in [("nao-urdf", nao_problem()), ("g1-urdf", g1_problem()), ("g1-dex3-urdf", g1_dex3_problem())]
    {
        tracker_frame(c, name, problem);
    }
}

/// A smooth path (0.3 of each half-range about the middle of the limits, 240 frames a lap);
/// each timed call is the tracker's next frame.
fn tracker_frame(c: &mut Criterion, name: &str, problem: Problem) {
    let rig = problem.rig().clone();
    let b = problem.bounds().clone();
    let tips: Vec<_> = problem.goals().iter().map(|g| g.link()).collect();
    let path: Vec<Vec<Vec<kinetik::nalgebra::Isometry3<f64>>>> = (0..240)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 240.0;
            let q: Vec<f64> = (0..rig.dof())
                .map(|i| {
                    let (l, u) = kinetik::sampling::sampling_range(&b, i);
                    0.5 * (l + u) + 0.15 * (u - l) * (t + i as f64).sin()
                })
                .collect();
            vec![tips.iter().map(|l| link_pose(&rig, *l, &q).expect("FK")).collect()]
        })
        .collect();
    let q0: Vec<f64> = (0..rig.dof())
        .map(|i| {
            let (l, u) = kinetik::sampling::sampling_range(&b, i);
            0.5 * (l + u) + 0.15 * (u - l) * (i as f64).sin()
        })
        .collect();
    let mut tracker = SolverKind::Lm.tracker(problem, &q0).expect("a tracker");
    let mut k = 0;
    let mut group = c.benchmark_group("urdf");
    group.sample_size(20).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    group.bench_function(format!("{name}/4-pose/tracker-frame"), |bch| {
        bch.iter(|| {
            k += 1;
            for (g, t) in path[k % path.len()][0].iter().enumerate() {
                tracker.set_target(GoalId::from_index(g), *t).expect("finite target");
            }
            black_box(tracker.step().expect("a frame").final_cost)
        })
    });
    group.finish();
}

criterion_group!(benches, arms, humanoid_frame);
criterion_main!(benches);
