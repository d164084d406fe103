//! Starts from nearby solutions: `Solver::solve_with_guesses` (the order of the starts) and
//! `kinetik::nearest` (the search, the memory's bounds, blocks and threads).
//!
//! Reference values: solutions are the seeded configurations the targets are the FK of, and the
//! search is checked against a brute-force sort with the rotation angle from nalgebra's
//! `angle_to` (not the quaternion shortcut the search uses).

use kinetik::nearest::{self, NearestSolutions, ROTATION_LENGTH};
use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::sampling::{SplitMix64, sample_within};
use kinetik_core::{Goal, Problem, RestartOptions, Restarting, SolveReport, Solver, SolverOptions, rigs};
use proptest::prelude::*;

fn lm(max_iterations: usize) -> kinetik::lm::LevenbergMarquardt {
    kinetik::lm::LevenbergMarquardt::new(kinetik::lm::LmOptions {
        solver: SolverOptions { max_iterations, ..Default::default() },
        ..Default::default()
    })
}

/// Seeded configurations with their tip poses.
type Cases = Vec<(Vec<f64>, Isometry3<f64>)>;

/// The Panda with one pose goal, and `n` seeded configurations with their tip poses.
fn panda(n: usize, seed: u64) -> (Problem, kinetik_core::GoalId, Cases) {
    let rig = rigs::panda();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tip, Isometry3::identity())).unwrap();
    let mut rng = SplitMix64::new(seed);
    let cases = (0..n)
        .map(|_| {
            let mut q = vec![0.0; rig.dof()];
            sample_within(p.bounds(), &mut rng, &mut q);
            let t = link_pose(&rig, tip, &q).unwrap();
            (q, t)
        })
        .collect();
    (p, g, cases)
}

#[test]
fn no_guesses_is_the_plain_solve() {
    let (mut p, g, cases) = panda(60, 1);
    let q0 = p.rig().zero_pose();
    let mut a = Restarting::new(lm(100), RestartOptions::default(), None);
    let mut b = Restarting::new(lm(100), RestartOptions::default(), None);
    let (mut ra, mut rb) = (SolveReport::default(), SolveReport::default());
    let mut restarted = 0;
    for (_, t) in &cases {
        p.set_goal_target(g, *t).unwrap();
        a.solve_into(&p, &q0, &mut ra).unwrap();
        b.solve_with_guesses(&p, &[], &q0, &mut rb).unwrap();
        assert_eq!((ra.q.clone(), ra.iterations, ra.restarts), (rb.q.clone(), rb.iterations, rb.restarts));
        restarted += usize::from(ra.restarts > 0);
    }
    assert!(restarted >= 5, "only {restarted} of 60 restarted: the comparison misses the restart path");
}

#[test]
fn a_guess_that_solves_the_target_is_the_only_attempt() {
    let (mut p, g, cases) = panda(40, 2);
    let q0 = p.rig().zero_pose();
    let mut s = Restarting::new(lm(100), RestartOptions::default(), None);
    let mut r = SolveReport::default();
    for (q, t) in &cases {
        p.set_goal_target(g, *t).unwrap();
        s.solve_with_guesses(&p, &[q], &q0, &mut r).unwrap();
        assert_eq!(r.restarts, 0);
        assert!(r.iterations <= 1, "{} iterations from the exact solution", r.iterations);
        assert!(r.goal_errors[0].position < 1e-9);
    }
}

#[test]
fn the_callers_start_comes_after_the_guesses_and_before_any_sample() {
    // One iteration per attempt: from a far guess no attempt can meet the tolerance, from the
    // exact solution (given as q0) the first one does. So the solve succeeds at restart k
    // exactly when q0 is tried k-th, after the k guesses but the first.
    let (mut p, g, cases) = panda(20, 3);
    let far = |q: &[f64]| q.iter().map(|x| -x * 0.5 + 1.0).collect::<Vec<f64>>();
    for k in 1..=3 {
        let mut s = Restarting::new(lm(1), RestartOptions { max_restarts: 10, ..Default::default() }, None);
        let mut r = SolveReport::default();
        for (q, t) in &cases {
            p.set_goal_target(g, *t).unwrap();
            let guesses: Vec<Vec<f64>> = (0..k).map(|i| far(q).iter().map(|x| x + 0.1 * i as f64).collect()).collect();
            let refs: Vec<&[f64]> = guesses.iter().map(Vec::as_slice).collect();
            s.solve_with_guesses(&p, &refs, q, &mut r).unwrap();
            assert_eq!(r.restarts, k, "q0 should be attempt {}", k + 1);
            assert!(r.goal_errors[0].position < 1e-9 && r.goal_errors[0].rotation < 1e-9);
        }
    }
}

