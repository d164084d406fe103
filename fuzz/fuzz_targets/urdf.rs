//! URDF text → `kinetik_urdf::parse_str`, then every chain from the root to a leaf, as
//! crates/kinetik-urdf/tests/fuzz.rs does: any input must give `Ok` or `Err`, never a panic (nor
//! a stack overflow); every rig built gives finite FK at its zero and mid poses; every error
//! message stays short, whatever the input (issue 12).
#![no_main]

use kinetik_core::{Kinematics, Rig};
use kinetik_urdf::{LoadOptions, UrdfError, parse_str};
use libfuzzer_sys::fuzz_target;

fn check_error(e: &UrdfError) {
    let msg = e.to_string();
    assert!(msg.len() < 1024, "a {}-byte message: {}", msg.len(), &msg[..1024]);
}

fn check_rig(r: Result<Rig, UrdfError>) {
    let rig = match r {
        Ok(rig) => rig,
        Err(e) => return check_error(&e),
    };
    let mut k = Kinematics::new(&rig);
    for q in [rig.zero_pose(), rig.mid_pose()] {
        k.update(&rig, &q).unwrap_or_else(|e| panic!("a rig refuses its own pose: {e}"));
        for f in k.frames() {
            assert!(f.to_homogeneous().iter().all(|x| x.is_finite()), "FK not finite: {f}");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let xml = String::from_utf8_lossy(data);
    for options in [LoadOptions::default(), LoadOptions { floating_as_fixed: true, ..Default::default() }] {
        match parse_str(&xml, &options) {
            Ok(urdf) => {
                check_rig(urdf.whole_tree());
                let root = urdf.root_link().to_owned();
                let leaves: Vec<String> = urdf.leaf_links().map(str::to_owned).collect();
                for leaf in &leaves {
                    check_rig(urdf.chain(&root, leaf));
                }
                let tips: Vec<&str> = leaves.iter().map(String::as_str).collect();
                check_rig(urdf.chains(&root, &tips));
            }
            Err(e) => check_error(&e),
        }
    }
});
