//! Parse → write → parse reproduces hierarchy and motion; θ → `with_frames` → write → parse
//! reproduces θ; the layouts real exporters produce all parse to the same thing.

mod common;

use common::{bvh_text, channel_count, data, random_frames, skeleton, temp_file};
use kinetik_bvh::{Bvh, BvhError, Channel, load_file, parse_str, write, write_file};

/// Asserts two files describe the same hierarchy (names, parents, offsets, channel orders,
/// End Sites, columns) and motion (to 1e-9).
fn assert_same(a: &Bvh, b: &Bvh) {
    assert_eq!(a.joints().len(), b.joints().len());
    for (x, y) in a.joints().iter().zip(b.joints()) {
        assert_eq!(x.name, y.name);
        assert_eq!(x.parent, y.parent, "{}", x.name);
        assert_eq!(x.offset, y.offset, "{}", x.name);
        assert_eq!(x.channels, y.channels, "{}", x.name);
        assert_eq!(x.end_sites, y.end_sites, "{}", x.name);
        assert_eq!(x.column, y.column, "{}", x.name);
    }
    assert_eq!(a.channel_count(), b.channel_count());
    assert_eq!(a.frame_count(), b.frame_count());
    assert!((a.frame_time() - b.frame_time()).abs() <= 1e-12);
    for i in 0..a.frame_count() {
        let (r, s) = (a.raw_frame(i).unwrap(), b.raw_frame(i).unwrap());
        for (k, (u, v)) in r.iter().zip(s).enumerate() {
            assert!((u - v).abs() <= 1e-9, "frame {i} column {k}: {u} vs {v}");
        }
    }
}

#[test]
fn the_committed_file_reads_as_written() {
    let bvh = load_file(data("walk.bvh")).unwrap();
    assert_eq!(bvh.file(), Some(data("walk.bvh").as_path()));
    assert_eq!(bvh.joints().len(), 11);
    assert_eq!(bvh.channel_count(), 6 + 10 * 3);
    assert_eq!(bvh.frame_count(), 4);
    assert_eq!(bvh.frame_time(), 0.033333);
    let hips = bvh.joint("Hips").unwrap();
    assert_eq!(hips.parent, None);
    use Channel::*;
    assert_eq!(hips.channels, [Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation]);
    let foot = bvh.joint("LeftFoot").unwrap();
    assert_eq!(foot.offset, [0.0, -17.37, 0.0]);
    assert_eq!(foot.end_sites, [[0.0, -3.5, 5.0]]);
    assert_eq!(bvh.joints()[foot.parent.unwrap()].name, "LeftLeg");
    assert_eq!(&bvh.raw_frame(1).unwrap()[..4], &[1.5, 35.452441, 2.1, 38.861078]);
    // θ: positions as written, rotations in radians.
    let theta = bvh.frame(1).unwrap();
    assert_eq!(theta[0], 1.5);
    assert!((theta[3] - 38.861078f64.to_radians()).abs() < 1e-15);
    let rig = bvh.rig().unwrap();
    assert_eq!(rig.dof(), 36);
    assert_eq!(
        rig.dof_names().take(4).collect::<Vec<_>>(),
        ["Hips.Xposition", "Hips.Yposition", "Hips.Zposition", "Hips.Zrotation"]
    );
}

#[test]
fn parse_write_parse_reproduces_the_committed_file() {
    let a = load_file(data("walk.bvh")).unwrap();
    let text = write(&a);
    let b = parse_str(&text).unwrap();
    assert_same(&a, &b);
    // Exact, in fact, and the writer is a fixed point.
    assert_eq!(a.raw_frame(3), b.raw_frame(3));
    assert_eq!(write(&b), text);
    // Through a file too.
    let path = temp_file("written.bvh", "");
    write_file(&a, &path).unwrap();
    assert_same(&a, &load_file(&path).unwrap());
}

#[test]
fn parse_write_parse_reproduces_unusual_channel_orders_and_zero_length_bones() {
    let skel = skeleton();
    let frames = random_frames(&skel, 12, 5);
    let a = parse_str(&bvh_text(&skel, &frames, 1.0 / 120.0)).unwrap();
    // The parse is what the test wrote...
    for (j, s) in a.joints().iter().zip(&skel) {
        assert_eq!(j.name, s.name);
        assert_eq!(j.offset, s.offset);
        let names: Vec<&str> = j.channels.iter().map(|c| c.name()).collect();
        assert_eq!(names, s.channels);
        assert_eq!(j.end_sites, s.end_site.into_iter().collect::<Vec<_>>());
        assert_eq!(j.parent, s.parent);
    }
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(a.raw_frame(i).unwrap(), &f[..]);
    }
    // ...and so is the parse of what the crate writes.
    let b = parse_str(&write(&a)).unwrap();
    assert_same(&a, &b);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(b.raw_frame(i).unwrap(), &f[..]);
    }
}

