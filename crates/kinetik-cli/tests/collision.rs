//! `kinetik solve --obstacles … --self-collision` and `kinetik distance` (issue 17's CLI
//! contract) on kinetik-collision's test arm, and every bad-input path of the collision flags.
//!
//! The geometry itself is checked against parry3d in kinetik-collision's tests; here the
//! reference for `min_dist` is `kinetik distance` run on the solutions `solve` wrote (the same
//! number by two code paths: the report's slack and the model's own search), and success rows
//! must have `min_dist ≥ 0`.

mod common;

use std::path::{Path, PathBuf};

use common::{kinetik, kinetik_ok};

fn arm() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinetik-collision/tests/data/arm")
}

fn s(p: &Path) -> String {
    p.to_str().unwrap().to_owned()
}

/// A shelf (boards, sides, back) and the floor: the README's example scene, which
/// kinetik-collision's tests/arm.rs and the Python tests read too.
fn scene() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shelf.csv")).unwrap()
}

fn base_args(d: &Path) -> Vec<String> {
    let a = arm();
    vec![
        "--urdf".into(),
        s(&a.join("arm.urdf")),
        "--base".into(),
        "base_link".into(),
        "--tip".into(),
        "tool0".into(),
        "--package-path".into(),
        s(&a),
        "--obstacles".into(),
        s(&d.join("scene.csv")),
    ]
}

fn read(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path).unwrap().lines().map(|l| l.split(',').map(String::from).collect()).collect()
}

/// Configurations that reach into the shelf's compartments (3 of 200 000 seeded uniform samples,
/// chosen as the clearest by an earlier capsule fit; with the current fit the first overlaps a
/// board by 5.8 mm, so a collision-free solution is not guaranteed for every row).
const REACH: &str = "q0,q1,q2,q3,q4,q5
-2.8429671144184208,4.441707817658166,-1.3252267029230074,-3.1220969403547483,-5.211277487766433,2.553420867556346
-6.076366932896873,5.100360819147491,1.1409279921796873,-0.1129651635043123,1.0798745163578012,-0.9040704733595097
-0.48533278162506566,-0.9775053789509611,0.8683770928713201,-0.09968946421436176,5.563091280829537,4.355411069222175
";

#[test]
fn solve_writes_min_dist_and_distance_agrees() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("scene.csv"), scene()).unwrap();
    std::fs::write(d.path().join("q.csv"), REACH).unwrap();
    let a = arm();
    kinetik_ok([
        "fk",
        "--urdf",
        &s(&a.join("arm.urdf")),
        "--base",
        "base_link",
        "--tip",
        "tool0",
        "--configs",
        &s(&d.path().join("q.csv")),
        "--out",
        &s(&d.path().join("t.csv")),
    ]);
    let mut args = vec!["solve".to_owned()];
    args.extend(base_args(d.path()));
    args.extend(
        [
            "--self-collision",
            "--srdf",
            &s(&a.join("arm.srdf")),
            "--targets",
            &s(&d.path().join("t.csv")),
            "--out",
            &s(&d.path().join("o.csv")),
        ]
        .map(String::from),
    );
    kinetik_ok(&args);
    let rows = read(&d.path().join("o.csv"));
    let h = &rows[0];
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    assert_eq!(col("min_dist") + 1, col("q0"), "min_dist comes just before q0: {h:?}");
    // The solutions, as a configs file for `distance`.
    // The success floor is kinetik-collision's test; of these three one is solved (seeded, so
    // always the same one): here a success has no overlap, and `distance` agrees with every row.
    let mut qs = String::from("q0,q1,q2,q3,q4,q5\n");
    let succeeded = rows[1..].iter().filter(|r| r[col("success")] == "1").count();
    assert!(succeeded >= 1, "{rows:?}");
    for r in &rows[1..] {
        let m: f64 = r[col("min_dist")].parse().unwrap();
        assert!(r[col("success")] == "0" || m >= 0.0, "{r:?}");
        qs.push_str(&r[col("q0")..].join(","));
        qs.push('\n');
    }
    std::fs::write(d.path().join("sol.csv"), qs).unwrap();
    let mut args = vec!["distance".to_owned()];
    args.extend(base_args(d.path()));
    args.extend(
        [
            "--self-collision",
            "--srdf",
            &s(&a.join("arm.srdf")),
            "--configs",
            &s(&d.path().join("sol.csv")),
            "--out",
            &s(&d.path().join("d.csv")),
        ]
        .map(String::from),
    );
    kinetik_ok(&args);
    let dist = read(&d.path().join("d.csv"));
    assert_eq!(dist[0], ["min_dist", "link_a", "link_b"]);
    for (r, o) in dist[1..].iter().zip(&rows[1..]) {
        let (a, b): (f64, f64) = (r[0].parse().unwrap(), o[col("min_dist")].parse().unwrap());
        assert_eq!(a, b, "distance and solve disagree: {r:?}");
        assert!(r[1].ends_with("_link") && (r[2].ends_with("_link") || r[2].starts_with("obstacle ")), "{r:?}");
    }
}

