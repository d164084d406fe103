//! Helpers shared by the integration tests.
#![allow(dead_code)]

use kinetik_core::nalgebra::{Isometry3, UnitQuaternion, Vector3};
use kinetik_core::{Rig, kinematics};

/// Writes `text` to a fresh file under the temp dir whose name ends in `name` (for loaders'
/// file-and-line messages); the file is removed when the returned path is dropped.
pub fn temp_file(tag: &str, name: &str, text: &str) -> tempfile::TempPath {
    let path = tempfile::Builder::new()
        .prefix(&format!("kinetik-urdf-{tag}-"))
        .suffix(name)
        .tempfile()
        .unwrap()
        .into_temp_path();
    std::fs::write(&path, text).unwrap();
    path
}

/// Asserts that `e`'s message contains every one of `parts`.
pub fn assert_mentions(e: &kinetik_urdf::UrdfError, parts: &[&str]) {
    let msg = e.to_string();
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} should mention {p:?}");
    }
}

/// Path of a file under tests/data.
pub fn data(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// The project's seeded generator (SplitMix64, itself checked against the published reference
/// sequence in kinetik-core), so the random configurations are the same on every run and a
/// failure can be reproduced.
pub use kinetik_core::sampling::SplitMix64 as Rng;

/// A configuration uniformly inside the rig's limits (finite ones; ±π for unlimited).
pub fn config(rng: &mut Rng, rig: &Rig) -> Vec<f64> {
    rig.limits()
        .iter()
        .map(|l| {
            let (lo, hi) =
                if l.is_bounded() { (l.lower, l.upper) } else { (-std::f64::consts::PI, std::f64::consts::PI) };
            rng.uniform(lo, hi)
        })
        .collect()
}

/// Pose of link `link` of `rig` at `q`.
pub fn pose(rig: &Rig, link: &str, q: &[f64]) -> Isometry3<f64> {
    kinematics::link_pose(rig, rig.link_id(link).unwrap(), q).unwrap()
}

/// Largest difference between the entries of the two 4×4 homogeneous matrices.
pub fn max_diff(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.to_homogeneous() - b.to_homogeneous()).abs().max()
}

/// A rotation about z.
pub fn rz(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Default::default(), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle))
}
