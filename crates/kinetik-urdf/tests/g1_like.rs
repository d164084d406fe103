//! The Unitree-G1-like humanoid (tests/data/g1_like.urdf, written by tests/data/make_g1_like.py
//! from its table of Unitree's G1 29-DOF description; see the script's header).
//!
//! The reference FK here is independent of kinetik's URDF parser (and urdf-rs) and of kinetik's
//! kinematics: it reads the script's JOINTS and ADDED rows as text, builds each origin from its
//! xyz and rpy with its own `Rz(yaw) Ry(pitch) Rx(roll)` as plain 4×4 arrays, and multiplies the
//! chain from `pelvis` to each goal frame itself. Only the joint values are matched by name.

mod common;

use std::collections::HashMap;

use common::{Rng, config, data};
use kinetik::{Problem, Solver, SolverConfig, SolverKind};
use kinetik_core::nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use kinetik_core::{Goal, Rig, kinematics};
use kinetik_urdf::{LoadOptions, Urdf, load_file};

/// The four goal frames issue 14's humanoid benchmark puts pose goals on.
const TIPS: [&str; 4] = ["left_hand_point", "right_hand_point", "left_sole", "right_sole"];

/// Success tolerances of the default-solve test (as in the workspace's defaults tests).
const POS_TOL: f64 = 1e-4;
const ROT_TOL: f64 = 1e-3;

type M4 = [[f64; 4]; 4];

const I4: M4 = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// The URDF origin: translation `xyz`, rotation `Rz(y) Ry(p) Rx(r)` (fixed-axis roll, pitch, yaw).
fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> M4 {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, xyz[0]],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, xyz[1]],
        [-sp, cp * sr, cp * cr, xyz[2]],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// A rotation by `t` about the unit axis `a` (Rodrigues).
fn about(a: [f64; 3], t: f64) -> M4 {
    let (s, c) = t.sin_cos();
    let v = 1.0 - c;
    let [x, y, z] = a;
    [
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s, 0.0],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s, 0.0],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// One row of the script's table.
struct Row {
    name: String,
    revolute: bool,
    parent: String,
    child: String,
    origin: M4,
    axis: [f64; 3],
    limits: (f64, f64),
}

fn three(s: &str) -> [f64; 3] {
    let v: Vec<f64> = s.split_whitespace().map(|x| x.parse().unwrap()).collect();
    v.try_into().unwrap()
}

/// The JOINTS and ADDED rows of make_g1_like.py: lines `("name", "type", ...),` of eleven
/// double-quoted fields.
fn table() -> Vec<Row> {
    let rows = rows_of("make_g1_like.py");
    assert_eq!(rows.len(), 42, "38 source joints and 4 added ones, and no other line of that shape");
    rows
}

/// The rows of make_g1_dex3_like.py's G1 with Dex3-1 hands: make_g1_like.py's, with the HANDS
/// rows of make_g1_dex3_like.py in place of the two palm joints and added after them.
fn dex3_table() -> Vec<Row> {
    let hands = rows_of("make_g1_dex3_like.py");
    assert_eq!(hands.len(), 16, "2 palm joints and 14 finger joints, and no other line of that shape");
    let mut rows: Vec<Row> = table().into_iter().filter(|r| !hands.iter().any(|h| h.name == r.name)).collect();
    assert_eq!(rows.len(), 40, "the two palm joints are replaced");
    rows.extend(hands);
    rows
}

/// Every line `("name", "type", ...),` of eleven double-quoted fields in a script next to the data.
fn rows_of(file: &str) -> Vec<Row> {
    let script = std::fs::read_to_string(data(file)).unwrap();
    script
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("(\"") && l.ends_with("),"))
        .map(|l| {
            let f: Vec<&str> = l.split('"').skip(1).step_by(2).collect();
            assert_eq!(f.len(), 11, "{l}");
            let revolute = f[1] == "revolute";
            assert!(revolute || f[1] == "fixed", "{l}");
            Row {
                name: f[0].to_owned(),
                revolute,
                parent: f[2].to_owned(),
                child: f[3].to_owned(),
                origin: origin(three(f[4]), three(f[5])),
                axis: if revolute { three(f[6]) } else { [0.0; 3] },
                limits: if revolute { (f[7].parse().unwrap(), f[8].parse().unwrap()) } else { (0.0, 0.0) },
            }
        })
        .collect()
}

