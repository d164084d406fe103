//! The Panda URDF (tests/data/panda.urdf, written from franka_description's panda_arm.xacro and
//! hand.xacro; see the file's header) against kinetik-core's built-in `rigs::panda()`, which is
//! written from the Franka Control Interface's modified-DH table. The two share the published
//! numbers but not the derivation (URDF joint origins vs DH rows), so agreement to 1e-12 checks
//! the rpy convention, the origin-then-motion order and the parsing of every number.

mod common;

use std::f64::consts::FRAC_PI_4;

use common::{Rng, config, data, max_diff, pose, rz};
use kinetik_core::nalgebra::{Isometry3, Vector3};
use kinetik_core::{Actuation, rigs};
use kinetik_urdf::{LoadOptions, MimicPolicy, Urdf, UrdfError, load_file};

fn panda_urdf() -> Urdf {
    load_file(data("panda.urdf"), &LoadOptions::default()).unwrap()
}

#[test]
fn arm_chain_has_the_seven_joints_and_the_published_limits() {
    let rig = panda_urdf().chain("panda_link0", "panda_link8").unwrap();
    let names: Vec<&str> = rig.dof_names().collect();
    assert_eq!(names, (1..=7).map(|i| format!("panda_joint{i}")).collect::<Vec<_>>());
    // The same decimals as rigs::panda() (Franka docs), read from the URDF's <limit>s.
    assert_eq!(rig.limits(), rigs::panda().limits());
    assert_eq!(rig.links()[0].name, "panda_link0");
    assert!(rig.link_id("panda_link8").is_ok());
}

