//! The test arm (`tests/data/arm`: a UR5-like URDF with STL collision meshes and an SRDF, see
//! its README) against parry3d on the *original* geometry: kinetik's capsules are conservative,
//! and collision-aware solves in a shelf never put a mesh through a board.
//!
//! The reference geometry is built here from the URDF's `<collision>` elements alone: each STL
//! read with `stl_io` into a parry `TriMesh`, boxes and spheres as parry shapes, placed by the
//! URDF loader's attachment (checked against kinetik's FK in kinetik-urdf's tests). Nothing of
//! kinetik-collision's capsule code is used for it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use kinetik::collision::{ClearanceTerm, CollisionModel, CollisionOptions, Obstacle, Other, scene};
use kinetik::kinematics::Kinematics;
use kinetik::nalgebra::{Isometry3, Point3, Vector3};
use kinetik::sampling::{SplitMix64, sample_within};
use kinetik::urdf::{Geometry, Urdf};
use kinetik::{Goal, LinkId, Problem, Rig, SolveReport, Solver, SolverConfig, SolverKind};
use parry3d_f64::query;
use parry3d_f64::shape::{self as ps, Shape};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/arm")
}

fn arm() -> (Urdf, Rig) {
    let urdf = kinetik::urdf::load_file(data().join("arm.urdf"), &Default::default()).unwrap();
    let rig = urdf.chain("base_link", "tool0").unwrap();
    (urdf, rig)
}

fn options(self_collision: bool, urdf: &Urdf) -> CollisionOptions {
    CollisionOptions {
        package_paths: vec![data()],
        ros_package_path: None,
        self_collision,
        disabled: kinetik::urdf::load_srdf(data().join("arm.srdf"), urdf).unwrap(),
    }
}

/// A shelf in front of the arm: three boards, two sides and a back (boxes), and the floor; the
/// README's example scene (`examples/shelf.csv`), which the CLI's and Python's tests read too.
fn shelf() -> Vec<Obstacle> {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shelf.csv")).unwrap();
    text.lines()
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            let v: Vec<f64> = f[1..].iter().map(|x| x.parse().unwrap()).collect();
            scene::obstacle(f[0], &v.try_into().unwrap()).unwrap()
        })
        .collect()
}

/// The parry shape and pose (in the base frame) of an obstacle.
fn parry_obstacle(o: &Obstacle) -> Box<dyn Shape> {
    match o.shape {
        kinetik::collision::ObstacleShape::Box { half } => Box::new(ps::Cuboid::new(half)),
        kinetik::collision::ObstacleShape::HalfSpace => Box::new(ps::HalfSpace::new(Vector3::z_axis())),
        _ => unreachable!("the shelf has boxes and a floor"),
    }
}

/// One `<collision>` element as parry geometry: the rig link that carries it, its pose there,
/// and the shape (the original mesh as a TriMesh).
struct Reference {
    link: String,
    anchor: LinkId,
    pose: Isometry3<f64>,
    shape: Box<dyn Shape>,
}

fn reference(urdf: &Urdf, rig: &Rig) -> Vec<Reference> {
    urdf.collisions()
        .iter()
        .map(|e| {
            let (anchor, offset) = urdf.attachment(rig, &e.link).unwrap();
            let shape: Box<dyn Shape> = match &e.geometry {
                Geometry::Mesh { filename, scale } => {
                    let rel = filename.strip_prefix("package://").unwrap_or(filename);
                    let mut f = std::fs::File::open(data().join(rel)).unwrap();
                    let m = stl_io::read_stl(&mut f).unwrap();
                    let v: Vec<Point3<f64>> = m
                        .vertices
                        .iter()
                        .map(|v| {
                            Point3::new(f64::from(v[0]) * scale.x, f64::from(v[1]) * scale.y, f64::from(v[2]) * scale.z)
                        })
                        .collect();
                    let idx: Vec<[u32; 3]> = m.faces.iter().map(|t| t.vertices.map(|i| i as u32)).collect();
                    Box::new(ps::TriMesh::new(v, idx).unwrap())
                }
                Geometry::Box { size } => Box::new(ps::Cuboid::new(size * 0.5)),
                Geometry::Sphere { radius } => Box::new(ps::Ball::new(*radius)),
                other => unreachable!("the test arm has no {other:?}"),
            };
            Reference { link: e.link.clone(), anchor, pose: offset * e.origin, shape }
        })
        .collect()
}

/// parry's distance between reference element `r` at frames `k` and obstacle `o` (0 when
/// they touch or overlap). The half-space goes first (parry 0.25.3's other order is wrong).
fn mesh_distance(r: &Reference, k: &Kinematics, o: &Obstacle) -> f64 {
    let pose = k.frame(r.anchor) * r.pose;
    let shape = parry_obstacle(o);
    query::distance(&o.pose, shape.as_ref(), &pose, r.shape.as_ref()).unwrap()
}

