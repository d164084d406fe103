//! Several `--tip`s: prefixed target and pose columns, per-goal errors, the union of URDF
//! chains, goal weights, and pose priors read from a file. Every check compares the CLI with an
//! independent reference: FK through the library (`link_pose`), the URDF text read here, or the
//! single-tip chain.

mod common;

use std::path::Path;

use common::{Csv, kinetik, kinetik_ok, random_configs, urdf_data, write_configs, write_csv};
use kinetik::kinematics::link_pose;

const POS_TOL: f64 = 1e-4;
const ROT_TOL: f64 = 1e-3;
const FEET_AND_HANDS: [&str; 4] = ["left_hand", "right_hand", "left_toe", "right_toe"];

fn p(path: &Path) -> &str {
    path.to_str().expect("UTF-8 temp path")
}

fn tip_args<'a>(tips: &[&'a str]) -> Vec<&'a str> {
    tips.iter().flat_map(|t| ["--tip", *t]).collect()
}

/// The solve header for `tips` (several) and `n` joints.
fn multi_header(tips: &[&str], n: usize) -> Vec<String> {
    let mut h: Vec<String> =
        ["row", "success", "pos_err", "rot_err", "iterations", "solve_ns"].map(String::from).to_vec();
    for t in tips {
        h.push(format!("{t}.pos_err"));
        h.push(format!("{t}.rot_err"));
    }
    h.extend(common::q_header(n));
    h
}

fn fk_multi(rig: &[&str], tips: &[&str], configs: &Path, out: &Path) -> Csv {
    let mut args = vec!["fk"];
    args.extend_from_slice(rig);
    args.extend(tip_args(tips));
    args.extend(["--configs", p(configs), "--out", p(out)]);
    kinetik_ok(&args);
    let t = Csv::read(out);
    let want: Vec<String> =
        tips.iter().flat_map(|t| ["x", "y", "z", "qw", "qx", "qy", "qz"].map(|c| format!("{t}.{c}"))).collect();
    assert_eq!(t.header, want, "fk with several --tip: prefixed columns in --tip order");
    t
}

fn solve_multi(rig: &[&str], tips: &[&str], n: usize, targets: &Path, out: &Path, extra: &[&str]) -> Csv {
    let mut args = vec!["solve"];
    args.extend_from_slice(rig);
    args.extend(tip_args(tips));
    args.extend(["--targets", p(targets), "--out", p(out)]);
    args.extend_from_slice(extra);
    kinetik_ok(&args);
    let t = Csv::read(out);
    assert_eq!(t.header, multi_header(tips, n));
    t
}

/// Position and unit quaternion (w, x, y, z) of one tip in an fk row.
fn pose_of(t: &Csv, row: usize, tip: &str) -> ([f64; 3], [f64; 4]) {
    let cols: Vec<String> = ["x", "y", "z", "qw", "qx", "qy", "qz"].iter().map(|c| format!("{tip}.{c}")).collect();
    let v = &t.numbers(&cols.iter().map(String::as_str).collect::<Vec<_>>())[row];
    ([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]])
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

fn angle(a: [f64; 4], b: [f64; 4]) -> f64 {
    let dot: f64 = (0..4).map(|i| a[i] * b[i]).sum::<f64>().abs();
    2.0 * dot.min(1.0).acos()
}

