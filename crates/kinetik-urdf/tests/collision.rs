//! `<collision>` elements: each shape, origins, every bad case (variant, line, link, field, file),
//! and `Urdf::attachment` / `Urdf::adjacent` on a tree with links off the chain and above the base.
//!
//! Expected values are written out by hand: shapes and numbers are the ones in the test's own XML;
//! rotations are built as explicit products of axis-angle rotations (`Rz(yaw)·Ry(pitch)·Rx(roll)`,
//! the URDF spec's convention), not with nalgebra's `from_euler_angles` that the loader uses; and
//! attachments are composed from the joint origins in the XML, then cross-checked against
//! kinetik-core's forward kinematics of the whole tree.

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use common::{Rng, config, max_diff, pose};
use kinetik_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::{LinkId, Rig};
use kinetik_urdf::{Geometry, LoadOptions, Urdf, UrdfError, load_file, parse_str};

fn parse(xml: &str) -> Result<Urdf, UrdfError> {
    parse_str(xml, &LoadOptions::default())
}

/// Writes `xml` to a fresh file under the temp dir and loads it, so messages name a file.
fn load(name: &str, xml: &str) -> (tempfile::TempPath, Result<Urdf, UrdfError>) {
    let path = common::temp_file("collision", name, xml);
    let r = load_file(&path, &LoadOptions::default());
    (path, r)
}

/// `xyz` then `Rz(y)·Ry(p)·Rx(r)`, each factor an axis-angle rotation.
fn iso(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    let [r, p, y] = rpy;
    let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), p)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r);
    Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), rot)
}

fn rot(axis: Vector3<f64>, angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&kinetik_core::nalgebra::Unit::new_normalize(axis), angle),
    )
}

fn shift(v: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(v), UnitQuaternion::identity())
}

// ---- reading ------------------------------------------------------------------------------------

#[test]
fn every_shape_is_read_in_file_order_with_its_origin_and_line() {
    let xml = r#"<robot name="shapes">
  <link name="a">
    <visual><geometry><box size="9 9 9"/></geometry></visual>
    <collision name="ball">
      <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.7 1.1"/>
      <geometry><sphere radius="0.25"/></geometry>
    </collision>
    <collision>
      <geometry><box size="0.1 0.2 0"/></geometry>
    </collision>
    <collision><origin xyz="0 0 -0.5"/><geometry><cylinder radius="0.05" length="1.5"/></geometry></collision>
  </link>
  <link name="b">
    <collision><origin rpy="0 0 1.5707963267948966"/><geometry><capsule radius="0.04" length="0.3"/></geometry></collision>
    <collision><geometry><mesh filename="package://pkg/meshes/b.stl" scale="0.001 -0.001 2"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/b&amp;c.STL"/></geometry></collision>
    <collision><geometry><mesh filename="file:///abs/d.dae"/></geometry></collision>
  </link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>"#;
    let urdf = parse(xml).unwrap();
    let c = urdf.collisions();
    assert_eq!(c.len(), 7, "{c:#?}");
    // Link, name and line of each, as in the text above (the <visual> box is not read).
    let heads: Vec<(&str, Option<&str>, usize)> =
        c.iter().map(|e| (e.link.as_str(), e.name.as_deref(), e.line)).collect();
    assert_eq!(
        heads,
        [
            ("a", Some("ball"), 4),
            ("a", None, 8),
            ("a", None, 11),
            ("b", None, 14),
            ("b", None, 15),
            ("b", None, 16),
            ("b", None, 17)
        ]
    );
    assert_eq!(c[0].geometry, Geometry::Sphere { radius: 0.25 });
    assert_eq!(c[1].geometry, Geometry::Box { size: Vector3::new(0.1, 0.2, 0.0) });
    assert_eq!(c[2].geometry, Geometry::Cylinder { radius: 0.05, length: 1.5 });
    assert_eq!(c[3].geometry, Geometry::Capsule { radius: 0.04, length: 0.3 });
    assert_eq!(
        c[4].geometry,
        Geometry::Mesh { filename: "package://pkg/meshes/b.stl".into(), scale: Vector3::new(0.001, -0.001, 2.0) }
    );
    // The filename as written (the entity decoded), the scale 1 1 1 by default.
    assert_eq!(c[5].geometry, Geometry::Mesh { filename: "meshes/b&c.STL".into(), scale: Vector3::repeat(1.0) });
    assert_eq!(c[6].geometry, Geometry::Mesh { filename: "file:///abs/d.dae".into(), scale: Vector3::repeat(1.0) });

    // Origins: the rpy convention of joints (fixed-axis roll, pitch, yaw), xyz alone, rpy alone,
    // identity when absent.
    let want = iso([0.1, 0.2, 0.3], [0.3, -0.7, 1.1]);
    assert!(max_diff(&c[0].origin, &want) < 1e-15, "{} vs {want}", c[0].origin);
    // The reversed product is a different rotation for these angles: the check can tell them apart.
    let reversed = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -0.7)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.1);
    assert!(c[0].origin.rotation.angle_to(&reversed) > 0.1);
    assert_eq!(c[1].origin, Isometry3::identity());
    assert_eq!(c[2].origin, shift(Vector3::new(0.0, 0.0, -0.5)));
    // rpy 0 0 π/2 maps x to y.
    let x = c[3].origin * kinetik_core::nalgebra::Point3::new(1.0, 0.0, 0.0);
    assert!((x.coords - Vector3::y()).norm() < 1e-15, "{x}");
}

