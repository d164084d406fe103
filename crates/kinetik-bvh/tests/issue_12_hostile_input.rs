//! Issue 12, "hostile input": a BVH file could ask for gigabytes, hand kinetik-core lengths whose
//! kinematics overflow ("max pin error inf"), or be echoed whole in an error. Each test here
//! failed on the loader before the fix; each says where its expected value comes from.

mod common;

use std::fmt::Write as _;

use common::temp_file;
use kinetik_bvh::{BvhError, MAX_CHANNELS, MAX_DEPTH, MAX_JOINTS, load_file, parse_str};
use kinetik_core::nalgebra::{UnitQuaternion, Vector3};
use kinetik_core::{LENGTH_LIMIT, MAX_DOF, kinematics};

/// The same valid two-joint file as tests/errors.rs; line numbers in the comments below.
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

/// Loads `text` from a file, expecting an error that names the file and mentions `parts`.
fn fails(name: &str, text: &str, parts: &[&str]) -> BvhError {
    let path = temp_file(name, text);
    let e = load_file(&path).unwrap_err();
    let msg = e.to_string();
    for p in [path.display().to_string().as_str()].iter().chain(parts) {
        assert!(msg.contains(p), "message {msg:?} should mention {p:?}");
    }
    e
}

/// A chain j0 (ROOT, 6 channels) → j1 → … → j(n-1), each with `channels` (a CHANNELS line), one
/// End Site, no motion rows. Lines: 1 HIERARCHY, 2–5 the root's ROOT, {, OFFSET, CHANNELS; joint
/// ji (i ≥ 1) opens on line 6 + 4·(i − 1).
fn chain(n: usize, channels: &str) -> String {
    let mut s = String::from(
        "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
    );
    for i in 1..n {
        let _ = write!(s, "JOINT j{i}\n{{\nOFFSET 0 1 0\n{channels}\n");
    }
    s.push_str("End Site\n{\nOFFSET 0 1 0\n}\n");
    s.push_str(&"}\n".repeat(n));
    s.push_str("MOTION\nFrames: 0\nFrame Time: 0.1\n");
    s
}

/// A root with 6 channels and `n` child joints, one a line: joint ji (i ≥ 1) on line 5 + i.
fn flat(n: usize, channels: impl Fn(usize) -> &'static str) -> String {
    let mut s = String::from(
        "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
    );
    for i in 1..=n {
        let _ = writeln!(s, "JOINT j{i} {{ OFFSET 0 1 0 {} }}", channels(i));
    }
    s.push_str("}\nMOTION\nFrames: 0\nFrame Time: 0.1\n");
    s
}

// ---- item 8: hierarchy caps -----------------------------------------------------------------

#[test]
fn a_ten_thousand_deep_hierarchy_is_refused_at_the_depth_cap() {
    // 10 000 nested joints of 3 channels asked for 14 GB downstream (30 000 parameters). The
    // first joint too deep is j256 (depth 257), on line 6 + 4·255.
    let e = fails(
        "deep.bvh",
        &chain(10_000, "CHANNELS 3 Zrotation Xrotation Yrotation"),
        &["joint `j256`", &format!("line {}", 6 + 4 * 255), "MAX_DEPTH", "256"],
    );
    assert!(matches!(e, BvhError::TooLarge { max: MAX_DEPTH, .. }), "{e:?}");
    // Exactly MAX_DEPTH joints: loads, and its rig (6 + 255·3 = 771 parameters) builds.
    let bvh = parse_str(&chain(MAX_DEPTH, "CHANNELS 3 Zrotation Xrotation Yrotation")).unwrap();
    assert_eq!(bvh.rig().unwrap().dof(), 6 + 3 * (MAX_DEPTH - 1));
}

#[test]
fn more_channels_than_max_dof_are_refused_at_the_channels_line() {
    assert_eq!(MAX_CHANNELS, MAX_DOF);
    // 6 + 3·664 = 1998 channels; j665 with 3 more crosses 2000: refused on its line (670).
    let three = "CHANNELS 3 Zrotation Xrotation Yrotation";
    let e = fails("wide.bvh", &flat(700, |_| three), &["joint `j665`", "line 670", "MAX_CHANNELS", "2000"]);
    assert!(matches!(e, BvhError::TooLarge { max: MAX_CHANNELS, .. }), "{e:?}");
    // Exactly 2000: loads and builds a MAX_DOF rig.
    let bvh = parse_str(&flat(665, |i| if i == 665 { "CHANNELS 2 Xrotation Yrotation" } else { three })).unwrap();
    assert_eq!(bvh.channel_count(), MAX_DOF);
    assert_eq!(bvh.rig().unwrap().dof(), MAX_DOF);
}

