//! The UR5 URDF (tests/data/ur5.urdf, written from ur_description's ur_macro.xacro and ur5's
//! default_kinematics.yaml / joint_limits.yaml; see the file's header) against kinetik-core's
//! built-in `rigs::ur5()` (Universal Robots' published standard-DH table).
//!
//! # Frame corrections, derived
//!
//! Standard DH gives link frame i as `T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(α_i)`. In a URDF the
//! child frame is `origin · Rz(q)`, so joint i's origin must hold the constant part left over
//! from row i − 1 and the constant part of row i: `Tx(a_{i−1}) Rx(α_{i−1}) Tz(d_i)`. With the UR5
//! table (d1 = 0.089159, a2 = −0.425, a3 = −0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823,
//! α1 = π/2, α4 = π/2, α5 = −π/2):
//!
//! - shoulder_pan: `Tz(d1)` → xyz (0, 0, 0.089159);
//! - shoulder_lift: `Rx(π/2)` → rpy (π/2, 0, 0);
//! - elbow: `Tx(a2)` → xyz (−0.425, 0, 0);
//! - wrist_1: `Tx(a3) Tz(d4)` → xyz (−0.39225, 0, 0.10915);
//! - wrist_2: `Rx(π/2) Tz(d5)` = translation `Rx(π/2)(0, 0, d5)` = (0, −0.09465, 0), rpy (π/2, 0, 0);
//! - wrist_3: `Rx(−π/2) Tz(d6)` = translation (0, 0.0823, 0), rotation `Rx(−π/2)`, which
//!   ur_description writes as rpy (π/2, π, π): `Rz(π) Ry(π) = Rx(π)`, and `Rx(π) Rx(π/2) = Rx(−π/2)`.
//!
//! which are default_kinematics.yaml's values. So `base_link_inertia → wrist_3_link` is the DH
//! chain `base → tip` of `rigs::ur5()` (the last row's `Tx(a6) Rx(α6)` is the identity). The other
//! two frames are constant rotations about z:
//!
//! - `base_link → base_link_inertia` is rpy (0, 0, π): base_link (REP-103, x forward) is the DH
//!   base turned by `Rz(π)`;
//! - `wrist_3_link → flange → tool0` is rpy (0, −π/2, −π/2) then rpy (π/2, π, π/2):
//!   `Rz(−π/2) Ry(−π/2)` = [[0,1,0],[0,0,1],[1,0,0]] and `Rz(π/2) Ry(π) Rx(π/2)` =
//!   [[0,0,1],[−1,0,0],[0,−1,0]]; their product is diag(−1, −1, 1) = `Rz(π)`.
//!
//! Hence `T_base_link→tool0(q) = Rz(π) · T_DH(q) · Rz(π)`.
//!
//! Tolerance: the yaml rounds π/2 to 1.570796327 (2.1e-10 rad off) and carries ~2e-11 m residues;
//! over the UR5's ~1 m reach that is below 1e-9, which the comparisons use.

mod common;

use std::f64::consts::PI;

use common::{Rng, config, data, max_diff, pose, rz};
use kinetik_core::rigs;
use kinetik_urdf::{LoadOptions, Urdf, UrdfError, load_file};

const TOL: f64 = 1e-9;

fn ur5_urdf() -> Urdf {
    load_file(data("ur5.urdf"), &LoadOptions::default()).unwrap()
}

fn configs() -> Vec<Vec<f64>> {
    let dh = rigs::ur5();
    let mut rng = Rng::new(42);
    let mut out = vec![vec![0.0; 6]];
    out.extend((0..20).map(|_| config(&mut rng, &dh)));
    out
}

#[test]
fn joints_and_limits_are_read_from_the_file() {
    let rig = ur5_urdf().chain("base_link", "tool0").unwrap();
    let names: Vec<&str> = rig.dof_names().collect();
    assert_eq!(
        names,
        ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    );
    // joint_limits.yaml: ±360° everywhere except the elbow, ±180°.
    for (i, l) in rig.limits().iter().enumerate() {
        let want = if i == 2 { PI } else { 2.0 * PI };
        assert_eq!((l.lower, l.upper), (-want, want), "joint {i}");
    }
}

#[test]
fn inertia_base_to_wrist_3_is_the_dh_chain() {
    let rig = ur5_urdf().chain("base_link_inertia", "wrist_3_link").unwrap();
    let dh = rigs::ur5();
    for q in configs() {
        let (a, b) = (pose(&rig, "wrist_3_link", &q), pose(&dh, rigs::TIP, &q));
        assert!(max_diff(&a, &b) < TOL, "q = {q:?}: URDF {a} vs DH {b}");
    }
}

#[test]
fn base_link_to_tool0_is_the_dh_chain_turned_by_pi_about_z_at_both_ends() {
    let rig = ur5_urdf().chain("base_link", "tool0").unwrap();
    let dh = rigs::ur5();
    for q in configs() {
        let want = rz(PI) * pose(&dh, rigs::TIP, &q) * rz(PI);
        let got = pose(&rig, "tool0", &q);
        assert!(max_diff(&got, &want) < TOL, "q = {q:?}: URDF {got} vs corrected DH {want}");
    }
    // And without the corrections they differ (the test would notice a dropped fixed joint).
    let q = &configs()[1];
    assert!(max_diff(&pose(&rig, "tool0", q), &pose(&dh, rigs::TIP, q)) > 0.1);
}

#[test]
fn the_ros_industrial_base_frame_is_a_sibling_not_an_ancestor() {
    // `base` hangs off base_link next to base_link_inertia: tool0 is not below it.
    let e = ur5_urdf().chain("base", "tool0").unwrap_err();
    assert!(matches!(e, UrdfError::NotBelow { ref base, ref tip, .. } if base == "base" && tip == "tool0"), "{e:?}");
    assert!(e.to_string().contains("ur5.urdf"), "{e}");
}

#[test]
fn whole_tree_has_every_link_and_world_as_root() {
    let urdf = ur5_urdf();
    assert_eq!(urdf.root_link(), "world");
    let rig = urdf.whole_tree().unwrap();
    // world, base_link, base_link_inertia, six arm links, ft_frame, base, flange, tool0.
    assert_eq!(rig.link_count(), 13);
    assert_eq!(rig.dof(), 6);
}