#[test]
fn the_ur5_files_collision_meshes_are_read_with_their_origins() {
    let urdf = load_file(common::data("ur5.urdf"), &LoadOptions::default()).unwrap();
    // ur5.urdf: collision meshes on base_link_inertia and shoulder_link only.
    let got: Vec<(&str, &Geometry)> = urdf.collisions().iter().map(|c| (c.link.as_str(), &c.geometry)).collect();
    let mesh = |f: &str| Geometry::Mesh { filename: f.into(), scale: Vector3::repeat(1.0) };
    assert_eq!(
        got,
        [
            ("base_link_inertia", &mesh("package://ur_description/meshes/ur5/collision/base.stl")),
            ("shoulder_link", &mesh("package://ur_description/meshes/ur5/collision/shoulder.stl")),
        ]
    );
    assert!(max_diff(&urdf.collisions()[0].origin, &iso([0.0; 3], [0.0, 0.0, std::f64::consts::PI])) < 1e-15);
}

// ---- errors -------------------------------------------------------------------------------------

/// A robot whose link `arm` has one `<collision name="c">`: `<collision` on line 3, `origin` (the
/// whole `<origin …/>` or nothing) on line 4, `<geometry>` on line 5, `shape` from line 6.
fn collision_doc(origin: &str, shape: &str) -> String {
    format!(
        "<robot name=\"t\">\n<link name=\"arm\">\n<collision name=\"c\">\n{origin}\n<geometry>\n{shape}\n</geometry>\n</collision>\n</link>\n</robot>\n"
    )
}

/// Loads `xml` from a file and checks the error: a `Collision` on `line`, naming the file, the
/// link, the `<collision name>`, `field` and each of `parts`.
fn assert_collision_error(xml: &str, line: usize, field: &str, parts: &[&str]) {
    // A file of its own per call: the tests run in parallel.
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let (path, r) = load(&format!("bad-{}.urdf", COUNT.fetch_add(1, Ordering::Relaxed)), xml);
    let e = r.unwrap_err();
    let UrdfError::Collision { link, collision, field: f, at, .. } = &e else { panic!("{xml}\n{e:?}") };
    assert_eq!((link.as_str(), collision.as_deref(), &**f), ("arm", Some("c"), field), "{e}");
    assert_eq!(at.line, Some(line), "{e}");
    let msg = e.to_string();
    let line = format!("(line {line})");
    for p in
        [path.display().to_string().as_str(), "link `arm`", "<collision name=\"c\">", field, &line].iter().chain(parts)
    {
        assert!(msg.contains(p), "message {msg:?} should mention {p:?}");
    }
}

