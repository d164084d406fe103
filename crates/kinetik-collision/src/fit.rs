//! Conservative capsules around point sets (docs/collision.md, "Approximation").
//!
//! A capsule is convex, so one that contains every vertex of a mesh contains the mesh's convex
//! hull and with it every triangle: its clearance is a lower bound of the mesh's. Candidate
//! axes are the point set's three principal axes and the frame's x, y and z; for each, the axis
//! passes through the middle of the points' extent across it; radii from the largest distance
//! from the axis up to 1.8 times it are tried, each with the core shortened at each end as far
//! as every point stays within the radius (a larger radius with a shorter core, or a sphere,
//! is smaller for stubby shapes). The capsule of least volume is kept. Its caps overshoot a
//! flat end by up to the radius; docs/collision.md measures the slack. (Choosing instead the
//! capsule of least overshoot, about 0.41 of the radius everywhere, made the test arm's
//! capsules overlap in 61 % of random configurations rather than 40 %; its meshes do in 29 %.)

use kinetik_core::nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use crate::geometry::Capsule;

/// Relative growth of the radius, so that rounding never leaves a vertex outside.
const SAFETY: f64 = 1e-9;

/// Radii tried per axis: the least radius times 1, 1.1, …, 1 + GROWTHS/10.
const GROWTHS: usize = 8;

/// The smallest of the candidate capsules containing every point of `points` (at least one;
/// all finite).
pub fn bounding_capsule(points: &[Point3<f64>]) -> Capsule {
    assert!(!points.is_empty(), "bounding_capsule needs a point");
    let n = points.len() as f64;
    let mean = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p.coords - mean;
        cov += d * d.transpose();
    }
    let eigen = SymmetricEigen::new(cov / n);
    let mut best: Option<(f64, Capsule)> = None;
    let axes = [
        eigen.eigenvectors.column(0).into_owned(),
        eigen.eigenvectors.column(1).into_owned(),
        eigen.eigenvectors.column(2).into_owned(),
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
    ];
    for axis in axes {
        let Some(u) = axis.try_normalize(1e-12) else { continue };
        for c in along(points, &u) {
            let v = std::f64::consts::PI * c.radius * c.radius * ((c.b - c.a).norm() + 4.0 / 3.0 * c.radius);
            let key = v;
            if best.as_ref().is_none_or(|(bk, _)| key < *bk) {
                best = Some((key, c));
            }
        }
    }
    best.expect("the frame axes are candidates").1
}

/// The capsules with axis direction `u` (unit) about the same centre line: the one of least
/// radius (its caps overshoot flat ends by up to the radius), and ones of larger radius with a
/// shorter core (less overshoot at the ends, more at the sides).
fn along(points: &[Point3<f64>], u: &Vector3<f64>) -> Vec<Capsule> {
    // Two directions across the axis.
    let k = if u.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let e1 = u.cross(&k).normalize();
    let e2 = u.cross(&e1);
    let (mut lo1, mut hi1, mut lo2, mut hi2) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for p in points {
        let (a, b) = (p.coords.dot(&e1), p.coords.dot(&e2));
        lo1 = lo1.min(a);
        hi1 = hi1.max(a);
        lo2 = lo2.min(b);
        hi2 = hi2.max(b);
    }
    let centre = e1 * (0.5 * (lo1 + hi1)) + e2 * (0.5 * (lo2 + hi2));
    // Distance from the axis line through `centre`.
    let across = |p: &Point3<f64>| {
        let d = p.coords - centre;
        (d - u * d.dot(u)).norm()
    };
    let r0 = points.iter().map(across).fold(0.0_f64, f64::max);
    (0..=GROWTHS)
        .map(|g| {
            let r = r0 * (1.0 + 0.1 * g as f64);
            let r = r * (1.0 + SAFETY) + SAFETY * (1.0 + centre.norm());
            // Core ends: a point at axial t and distance ρ from the axis is inside the capsule
            // when the end is within t ± √(r² − ρ²) of it.
            let (mut top, mut bottom) = (f64::NEG_INFINITY, f64::INFINITY);
            for p in points {
                let t = p.coords.dot(u);
                let rho = across(p);
                let h = (r * r - rho * rho).max(0.0).sqrt();
                top = top.max(t - h);
                bottom = bottom.min(t + h);
            }
            if bottom <= top {
                return Capsule { a: Point3::from(centre + u * bottom), b: Point3::from(centre + u * top), radius: r };
            }
            // Short and wide: one sphere about the middle of the extent.
            let mid = Point3::from(centre + u * (0.5 * (top + bottom)));
            let r = points.iter().map(|p| (p - mid).norm()).fold(0.0_f64, f64::max);
            let r = r * (1.0 + SAFETY) + SAFETY * (1.0 + mid.coords.norm());
            Capsule { a: mid, b: mid, radius: r }
        })
        .collect()
}
