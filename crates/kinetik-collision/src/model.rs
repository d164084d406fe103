//! The collision model of a rig: its bodies (capsules on links), the obstacles, and the pairs
//! checked (docs/collision.md, "Pairs").

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use kinetik_core::nalgebra::{Isometry3, Point3, Vector3};
use kinetik_core::{Actuation, JointKind, Kinematics, LinkId, Rig};
use kinetik_urdf::{Geometry, Urdf};

use crate::error::{CollisionError, MeshError};
use crate::fit::bounding_capsule;
use crate::geometry::{Aabb, Approach, Capsule, Obstacle, capsule_capsule, capsule_obstacle_below, gap_at_least};
use crate::mesh;

/// The most `<collision>` elements a model takes: 1000 (self pairs grow as their square; real
/// robots have tens).
pub const MAX_BODIES: usize = 1000;

/// The most obstacles a model takes: 10 000 (every evaluation bounds every pair).
pub const MAX_OBSTACLES: usize = 10_000;

/// A piece of the robot: a conservative capsule fixed to a rig link.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The link it belongs to (its name in the URDF; it may be a link outside the rig, carried
    /// by `anchor`).
    pub link: String,
    /// The rig link that carries it.
    pub anchor: LinkId,
    /// The capsule in `anchor`'s frame.
    pub capsule: Capsule,
}

/// The second member of a [`Pair`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Other {
    /// Another body (self-collision), by index.
    Body(usize),
    /// An obstacle, by index.
    Obstacle(usize),
}

/// A pair whose clearance is checked: body `a` against `b`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pair {
    /// The body, by index.
    pub a: usize,
    /// What it is checked against.
    pub b: Other,
}

/// How a [`CollisionModel`] is built from a URDF.
#[derive(Debug, Clone, Default)]
pub struct CollisionOptions {
    /// Folders `package://PKG/...` is resolved in, as `DIR/PKG/...`, before `ROS_PACKAGE_PATH`.
    pub package_paths: Vec<PathBuf>,
    /// The value of `ROS_PACKAGE_PATH` to use (`None`: not used). The CLI passes the
    /// environment's.
    pub ros_package_path: Option<String>,
    /// Check the robot's links against each other.
    pub self_collision: bool,
    /// Link pairs never checked against each other (an SRDF's `<disable_collisions>`).
    pub disabled: Vec<(String, String)>,
}

/// Bodies, obstacles and pairs: everything a clearance needs, immutable once built.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    bodies: Vec<Body>,
    obstacles: Vec<Obstacle>,
    obstacle_names: Vec<String>,
    pairs: Vec<Pair>,
    /// Self pairs left out because they overlap at the reference pose (link names).
    overlapping: Vec<(String, String)>,
    /// Each obstacle's box in the base frame (`None`: unbounded), for the broad phase.
    obstacle_boxes: Vec<Option<Aabb>>,
    /// The box holding every bounded obstacle's box (`None`: no bounded obstacle): a body
    /// beyond it skips them all with one test.
    scene_box: Option<Aabb>,
    /// How many pairs are obstacle pairs: they come first, one block of every obstacle in
    /// order per body.
    obstacle_pairs: usize,
    /// Half of each body's core length, grown against rounding: the radius of the sphere about
    /// the core's midpoint that holds the core, for the self pairs' sphere test.
    half_lengths: Vec<f64>,
}

