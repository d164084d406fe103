//! Helpers shared by the integration tests: a small skeleton with unusual channel orders,
//! written to BVH text by the tests themselves, and a deterministic random generator.
#![allow(dead_code)]

use std::fmt::Write as _;
use std::path::PathBuf;

/// Path of a file under tests/data.
pub fn data(name: &str) -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// Writes `text` to a fresh file under the temp dir whose name ends in `name` (for loaders'
/// file-and-line messages); the file is removed when the returned path is dropped.
pub fn temp_file(name: &str, text: &str) -> tempfile::TempPath {
    let path = tempfile::Builder::new().prefix("kinetik-bvh-tests-").suffix(name).tempfile().unwrap().into_temp_path();
    std::fs::write(&path, text).unwrap();
    path
}

/// A joint of a test skeleton (the tests' own description, independent of the crate's).
#[derive(Debug, Clone)]
pub struct Spec {
    pub name: &'static str,
    pub parent: Option<usize>,
    pub offset: [f64; 3],
    pub channels: &'static [&'static str],
    pub end_site: Option<[f64; 3]>,
}

/// A multi-branch skeleton with unusual channel orders, a 3-, 2-, 1- and 0-channel joint,
/// position channels on the root in the order X Z Y, a non-root joint with 6 channels, a joint
/// listing positions between rotations, and zero-length bones (OFFSET 0 0 0).
pub fn skeleton() -> Vec<Spec> {
    let s = |name, parent, offset, channels, end_site| Spec { name, parent, offset, channels, end_site };
    vec![
        // 0
        s(
            "Hips",
            None,
            [1.0, 2.0, 3.0],
            &["Xposition", "Zposition", "Yposition", "Yrotation", "Xrotation", "Zrotation"][..],
            None,
        ),
        // 1: zero-length bone
        s("Spine", Some(0), [0.0, 0.0, 0.0], &["Zrotation", "Yrotation", "Xrotation"][..], None),
        // 2
        s("Neck", Some(1), [0.0, 10.0, 0.5], &["Xrotation", "Zrotation", "Yrotation"][..], Some([0.0, 5.0, 0.0])),
        // 3: two channels
        s("LeftArm", Some(1), [5.0, 8.0, -1.0], &["Yrotation", "Xrotation"][..], None),
        // 4: zero-length bone, one channel
        s("LeftHand", Some(3), [0.0, 0.0, 0.0], &["Zrotation"][..], Some([3.0, 0.0, 0.0])),
        // 5: YXZ as in the brief
        s("LeftLeg", Some(0), [3.0, -2.0, 0.0], &["Yrotation", "Xrotation", "Zrotation"][..], None),
        // 6: no channels
        s("LeftFoot", Some(5), [0.0, -12.0, 1.0], &[][..], Some([0.0, 0.0, 4.0])),
        // 7: six channels on a non-root joint
        s(
            "RightLeg",
            Some(0),
            [-3.0, -2.0, 0.0],
            &["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"][..],
            Some([0.0, -10.0, 0.0]),
        ),
        // 8: positions listed between rotations
        s(
            "Tail",
            Some(0),
            [0.0, 0.5, -2.0],
            &["Zrotation", "Xposition", "Xrotation", "Yposition"][..],
            Some([0.0, 0.0, -3.0]),
        ),
    ]
}

/// Total number of channels.
pub fn channel_count(skel: &[Spec]) -> usize {
    skel.iter().map(|j| j.channels.len()).sum()
}

/// BVH text of `skel` with the given frames (values in file order, degrees). Numbers are
/// printed with `{}` (exact), so the file's values are exactly `frames`.
pub fn bvh_text(skel: &[Spec], frames: &[Vec<f64>], frame_time: f64) -> String {
    fn body(skel: &[Spec], j: usize, depth: usize, s: &mut String) {
        let pad = "  ".repeat(depth);
        let sp = &skel[j];
        let kw = if sp.parent.is_none() { "ROOT" } else { "JOINT" };
        let _ = writeln!(s, "{pad}{kw} {}\n{pad}{{", sp.name);
        let o = sp.offset;
        let _ = writeln!(s, "{pad}  OFFSET {} {} {}", o[0], o[1], o[2]);
        let _ = writeln!(s, "{pad}  CHANNELS {} {}", sp.channels.len(), sp.channels.join(" "));
        for (k, c) in skel.iter().enumerate() {
            if c.parent == Some(j) {
                body(skel, k, depth + 1, s);
            }
        }
        if let Some(e) = sp.end_site {
            let _ = writeln!(s, "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {} {} {}\n{pad}  }}", e[0], e[1], e[2]);
        }
        let _ = writeln!(s, "{pad}}}");
    }
    let mut s = String::from("HIERARCHY\n");
    for (j, sp) in skel.iter().enumerate() {
        if sp.parent.is_none() {
            body(skel, j, 0, &mut s);
        }
    }
    let _ = writeln!(s, "MOTION\nFrames: {}\nFrame Time: {frame_time}", frames.len());
    for f in frames {
        let row: Vec<String> = f.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(s, "{}", row.join(" "));
    }
    s
}

/// The project's seeded generator (SplitMix64, itself checked against the published reference
/// sequence in kinetik-core).
pub use kinetik_core::sampling::SplitMix64 as Rng;

/// Random frames for `skel`: rotations in [−180, 180] degrees, positions in [−50, 50].
pub fn random_frames(skel: &[Spec], n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            skel.iter()
                .flat_map(|j| j.channels.iter())
                .map(|c| if c.ends_with("rotation") { rng.uniform(-180.0, 180.0) } else { rng.uniform(-50.0, 50.0) })
                .collect()
        })
        .collect()
}
