//! `kinetik retarget`: a leg clip written here, whose foot slides along the floor and then
//! lifts off, retargeted with and without `--lock-contacts`. The output is parsed with
//! kinetik-bvh and its FK computed here with `link_pose`, independently of the CLI.

mod common;

use std::path::Path;

use common::{kinetik, kinetik_ok};
use kinetik::kinematics::link_pose;
use kinetik::nalgebra::Vector3;

/// Frames with the foot on the floor (sliding forward 2 cm a frame), then in the air.
const ON_FLOOR: usize = 6;
const IN_AIR: usize = 3;

/// A hip–knee–ankle leg in centimetres: thigh and shin 40 cm, the foot's End Site 5 cm down and
/// 10 cm forward of the ankle. The knee is bent by 2α and hip and ankle by α the other way, with
/// cos α = 75/80, so the ankle is 75 cm straight below the hips, the foot's End Site 80 cm below
/// and 10 cm ahead. On the floor the hips are 80 cm up (the foot at height 0); in the air 100 cm.
fn leg_clip() -> (String, Vec<Vector3<f64>>) {
    leg_clip_in(1.0)
}

/// [`leg_clip`] with every length times `unit` (0.01: the same clip in metres).
fn leg_clip_in(unit: f64) -> (String, Vec<Vector3<f64>>) {
    let alpha = (75.0f64 / 80.0).acos().to_degrees();
    let (l, dy, dz) = (40.0 * unit, -5.0 * unit, 10.0 * unit);
    let mut text = format!(
        "HIERARCHY\nROOT Hips\n{{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n  \
         JOINT Knee\n  {{\n    OFFSET 0 -{l} 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    JOINT Ankle\n    {{\n      \
         OFFSET 0 -{l} 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n      End Site\n      {{\n        OFFSET 0 {dy} {dz}\n      \
         }}\n    }}\n  }}\n}}\n",
    );
    let frames = ON_FLOOR + IN_AIR;
    text += &format!("MOTION\nFrames: {frames}\nFrame Time: 0.0333333\n");
    let mut foot = Vec::new();
    for f in 0..frames {
        let z = 2.0 * f as f64;
        let y = if f < ON_FLOOR { 80.0 } else { 100.0 };
        let (yu, zu) = (y * unit, z * unit);
        text += &format!("0 {yu} {zu} 0 {alpha} 0 0 {} 0 0 {alpha} 0\n", -2.0 * alpha);
        // In metres (the tests run with --scale 0.01).
        foot.push(Vector3::new(0.0, (y - 80.0) * 0.01, (z + 10.0) * 0.01));
    }
    (text, foot)
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Foot and hips positions (metres) of every frame of a BVH file, by FK on its own rig.
fn positions(path: &Path) -> (kinetik_bvh::Bvh, Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    let mut bvh = kinetik_bvh::load_file(path).unwrap();
    bvh.set_scale(0.01).unwrap();
    let rig = bvh.rig().unwrap();
    let (foot, hips) = (rig.link_id("Ankle_end").unwrap(), rig.link_id("Hips").unwrap());
    let at = |l, q: &Vec<f64>| link_pose(&rig, l, q).unwrap().translation.vector;
    let frames = bvh.frames();
    let f = frames.iter().map(|q| at(foot, q)).collect();
    let h = frames.iter().map(|q| at(hips, q)).collect();
    (bvh, f, h)
}

fn retarget(input: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["retarget", "--bvh", p(input), "--pin", "Ankle_end", "--out", p(out), "--scale", "0.01"];
    args.extend_from_slice(extra);
    let stdout = kinetik_ok(&args);
    assert_eq!(stdout.trim_end().lines().count(), 1, "a one-line summary: {stdout}");
    for w in ["frames", "max pin error", "µs per frame"] {
        assert!(stdout.contains(w), "summary lacks `{w}`: {stdout}");
    }
    stdout
}

fn same_hierarchy(a: &kinetik_bvh::Bvh, b: &kinetik_bvh::Bvh) {
    assert_eq!(a.frame_count(), b.frame_count(), "frame count");
    assert_eq!(a.frame_time(), b.frame_time(), "frame time");
    assert_eq!(a.joints().len(), b.joints().len());
    for (x, y) in a.joints().iter().zip(b.joints()) {
        assert_eq!(
            (&x.name, x.parent, x.offset, &x.channels, &x.end_sites),
            (&y.name, y.parent, y.offset, &y.channels, &y.end_sites)
        );
    }
}

#[test]
fn lock_contacts_keeps_a_sliding_foot_in_place_then_lets_it_go() {
    let dir = tempfile::tempdir().unwrap();
    let (input, out) = (dir.path().join("in.bvh"), dir.path().join("out.bvh"));
    let (text, foot) = leg_clip();
    std::fs::write(&input, text).unwrap();
    let (clip, clip_foot, clip_hips) = positions(&input);
    // The clip as written: the analytic foot positions (an independent check of the test's FK).
    for (f, (a, b)) in clip_foot.iter().zip(&foot).enumerate() {
        assert!((a - b).norm() < 1e-9, "clip frame {f}: foot {a:?}, expected {b:?}");
    }
    let slide = (clip_foot[ON_FLOOR - 1] - clip_foot[0]).norm();
    assert!(slide > 0.09, "the clip's foot slides {slide} m");

    // 2 cm a frame at 30 frames/s is 0.6 m/s: a contact up to 1 m/s and 3 cm high.
    let summary = retarget(&input, &out, &["--lock-contacts", "--contact-height", "0.03", "--contact-speed", "1.0"]);
    assert!(summary.contains(&format!("{ON_FLOOR} pin-frames locked")), "{summary}");
    let (res, res_foot, res_hips) = positions(&out);
    same_hierarchy(&clip, &res);
    assert_eq!(res_foot.len(), ON_FLOOR + IN_AIR);
    for (f, (got, clip_at)) in res_foot.iter().zip(&clip_foot).enumerate() {
        if f < ON_FLOOR {
            let d = (got - clip_foot[0]).norm();
            assert!(d < 1e-3, "frame {f}: the locked foot is {d} m from where the contact began");
        } else {
            let d = (got - clip_at).norm();
            assert!(d < 1e-3, "frame {f}: in the air the foot follows the clip, but is {d} m off");
        }
    }
    // The root keeps the clip's path; the leg bends instead.
    for (f, (a, b)) in res_hips.iter().zip(&clip_hips).enumerate() {
        assert!((a - b).norm() < 1e-3, "frame {f}: hips moved from {b:?} to {a:?}");
    }
}

#[test]
fn without_lock_the_pins_follow_the_clip() {
    let dir = tempfile::tempdir().unwrap();
    let (input, out) = (dir.path().join("in.bvh"), dir.path().join("out.bvh"));
    std::fs::write(&input, leg_clip().0).unwrap();
    let summary = retarget(&input, &out, &[]);
    assert!(summary.contains(&format!("{} frames", ON_FLOOR + IN_AIR)), "{summary}");
    let (clip, clip_foot, _) = positions(&input);
    let (res, res_foot, _) = positions(&out);
    same_hierarchy(&clip, &res);
    for (f, (a, b)) in res_foot.iter().zip(&clip_foot).enumerate() {
        assert!((a - b).norm() < 1e-3, "frame {f}: foot at {a:?}, the clip puts it at {b:?}");
    }
    // The clip's own frames solve this exactly, so the motion comes back (degrees, file units).
    for f in 0..clip.frame_count() {
        for (x, y) in res.raw_frame(f).unwrap().iter().zip(clip.raw_frame(f).unwrap()) {
            assert!((x - y).abs() < 1e-2, "frame {f}: {x} vs the clip's {y}");
        }
    }
}

/// Regression (issue 14, the real 7184-frame clip): the pull on rotation channels was a fixed
/// cost per rad², so in centimetres it was 10⁴ times weaker against the pins than in metres,
/// and the result depended on the clip's length unit. The same locked-contact clip written in
/// centimetres and in metres, each retargeted in its own units (`--scale 1`), must give the same
/// angles and the same root path (in metres).
#[test]
fn the_result_does_not_depend_on_the_clips_length_unit() {
    let dir = tempfile::tempdir().unwrap();
    let run = |unit: f64, name: &str| {
        let (input, out) = (dir.path().join(format!("{name}.bvh")), dir.path().join(format!("{name}_out.bvh")));
        std::fs::write(&input, leg_clip_in(unit).0).unwrap();
        let (h, v) = ((3.0 * unit).to_string(), (100.0 * unit).to_string());
        let args = ["retarget", "--bvh", p(&input), "--pin", "Ankle_end", "--out", p(&out), "--lock-contacts"];
        kinetik_ok([&args[..], &["--contact-height", &h, "--contact-speed", &v]].concat());
        kinetik_bvh::load_file(&out).unwrap()
    };
    let (cm, m) = (run(1.0, "cm"), run(0.01, "m"));
    for f in 0..cm.frame_count() {
        let (a, b) = (cm.raw_frame(f).unwrap(), m.raw_frame(f).unwrap());
        for k in 0..3 {
            assert!((a[k] * 0.01 - b[k]).abs() < 1e-6, "frame {f}: root {k} at {} m against {} m", a[k] * 0.01, b[k]);
        }
        for k in 3..a.len() {
            assert!(
                (a[k] - b[k]).abs() < 1e-2,
                "frame {f}, channel {k}: {}° in centimetres, {}° in metres",
                a[k],
                b[k]
            );
        }
    }
}

#[test]
fn bad_input_exits_2_with_one_line_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let (input, broken, out) = (dir.path().join("in.bvh"), dir.path().join("broken.bvh"), dir.path().join("out.bvh"));
    std::fs::write(&input, leg_clip().0).unwrap();
    std::fs::write(&broken, "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 zero 0\n}\n").unwrap();
    let missing = dir.path().join("missing.bvh");
    for (bvh, extra, names) in [
        (&input, vec!["--pin", "Toe"], vec!["Toe".to_owned()]),
        (&input, vec!["--pin", "Ankle_end,Ankle_end"], vec!["Ankle_end".into()]),
        (&input, vec!["--pin", "Ankle_end", "--solver", "no-such"], vec!["no-such".into()]),
        (&input, vec!["--pin", "Ankle_end", "--scale", "0"], vec!["--scale".into()]),
        (&missing, vec!["--pin", "Ankle_end"], vec![p(&missing).to_owned()]),
        (&broken, vec!["--pin", "Ankle_end"], vec![p(&broken).to_owned(), "line 4".into(), "OFFSET".into()]),
    ] {
        std::fs::write(&out, "precious").unwrap();
        let mut args = vec!["retarget", "--bvh", p(bvh), "--out", p(&out)];
        args.extend(extra.iter().copied());
        let run = kinetik(&args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        for n in &names {
            assert!(stderr.contains(n.as_str()), "{args:?}: should name `{n}`: {stderr}");
        }
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious", "{args:?}: existing output untouched");
        assert_eq!(common::listing(dir.path()), ["broken.bvh", "in.bvh", "out.bvh"], "{args:?}: no temporary left");
    }
}
