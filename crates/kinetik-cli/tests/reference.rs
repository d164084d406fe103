//! `kinetik fk`, `joints` and `rigs` against references that share nothing with the code: the
//! Franka DH table multiplied out by hand, the core's pure-Python DH table
//! (`kinetik-core/tests/data/fk_arms.csv`), and the URDF description of the same robot.

// Matrices and vectors read best with index loops.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{Csv, Pose, fk_arms_csv, kinetik_ok, random_configs, urdf_data, write_configs};

fn fk(args: &[&str], configs: &[Vec<f64>]) -> Vec<Pose> {
    let dir = tempfile::tempdir().unwrap();
    let (inp, out) = (dir.path().join("q.csv"), dir.path().join("fk.csv"));
    write_configs(&inp, configs);
    let mut a = vec!["fk"];
    a.extend_from_slice(args);
    a.extend(["--configs", inp.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    kinetik_ok(&a);
    let t = Csv::read(&out);
    assert_eq!(t.header, ["x", "y", "z", "qw", "qx", "qy", "qz"]);
    assert_eq!(t.rows.len(), configs.len(), "one output row per input row");
    t.poses()
}

#[test]
fn panda_zero_pose_flange_by_hand() {
    // Franka's modified DH table at q = 0: the z offsets 0.333 + 0.316 + 0.384 go up, then
    // joint 6's frame turns the chain so a7 = 0.088 runs along +x and the flange's
    // d = 0.107 points down: flange at (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107) = (0.088, 0, 0.926),
    // z axis down, x axis along +x: the rotation RotX(pi).
    let pose = fk(&["--rig", "panda"], &[vec![0.0; 7]])[0];
    let want = [0.088, 0.0, 0.926];
    for i in 0..3 {
        assert!((pose.p[i] - want[i]).abs() < 1e-12, "flange {:?}, expected {want:?}", pose.p);
    }
    let norm: f64 = pose.q.iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!((norm - 1.0).abs() < 1e-12, "unit quaternion: {:?}", pose.q);
    // RotX(pi) is the quaternion ±(0, 1, 0, 0).
    let rotx_pi = Pose { p: want, q: [0.0, 1.0, 0.0, 0.0] };
    assert!(pose.angle(&rotx_pi) < 1e-9, "orientation {:?}", pose.q);
}

#[test]
fn fk_matches_the_python_dh_reference() {
    let table = Csv::read(&fk_arms_csv());
    let rig_col = table.col("rig");
    let mut checked = 0;
    for (rig, n, pick) in [("panda", 7, [0usize, 2, 3, 8, 30]), ("ur5", 6, [0, 1, 3, 5, 20])] {
        let rows: Vec<&Vec<String>> = table.rows.iter().filter(|r| r[rig_col] == rig).collect();
        let rows: Vec<&Vec<String>> = pick.iter().map(|&i| rows[i]).collect();
        let num = |r: &Vec<String>, c: &str| r[table.col(c)].parse::<f64>().unwrap();
        let configs: Vec<Vec<f64>> = rows.iter().map(|r| (0..n).map(|j| num(r, &format!("q{j}"))).collect()).collect();
        let got = fk(&["--rig", rig], &configs);
        for (r, g) in rows.iter().zip(&got) {
            let p = [num(r, "x"), num(r, "y"), num(r, "z")];
            for i in 0..3 {
                assert!((g.p[i] - p[i]).abs() < 1e-9, "{rig} {configs:?}: position {:?} vs {p:?}", g.p);
            }
            let m = g.matrix();
            for i in 0..3 {
                for j in 0..3 {
                    let want = num(r, &format!("r{i}{j}"));
                    assert!((m[i][j] - want).abs() < 1e-9, "{rig}: R[{i}][{j}] = {} vs {want}", m[i][j]);
                }
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 10);
}

#[test]
fn urdf_joints_in_column_order() {
    let urdf = urdf_data("panda.urdf");
    let out = kinetik_ok(["joints", "--format", "csv", "--urdf", urdf.to_str().unwrap(), "--tip", "panda_link8"]);
    let want: Vec<String> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    assert_eq!(common::joint_names(&out), want);
    // Types, limits with units and links (the Franka limits the URDF's comment cites; joint 4
    // bends one way only).
    let row4 = out.lines().nth(4).unwrap();
    assert_eq!(row4, "q3,panda_joint4,revolute,-3.0718,-0.0698,rad,panda_link3,panda_link4");
    // The table for reading: a header and one aligned row a joint.
    let table = kinetik_ok(["joints", "--urdf", urdf.to_str().unwrap(), "--tip", "panda_link8"]);
    assert!(table.lines().next().unwrap().starts_with("column  name"), "{table}");
    assert!(table.contains("panda_link3 → panda_link4"), "{table}");
}

#[test]
fn urdf_fk_equals_dh_fk() {
    let rig = kinetik::rigs::panda();
    let configs = random_configs(&rig, 8, 41, 0.0);
    let urdf = urdf_data("panda.urdf");
    let a = fk(&["--urdf", urdf.to_str().unwrap(), "--tip", "panda_link8"], &configs);
    let b = fk(&["--rig", "panda"], &configs);
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!(x.distance(y) < 1e-9, "row {i}: URDF {:?} vs DH {:?}", x.p, y.p);
        assert!(x.angle(y) < 1e-7, "row {i}: URDF {:?} vs DH {:?}", x.q, y.q);
        let (mx, my) = (x.matrix(), y.matrix());
        for r in 0..3 {
            for c in 0..3 {
                assert!((mx[r][c] - my[r][c]).abs() < 1e-9, "row {i}: R[{r}][{c}]");
            }
        }
    }
    // With an explicit base (the URDF's root link) nothing changes.
    let c = fk(&["--urdf", urdf.to_str().unwrap(), "--tip", "panda_link8", "--base", "panda_link0"], &configs);
    for (x, y) in c.iter().zip(&b) {
        assert!(x.distance(y) < 1e-9);
    }
}

/// Hamilton product of quaternions (w, x, y, z).
fn qmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

#[test]
fn urdf_chain_from_a_base_link() {
    // The chain panda_link2 -> panda_link8 has joints 3..7, and its tip pose is the full chain's
    // tip pose seen from panda_link2's frame: T2^-1 T8, both from the root.
    let urdf = urdf_data("panda.urdf");
    let u = urdf.to_str().unwrap();
    let out = kinetik_ok(["joints", "--format", "csv", "--urdf", u, "--base", "panda_link2", "--tip", "panda_link8"]);
    let want: Vec<String> = (3..=7).map(|i| format!("panda_joint{i}")).collect();
    assert_eq!(common::joint_names(&out), want);

    let full = random_configs(&kinetik::rigs::panda(), 5, 43, 0.0);
    let t8 = fk(&["--urdf", u, "--tip", "panda_link8"], &full);
    let t2 = fk(&["--urdf", u, "--tip", "panda_link2"], &full.iter().map(|q| q[..2].to_vec()).collect::<Vec<_>>());
    let rel = fk(
        &["--urdf", u, "--base", "panda_link2", "--tip", "panda_link8"],
        &full.iter().map(|q| q[2..].to_vec()).collect::<Vec<_>>(),
    );
    for i in 0..full.len() {
        let m = t2[i].matrix();
        let d: Vec<f64> = (0..3).map(|k| t8[i].p[k] - t2[i].p[k]).collect();
        // R2^T d
        let p: Vec<f64> = (0..3).map(|c| (0..3).map(|r| m[r][c] * d[r]).sum()).collect();
        let [w, x, y, z] = t2[i].q;
        let want = Pose { p: [p[0], p[1], p[2]], q: qmul([w, -x, -y, -z], t8[i].q) };
        assert!(rel[i].distance(&want) < 1e-9, "row {i}: {:?} vs {:?}", rel[i].p, want.p);
        assert!(rel[i].angle(&want) < 1e-7, "row {i}: {:?} vs {:?}", rel[i].q, want.q);
    }
}

#[test]
fn rigs_lists_the_builtins_with_their_dof() {
    let out = kinetik_ok(["rigs"]);
    for (name, dof) in [("two-limb", 2), ("panda", 7), ("ur5", 6), ("humanoid", 29)] {
        let line = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("`{name}` not listed:\n{out}"));
        let fields: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(fields.get(1).copied(), Some(dof.to_string().as_str()), "{name}'s DOF in `{line}`");
        let links: usize = fields.get(2).and_then(|s| s.parse().ok()).unwrap_or_else(|| panic!("links in `{line}`"));
        assert!(links > dof, "{name}: {links} links for {dof} joints");
    }
    // And the joints command agrees with the DOF.
    for (name, dof) in [("two-limb", 2), ("panda", 7), ("ur5", 6), ("humanoid", 29)] {
        assert_eq!(
            common::joint_names(&kinetik_ok(["joints", "--format", "csv", "--rig", name])).len(),
            dof,
            "joints --rig {name}"
        );
    }
}