#[test]
fn the_valid_base_case_loads() {
    // The fixture the error cases below break, so each failure is due to the one change.
    let urdf = parse(&collision_doc("<origin xyz=\"1 2 3\" rpy=\"0 0 1\"/>", "<sphere radius=\"0.1\"/>")).unwrap();
    assert_eq!(urdf.collisions()[0].line, 3);
    assert_eq!(urdf.collisions()[0].geometry, Geometry::Sphere { radius: 0.1 });
}

#[test]
fn a_missing_empty_ambiguous_or_unknown_geometry_is_an_error_listing_the_shapes() {
    let no_geometry = "<robot name=\"t\">\n<link name=\"arm\">\n<collision name=\"c\">\n<origin xyz=\"0 0 0\"/>\n</collision>\n</link>\n</robot>\n";
    let kinds =
        ["<box size>", "<cylinder radius length>", "<sphere radius>", "<capsule radius length>", "<mesh filename"];
    assert_collision_error(no_geometry, 3, "<geometry>", &[&["is missing"], &kinds[..]].concat());
    assert_collision_error(&collision_doc("", ""), 5, "<geometry>", &[&["is empty"], &kinds[..]].concat());
    assert_collision_error(
        &collision_doc("", "<cone radius=\"1\" length=\"2\"/>"),
        6,
        "<geometry>",
        &[&["unknown shape <cone>"], &kinds[..]].concat(),
    );
    // Two shapes: the second one's line.
    assert_collision_error(
        &collision_doc("", "<sphere radius=\"1\"/>\n<box size=\"1 1 1\"/>"),
        7,
        "<geometry>",
        &["2 shapes", "<sphere>", "<box>", "one <collision> per shape"],
    );
}

#[test]
fn bad_sphere_cylinder_and_capsule_sizes_are_errors_naming_the_field() {
    for (shape, field, parts) in [
        ("<sphere radius=\"0\"/>", "<sphere radius>", &["`0`", "must be > 0"][..]),
        ("<sphere radius=\"-0\"/>", "<sphere radius>", &["`-0`", "must be > 0"][..]),
        ("<sphere radius=\"-1\"/>", "<sphere radius>", &["`-1`", "must be > 0"][..]),
        ("<sphere radius=\"NaN\"/>", "<sphere radius>", &["`NaN`", "not a finite number"][..]),
        ("<sphere radius=\"inf\"/>", "<sphere radius>", &["`inf`", "not a finite number"][..]),
        ("<sphere radius=\"1e999\"/>", "<sphere radius>", &["`1e999`", "not a finite number"][..]),
        ("<sphere radius=\"1e101\"/>", "<sphere radius>", &["`1e101`", "beyond ±1e100", "LENGTH_LIMIT"][..]),
        ("<sphere radius=\"abc\"/>", "<sphere radius>", &["`abc`", "not a number"][..]),
        ("<sphere/>", "<sphere radius>", &["is missing"][..]),
        ("<cylinder radius=\"0\" length=\"1\"/>", "<cylinder radius>", &["must be > 0"][..]),
        ("<cylinder radius=\"1\" length=\"-0.1\"/>", "<cylinder length>", &["`-0.1`", "negative", "≥ 0"][..]),
        ("<cylinder radius=\"1\"/>", "<cylinder length>", &["is missing"][..]),
        ("<cylinder radius=\"1\" length=\"2e100\"/>", "<cylinder length>", &["beyond ±1e100"][..]),
        ("<capsule radius=\"-1\" length=\"1\"/>", "<capsule radius>", &["must be > 0"][..]),
        ("<capsule radius=\"1\" length=\"-inf\"/>", "<capsule length>", &["not a finite number"][..]),
    ] {
        assert_collision_error(&collision_doc("", shape), 6, field, parts);
    }
}

