//! Error cases: each asserts the variant and that the message names the element (and, where it
//! applies, the file and line).

mod common;

use common::assert_mentions;

use kinetik_core::JointKind;
use kinetik_core::nalgebra::{UnitQuaternion, Vector3};
use kinetik_urdf::{LoadOptions, Urdf, UrdfError, load_file, parse_str};

/// A two-link robot whose one joint is `joint` (the element's text); line 4 holds `<joint`.
fn one_joint(joint: &str) -> String {
    format!("<robot name=\"t\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n{joint}\n</robot>\n")
}

fn revolute(inner: &str) -> String {
    one_joint(&format!(
        "<joint name=\"j\" type=\"revolute\">\n<parent link=\"a\"/><child link=\"b\"/>\n{inner}\n</joint>"
    ))
}

const LIMIT: &str = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";

fn parse(xml: &str) -> Result<Urdf, UrdfError> {
    parse_str(xml, &LoadOptions::default())
}

/// Writes `xml` to a fresh file under the temp dir and loads it, so messages name a file.
fn load(name: &str, xml: &str, options: &LoadOptions) -> (tempfile::TempPath, Result<Urdf, UrdfError>) {
    let path = common::temp_file("tests", name, xml);
    let r = load_file(&path, options);
    (path, r)
}

#[test]
fn the_valid_base_cases_load() {
    // The fixtures the error cases below break, so each failure is due to the one change.
    let rig = parse(&revolute(LIMIT)).unwrap().chain("a", "b").unwrap();
    assert_eq!(rig.dof(), 1);
    assert!(
        parse(&one_joint("<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>")).is_ok()
    );
}

#[test]
fn malformed_xml_names_file_line_and_column() {
    let (path, r) = load("broken.urdf", "<robot name=\"t\">\n<link name=\"a\">\n</robot>\n", &LoadOptions::default());
    let e = r.unwrap_err();
    assert!(matches!(e, UrdfError::Xml { .. }), "{e:?}");
    assert_mentions(&e, &[&path.display().to_string(), "line 3", "column 1", "`<link>` opened on line 2"]);
    for bad in ["", "not xml", "<robot>", "<robot name=\"t\"><link name=\"a\"></robot>", "<robot a=1/>"] {
        assert!(matches!(parse(bad), Err(UrdfError::Xml { .. })), "{bad:?}");
    }
    // Well-formed, but not a URDF.
    let e = parse("<html/>").unwrap_err();
    assert!(matches!(e, UrdfError::Xml { .. }), "{e:?}");
    assert_mentions(&e, &["<html>", "<robot>"]);
}

#[test]
fn missing_file_names_the_path() {
    let path = std::env::temp_dir().join("kinetik-urdf-no-such-dir/no-such-robot.urdf");
    let e = load_file(&path, &LoadOptions::default()).unwrap_err();
    assert!(matches!(e, UrdfError::Io { .. }), "{e:?}");
    assert_mentions(&e, &[&path.display().to_string()]);
}

#[test]
fn unknown_links_in_chain_and_tip_not_below_base() {
    let urdf = parse(&revolute(LIMIT)).unwrap();
    for (base, tip, missing) in [("nope", "b", "nope"), ("a", "nope", "nope")] {
        let e = urdf.chain(base, tip).unwrap_err();
        assert!(matches!(e, UrdfError::UnknownLink { ref link, .. } if link == missing), "{e:?}");
        assert_mentions(&e, &["`nope`"]);
    }
    let e = urdf.chains("a", &["b", "nope"]).unwrap_err();
    assert!(matches!(e, UrdfError::UnknownLink { .. }), "{e:?}");
    // b is below a, not the other way round.
    let e = urdf.chain("b", "a").unwrap_err();
    assert!(matches!(e, UrdfError::NotBelow { .. }), "{e:?}");
    assert_mentions(&e, &["link `a`", "(line 2)", "not below link `b`"]);
}

