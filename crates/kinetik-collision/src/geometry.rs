//! Signed distances between a robot capsule and the other shapes, with the witness points and
//! normal the clearance Jacobian needs (docs/collision.md, "Distances").
//!
//! Every robot body is a capsule: a core segment `a–b` and a radius (a sphere when `a = b`).
//! The signed distance to another shape is the distance from the core to it, minus the
//! radius. For a sphere, capsule or half-space the core's closest point is closed-form; for a
//! box or cylinder it minimises the shape's signed-distance function φ, which is convex (the
//! shapes are), along the core by bisection on the sign of the derivative. Nothing here
//! allocates.

use kinetik_core::nalgebra::{Isometry3, Point3, Vector3};

/// A capsule in some frame: the core segment `a–b` and the radius (a sphere when `a == b`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    /// One end of the core segment.
    pub a: Point3<f64>,
    /// The other end.
    pub b: Point3<f64>,
    /// The radius (m), > 0.
    pub radius: f64,
}

impl Capsule {
    /// The capsule moved by `x`.
    pub fn transformed(&self, x: &Isometry3<f64>) -> Capsule {
        Capsule { a: x * self.a, b: x * self.b, radius: self.radius }
    }

    /// The centre and radius of a sphere that contains the capsule.
    pub fn bounding_sphere(&self) -> (Point3<f64>, f64) {
        (nalgebra_center(&self.a, &self.b), 0.5 * (self.b - self.a).norm() + self.radius)
    }

    /// The distance from `p` to the capsule's surface (negative inside).
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        let t = segment_parameter(&self.a, &self.b, p);
        (p - lerp(&self.a, &self.b, t)).norm() - self.radius
    }
}

fn nalgebra_center(a: &Point3<f64>, b: &Point3<f64>) -> Point3<f64> {
    Point3::from((a.coords + b.coords) * 0.5)
}

/// An axis-aligned box, as its centre and half extents: the broad phase's bound on a core
/// segment or an obstacle (docs/collision.md, "Broad phase").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// The centre.
    pub centre: Point3<f64>,
    /// Half the side lengths, ≥ 0.
    pub half: Vector3<f64>,
}

impl Aabb {
    /// The smallest box containing the segment `a–b` (its centre is the segment's midpoint).
    #[inline]
    pub fn of_segment(a: &Point3<f64>, b: &Point3<f64>) -> Aabb {
        Aabb { centre: nalgebra_center(a, b), half: (b - a).abs() * 0.5 }
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &Aabb) -> Aabb {
        let lo = (self.centre.coords - self.half).inf(&(other.centre.coords - other.half));
        let hi = (self.centre.coords + self.half).sup(&(other.centre.coords + other.half));
        Aabb { centre: Point3::from((lo + hi) * 0.5), half: (hi - lo) * 0.5 }
    }

    /// The squared distance between two boxes: 0 when they overlap, NaN when either is not
    /// finite (so that a NaN pose is never skipped). Any two points, one in each box, are at
    /// least its square root apart.
    #[inline]
    pub fn gap_squared(&self, other: &Aabb) -> f64 {
        let mut sum = 0.0;
        for k in 0..3 {
            let d = (self.centre[k] - other.centre[k]).abs() - self.half[k] - other.half[k];
            // max(d, 0), exact, and NaN stays NaN (f64::max would drop it).
            let gap = 0.5 * (d + d.abs());
            sum += gap * gap;
        }
        sum
    }
}

/// Whether a gap whose square is `gap_squared` is at least `t` (> 0), or, for `t ≤ 0`, whether
/// there is a gap at all; false for NaN.
#[inline]
pub(crate) fn gap_at_least(gap_squared: f64, t: f64) -> bool {
    if t > 0.0 { gap_squared >= t * t } else { gap_squared > 0.0 }
}

/// How far above the caller's bound a box or cylinder search must find its own lower bound
/// before it stops early (see `capsule_obstacle_below`), relative to 1 + |bound|.
const EARLY_STOP_MARGIN: f64 = 1e-12;

