//! Bad input gives a typed error naming what is wrong, never a panic.

use kinetik_core::nalgebra::{Isometry3, Point3, Vector3};
use kinetik_core::{
    ConstraintPenalty, Error, Goal, GoalId, JointKind, JointLimitPenalty, JointSpec, LinkId, OneSidedPenalty, Problem,
    Regularization, Rig, Side, SolverOptions, rigs,
};

fn rev(name: &str, parent: &str, child: &str) -> JointSpec {
    JointSpec::new(name, parent, child, JointKind::revolute(Vector3::z()))
}

#[test]
fn builder_rejects_malformed_trees() {
    let e = Rig::builder("base").joint(rev("a", "base", "l1")).joint(rev("a", "l1", "l2")).build().unwrap_err();
    assert!(matches!(e, Error::DuplicateName { what: "joint", .. }), "{e}");
    let e = Rig::builder("base").joint(rev("a", "nowhere", "l1")).build().unwrap_err();
    assert_eq!(e, Error::UnknownParent { joint: "a".into(), parent: "nowhere".into() });
    assert!(e.to_string().contains("nowhere"));
    let e = Rig::builder("base").joint(rev("a", "base", "l1")).joint(rev("b", "base", "l1")).build().unwrap_err();
    assert!(matches!(e, Error::TwoParents { .. }), "{e}");
    // l1 → l2 → l1 is a loop not connected to the root.
    let e = Rig::builder("base")
        .joint(rev("r", "base", "l0"))
        .joint(rev("a", "l2", "l1"))
        .joint(rev("b", "l1", "l2"))
        .build()
        .unwrap_err();
    assert!(matches!(e, Error::Cycle { .. }), "{e}");
    let e = Rig::builder("base").joint(rev("a", "l1", "base")).build().unwrap_err();
    assert!(matches!(e, Error::Cycle { .. }), "{e}");
    let e = Rig::builder("base")
        .joint(JointSpec::new("z", "base", "l1", JointKind::revolute(Vector3::zeros())))
        .build()
        .unwrap_err();
    assert_eq!(e, Error::ZeroAxis { joint: "z".into() });
    let e = Rig::builder("base")
        .joint(JointSpec::new("n", "base", "l1", JointKind::prismatic(Vector3::new(f64::NAN, 0.0, 1.0))))
        .build()
        .unwrap_err();
    assert_eq!(e, Error::ZeroAxis { joint: "n".into() });
    let e = Rig::builder("base").joint(rev("a", "base", "l1").limits(1.0, -1.0)).build().unwrap_err();
    assert!(matches!(e, Error::InvalidLimits { .. }) && e.to_string().contains('a'), "{e}");
    let e = Rig::builder("base").joint(rev("a", "base", "l1").limits(f64::NAN, 1.0)).build().unwrap_err();
    assert!(matches!(e, Error::InvalidLimits { .. }), "{e}");
    let e = Rig::builder("base").joint(rev("a", "base", "l1").at(f64::INFINITY, 0.0, 0.0)).build().unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }) && e.to_string().contains("joint `a`"), "{e}");
    let e = Rig::builder("base").joint(rev("a", "base", "l1").mimic("ghost", 1.0, 0.0)).build().unwrap_err();
    assert!(matches!(e, Error::UnknownJoint(_)), "{e}");
    assert!(matches!(rigs::serial_chain(0, 1.0, true), Err(Error::EmptyRig)));
    assert!(matches!(rigs::dh_chain(rigs::DhConvention::Standard, &[], Isometry3::identity()), Err(Error::EmptyRig)));
}

#[test]
fn lookups_name_the_missing_thing() {
    let rig = rigs::panda();
    assert_eq!(rig.link_id("hand").unwrap_err(), Error::UnknownLink("hand".into()));
    assert_eq!(rig.joint_id("joint9").unwrap_err(), Error::UnknownJoint("joint9".into()));
    assert!(rig.dof_of("flange").is_err());
    assert!(rig.check_link(LinkId::new(999)).is_err());
}