#[test]
fn bad_box_sizes_are_errors_naming_the_component() {
    for (size, field, parts) in [
        ("1 -1 1", "<box size> y", &["`-1`", "negative"][..]),
        ("1 1 NaN", "<box size> z", &["`NaN`", "not a finite number"][..]),
        ("2e100 1 1", "<box size> x", &["`2e100`", "beyond ±1e100"][..]),
        ("1 2", "<box size>", &["`1 2`", "three numbers"][..]),
        ("1 2 3 4", "<box size>", &["`1 2 3 4`", "three numbers"][..]),
        ("1 x 3", "<box size>", &["three numbers"][..]),
    ] {
        assert_collision_error(&collision_doc("", &format!("<box size=\"{size}\"/>")), 6, field, parts);
    }
    assert_collision_error(&collision_doc("", "<box/>"), 6, "<box size>", &["is missing"]);
}

#[test]
fn bad_mesh_filenames_and_scales_are_errors() {
    for (mesh, field, parts) in [
        ("<mesh filename=\"\"/>", "<mesh filename>", &["is empty"][..]),
        ("<mesh filename=\"  \"/>", "<mesh filename>", &["is empty"][..]),
        ("<mesh/>", "<mesh filename>", &["is missing"][..]),
        ("<mesh filename=\"m.stl\" scale=\"1 0 1\"/>", "<mesh scale> y", &["`0`", "nonzero"][..]),
        ("<mesh filename=\"m.stl\" scale=\"1 1 -0\"/>", "<mesh scale> z", &["`-0`", "nonzero"][..]),
        ("<mesh filename=\"m.stl\" scale=\"inf 1 1\"/>", "<mesh scale> x", &["not a finite number"][..]),
        ("<mesh filename=\"m.stl\" scale=\"1e200 1 1\"/>", "<mesh scale> x", &["beyond ±1e100"][..]),
        ("<mesh filename=\"m.stl\" scale=\"0.001\"/>", "<mesh scale>", &["three numbers"][..]),
    ] {
        assert_collision_error(&collision_doc("", mesh), 6, field, parts);
    }
}

#[test]
fn bad_collision_origins_are_errors_on_the_origin_line() {
    let ball = "<sphere radius=\"1\"/>";
    for (origin, field, parts) in [
        ("<origin xyz=\"0 0 1e101\"/>", "<origin xyz> z", &["`1e101`", "beyond ±1e100"][..]),
        ("<origin xyz=\"0 NaN 0\"/>", "<origin xyz> y", &["not a finite number"][..]),
        ("<origin xyz=\"0 0 0\" rpy=\"0 0 inf\"/>", "<origin rpy> z", &["not a finite number"][..]),
        ("<origin xyz=\"1 2\"/>", "<origin xyz>", &["three numbers"][..]),
        ("<origin rpy=\"a b c\"/>", "<origin rpy>", &["three numbers"][..]),
    ] {
        assert_collision_error(&collision_doc(origin, ball), 4, field, parts);
    }
    // Large finite angles are fine, as for joints.
    assert!(parse(&collision_doc("<origin rpy=\"1e300 0 0\"/>", ball)).is_ok());
}

#[test]
fn a_long_link_name_or_value_is_cut_in_the_message() {
    let long = "n".repeat(3000);
    let xml = format!(
        "<robot name=\"t\">\n<link name=\"{long}\">\n<collision name=\"{long}\"><geometry><sphere radius=\"{long}\"/></geometry></collision>\n</link>\n</robot>"
    );
    let e = parse(&xml).unwrap_err();
    assert!(matches!(e, UrdfError::Collision { .. }), "{e:?}");
    assert!(e.to_string().len() < 400, "{e}");
    assert!(e.to_string().contains("(3000 bytes)"), "{e}");
}

// ---- attachment and adjacency -------------------------------------------------------------------

