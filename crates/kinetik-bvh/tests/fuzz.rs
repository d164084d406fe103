//! Malformed input never panics: arbitrary strings, arbitrary bytes, BVH-like token soup, and
//! random damage to (and truncation of) a valid file all give `Ok` or `Err`. Every `Ok` must
//! also convert (rig, frames, FK) without panicking, give finite FK at its frames and its zero
//! pose, and write back to text that parses to the same hierarchy and motion; every `Err`'s
//! message stays short, whatever the input (issue 12).

mod common;

use kinetik_bvh::{Bvh, parse_str, write};
use kinetik_core::Kinematics;
use proptest::prelude::*;

const WALK: &str = include_str!("data/walk.bvh");

fn exercise(text: &str) {
    let bvh = match parse_str(text) {
        Ok(bvh) => bvh,
        Err(e) => {
            // Quoted input is cut (48 characters at most per quote).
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
            // Whatever loads is within kinetik-core's ranges, so FK is finite.
            k.update(&rig, theta).unwrap_or_else(|e| panic!("a loaded frame is refused: {e}"));
            for f in k.frames() {
                assert!(f.to_homogeneous().iter().all(|x| x.is_finite()), "FK not finite: {f}");
            }
        }
    }
    let _ = bvh.with_frames(bvh.frames());
    let again = parse_str(&write(&bvh)).unwrap_or_else(|e| panic!("written text does not parse: {e}"));
    assert_same(&bvh, &again);
}

fn assert_same(a: &Bvh, b: &Bvh) {
    assert_eq!(a.joints().len(), b.joints().len());
    for (x, y) in a.joints().iter().zip(b.joints()) {
        assert_eq!(
            (&x.name, x.parent, x.offset, &x.channels, &x.end_sites),
            (&y.name, y.parent, y.offset, &y.channels, &y.end_sites)
        );
    }
    assert_eq!(a.frame_count(), b.frame_count());
    assert_eq!(a.frame_time(), b.frame_time());
    for i in 0..a.frame_count() {
        assert_eq!(a.raw_frame(i), b.raw_frame(i));
    }
}

/// Strings made of BVH-ish pieces, which reach far deeper than uniform noise.
fn bvhish() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("HIERARCHY\n"),
        Just("ROOT Hips "),
        Just("JOINT A\n"),
        Just("JOINT B "),
        Just("End Site "),
        Just("{"),
        Just("}\n"),
        Just("OFFSET 0 1 2\n"),
        Just("OFFSET 0 0 0 "),
        Just("OFFSET 1e308 -1e308 nan\n"),
        Just("OFFSET 1e100 -1e100 1e100\n"),
        Just("OFFSET 0 1.5e100 0\n"),
        Just("CHANNELS 3 Zrotation Xrotation Yrotation\n"),
        Just("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"),
        Just("CHANNELS 0\n"),
        Just("CHANNELS 2 xrotation XROTATION\n"),
        Just("MOTION\n"),
        Just("Frames: 1\n"),
        Just("Frames:2\n"),
        Just("Frames: 99999999999999\n"),
        Just("Frame Time: 0.03\n"),
        Just("1 2 3\n"),
        Just("0 0 0 0 0 0\n"),
        Just("1.79e308 -4e-320 -0\n"),
        Just("1e100 -1e100 1e308 -1.7976931348623157e308 1e101 0\n"),
        Just("\r\n"),
        Just("\t"),
    ]
    .prop_map(str::to_owned);
    // Deep nesting (the cap is 256 joints) and a long token (issue 12).
    let deep: String = (0..300).map(|i| format!("JOINT D{i} {{ OFFSET 0 1 0 CHANNELS 1 Zrotation\n")).collect();
    let hostile = prop_oneof![Just(deep), Just("x".repeat(5000))];
    let piece = prop_oneof![8 => piece, 2 => "[ -~]{0,6}", 1 => hostile];
    prop::collection::vec(piece, 0..40).prop_map(|v| v.concat())
}

fn char_floor(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_strings_never_panic(s in any::<String>()) {
        exercise(&s);
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        exercise(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn bvh_like_strings_never_panic(s in bvhish()) {
        exercise(&s);
    }

    #[test]
    fn damaged_files_never_panic(
        at in 0..WALK.len(),
        len in 0usize..40,
        insert in "[{} \t\r\nA-Za-z0-9.:+-]{0,8}",
    ) {
        // Cut `len` bytes at `at` and splice in a few BVH-ish characters.
        let start = char_floor(WALK, at);
        let end = char_floor(WALK, (start + len).min(WALK.len()));
        exercise(&format!("{}{}{}", &WALK[..start], insert, &WALK[end..]));
    }

    #[test]
    fn files_with_arbitrary_numbers_round_trip(
        picks in prop::collection::vec((any::<prop::sample::Index>(), any::<f64>()), 1..8),
    ) {
        // Replace numeric tokens of the valid file by arbitrary f64s (NaN and ±inf included):
        // the structure stays valid, so most of these parse and go through the round trip.
        let mut tokens: Vec<String> = WALK.split(' ').map(str::to_owned).collect();
        let numeric: Vec<usize> =
            (0..tokens.len()).filter(|&i| tokens[i].trim().parse::<f64>().is_ok()).collect();
        for (index, value) in picks {
            let i = numeric[index.index(numeric.len())];
            let newline = if tokens[i].ends_with('\n') { "\n" } else { "" };
            tokens[i] = format!("{value}{newline}");
        }
        exercise(&tokens.join(" "));
    }

    #[test]
    fn truncated_files_never_panic(at in 0..WALK.len()) {
        exercise(&WALK[..char_floor(WALK, at)]);
    }
}

#[test]
fn the_valid_file_passes_the_exercise() {
    // So the property tests exercise the conversion and round trip, not only errors.
    assert!(parse_str(WALK).is_ok());
    exercise(WALK);
}