#[test]
fn more_joints_and_end_sites_than_the_cap_are_refused() {
    // The root plus MAX_JOINTS children: the last child is one too many (line 5 + MAX_JOINTS).
    let e = fails(
        "many.bvh",
        &flat(MAX_JOINTS, |_| ""),
        &[&format!("joint `j{MAX_JOINTS}`"), &format!("line {}", 5 + MAX_JOINTS), "MAX_JOINTS"],
    );
    assert!(matches!(e, BvhError::TooLarge { max: MAX_JOINTS, .. }), "{e:?}");
    assert!(parse_str(&flat(MAX_JOINTS - 1, |_| "")).is_ok());
    // End Sites count too (each is a link): a root with MAX_JOINTS of them.
    let sites = "End Site { OFFSET 0 1 0 }\n".repeat(MAX_JOINTS);
    let text = format!("HIERARCHY\nROOT Hips\n{{\nOFFSET 0 0 0\n{sites}}}\nMOTION\nFrames: 0\nFrame Time: 0.1\n");
    let e = fails("sites.bvh", &text, &["End Site of `Hips`", &format!("line {}", 4 + MAX_JOINTS), "MAX_JOINTS"]);
    assert!(matches!(e, BvhError::TooLarge { .. }), "{e:?}");
}

// ---- item 9: lengths ------------------------------------------------------------------------

#[test]
fn offsets_beyond_the_length_limit_are_refused_with_joint_and_line() {
    // LENGTH_LIMIT is kinetik-core's (1e100); 1e308 offsets made FK inf.
    let e = fails("far.bvh", &with_line(8, "    OFFSET 0 -1e308 0"), &["OFFSET y of joint `Knee`", "line 8", "1e100"]);
    assert!(matches!(e, BvhError::OutOfRange { value: -1e308, limit: LENGTH_LIMIT, .. }), "{e:?}");
    let e = fails("far.bvh", &with_line(12, "      OFFSET 2e100 0 0"), &["OFFSET x of End Site of `Knee`", "line 12"]);
    assert!(matches!(e, BvhError::OutOfRange { .. }), "{e:?}");
    // At the limit: accepted, and FK of the End Site is finite.
    let bvh =
        parse_str(&with_line(8, "    OFFSET 1e100 -1e100 1e100").replace("OFFSET 0 -5 0", "OFFSET 1e100 1e100 -1e100"))
            .unwrap();
    let rig = bvh.rig().unwrap();
    let end = kinematics::link_pose(&rig, rig.link_id("Knee_end").unwrap(), &bvh.frame(1).unwrap()).unwrap();
    assert!(end.to_homogeneous().iter().all(|x| x.is_finite()), "{end}");
}

#[test]
fn position_values_beyond_the_length_limit_are_refused_rotations_are_not() {
    // Frame 1's Xposition at 1e308 reported "max pin error inf" downstream.
    let e = fails(
        "far.bvh",
        &with_line(20, "1e308 8 7 6 5 4 3 2 1"),
        &["frame 1, channel `Hips.Xposition`", "line 20", "1e308"],
    );
    assert!(matches!(e, BvhError::OutOfRange { value: 1e308, .. }), "{e:?}");
    // Rotations: any finite number of degrees. 1e308° is 1.745…e306 rad; sin and cos of it are
    // finite, so the rotation is a unit quaternion, the same as nalgebra's axis-angle of that
    // angle (the independent reference), and FK is finite.
    let bvh = parse_str(&with_line(20, "0 0 0 1e308 -1e308 1.7976931348623157e308 0 0 0")).unwrap();
    let rig = bvh.rig().unwrap();
    let theta = bvh.frame(1).unwrap();
    let hips = kinematics::link_pose(&rig, rig.link_id("Hips").unwrap(), &theta).unwrap();
    assert!((hips.rotation.into_inner().norm() - 1.0).abs() < 1e-15);
    let want = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1e308f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), (-1e308f64).to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), f64::MAX.to_radians());
    assert!(hips.rotation.angle_to(&want) < 1e-9, "{} vs {want}", hips.rotation);
    let end = kinematics::link_pose(&rig, rig.link_id("Knee_end").unwrap(), &theta).unwrap();
    assert!(end.to_homogeneous().iter().all(|x| x.is_finite()), "{end}");
}

