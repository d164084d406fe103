//! Property tests of FK and Jacobians over random rigs.
//!
//! Reference values: central differences of FK (for Jacobians) and an independent split of the
//! chain into two rigs (for composition).

use kinetik_core::check::check_link_jacobian;
use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::Vector3;
use kinetik_core::{Kinematics, LinkId};
use kinetik_testkit::strategies::{build_rig, joint_descs, rig_and_q};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Every link's 6×n geometric Jacobian equals central differences of its FK
    /// (position and angular velocity), for revolute, prismatic, fixed and mimic joints.
    #[test]
    fn link_jacobian_matches_central_differences((rig, q) in rig_and_q(8), point in [-0.5f64..0.5, -0.5..0.5, -0.5..0.5]) {
        for l in 0..rig.link_count() {
            let c = check_link_jacobian(&rig, LinkId::new(l), &Vector3::from(point), &q, 1e-6).unwrap();
            prop_assert!(c.max_scaled_error < 1e-6, "link {l}: error {} at {:?}\n{}\n{}", c.max_scaled_error, c.worst, c.analytic, c.numeric);
        }
    }

    /// Columns of parameters that do not move a link are exactly zero.
    #[test]
    fn jacobian_is_zero_off_the_ancestor_path((rig, q) in rig_and_q(8)) {
        let mut k = Kinematics::new(&rig);
        k.update(&rig, &q).unwrap();
        let mut j = kinetik_core::nalgebra::DMatrix::zeros(6, rig.dof());
        for l in 0..rig.link_count() {
            let link = LinkId::new(l);
            k.jacobian(&rig, link, &Vector3::new(0.1, 0.2, 0.3), &mut j).unwrap();
            for d in 0..rig.dof() {
                if !rig.dof_moves_link(d, link) {
                    prop_assert!(j.column(d).iter().all(|&x| x == 0.0));
                }
            }
        }
    }

    /// FK composes: a chain split at joint m into two rigs gives
    /// `T_full(q) = T_first(q[..m]) · T_second(q[m..])`.
    #[test]
    fn fk_composes_over_a_split_chain(descs in joint_descs(10), split in 0usize..100, q in prop::collection::vec(-3.0f64..3.0, 10)) {
        // Mimic joints would couple the halves; make them revolute for this test.
        let descs: Vec<_> = descs.into_iter().map(|mut d| { if d.1 == 3 { d.1 = 0; } d }).collect();
        let m = split % (descs.len() + 1);
        let full = build_rig(&descs, false, true);
        let first = build_rig(&descs[..m.max(1)], false, true);
        let (first, m) = if m == 0 { (None, 0) } else { (Some(first), m) };
        let dof_first = first.as_ref().map_or(0, |r| r.dof());
        let qf = &q[..full.dof()];
        let tip = LinkId::new(full.link_count() - 1);
        let t_full = link_pose(&full, tip, qf).unwrap();
        let t_first = match &first {
            Some(r) => link_pose(r, LinkId::new(r.link_count() - 1), &qf[..dof_first]).unwrap(),
            None => kinetik_core::nalgebra::Isometry3::identity(),
        };
        let t_second = if m < descs.len() {
            let second = build_rig(&descs[m..], false, true);
            link_pose(&second, LinkId::new(second.link_count() - 1), &qf[dof_first..]).unwrap()
        } else {
            kinetik_core::nalgebra::Isometry3::identity()
        };
        let composed = t_first * t_second;
        prop_assert!((composed.translation.vector - t_full.translation.vector).norm() < 1e-9);
        prop_assert!(composed.rotation.angle_to(&t_full.rotation) < 1e-9);
    }
}
