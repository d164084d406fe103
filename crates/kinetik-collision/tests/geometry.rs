//! kinetik's capsule distances against parry3d (the reference geometry library) and against
//! closed forms, for every obstacle shape and for capsule pairs.
//!
//! Separated pairs: kinetik's distance equals parry's `query::distance` (to 5e-5: parry's GJK
//! stops within about 1e-5).
//! Overlapping pairs: both are negative; for spheres, capsules and half-spaces kinetik's value
//! equals parry's contact distance (the penetration depth, negated); for boxes and cylinders
//! kinetik's is minus the deepest point of the capsule's core inside the shape, minus the
//! radius, which lies between parry's (minus the translation depth, from EPA) and 0
//! (docs/collision.md, "Distances").

use kinetik_collision::geometry::{capsule_capsule, capsule_obstacle};
use kinetik_collision::{Capsule, Obstacle, ObstacleShape};
use kinetik_core::nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::{self as ps, Shape};
use proptest::prelude::*;

/// The parry shape and pose of a capsule: a ball where the core is a point (parry's GJK on a
/// zero-length capsule is off by up to 1e-5, and its half-space contact with one is wrong).
fn parry_capsule(c: &Capsule) -> (Box<dyn Shape>, Isometry3<f64>) {
    if c.a == c.b {
        (Box::new(ps::Ball::new(c.radius)), Isometry3::translation(c.a.x, c.a.y, c.a.z))
    } else {
        (Box::new(ps::Capsule::new(c.a, c.b, c.radius)), Isometry3::identity())
    }
}

/// The parry shape and pose of an obstacle (parry's cylinder is along y, ours along z).
fn parry_obstacle(o: &Obstacle) -> (Box<dyn Shape>, Isometry3<f64>) {
    let y_to_z = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    match o.shape {
        ObstacleShape::Sphere { radius } => (Box::new(ps::Ball::new(radius)), o.pose),
        ObstacleShape::Box { half } => (Box::new(ps::Cuboid::new(half)), o.pose),
        ObstacleShape::Capsule { radius, half_length } => (Box::new(ps::Capsule::new_z(half_length, radius)), o.pose),
        ObstacleShape::Cylinder { radius, half_length } => (
            Box::new(ps::Cylinder::new(half_length, radius)),
            o.pose * Isometry3::from_parts(Translation3::identity(), y_to_z),
        ),
        ObstacleShape::HalfSpace => (Box::new(ps::HalfSpace::new(Vector3::z_axis())), o.pose),
    }
}

/// parry's signed distance: the distance when apart, minus the penetration depth otherwise.
/// Overlaps of round shapes (sphere, capsule) are the distance of the cores (parry's segment
/// and point distances) minus the radii, which is their exact signed distance; parry's EPA on
/// the capsules themselves is off by up to 2 cm on deep overlaps.
fn parry_signed(c: &Capsule, o: &Obstacle) -> f64 {
    let (shape, pose) = parry_obstacle(o);
    let (cap, at) = parry_capsule(c);
    let d = query::distance(&at, cap.as_ref(), &pose, shape.as_ref()).unwrap();
    if d > 0.0 {
        return d;
    }
    let core = ps::Segment::new(c.a, c.b);
    let id = Isometry3::identity();
    match o.shape {
        ObstacleShape::Sphere { radius } => {
            query::distance(&id, &core, &o.pose, &ps::Ball::new(0.0)).unwrap() - radius - c.radius
        }
        ObstacleShape::Capsule { radius, half_length } => {
            let other = ps::Segment::new(Point3::new(0.0, 0.0, -half_length), Point3::new(0.0, 0.0, half_length));
            query::distance(&id, &core, &o.pose, &other).unwrap() - radius - c.radius
        }
        // The obstacle goes first: parry 0.25.3's contact of a support-map shape *then* a
        // half-space is wrong (a ball 0.05 into z ≤ 0 gives −0.15; the other order gives −0.05).
        _ => query::contact(&pose, shape.as_ref(), &at, cap.as_ref(), 0.0).unwrap().map_or(0.0, |c| c.dist),
    }
}

fn point() -> impl Strategy<Value = Point3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_map(|(x, y, z)| Point3::new(x, y, z))
}

fn capsule() -> impl Strategy<Value = Capsule> {
    (point(), point(), 0.01..0.3f64, any::<bool>()).prop_map(|(a, b, radius, sphere)| Capsule {
        a,
        b: if sphere { a } else { b },
        radius,
    })
}