/// Pose of `link` at the joint values `q` (by joint name), multiplied from `pelvis` down.
fn reference_pose(rows: &[Row], link: &str, q: &HashMap<&str, f64>) -> M4 {
    let by_child: HashMap<&str, &Row> = rows.iter().map(|r| (r.child.as_str(), r)).collect();
    let mut path = Vec::new();
    let mut cur = link;
    while cur != "pelvis" {
        let r = by_child[cur];
        path.push(r);
        cur = &r.parent;
    }
    path.iter().rev().fold(I4, |t, r| {
        let t = mul(&t, &r.origin);
        if r.revolute { mul(&t, &about(r.axis, q[r.name.as_str()])) } else { t }
    })
}

fn to_isometry(t: &M4) -> Isometry3<f64> {
    let r = Matrix3::from_fn(|i, j| t[i][j]);
    Isometry3::from_parts(
        Translation3::new(t[0][3], t[1][3], t[2][3]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    )
}

fn g1() -> Urdf {
    load_file(data("g1_like.urdf"), &LoadOptions::default()).unwrap()
}

fn rig() -> Rig {
    g1().chains("pelvis", &TIPS).unwrap()
}

/// Joint values by name for the rig's θ.
fn named<'a>(rig: &'a Rig, q: &[f64]) -> HashMap<&'a str, f64> {
    rig.dof_names().zip(q.iter().copied()).collect()
}

#[test]
fn the_file_is_the_scripts_table() {
    // Names resolve, in the file's order, and each movable joint's limits are the table's.
    let urdf = g1();
    let rows = table();
    assert_eq!(urdf.root_link(), "pelvis");
    assert_eq!(urdf.joint_names().collect::<Vec<_>>(), rows.iter().map(|r| r.name.as_str()).collect::<Vec<_>>());
    assert_eq!(urdf.link_names().count(), 43);
    let rig = urdf.whole_tree().unwrap();
    assert_eq!((rig.dof(), rig.link_count()), (29, 43));
    let movable: Vec<&Row> = rows.iter().filter(|r| r.revolute).collect();
    assert_eq!(rig.dof_names().collect::<Vec<_>>(), movable.iter().map(|r| r.name.as_str()).collect::<Vec<_>>());
    for (l, r) in rig.limits().iter().zip(&movable) {
        assert_eq!((l.lower, l.upper), r.limits, "{}", r.name);
    }
    for r in &rows {
        rig.link_id(&r.child).unwrap();
    }
}

#[test]
fn the_goal_chains_from_the_pelvis_have_the_expected_dofs() {
    let urdf = g1();
    // Each leg 6; each arm 7 below the waist's 3.
    for (tip, dof) in [("left_sole", 6), ("right_sole", 6), ("left_hand_point", 10), ("right_hand_point", 10)] {
        assert_eq!(urdf.chain("pelvis", tip).unwrap().dof(), dof, "{tip}");
    }
    let rig = rig();
    assert_eq!(rig.dof(), 29, "all 29 movable joints of the G1 are on the four goal chains");
    for tip in TIPS.iter().chain(&["torso_link", "pelvis"]) {
        rig.link_id(tip).unwrap();
    }
    // Frames off the goal chains are not in the 4-goal rig, but are in the file's tree.
    for off in ["d435_link", "head_link", "left_rubber_hand", "pelvis_contour_link"] {
        assert!(rig.link_id(off).is_err(), "{off}");
    }
    assert!(g1().chain("pelvis", "d435_link").is_ok());
    // The hand points sit on the source's rubber-hand frames.
    let hands = g1().chains("pelvis", &["left_hand_point", "left_rubber_hand"]).unwrap();
    let qh = vec![0.3; hands.dof()];
    let (a, b) = (common::pose(&hands, "left_hand_point", &qh), common::pose(&hands, "left_rubber_hand", &qh));
    assert!(common::max_diff(&a, &b) < 1e-15);
}

