//! Error cases: each asserts the variant and that the message names the line and the token
//! (and the file, when loaded from one).

mod common;

use common::temp_file;
use kinetik_bvh::{BvhError, load_file, parse_str};

/// A valid two-joint file; the line numbers are those in the comments of the tests below.
const BASE: &str = "HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Knee
  {
    OFFSET 0 -10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.04
0 1 2 3 4 5 6 7 8
9 8 7 6 5 4 3 2 1
";

/// BASE with line `n` (1-based) replaced by `text`.
fn with_line(n: usize, text: &str) -> String {
    let mut lines: Vec<&str> = BASE.lines().collect();
    lines[n - 1] = text;
    lines.join("\n") + "\n"
}

/// Loads `text` from a temp file, expecting an error, and checks it mentions the file and `parts`.
fn fails(name: &str, text: &str, parts: &[&str]) -> BvhError {
    let path = temp_file(name, text);
    let e = load_file(&path).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains(&path.display().to_string()), "message {msg:?} should name the file");
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} should mention {p:?}");
    }
    // The same text from a string gives the same variant, without a file.
    let e2 = parse_str(text).unwrap_err();
    assert_eq!(std::mem::discriminant(&e), std::mem::discriminant(&e2));
    assert!(!e2.to_string().contains(&path.display().to_string()));
    e
}

#[test]
fn the_base_file_is_valid() {
    // The fixture the cases below break, so each failure is due to the one change.
    let bvh = parse_str(BASE).unwrap();
    assert_eq!((bvh.joints().len(), bvh.channel_count(), bvh.frame_count()), (2, 9, 2));
    assert!(bvh.rig().is_ok());
}