/// Random configurations within the limits: for every body and obstacle, kinetik's capsule
/// clearance is at most parry's clearance of the original element (the capsule contains it).
/// Also measures the slack (how much lower), for docs/collision.md.
#[test]
fn capsules_are_conservative_against_the_original_meshes() {
    let (urdf, rig) = arm();
    let model = CollisionModel::from_urdf(&urdf, &rig, shelf(), &options(false, &urdf)).unwrap();
    let refs = reference(&urdf, &rig);
    assert_eq!(model.bodies().len(), refs.len(), "one body per <collision> element");
    let mut k = Kinematics::new(&rig);
    let mut rng = SplitMix64::new(5);
    let mut q = rig.zero_pose();
    let bounds = kinetik::Bounds::from_rig(&rig);
    let (mut checked, mut near, mut slack_sum, mut slack_max) = (0, 0, 0.0, 0.0f64);
    for _ in 0..300 {
        sample_within(&bounds, &mut rng, &mut q);
        k.update(&rig, &q).unwrap();
        for (i, pair) in model.pairs().iter().enumerate() {
            let Other::Obstacle(o) = pair.b else { continue };
            let ours = model.approach(&k, i).distance;
            let theirs = mesh_distance(&refs[pair.a], &k, &model.obstacles()[o]);
            assert_eq!(model.bodies()[pair.a].link, refs[pair.a].link);
            assert!(ours <= theirs + 1e-9, "{}: capsule {ours} > mesh {theirs} at {q:?}", refs[pair.a].link);
            checked += 1;
            if theirs > 0.0 && theirs < 0.1 {
                near += 1;
                slack_sum += theirs - ours;
                slack_max = slack_max.max(theirs - ours);
            }
        }
    }
    eprintln!(
        "checked {checked} pairs; within 10 cm: {near}, slack mean {:.4} m, max {:.4} m",
        slack_sum / near as f64,
        slack_max
    );
    assert!(checked > 10_000 && near > 100);
}

/// Poses in the shelf's two compartments that the arm reaches without touching anything: FK of
/// seeded configurations whose tool is inside a compartment, whose every element is at least
/// 1 cm from every obstacle by parry on the original meshes, and whose capsules (with the self
/// pairs the SRDF leaves) are more than the margin apart, so that a solution kinetik accepts
/// exists.
fn shelf_targets(urdf: &Urdf, rig: &Rig, count: usize) -> Vec<Isometry3<f64>> {
    let refs = reference(urdf, rig);
    let obstacles = shelf();
    let model = CollisionModel::from_urdf(urdf, rig, shelf(), &options(true, urdf)).unwrap();
    let tool = rig.link_id("tool0").unwrap();
    let bounds = kinetik::Bounds::from_rig(rig);
    let mut k = Kinematics::new(rig);
    let mut rng = SplitMix64::new(21);
    let mut q = rig.zero_pose();
    let mut out = Vec::new();
    while out.len() < count {
        sample_within(&bounds, &mut rng, &mut q);
        k.update(rig, &q).unwrap();
        let p = k.frame(tool).translation.vector;
        let inside = (0.42..0.68).contains(&p.x)
            && p.y.abs() < 0.35
            && ((0.05..0.25).contains(&p.z) || (0.35..0.55).contains(&p.z));
        if !inside {
            continue;
        }
        let moving: Vec<&Reference> =
            refs.iter().filter(|r| (0..rig.dof()).any(|d| rig.dof_moves_link(d, r.anchor))).collect();
        if moving.iter().all(|r| obstacles.iter().all(|o| mesh_distance(r, &k, o) > 0.01)) {
            let c = model.clearance(&k).unwrap();
            if c.0 > 0.006 {
                out.push(*k.frame(tool));
            }
        }
    }
    out
}

/// Solves every target from the zero pose with the default LM (restarts on), pose goals.
fn solve_all(p: &mut Problem, goal: kinetik::GoalId, targets: &[Isometry3<f64>]) -> Vec<SolveReport> {
    let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
    let q0 = p.rig().zero_pose();
    targets
        .iter()
        .map(|t| {
            p.set_goal_target(goal, *t).unwrap();
            let mut r = SolveReport::default();
            s.solve_into(p, &q0, &mut r).unwrap();
            r
        })
        .collect()
}