fn rotation() -> impl Strategy<Value = UnitQuaternion<f64>> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64).prop_map(|(r, p, y)| UnitQuaternion::from_euler_angles(r, p, y))
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    let shape = prop_oneof![
        (0.05..0.6f64).prop_map(|radius| ObstacleShape::Sphere { radius }),
        (0.02..0.6f64, 0.02..0.6f64, 0.02..0.6f64)
            .prop_map(|(x, y, z)| ObstacleShape::Box { half: Vector3::new(x, y, z) }),
        (0.05..0.4f64, 0.0..0.6f64).prop_map(|(radius, half_length)| ObstacleShape::Capsule { radius, half_length }),
        (0.05..0.4f64, 0.02..0.6f64).prop_map(|(radius, half_length)| ObstacleShape::Cylinder { radius, half_length }),
        Just(ObstacleShape::HalfSpace),
    ];
    (point(), rotation(), shape)
        .prop_map(|(p, r, shape)| Obstacle { pose: Isometry3::from_parts(Translation3::from(p.coords), r), shape })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn capsule_obstacle_distances_match_parry(c in capsule(), o in obstacle()) {
        let ours = capsule_obstacle(&c, &o);
        let theirs = parry_signed(&c, &o);
        if theirs > 1e-5 {
            // parry's GJK stops within about 1e-5 (seen: 1.2e-5 above a value kinetik's
            // witness point attains, on a box).
            prop_assert!((ours.distance - theirs).abs() < 5e-5, "apart: ours {} parry {} for {:?} {:?}", ours.distance, theirs, c, o);
        } else if theirs < -1e-5 {
            prop_assert!(ours.distance < 0.0, "overlap: ours {} parry {}", ours.distance, theirs);
            match o.shape {
                // Ours is minus the depth of the core's deepest point, which the true depth
                // bounds (sdf is 1-Lipschitz), so it lies above parry's EPA depth up to EPA's own
                // error. That error grows with the depth: 2.3e-5 and 6.3e-5 (two shrinks of one
                // case) at a depth of 0.217 on a cylinder (the regression seed 2ac86f…), where
                // ours equals a 2-million-point sampling of the core to 3e-17. Hence the
                // relative allowance, 1e-3 of the depth.
                ObstacleShape::Box { .. } | ObstacleShape::Cylinder { .. } => {
                    prop_assert!(ours.distance >= theirs - 1e-5 - 1e-3 * theirs.abs(), "ours {} below parry's depth {}", ours.distance, theirs)
                }
                _ => prop_assert!((ours.distance - theirs).abs() < 1e-5, "overlap: ours {} parry {} {:?}", ours.distance, theirs, o),
            }
        }
        // The witness point is on the core; the normal is a unit vector, or shorter on a crease
        // inside a box or cylinder.
        let t = kinetik_collision::geometry::segment_parameter(&c.a, &c.b, &ours.point_a);
        let on = c.a + (c.b - c.a) * t;
        prop_assert!((on - ours.point_a).norm() < 1e-9);
        let inside_crease = ours.distance < -c.radius && matches!(o.shape, ObstacleShape::Box { .. } | ObstacleShape::Cylinder { .. });
        prop_assert!((ours.normal.norm() - 1.0).abs() < 1e-9 || (inside_crease && ours.normal.norm() < 1.0));
    }

    #[test]
    fn capsule_capsule_distances_match_parry(a in capsule(), b in capsule()) {
        let ours = capsule_capsule(&a, &b);
        let ((pa, xa), (pb, xb)) = (parry_capsule(&a), parry_capsule(&b));
        let d = query::distance(&xa, pa.as_ref(), &xb, pb.as_ref()).unwrap();
        let id = Isometry3::identity();
        // The cores' distance by parry's closed-form segment-segment query, minus the radii
        // (as parry_signed explains): exact, so the comparison is tight, overlapping or not.
        let (sa, sb) = (ps::Segment::new(a.a, a.b), ps::Segment::new(b.a, b.b));
        let core = query::distance(&id, &sa, &id, &sb).unwrap() - a.radius - b.radius;
        prop_assert!((ours.distance - core).abs() < 1e-9, "ours {} parry's cores {} for {:?} {:?}", ours.distance, core, a, b);
        if d > 1e-5 {
            // parry's GJK on the capsules themselves stops within about 1e-5 (seen: 1.07e-5 at
            // 0.17 apart), as in the obstacle test above.
            prop_assert!((ours.distance - d).abs() < 5e-5, "ours {} parry {} for {:?} {:?}", ours.distance, d, a, b);
        }
        // The witnesses realise the core distance.
        prop_assert!(((ours.point_b - ours.point_a).norm() - a.radius - b.radius - ours.distance).abs() < 1e-12);
    }
}