/// Exit 2 and one line holding every needle.
fn fails(args: &[String], needles: &[&str]) {
    let out = kinetik(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from {err}");
    }
}

fn solve_args(d: &Path, scene: &str, extra: &[&str]) -> Vec<String> {
    std::fs::write(d.join("scene.csv"), scene).unwrap();
    std::fs::write(d.join("t.csv"), "x,y,z,qw,qx,qy,qz\n0.4,0,0.3,1,0,0,0\n").unwrap();
    let mut args = vec!["solve".to_owned()];
    args.extend(base_args(d));
    args.extend(["--targets", &s(&d.join("t.csv")), "--out", &s(&d.join("o.csv"))].map(String::from));
    args.extend(extra.iter().map(|x| x.to_string()));
    args
}

/// Bad scene rows name file:line:column and the field; nothing is written.
#[test]
fn bad_scene_rows_name_file_line_and_column() {
    let d = tempfile::tempdir().unwrap();
    let h = "shape,x,y,z,qw,qx,qy,qz,sx,sy,sz\n";
    let cases: [(&str, &[&str]); 7] = [
        (
            "sphere,0,0,0,1,0,0,0,0.1,0,0\ncone,0,0,0,1,0,0,0,1,1,1\n",
            &["scene.csv:3:1:", "unknown shape `cone`", "sphere, box"],
        ),
        ("box,0,0,x,1,0,0,0,1,1,1\n", &["scene.csv:2:4:", "column `z`", "`x` is not a number"]),
        ("box,0,0,0,0,0,0,0,1,1,1\n", &["scene.csv:2:5:", "quaternion"]),
        ("sphere,0,0,0,1,0,0,0,-1,0,0\n", &["scene.csv:2:9:", "sx", "radius", "> 0"]),
        ("box,0,0,0,1,0,0,0,1,0,1\n", &["scene.csv:2:10:", "sy"]),
        ("box,0,0,1e300,1,0,0,0,1,1,1\n", &["scene.csv:2:4:", "beyond"]),
        ("sphere,0,0,0,1,0,0,0,inf,0,0\n", &["scene.csv:2:9:", "finite"]),
    ];
    for (rows, needles) in cases {
        let args = solve_args(d.path(), &format!("{h}{rows}"), &[]);
        fails(&args, needles);
        assert!(!d.path().join("o.csv").exists());
    }
    fails(&solve_args(d.path(), "shape,x,y,z\nbox,0,0,0\n", &[]), &["scene.csv:1:", "missing column `qw`"]);
}

