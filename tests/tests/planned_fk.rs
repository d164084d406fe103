//! Folded fixed joints and planned FK (docs/design.md, "Folded fixed joints and planned FK"):
//! the folded pass gives the frames of the joint-by-joint product, a planned pass gives the
//! listed links' frames and Jacobians bit for bit as the full pass does, a humanoid's head and
//! fingers are left out of its limbs' plan, and a term that does not list its links sees every
//! frame.

use kinetik::kinematics::{Kinematics, link_pose};
use kinetik::nalgebra::{DMatrixViewMut, Isometry3, UnitQuaternion, Vector3};
use kinetik::terms::EvalContext;
use kinetik::{Actuation, Goal, JointKind, LinkId, Problem, Rig, SolveReport, Solver, SolverKind, Term};
use kinetik_testkit::strategies::rig_and_q;
use proptest::prelude::*;

/// Every link's frame as the plain product `T_parent · origin · motion(v)` over every joint in
/// order, fixed ones included, with nalgebra's own axis-angle rotation (the platform's sine and
/// cosine): independent of kinetik's folding, planning and sine kernel.
fn reference_frames(rig: &Rig, q: &[f64]) -> Vec<Isometry3<f64>> {
    let mut frames = vec![Isometry3::identity(); rig.link_count()];
    for (i, j) in rig.joints().iter().enumerate() {
        let v = match j.actuation {
            Actuation::None => 0.0,
            Actuation::Dof(d) => q[d],
            Actuation::Mimic { dof, multiplier, offset } => multiplier * q[dof] + offset,
        };
        let motion = match j.kind {
            JointKind::Revolute { axis } => {
                Isometry3::from_parts(Default::default(), UnitQuaternion::from_axis_angle(&axis, v))
            }
            JointKind::Prismatic { axis } => Isometry3::translation(axis.x * v, axis.y * v, axis.z * v),
            JointKind::Fixed => Isometry3::identity(),
        };
        frames[i + 1] = frames[j.parent.index()] * j.origin * motion;
    }
    frames
}

fn close(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64) -> bool {
    let scale = 1.0 + b.translation.vector.norm();
    (a.translation.vector - b.translation.vector).norm() <= tol * scale && a.rotation.angle_to(&b.rotation) <= tol
}

fn jacobian_of(k: &Kinematics, rig: &Rig, link: LinkId) -> Vec<(usize, Vector3<f64>, Vector3<f64>)> {
    let p = k.frame(link).translation.vector;
    let mut cols = Vec::new();
    k.for_each_column(rig, link, &p, |d, lin, ang| cols.push((d, lin, ang)));
    cols
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The folded pass (`Kinematics::new`, every frame) equals the joint-by-joint product on
    /// random chains and trees with fixed, prismatic and mimic joints, to 1e-12.
    #[test]
    fn folded_fk_equals_the_joint_by_joint_product((rig, q) in rig_and_q(12)) {
        let mut k = Kinematics::new(&rig);
        k.update(&rig, &q).unwrap();
        let reference = reference_frames(&rig, &q);
        for (i, (a, b)) in k.frames().iter().zip(&reference).enumerate() {
            prop_assert!(close(a, b, 1e-12), "link {i}: {a} against {b}");
        }
    }

    /// A pass planned for some links gives those links' frames and Jacobian columns exactly
    /// (bit for bit) as the full pass, and computes no joint off their paths to the root.
    #[test]
    fn planned_frames_equal_the_full_ones((rig, q) in rig_and_q(12), picks in prop::collection::vec(0usize..1000, 1..4)) {
        let links: Vec<LinkId> = picks.iter().map(|p| LinkId::new(p % rig.link_count())).collect();
        let mut full = Kinematics::new(&rig);
        let mut planned = Kinematics::for_links(&rig, links.iter().copied());
        full.update(&rig, &q).unwrap();
        planned.update(&rig, &q).unwrap();
        for &l in &links {
            prop_assert_eq!(planned.frame(l), full.frame(l));
            prop_assert_eq!(jacobian_of(&planned, &rig, l), jacobian_of(&full, &rig, l));
        }
        // Every planned joint's child is a listed link or an ancestor of one.
        for &j in planned.plan() {
            let child = LinkId::new(j as usize + 1);
            let on_path = links.iter().any(|&l| {
                let mut cur = Some(l);
                while let Some(c) = cur {
                    if c == child {
                        return true;
                    }
                    cur = rig.parent_link(c);
                }
                false
            });
            prop_assert!(on_path, "joint {j} is off the listed links' paths");
        }
    }
}

