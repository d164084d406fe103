//! Shared test helpers: random problems on the test kit's random rigs.
#![allow(dead_code)]

use kinetik_core::nalgebra::{DMatrixViewMut, Point3, Vector3};
use kinetik_core::{
    Constraint, ConstraintPenalty, EvalContext, Goal, JointLimitPenalty, LinkId, OneSidedPenalty, PosePrior, Problem,
    Regularization, Rig, Side, kinematics::link_pose,
};
use kinetik_testkit::strategies::{build_rig, joint_descs};
use proptest::prelude::*;

/// The project's seeded generator.
pub use kinetik_core::sampling::SplitMix64 as Rng;

/// A constraint that reads kinematics: link `link`'s origin stays above z = `floor`.
#[derive(Debug)]
pub struct AboveFloor {
    pub link: LinkId,
    pub floor: f64,
}

impl Constraint for AboveFloor {
    fn dim(&self) -> usize {
        1
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, c: &mut [f64], _jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        c[0] = ctx.kinematics.frame(self.link).translation.z - self.floor;
    }
}

/// Random problem contents: goals (link pick, kind, target config seed, anisotropic weights),
/// and which extra terms to add.
#[derive(Debug, Clone)]
pub struct ProblemDesc {
    pub goals: Vec<(usize, u8, bool)>,
    pub seed: u64,
    pub regularize: bool,
    pub prior: bool,
    pub penalties: bool,
    pub kinematic_term: bool,
}

pub fn problem_desc() -> impl Strategy<Value = ProblemDesc> {
    (
        prop::collection::vec((0usize..1000, 0u8..3, any::<bool>()), 1..=3),
        any::<u64>(),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        prop::bool::weighted(0.2),
    )
        .prop_map(|(goals, seed, regularize, prior, penalties, kinematic_term)| ProblemDesc {
            goals,
            seed: seed | 1,
            regularize,
            prior,
            penalties,
            kinematic_term,
        })
}

/// A random configuration inside the rig's limits (unlimited joints in [-3, 3]).
pub fn random_q(rig: &Rig, rng: &mut Rng) -> Vec<f64> {
    rig.limits().iter().map(|l| rng.uniform(l.lower.max(-3.0), l.upper.min(3.0))).collect()
}

/// Builds the problem: each goal's target is FK of a random configuration (sometimes perturbed,
/// so some are unreachable).
pub fn build_problem(rig: &Rig, d: &ProblemDesc) -> Problem {
    let mut rng = Rng::new(d.seed);
    let n = rig.dof();
    let mut p = Problem::new(rig.clone());
    for &(link, kind, aniso) in &d.goals {
        let link = LinkId::new(1 + link % (rig.link_count() - 1));
        let qt = random_q(rig, &mut rng);
        let mut t = link_pose(rig, link, &qt).unwrap();
        t.translation.vector += Vector3::new(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.0);
        let g = match kind {
            0 => Goal::position(link, Point3::from(t.translation.vector)),
            1 => Goal::orientation(link, t.rotation),
            _ => Goal::pose(link, t),
        };
        let g = if aniso {
            g.with_position_weights(Vector3::new(1.0, 0.3, 2.0)).with_rotation_weights(Vector3::new(0.5, 1.0, 0.2))
        } else {
            g
        };
        p.add_goal(g).unwrap();
    }
    if d.regularize {
        p.add_term(Regularization::toward(random_q(rig, &mut rng), 1e-2)).unwrap();
    }
    if d.prior {
        p.add_term(PosePrior::nearest(vec![random_q(rig, &mut rng), random_q(rig, &mut rng)], 1e-2)).unwrap();
    }
    if d.penalties {
        p.add_term(JointLimitPenalty::new(vec![-1.0; n], vec![1.0; n], 1.0)).unwrap();
        p.add_term(OneSidedPenalty::new(0, Side::AtLeast, 0.0, 0.1)).unwrap();
    }
    if d.kinematic_term {
        let link = LinkId::new(rig.link_count() - 1);
        p.add_term(ConstraintPenalty::new(Box::new(AboveFloor { link, floor: -0.2 }), 0.1)).unwrap();
    }
    p
}

/// A random rig with at least one dof, a problem on it, and a start configuration.
pub fn rig_problem_q(max: usize, mimic: bool) -> impl Strategy<Value = (Rig, ProblemDesc, Vec<f64>)> {
    (joint_descs(max), any::<bool>(), problem_desc())
        .prop_map(move |(d, tree, pd)| (build_rig(&d, tree, mimic), pd))
        .prop_filter("needs a dof", |(r, _)| r.dof() > 0)
        .prop_flat_map(|(rig, pd)| {
            let n = rig.dof();
            (Just(rig), Just(pd), prop::collection::vec(-3.0f64..3.0, n))
        })
}