impl CollisionModel {
    /// The model of `rig` (built from `urdf`) with every `<collision>` element as a capsule,
    /// the obstacles (named `obstacle 1`, `obstacle 2`, … in order), and the pairs of
    /// `options` (docs/collision.md). Errors: a mesh not found or unreadable, naming the URDF
    /// line and the paths tried; an SRDF pair naming an unknown link.
    pub fn from_urdf(
        urdf: &Urdf,
        rig: &Rig,
        obstacles: Vec<Obstacle>,
        options: &CollisionOptions,
    ) -> Result<Self, CollisionError> {
        let file = urdf.file().map_or_else(|| "<string>".to_owned(), |p| p.display().to_string());
        let dir = urdf.file().and_then(Path::parent).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        if urdf.collisions().len() > MAX_BODIES {
            return Err(CollisionError::Invalid(format!(
                "{file}: {} <collision> elements, more than the {MAX_BODIES} kinetik checks",
                urdf.collisions().len()
            )));
        }
        if obstacles.len() > MAX_OBSTACLES {
            return Err(CollisionError::Invalid(format!(
                "{} obstacles, more than the {MAX_OBSTACLES} kinetik checks",
                obstacles.len()
            )));
        }
        let mut bodies = Vec::new();
        for e in urdf.collisions() {
            let Some((anchor, offset)) = urdf.attachment(rig, &e.link) else { continue };
            let local = element_capsule(&e.geometry, &e.origin, |filename, scale| {
                let tried =
                    mesh::candidates(filename, &dir, &options.package_paths, options.ros_package_path.as_deref());
                let mesh_err = |reason: String, tried: Vec<PathBuf>| {
                    CollisionError::Mesh(Box::new(MeshError {
                        file: file.clone(),
                        line: e.line,
                        link: e.link.clone(),
                        filename: filename.to_owned(),
                        tried,
                        reason,
                    }))
                };
                let Some(found) = tried.iter().find(|p| p.exists()) else {
                    let reason = if tried.is_empty() {
                        "no --package-path or ROS_PACKAGE_PATH to resolve package:// in".to_owned()
                    } else {
                        "not found".to_owned()
                    };
                    return Err(mesh_err(reason, tried));
                };
                mesh::read_vertices(found, scale).map_err(|reason| mesh_err(reason, vec![found.clone()]))
            })?;
            bodies.push(Body { link: e.link.clone(), anchor, capsule: local.transformed(&offset) });
        }
        let known: HashSet<&str> = urdf.link_names().collect();
        for (a, b) in &options.disabled {
            for l in [a, b] {
                if !known.contains(l.as_str()) {
                    return Err(CollisionError::UnknownLink { link: l.clone(), what: "a disabled pair" });
                }
            }
        }
        let adjacent = |a: &str, b: &str| urdf.adjacent(a, b);
        Ok(Self::new(rig, bodies, obstacles, options.self_collision, &options.disabled, adjacent))
    }