/// Slack added to a bounding box's half extents so that rounding in the boxes and in the
/// distances they bound cannot make a skipped pair nearer than its bound: an absolute nanometre
/// and a relative 1e-12 of the coordinates.
fn rounding_allowance(centre: &Point3<f64>, half: &Vector3<f64>) -> f64 {
    1e-9 + 1e-12 * (centre.coords.abs().max() + half.max())
}

/// An obstacle's shape in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObstacleShape {
    /// A ball of this radius.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box with these half side lengths, centred on the frame's origin.
    Box {
        /// Half the side lengths along x, y, z (m).
        half: Vector3<f64>,
    },
    /// A capsule along the local z axis.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half the length of the core segment (m).
        half_length: f64,
    },
    /// A capped cylinder along the local z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half the length (m).
        half_length: f64,
    },
    /// The half-space z ≤ 0 of the frame: the free side is +z.
    HalfSpace,
}

/// An obstacle: a shape at a pose in the rig's base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Pose of the shape's frame in the base frame.
    pub pose: Isometry3<f64>,
    /// The shape.
    pub shape: ObstacleShape,
}

impl Obstacle {
    /// Radius of a sphere about the pose's origin that contains the shape (infinite for a
    /// half-space).
    pub fn bounding_radius(&self) -> f64 {
        match self.shape {
            ObstacleShape::Sphere { radius } => radius,
            ObstacleShape::Box { half } => half.norm(),
            ObstacleShape::Capsule { radius, half_length } => radius + half_length,
            ObstacleShape::Cylinder { radius, half_length } => radius.hypot(half_length),
            ObstacleShape::HalfSpace => f64::INFINITY,
        }
    }

    /// An axis-aligned box in the base frame that contains the shape, grown by a rounding
    /// allowance; `None` for a half-space (unbounded; its exact distance is as cheap as a box
    /// test anyway).
    pub fn aabb(&self) -> Option<Aabb> {
        let r = self.pose.rotation.to_rotation_matrix();
        let r = r.matrix();
        let axis = r.column(2).abs();
        let half = match self.shape {
            ObstacleShape::Sphere { radius } => Vector3::repeat(radius),
            // Each base axis sees the box's three half sides through |R|.
            ObstacleShape::Box { half } => r.abs() * half,
            ObstacleShape::Capsule { radius, half_length } => axis * half_length + Vector3::repeat(radius),
            // The end discs reach radius·√(1 − aₖ²) along base axis k.
            ObstacleShape::Cylinder { radius, half_length } => {
                axis * half_length + axis.map(|a| radius * (1.0 - a * a).max(0.0).sqrt())
            }
            ObstacleShape::HalfSpace => return None,
        };
        let centre = Point3::from(self.pose.translation.vector);
        let pad = rounding_allowance(&centre, &half);
        Some(Aabb { centre, half: half.add_scalar(pad) })
    }

    /// A lower bound of the distance from the capsule whose bounding sphere is `(c, r)` to
    /// this obstacle, cheap enough to skip far pairs with: the shape's signed distance at `c`
    /// minus `r` (φ is 1-Lipschitz, so no point of the sphere is nearer).
    pub fn lower_bound(&self, c: &Point3<f64>, r: f64) -> f64 {
        let local = self.pose.inverse_transform_point(c);
        sdf(&self.shape, &local).0 - r
    }
}

/// The closest approach of a capsule A to another shape B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Signed distance (m): negative when they overlap (minus the penetration depth along the
    /// normal for a box or cylinder; minus the overlap of the cores' distance and radii for
    /// spheres and capsules).
    pub distance: f64,
    /// The point of A's core segment closest to B.
    pub point_a: Point3<f64>,
    /// For a capsule B: the point of B's core closest to A (otherwise equal to `point_a`).
    pub point_b: Point3<f64>,
    /// The direction from A towards B along which the distance changes: moving A's core point
    /// by δ changes the distance by `−normal·δ`, moving B's by δ changes it by `normal·δ`. A
    /// unit vector, except where a core's deepest point inside a box or cylinder lies on a
    /// crease: there it is the combination of the two faces' normals that is the distance's
    /// gradient (shorter than 1).
    pub normal: Vector3<f64>,
}