#[test]
fn joint_values_round_trip_through_with_frames() {
    let skel = skeleton();
    let frames = random_frames(&skel, 6, 9);
    let mut a = parse_str(&bvh_text(&skel, &frames, 0.01)).unwrap();
    a.set_scale(0.01).unwrap();
    let theta = a.frames();
    assert_eq!(theta.len(), 6);
    // Change θ (as a solver would), write, read back.
    let moved: Vec<Vec<f64>> = theta.iter().map(|t| t.iter().map(|x| x * 0.5 + 0.1).collect()).collect();
    let b = a.with_frames(moved.clone()).unwrap();
    let mut c = parse_str(&write(&b)).unwrap();
    c.set_scale(0.01).unwrap();
    assert_eq!(c.frame_count(), 6);
    for (i, want) in moved.iter().enumerate() {
        let got = c.frame(i).unwrap();
        for (d, (g, w)) in got.iter().zip(want).enumerate() {
            assert!((g - w).abs() <= 1e-12, "frame {i} θ[{d}]: {g} vs {w}");
        }
    }
    // Degrees out: the file holds the rotations of θ in degrees, positions in file units.
    for (d, &m) in moved[0].iter().enumerate() {
        let (joint, ch) = a.theta_channel(d).unwrap();
        let col = a.theta_columns()[d];
        let want = if ch.is_rotation() { m.to_degrees() } else { m / 0.01 };
        assert!((c.raw_frame(0).unwrap()[col] - want).abs() <= 1e-9, "{}.{ch}", joint.name);
    }
    // The unchanged θ gives back the original file values.
    let same = a.with_frames(theta).unwrap();
    assert_same(&a, &same);
    // Wrong length and non-finite values are errors.
    let e = a.with_frames(vec![vec![0.0; channel_count(&skel) - 1]]).unwrap_err();
    assert!(matches!(e, BvhError::InvalidFrame { frame: 0, .. }), "{e}");
    let mut bad = vec![vec![0.0; channel_count(&skel)]; 3];
    bad[2][4] = f64::NAN;
    let e = a.with_frames(bad).unwrap_err();
    assert!(matches!(e, BvhError::InvalidFrame { frame: 2, .. }), "{e}");
    assert!(e.to_string().contains("Hips.Xrotation"), "{e}");
}

/// `walk.bvh` with its hierarchy and its motion, split at `MOTION`.
fn walk() -> (String, String) {
    let text = std::fs::read_to_string(data("walk.bvh")).unwrap();
    let at = text.find("MOTION").unwrap();
    (text[..at].to_owned(), text[at..].to_owned())
}

#[test]
fn layouts_real_exporters_produce_all_parse_the_same() {
    let reference = load_file(data("walk.bvh")).unwrap();
    let (h, m) = walk();
    let lower_keywords = |s: &str| {
        let mut s = s.to_owned();
        for (a, b) in [
            ("HIERARCHY", "hierarchy"),
            ("ROOT", "Root"),
            ("JOINT", "joint"),
            ("OFFSET", "offset"),
            ("CHANNELS", "Channels"),
            ("End Site", "END SITE"),
            ("position", "POSITION"),
            ("rotation", "rotation"),
            ("Xrot", "xrot"),
            ("MOTION", "motion"),
            ("Frames:", "FRAMES:"),
            ("Frame Time:", "frame time:"),
        ] {
            s = s.replace(a, b);
        }
        s
    };
    let squeezed: String = h.lines().map(str::trim).collect::<Vec<_>>().join("\n");
    let variants: Vec<(&str, String)> = vec![
        ("crlf", format!("{h}{m}").replace('\n', "\r\n")),
        ("cr only", format!("{h}{m}").replace('\n', "\r")),
        ("spaces not tabs", format!("{h}{m}").replace('\t', "    ")),
        ("keywords in other cases", lower_keywords(&format!("{h}{m}"))),
        ("hierarchy on one line", format!("{}\n{m}", h.replace(['\n', '\t'], " "))),
        ("glued braces", format!("{}\n{m}", squeezed.replace("\n{", "{").replace("\n}", "}"))),
        ("byte-order mark", format!("\u{feff}{h}{m}")),
        ("no HIERARCHY keyword", format!("{}{m}", h.trim_start_matches("HIERARCHY\n"))),
        ("glued frame count", format!("{h}{}", m.replace("Frames: 4", "Frames:4"))),
        ("spaced label", format!("{h}{}", m.replace("Frame Time:", "Frame   Time :"))),
        ("glued frame time", format!("{h}{}", m.replace("Frame Time: ", "Frame Time:"))),
        ("blank lines and trailing whitespace", format!("{h}\n\n{}\n\n  \t\n", m.replace('\n', " \t\n\n"))),
        ("no final newline", format!("{h}{}", m.trim_end())),
    ];
    for (what, text) in variants {
        let bvh = parse_str(&text).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_same(&reference, &bvh);
        // And from a file with that layout, too.
        let path = temp_file(&format!("layout-{}.bvh", what.replace(' ', "-")), &text);
        assert_same(&reference, &load_file(&path).unwrap());
    }
}