    /// A model from bodies given directly. Obstacle pairs: every body some parameter moves
    /// against every obstacle. Self pairs (if `self_collision`): bodies on different links
    /// whose relative pose depends on θ, not adjacent (by `adjacent` on link names, or joined
    /// by one joint once fixed joints are merged), not `disabled`, and not overlapping at the
    /// reference pose (the zero pose clamped into the limits), which are listed by
    /// [`overlapping_at_reference`](Self::overlapping_at_reference).
    pub fn new(
        rig: &Rig,
        bodies: Vec<Body>,
        obstacles: Vec<Obstacle>,
        self_collision: bool,
        disabled: &[(String, String)],
        adjacent: impl Fn(&str, &str) -> bool,
    ) -> Self {
        let moved_by: Vec<Vec<usize>> =
            bodies.iter().map(|b| (0..rig.dof()).filter(|&d| rig.dof_moves_link(d, b.anchor)).collect()).collect();
        let mut pairs = Vec::new();
        for (i, _) in bodies.iter().enumerate() {
            if moved_by[i].is_empty() {
                continue;
            }
            pairs.extend((0..obstacles.len()).map(|o| Pair { a: i, b: Other::Obstacle(o) }));
        }
        let mut overlapping = Vec::new();
        if self_collision {
            let mut q = rig.zero_pose();
            rig.clamp(&mut q);
            let mut k = Kinematics::new(rig);
            k.update_unchecked(rig, &q);
            let off: HashSet<(&str, &str)> =
                disabled.iter().flat_map(|(a, b)| [(a.as_str(), b.as_str()), (b.as_str(), a.as_str())]).collect();
            let mut seen_overlap = HashSet::new();
            for i in 0..bodies.len() {
                for j in i + 1..bodies.len() {
                    let (a, b) = (&bodies[i], &bodies[j]);
                    if a.link == b.link
                        || moved_by[i] == moved_by[j]
                        || off.contains(&(a.link.as_str(), b.link.as_str()))
                        || adjacent(&a.link, &b.link)
                        || merged_adjacent(rig, a.anchor, b.anchor)
                    {
                        continue;
                    }
                    let ap = capsule_capsule(
                        &a.capsule.transformed(k.frame(a.anchor)),
                        &b.capsule.transformed(k.frame(b.anchor)),
                    );
                    if ap.distance < 0.0 {
                        if seen_overlap.insert((a.link.clone(), b.link.clone())) {
                            overlapping.push((a.link.clone(), b.link.clone()));
                        }
                        continue;
                    }
                    pairs.push(Pair { a: i, b: Other::Body(j) });
                }
            }
        }
        let obstacle_names = (1..=obstacles.len()).map(|i| format!("obstacle {i}")).collect();
        let obstacle_boxes: Vec<Option<Aabb>> = obstacles.iter().map(Obstacle::aabb).collect();
        let scene_box = obstacle_boxes.iter().flatten().copied().reduce(|a, b| a.union(&b));
        let obstacle_pairs = pairs.iter().take_while(|p| matches!(p.b, Other::Obstacle(_))).count();
        debug_assert!(pairs[obstacle_pairs..].iter().all(|p| matches!(p.b, Other::Body(_))));
        let half_lengths = bodies
            .iter()
            .map(|b| {
                let h = 0.5 * (b.capsule.b - b.capsule.a).norm();
                h * (1.0 + 1e-12) + 1e-9
            })
            .collect();
        CollisionModel {
            bodies,
            obstacles,
            obstacle_names,
            pairs,
            overlapping,
            obstacle_boxes,
            scene_box,
            obstacle_pairs,
            half_lengths,
        }
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The pairs checked.
    pub fn pairs(&self) -> &[Pair] {
        &self.pairs
    }

    /// Self pairs left out because they overlap at the reference pose, by link names.
    pub fn overlapping_at_reference(&self) -> &[(String, String)] {
        &self.overlapping
    }

    /// The names of pair `index`'s members: a link, and a link or `obstacle N`.
    pub fn pair_names(&self, index: usize) -> (&str, &str) {
        let p = self.pairs[index];
        let b = match p.b {
            Other::Body(j) => self.bodies[j].link.as_str(),
            Other::Obstacle(o) => self.obstacle_names[o].as_str(),
        };
        (self.bodies[p.a].link.as_str(), b)
    }

    /// Body `i`'s capsule in the base frame, for the frames `k`.
    #[inline]
    pub fn world_capsule(&self, k: &Kinematics, i: usize) -> Capsule {
        let b = &self.bodies[i];
        b.capsule.transformed(k.frame(b.anchor))
    }

    /// The bodies placed by the frames `k`, for a sweep over the pairs.
    pub fn placed<'a>(&'a self, k: &'a Kinematics) -> Placed<'a> {
        let mut cache = [Capsule { a: Point3::origin(), b: Point3::origin(), radius: 0.0 }; CACHE];
        let cached = self.bodies.len() <= CACHE;
        if cached {
            for (i, c) in cache.iter_mut().enumerate().take(self.bodies.len()) {
                *c = self.world_capsule(k, i);
            }
        }
        Placed { model: self, k, cache, cached }
    }

    /// The bodies placed on demand, for one pair (a sweep over many uses [`placed`](Self::placed)).
    fn unplaced<'a>(&'a self, k: &'a Kinematics) -> Placed<'a> {
        let empty = Capsule { a: Point3::origin(), b: Point3::origin(), radius: 0.0 };
        Placed { model: self, k, cache: [empty; CACHE], cached: false }
    }

    /// Whether the broad phase settles that pair `index`'s clearance is at least `limit` for the
    /// frames `k`, without computing it (see [`Placed::skips`]).
    pub fn skips(&self, k: &Kinematics, index: usize, limit: f64) -> bool {
        self.unplaced(k).skips(index, limit)
    }

    /// Pair `index`'s closest approach for the frames `k` (base frame).
    pub fn approach(&self, k: &Kinematics, index: usize) -> Approach {
        self.unplaced(k).approach(index, f64::INFINITY)
    }

    /// Whether any pair overlaps (clearance < 0, or NaN) for the frames `k`.
    pub fn overlaps(&self, k: &Kinematics) -> bool {
        let p = self.placed(k);
        // NaN counts as overlapping: it is never ≥ 0.
        let apart = |d: f64| d >= 0.0;
        (0..self.pairs.len()).any(|i| !p.skips(i, 0.0) && !apart(p.approach(i, 0.0).distance))
    }

    /// The smallest clearance over every pair and the pair, for the frames `k`; `None`
    /// without pairs. Pairs whose lower bound exceeds the smallest so far are skipped.
    pub fn clearance(&self, k: &Kinematics) -> Option<(f64, usize)> {
        let p = self.placed(k);
        let mut best: Option<(f64, usize)> = None;
        let consider = |i: usize, best: &mut Option<(f64, usize)>| {
            let d = p.approach(i, best.map_or(f64::INFINITY, |(d, _)| d)).distance;
            if best.is_none_or(|(b, _)| d < b || d.is_nan()) {
                *best = Some((d, i));
            }
        };
        // The pairs in order, skipped exactly as `skips` would skip them, but with each body's
        // core box formed once for all its obstacle pairs (they come body by body).
        let n = self.obstacles.len();
        for start in (0..self.obstacle_pairs).step_by(n.max(1)) {
            let body = p.capsule(self.pairs[start].a);
            let core = Aabb::of_segment(&body.a, &body.b);
            for (o, bounds) in self.obstacle_boxes.iter().enumerate() {
                if let (Some(b), Some((limit, _))) = (bounds, best)
                    && gap_at_least(core.gap_squared(b), limit + body.radius)
                {
                    continue;
                }
                consider(start + o, &mut best);
            }
        }
        for i in self.obstacle_pairs..self.pairs.len() {
            if best.is_some_and(|(limit, _)| p.skips(i, limit)) {
                continue;
            }
            consider(i, &mut best);
        }
        best
    }
}

/// Bodies placed in the base frame once per sweep (kept on the stack for up to 48 bodies).
pub struct Placed<'a> {
    model: &'a CollisionModel,
    k: &'a Kinematics,
    cache: [Capsule; CACHE],
    cached: bool,
}