#[test]
fn humanoid_four_tips_round_trip_with_per_goal_errors() {
    let rig = kinetik::rigs::humanoid();
    let n = rig.dof();
    let dir = tempfile::tempdir().unwrap();
    let (configs, poses, solved, check) =
        (dir.path().join("q.csv"), dir.path().join("p.csv"), dir.path().join("s.csv"), dir.path().join("c.csv"));
    let qs = random_configs(&rig, 6, 41, 0.05);
    write_configs(&configs, &qs);
    let want = fk_multi(&["--rig", "humanoid"], &FEET_AND_HANDS, &configs, &poses);
    // The fk columns agree with the library's FK of the same configurations.
    for (i, q) in qs.iter().enumerate() {
        for tip in FEET_AND_HANDS {
            let x = link_pose(&rig, rig.link_id(tip).unwrap(), q).unwrap();
            let (pos, _) = pose_of(&want, i, tip);
            let v = x.translation.vector;
            assert!(dist(pos, [v.x, v.y, v.z]) < 1e-12, "row {i} {tip}");
        }
    }
    let sol = solve_multi(
        &["--rig", "humanoid"],
        &FEET_AND_HANDS,
        n,
        &poses,
        &solved,
        &["--goal", "position", "--restarts", "20"],
    );
    assert_eq!(sol.rows.len(), qs.len());
    let got = fk_multi(&["--rig", "humanoid"], &FEET_AND_HANDS, &solved, &check);
    let (success, pos_err, rot_err) = (sol.column("success"), sol.column("pos_err"), sol.column("rot_err"));
    for (i, q) in sol.qs(n).iter().enumerate() {
        assert_eq!(success[i], 1.0, "row {i}: not solved (pos_err {})", pos_err[i]);
        let mut worst: f64 = 0.0;
        for tip in FEET_AND_HANDS {
            let (target, _) = pose_of(&want, i, tip);
            // Independent FK of the solved q through the library.
            let x = link_pose(&rig, rig.link_id(tip).unwrap(), q).unwrap().translation.vector;
            let d = dist([x.x, x.y, x.z], target);
            let reported = sol.column(&format!("{tip}.pos_err"))[i];
            assert!((d - reported).abs() < 1e-9, "row {i} {tip}: pos_err {reported}, FK gives {d}");
            assert!(d < POS_TOL, "row {i} {tip}: {d} m off");
            assert_eq!(sol.column(&format!("{tip}.rot_err"))[i], 0.0, "position goals have no rotation error");
            // And the CLI's own fk on the output agrees.
            assert!(dist(pose_of(&got, i, tip).0, target) < POS_TOL);
            worst = worst.max(d);
        }
        assert!((pos_err[i] - worst).abs() < 1e-9, "row {i}: pos_err is the largest goal error");
        assert_eq!(rot_err[i], 0.0);
    }
}

/// `<joint name type>` with parent and child links, and whether it mimics, read from the URDF
/// text with plain string search (no URDF parser).
struct UrdfJoint {
    name: String,
    kind: String,
    parent: String,
    child: String,
    mimic: bool,
}

fn attr(tag: &str, key: &str) -> String {
    let k = format!("{key}=\"");
    let s = &tag[tag.find(&k).unwrap_or_else(|| panic!("{key} in {tag}")) + k.len()..];
    s[..s.find('"').unwrap()].to_owned()
}

fn urdf_joints(text: &str) -> Vec<UrdfJoint> {
    let mut out = Vec::new();
    let mut rest = text;
    // Only top-level <joint ...type=...> elements (ros2_control's <joint name> have no type).
    while let Some(i) = rest.find("<joint ") {
        rest = &rest[i..];
        let head_end = rest.find('>').unwrap();
        let head = &rest[..head_end];
        if !head.contains("type=") {
            rest = &rest[head_end..];
            continue;
        }
        let end = rest.find("</joint>").unwrap();
        let body = &rest[..end];
        let tag = |t: &str| {
            let s = &body[body.find(&format!("<{t} ")).unwrap()..];
            s[..s.find('>').unwrap()].to_owned()
        };
        out.push(UrdfJoint {
            name: attr(head, "name"),
            kind: attr(head, "type"),
            parent: attr(&tag("parent"), "link"),
            child: attr(&tag("child"), "link"),
            mimic: body.contains("<mimic"),
        });
        rest = &rest[end..];
    }
    out
}