/// The parameter `t ∈ [0, 1]` of the point of segment `a–b` closest to `p`.
pub fn segment_parameter(a: &Point3<f64>, b: &Point3<f64>, p: &Point3<f64>) -> f64 {
    let u = b - a;
    let l2 = u.norm_squared();
    if l2 <= f64::MIN_POSITIVE {
        return 0.0;
    }
    ((p - a).dot(&u) / l2).clamp(0.0, 1.0)
}

fn lerp(a: &Point3<f64>, b: &Point3<f64>, t: f64) -> Point3<f64> {
    a + (b - a) * t
}

/// Closest points of segments `p1–q1` and `p2–q2` (Ericson, *Real-Time Collision Detection*,
/// §5.1.9): returns the two points.
pub fn closest_segment_segment(
    p1: &Point3<f64>,
    q1: &Point3<f64>,
    p2: &Point3<f64>,
    q2: &Point3<f64>,
) -> (Point3<f64>, Point3<f64>) {
    const EPS: f64 = 1e-300;
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let (s, t);
    if a <= EPS && e <= EPS {
        return (*p1, *p2);
    }
    if a <= EPS {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= EPS {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 0.0 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p1 + d1 * s, p2 + d2 * t)
}

/// A unit vector perpendicular to `u` (any, if `u` is zero).
fn perpendicular(u: &Vector3<f64>) -> Vector3<f64> {
    let k = if u.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let p = u.cross(&k);
    let n = p.norm();
    if n > 0.0 { p / n } else { Vector3::z() }
}

/// Unit direction from `from` to `to`; where they coincide, one perpendicular to `axis`.
fn direction(from: &Point3<f64>, to: &Point3<f64>, axis: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let v = to - from;
    let l = v.norm();
    if l > 0.0 { (l, v / l) } else { (0.0, perpendicular(axis)) }
}

/// Signed distance between two capsules (both in the same frame).
pub fn capsule_capsule(a: &Capsule, b: &Capsule) -> Approach {
    let (pa, pb) = closest_segment_segment(&a.a, &a.b, &b.a, &b.b);
    let axis = (a.b - a.a).cross(&(b.b - b.a));
    let axis = if axis.norm_squared() > 0.0 { axis } else { a.b - a.a };
    let (l, n) = direction(&pa, &pb, &axis);
    Approach { distance: l - a.radius - b.radius, point_a: pa, point_b: pb, normal: n }
}

/// Signed distance between a capsule and an obstacle (both in the base frame).
pub fn capsule_obstacle(c: &Capsule, o: &Obstacle) -> Approach {
    capsule_obstacle_below(c, o, f64::INFINITY)
}

/// [`capsule_obstacle`], allowed to stop early once the distance is known to be at least
/// `above`: the approach then has a `distance` ≥ `above` that is only a lower bound (and a
/// meaningless witness). For skipping pairs beyond the margin, or beyond the smallest
/// clearance found so far.
pub fn capsule_obstacle_below(c: &Capsule, o: &Obstacle, above: f64) -> Approach {
    match o.shape {
        ObstacleShape::Sphere { radius } => {
            let centre = Point3::from(o.pose.translation.vector);
            let p = lerp(&c.a, &c.b, segment_parameter(&c.a, &c.b, &centre));
            let (l, n) = direction(&p, &centre, &(c.b - c.a));
            Approach { distance: l - radius - c.radius, point_a: p, point_b: p, normal: n }
        }
        ObstacleShape::Capsule { radius, half_length } => {
            let axis = o.pose.rotation * Vector3::z() * half_length;
            let centre = Point3::from(o.pose.translation.vector);
            let other = Capsule { a: centre - axis, b: centre + axis, radius };
            let mut ap = capsule_capsule(c, &other);
            ap.point_b = ap.point_a;
            ap
        }
        ObstacleShape::HalfSpace => {
            let m = o.pose.rotation * Vector3::z();
            let origin = Point3::from(o.pose.translation.vector);
            let (fa, fb) = (m.dot(&(c.a - origin)), m.dot(&(c.b - origin)));
            let (p, f) = if fa <= fb { (c.a, fa) } else { (c.b, fb) };
            Approach { distance: f - c.radius, point_a: p, point_b: p, normal: -m }
        }
        ObstacleShape::Box { .. } | ObstacleShape::Cylinder { .. } => {
            let inv = o.pose.inverse();
            let (la, lb) = (inv * c.a, inv * c.b);
            // In the shape's frame its box is tight: a gap from the core's box to it of at least
            // `above` plus the radius settles a far pair before any search.
            let half = match o.shape {
                ObstacleShape::Box { half } => half,
                ObstacleShape::Cylinder { radius, half_length } => Vector3::new(radius, radius, half_length),
                _ => unreachable!("a box or a cylinder"),
            };
            let shape =
                Aabb { centre: Point3::origin(), half: half.add_scalar(rounding_allowance(&Point3::origin(), &half)) };
            let gap_squared = Aabb::of_segment(&la, &lb).gap_squared(&shape);
            if above < f64::INFINITY && gap_at_least(gap_squared, above + c.radius) {
                let distance = above.max(gap_squared.sqrt() - c.radius);
                return Approach { distance, point_a: c.a, point_b: c.a, normal: Vector3::zeros() };
            }
            // The search may stop once its lower bound reaches `above`, but that bound is one
            // only up to rounding: a pair within an ulp of `above` (two links pressed equally
            // deep into one box) could stop there and lose a tie it wins exactly, so
            // `clearance` would name another pair than the exhaustive minimum (found by
            // `broad_phase.rs`). A margin far above rounding keeps such pairs searching to the
            // end, which gives the same bits as a search without a bound.
            let stop = above + c.radius + EARLY_STOP_MARGIN * (1.0 + above.abs());
            let (phi, grad, t) = minimise_along(&la, &lb, stop, |p| sdf(&o.shape, p));
            let p = lerp(&c.a, &c.b, t);
            Approach { distance: phi - c.radius, point_a: p, point_b: p, normal: -(o.pose.rotation * grad) }
        }
    }
}

/// The signed-distance function of a box or cylinder in its own frame and its gradient (a unit
/// vector; on a crease or at the centre, one of the subgradients).
pub fn sdf(shape: &ObstacleShape, p: &Point3<f64>) -> (f64, Vector3<f64>) {
    let sign = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
    match *shape {
        ObstacleShape::Box { half } => {
            let q = Vector3::new(p.x.abs() - half.x, p.y.abs() - half.y, p.z.abs() - half.z);
            let o = q.map(|x| x.max(0.0));
            let l = o.norm();
            if l > 0.0 {
                let g = Vector3::new(sign(p.x) * o.x, sign(p.y) * o.y, sign(p.z) * o.z) / l;
                (l, g)
            } else {
                let k = if q.x >= q.y && q.x >= q.z {
                    0
                } else if q.y >= q.z {
                    1
                } else {
                    2
                };
                let mut g = Vector3::zeros();
                g[k] = sign(p[k]);
                (q[k], g)
            }
        }
        ObstacleShape::Cylinder { radius, half_length } => {
            let rho = p.x.hypot(p.y);
            let radial = if rho > 0.0 { Vector3::new(p.x / rho, p.y / rho, 0.0) } else { Vector3::x() };
            let axial = Vector3::new(0.0, 0.0, sign(p.z));
            let (dr, dz) = (rho - radius, p.z.abs() - half_length);
            if dr > 0.0 || dz > 0.0 {
                let (er, ez) = (dr.max(0.0), dz.max(0.0));
                let l = er.hypot(ez);
                (l, (radial * er + axial * ez) / l)
            } else if dr > dz {
                (dr, radial)
            } else {
                (dz, axial)
            }
        }
        ObstacleShape::Sphere { radius } => {
            let l = p.coords.norm();
            (l - radius, if l > 0.0 { p.coords / l } else { Vector3::x() })
        }
        ObstacleShape::Capsule { radius, half_length } => {
            let z = p.z.clamp(-half_length, half_length);
            let v = p.coords - Vector3::new(0.0, 0.0, z);
            let l = v.norm();
            (l - radius, if l > 0.0 { v / l } else { Vector3::x() })
        }
        ObstacleShape::HalfSpace => (p.z, Vector3::z()),
    }
}

/// Minimises the convex `φ` along the segment `a–b`: the value, the gradient of the minimum
/// with respect to moving the segment, and the parameter `t`; or, once the minimum is known to
/// be at least `above`, that bound (the witness then meaningless).
///
/// A safeguarded cutting-plane search: φ lies above its tangents, so the crossing of the
/// tangents at the ends of the bracket (where the directional derivative is negative, and
/// non-negative) bounds the minimum from below, and φ there bounds it from above. The next point
/// is that crossing (bisection when it falls near an end of the bracket), until the bounds meet
/// within 1e-13, the bracket is 1e-12 wide, or 64 steps. On the pieces where a box's or
/// cylinder's φ is linear (inside it) the crossing is the minimum at once. Where the minimum
/// sits on a crease of φ (inside a box, the segment's deepest point lies where two faces are
/// equally near), the gradients just either side, g₋ and g₊, are combined as `λg₋ + (1−λ)g₊`
/// with zero derivative along the segment: by Danskin's theorem, the gradient of the minimum.
fn minimise_along(
    a: &Point3<f64>,
    b: &Point3<f64>,
    above: f64,
    phi: impl Fn(&Point3<f64>) -> (f64, Vector3<f64>),
) -> (f64, Vector3<f64>, f64) {
    let u = b - a;
    let at = |t: f64| {
        let (f, g) = phi(&lerp(a, b, t));
        (f, g, t)
    };
    if u.norm_squared() <= f64::MIN_POSITIVE {
        return at(0.0);
    }
    let start = at(0.0);
    if start.1.dot(&u) >= 0.0 {
        return start;
    }
    let end = at(1.0);
    if end.1.dot(&u) <= 0.0 {
        return end;
    }
    let (mut lo, mut hi) = (start, end);
    let mut best = if start.0 <= end.0 { start } else { end };
    for _ in 0..64 {
        let (dl, dh) = (lo.1.dot(&u), hi.1.dot(&u));
        let cross = (hi.0 - lo.0 + dl * lo.2 - dh * hi.2) / (dl - dh);
        let bound = lo.0 + dl * (cross - lo.2);
        if bound >= above {
            return (bound, lo.1, lo.2);
        }
        let width = hi.2 - lo.2;
        if best.0 - bound <= 1e-13 || width <= 1e-12 {
            break;
        }
        let t = if cross > lo.2 + 0.01 * width && cross < hi.2 - 0.01 * width { cross } else { 0.5 * (lo.2 + hi.2) };
        let m = at(t);
        if m.0 < best.0 {
            best = m;
        }
        if m.1.dot(&u) < 0.0 {
            lo = m;
        } else {
            hi = m;
        }
    }
    // The gradient of the minimum: φ's own where it is smooth (zero derivative along the
    // segment), else Danskin's combination of the two sides'.
    let t = best.2;
    let eps = 1e-9;
    let (minus, plus) = (at((t - eps).max(0.0)), at((t + eps).min(1.0)));
    let (dm, dp) = (minus.1.dot(&u), plus.1.dot(&u));
    if dm < 0.0 && dp > 0.0 && (plus.1 - minus.1).norm() > 1e-6 {
        let w = dp / (dp - dm);
        return (best.0, minus.1 * w + plus.1 * (1.0 - w), t);
    }
    best
}