#[test]
fn small_restart_caps_always_try_the_callers_start_and_keep_the_polish() {
    // Three far guesses that one iteration cannot solve, q0 the exact solution. For every cap,
    // q0 must be tried (so every target succeeds), after as many guesses as leave it a restart
    // before the kept-back ones: max_restarts − polish exploring restarts, polish =
    // clamp(max_restarts / 5, 1, 10) (docs/design.md, "Restarts").
    let (mut p, g, cases) = panda(10, 6);
    let far = |q: &[f64], i: usize| q.iter().map(|x| -x * 0.5 + 1.0 + 0.1 * i as f64).collect::<Vec<f64>>();
    for cap in 0..=6usize {
        let explore = if cap == 0 { 0 } else { cap - (cap / 5).clamp(1, 10) };
        let mut s = Restarting::new(lm(1), RestartOptions { max_restarts: cap, ..Default::default() }, None);
        let mut r = SolveReport::default();
        for (q, t) in &cases {
            p.set_goal_target(g, *t).unwrap();
            let guesses: Vec<Vec<f64>> = (0..3).map(|i| far(q, i)).collect();
            let refs: Vec<&[f64]> = guesses.iter().map(Vec::as_slice).collect();
            s.solve_with_guesses(&p, &refs, q, &mut r).unwrap();
            assert!(r.goal_errors[0].position < 1e-9, "cap {cap}: q0 was not tried");
            assert_eq!(r.restarts, 3.min(explore), "cap {cap}: q0 should come after {} guesses", 3.min(explore));
        }
    }
}

#[test]
fn without_restarts_the_callers_start_is_the_attempt() {
    let (mut p, g, cases) = panda(20, 4);
    let q0 = p.rig().zero_pose();
    let (mut a, mut b) = (lm(100), lm(100));
    let mut c = Restarting::new(lm(100), RestartOptions::off(), None);
    for (q, t) in &cases {
        p.set_goal_target(g, *t).unwrap();
        let guess: Vec<f64> = q.iter().map(|x| x + 0.05).collect();
        let want = a.solve(&p, &q0).unwrap();
        let mut got = SolveReport::default();
        b.solve_with_guesses(&p, &[&guess, q], &q0, &mut got).unwrap();
        assert_eq!((&want.q, want.iterations), (&got.q, got.iterations), "a bare solver");
        c.solve_with_guesses(&p, &[&guess, q], &q0, &mut got).unwrap();
        assert_eq!((&want.q, want.iterations), (&got.q, got.iterations), "no restarts");
    }
}

#[test]
fn a_bad_start_is_an_error_wherever_it_is() {
    let (p, _, cases) = panda(1, 5);
    let q = &cases[0].0;
    let nan = [f64::NAN; 7];
    let mut s = Restarting::new(lm(100), RestartOptions::default(), None);
    let mut r = SolveReport::default();
    assert!(s.solve_with_guesses(&p, &[q], &nan, &mut r).is_err());
    assert!(s.solve_with_guesses(&p, &[q], &[0.0; 3], &mut r).is_err());
    // A bad later guess, though the first one solves the target at once.
    assert!(s.solve_with_guesses(&p, &[q, &nan], q, &mut r).is_err());
    assert!(s.solve_with_guesses(&p, &[q, &[0.0; 3]], q, &mut r).is_err());
    assert!(lm(100).solve_with_guesses(&p, &[q], &[0.0; 3], &mut r).is_err());
    assert!(lm(100).solve_with_guesses(&p, &[&nan], q, &mut r).is_err());
}

/// The distance the search is documented to use, with the angle from nalgebra.
fn reference_distance(a: &[Isometry3<f64>], b: &[Isometry3<f64>], with_rotation: bool) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let dp = (x.translation.vector - y.translation.vector).norm_squared();
            let theta = x.rotation.angle_to(&y.rotation);
            let l = if with_rotation { ROTATION_LENGTH } else { 0.0 };
            dp + l * l * 16.0 * (theta / 4.0).sin().powi(2)
        })
        .sum()
}

fn pose(v: &[f64]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::from_scaled_axis(Vector3::new(v[3], v[4], v[5]) * 3.0),
    )
}

proptest! {
    #[test]
    fn the_search_returns_the_nearest_in_order(
        entries in prop::collection::vec(prop::collection::vec(-1.0f64..1.0, 12), 1..150),
        query in prop::collection::vec(-1.0f64..1.0, 12),
        with_rotation in any::<bool>(),
        goals in 1usize..=2,
    ) {
        // Capacity 100 under up to 150 entries: the scan runs over several of its chunks, and
        // the oldest entries give way (the reference keeps only the last 100).
        const CAPACITY: usize = 100;
        let mut m = NearestSolutions::new(goals, 1, CAPACITY, with_rotation);
        let split = |e: &[f64]| -> Vec<Isometry3<f64>> { (0..goals).map(|g| pose(&e[g * 6..][..6])).collect() };
        let targets: Vec<Vec<Isometry3<f64>>> = entries.iter().map(|e| split(e)).collect();
        for (i, t) in targets.iter().enumerate() {
            m.remember(t, &[i as f64]);
        }
        let q = split(&query);
        let kept = targets.len().saturating_sub(CAPACITY);
        let mut want: Vec<(f64, usize)> =
            targets.iter().enumerate().skip(kept).map(|(i, t)| (reference_distance(&q, t, with_rotation), i)).collect();
        want.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = [&[][..]; 3];
        let n = m.nearest_into(&q, &mut out);
        prop_assert_eq!(n, want.len().min(3));
        for (got, &(d, i)) in out[..n].iter().zip(&want) {
            let j = got[0] as usize;
            // The same entry, or one at the same distance to rounding.
            let dj = reference_distance(&q, &targets[j], with_rotation);
            prop_assert!(j == i || (dj - d).abs() <= 1e-12 * (1.0 + d), "entry {} (d {}) instead of {} (d {})", j, dj, i, d);
        }
        prop_assert_eq!(m.nearest(&q).map(|s| s[0] as usize), Some(out[0][0] as usize));
    }
}