/// Mesh, SRDF and flag errors: each names what is wrong and where.
#[test]
fn bad_collision_inputs_are_typed_errors() {
    let d = tempfile::tempdir().unwrap();
    let scene = format!("{}\nsphere,2,2,2,1,0,0,0,0.1,0,0\n", "shape,x,y,z,qw,qx,qy,qz,sx,sy,sz");
    // A package that cannot be resolved: the URDF line and the paths tried.
    let mut args = solve_args(d.path(), &scene, &[]);
    let i = args.iter().position(|a| a == "--package-path").unwrap();
    args[i + 1] = s(d.path());
    fails(
        &args,
        &["arm.urdf:", "link `base_link`", "package://kinetik_test_arm/meshes/base.stl", "not found", &s(d.path())],
    );

    // Meshes that exist but are not meshes: a copy of the arm with one mesh replaced.
    let copy = d.path().join("arm");
    std::fs::create_dir_all(copy.join("kinetik_test_arm/meshes")).unwrap();
    for e in std::fs::read_dir(arm().join("kinetik_test_arm/meshes")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), copy.join("kinetik_test_arm/meshes").join(e.file_name())).unwrap();
    }
    let urdf = std::fs::read_to_string(arm().join("arm.urdf")).unwrap();
    std::fs::write(copy.join("arm.urdf"), &urdf).unwrap();
    let with_copy = |args: &mut Vec<String>| {
        let i = args.iter().position(|a| a == "--urdf").unwrap();
        args[i + 1] = s(&copy.join("arm.urdf"));
        let i = args.iter().position(|a| a == "--package-path").unwrap();
        args[i + 1] = s(&copy);
    };
    let bad = copy.join("kinetik_test_arm/meshes/shoulder.stl");
    std::fs::write(&bad, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n").unwrap();
    let mut args = solve_args(d.path(), &scene, &[]);
    with_copy(&mut args);
    fails(&args, &["link `shoulder_link`", "shoulder.stl", "STL"]);
    // A binary STL that promises more triangles than it holds.
    let mut truncated = vec![0u8; 80];
    truncated.extend(1000u32.to_le_bytes());
    truncated.extend([0u8; 60]);
    std::fs::write(&bad, truncated).unwrap();
    fails(&args, &["link `shoulder_link`", "triangle", "truncated"]);
    // A NaN vertex.
    let mut nan = vec![0u8; 80];
    nan.extend(1u32.to_le_bytes());
    let mut tri = vec![0u8; 50];
    tri[12..16].copy_from_slice(&f32::NAN.to_le_bytes());
    nan.extend(tri);
    std::fs::write(&bad, nan).unwrap();
    fails(&args, &["link `shoulder_link`", "finite"]);
    // An unsupported format.
    std::fs::write(copy.join("arm.urdf"), urdf.replace("meshes/shoulder.stl", "meshes/shoulder.dae")).unwrap();
    std::fs::write(copy.join("kinetik_test_arm/meshes/shoulder.dae"), "<COLLADA/>").unwrap();
    fails(&args, &["shoulder.dae", "convert it to STL"]);

    // An SRDF naming a link the URDF lacks.
    std::fs::write(
        d.path().join("x.srdf"),
        "<robot name=\"r\">\n<disable_collisions link1=\"base_link\" link2=\"nope\"/>\n</robot>\n",
    )
    .unwrap();
    let x = s(&d.path().join("x.srdf"));
    fails(&solve_args(d.path(), &scene, &["--self-collision", "--srdf", &x]), &["x.srdf", "nope", "line 2"]);
    // Flags that need collision checking, or a URDF.
    let mut plain = solve_args(d.path(), &scene, &["--srdf", &x]);
    let i = plain.iter().position(|a| a == "--obstacles").unwrap();
    plain.drain(i..i + 2);
    fails(&plain, &["--srdf and --package-path work with --obstacles or --self-collision"]);
    fails(&solve_args(d.path(), &scene, &["--margin", "-1"]), &["--margin", "-1"]);
    let builtin: Vec<String> = [
        "solve",
        "--rig",
        "ur5",
        "--targets",
        &s(&d.path().join("t.csv")),
        "--out",
        &s(&d.path().join("o.csv")),
        "--obstacles",
        &s(&d.path().join("scene.csv")),
    ]
    .map(String::from)
    .to_vec();
    fails(&builtin, &["needs the robot's geometry", "--urdf"]);
    assert!(!d.path().join("o.csv").exists(), "no output on any error");
}

