//! Mesh files nobody cleaned: arbitrary bytes as STL or OBJ give vertices or an error, never a
//! panic; the paths a `package://` name is looked for in, in order.

use std::path::{Path, PathBuf};

use kinetik_collision::mesh::{candidates, read_vertices};
use kinetik_core::nalgebra::Vector3;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400), solid in any::<bool>(), obj in any::<bool>()) {
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join(if obj { "m.obj" } else { "m.stl" });
        // Half the cases look like ASCII STL or OBJ, so the parsers go past the first line.
        let mut data = if solid && !obj { b"solid x\nfacet normal 0 0 1\nouter loop\nvertex ".to_vec() } else if solid { b"v ".to_vec() } else { Vec::new() };
        data.extend(bytes);
        std::fs::write(&path, data).unwrap();
        if let Ok(v) = read_vertices(&path, &Vector3::new(1.0, 1.0, 1.0)) {
            prop_assert!(!v.is_empty());
            prop_assert!(v.iter().all(|p| p.iter().all(|x| x.is_finite())));
        }
    }
}

/// A binary STL whose header promises 2³² − 1 triangles but holds one: an error, at once and
/// without allocating for the promise.
#[test]
fn a_lying_triangle_count_is_an_error() {
    let d = tempfile::tempdir().unwrap();
    let mut b = vec![0u8; 80];
    b.extend(u32::MAX.to_le_bytes());
    b.extend([0u8; 50]);
    let p = d.path().join("m.stl");
    std::fs::write(&p, b).unwrap();
    let e = read_vertices(&p, &Vector3::new(1.0, 1.0, 1.0)).unwrap_err();
    assert!(e.contains("truncated"), "{e}");
}

/// `package://PKG/REST` is looked for as DIR/PKG/REST for each --package-path, then for each
/// ROS_PACKAGE_PATH entry, and as DIR/REST where DIR is named PKG; other names as the docs say.
#[test]
fn package_names_resolve_in_order() {
    let pp = [PathBuf::from("/a"), PathBuf::from("/b/pkg")];
    let c = candidates("package://pkg/meshes/m.stl", Path::new("/u"), &pp, Some("/r1::/r2"));
    let want: Vec<PathBuf> = [
        "/a/pkg/meshes/m.stl",
        "/b/pkg/pkg/meshes/m.stl",
        "/b/pkg/meshes/m.stl",
        "/r1/pkg/meshes/m.stl",
        "/r2/pkg/meshes/m.stl",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    assert_eq!(c, want);
    assert_eq!(candidates("m.stl", Path::new("/u"), &pp, None), [PathBuf::from("/u/m.stl")]);
    assert_eq!(candidates("/abs/m.stl", Path::new("/u"), &pp, None), [PathBuf::from("/abs/m.stl")]);
    assert_eq!(candidates("file:///x/m.stl", Path::new("/u"), &pp, None), [PathBuf::from("/x/m.stl")]);
    assert!(candidates("package://pkg/m.stl", Path::new("/u"), &[], None).is_empty());
}

/// A missing mesh's message quotes its whole file name (a real `package://` path is 50–100
/// characters; cut at 48, the file name itself was lost), and every path tried.
#[test]
fn a_missing_mesh_names_its_whole_path() {
    let name = "package://some_robot_description/meshes/arm_v2/collision/forearm_link_simplified.stl";
    let urdf = format!(
        r#"<robot name="r"><link name="base"/><link name="arm"><collision><geometry><mesh filename="{name}"/></geometry></collision></link>
<joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
    );
    let u = kinetik_urdf::parse_str(&urdf, &Default::default()).unwrap();
    let rig = u.chain("base", "arm").unwrap();
    let options =
        kinetik_collision::CollisionOptions { package_paths: vec![PathBuf::from("/nowhere")], ..Default::default() };
    let e = kinetik_collision::CollisionModel::from_urdf(&u, &rig, vec![], &options).unwrap_err().to_string();
    assert!(e.contains(name), "{e}");
    assert!(e.contains("/nowhere/some_robot_description/meshes/arm_v2/collision/forearm_link_simplified.stl"), "{e}");
    assert!(e.contains("link `arm`") && e.contains(":1:"), "{e}");
}