#[test]
fn the_memory_is_bounded_and_keeps_only_usable_solutions() {
    let t = |x: f64| vec![Isometry3::translation(x, 0.0, 0.0)];
    let mut m = NearestSolutions::new(1, 2, 3, true);
    assert!(m.nearest(&t(0.0)).is_none());
    for i in 0..4 {
        m.remember(&t(i as f64), &[i as f64, 0.0]);
    }
    // Capacity 3: the oldest (x = 0) gave way, so the nearest to x = 0 is x = 1.
    assert_eq!(m.len(), 3);
    assert_eq!(m.nearest(&t(-0.1)), Some(&[1.0, 0.0][..]));
    // A non-finite solution or target, a wrong length or a wrong goal count is not kept.
    m.remember(&t(-0.1), &[f64::NAN, 0.0]);
    m.remember(&t(-0.1), &[0.0]);
    m.remember(&[t(-0.1)[0], t(-0.1)[0]], &[0.0, 0.0]);
    m.remember(&[Isometry3::translation(f64::NAN, 0.0, 0.0)], &[0.0, 0.0]);
    m.remember(&[Isometry3::translation(f64::INFINITY, 0.0, 0.0)], &[0.0, 0.0]);
    assert_eq!(m.nearest(&t(-0.1)), Some(&[1.0, 0.0][..]));
    assert!(m.nearest(&[t(0.0)[0], t(0.0)[0]]).is_none());
    m.clear();
    assert!(m.is_empty() && m.nearest(&t(0.0)).is_none());
}

#[test]
fn blocks_start_empty_and_threads_do_not_change_the_results() {
    let n = nearest::BLOCK + 40;
    let targets: Vec<Vec<Isometry3<f64>>> =
        (0..n).map(|i| vec![Isometry3::translation((i % 7) as f64, (i / 7) as f64, 0.0)]).collect();
    // A fake solve: the row's "solution" is its index; rows divisible by 5 fail. It records the
    // guesses it was given.
    let run = |threads: usize| {
        nearest::map_nearest(
            &targets,
            1,
            true,
            threads,
            || (),
            |_, i, g| Ok::<_, ()>((i, g.starts().iter().map(|s| s[0] as usize).collect::<Vec<_>>(), [i as f64])),
            |r: &(usize, Vec<usize>, [f64; 1])| (!r.0.is_multiple_of(5)).then_some(&r.2[..]),
        )
        .unwrap()
    };
    let one = run(1);
    assert_eq!(one.len(), n);
    for (i, (row, guesses, _)) in one.iter().enumerate() {
        assert_eq!(*row, i);
        let lo = i / nearest::BLOCK * nearest::BLOCK;
        // Exactly the earlier successful rows of the block, nearest first, up to GUESSES.
        let mut want: Vec<usize> = (lo..i).filter(|j| !j.is_multiple_of(5)).collect();
        let d = |j: usize| (targets[j][0].translation.vector - targets[i][0].translation.vector).norm_squared();
        want.sort_by(|&a, &b| d(a).total_cmp(&d(b)).then(a.cmp(&b)));
        want.truncate(nearest::GUESSES);
        let dist: Vec<f64> = guesses.iter().map(|&j| d(j)).collect();
        let want_dist: Vec<f64> = want.iter().map(|&j| d(j)).collect();
        assert_eq!(dist, want_dist, "row {i}");
        assert!(guesses.iter().all(|&j| j >= lo && j < i && !j.is_multiple_of(5)), "row {i}: {guesses:?}");
    }
    assert!(one[nearest::BLOCK].1.is_empty(), "a block's first row has no guess");
    for threads in [2, 3] {
        assert_eq!(run(threads), one, "{threads} threads");
    }
    // The first error in row order is returned.
    let err = nearest::map_nearest(
        &targets,
        1,
        true,
        2,
        || (),
        |_, i, _| if i == 3 || i == n - 1 { Err(i) } else { Ok(i) },
        |_: &usize| None,
    );
    assert_eq!(err, Err(3));
}