/// Reaching into the shelf: without the clearance term some reported successes put a mesh
/// through the shelf (the control); with it, at least 90 % succeed and no success touches an
/// obstacle by parry on the original meshes.
#[test]
fn shelf_reaching_has_no_colliding_successes() {
    let (urdf, rig) = arm();
    let targets = shelf_targets(&urdf, &rig, 30);
    let refs = reference(&urdf, &rig);
    let tool = rig.link_id("tool0").unwrap();
    let colliding = |r: &SolveReport| {
        let mut k = Kinematics::new(&rig);
        k.update(&rig, &r.q).unwrap();
        refs.iter()
            .filter(|e| (0..rig.dof()).any(|d| rig.dof_moves_link(d, e.anchor)))
            .any(|e| shelf().iter().any(|o| mesh_distance(e, &k, o) <= 0.0))
    };
    let tol = kinetik::RestartOptions::default();
    let met = |r: &SolveReport| r.succeeded(tol.position_tolerance, tol.rotation_tolerance);

    let mut plain = Problem::new(rig.clone());
    let g = plain.add_goal(Goal::pose(tool, Isometry3::identity())).unwrap();
    let control = solve_all(&mut plain, g, &targets);
    let control_bad = control.iter().filter(|r| met(r) && colliding(r)).count();

    let model = CollisionModel::from_urdf(&urdf, &rig, shelf(), &options(true, &urdf)).unwrap();
    let mut p = Problem::new(rig.clone());
    let g = p.add_goal(Goal::pose(tool, Isometry3::identity())).unwrap();
    p.add_term(ClearanceTerm::new(Arc::new(model), 0.005, 1e-4).unwrap()).unwrap();
    let reports = solve_all(&mut p, g, &targets);
    let ok = reports.iter().filter(|r| met(r)).count();
    let bad = reports.iter().filter(|r| met(r) && colliding(r)).count();
    eprintln!(
        "control: {} met, {control_bad} of them colliding; clearance: {ok} of {} met, {bad} colliding",
        control.iter().filter(|r| met(r)).count(),
        targets.len()
    );
    assert!(control_bad > 0, "the control should show the problem the term solves");
    assert_eq!(bad, 0, "a reported success collides");
    assert!(ok * 10 >= targets.len() * 9, "success {ok} of {}", targets.len());
    for r in reports.iter().filter(|r| met(r)) {
        assert!(r.constraint.unwrap().value >= 0.0);
    }
}

/// Prints, for every self pair the SRDF does not disable, the smallest mesh distance over
/// seeded random configurations (parry on the original meshes): how MoveIt's setup assistant
/// finds "Never" pairs. Run by hand: `cargo test --release -p kinetik-collision --test arm
/// never_pairs -- --ignored --nocapture`.
#[test]
#[ignore]
fn never_pairs() {
    let (urdf, rig) = arm();
    let refs = reference(&urdf, &rig);
    let disabled = options(true, &urdf).disabled;
    let mut k = Kinematics::new(&rig);
    let mut rng = SplitMix64::new(77);
    let bounds = kinetik::Bounds::from_rig(&rig);
    let mut q = rig.zero_pose();
    let mut names: Vec<(String, String)> = Vec::new();
    for (i, a) in refs.iter().enumerate() {
        for b in &refs[i + 1..] {
            let pair = (a.link.clone(), b.link.clone());
            if a.link != b.link
                && !disabled.iter().any(|(x, y)| (x, y) == (&pair.0, &pair.1) || (y, x) == (&pair.0, &pair.1))
                && !names.contains(&pair)
            {
                names.push(pair);
            }
        }
    }
    let mut min = vec![f64::INFINITY; names.len()];
    for _ in 0..20_000 {
        sample_within(&bounds, &mut rng, &mut q);
        k.update(&rig, &q).unwrap();
        for (n, (la, lb)) in names.iter().enumerate() {
            for a in refs.iter().filter(|r| &r.link == la) {
                for b in refs.iter().filter(|r| &r.link == lb) {
                    let (pa, pb) = (k.frame(a.anchor) * a.pose, k.frame(b.anchor) * b.pose);
                    let d = query::distance(&pa, a.shape.as_ref(), &pb, b.shape.as_ref()).unwrap();
                    min[n] = min[n].min(d);
                }
            }
        }
    }
    for ((a, b), d) in names.iter().zip(&min) {
        println!("{a} {b} {d:.4}");
    }
}

/// Prints how often kinetik's capsules and the original meshes see a self collision among the
/// pairs the SRDF leaves, over seeded random configurations. By hand, as `never_pairs`.
#[test]
#[ignore]
fn self_collision_rates() {
    let (urdf, rig) = arm();
    let refs = reference(&urdf, &rig);
    let model = CollisionModel::from_urdf(&urdf, &rig, vec![], &options(true, &urdf)).unwrap();
    let mut k = Kinematics::new(&rig);
    let mut rng = SplitMix64::new(78);
    let bounds = kinetik::Bounds::from_rig(&rig);
    let mut q = rig.zero_pose();
    let (mut capsule, mut mesh, n) = (0, 0, 2000);
    for _ in 0..n {
        sample_within(&bounds, &mut rng, &mut q);
        k.update(&rig, &q).unwrap();
        if model.clearance(&k).unwrap().0 < 0.0 {
            capsule += 1;
        }
        let hit = model.pairs().iter().any(|p| {
            let Other::Body(j) = p.b else { return false };
            let (a, b) = (&refs[p.a], &refs[j]);
            let (pa, pb) = (k.frame(a.anchor) * a.pose, k.frame(b.anchor) * b.pose);
            query::distance(&pa, a.shape.as_ref(), &pb, b.shape.as_ref()).unwrap() <= 0.0
        });
        if hit {
            mesh += 1;
        }
    }
    println!("of {n} configurations: capsules overlap in {capsule}, meshes in {mesh}");
}
