//! Every residual block's Jacobian against central differences of its residual, on random rigs;
//! orientation goals also within 1e-3 rad of a rotation of π. And each block's cost against the
//! formula of the notes that defines it, computed here by hand.

use kinetik_core::check::check_problem_jacobian;
use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::{DMatrixViewMut, Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::{
    Constraint, ConstraintPenalty, EvalContext, Goal, JointLimitPenalty, LinkId, OneSidedPenalty, PosePrior, Problem,
    Regularization, Side,
};
use kinetik_testkit::strategies::rig_and_q;
use proptest::prelude::*;

/// C(θ) = (1 − ‖p(θ)‖², θ₀ θ₁ − 0.1): a link's origin inside the unit ball and a product of two
/// parameters, so both kinematic and parameter-only constraints are exercised.
#[derive(Debug)]
struct BallAndProduct {
    link: LinkId,
}

impl Constraint for BallAndProduct {
    fn dim(&self) -> usize {
        2
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, c: &mut [f64], jac: Option<&mut DMatrixViewMut<'_, f64>>) {
        let p = ctx.kinematics.frame(self.link).translation.vector;
        let n = ctx.q.len();
        let (a, b) = (ctx.q[0], if n > 1 { ctx.q[1] } else { 1.0 });
        c[0] = 1.0 - p.norm_squared();
        c[1] = a * b - 0.1;
        if let Some(j) = jac {
            ctx.kinematics.for_each_column(ctx.rig, self.link, &p, |d, lin, _| j[(0, d)] += -2.0 * p.dot(&lin));
            j[(1, 0)] += b;
            if n > 1 {
                j[(1, 1)] += a;
            }
        }
    }
}

fn rotation_near(strategy_axis: [f64; 3], angle: f64) -> UnitQuaternion<f64> {
    let mut a = Vector3::from(strategy_axis);
    if a.norm() < 1e-3 {
        a = Vector3::x();
    }
    UnitQuaternion::from_scaled_axis(a.normalize() * angle)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(150))]

    #[test]
    fn every_block_jacobian_matches_central_differences(
        (rig, q) in rig_and_q(7),
        target in [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
        axis in [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
        angle in 0.0f64..3.1,
        weights in [0.0f64..4.0, 0.0..4.0, 0.0..4.0],
        near_pi in any::<bool>(),
    ) {
        let n = rig.dof();
        let tip = LinkId::new(rig.link_count() - 1);
        let mid = LinkId::new(rig.link_count() / 2);
        let current = link_pose(&rig, tip, &q).unwrap();
        // The rotation error R Rₜᵀ is exp(angle·axis) by construction; near π when asked.
        let err_angle = if near_pi { std::f64::consts::PI - 1e-3 - angle * 1e-4 } else { angle };
        let target_rot = rotation_near(axis, err_angle).inverse() * current.rotation;
        let target_pose = Isometry3::from_parts(Translation3::from(Vector3::from(target)), target_rot);
        let tool = Isometry3::translation(0.1, -0.05, 0.2);

        let mut p = Problem::new(rig.clone());
        p.add_goal(Goal::pose(tip, target_pose)).unwrap();
        p.add_goal(Goal::position(mid, Point3::from(Vector3::from(target))).with_tool(tool).with_position_weights(Vector3::from(weights))).unwrap();
        p.add_goal(Goal::orientation(tip, target_rot).with_rotation_weights(Vector3::from(weights)).with_weight(2.0)).unwrap();
        p.add_term(Regularization::toward_zero(n, 1e-2)).unwrap();
        p.add_term(Regularization::toward(vec![0.5; n], 0.3)).unwrap();
        p.add_term(PosePrior::nearest(vec![vec![1.0; n], vec![-1.0; n]], 0.2)).unwrap();
        p.add_term(JointLimitPenalty::new(vec![-0.5; n], vec![0.7; n], 1e-2)).unwrap();
        p.add_term(OneSidedPenalty::new(0, Side::AtLeast, 0.0, 1e-3)).unwrap();
        p.add_term(OneSidedPenalty::new(n - 1, Side::AtMost, 0.2, 1e-3)).unwrap();
        p.add_term(ConstraintPenalty::new(Box::new(BallAndProduct { link: mid }), 1e-2)).unwrap();

        // Penalties and the nearest-pose prior are piecewise smooth: keep central differences off
        // their switching points (where the check would compare one-sided slopes).
        let h = 1e-7;
        let kinks_near = q.iter().any(|&x| [-0.5, 0.7, 0.0, 0.2].iter().any(|k| (x - k).abs() < 10.0 * h))
            || q.iter().sum::<f64>().abs() < 1e-5;
        prop_assume!(!kinks_near);
        let c = check_problem_jacobian(&p, &q, h).unwrap();
        prop_assert!(c.max_scaled_error < 1e-5, "error {} at {:?} (near π: {near_pi})", c.max_scaled_error, c.worst);
    }
}

/// The two-limb arm at θ = (0.3, −0.4), and each block's cost against the notes' formula.
#[test]
fn block_costs_match_the_notes_formulas() {
    let (a, b) = (1.0, 0.7);
    let rig = kinetik_core::rigs::two_limb(a, b).unwrap();
    let tip = rig.link_id("tip").unwrap();
    let q = [0.3, -0.4];
    // Eq. 2: x = a cos θ + b cos(θ + φ), y = a sin θ + b sin(θ + φ).
    let (x, y) = (a * 0.3f64.cos() + b * (-0.1f64).cos(), a * 0.3f64.sin() + b * (-0.1f64).sin());
    let (tx, ty) = (1.5, 0.9);
    type AddBlock = Box<dyn Fn(&mut Problem)>;
    let cases: Vec<(AddBlock, f64)> = vec![
        // Eq. 17.
        (
            Box::new(move |p| {
                p.add_goal(Goal::position(tip, Point3::new(tx, ty, 0.0))).unwrap();
            }),
            (x - tx).powi(2) + (y - ty).powi(2),
        ),
        // Eq. 22 with ε = 0.01.
        (
            Box::new(|p| {
                p.add_term(Regularization::toward_zero(2, 0.01)).unwrap();
            }),
            0.01 * (0.09 + 0.16),
        ),
        // Eq. 23 with θ_old = (0.1, 0.1), ε = 0.5.
        (
            Box::new(|p| {
                p.add_term(Regularization::toward(vec![0.1, 0.1], 0.5)).unwrap();
            }),
            0.5 * (0.04 + 0.25),
        ),
        // Eq. 19: (1/ε)(φ⁻)², ε = 1e-3, φ = −0.4.
        (
            Box::new(|p| {
                p.add_term(OneSidedPenalty::new(1, Side::AtLeast, 0.0, 1e-3)).unwrap();
            }),
            0.16 / 1e-3,
        ),
        // Eq. 25 with soft limits [−0.2, 0.2] on both, μ = 0.1: violations 0.1 and 0.2.
        (
            Box::new(|p| {
                p.add_term(JointLimitPenalty::new(vec![-0.2; 2], vec![0.2; 2], 0.1)).unwrap();
            }),
            (0.01 + 0.04) / 0.1,
        ),
        // Nearest of two poses, ε = 2: (0.3, −0.4) is nearer (0, 0) than (1, 1).
        (
            Box::new(|p| {
                p.add_term(PosePrior::nearest(vec![vec![1.0, 1.0], vec![0.0, 0.0]], 2.0)).unwrap();
            }),
            2.0 * 0.25,
        ),
    ];
    for (i, (add, expected)) in cases.iter().enumerate() {
        let mut p = Problem::new(rig.clone());
        add(&mut p);
        let mut ws = p.workspace();
        let f = p.cost(&q, &mut ws).unwrap();
        assert!((f - expected).abs() < 1e-12 * expected.max(1.0), "case {i}: {f} vs {expected}");
    }
}

/// The orientation residual's norm is the rotation angle between R and Rₜ, also close to π.
#[test]
fn orientation_residual_norm_is_the_rotation_angle() {
    let rig = kinetik_core::rigs::panda();
    let tip = rig.link_id("tip").unwrap();
    let q = [0.1, -0.2, 0.3, -1.5, 0.2, 1.0, 0.4];
    let r = link_pose(&rig, tip, &q).unwrap().rotation;
    for angle in [1e-9, 0.5, 2.0, std::f64::consts::PI - 1e-7] {
        let target = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.4, 0.5).normalize() * angle).inverse() * r;
        let mut p = Problem::new(rig.clone());
        p.add_goal(Goal::orientation(tip, target)).unwrap();
        let mut ws = p.workspace();
        let f = p.cost(&q, &mut ws).unwrap();
        assert!((f.sqrt() - angle).abs() < 1e-9 * angle.max(1e-3), "angle {angle}: |r| = {}", f.sqrt());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// The Gaussian prior: its cost equals w (θ − μ)ᵀ Σ⁻¹ (θ − μ) with Σ⁻¹ from nalgebra's
    /// inverse (an independent computation), and its Jacobian matches central differences.
    #[test]
    fn gaussian_prior_cost_and_jacobian(
        (rig, q) in rig_and_q(6),
        seed in prop::collection::vec(-1.0f64..1.0, 64),
        w in 0.01f64..10.0,
    ) {
        use kinetik_core::GaussianPrior;
        use kinetik_core::nalgebra::{DMatrix, DVector};
        let n = rig.dof();
        // Σ = A Aᵀ + 0.1 I: symmetric positive definite.
        let a = DMatrix::from_fn(n, n, |i, j| seed[(i * 8 + j) % 64]);
        let sigma = &a * a.transpose() + DMatrix::identity(n, n) * 0.1;
        let mean: Vec<f64> = (0..n).map(|i| seed[(i * 3 + 1) % 64]).collect();
        let row_major: Vec<f64> = (0..n * n).map(|k| sigma[(k / n, k % n)]).collect();
        let mut p = Problem::new(rig.clone());
        p.add_term(GaussianPrior::new(mean.clone(), &row_major, w).unwrap()).unwrap();
        let mut ws = p.workspace();
        let f = p.cost(&q, &mut ws).unwrap();
        let d = DVector::from_iterator(n, q.iter().zip(&mean).map(|(a, b)| a - b));
        let expected = w * (d.transpose() * sigma.try_inverse().unwrap() * &d)[(0, 0)];
        prop_assert!((f - expected).abs() <= 1e-8 * expected.abs().max(1.0), "{f} vs {expected}");
        let c = check_problem_jacobian(&p, &q, 1e-6).unwrap();
        prop_assert!(c.max_scaled_error < 1e-6, "{}", c.max_scaled_error);
    }
}