#[test]
fn problems_reject_bad_terms_and_bad_theta() {
    let rig = rigs::two_limb(1.0, 0.5).unwrap();
    let tip = rig.link_id("tip").unwrap();
    let mut p = Problem::new(rig);
    let mut ws = p.workspace();
    assert_eq!(p.cost(&[0.0, 0.0], &mut ws).unwrap_err(), Error::EmptyProblem);
    assert!(matches!(p.add_goal(Goal::position(LinkId::new(50), Point3::origin())), Err(Error::IdOutOfRange { .. })));
    let e = p.add_goal(Goal::position(tip, Point3::new(f64::NAN, 0.0, 0.0))).unwrap_err();
    assert!(matches!(e, Error::NonFinite { .. }) && e.to_string().contains("(x)"), "{e}");
    let e = p.add_goal(Goal::position(tip, Point3::origin()).with_weight(-1.0)).unwrap_err();
    assert!(matches!(e, Error::NegativeWeight { .. }), "{e}");
    let e = p.add_goal(Goal::position(tip, Point3::origin()).with_position_weights(Vector3::new(1.0, -2.0, 1.0)));
    assert!(matches!(e, Err(Error::NegativeWeight { .. })));
    assert!(matches!(p.add_term(Regularization::toward_zero(3, 1.0)), Err(Error::WrongLength { .. })));
    assert!(matches!(p.add_term(Regularization::toward_zero(2, -1.0)), Err(Error::NegativeWeight { .. })));
    assert!(matches!(p.add_term(Regularization::toward(vec![0.0, f64::NAN], 1.0)), Err(Error::NonFinite { .. })));
    for mu in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(p.add_term(OneSidedPenalty::new(1, Side::AtLeast, 0.0, mu)), Err(Error::InvalidMu { .. })));
        assert!(matches!(
            p.add_term(JointLimitPenalty::new(vec![0.0; 2], vec![1.0; 2], mu)),
            Err(Error::InvalidMu { .. })
        ));
    }
    assert!(matches!(p.add_term(OneSidedPenalty::new(7, Side::AtLeast, 0.0, 1.0)), Err(Error::IdOutOfRange { .. })));
    assert!(matches!(
        p.add_term(JointLimitPenalty::new(vec![2.0; 2], vec![1.0; 2], 1.0)),
        Err(Error::InvalidLimits { .. })
    ));
    // A rejected term leaves the problem as it was.
    assert_eq!(p.residual_dim(), 0);
    let g = p.add_goal(Goal::position(tip, Point3::new(1.0, 0.2, 0.0))).unwrap();
    // The workspace made before the goal no longer fits.
    assert!(matches!(p.cost(&[0.0, 0.0], &mut ws), Err(Error::WorkspaceMismatch { .. })));
    let mut ws = p.workspace();
    assert!(matches!(p.cost(&[0.0], &mut ws), Err(Error::WrongLength { expected: 2, got: 1, .. })));
    let e = p.cost(&[0.0, f64::NAN], &mut ws).unwrap_err();
    assert!(e.to_string().contains("θ[1]"), "{e}");
    assert!(p.cost(&[0.0, f64::INFINITY], &mut ws).is_err());
    let mut grad = [0.0; 3];
    assert!(matches!(p.gradient(&[0.0, 0.0], &mut ws, &mut grad), Err(Error::WrongLength { .. })));
    assert!(p.set_goal_target(g, Isometry3::translation(f64::NAN, 0.0, 0.0)).is_err());
    assert!(matches!(p.set_goal_target(GoalId::from_index(5), Isometry3::identity()), Err(Error::UnknownTerm(5))));
    assert!(matches!(p.set_bounds(0, 1.0, 0.0), Err(Error::InvalidLimits { .. })));
    assert!(matches!(p.set_bounds(9, 0.0, 1.0), Err(Error::IdOutOfRange { .. })));
    let _ = ConstraintPenalty::new;
}

#[test]
fn options_validate() {
    assert!(SolverOptions::default().validate().is_ok());
    for bad in [
        SolverOptions { max_iterations: 0, ..Default::default() },
        SolverOptions { cost_tolerance: -1.0, ..Default::default() },
        SolverOptions { step_tolerance: f64::NAN, ..Default::default() },
        SolverOptions { gradient_tolerance: f64::INFINITY, ..Default::default() },
        SolverOptions { cost_decrease_tolerance: -0.0 - 1e-3, ..Default::default() },
    ] {
        let e = bad.validate().unwrap_err();
        assert!(matches!(e, Error::InvalidOption { .. }), "{e}");
    }
}
