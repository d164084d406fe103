//! Issue 12, "hostile input": a URDF file can make the loader abort, take quadratic time, or
//! hand kinetik-core numbers whose kinematics overflow. Each test here failed (or aborted) on the
//! loader before the fix; each says where its expected value comes from.

mod common;

use common::assert_mentions;

use std::fmt::Write as _;

use kinetik_core::nalgebra::{UnitQuaternion, Vector3};
use kinetik_core::{JointKind, LENGTH_LIMIT, MAX_DOF, kinematics};
use kinetik_urdf::{LoadOptions, MAX_DEPTH, Urdf, UrdfError, load_file, parse_str};

const LIMIT: &str = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

/// A two-link robot whose one joint `j` (of `kind`) holds `inner`; `<joint` is on line 4 and
/// `inner` starts on line 6.
fn one_joint(kind: &str, inner: &str) -> String {
    format!(
        "<robot name=\"t\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"j\" type=\"{kind}\">\n\
         <parent link=\"a\"/><child link=\"b\"/>\n{inner}\n</joint>\n</robot>\n"
    )
}

fn parse(xml: &str) -> Result<Urdf, UrdfError> {
    parse_str(xml, &LoadOptions::default())
}

/// Writes `xml` to a fresh file and loads it, so that messages name a file.
fn load(name: &str, xml: &str) -> (tempfile::TempPath, Result<Urdf, UrdfError>) {
    let path = common::temp_file("issue12", name, xml);
    let r = load_file(&path, &LoadOptions::default());
    (path, r)
}

/// A chain `l0 → l1 → … → ln` of revolute joints `j1 … jn`, each 0.1 along z, about z.
fn chain_urdf(n: usize) -> String {
    let mut s = String::from("<robot name=\"long\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        let _ = writeln!(s, "<link name=\"l{i}\"/>");
    }
    for i in 1..=n {
        let _ = writeln!(
            s,
            "<joint name=\"j{i}\" type=\"revolute\">\n  <parent link=\"l{}\"/><child link=\"l{i}\"/>\n  \
             <origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>\n  {LIMIT}\n</joint>",
            i - 1
        );
    }
    s.push_str("</robot>\n");
    s
}

// ---- item 1: nesting depth ------------------------------------------------------------------

#[test]
fn deep_nesting_inside_a_joint_is_a_typed_error_not_a_stack_overflow() {
    // 20 000 nested elements inside a <joint> overflowed urdf-rs's (recursive) parser and aborted
    // the process. The pre-scan now stops at MAX_DEPTH, on the line of the first element too deep.
    let inner = format!("{}{}", "<x>\n".repeat(20_000), "</x>".repeat(20_000));
    let (path, r) = load("deep.urdf", &one_joint("fixed", &inner));
    let e = r.unwrap_err();
    assert!(matches!(e, UrdfError::TooDeep { max: MAX_DEPTH, .. }), "{e:?}");
    // <robot> is depth 1 (line 1), <joint> depth 2 (line 4), the k-th <x> (k ≥ 1) depth k + 2 on
    // line 5 + k: the first too deep, depth MAX_DEPTH + 1, is on line MAX_DEPTH + 4.
    let line = format!("(line {})", MAX_DEPTH + 4);
    assert_mentions(&e, &[&path.display().to_string(), &line, "<x>", "nested deeper than 64"]);
}

#[test]
fn nesting_up_to_the_cap_still_loads() {
    // Exactly MAX_DEPTH levels: robot, joint and MAX_DEPTH - 2 custom elements inside the joint
    // (urdf-rs ignores unknown children), in a test thread's small (2 MB) stack.
    let k = MAX_DEPTH - 2;
    let inner = format!("{}{}", "<x>".repeat(k), "</x>".repeat(k));
    let urdf = parse(&one_joint("fixed", &inner)).unwrap();
    assert_eq!(urdf.joint_names().collect::<Vec<_>>(), ["j"]);
    let e = parse(&one_joint("fixed", &format!("<x>{inner}</x>"))).unwrap_err();
    assert!(matches!(e, UrdfError::TooDeep { .. }), "{e:?}");
}

// ---- item 2: linear time --------------------------------------------------------------------

