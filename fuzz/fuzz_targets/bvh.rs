//! BVH text → `kinetik_bvh::parse_str`, then the rig, FK of the first frames, and the write →
//! parse round trip, as crates/kinetik-bvh/tests/fuzz.rs does: never a panic, FK finite at the
//! frames and the zero pose, short error messages whatever the input (issue 12), and written
//! text always parses again.
#![no_main]

use kinetik_bvh::{parse_str, write};
use kinetik_core::Kinematics;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let bvh = match parse_str(&text) {
        Ok(bvh) => bvh,
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.len() < 1024, "a {}-byte message: {}", msg.len(), &msg[..1024]);
            return;
        }
    };
    if let Ok(rig) = bvh.rig() {
        let mut k = Kinematics::new(&rig);
        let frames = bvh.frames();
        for theta in frames.iter().take(8).chain([&rig.zero_pose()]) {
            assert_eq!(theta.len(), rig.dof());
            k.update(&rig, theta).unwrap_or_else(|e| panic!("a loaded frame is refused: {e}"));
            for f in k.frames() {
                assert!(f.to_homogeneous().iter().all(|x| x.is_finite()), "FK not finite: {f}");
            }
        }
    }
    let _ = bvh.with_frames(bvh.frames());
    let again = parse_str(&write(&bvh)).unwrap_or_else(|e| panic!("written text does not parse: {e}"));
    assert_eq!(bvh.joints().len(), again.joints().len());
    assert_eq!(bvh.frame_count(), again.frame_count());
});