/// world ─fixed─ base ─j1─ l1 ─j2─ l2 ─fixed─ tool
///                          └─fixed─ mount ─cam_joint (revolute x, [0.3, 1.2])─ camera
/// world ─side_joint (revolute z, [−1, −0.6])─ side ─sensor_joint (prismatic x, [0.05, 0.5])─ sensor
const TREE: &str = r#"<robot name="tree">
  <link name="world"/> <link name="base"/> <link name="l1"/> <link name="l2"/> <link name="tool"/>
  <link name="mount"/> <link name="camera"/> <link name="side"/> <link name="sensor"/>
  <joint name="base_joint" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.2 -0.1 0.4"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.4" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0 0 0.1"/></joint>
  <joint name="mount_joint" type="fixed"><parent link="l1"/><child link="mount"/>
    <origin xyz="0.05 0.02 0.1" rpy="0 0.5 0"/></joint>
  <joint name="cam_joint" type="revolute"><parent link="mount"/><child link="camera"/>
    <origin xyz="0.03 0 0" rpy="0 0 0.7"/><axis xyz="1 0 0"/><limit lower="0.3" upper="1.2" effort="1" velocity="1"/></joint>
  <joint name="side_joint" type="revolute"><parent link="world"/><child link="side"/>
    <origin xyz="-0.4 0.1 0" rpy="0 0 0.25"/><axis xyz="0 0 1"/><limit lower="-1" upper="-0.6" effort="1" velocity="1"/></joint>
  <joint name="sensor_joint" type="prismatic"><parent link="side"/><child link="sensor"/>
    <origin xyz="0 0 0.2"/><axis xyz="1 0 0"/><limit lower="0.05" upper="0.5" effort="1" velocity="1"/></joint>
</robot>"#;

/// The joint origins of [`TREE`], written again by hand.
fn origins() -> [(&'static str, Isometry3<f64>); 7] {
    [
        ("base_joint", iso([0.1, -0.2, 0.3], [0.2, -0.1, 0.4])),
        ("j1", iso([0.0, 0.0, 0.5], [0.0; 3])),
        ("tool_joint", iso([0.0, 0.0, 0.1], [0.0; 3])),
        ("mount_joint", iso([0.05, 0.02, 0.1], [0.0, 0.5, 0.0])),
        ("cam_joint", iso([0.03, 0.0, 0.0], [0.0, 0.0, 0.7])),
        ("side_joint", iso([-0.4, 0.1, 0.0], [0.0, 0.0, 0.25])),
        ("sensor_joint", iso([0.0, 0.0, 0.2], [0.0; 3])),
    ]
}

fn origin(name: &str) -> Isometry3<f64> {
    origins().into_iter().find(|(n, _)| *n == name).unwrap().1
}

/// The expected attachments on `chain("base", "l2")`, composed by hand. The joints outside the rig
/// are held at 0 clamped into their limits: cam_joint at 0.3 (its range is [0.3, 1.2]),
/// side_joint at −0.6 ([−1, −0.6]), sensor_joint at 0.05 ([0.05, 0.5]).
fn expected_on_chain() -> Vec<(&'static str, &'static str, Isometry3<f64>)> {
    let camera = origin("mount_joint") * origin("cam_joint") * rot(Vector3::x(), 0.3);
    let world = origin("base_joint").inverse();
    let side = world * origin("side_joint") * rot(Vector3::z(), -0.6);
    let sensor = side * origin("sensor_joint") * shift(Vector3::new(0.05, 0.0, 0.0));
    vec![
        ("base", "base", Isometry3::identity()),
        ("l1", "l1", Isometry3::identity()),
        ("l2", "l2", Isometry3::identity()),
        ("tool", "l2", origin("tool_joint")),
        ("mount", "l1", origin("mount_joint")),
        ("camera", "l1", camera),
        ("world", "base", world),
        ("side", "base", side),
        ("sensor", "base", sensor),
    ]
}

#[test]
fn attachment_composes_the_joints_outside_the_rig_held_at_zero_clamped() {
    let urdf = parse(TREE).unwrap();
    let rig = urdf.chain("base", "l2").unwrap();
    assert_eq!(rig.link_count(), 3);
    for (link, to, want) in expected_on_chain() {
        let (id, t) = urdf.attachment(&rig, link).unwrap_or_else(|| panic!("no attachment for {link}"));
        assert_eq!(rig.links()[id.index()].name, to, "{link}");
        assert!(max_diff(&t, &want) < 1e-14, "{link}: {t} vs {want}");
    }
    // The links above the base go to the rig's root.
    assert_eq!(urdf.attachment(&rig, "sensor").unwrap().0, LinkId::ROOT);
    assert_eq!(urdf.attachment(&rig, "no_such_link"), None);
    // Not 0 unclamped: the camera held at 0 would be elsewhere (the test can tell).
    let unclamped = origin("mount_joint") * origin("cam_joint");
    assert!(max_diff(&urdf.attachment(&rig, "camera").unwrap().1, &unclamped) > 0.1);
}

#[test]
fn attachment_agrees_with_forward_kinematics_of_the_whole_tree() {
    // A link's pose on the whole tree, with the joints outside the chain at their held values,
    // is the chain link's pose (in base's frame) times the attachment, times base's pose.
    let urdf = parse(TREE).unwrap();
    let chain = urdf.chain("base", "l2").unwrap();
    let whole = urdf.whole_tree().unwrap();
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let q = config(&mut rng, &chain);
        let mut full = vec![0.0; whole.dof()];
        for (joint, v) in [("j1", q[0]), ("j2", q[1]), ("cam_joint", 0.3), ("side_joint", -0.6), ("sensor_joint", 0.05)]
        {
            full[whole.dof_of(joint).unwrap()] = v;
        }
        let base = pose(&whole, "base", &full);
        for link in urdf.link_names() {
            let (id, t) = urdf.attachment(&chain, link).unwrap();
            let got = base * kinetik_core::kinematics::link_pose(&chain, id, &q).unwrap() * t;
            let want = pose(&whole, link, &full);
            assert!(max_diff(&got, &want) < 1e-12, "{link} at {q:?}: {got} vs {want}");
        }
    }
}

