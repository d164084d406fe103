//! kinetik-core alone: build a rig, a problem with a custom term, and solve it with the
//! embedder's own solver. Reference: the two-limb arm's analytic solution (law of cosines).

use kinetik_core::nalgebra::{DMatrixViewMut, Point3};
use kinetik_core::{EvalContext, Goal, Problem, Solver, SolverOptions, Term, rigs};
use kinetik_embed_core::GradientDescent;

/// A user term: pulls the elbow angle towards +1 rad with weight w (residual √w (φ − 1)).
#[derive(Debug)]
struct ElbowBias(f64);

impl Term for ElbowBias {
    fn label(&self) -> &str {
        "elbow bias"
    }
    fn dim(&self) -> usize {
        1
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], jac: Option<&mut DMatrixViewMut<'_, f64>>) {
        r[0] = self.0.sqrt() * (ctx.q[1] - 1.0);
        if let Some(j) = jac {
            j[(0, 1)] = self.0.sqrt();
        }
    }
}

#[test]
fn the_core_alone_solves_the_two_limb_arm() {
    let (a, b) = (1.0, 0.7);
    let rig = rigs::two_limb(a, b).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let (tx, ty) = (0.9, 0.8);
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::new(tx, ty, 0.0))).unwrap();
    // A tiny bias selects the φ > 0 branch without moving the solution measurably.
    p.add_term(ElbowBias(1e-12)).unwrap();
    let mut s = GradientDescent { options: SolverOptions { max_iterations: 20_000, ..Default::default() } };
    let r = s.solve(&p, &[0.1, 0.5]).unwrap();
    // Law of cosines: φ = acos((d² − a² − b²)/(2ab)), θ = atan2(ty, tx) − atan2(b sin φ, a + b cos φ).
    let phi = ((tx * tx + ty * ty - a * a - b * b) / (2.0 * a * b)).acos();
    let theta = ty.atan2(tx) - (b * phi.sin()).atan2(a + b * phi.cos());
    assert!(
        (r.q[1] - phi).abs() < 1e-4 && (r.q[0] - theta).abs() < 1e-4,
        "{:?} vs ({theta}, {phi}): {}",
        r.q,
        r.brief()
    );
    assert!(r.max_position_error() < 1e-5, "{}", r.brief());
}