#[test]
fn floating_and_planar_joints_are_errors_or_fixed_on_request() {
    for kind in ["floating", "planar"] {
        let xml = one_joint(&format!(
            "<joint name=\"free\" type=\"{kind}\"><origin xyz=\"1 2 3\"/><parent link=\"a\"/><child link=\"b\"/></joint>"
        ));
        let (path, r) = load(&format!("{kind}.urdf"), &xml, &LoadOptions::default());
        // Parsing succeeds: the joint only matters when it is part of a requested rig.
        let e = r.unwrap().whole_tree().unwrap_err();
        assert!(matches!(e, UrdfError::UnsupportedJoint { ref joint, .. } if joint == "free"), "{e:?}");
        assert_mentions(&e, &["joint `free`", kind, &path.display().to_string(), "(line 4)", "floating_as_fixed"]);

        let lenient = LoadOptions { floating_as_fixed: true, ..Default::default() };
        // The whole tree: `chain("a", "b")` would be an error now, as a chain without a
        // movable joint (issue 12).
        let rig = parse_str(&xml, &lenient).unwrap().whole_tree().unwrap();
        assert_eq!(rig.dof(), 0);
        assert_eq!(rig.joints()[0].kind, JointKind::Fixed);
        // Fixed at its origin.
        let p = common::pose(&rig, "b", &[]).translation.vector;
        assert_eq!(p, Vector3::new(1.0, 2.0, 3.0));
    }
}

#[test]
fn zero_axis_is_an_error_naming_the_joint() {
    let e = parse(&revolute(&format!("<axis xyz=\"0 0 0\"/>{LIMIT}"))).unwrap_err();
    assert!(matches!(e, UrdfError::ZeroAxis { ref joint, .. } if joint == "j"), "{e:?}");
    assert_mentions(&e, &["joint `j`", "<axis xyz=\"0 0 0\">", "(line 6)"]);
    // A fixed joint's axis is not used.
    assert!(
        parse(&one_joint(
            "<joint name=\"f\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 0\"/></joint>"
        ))
        .is_ok()
    );
}

#[test]
fn lower_above_upper_is_an_error() {
    let e = parse(&revolute("<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>")).unwrap_err();
    assert!(matches!(e, UrdfError::InvalidLimits { lower: 1.0, upper: -1.0, .. }), "{e:?}");
    assert_mentions(&e, &["joint `j`", "<limit>", "(line 6)"]);
    // A continuous joint ignores lower/upper, as urdfdom does.
    let cont = one_joint(
        "<joint name=\"c\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/></joint>",
    );
    assert!(parse(&cont).unwrap().whole_tree().unwrap().limits()[0].lower.is_infinite());
}

#[test]
fn missing_limit_on_a_revolute_joint_is_an_error() {
    let e = parse(&revolute("")).unwrap_err();
    assert!(matches!(e, UrdfError::MissingLimit { kind: "revolute", .. }), "{e:?}");
    assert_mentions(&e, &["joint `j`", "<limit", "(line 4)"]);
    // urdf-rs needs `velocity` in <limit> (the spec requires it).
    let e = parse(&revolute("<limit lower=\"-1\" upper=\"1\"/>")).unwrap_err();
    assert!(matches!(e, UrdfError::Invalid { .. }), "{e:?}");
    assert_mentions(&e, &["joint `j`", "velocity", "(line 4)"]);
}

#[test]
fn non_finite_numbers_are_errors() {
    for (inner, field) in [
        (format!("<origin xyz=\"0 NaN 0\"/>{LIMIT}"), "<origin xyz>"),
        (format!("<origin rpy=\"0 0 inf\"/>{LIMIT}"), "<origin rpy>"),
        (format!("<axis xyz=\"0 0 nan\"/>{LIMIT}"), "<axis xyz>"),
        ("<limit lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"1\"/>".to_string(), "<limit lower>"),
    ] {
        let e = parse(&revolute(&inner)).unwrap_err();
        assert!(matches!(e, UrdfError::NonFinite { ref joint, .. } if joint == "j"), "{inner}: {e:?}");
        assert_mentions(&e, &["joint `j`", field, "(line 6)"]);
    }
    // urdf-rs would read "1 x 2 3" as (1, 2, 3); kinetik-urdf refuses it.
    let e = parse(&revolute(&format!("<origin xyz=\"1 x 2 3\"/>{LIMIT}"))).unwrap_err();
    assert!(matches!(e, UrdfError::Invalid { .. }), "{e:?}");
    assert_mentions(&e, &["joint `j`", "xyz=\"1 x 2 3\"", "(line 6)"]);
}

#[test]
fn parent_link_that_does_not_exist() {
    let xml = one_joint("<joint name=\"j\" type=\"fixed\"><parent link=\"ghost\"/><child link=\"b\"/></joint>");
    let (path, r) = load("ghost.urdf", &xml, &LoadOptions::default());
    let e = r.unwrap_err();
    assert!(matches!(e, UrdfError::UndefinedLink { role: "parent", ref link, .. } if link == "ghost"), "{e:?}");
    assert_mentions(&e, &["joint `j`", "`ghost`", &path.display().to_string(), "(line 4)"]);
}