#[test]
fn attachment_on_other_rigs() {
    let urdf = parse(TREE).unwrap();
    // The whole tree: every link is its own attachment.
    let whole = urdf.whole_tree().unwrap();
    for link in urdf.link_names() {
        let (id, t) = urdf.attachment(&whole, link).unwrap();
        assert_eq!((whole.links()[id.index()].name.as_str(), t), (link, Isometry3::identity()));
    }
    // A chain rooted at l1: base is above it, through j1 held at 0 (its range holds 0).
    let upper = urdf.chain("l1", "l2").unwrap();
    let (id, t) = urdf.attachment(&upper, "base").unwrap();
    assert_eq!(id, LinkId::ROOT);
    assert!(max_diff(&t, &origin("j1").inverse()) < 1e-15, "{t}");
    let (id, t) = urdf.attachment(&upper, "world").unwrap();
    assert_eq!(id, LinkId::ROOT);
    assert!(max_diff(&t, &(origin("base_joint") * origin("j1")).inverse()) < 1e-14, "{t}");
    // mount hangs off l1, the root, directly.
    assert_eq!(urdf.attachment(&upper, "mount"), Some((LinkId::ROOT, origin("mount_joint"))));
    // A rig that is not from this URDF: links below none of its links have no attachment.
    let other: Rig = Rig::builder("elsewhere")
        .joint(kinetik_core::JointSpec::new("q", "elsewhere", "tip", kinetik_core::JointKind::revolute(Vector3::z())))
        .build()
        .unwrap();
    assert_eq!(urdf.attachment(&other, "camera"), None);
}

#[test]
fn adjacent_links_share_a_joint() {
    let urdf = parse(TREE).unwrap();
    for (a, b) in
        [("world", "base"), ("base", "l1"), ("l1", "l2"), ("l1", "mount"), ("mount", "camera"), ("world", "side")]
    {
        assert!(urdf.adjacent(a, b), "{a} {b}");
        assert!(urdf.adjacent(b, a), "{b} {a}");
    }
    for (a, b) in [("base", "l2"), ("l2", "mount"), ("world", "sensor"), ("l1", "l1"), ("l1", "nope"), ("nope", "nope")]
    {
        assert!(!urdf.adjacent(a, b), "{a} {b}");
    }
}