fn nao() -> Rig {
    let path = format!("{}/../crates/kinetik-urdf/tests/data/nao_like.urdf", env!("CARGO_MANIFEST_DIR"));
    let urdf = kinetik::urdf::load_file(path, &Default::default()).expect("the NAO URDF");
    urdf.chains("torso", &["l_gripper", "r_gripper", "l_sole", "r_sole", "CameraTop_frame"]).expect("its chains")
}

/// On the NAO-like humanoid, a problem with pose goals on the grippers and soles plans none of
/// the head's joints or camera frame (which the rig holds, as a term could read them), and the
/// folded, planned pass gives the limbs' frames of the plain product.
#[test]
fn a_humanoid_plan_leaves_out_what_no_goal_reads() {
    let rig = nao();
    let mut p = Problem::new(rig.clone());
    for t in ["l_gripper", "r_gripper", "l_sole", "r_sole"] {
        p.add_goal(Goal::pose(rig.link_id(t).unwrap(), Isometry3::identity())).unwrap();
    }
    let ws = p.workspace();
    let planned: Vec<&str> = ws.kinematics.plan().iter().map(|&j| rig.joints()[j as usize].name.as_str()).collect();
    for name in ["HeadYaw", "HeadPitch"] {
        assert!(rig.joint_id(name).is_ok(), "the rig has {name}");
        assert!(!planned.contains(&name), "{name} planned: {planned:?}");
    }
    assert!(planned.len() < rig.joints().len(), "{} of {} joints planned", planned.len(), rig.joints().len());
    let q: Vec<f64> = (0..rig.dof()).map(|i| 0.3 * ((i as f64) * 1.7).sin()).collect();
    let mut k = ws.kinematics.clone();
    k.update(&rig, &q).unwrap();
    let reference = reference_frames(&rig, &q);
    for t in ["l_gripper", "r_gripper", "l_sole", "r_sole"] {
        let l = rig.link_id(t).unwrap();
        assert!(close(k.frame(l), &reference[l.index()], 1e-12), "{t}");
    }
}

/// A term that reads a frame without listing its links (the default `links()`): reads the
/// camera frame's height.
#[derive(Debug, Clone)]
struct CameraHeight(LinkId);

impl Term for CameraHeight {
    fn label(&self) -> &str {
        "camera height"
    }
    fn dim(&self) -> usize {
        1
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], _jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        r[0] = 1e-3 * ctx.kinematics.frame(self.0).translation.z;
    }
}

/// A term that does not list its links makes the plan every joint, so the frame it reads is
/// the true one, not a stale one left out of the goals' plan.
#[test]
fn a_term_that_does_not_list_its_links_sees_every_frame() {
    let rig = nao();
    let camera = rig.link_id("CameraTop_frame").unwrap();
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::position(rig.link_id("l_sole").unwrap(), Default::default())).unwrap();
    p.add_term(CameraHeight(camera)).unwrap();
    let q: Vec<f64> = (0..rig.dof()).map(|i| 0.2 + 0.1 * i as f64).collect();
    let q: Vec<f64> = q.iter().zip(rig.limits()).map(|(v, l)| v.clamp(l.lower, l.upper)).collect();
    let mut ws = p.workspace();
    assert!(ws.kinematics.is_complete());
    p.evaluate(&q, &mut ws, false).unwrap();
    let want = 1e-3 * link_pose(&rig, camera, &q).unwrap().translation.z;
    let goal_rows = 3;
    assert_eq!(ws.residual()[goal_rows], want);
}

/// A workspace planned for one link is refused by a problem that reads another, and a solver
/// that solved the first problem solves the second one right (it remakes its buffers).
#[test]
fn a_workspace_planned_for_other_links_is_refused() {
    let rig = nao();
    let (a, b) = (rig.link_id("l_gripper").unwrap(), rig.link_id("r_gripper").unwrap());
    let q_true: Vec<f64> = rig.limits().iter().map(|l| 0.5 * l.lower + 0.5 * l.upper + 0.1).collect();
    let mut pa = Problem::new(rig.clone());
    pa.add_goal(Goal::pose(a, link_pose(&rig, a, &q_true).unwrap())).unwrap();
    let mut pb = Problem::new(rig.clone());
    pb.add_goal(Goal::pose(b, link_pose(&rig, b, &q_true).unwrap())).unwrap();
    let q0 = rig.zero_pose();
    assert!(pb.check(&q0, &pa.workspace()).is_err());
    assert!(pb.check(&q0, &pb.workspace()).is_ok());
    let mut s = SolverKind::Lm.build(&Default::default()).unwrap();
    let mut report = SolveReport::default();
    s.solve_into(&pa, &q0, &mut report).unwrap();
    s.solve_into(&pb, &q0, &mut report).unwrap();
    let got = link_pose(&rig, b, &report.q).unwrap();
    let want = pb.goals()[0].target();
    assert!((got.translation.vector - want.translation.vector).norm() < 1e-4, "{got} against {want}");
}
