//! kinetik-collision's test arm (crates/kinetik-collision/tests/data/arm, written by its
//! make_arm.py) read by this crate: its kinematics are tests/data/ur5.urdf's, its collision
//! elements are the ones the script's table lists, every mesh it names exists, and its SRDF
//! reads: the adjacent pairs, the one the script proved always overlapping, and the pairs
//! sampling found never touching.
//!
//! Expected values: the script's table (README.md there) and ur5.urdf, which tests/ur5.rs checks
//! against Universal Robots' DH table.

mod common;

use std::path::{Path, PathBuf};

use common::{Rng, config, data, max_diff, pose};
use kinetik_core::LinkId;
use kinetik_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use kinetik_urdf::{Geometry, LoadOptions, Urdf, load_file, load_srdf};

fn arm_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinetik-collision/tests/data/arm")
}

fn arm() -> Urdf {
    load_file(arm_dir().join("arm.urdf"), &LoadOptions::default()).unwrap()
}

#[test]
fn the_kinematics_are_ur5_urdfs() {
    let (arm, ur5) = (arm(), load_file(data("ur5.urdf"), &LoadOptions::default()).unwrap());
    assert_eq!(arm.root_link(), "world");
    let a = arm.chain("base_link", "tool0").unwrap();
    let b = ur5.chain("base_link", "tool0").unwrap();
    assert_eq!(a.dof_names().collect::<Vec<_>>(), b.dof_names().collect::<Vec<_>>());
    assert_eq!(a.limits(), b.limits());
    let mut rng = Rng::new(11);
    for k in 0..21 {
        let q = if k == 0 { vec![0.0; 6] } else { config(&mut rng, &a) };
        for link in ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_3_link", "tool0"] {
            let (x, y) = (pose(&a, link, &q), pose(&b, link, &q));
            assert!(max_diff(&x, &y) < 1e-12, "{link} at {q:?}: {x} vs {y}");
        }
    }
}

#[test]
fn the_collision_elements_are_the_scripts_table() {
    let urdf = arm();
    let mesh = |file: &str, scale: f64| Geometry::Mesh { filename: file.into(), scale: Vector3::repeat(scale) };
    let pkg = |name: &str| format!("package://kinetik_test_arm/meshes/{name}");
    let want: Vec<(&str, &str, Geometry)> = vec![
        ("base_link", "base_shell", mesh(&pkg("base.stl"), 1.0)),
        ("base_link", "mounting_plate", Geometry::Box { size: Vector3::new(0.2, 0.2, 0.02) }),
        ("shoulder_link", "shoulder_shell", mesh(&pkg("shoulder.stl"), 1.0)),
        ("upper_arm_link", "upper_arm_shell", mesh(&pkg("upper_arm.stl"), 1.0)),
        ("forearm_link", "forearm_shell", mesh(&pkg("forearm_mm.stl"), 0.001)),
        ("wrist_1_link", "wrist_1_shell", mesh(&pkg("wrist_1.stl"), 1.0)),
        ("wrist_2_link", "wrist_2_shell", mesh("kinetik_test_arm/meshes/wrist_2.stl", 1.0)),
        ("wrist_3_link", "wrist_3_shell", mesh(&pkg("wrist_3.stl"), 1.0)),
        ("wrist_3_link", "tool_ball", Geometry::Sphere { radius: 0.04 }),
        ("camera_link", "camera_body", Geometry::Box { size: Vector3::new(0.025, 0.09, 0.025) }),
    ];
    let got: Vec<(&str, &str, Geometry)> =
        urdf.collisions().iter().map(|c| (c.link.as_str(), c.name.as_deref().unwrap(), c.geometry.clone())).collect();
    assert_eq!(got, want);
    // The mesh cylinders are along z in their files: the origins turn z onto the link's axis.
    let turned = |name: &str| urdf.collisions().iter().find(|c| c.name.as_deref() == Some(name)).unwrap().origin;
    let z = Vector3::z();
    assert!((turned("upper_arm_shell") * z - Vector3::x()).norm() < 1e-15);
    assert!((turned("shoulder_shell") * z - Vector3::y()).norm() < 1e-15);
    assert_eq!(turned("wrist_1_shell"), Isometry3::identity());
    let ball = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.03), UnitQuaternion::identity());
    assert_eq!(turned("tool_ball"), ball);
}

#[test]
fn every_mesh_named_exists_as_a_96_triangle_stl() {
    let dir = arm_dir();
    for c in arm().collisions() {
        let Geometry::Mesh { filename, .. } = &c.geometry else { continue };
        let path = match filename.strip_prefix("package://kinetik_test_arm/") {
            Some(rest) => dir.join("kinetik_test_arm").join(rest),
            None => dir.join(filename),
        };
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        if bytes.starts_with(b"solid") {
            let text = String::from_utf8(bytes).unwrap();
            assert_eq!(text.matches("facet normal").count(), 96, "{}", path.display());
        } else {
            // Binary STL: an 80-byte header, a u32 count, 50 bytes per triangle.
            assert_eq!(u32::from_le_bytes(bytes[80..84].try_into().unwrap()), 96, "{}", path.display());
            assert_eq!(bytes.len(), 84 + 96 * 50, "{}", path.display());
        }
    }
}

#[test]
fn the_srdf_pairs_are_adjacent_but_the_always_overlapping_and_never_touching_ones() {
    let urdf = arm();
    let pairs = load_srdf(arm_dir().join("arm.srdf"), &urdf).unwrap();
    assert_eq!(pairs.len(), 16, "{pairs:?}");
    let (adjacent, other): (Vec<_>, Vec<_>) = pairs.iter().partition(|(a, b)| urdf.adjacent(a, b));
    assert_eq!(adjacent.len(), 7);
    // The script's one "Always" pair, then its eight "Never" pairs (NEVER in make_arm.py).
    assert_eq!(other[0], &("base_link".to_owned(), "upper_arm_link".to_owned()));
    assert_eq!(other.len(), 9);
}

#[test]
fn the_camera_and_the_world_attach_to_the_chain() {
    let urdf = arm();
    let rig = urdf.chain("base_link", "tool0").unwrap();
    let (id, t) = urdf.attachment(&rig, "camera_link").unwrap();
    assert_eq!(rig.links()[id.index()].name, "forearm_link");
    // camera_joint's origin in the script: xyz -0.2 0 0.06, rpy 0 0 0.
    assert_eq!(t, Isometry3::from_parts(Translation3::new(-0.2, 0.0, 0.06), UnitQuaternion::identity()));
    assert_eq!(urdf.attachment(&rig, "world"), Some((LinkId::ROOT, Isometry3::identity())));
}