#[test]
fn urdf_several_tips_union_of_chains_in_file_order_round_trip() {
    let urdf = urdf_data("panda.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    let joints = urdf_joints(&text);
    // Tips given out of file order: the joints still come in the file's order.
    let tips = ["panda_leftfinger", "panda_link8"];
    let mut on_path = vec![false; joints.len()];
    for tip in tips {
        let mut link = tip.to_owned();
        while let Some(j) = joints.iter().position(|j| j.child == link) {
            on_path[j] = true;
            link = joints[j].parent.clone();
        }
    }
    let expected: Vec<&str> = joints
        .iter()
        .zip(&on_path)
        .filter(|(j, on)| **on && j.kind != "fixed" && !j.mimic)
        .map(|(j, _)| j.name.as_str())
        .collect();
    assert_eq!(expected.len(), 8, "seven arm joints and a finger: {expected:?}");
    assert!(!expected.contains(&"panda_lidar_spin_joint"), "a joint off the chains is not included");
    let u = urdf.to_str().unwrap();
    let mut args = vec!["joints", "--format", "csv", "--urdf", u];
    args.extend(tip_args(&tips));
    let printed = common::joint_names(&kinetik_ok(&args));
    assert_eq!(printed, expected, "kinetik joints with several --tip");

    // Round trip with pose goals on both tips.
    let rig = kinetik::urdf::load_file(&urdf, &Default::default()).unwrap().whole_tree().unwrap();
    let limits: Vec<_> =
        expected.iter().map(|n| rig.limits()[rig.dof_names().position(|d| d == *n).unwrap()]).collect();
    let mut rng = common::Rng::new(43);
    let qs: Vec<Vec<f64>> = (0..4)
        .map(|_| {
            limits
                .iter()
                .map(|l| {
                    let m = 0.05f64.min(0.25 * (l.upper - l.lower));
                    rng.uniform(l.lower + m, l.upper - m)
                })
                .collect()
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (configs, poses, solved, check, arm, single) =
        (d.join("q.csv"), d.join("p.csv"), d.join("s.csv"), d.join("c.csv"), d.join("arm.csv"), d.join("one.csv"));
    write_configs(&configs, &qs);
    let rig_args = ["--urdf", u];
    let want = fk_multi(&rig_args, &tips, &configs, &poses);
    // The link8 columns equal the single-tip chain's FK of the first seven joints.
    write_configs(&arm, &qs.iter().map(|q| q[..7].to_vec()).collect::<Vec<_>>());
    kinetik_ok(["fk", "--urdf", u, "--tip", "panda_link8", "--configs", p(&arm), "--out", p(&single)]);
    let one = Csv::read(&single).poses();
    for (i, o) in one.iter().enumerate() {
        let (pos, q) = pose_of(&want, i, "panda_link8");
        assert!(dist(pos, o.p) < 1e-12 && angle(q, o.q) < 1e-6, "row {i}: chains vs chain FK");
    }
    let sol = solve_multi(&rig_args, &tips, 8, &poses, &solved, &["--restarts", "20"]);
    let got = fk_multi(&rig_args, &tips, &solved, &check);
    let (success, pos_err, rot_err) = (sol.column("success"), sol.column("pos_err"), sol.column("rot_err"));
    for i in 0..qs.len() {
        assert_eq!(success[i], 1.0, "row {i} not solved: {} {}", pos_err[i], rot_err[i]);
        let (mut wp, mut wr) = (0.0f64, 0.0f64);
        for tip in tips {
            let (tp, tq) = pose_of(&want, i, tip);
            let (gp, gq) = pose_of(&got, i, tip);
            let (dp, dr) = (dist(gp, tp), angle(gq, tq));
            assert!(dp < POS_TOL && dr < ROT_TOL, "row {i} {tip}: {dp} m, {dr} rad");
            let (rp, rr) = (sol.column(&format!("{tip}.pos_err"))[i], sol.column(&format!("{tip}.rot_err"))[i]);
            assert!(
                (rp - dp).abs() < 1e-9 && (rr - dr).abs() < 1e-6,
                "row {i} {tip}: reported {rp} {rr}, fk {dp} {dr}"
            );
            wp = wp.max(dp);
            wr = wr.max(dr);
        }
        assert!((pos_err[i] - wp).abs() < 1e-9 && (rot_err[i] - wr).abs() < 1e-6, "row {i}: maxima");
    }
}

/// Both hands pulled 3 m out to opposite sides: they cannot both get close, and the lumbar
/// joint leans towards the heavier goal.
#[test]
fn weights_decide_which_conflicting_goal_wins() {
    let dir = tempfile::tempdir().unwrap();
    let (targets, out) = (dir.path().join("t.csv"), dir.path().join("s.csv"));
    write_csv(
        &targets,
        &["left_hand.x", "left_hand.y", "left_hand.z", "right_hand.x", "right_hand.y", "right_hand.z"],
        &[vec![0.0, 3.0, 1.3, 0.0, -3.0, 1.3]],
    );
    let tips = ["left_hand", "right_hand"];
    let run = |extra: &[&str]| {
        let mut e = vec!["--goal", "position", "--restarts", "5"];
        e.extend_from_slice(extra);
        let s = solve_multi(&["--rig", "humanoid"], &tips, 29, &targets, &out, &e);
        assert_eq!(s.column("success"), [0.0], "unreachable");
        (s.column("left_hand.pos_err")[0], s.column("right_hand.pos_err")[0])
    };
    let (l_heavy_l, l_heavy_r) = run(&["--weight", "left_hand=100"]);
    let (r_heavy_l, r_heavy_r) = run(&["--weight", "right_hand=100", "--weight", "left_hand=1"]);
    assert!(l_heavy_l + 0.05 < l_heavy_r, "left weighted: left {l_heavy_l} should beat right {l_heavy_r}");
    assert!(r_heavy_r + 0.05 < r_heavy_l, "right weighted: right {r_heavy_r} should beat left {r_heavy_l}");
    assert!(l_heavy_l + 0.05 < r_heavy_l, "the left hand ends closer when it is the heavy one");
}

fn norm_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// A position goal on the Panda (7 joints, 3 constraints) has a 4-D family of solutions; a
/// prior made of a pose that reaches the target picks it out.
#[test]
fn priors_pull_a_redundant_solution_towards_the_reference_poses() {
    let rig = kinetik::rigs::panda();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (targets, out, nearest, gauss) = (d.join("t.csv"), d.join("s.csv"), d.join("n.csv"), d.join("g.csv"));
    let reference = random_configs(&rig, 1, 47, 0.3).remove(0);
    let x = link_pose(&rig, rig.link_id("tip").unwrap(), &reference).unwrap().translation.vector;
    write_csv(&targets, &["x", "y", "z"], &[vec![x.x, x.y, x.z]]);
    let solve = |extra: &[&str]| {
        let mut args =
            vec!["solve", "--rig", "panda", "--goal", "position", "--targets", p(&targets), "--out", p(&out)];
        args.extend_from_slice(extra);
        kinetik_ok(&args);
        let s = Csv::read(&out);
        assert_eq!(s.column("success"), [1.0], "{extra:?}");
        s.qs(7).remove(0)
    };
    let free = norm_diff(&solve(&[]), &reference);
    assert!(free > 0.3, "without a prior the solver ends elsewhere ({free} rad away); pick another seed");
    // Nearest: the reference and a far pose; the nearest one wins.
    let far: Vec<f64> = rig.limits().iter().map(|l| l.lower + 0.1).collect();
    write_configs(&nearest, &[far, reference.clone()]);
    let with_nearest = norm_diff(&solve(&["--prior", p(&nearest), "--prior-weight", "1e-2"]), &reference);
    assert!(with_nearest < 0.5 * free, "nearest prior: {with_nearest} rad from the reference, {free} without");
    // Gaussian: poses scattered around the reference.
    let mut rng = common::Rng::new(5);
    let samples: Vec<Vec<f64>> =
        (0..12).map(|_| reference.iter().map(|v| v + rng.uniform(-0.05, 0.05)).collect()).collect();
    write_configs(&gauss, &samples);
    let g = ["--prior", p(&gauss), "--prior-kind", "gaussian", "--prior-weight", "1e-6"];
    let with_gauss = norm_diff(&solve(&g), &reference);
    assert!(with_gauss < 0.5 * free, "gaussian prior: {with_gauss} rad from the reference, {free} without");
}

/// Exit 2, one line on stderr naming every `names`, nothing on stdout, no output file.
fn fails(args: &[String], out: &Path, names: &[&str]) {
    let _ = std::fs::remove_file(out);
    let run = kinetik(args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    let ctx = format!("kinetik {}", args.join(" "));
    assert_eq!(run.status.code(), Some(2), "{ctx}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{ctx}: one line: {stderr}");
    assert!(run.stdout.is_empty(), "{ctx}: nothing on stdout");
    for n in names {
        assert!(stderr.contains(n), "{ctx}: should name `{n}`: {stderr}");
    }
    assert!(!out.exists(), "{ctx}: no output file");
}

#[test]
fn bad_weights_priors_and_prefixed_columns() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (targets, out) = (d.join("t.csv"), d.join("s.csv"));
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    write_csv(&targets, &["x", "y", "z"], &[vec![0.3, 0.0, 0.5]]);
    let solve = |extra: &[&str]| {
        let mut a: Vec<String> =
            ["solve", "--rig", "panda", "--goal", "position", "--targets"].map(String::from).to_vec();
        a.extend([s(&targets), "--out".into(), s(&out)]);
        a.extend(extra.iter().map(|x| (*x).to_owned()));
        a
    };
    fails(&solve(&["--weight", "no_link=2"]), &out, &["no_link", "--weight"]);
    fails(&solve(&["--weight", "tip=-1"]), &out, &["tip=-1"]);
    fails(&solve(&["--weight", "tip=abc"]), &out, &["abc"]);
    fails(&solve(&["--weight", "tip=inf"]), &out, &["inf"]);
    fails(&solve(&["--weight", "tip"]), &out, &["LINK=W"]);
    fails(&solve(&["--tip", "tip", "--tip", "tip"]), &out, &["tip"]);

    let (six, nan, one, eight) = (d.join("six.csv"), d.join("nan.csv"), d.join("one.csv"), d.join("eight.csv"));
    std::fs::write(&six, "q0,q1,q2,q3,q4,q5\n0,0,0,-1,0,1\n").unwrap();
    std::fs::write(&eight, "q0,q1,q2,q3,q4,q5,q6,q7\n0,0,0,-1,0,1,0,0\n").unwrap();
    std::fs::write(&nan, "q0,q1,q2,q3,q4,q5,q6\n0,0,0,-1,0,1,0\n0,0,0,-1,NaN,1,0\n").unwrap();
    std::fs::write(&one, "q0,q1,q2,q3,q4,q5,q6\n0,0,0,-1,0,1,0\n").unwrap();
    fails(&solve(&["--prior", &s(&six)]), &out, &[&s(&six), "q6"]);
    fails(&solve(&["--prior", &s(&eight)]), &out, &[&s(&eight), "q7"]);
    fails(&solve(&["--prior", &s(&nan), "--prior-kind", "gaussian"]), &out, &[&format!("{}:3", s(&nan)), "q4"]);
    fails(&solve(&["--prior", &s(&one), "--prior-kind", "gaussian"]), &out, &[&s(&one), "at least 2"]);
    fails(&solve(&["--prior", &s(&one), "--prior-weight=-1"]), &out, &["--prior-weight"]);
    // The same single row is a valid nearest prior.
    kinetik_ok(solve(&["--prior", &s(&one)]));

    // Several tips: the prefixed columns are required, and named when missing or bad.
    let (t2, t3) = (d.join("t2.csv"), d.join("t3.csv"));
    write_csv(&t2, &["left_hand.x", "left_hand.y", "left_hand.z", "right_hand.x", "right_hand.y"], &[vec![0.0; 5]]);
    std::fs::write(
        &t3,
        "left_hand.x,left_hand.y,left_hand.z,right_hand.x,right_hand.y,right_hand.z\n0,0,0,0,0,0\n0,0,0,0,x,0\n",
    )
    .unwrap();
    for (t, names) in
        [(&t2, vec![s(&t2), "right_hand.z".into()]), (&t3, vec![format!("{}:3", s(&t3)), "right_hand.y".into()])]
    {
        let mut a: Vec<String> = [
            "solve",
            "--rig",
            "humanoid",
            "--tip",
            "left_hand",
            "--tip",
            "right_hand",
            "--goal",
            "position",
            "--targets",
        ]
        .map(String::from)
        .to_vec();
        a.extend([s(t), "--out".into(), s(&out)]);
        fails(&a, &out, &names.iter().map(String::as_str).collect::<Vec<_>>());
    }
}
