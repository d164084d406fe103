//! The broad phase is conservative: a pair it skips is never nearer than the limit it was asked
//! about. Its decisions are checked against the exact distances (`approach` with no early stop)
//! over random configurations of the test arm in the shelf with self pairs on, and of a
//! 5-joint chain among obstacles of every shape at random poses; and the box and cylinder
//! query's own early exit is checked against the full query.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use kinetik_collision::geometry::{capsule_obstacle, capsule_obstacle_below};
use kinetik_collision::{Body, Capsule, CollisionModel, CollisionOptions, Obstacle, ObstacleShape, scene};
use kinetik_core::nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use kinetik_core::{Kinematics, Rig, rigs};
use proptest::prelude::*;

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/arm")
}

/// The test arm with the shelf of `examples/shelf.csv` and its SRDF's self pairs, built once.
fn arm() -> &'static (Rig, CollisionModel) {
    static ARM: OnceLock<(Rig, CollisionModel)> = OnceLock::new();
    ARM.get_or_init(|| {
        let urdf = kinetik_urdf::load_file(data().join("arm.urdf"), &Default::default()).unwrap();
        let rig = urdf.chain("base_link", "tool0").unwrap();
        let text =
            std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shelf.csv")).unwrap();
        let shelf = text
            .lines()
            .skip(1)
            .map(|line| {
                let f: Vec<&str> = line.split(',').collect();
                let v: Vec<f64> = f[1..].iter().map(|x| x.parse().unwrap()).collect();
                scene::obstacle(f[0], &v.try_into().unwrap()).unwrap()
            })
            .collect();
        let options = CollisionOptions {
            package_paths: vec![data()],
            ros_package_path: None,
            self_collision: true,
            disabled: kinetik_urdf::load_srdf(data().join("arm.srdf"), &urdf).unwrap(),
        };
        let model = CollisionModel::from_urdf(&urdf, &rig, shelf, &options).unwrap();
        (rig, model)
    })
}

/// Every pair the broad phase skips at `limit` for the frames `k`, pair by pair (`skips`) or in
/// a sweep (`candidates`, which visits pairs once each, in order), is at least `limit` apart by
/// the exact query.
fn check_skips(model: &CollisionModel, k: &Kinematics, limit: f64) -> Result<(), TestCaseError> {
    let mut visited = Vec::new();
    model.placed(k).candidates(limit, |i| visited.push(i));
    prop_assert!(visited.windows(2).all(|w| w[0] < w[1]), "not in order: {visited:?}");
    for i in 0..model.pairs().len() {
        let d = model.approach(k, i).distance;
        let names = model.pair_names(i);
        if model.skips(k, i, limit) {
            prop_assert!(d >= limit, "pair {i} {names:?} skipped at limit {limit}, clearance {d}");
        }
        if visited.binary_search(&i).is_err() {
            prop_assert!(d >= limit, "pair {i} {names:?} not visited at limit {limit}, clearance {d}");
        }
    }
    Ok(())
}

/// `clearance` (the sweep that skips pairs by the smallest clearance so far) is the exhaustive
/// minimum over every pair's exact query, value and pair (the first pair attaining it).
fn check_clearance(model: &CollisionModel, k: &Kinematics) -> Result<(), TestCaseError> {
    let mut want: Option<(f64, usize)> = None;
    for i in 0..model.pairs().len() {
        let d = model.approach(k, i).distance;
        if want.is_none_or(|(b, _)| d < b) {
            want = Some((d, i));
        }
    }
    let got = model.clearance(k);
    prop_assert_eq!(got.map(|(d, i)| (d.to_bits(), i)), want.map(|(d, i)| (d.to_bits(), i)));
    Ok(())
}

/// A 5-joint spatial chain (links 0.3 m along x) with a capsule of random radius along each link.
fn chain(radii: &[f64]) -> (Rig, Vec<Body>) {
    let rig = rigs::serial_chain(5, 0.3, false).unwrap();
    let bodies = (1..=5)
        .map(|i| {
            let link = format!("link{i}");
            Body {
                anchor: rig.link_id(&link).unwrap(),
                link,
                capsule: Capsule {
                    a: Point3::new(0.02, 0.0, 0.0),
                    b: Point3::new(0.28, 0.0, 0.0),
                    radius: radii[i - 1],
                },
            }
        })
        .collect();
    (rig, bodies)
}

fn rotation() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (-3.2..3.2f64, -1.6..1.6f64, -3.2..3.2f64).prop_map(|(r, p, y)| UnitQuaternion::from_euler_angles(r, p, y))
}