#[test]
fn duplicate_joint_and_link_names() {
    let xml = "<robot name=\"t\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<link name=\"c\"/>\n\
               <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n\
               <joint name=\"j\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n</robot>";
    let e = parse(xml).unwrap_err();
    assert!(matches!(e, UrdfError::DuplicateName { what: "joint", first_line: 5, .. }), "{e:?}");
    assert_mentions(&e, &["joint `j`", "(line 6)", "line 5"]);
    let e = parse("<robot>\n<link name=\"a\"/>\n<link name=\"a\"/>\n</robot>").unwrap_err();
    assert!(matches!(e, UrdfError::DuplicateName { what: "link", .. }), "{e:?}");
    assert_mentions(&e, &["link `a`", "(line 3)"]);
}

#[test]
fn cycles_two_parents_and_several_roots() {
    let cyc = "<robot>\n<link name=\"r\"/><link name=\"a\"/><link name=\"b\"/>\n\
               <joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n\
               <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>";
    let e = parse(cyc).unwrap_err();
    assert!(matches!(e, UrdfError::Cycle { .. }), "{e:?}");
    assert_mentions(&e, &["joint `", "cycle"]);
    let two = "<robot>\n<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n\
               <joint name=\"ac\" type=\"fixed\"><parent link=\"a\"/><child link=\"c\"/></joint>\n\
               <joint name=\"bc\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/></joint>\n</robot>";
    let e = parse(two).unwrap_err();
    assert!(matches!(e, UrdfError::TwoParents { .. }), "{e:?}");
    assert_mentions(&e, &["joint `bc` (line 4)", "link `c`", "`ac`"]);
    let e = parse("<robot><link name=\"a\"/><link name=\"b\"/></robot>").unwrap_err();
    assert!(matches!(e, UrdfError::Root { .. }), "{e:?}");
    assert_mentions(&e, &["`a`", "`b`", "root"]);
    assert!(matches!(parse("<robot name=\"empty\"/>"), Err(UrdfError::Root { .. })));
}

#[test]
fn urdf_rs_rejections_are_tied_to_the_joint() {
    // Unknown joint type, missing <parent>, missing type, a bad number: urdf-rs's messages,
    // with the joint's name and line added.
    for (joint, says) in [
        ("<joint name=\"j\" type=\"gear\"><parent link=\"a\"/><child link=\"b\"/></joint>", "gear"),
        ("<joint name=\"j\" type=\"fixed\"><child link=\"b\"/></joint>", "parent"),
        ("<joint name=\"j\"><parent link=\"a\"/><child link=\"b\"/></joint>", "type"),
        (
            "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><mimic joint=\"k\" multiplier=\"two\"/></joint>",
            "float",
        ),
    ] {
        let e = parse(&one_joint(joint)).unwrap_err();
        assert!(matches!(e, UrdfError::Invalid { .. }), "{joint}: {e:?}");
        assert_mentions(&e, &["joint `j`", "(line 4)", says]);
    }
    let e = parse("<robot>\n<link/>\n</robot>").unwrap_err();
    assert!(matches!(e, UrdfError::Invalid { .. }), "{e:?}");
    assert_mentions(&e, &["<link>", "name", "(line 2)"]);
}

#[test]
fn mimic_problems() {
    let base = |mimic: &str, leader_type: &str| {
        format!(
            "<robot>\n<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n\
             <joint name=\"lead\" type=\"{leader_type}\"><parent link=\"a\"/><child link=\"b\"/>{LIMIT}</joint>\n\
             <joint name=\"follow\" type=\"prismatic\"><parent link=\"b\"/><child link=\"c\"/>{LIMIT}\n{mimic}</joint>\n</robot>"
        )
    };
    // Explicit multiplier and offset.
    let rig = parse(&base("<mimic joint=\"lead\" multiplier=\"-0.5\" offset=\"0.25\"/>", "revolute"))
        .unwrap()
        .whole_tree()
        .unwrap();
    assert_eq!(rig.dof(), 1);
    assert_eq!(rig.joints()[1].actuation, kinetik_core::Actuation::Mimic { dof: 0, multiplier: -0.5, offset: 0.25 });
    for (mimic, lt, says) in [
        ("<mimic joint=\"nobody\"/>", "revolute", "no joint of that name"),
        ("<mimic joint=\"follow\"/>", "revolute", "itself"),
        ("<mimic joint=\"lead\"/>", "fixed", "fixed joint"),
        ("<mimic joint=\"lead\" offset=\"inf\"/>", "revolute", "<mimic offset>"),
    ] {
        let e = parse(&base(mimic, lt)).unwrap_err();
        assert!(matches!(e, UrdfError::Mimic { .. } | UrdfError::NonFinite { .. }), "{mimic}: {e:?}");
        assert_mentions(&e, &["joint `follow`", "(line 5)", says]);
    }
    // Two joints mimicking each other.
    let cyc = "<robot>\n<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n\
               <joint name=\"x\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><mimic joint=\"y\"/></joint>\n\
               <joint name=\"y\" type=\"continuous\"><parent link=\"b\"/><child link=\"c\"/><mimic joint=\"x\"/></joint>\n</robot>";
    let e = parse(cyc).unwrap_err();
    assert!(matches!(e, UrdfError::Mimic { .. }), "{e:?}");
    assert_mentions(&e, &["cycle"]);
}