#[test]
fn arm_fk_matches_the_dh_rig_at_zero_and_random_poses() {
    let urdf_rig = panda_urdf().chain("panda_link0", "panda_link8").unwrap();
    let dh = rigs::panda();
    // The zero pose itself (outside joint 4's range; FK does not care), then 20 configurations
    // uniformly within the limits.
    let mut configs = vec![vec![0.0; 7]];
    let mut rng = Rng::new(5);
    configs.extend((0..20).map(|_| config(&mut rng, &dh)));
    for q in &configs {
        let a = pose(&urdf_rig, "panda_link8", q);
        let b = pose(&dh, rigs::TIP, q);
        assert!(max_diff(&a, &b) < 1e-12, "q = {q:?}: URDF {a} vs DH {b}");
    }
    // A sanity value for the zero pose, by hand from the DH table: the arm stands upright with
    // the flange pointing down, at x = a3 − a4 + a6 = 0.0825 − 0.0825 + 0.088 = 0.088 and
    // z = d1 + d3 + d5 − d_F = 0.333 + 0.316 + 0.384 − 0.107 = 0.926.
    let p = pose(&urdf_rig, "panda_link8", &configs[0]).translation.vector;
    assert!((p - Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-12, "{p}");
}

#[test]
fn hand_tcp_is_the_flange_turned_by_minus_pi_over_4_and_moved_0_1034_along_z() {
    // hand.xacro: panda_hand at rpy="0 0 -pi/4" on panda_link8; hand_tcp 0.1034 along the hand's z.
    let rig = panda_urdf().chain("panda_link0", "panda_hand_tcp").unwrap();
    assert_eq!(rig.dof(), 7);
    let dh = rigs::panda();
    let mut rng = Rng::new(11);
    for _ in 0..5 {
        let q = config(&mut rng, &dh);
        let want = pose(&dh, rigs::TIP, &q) * rz(-FRAC_PI_4) * Isometry3::translation(0.0, 0.0, 0.1034);
        assert!(max_diff(&pose(&rig, "panda_hand_tcp", &q), &want) < 1e-12);
    }
}

#[test]
fn whole_tree_loads_with_the_mimic_finger_and_the_continuous_joint() {
    let urdf = panda_urdf();
    assert_eq!(urdf.name(), "panda");
    assert_eq!(urdf.root_link(), "world");
    let rig = urdf.whole_tree().unwrap();
    // world, link0..8, lidar, hand, hand_tcp, two fingers.
    assert_eq!(rig.link_count(), 15);
    // File order: the lidar joint comes before panda_joint1 in the file; finger 2 mimics finger 1.
    let names: Vec<&str> = rig.dof_names().collect();
    let mut want = vec!["panda_lidar_spin_joint".to_string()];
    want.extend((1..=7).map(|i| format!("panda_joint{i}")));
    want.push("panda_finger_joint1".into());
    assert_eq!(names, want);
    let j2 = &rig.joints()[rig.joint_id("panda_finger_joint2").unwrap().index()];
    let d1 = rig.dof_of("panda_finger_joint1").unwrap();
    // <mimic joint="panda_finger_joint1"/>: multiplier and offset default to 1 and 0.
    assert_eq!(j2.actuation, Actuation::Mimic { dof: d1, multiplier: 1.0, offset: 0.0 });
    let mut ends: Vec<&str> = urdf.leaf_links().collect();
    ends.sort_unstable();
    assert_eq!(ends, ["panda_hand_tcp", "panda_leftfinger", "panda_lidar_link", "panda_rightfinger"]);
}

#[test]
fn continuous_joint_is_unlimited_and_turns_past_pi() {
    let rig = panda_urdf().chain("panda_link0", "panda_lidar_link").unwrap();
    assert_eq!(rig.dof(), 1);
    // Its <limit effort velocity> has no lower/upper, and a continuous joint ignores them anyway.
    assert_eq!(rig.limits()[0].lower, f64::NEG_INFINITY);
    assert_eq!(rig.limits()[0].upper, f64::INFINITY);
    // 2π + 0.5 rad is the same pose as 0.5 rad (origin xyz="-0.1 0 0.1", axis z).
    let a = pose(&rig, "panda_lidar_link", &[0.5]);
    let b = pose(&rig, "panda_lidar_link", &[0.5 + 2.0 * std::f64::consts::PI]);
    assert!(max_diff(&a, &b) < 1e-12);
    assert!((a.translation.vector - Vector3::new(-0.1, 0.0, 0.1)).norm() < 1e-15);
}

#[test]
fn fingers_move_together_through_the_mimic() {
    let urdf = panda_urdf();
    let rig = urdf.chains("panda_link0", &["panda_leftfinger", "panda_rightfinger"]).unwrap();
    // Seven arm joints and finger 1; finger 2 has no parameter of its own.
    assert_eq!(rig.dof(), 8);
    assert_eq!(rig.dof_names().last(), Some("panda_finger_joint1"));
    let mut rng = Rng::new(3);
    for _ in 0..5 {
        let q = config(&mut rng, &rig);
        let s = q[7];
        let hand = pose(&rig, "panda_link8", &q) * rz(-FRAC_PI_4);
        let left = hand.inverse() * pose(&rig, "panda_leftfinger", &q);
        let right = hand.inverse() * pose(&rig, "panda_rightfinger", &q);
        // hand.xacro: both fingers at z = 0.0584, finger 1 along +y, finger 2 along −y, same value.
        assert!((left.translation.vector - Vector3::new(0.0, s, 0.0584)).norm() < 1e-12);
        assert!((right.translation.vector - Vector3::new(0.0, -s, 0.0584)).norm() < 1e-12);
    }
}

#[test]
fn mimic_whose_leader_is_outside_the_chain_is_independent_or_an_error() {
    // The chain to the right finger does not contain finger 1, the leader of finger 2.
    let rig = panda_urdf().chain("panda_link0", "panda_rightfinger").unwrap();
    assert_eq!(rig.dof(), 8);
    assert_eq!(rig.dof_names().last(), Some("panda_finger_joint2"));
    // Its own <limit lower="0.0" upper="0.04">.
    assert_eq!((rig.limits()[7].lower, rig.limits()[7].upper), (0.0, 0.04));

    let strict = LoadOptions { mimic_leader_outside: MimicPolicy::Error, ..Default::default() };
    let e = load_file(data("panda.urdf"), &strict).unwrap().chain("panda_link0", "panda_rightfinger").unwrap_err();
    assert!(matches!(e, UrdfError::Mimic { ref joint, .. } if joint == "panda_finger_joint2"), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("panda.urdf") && msg.contains("panda_finger_joint1"), "{msg}");
    // The <mimic> element's line in the file.
    let line = include_str!("data/panda.urdf").lines().position(|l| l.contains("<mimic joint=")).unwrap() + 1;
    assert!(msg.contains(&format!("(line {line})")), "{msg}");
}

#[test]
fn link_outside_the_arm_is_not_below_the_hand() {
    let e = panda_urdf().chain("panda_hand", "panda_link3").unwrap_err();
    assert!(matches!(e, UrdfError::NotBelow { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("`panda_link3`") && msg.contains("`panda_hand`") && msg.contains("panda.urdf"), "{msg}");
}