#[test]
fn kinetik_fk_matches_the_independent_reference_at_the_goal_frames() {
    fk_matches_the_reference(&table(), &rig(), &TIPS, 1401);
}

/// kinetik's FK at `tips` against the rows multiplied out, to 1e-12 per entry, at the zero pose
/// and 199 seeded configurations within the limits.
fn fk_matches_the_reference(rows: &[Row], rig: &Rig, tips: &[&str], seed: u64) {
    let mut rng = Rng::new(seed);
    for k in 0..200 {
        let q = if k == 0 { vec![0.0; rig.dof()] } else { config(&mut rng, rig) };
        let by_name = named(rig, &q);
        for &tip in tips {
            let want = reference_pose(rows, tip, &by_name);
            let got = kinematics::link_pose(rig, rig.link_id(tip).unwrap(), &q).unwrap().to_homogeneous();
            let diff = (0..4).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| (got[(i, j)] - want[i][j]).abs());
            let diff = diff.fold(0.0, f64::max);
            assert!(diff < 1e-12, "configuration {k}, {tip}: {diff:e} off the reference");
        }
    }
}

#[test]
fn the_zero_pose_stands_upright_and_nearly_mirrored() {
    // A transcription check against the source's shape: at the zero pose the soles are 0.787 m
    // below the pelvis and flat, and left and right mirror each other in y to the source's own
    // small asymmetries (shoulder y 0.10022 against 0.10021: 1e-5 m, and the shoulder roll's rpy
    // not quite undoing the pitch link's: ~6e-5 rad over the arm).
    let rows = table();
    let rig = rig();
    let q = named(&rig, &vec![0.0; rig.dof()]);
    let p = |tip: &str| reference_pose(&rows, tip, &q);
    for (l, r) in [("left_sole", "right_sole"), ("left_hand_point", "right_hand_point")] {
        let (a, b) = (p(l), p(r));
        let mirror = (a[0][3] - b[0][3]).abs() + (a[1][3] + b[1][3]).abs() + (a[2][3] - b[2][3]).abs();
        assert!(mirror < 1e-4, "{l}/{r}: {mirror}");
    }
    let sole = p("left_sole");
    assert!((sole[2][3] + 0.7869).abs() < 1e-4, "sole height {}", sole[2][3]);
    assert!((sole[2][2] - 1.0).abs() < 1e-12, "the sole is flat at the zero pose");
}

/// Reference poses of the four goal frames.
fn reference_goals(rows: &[Row], rig: &Rig, q: &[f64]) -> Vec<Isometry3<f64>> {
    let q = named(rig, q);
    TIPS.iter().map(|t| to_isometry(&reference_pose(rows, t, &q))).collect()
}