/// Closed forms, each derived by hand: a sphere above a box face, a capsule along a box edge,
/// a segment through a cylinder, a capsule above a tilted plane.
#[test]
fn closed_form_cases() {
    let at = |x: f64, y: f64, z: f64| Isometry3::translation(x, y, z);
    let cap = |a: [f64; 3], b: [f64; 3], radius: f64| Capsule { a: Point3::from(a), b: Point3::from(b), radius };
    let bx = Obstacle { pose: at(0.0, 0.0, 0.0), shape: ObstacleShape::Box { half: Vector3::new(0.5, 0.5, 0.5) } };
    // Sphere centre 1 above the top face: 1 − 0.1.
    assert!((capsule_obstacle(&cap([0.0, 0.0, 1.5], [0.0, 0.0, 1.5], 0.1), &bx).distance - 0.9).abs() < 1e-12);
    // A capsule parallel to the edge x = y = 0.5 at (1, 1): distance √2·0.5 − 0.1.
    let d = capsule_obstacle(&cap([1.0, 1.0, -2.0], [1.0, 1.0, 2.0], 0.1), &bx).distance;
    assert!((d - (0.5f64.hypot(0.5) - 0.1)).abs() < 1e-9, "{d}");
    // A core through the centre: deepest point 0.5 inside.
    let d = capsule_obstacle(&cap([-2.0, 0.0, 0.0], [2.0, 0.0, 0.0], 0.1), &bx).distance;
    assert!((d + 0.6).abs() < 1e-9, "{d}");
    let cyl = Obstacle { pose: at(0.0, 0.0, 0.0), shape: ObstacleShape::Cylinder { radius: 0.2, half_length: 1.0 } };
    let d = capsule_obstacle(&cap([0.5, -1.0, 0.3], [0.5, 1.0, 0.3], 0.05), &cyl).distance;
    assert!((d - 0.25).abs() < 1e-9, "{d}");
    // Plane through (0,0,1) with normal (0,1,1)/√2; capsule ends at (0,2,2) and (0,0,3).
    let plane = Obstacle {
        pose: Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 1.0),
            UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::new(0.0, 1.0, 1.0)).unwrap(),
        ),
        shape: ObstacleShape::HalfSpace,
    };
    let d = capsule_obstacle(&cap([0.0, 2.0, 2.0], [0.0, 0.0, 3.0], 0.1), &plane).distance;
    assert!((d - (2.0 / 2f64.sqrt() - 0.1)).abs() < 1e-12, "{d}");
}

/// Prints the time per query of kinetik's capsule distances and parry's on the same pairs (the
/// measurement behind using specialised code in the clearance term; docs/benchmarks.md,
/// "Collision"). By hand: `cargo test --release -p kinetik-collision --test geometry
/// speed_against_parry -- --ignored --nocapture`.
#[test]
#[ignore]
fn speed_against_parry() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let cases: Vec<(Capsule, Obstacle)> =
        (0..2000).map(|_| (capsule(), obstacle()).new_tree(&mut runner).unwrap().current()).collect();
    let parry: Vec<_> = cases.iter().map(|(c, o)| (parry_capsule(c), parry_obstacle(o))).collect();
    for round in 0..3 {
        let t = std::time::Instant::now();
        let mut sum = 0.0;
        for _ in 0..50 {
            for (c, o) in &cases {
                sum += capsule_obstacle(c, o).distance;
            }
        }
        let ours = t.elapsed().as_nanos() as f64 / (50.0 * cases.len() as f64);
        let t = std::time::Instant::now();
        for _ in 0..50 {
            for ((cap, at), (shape, pose)) in &parry {
                // The obstacle first (see parry_signed); contact gives the signed distance.
                let c = query::contact(pose, shape.as_ref(), at, cap.as_ref(), 10.0).unwrap();
                sum += c.map_or(0.0, |c| c.dist);
            }
        }
        let theirs = t.elapsed().as_nanos() as f64 / (50.0 * cases.len() as f64);
        println!("round {round}: kinetik {ours:.0} ns, parry contact {theirs:.0} ns per query ({sum:.1})");
    }
}