#[test]
fn chained_mimics_compose_through_a_leader_outside_the_rig() {
    // c = 2·b + 1 and b = 3·a + 0.5, so c = 6·a + 2; the chain a0 → … asked for skips b's link.
    let xml = "<robot>\n<link name=\"r\"/><link name=\"la\"/><link name=\"lb\"/><link name=\"lc\"/>\n\
               <joint name=\"a\" type=\"continuous\"><parent link=\"r\"/><child link=\"la\"/></joint>\n\
               <joint name=\"b\" type=\"continuous\"><parent link=\"r\"/><child link=\"lb\"/><mimic joint=\"a\" multiplier=\"3\" offset=\"0.5\"/></joint>\n\
               <joint name=\"c\" type=\"continuous\"><parent link=\"la\"/><child link=\"lc\"/><mimic joint=\"b\" multiplier=\"2\" offset=\"1\"/></joint>\n</robot>";
    let rig = parse(xml).unwrap().chain("r", "lc").unwrap();
    assert_eq!(rig.dof(), 1);
    assert_eq!(rig.joints()[1].actuation, kinetik_core::Actuation::Mimic { dof: 0, multiplier: 6.0, offset: 2.0 });
}

#[test]
fn unused_elements_are_ignored_even_where_urdf_rs_alone_rejects_them() {
    // A <visual> geometry urdf-rs does not know, an <inertial> without <inertia>, a custom
    // element in a link and in a joint, gazebo/transmission/ros2_control blocks whose own
    // <joint> children must not be taken for joints.
    let xml = r#"<?xml version="1.0"?>
<robot name="t" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="a"><visual><geometry><heightmap filename="package://x/h.png"/></geometry></visual>
    <inertial><mass value="1"/></inertial><my_custom_tag foo="bar"/></link>
  <link name="b"/>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/>
    <calibration rising="0.1"/><xacro:property name="p" value="1"/><my_joint_note/></joint>
  <transmission name="t1"><type>SimpleTransmission</type><joint name="ghost"><hardwareInterface>E</hardwareInterface></joint></transmission>
  <ros2_control name="rc" type="system"><joint name="ghost2"><command_interface name="position"/></joint></ros2_control>
  <gazebo reference="a"><sensor name="s" type="ray"><ray><scan/></ray></sensor></gazebo>
  <xacro:macro name="m" params=""><joint name="in_macro"/></xacro:macro>
</robot>"#;
    assert!(urdf_rs::read_from_string(xml).is_err(), "urdf-rs alone now accepts this; the test lost its point");
    let urdf = parse(xml).unwrap();
    assert_eq!(urdf.joint_names().collect::<Vec<_>>(), ["j"]);
    let rig = urdf.whole_tree().unwrap();
    // The axis is normalised: (0, 0, 2) → z.
    assert_eq!(rig.joints()[0].kind, JointKind::revolute(Vector3::z()));
}

#[test]
fn rpy_is_fixed_axis_roll_pitch_yaw() {
    let (r, p, y) = (0.3, -0.7, 1.1);
    let rig = parse(&one_joint(&format!(
        "<joint name=\"f\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"0.1 0.2 0.3\" rpy=\"{r} {p} {y}\"/></joint>"
    )))
    .unwrap()
    .whole_tree()
    .unwrap();
    // URDF: R = Rz(yaw)·Ry(pitch)·Rx(roll), written out as the explicit product.
    let want = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), p)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r);
    let got = rig.joints()[0].origin;
    assert!(got.rotation.angle_to(&want) < 1e-15, "{got} vs {want}");
    assert_eq!(got.translation.vector, Vector3::new(0.1, 0.2, 0.3));
    // The reversed order is a different rotation for these angles (the test can tell them apart).
    let reversed = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), p)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y);
    assert!(got.rotation.angle_to(&reversed) > 0.1);
}