#[test]
fn several_roots_names_with_colons_and_spaces_and_empty_motion_round_trip() {
    let text = "HIERARCHY\nROOT mixamorig:Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n \
                JOINT Left Up Leg {\n  OFFSET 1 0 0\n  CHANNELS 0\n  End Site { OFFSET 0 -1 0 }\n  End Site { OFFSET 0 0 1 }\n }\n}\n\
                ROOT Prop\n{\n OFFSET 5 5 5\n CHANNELS 1 Yrotation\n}\nMOTION\nFrames: 0\nFrame Time: 0\n";
    let a = parse_str(text).unwrap();
    let names: Vec<&str> = a.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["mixamorig:Hips", "Left Up Leg", "Prop"]);
    assert_eq!(a.joints()[2].parent, None);
    assert_eq!(a.joints()[1].end_sites.len(), 2);
    assert_eq!(a.frame_count(), 0);
    let b = parse_str(&write(&a)).unwrap();
    assert_same(&a, &b);
    let rig = a.rig().unwrap();
    for l in ["world", "mixamorig:Hips", "Left Up Leg", "Left Up Leg_end", "Left Up Leg_end2", "Prop"] {
        assert!(rig.link_id(l).is_ok(), "{l}");
    }
    assert_eq!(rig.dof(), 4);

    // A hierarchy without channels: frames are empty rows.
    let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 3\nFrame Time: 0.5\n\n\n\n";
    let a = parse_str(text).unwrap();
    assert_eq!((a.channel_count(), a.frame_count()), (0, 3));
    assert_eq!(a.frame(2), Some(vec![]));
    let b = parse_str(&write(&a)).unwrap();
    assert_same(&a, &b);
}

#[test]
fn channels_listed_after_a_child_joint_keep_their_values() {
    // The root's CHANNELS come after its child's block, so the child's value is first in a row.
    let text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nJOINT B\n{\nOFFSET 1 0 0\nCHANNELS 1 Zrotation\n\
                End Site\n{\nOFFSET 1 0 0\n}\n}\nCHANNELS 2 Xposition Yrotation\n}\nMOTION\nFrames: 1\n\
                Frame Time: 1\n30 7 90\n";
    let a = parse_str(text).unwrap();
    assert_eq!((a.joint("A").unwrap().column, a.joint("B").unwrap().column), (0, 2));
    assert_eq!(a.raw_frame(0).unwrap(), &[7.0, 90.0, 30.0]);
    let rig = a.rig().unwrap();
    assert_eq!(rig.dof_names().collect::<Vec<_>>(), ["A.Xposition", "A.Yrotation", "B.Zrotation"]);
    // A at x = 7, turned 90° about y (x → −z); B at A + (0, 0, −1); B turned 30° about its z.
    let theta = a.frame(0).unwrap();
    let p = |l: &str| {
        kinetik_core::kinematics::link_pose(&rig, rig.link_id(l).unwrap(), &theta).unwrap().translation.vector
    };
    assert!((p("B") - kinetik_core::nalgebra::Vector3::new(7.0, 0.0, -1.0)).norm() < 1e-12, "{}", p("B"));
    let (s, c) = 30f64.to_radians().sin_cos();
    assert!((p("B_end") - kinetik_core::nalgebra::Vector3::new(7.0, s, -1.0 - c)).norm() < 1e-12, "{}", p("B_end"));
    assert_same(&a, &parse_str(&write(&a)).unwrap());
}

#[test]
fn extreme_numbers_are_written_exactly() {
    let text = "HIERARCHY\nROOT A\n{\nOFFSET 1e-300 -2.5e17 0.1\nCHANNELS 2 Xposition Zrotation\n}\nMOTION\n\
                Frames: 2\nFrame Time: 0.0083333333333333332\n1e-7 -0\n123456789.123456789 359.99999999999994\n";
    let a = parse_str(text).unwrap();
    let out = write(&a);
    let b = parse_str(&out).unwrap();
    assert_eq!(a.joints()[0].offset, b.joints()[0].offset);
    assert_eq!(a.raw_frame(0), b.raw_frame(0));
    assert_eq!(a.raw_frame(1), b.raw_frame(1));
    assert_eq!(a.frame_time(), b.frame_time());
    assert!(out.len() < 400, "no 300-digit decimals: {out}");
}

#[test]
fn a_deep_chain_parses_and_writes_without_recursion() {
    // As deep as a file may be (issue 12: 20 000 used to be read, and its 20 000-parameter rig
    // built; now deeper files are refused, see issue_12_hostile_input.rs).
    let n = kinetik_bvh::MAX_DEPTH;
    let mut text = String::from("HIERARCHY\n");
    for i in 0..n {
        text += &format!("{} J{i}\n{{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n", if i == 0 { "ROOT" } else { "JOINT" });
    }
    text += &"}\n".repeat(n);
    text += "MOTION\nFrames: 1\nFrame Time: 1\n";
    text += &vec!["1"; n].join(" ");
    let a = parse_str(&text).unwrap();
    assert_eq!(a.joints().len(), n);
    let b = parse_str(&write(&a)).unwrap();
    assert_eq!(b.joints()[n - 1].parent, Some(n - 2));
    assert_eq!(a.rig().unwrap().dof(), n);
}