#[test]
fn a_ten_thousand_joint_chain_loads() {
    // Took 19–40 s before line numbers came from an index (each element's line was counted from
    // the start of the text); now well under a second. Not timed here, but a quadratic loader
    // makes this test the slowest of the suite by far.
    let urdf = parse(&chain_urdf(10_000)).unwrap();
    assert_eq!(urdf.joint_names().count(), 10_000);
    let rig = urdf.chain("l0", "l5").unwrap();
    assert_eq!(rig.dof(), 5);
    // Five joints 0.1 apart along z, rotating about z: the tip is at (0, 0, 0.5) for any θ.
    let tip = common::pose(&rig, "l5", &[0.3, -0.2, 0.1, 0.5, 1.0]).translation.vector;
    assert!((tip - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-12, "{tip}");
    // Line numbers are still exact at the far end: link li is on line i + 2.
    let e = urdf.chain("l9999", "l9998").unwrap_err();
    assert_mentions(&e, &["link `l9998` (line 10000)"]);
}

// ---- items 3 and 7: lengths and parameters beyond kinetik-core's ranges ---------------------

#[test]
fn origins_beyond_the_length_limit_name_the_joint_field_and_line() {
    // 1e308 made FK NaN (1e308 + 1e308 = inf); LENGTH_LIMIT (1e100) is kinetik-core's range.
    for (xyz, field, value) in [("1e308 0 0", "<origin xyz> x", 1e308), ("0 0 -1.5e100", "<origin xyz> z", -1.5e100)] {
        let (path, r) = load("far.urdf", &one_joint("fixed", &format!("<origin xyz=\"{xyz}\"/>")));
        let e = r.unwrap_err();
        assert!(matches!(e, UrdfError::OutOfRange { value: v, limit: LENGTH_LIMIT, .. } if v == value), "{e:?}");
        assert_mentions(&e, &["joint `j`", field, &path.display().to_string(), "(line 6)", "1e100"]);
    }
    // At the limit itself: accepted, and FK is finite.
    let rig = parse(&one_joint("revolute", &format!("<origin xyz=\"1e100 -1e100 1e100\"/>{LIMIT}")))
        .unwrap()
        .whole_tree()
        .unwrap();
    assert!(common::pose(&rig, "b", &[0.5]).translation.vector.iter().all(|x| x.is_finite()));
}

#[test]
fn prismatic_limits_beyond_the_length_limit_are_refused_revolute_ones_are_not() {
    let big = "<limit lower=\"-1e308\" upper=\"1e308\" effort=\"1\" velocity=\"1\"/>";
    let e = parse(&one_joint("prismatic", big)).unwrap_err();
    assert!(matches!(e, UrdfError::OutOfRange { value: -1e308, .. }), "{e:?}");
    assert_mentions(&e, &["joint `j`", "<limit lower>", "(line 6)"]);
    let upper = "<limit lower=\"0\" upper=\"2e100\" effort=\"1\" velocity=\"1\"/>";
    let e = parse(&one_joint("prismatic", upper)).unwrap_err();
    assert_mentions(&e, &["<limit upper>", "2e100", "(line 6)"]);
    // ±1e308 is how some files say "unlimited" for a revolute joint: still accepted, and the
    // mid pose (0) gives finite FK.
    let rig = parse(&one_joint("revolute", big)).unwrap().whole_tree().unwrap();
    assert_eq!(rig.limits()[0].upper, 1e308);
    assert!(common::pose(&rig, "b", &[0.0]).translation.vector.iter().all(|x| x.is_finite()));
    // A prismatic mimic offset is a length too.
    let xml = "<robot>\n<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n\
               <joint name=\"lead\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint>\n\
               <joint name=\"f\" type=\"prismatic\"><parent link=\"b\"/><child link=\"c\"/>\n\
               <limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"lead\" offset=\"1e200\"/></joint>\n</robot>";
    let e = parse(xml).unwrap_err();
    assert!(matches!(e, UrdfError::OutOfRange { .. }), "{e:?}");
    assert_mentions(&e, &["joint `f`", "<mimic offset>", "(line 5)"]);
}

#[test]
fn more_parameters_than_max_dof_is_a_typed_error_naming_the_file_and_joint() {
    // kinetik-core's cap; the loader names the first joint beyond it. In chain_urdf(n), lines
    // 1..=n + 2 hold <robot> and the links, then each joint takes 5 lines: joint i starts on line
    // n + 3 + 5·(i - 1), so j2001 on n + 3 + 5·MAX_DOF.
    let n = 2500;
    let (path, r) = load("long.urdf", &chain_urdf(n));
    let urdf = r.unwrap();
    let line = n + 3 + 5 * MAX_DOF;
    for e in [urdf.whole_tree().unwrap_err(), urdf.chain("l0", &format!("l{n}")).unwrap_err()] {
        assert!(
            matches!(&e, UrdfError::Core { source, .. }
                if matches!(**source, kinetik_core::Error::TooManyDofs { dof: 2500, max: MAX_DOF })),
            "{e:?}"
        );
        assert_mentions(
            &e,
            &[&path.display().to_string(), &format!("joint `j{}` ", MAX_DOF + 1), &format!("(line {line})"), "2000"],
        );
    }
    // Exactly MAX_DOF is fine.
    assert_eq!(urdf.chain("l0", &format!("l{MAX_DOF}")).unwrap().dof(), MAX_DOF);
}

// ---- item 4: axes ---------------------------------------------------------------------------

#[test]
fn huge_axes_are_normalised_without_overflow_zero_axes_stay_errors() {
    // (0, 1e200, 1e200) has norm √2·1e200; plainly computed, its square overflows to inf and the
    // axis was refused as "zero-length". The direction is (0, 1, 1)/√2.
    let rig =
        parse(&one_joint("revolute", &format!("<axis xyz=\"0 1e200 1e200\"/>{LIMIT}"))).unwrap().whole_tree().unwrap();
    let s = std::f64::consts::FRAC_1_SQRT_2;
    match rig.joints()[0].kind {
        JointKind::Revolute { axis } => assert!((axis.into_inner() - Vector3::new(0.0, s, s)).norm() < 1e-15),
        k => panic!("{k:?}"),
    }
    // Tiny but non-zero also normalises (1e-10 is above the 1e-12 "zero" threshold).
    let rig =
        parse(&one_joint("prismatic", &format!("<axis xyz=\"0 0 -1e-10\"/>{LIMIT}"))).unwrap().whole_tree().unwrap();
    assert_eq!(rig.joints()[0].kind, JointKind::prismatic(-Vector3::z()));
    for zero in ["0 0 0", "0 -0 1e-300"] {
        let (path, r) = load("zero.urdf", &one_joint("revolute", &format!("<axis xyz=\"{zero}\"/>{LIMIT}")));
        let e = r.unwrap_err();
        assert!(matches!(e, UrdfError::ZeroAxis { .. }), "{e:?}");
        assert_mentions(&e, &["joint `j`", &path.display().to_string(), "(line 6)", "zero length"]);
    }
}

// ---- item 5: rpy ----------------------------------------------------------------------------

#[test]
fn huge_rpy_angles_give_a_unit_rotation() {
    // sin and cos of any finite angle are finite, so the rotation is a unit quaternion; the
    // reference is the explicit product Rz(y)·Ry(p)·Rx(r) of axis-angle rotations (the URDF
    // convention), each reduced by nalgebra's own sin/cos.
    for (r, p, y) in [(1e300, -1e308, f64::MAX), (1e20, 3e15, -7e10)] {
        let rig =
            parse(&one_joint("fixed", &format!("<origin rpy=\"{r:e} {p:e} {y:e}\"/>"))).unwrap().whole_tree().unwrap();
        let got = rig.joints()[0].origin.rotation;
        assert!((got.into_inner().norm() - 1.0).abs() < 1e-15, "{got:?}");
        let want = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), p)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r);
        assert!(got.angle_to(&want) < 1e-7, "{got} vs {want}");
        let pose = common::pose(&rig, "b", &[]);
        assert!(pose.to_homogeneous().iter().all(|x| x.is_finite()));
    }
}