/// Issue 14's humanoid: 4 pose goals (hands and soles), default LM through `SolverKind` with the
/// default restarts, cold from the zero pose (legs straight, the knees 0.087 rad inside their
/// lower limit; forearms forward, elbows bent 90°). Targets are the reference FK of seeded
/// configurations within the limits; success is checked by the reference FK, and a report that
/// says "met" when the reference disagrees fails the test. Measured with the defaults on
/// 2026-12-17: 262 of these 300 (87.3 %) and 1739 of 2000 with the same seed (87.0 %) with
/// whole-body restarts, where most misses were one foot or the two hands in a local minimum
/// (0.8 mm to 0.19 m off) after all 50 restarts; with limb-wise restarts (two in three keep the
/// limbs the best attempt met) 290 of 300 (96.7 %) and 1958 of 2000 (97.9 %), no false success.
/// The floor, 286 (95.3 %), is 1.3 points below. These targets span the G1's full joint ranges
/// (hips and shoulders over 5-6 rad) and each leg is an exactly determined 6-DOF pose chain
/// whose ankle roll has only ±0.26 rad.
#[test]
fn defaults_solve_the_g1_like_urdf_cold_from_the_zero_pose() {
    let rows = table();
    let rig = rig();
    let zero = rig.zero_pose();
    let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let mut rng = Rng::new(1402);
    let (mut ok, trials) = (0, TRIALS);
    for _ in 0..trials {
        let q = config(&mut rng, &rig);
        let targets = reference_goals(&rows, &rig, &q);
        let mut p = Problem::new(rig.clone());
        for (tip, t) in TIPS.iter().zip(&targets) {
            p.add_goal(Goal::pose(rig.link_id(tip).unwrap(), *t)).unwrap();
        }
        let r = s.solve(&p, &zero).unwrap();
        let met = reference_goals(&rows, &rig, &r.q).iter().zip(&targets).all(|(x, t)| {
            (x.translation.vector - t.translation.vector).norm() <= POS_TOL
                && x.rotation.angle_to(&t.rotation) <= ROT_TOL
        }) && p.bounds().contains(&r.q, 0.0);
        assert!(met || !r.goals_met(POS_TOL, ROT_TOL), "a false success: {}", r.brief());
        ok += usize::from(met);
    }
    assert!(ok >= FLOOR, "{ok}/{trials}");
}

const TRIALS: usize = 300;
const FLOOR: usize = 286;

/// The goal frames of the 33-joint humanoid (g1_dex3_like.urdf): the index fingers' distal links
/// and the soles.
const DEX3_TIPS: [&str; 4] = ["left_hand_index_1_link", "right_hand_index_1_link", "left_sole", "right_sole"];

fn dex3() -> Urdf {
    load_file(data("g1_dex3_like.urdf"), &LoadOptions::default()).unwrap()
}

#[test]
fn the_dex3_file_is_its_scripts_tables() {
    let urdf = dex3();
    let rows = dex3_table();
    let mut names: Vec<&str> = urdf.joint_names().collect();
    let mut want: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
    names.sort_unstable();
    want.sort_unstable();
    assert_eq!(names, want);
    let rig = urdf.whole_tree().unwrap();
    assert_eq!((rig.dof(), rig.link_count()), (43, 57));
    for (name, l) in rig.dof_names().zip(rig.limits()) {
        let r = rows.iter().find(|r| r.name == name).unwrap();
        assert_eq!((l.lower, l.upper), r.limits, "{name}");
    }
}

/// Issue 14's humanoid has 33 joints on its four goal chains; so has this one: legs 6 + 6, waist
/// 3, arms 7 + 7, index fingers 2 + 2. The thumbs and middle fingers are off the chains.
#[test]
fn the_dex3_goal_chains_hold_33_joints() {
    let urdf = dex3();
    for (tip, dof) in
        [("left_sole", 6), ("right_sole", 6), ("left_hand_index_1_link", 12), ("right_hand_index_1_link", 12)]
    {
        assert_eq!(urdf.chain("pelvis", tip).unwrap().dof(), dof, "{tip}");
    }
    let rig = urdf.chains("pelvis", &DEX3_TIPS).unwrap();
    assert_eq!(rig.dof(), 33);
    for off in ["left_hand_thumb_2_link", "right_hand_middle_1_link", "d435_link"] {
        assert!(rig.link_id(off).is_err(), "{off}");
    }
}

#[test]
fn kinetik_fk_matches_the_independent_reference_on_the_dex3_goal_frames() {
    fk_matches_the_reference(&dex3_table(), &dex3().chains("pelvis", &DEX3_TIPS).unwrap(), &DEX3_TIPS, 1403);
}
