//! A tour of kinetik-core on the built-in rigs: for each rig, a problem with a goal on its
//! end-effector(s), regularisation and soft limits; prints the residual size, the Jacobian's
//! agreement with central differences, and the time of one FK + Jacobian + residual evaluation.
//!
//! `cargo run --release -p kinetik-core --example tour`

use std::time::Instant;

use kinetik_core::check::check_problem_jacobian;
use kinetik_core::kinematics::link_pose;
use kinetik_core::{Goal, JointLimitPenalty, Problem, Regularization, rigs};

fn main() -> Result<(), kinetik_core::Error> {
    println!("{:<10} {:>4} {:>6} {:>10} {:>12} {:>14}", "rig", "dof", "rows", "cost", "|J - FD|", "eval (ns)");
    for name in ["two-limb", "ur5", "panda", "humanoid", "chain-64"] {
        let rig = rigs::builtin(name)?;
        let n = rig.dof();
        // Targets: the end-effectors' poses at a fixed, reachable configuration.
        let q_target: Vec<f64> = (0..n).map(|i| 0.3 * ((i as f64) * 1.7).sin()).collect();
        let mut q_target = q_target;
        rig.clamp(&mut q_target);
        let effectors: Vec<&str> =
            if name == "humanoid" { rigs::HUMANOID_EFFECTORS[..4].to_vec() } else { vec![rigs::TIP] };
        let mut p = Problem::new(rig.clone());
        for e in &effectors {
            let link = rig.link_id(e)?;
            p.add_goal(Goal::pose(link, link_pose(&rig, link, &q_target)?))?;
        }
        p.add_term(Regularization::toward_zero(n, 1e-6))?;
        p.add_term(JointLimitPenalty::from_rig(&rig, 1e-3))?;
        // Evaluate at the middle of the limits: off the soft limits' kinks, where central
        // differences are meaningful.
        let q = rig.mid_pose();
        let mut ws = p.workspace();
        let cost = p.evaluate(&q, &mut ws, true)?;
        let check = check_problem_jacobian(&p, &q, 1e-6)?;
        let reps = 20_000;
        let t = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(p.evaluate(std::hint::black_box(&q), &mut ws, true)?);
        }
        let ns = t.elapsed().as_nanos() as f64 / reps as f64;
        println!(
            "{name:<10} {n:>4} {:>6} {cost:>10.3e} {:>12.2e} {ns:>14.0}",
            p.residual_dim(),
            check.max_scaled_error
        );
    }
    Ok(())
}
