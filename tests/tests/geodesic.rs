//! Geodesic acceleration (`LmOptions::geodesic_acceleration`, docs/design.md "Geodesic
//! acceleration"): a pinned chain whose null space only a faint pull decides is a curved valley
//! of exact solutions. The plain LM step leaves the valley to second order and crawls along it;
//! the corrected step follows it. The reference is independent of both solvers: at the
//! constrained minimiser the gradient of f, taken by central finite differences of
//! `Problem::cost`, vanishes.

use kinetik::lm::{LevenbergMarquardt, LmOptions};
use kinetik::{Goal, Problem, Regularization, SolveReport, Solver, SolverOptions, rigs};

/// A spatial 6-joint chain with 40-unit links (a limb in centimetres), its tip pinned where the
/// pose `pin` puts it, and a pull of weight `w` per rad² towards `reference`.
fn pinned_limb(pin: &[f64], reference: &[f64], w: f64) -> Problem {
    let rig = rigs::serial_chain(6, 40.0, false).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let at = kinetik::kinematics::link_pose(&rig, tip, pin).unwrap().translation.vector;
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, at.into())).unwrap();
    p.add_term(Regularization::new(vec![w; 6], reference.to_vec())).unwrap();
    p
}

/// ∇f by central differences of the problem's own cost (step 1e-6 rad).
fn fd_gradient(p: &Problem, q: &[f64]) -> Vec<f64> {
    let mut ws = p.workspace();
    let h = 1e-6;
    (0..q.len())
        .map(|i| {
            let (mut a, mut b) = (q.to_vec(), q.to_vec());
            a[i] += h;
            b[i] -= h;
            (p.cost(&a, &mut ws).unwrap() - p.cost(&b, &mut ws).unwrap()) / (2.0 * h)
        })
        .collect()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn solve(p: &Problem, q0: &[f64], geodesic: bool, iterations: usize) -> SolveReport {
    let mut lm = LevenbergMarquardt::new(LmOptions {
        solver: SolverOptions { max_iterations: iterations, ..Default::default() },
        geodesic_acceleration: geodesic,
        ..Default::default()
    });
    let mut report = SolveReport::default();
    lm.solve_into(p, q0, &mut report).unwrap();
    report
}

#[test]
fn the_corrected_step_follows_a_curved_valley_that_the_plain_step_crawls_along() {
    // Start on the valley floor (the pin met exactly), 0.5 rad per joint from the pose the
    // pull prefers.
    let pin = [0.3, -0.6, 0.9, -0.4, 0.7, 0.2];
    let reference: Vec<f64> = pin.iter().enumerate().map(|(i, x)| x + if i % 2 == 0 { 0.5 } else { -0.5 }).collect();
    let p = pinned_limb(&pin, &reference, 1e-6);
    let g0 = norm(&fd_gradient(&p, &pin));
    assert!(g0 > 1e-7, "the start is not a minimiser: |∇f| = {g0:e}");

    // Off the floor |∇f| is far above g0 (the pin's rows), so 1 % of g0 is on the floor and
    // near its lowest point. A plain step takes hundreds of iterations to get there (measured:
    // the cost after 400 is still 15 % above the minimum's).
    let budget = 60;
    let with = solve(&p, &pin, true, budget);
    let g_with = norm(&fd_gradient(&p, &with.q));
    assert!(
        g_with <= 1e-2 * g0,
        "with geodesic acceleration, {} iterations end at |∇f| = {g_with:e} (start {g0:e}), {:?}",
        with.iterations,
        with.termination
    );
    let tip_error = with.goal_errors[0].position;
    assert!(tip_error < 1e-3, "the pin is {tip_error} units off");

    // The scenario is a crawl for the plain step: in the same budget it is still far off.
    let without = solve(&p, &pin, false, budget);
    let g_without = norm(&fd_gradient(&p, &without.q));
    assert!(g_without > 1e-2 * g0, "the plain step reached |∇f| = {g_without:e}: the valley is not curved enough");
    assert!(without.final_cost > 1.3 * with.final_cost, "{} vs {}", without.final_cost, with.final_cost);
}