/// An obstacle of any shape near the chain's reach, at a random pose.
fn obstacle() -> impl Strategy<Value = Obstacle> {
    let shape = prop_oneof![
        (0.01..0.3f64).prop_map(|radius| ObstacleShape::Sphere { radius }),
        (0.005..0.4f64, 0.005..0.4f64, 0.005..0.4f64)
            .prop_map(|(x, y, z)| ObstacleShape::Box { half: Vector3::new(x, y, z) }),
        (0.01..0.2f64, 0.0..0.4f64).prop_map(|(radius, half_length)| ObstacleShape::Capsule { radius, half_length }),
        (0.01..0.3f64, 0.005..0.4f64).prop_map(|(radius, half_length)| ObstacleShape::Cylinder { radius, half_length }),
        Just(ObstacleShape::HalfSpace),
    ];
    (shape, -1.2..1.2f64, -1.2..1.2f64, -1.2..1.2f64, rotation()).prop_map(|(shape, x, y, z, r)| Obstacle {
        pose: Isometry3::from_parts(Vector3::new(x, y, z).into(), r),
        shape,
    })
}

fn capsule() -> impl Strategy<Value = Capsule> {
    let p = || (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Point3::new(x, y, z));
    (p(), p(), 0.001..0.3f64, any::<bool>()).prop_map(|(a, b, radius, sphere)| Capsule {
        a,
        b: if sphere { a } else { b },
        radius,
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The test arm in the shelf (obstacle and self pairs): random configurations within the
    /// limits, limits from inside an overlap to far beyond the margin.
    #[test]
    fn skipped_arm_pairs_are_at_least_the_limit_apart(
        u in proptest::collection::vec(0.0..1.0f64, 6),
        limit in prop_oneof![Just(0.005), Just(0.0), -0.1..0.6f64],
    ) {
        let (rig, model) = arm();
        let q: Vec<f64> = rig.limits().iter().zip(&u).map(|(l, t)| l.lower + t * (l.upper - l.lower)).collect();
        let mut k = Kinematics::new(rig);
        k.update(rig, &q).unwrap();
        check_skips(model, &k, limit)?;
        check_clearance(model, &k)?;
    }

    /// A chain among four obstacles of random shapes and poses, self pairs on (the chain
    /// folds onto itself at random angles).
    #[test]
    fn skipped_chain_pairs_are_at_least_the_limit_apart(
        q in proptest::collection::vec(-3.2..3.2f64, 5),
        radii in proptest::collection::vec(0.005..0.12f64, 5),
        obstacles in proptest::collection::vec(obstacle(), 4),
        limit in prop_oneof![Just(0.005), Just(0.0), -0.2..0.5f64],
    ) {
        let (rig, bodies) = chain(&radii);
        let model = CollisionModel::new(&rig, bodies, obstacles, true, &[], |_, _| false);
        let mut k = Kinematics::new(&rig);
        k.update(&rig, &q).unwrap();
        check_skips(&model, &k, limit)?;
        check_clearance(&model, &k)?;
    }

    /// The box and cylinder query stops early only when the full query is at least `above`,
    /// and otherwise returns the full query's distance.
    #[test]
    fn early_exits_are_at_least_the_limit(c in capsule(), o in obstacle(), above in -0.2..0.6f64) {
        let full = capsule_obstacle(&c, &o).distance;
        let early = capsule_obstacle_below(&c, &o, above).distance;
        if early >= above {
            prop_assert!(full >= above, "stopped at {early} ≥ {above}, full distance {full}");
            prop_assert!(early <= full + 1e-12, "the early value {early} is not a lower bound of {full}");
        } else {
            prop_assert_eq!(early, full);
        }
    }
}

/// The property above is not vacuous: over seeded configurations of the arm in the shelf, the
/// term's sweep skips most pairs that are far beyond the margin, and no pair within it.
#[test]
fn the_broad_phase_skips_far_pairs() {
    let (rig, model) = arm();
    let bounds = kinetik_core::Bounds::from_rig(rig);
    let mut rng = kinetik_core::sampling::SplitMix64::new(5);
    let mut q = rig.zero_pose();
    let mut k = Kinematics::new(rig);
    let (mut far, mut far_skipped, mut near, mut near_skipped) = (0, 0, 0, 0);
    for _ in 0..500 {
        kinetik_core::sampling::sample_within(&bounds, &mut rng, &mut q);
        k.update(rig, &q).unwrap();
        let mut visited = Vec::new();
        model.placed(&k).candidates(0.005, |i| visited.push(i));
        for i in 0..model.pairs().len() {
            let d = model.approach(&k, i).distance;
            let skipped = visited.binary_search(&i).is_err();
            if d >= 0.1 {
                far += 1;
                far_skipped += usize::from(skipped);
            } else if d < 0.005 {
                near += 1;
                near_skipped += usize::from(skipped);
            }
        }
    }
    eprintln!("far pairs skipped: {far_skipped} of {far}; near: {near_skipped} of {near}");
    assert!(far_skipped * 10 >= far * 7, "only {far_skipped} of {far} far pairs skipped");
    assert!(near > 0 && near_skipped == 0);
}