/// Bodies whose placed capsules a sweep keeps on the stack.
const CACHE: usize = 48;

impl Placed<'_> {
    #[inline]
    fn capsule(&self, i: usize) -> Capsule {
        if self.cached { self.cache[i] } else { self.model.world_capsule(self.k, i) }
    }

    /// Whether pair `index`'s clearance is known to be at least `limit` from bounding volumes
    /// alone (the broad phase; docs/collision.md, "Broad phase"). Never true for a pair nearer
    /// than `limit`, nor for a pose that is not finite. Obstacle pairs: the gap from the box of
    /// the body's core to the obstacle's box in the base frame, less the body's radius. Self
    /// pairs: the gap between the two cores' boxes, or the distance of the cores' midpoints
    /// less their half lengths, less both radii.
    #[inline]
    pub fn skips(&self, index: usize, limit: f64) -> bool {
        let p = self.model.pairs[index];
        let a = self.capsule(p.a);
        let core = Aabb::of_segment(&a.a, &a.b);
        match p.b {
            Other::Obstacle(o) => match &self.model.obstacle_boxes[o] {
                Some(b) => gap_at_least(core.gap_squared(b), limit + a.radius),
                None => false,
            },
            Other::Body(j) => {
                let b = self.capsule(j);
                let other = Aabb::of_segment(&b.a, &b.b);
                let t = limit + a.radius + b.radius;
                if gap_at_least(core.gap_squared(&other), t) {
                    return true;
                }
                let reach = t + self.model.half_lengths[p.a] + self.model.half_lengths[j];
                reach > 0.0 && (core.centre - other.centre).norm_squared() >= reach * reach
            }
        }
    }

    /// Calls `visit` with the index of every pair, in order, that [`skips`](Self::skips) would
    /// not skip at `limit`, with less work: each body's core box is formed once, and a body
    /// beyond the box of all bounded obstacles skips them all with one test.
    #[inline]
    pub fn candidates(&self, limit: f64, mut visit: impl FnMut(usize)) {
        let m = self.model;
        let n = m.obstacles.len();
        for start in (0..m.obstacle_pairs).step_by(n.max(1)) {
            let body = self.capsule(m.pairs[start].a);
            let core = Aabb::of_segment(&body.a, &body.b);
            let t = limit + body.radius;
            let near_scene = m.scene_box.is_some_and(|b| !gap_at_least(core.gap_squared(&b), t));
            for (o, bounds) in m.obstacle_boxes.iter().enumerate() {
                let skip = match bounds {
                    Some(b) => !near_scene || gap_at_least(core.gap_squared(b), t),
                    None => false,
                };
                if !skip {
                    visit(start + o);
                }
            }
        }
        for i in m.obstacle_pairs..m.pairs.len() {
            if !self.skips(i, limit) {
                visit(i);
            }
        }
    }

    /// Pair `index`'s closest approach; may stop early (with a distance ≥ `above` that is only
    /// a bound) once it is known to be at least `above`.
    #[inline]
    pub fn approach(&self, index: usize, above: f64) -> Approach {
        let p = self.model.pairs[index];
        let a = self.capsule(p.a);
        match p.b {
            Other::Obstacle(o) => capsule_obstacle_below(&a, &self.model.obstacles[o], above),
            Other::Body(j) => capsule_capsule(&a, &self.capsule(j)),
        }
    }
}

