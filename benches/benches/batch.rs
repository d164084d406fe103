//! Batch throughput over threads (`kinetik::batch`, feature `parallel`): 2000 Panda pose targets
//! solved by native LM with 50 restarts, on 1 and on 2 threads. Each thread builds its own
//! problem, solver and report once; the ratio of the two medians is the speed-up. A third case,
//! plain scoped threads on two fixed halves, is the reference `batch` was measured against.
//!
//! `cargo bench -p kinetik-benches --bench batch`

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use kinetik::lm::LevenbergMarquardt;
use kinetik::{Goal, Problem, RestartOptions, Restarting, SolveReport, Solver, rigs};
use kinetik_benches::arm_cases;

fn bench(c: &mut Criterion) {
    let case = arm_cases(2000).into_iter().next().expect("the panda case comes first");
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).expect("tip");
    let mut group = c.benchmark_group("batch");
    group.sample_size(10).measurement_time(Duration::from_secs(6)).warm_up_time(Duration::from_secs(1));
    for threads in [1usize, 2] {
        group.bench_function(format!("panda-2000/threads-{threads}"), |b| {
            b.iter(|| {
                let init = || {
                    let mut p = Problem::new(rig.clone());
                    let g = p.add_goal(Goal::pose(tip, case.targets[0])).expect("valid goal");
                    let restarts = RestartOptions { max_restarts: 50, seed: 1, ..Default::default() };
                    (p, g, Restarting::new(LevenbergMarquardt::default(), restarts, None), SolveReport::default())
                };
                let out = kinetik::batch::map_chunks(&case.targets, threads, init, |(p, g, s, r), _, t| {
                    p.set_goal_target(*g, *t).expect("finite target");
                    s.solve_into(p, &case.q0, r).expect("valid problem");
                    r.final_cost
                });
                std::hint::black_box(out)
            })
        });
    }
    // Plain scoped threads on two fixed halves: the reference `batch` was measured against.
    group.bench_function("panda-2000/scoped-threads-2", |b| {
        b.iter(|| {
            let half = case.targets.len() / 2;
            let run = |targets: &[kinetik::nalgebra::Isometry3<f64>]| {
                let mut p = Problem::new(rig.clone());
                let g = p.add_goal(Goal::pose(tip, targets[0])).expect("valid goal");
                let restarts = RestartOptions { max_restarts: 50, seed: 1, ..Default::default() };
                let mut s = Restarting::new(LevenbergMarquardt::default(), restarts, None);
                let mut r = SolveReport::default();
                targets
                    .iter()
                    .map(|t| {
                        p.set_goal_target(g, *t).expect("finite target");
                        s.solve_into(&p, &case.q0, &mut r).expect("valid problem");
                        r.final_cost
                    })
                    .sum::<f64>()
            };
            std::thread::scope(|sc| {
                let a = sc.spawn(|| run(&case.targets[..half]));
                let b = run(&case.targets[half..]);
                std::hint::black_box(a.join().expect("thread") + b)
            })
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