#[test]
fn gaussian_prior_rejects_bad_covariances_and_fits_samples() {
    use kinetik_core::{Error, GaussianPrior};
    // Not positive definite (eigenvalues 3 and −1).
    assert!(matches!(GaussianPrior::new(vec![0.0; 2], &[1.0, 2.0, 2.0, 1.0], 1.0), Err(Error::InvalidOption { .. })));
    assert!(matches!(GaussianPrior::new(vec![0.0; 2], &[1.0, 0.0, 0.0], 1.0), Err(Error::WrongLength { .. })));
    assert!(matches!(GaussianPrior::new(vec![f64::NAN; 2], &[1.0, 0.0, 0.0, 1.0], 1.0), Err(Error::NonFinite { .. })));
    assert!(matches!(GaussianPrior::new(vec![0.0; 2], &[1.0, 0.0, 0.0, 1.0], -1.0), Err(Error::NegativeWeight { .. })));
    assert!(GaussianPrior::from_samples(&[vec![0.0, 1.0]], 1.0, 1e-6).is_err());
    // Samples (0,0), (2,0), (0,2), (2,2): mean (1,1), covariance (4/3) I (unbiased), by hand.
    let g = GaussianPrior::from_samples(&[vec![0.0, 0.0], vec![2.0, 0.0], vec![0.0, 2.0], vec![2.0, 2.0]], 1.0, 0.0)
        .unwrap();
    assert_eq!(g.mean(), &[1.0, 1.0]);
    let rig = kinetik_core::rigs::two_limb(1.0, 1.0).unwrap();
    let mut p = Problem::new(rig);
    p.add_term(g).unwrap();
    let mut ws = p.workspace();
    // At θ = (2, 1): (θ − μ)ᵀ Σ⁻¹ (θ − μ) = 1 / (4/3) = 0.75.
    assert!((p.cost(&[2.0, 1.0], &mut ws).unwrap() - 0.75).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// `Goal::is_within` (quaternion test, no log map) agrees with comparing `error_of` (the log
    /// map's angle, an independent computation) against the tolerances.
    #[test]
    fn is_within_agrees_with_error_of(
        t in [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
        axis in [-1.0f64..1.0, -1.0..1.0, -1.0..1.0],
        angle in 0.0f64..3.1,
        dx in [-0.01f64..0.01, -0.01..0.01, -0.01..0.01],
        pos_tol in 0.0f64..0.02,
        rot_tol in 0.0f64..4.0,
        kind in 0u8..3,
    ) {
        let target = Isometry3::from_parts(Translation3::from(Vector3::from(t)), rotation_near([0.3, 0.2, -0.4], 0.7));
        let x = Isometry3::from_parts(
            Translation3::from(Vector3::from(t) + Vector3::from(dx)),
            rotation_near(axis, angle) * target.rotation,
        );
        let link = LinkId::new(1);
        let g = match kind {
            0 => Goal::position(link, Point3::from(target.translation.vector)),
            1 => Goal::orientation(link, target.rotation),
            _ => Goal::pose(link, target),
        };
        let e = g.error_of(&x);
        let expected = e.position <= pos_tol && e.rotation <= rot_tol;
        // Away from the boundary (within rounding of it, either answer is right).
        let margin = (e.position - pos_tol).abs().min((e.rotation - rot_tol).abs());
        prop_assume!(margin > 1e-9);
        prop_assert_eq!(g.is_within(&x, pos_tol, rot_tol), expected, "errors {:?}, tolerances {} {}", e, pos_tol, rot_tol);
    }
}