/// Whether two rig links are joined by one movable joint once fixed joints are merged.
fn merged_adjacent(rig: &Rig, a: LinkId, b: LinkId) -> bool {
    let group = |l: LinkId| -> LinkId {
        let mut cur = l;
        while let Some(j) = rig.links()[cur.index()].parent_joint {
            let joint = &rig.joints()[j.index()];
            if matches!(joint.kind, JointKind::Fixed) || matches!(joint.actuation, Actuation::None) {
                cur = joint.parent;
            } else {
                break;
            }
        }
        cur
    };
    let (ga, gb) = (group(a), group(b));
    let parent_group = |g: LinkId| rig.parent_link(g).map(group);
    parent_group(ga) == Some(gb) || parent_group(gb) == Some(ga)
}

/// The capsule of one `<collision>` element in its link's frame. `mesh` reads a mesh's
/// vertices (file name, scale).
fn element_capsule(
    geometry: &Geometry,
    origin: &Isometry3<f64>,
    mesh: impl FnOnce(&str, &Vector3<f64>) -> Result<Vec<Point3<f64>>, CollisionError>,
) -> Result<Capsule, CollisionError> {
    let axis = |radius: f64, length: f64| Capsule {
        a: origin * Point3::new(0.0, 0.0, -0.5 * length),
        b: origin * Point3::new(0.0, 0.0, 0.5 * length),
        radius,
    };
    Ok(match geometry {
        Geometry::Sphere { radius } => {
            Capsule { a: origin * Point3::origin(), b: origin * Point3::origin(), radius: *radius }
        }
        // A capsule around the cylinder: its caps add `radius` at each end.
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => axis(*radius, *length),
        Geometry::Box { size } => {
            let h = size * 0.5;
            let corners: Vec<Point3<f64>> = (0..8)
                .map(|c| {
                    let s = |bit: usize| if c & bit == 0 { -1.0 } else { 1.0 };
                    origin * Point3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
                })
                .collect();
            bounding_capsule(&corners)
        }
        Geometry::Mesh { filename, scale } => {
            let pts: Vec<Point3<f64>> = mesh(filename, scale)?.into_iter().map(|p| origin * p).collect();
            bounding_capsule(&pts)
        }
    })
}