#[test]
fn a_scale_that_takes_a_length_beyond_the_limit_is_refused() {
    // An OFFSET of 1e95 file units is fine; times 1e10 it is 1e105.
    let path = temp_file("scale.bvh", &with_line(8, "    OFFSET 0 -1e95 0"));
    let mut bvh = load_file(&path).unwrap();
    let e = bvh.set_scale(1e10).unwrap_err();
    assert!(matches!(e, BvhError::OutOfRange { .. }), "{e:?}");
    let msg = e.to_string();
    for p in ["OFFSET y of joint `Knee`", "scale 1e10", "line 6", &path.display().to_string(), "e105"] {
        assert!(msg.contains(p), "{msg:?} should mention {p:?}");
    }
    assert_eq!(bvh.scale(), 1.0, "a refused scale is not kept");
    bvh.set_scale(1e5).unwrap();
    // A position value: frame 1's Xposition 1e95 on line 20; scale 1e6 takes it to 1e101.
    let path = temp_file("scale.bvh", &with_line(20, "1e95 8 7 6 5 4 3 2 1"));
    let mut bvh = load_file(&path).unwrap();
    let e = bvh.set_scale(1e6).unwrap_err();
    assert!(matches!(e, BvhError::OutOfRange { .. }), "{e:?}");
    let msg = e.to_string();
    for p in ["frame 1, channel `Hips.Xposition`", "line 20", "e101"] {
        assert!(msg.contains(p), "{msg:?} should mention {p:?}");
    }
    // Frames given back through with_frames are held to the same range (in rig and file units),
    // so that what is written reads back.
    bvh.set_scale(1e-10).unwrap();
    let mut theta = bvh.frame(0).unwrap();
    theta[0] = 1e95; // 1e105 file units
    let e = bvh.with_frames(vec![theta]).unwrap_err();
    assert!(matches!(e, BvhError::InvalidFrame { frame: 0, .. }) && e.to_string().contains("Hips.Xposition"), "{e}");
}

// ---- items 10 and 11: sizes from the header, long tokens ------------------------------------

#[test]
fn long_tokens_are_cut_in_messages() {
    // A 10 MB invalid token is quoted as its first 40 characters and "… (10000000 bytes)".
    let big = "7x".repeat(5_000_000);
    for (text, part) in [
        (with_line(8, &format!("OFFSET 0 {big} 0")), "OFFSET y of joint `Knee`"),
        (with_line(20, &format!("9 8 7 {big} 5 4 3 2 1")), "frame 1"),
        (with_line(9, &format!("CHANNELS 1 {big}")), "not a channel name"),
        (with_line(3, &big), "unexpected"),
        (with_line(6, &format!("JOINT {big}")).replace("JOINT Knee", "").replace("  {\n    OFFSET 0 -10 0", "x"), ""),
        (with_line(19, &format!("{} 1", "0 ".repeat(5_000_000))), "one value too many"),
    ] {
        let e = parse_str(&text).unwrap_err();
        let msg = e.to_string();
        assert!(msg.len() < 400, "{} bytes: {}", msg.len(), &msg[..400]);
        assert!(msg.contains(part), "{msg}");
        if !part.starts_with("one value") {
            assert!(msg.contains(" bytes)"), "{msg}");
        }
    }
    // A long joint name, in a duplicate-name message.
    let name = "n".repeat(100);
    let e =
        parse_str(&with_line(2, &format!("ROOT {name}")).replace("JOINT Knee", &format!("JOINT {name}"))).unwrap_err();
    assert!(matches!(e, BvhError::DuplicateJoint { .. }), "{e:?}");
    assert!(e.to_string().contains(&format!("joint `{}… (100 bytes)`", "n".repeat(40))), "{e}");
}

/// Found by the libFuzzer BVH target in CI (2026-12-17): a joint whose name ran over a whole
/// mangled line, closed without an OFFSET, was quoted whole by `MissingOffset` (a 1093-byte
/// message). Every quoted name is now cut, core errors' messages too.
#[test]
fn a_long_joint_name_without_offset_is_cut_in_the_message() {
    let name = format!("J{}", " 12.345678".repeat(200));
    let text = format!(
        "HIERARCHY\nROOT Hips\n{{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\nJOINT {name}\n{{\n}}\n}}\nMOTION\nFrames: 0\nFrame Time: 0.1\n"
    );
    let e = kinetik_bvh::parse_str(&text).unwrap_err().to_string();
    assert!(e.contains("no OFFSET"), "{e}");
    assert!(e.len() < 300, "a {}-byte message: {e}", e.len());
}