/// `--out` may not name the scene or the SRDF (the issue-12 rule covers the new inputs).
#[test]
fn out_may_not_name_the_scene() {
    let d = tempfile::tempdir().unwrap();
    let scene = "shape,x,y,z,qw,qx,qy,qz,sx,sy,sz\nsphere,2,2,2,1,0,0,0,0.1,0,0\n";
    let mut args = solve_args(d.path(), scene, &[]);
    let i = args.iter().position(|a| a == "--out").unwrap();
    args[i + 1] = s(&d.path().join("scene.csv"));
    fails(&args, &["--obstacles"]);
    assert_eq!(std::fs::read_to_string(d.path().join("scene.csv")).unwrap(), scene);
}

/// Caps: a scene of more than 10 000 rows and a URDF of more than 1000 collision elements are
/// typed errors, found before the work.
#[test]
fn scene_and_geometry_sizes_are_capped() {
    let d = tempfile::tempdir().unwrap();
    let mut scene = String::from("shape,x,y,z,qw,qx,qy,qz,sx,sy,sz\n");
    for i in 0..10_001 {
        scene.push_str(&format!("sphere,{},5,5,1,0,0,0,0.1,0,0\n", i as f64 * 0.001));
    }
    fails(&solve_args(d.path(), &scene, &[]), &["scene.csv", "more than 10000 obstacle rows"]);
    // 1001 spheres on one link of a one-joint arm.
    let mut urdf = String::from("<robot name=\"r\"><link name=\"base\"/><link name=\"arm\">");
    for _ in 0..1001 {
        urdf.push_str("<collision><geometry><sphere radius=\"0.01\"/></geometry></collision>");
    }
    urdf.push_str("</link><joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>");
    urdf.push_str("<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>");
    std::fs::write(d.path().join("big.urdf"), urdf).unwrap();
    std::fs::write(d.path().join("s.csv"), "shape,x,y,z,qw,qx,qy,qz,sx,sy,sz\nsphere,2,2,2,1,0,0,0,0.1,0,0\n").unwrap();
    std::fs::write(d.path().join("t.csv"), "x,y,z\n0,0,0\n").unwrap();
    let args: Vec<String> = [
        "solve",
        "--urdf",
        &s(&d.path().join("big.urdf")),
        "--tip",
        "arm",
        "--goal",
        "position",
        "--targets",
        &s(&d.path().join("t.csv")),
        "--out",
        &s(&d.path().join("o.csv")),
        "--obstacles",
        &s(&d.path().join("s.csv")),
    ]
    .map(String::from)
    .to_vec();
    fails(&args, &["big.urdf", "1001 <collision> elements", "1000"]);
}

/// With collision flags the restart cap defaults to `DEFAULT_MAX_RESTARTS_REQUIRED` (100), the
/// measured cap for cluttered scenes (docs/collision.md, "Speed"); without them to the library's
/// 50; `--restarts` overrides both. `compare` prints the cap it ran with.
#[test]
fn the_restart_cap_is_larger_with_collision_flags() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("scene.csv"), scene()).unwrap();
    let plots = s(&d.path().join("plots"));
    let a = arm();
    let urdf = s(&a.join("arm.urdf"));
    let run = |extra: &[&str]| {
        let mut args: Vec<String> = ["compare", "--urdf", &urdf, "--tip", "tool0", "--count", "2", "--solvers", "lm"]
            .iter()
            .map(|x| x.to_string())
            .collect();
        args.extend(["--plot".to_string(), plots.clone()]);
        args.extend(extra.iter().map(|x| x.to_string()));
        kinetik_ok(&args)
    };
    let scene = s(&d.path().join("scene.csv"));
    let package = s(&a);
    let with = ["--package-path", package.as_str(), "--obstacles", scene.as_str()];
    assert!(run(&with).contains(", 100 restarts;"), "{}", run(&with));
    assert!(run(&[]).contains(", 50 restarts;"));
    let mut seven = with.to_vec();
    seven.extend(["--restarts", "7"]);
    assert!(run(&seven).contains(", 7 restarts;"));
}