#[test]
fn io_and_encoding() {
    let path = std::env::temp_dir().join("kinetik-bvh-no-such-dir/none.bvh");
    let e = load_file(&path).unwrap_err();
    assert!(matches!(e, BvhError::Io { .. }), "{e:?}");
    assert!(e.to_string().contains(&path.display().to_string()));

    let path = temp_file("latin1.bvh", "");
    let mut bytes = BASE.as_bytes().to_vec();
    let at = BASE.find("Knee").unwrap();
    bytes[at] = 0xE9; // a Latin-1 'é' on line 6
    std::fs::write(&path, bytes).unwrap();
    let e = load_file(&path).unwrap_err();
    assert!(matches!(e, BvhError::Encoding { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("line 6") && msg.contains(&path.display().to_string()), "{msg}");
}

#[test]
fn truncated_files() {
    for (cut_after, parts) in [
        ("", &["HIERARCHY", "line 1"][..]),
        ("OFFSET 0 -10", &["OFFSET z of joint `Knee`", "line 8"][..]),
        ("CHANNELS 3 Zrotation", &["channel name of joint `Knee`", "line 9"][..]),
        ("End Site\n", &["End Site of `Knee`", "line 10"][..]),
        ("  }\n}\n", &["MOTION", "line 15"][..]),
        ("Frames:", &["value of `Frames:`", "line 17"][..]),
        ("Frames: 2\n", &["Frame Time:", "line 17"][..]),
    ] {
        let end = if cut_after.is_empty() { 0 } else { BASE.find(cut_after).unwrap() + cut_after.len() };
        let e = fails("truncated.bvh", &BASE[..end], parts);
        assert!(matches!(e, BvhError::UnexpectedEof { .. }), "{cut_after:?}: {e:?}");
    }
    // Cut inside a joint body: the open joint and where it was opened are named.
    let end = BASE.find("    End Site").unwrap();
    let e = fails("truncated.bvh", &BASE[..end], &["joint `Knee` (opened on line 6)", "line 9"]);
    assert!(matches!(e, BvhError::UnexpectedEof { .. }), "{e:?}");
    // Cut in the rows: fewer rows than declared.
    let end = BASE.find("9 8 7").unwrap();
    let e = fails("truncated.bvh", &BASE[..end], &["`Frames: 2`", "line 17", "1 frame rows"]);
    assert!(matches!(e, BvhError::FrameCount { declared: 2, .. }), "{e:?}");
    // Cut in the middle of a row: that row is short.
    let end = BASE.find("3 2 1").unwrap();
    let e = fails("truncated.bvh", &BASE[..end], &["frame 1", "line 20", "6 values, expected 9", "`Knee.Zrotation`"]);
    assert!(matches!(e, BvhError::RowLength { frame: 1, expected: 9, got: 6, .. }), "{e:?}");
}

#[test]
fn missing_braces() {
    let e = fails("brace.bvh", &with_line(7, ""), &["`OFFSET`", "`{` after JOINT `Knee`", "line 8"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
    let e = fails("brace.bvh", &with_line(15, ""), &["`MOTION`", "closing joint `Hips` (opened on line 2)", "line 16"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
    let e = fails("brace.bvh", &with_line(11, ""), &["`OFFSET`", "`{` opening the End Site of `Knee`", "line 12"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
    let e = fails("brace.bvh", &with_line(3, "}"), &["`}`", "`{` after ROOT `Hips`", "line 3"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
    // A name is needed.
    let e = fails("brace.bvh", &with_line(6, "  JOINT"), &["`{`", "joint name after `JOINT`", "line 7"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
    // Junk between the hierarchy and MOTION.
    let e = fails("junk.bvh", &with_line(16, "MOTON"), &["`MOTON`", "ROOT or MOTION", "line 16"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
    let e = fails("junk.bvh", &with_line(8, "    OFFSET 0 -10 0 BONE"), &["`BONE`", "joint `Knee`", "line 8"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
    let e = fails("junk.bvh", &with_line(1, "HIERARCH"), &["`HIERARCH`", "HIERARCHY", "line 1"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
}

#[test]
fn bad_channels() {
    let e = fails(
        "ch.bvh",
        &with_line(9, "CHANNELS 3 Zrotation Wrotation Yrotation"),
        &["joint `Knee`", "`Wrotation`", "line 9"],
    );
    assert!(matches!(e, BvhError::UnknownChannel { .. }), "{e:?}");
    // Fewer names than the count: the next token is not a channel.
    let e = fails("ch.bvh", &with_line(9, "CHANNELS 3 Zrotation Xrotation"), &["joint `Knee`", "`End`", "line 10"]);
    assert!(matches!(e, BvhError::UnknownChannel { .. }), "{e:?}");
    let e = fails(
        "ch.bvh",
        &with_line(9, "CHANNELS 3 Zrotation Xrotation Zrotation"),
        &["joint `Knee`", "`Zrotation`", "twice", "line 9"],
    );
    assert!(matches!(e, BvhError::DuplicateChannel { .. }), "{e:?}");
    for count in ["three", "7", "-1", "3.0"] {
        let e = fails(
            "ch.bvh",
            &with_line(9, &format!("CHANNELS {count} Zrotation Xrotation Yrotation")),
            &["joint `Knee`", &format!("`{count}`"), "line 9"],
        );
        assert!(matches!(e, BvhError::ChannelCount { .. }), "{e:?}");
    }
    let e = fails(
        "ch.bvh",
        &with_line(9, "CHANNELS 3 Zrotation Xrotation Yrotation\nCHANNELS 0"),
        &["`CHANNELS`", "joint `Knee` already has one", "line 10"],
    );
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
}

#[test]
fn bad_numbers() {
    for (tok, variant_is_nan) in [
        ("nan", true),
        ("NaN", true),
        ("inf", true),
        ("-infinity", true),
        ("1e999", true),
        ("1.2.3", false),
        ("0,5", false),
    ] {
        let e = fails(
            "num.bvh",
            &with_line(8, &format!("OFFSET 0 {tok} 0")),
            &["OFFSET y of joint `Knee`", &format!("`{tok}`"), "line 8"],
        );
        if variant_is_nan {
            assert!(matches!(e, BvhError::NonFinite { .. }), "{tok}: {e:?}");
        } else {
            assert!(matches!(e, BvhError::InvalidNumber { .. }), "{tok}: {e:?}");
        }
        let e = fails(
            "num.bvh",
            &with_line(20, &format!("9 8 7 6 {tok} 4 3 2 1")),
            &["frame 1, channel `Hips.Xrotation`", &format!("`{tok}`"), "line 20"],
        );
        assert!(matches!(e, BvhError::NonFinite { .. } | BvhError::InvalidNumber { .. }), "{e:?}");
    }
    let e = fails("num.bvh", &with_line(12, "OFFSET 0 -5 x"), &["OFFSET z of End Site of `Knee`", "`x`", "line 12"]);
    assert!(matches!(e, BvhError::InvalidNumber { .. }), "{e:?}");
    let e = fails("num.bvh", &with_line(18, "Frame Time: inf"), &["Frame Time:", "`inf`", "line 18"]);
    assert!(matches!(e, BvhError::NonFinite { .. }), "{e:?}");
    let e = fails("num.bvh", &with_line(18, "Frame Time: -0.04"), &["Frame Time:", "`-0.04`", "line 18"]);
    assert!(matches!(e, BvhError::InvalidNumber { .. }), "{e:?}");
    for n in ["-1", "2.5", "two"] {
        let e = fails("num.bvh", &with_line(17, &format!("Frames: {n}")), &["Frames:", &format!("`{n}`"), "line 17"]);
        assert!(matches!(e, BvhError::InvalidNumber { .. }), "{e:?}");
    }
    let e = fails("num.bvh", &with_line(18, "Frame Time: 0.04 0 1 2"), &["`0`", "Frame Time:", "line 18"]);
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
}

#[test]
fn wrong_row_lengths_and_frame_counts() {
    let e = fails(
        "rows.bvh",
        &with_line(19, "0 1 2 3 4 5 6 7 8 9"),
        &["frame 0", "line 19", "10 values, expected 9", "`9`"],
    );
    assert!(matches!(e, BvhError::RowLength { frame: 0, expected: 9, got: 10, .. }), "{e:?}");
    let e =
        fails("rows.bvh", &with_line(20, "9 8 7 6 5 4 3 2"), &["frame 1", "line 20", "8 values", "`Knee.Yrotation`"]);
    assert!(matches!(e, BvhError::RowLength { frame: 1, got: 8, .. }), "{e:?}");
    // More rows than declared.
    let e = fails("rows.bvh", &with_line(17, "Frames: 1"), &["`Frames: 1`", "line 17", "line 20"]);
    assert!(matches!(e, BvhError::FrameCount { declared: 1, .. }), "{e:?}");
    // Fewer.
    let e = fails("rows.bvh", &with_line(17, "Frames: 3"), &["`Frames: 3`", "line 17", "2 frame rows"]);
    assert!(matches!(e, BvhError::FrameCount { declared: 3, .. }), "{e:?}");
}

#[test]
fn structural_errors() {
    let e = fails("dup.bvh", &with_line(6, "  JOINT Hips"), &["joint `Hips`", "line 6", "first defined on line 2"]);
    assert!(matches!(e, BvhError::DuplicateJoint { first_line: 2, .. }), "{e:?}");
    let e = fails("offset.bvh", &with_line(8, ""), &["joint `Knee`", "no OFFSET", "line 14"]);
    assert!(matches!(e, BvhError::MissingOffset { .. }), "{e:?}");
    let e = fails("offset.bvh", &with_line(12, ""), &["End Site of `Knee`", "no OFFSET", "line 13"]);
    assert!(matches!(e, BvhError::MissingOffset { .. }), "{e:?}");
    let e = fails(
        "offset.bvh",
        &with_line(8, "OFFSET 0 -10 0 OFFSET 0 0 0"),
        &["`OFFSET`", "joint `Knee` already has one", "line 8"],
    );
    assert!(matches!(e, BvhError::Syntax { .. }), "{e:?}");
}

#[test]
fn name_clashes_in_the_rig_name_the_joint_and_line() {
    let path = temp_file("clash.bvh", &with_line(6, "  JOINT world"));
    let mut bvh = load_file(&path).unwrap();
    let e = bvh.rig().unwrap_err();
    assert!(matches!(e, BvhError::Core { .. }), "{e:?}");
    let msg = e.to_string();
    for p in ["joint `world`", "line 6", &path.display().to_string()] {
        assert!(msg.contains(p), "{msg:?} should mention {p:?}");
    }
    bvh.set_base_link("origin");
    assert!(bvh.rig().is_ok());

    // A joint named like the End Site link of another.
    let text = with_line(6, "  JOINT Hips_end");
    let text = text.replacen("    End Site\n    {\n      OFFSET 0 -5 0\n    }\n", "", 1);
    let text = text.replacen("  OFFSET 0 0 0\n", "  OFFSET 0 0 0\n  End Site { OFFSET 1 0 0 }\n", 1);
    let e = parse_str(&text).unwrap().rig().unwrap_err();
    assert!(matches!(e, BvhError::Core { .. }), "{e:?}");
    assert!(e.to_string().contains("Hips_end") && e.to_string().contains("line"), "{e}");
}

#[test]
fn offsets_overflowing_with_the_scale_name_the_joint() {
    // -1e95 × 1e10 is beyond kinetik-core's LENGTH_LIMIT (1e100): since issue 12 set_scale
    // refuses it (before, rig() did, and an OFFSET of -1e300 is now refused when read).
    let mut bvh = parse_str(&with_line(8, "    OFFSET 0 -1e95 0")).unwrap();
    let e = bvh.set_scale(1e10).unwrap_err();
    assert!(matches!(e, BvhError::OutOfRange { .. }), "{e:?}");
    assert!(e.to_string().contains("joint `Knee` × scale 1e10 (line 6)"), "{e}");
}

#[test]
fn invalid_options() {
    let mut bvh = parse_str(BASE).unwrap();
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = bvh.set_frame_time(bad).unwrap_err();
        assert!(matches!(e, BvhError::InvalidOption { name: "frame_time", .. }), "{e:?}");
    }
    let e = bvh.set_scale(-0.01).unwrap_err();
    assert!(matches!(e, BvhError::InvalidOption { name: "scale", .. }), "{e:?}");
    assert_eq!(bvh.scale(), 1.0);
}