// ---- item 6: chains without a movable joint -------------------------------------------------

#[test]
fn a_chain_without_a_movable_joint_is_an_error_naming_base_and_tip() {
    let (path, r) = load("short.urdf", &one_joint("revolute", LIMIT));
    let urdf = r.unwrap();
    // base == tip: the path is empty, the rig had 0 parameters and the CLI printed empty rows.
    for link in ["a", "b"] {
        let e = urdf.chain(link, link).unwrap_err();
        assert!(matches!(e, UrdfError::NoMovableJoint { ref base, .. } if base == link), "{e:?}");
        assert_mentions(
            &e,
            &[&format!("no movable joint between base `{link}` and tip `{link}`"), &path.display().to_string()],
        );
        let e = urdf.chains(link, &[link]).unwrap_err();
        assert!(matches!(e, UrdfError::NoMovableJoint { .. }), "{e:?}");
    }
    // Only fixed joints in between.
    let urdf = parse(&one_joint("fixed", "")).unwrap();
    let e = urdf.chains("a", &["b", "a"]).unwrap_err();
    assert_mentions(&e, &["base `a` and tips `b`, `a`"]);
    // A base below its tip: already an error, naming both links.
    let urdf = parse(&one_joint("revolute", LIMIT)).unwrap();
    let e = urdf.chain("b", "a").unwrap_err();
    assert!(matches!(e, UrdfError::NotBelow { .. }), "{e:?}");
    assert_mentions(&e, &["link `a`", "not below link `b`"]);
}

// ---- item 11: long quoted input -------------------------------------------------------------

#[test]
fn long_quoted_input_is_cut() {
    // A 1 MB token must not become a 1 MB message: at most 48 characters are quoted whole,
    // longer ones are cut to 40 and "… (N bytes)".
    let big = "9".repeat(1_000_000);
    let name = "n".repeat(100);
    // (document, whether the message quotes the long part)
    for (xml, quoted) in [
        (one_joint("fixed", &format!("<origin xyz=\"1 2 3{big}x\"/>")), true),
        (one_joint(&big, ""), true),
        // A 1 MB tag name: urdf-rs (xml-rs) names only its position.
        (one_joint("fixed", &format!("<{big}/>")), false),
        (one_joint("fixed", &format!("<{big}>")), true),
        (format!("<robot>\n<link name=\"a\"/>\n<link name=\"{name}\"/>\n</robot>"), true),
        (one_joint("revolute", &format!("<axis xyz=\"0 0 0{}\"/>{LIMIT}", "0".repeat(1000))), true),
        (
            one_joint("fixed", "")
                .replace("name=\"j\"", &format!("name=\"{name}\""))
                .replace("child link=\"b\"", "child link=\"zz\""),
            true,
        ),
    ] {
        let e = parse(&xml).unwrap_err();
        let msg = e.to_string();
        assert!(msg.len() < 500, "{} bytes: {}", msg.len(), &msg[..500.min(msg.len())]);
        assert_eq!(msg.contains(" bytes)"), quoted, "{msg}");
    }
    // A name of 48 characters is quoted whole.
    let name = "m".repeat(48);
    let e = parse(&one_joint("revolute", "").replace("name=\"j\"", &format!("name=\"{name}\""))).unwrap_err();
    assert_mentions(&e, &[&format!("joint `{name}`")]);
}

// ---- finite FK for what loads ---------------------------------------------------------------

#[test]
fn whatever_loads_has_finite_fk_at_the_zero_and_mid_poses() {
    // The extremes each check above leaves in: lengths at ±LENGTH_LIMIT on a few joints, huge
    // revolute limits and angles, huge and tiny axes.
    let xml = "<robot>\n<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>\n\
         <joint name=\"r\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\
         <origin xyz=\"1e100 1e100 -1e100\" rpy=\"1e308 0 -1e308\"/><axis xyz=\"1e300 1e300 0\"/>\
         <limit lower=\"-1e308\" upper=\"1e308\" effort=\"1\" velocity=\"1\"/></joint>\n\
         <joint name=\"p\" type=\"prismatic\"><parent link=\"b\"/><child link=\"c\"/>\
         <origin xyz=\"-1e100 0 1e100\"/><axis xyz=\"1e-11 0 0\"/>\
         <limit lower=\"-1e100\" upper=\"1e100\" effort=\"1\" velocity=\"1\"/></joint>\n\
         <joint name=\"m\" type=\"continuous\"><parent link=\"c\"/><child link=\"d\"/>\
         <mimic joint=\"r\" multiplier=\"1e308\" offset=\"-1e308\"/></joint>\n</robot>";
    let rig = parse(xml).unwrap().whole_tree().unwrap();
    let mid: Vec<f64> = rig.limits().iter().map(|l| 0.5 * l.lower + 0.5 * l.upper).collect();
    for q in [vec![0.0; rig.dof()], mid] {
        for link in ["b", "c", "d"] {
            let pose = kinematics::link_pose(&rig, rig.link_id(link).unwrap(), &q).unwrap();
            assert!(pose.to_homogeneous().iter().all(|x| x.is_finite()), "{link} at {q:?}: {pose}");
        }
    }
}
