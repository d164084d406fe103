//! Links' `<collision>` elements; where their geometry sits on a rig; which links are joined.

use std::collections::HashMap;

use kinetik_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::{JointKind, LENGTH_LIMIT, LinkId, Rig};

use crate::quote::clip;
use crate::{At, Kind, Urdf, UrdfError, xml};

/// One `<collision>` element of a link, in the link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionElement {
    /// The URDF link the element belongs to.
    pub link: String,
    /// `<collision name>`, if the element has one.
    pub name: Option<String>,
    /// 1-based line of the `<collision>` start tag.
    pub line: usize,
    /// `<origin xyz rpy>` of the element: its frame in the link's frame, with the joints' rpy
    /// convention (`R = Rz(yaw)·Ry(pitch)·Rx(roll)`); the identity if absent.
    pub origin: Isometry3<f64>,
    /// The shape, in the element's frame.
    pub geometry: Geometry,
}

/// The shape of a [`CollisionElement`], centred on the element's origin as in URDF.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// `<sphere radius>`.
    Sphere {
        /// Radius (m), > 0.
        radius: f64,
    },
    /// `<box size>`: sides along the local axes.
    Box {
        /// Full side lengths along x, y and z (m), each ≥ 0.
        size: Vector3<f64>,
    },
    /// `<cylinder radius length>`: the axis along the local z axis.
    Cylinder {
        /// Radius (m), > 0.
        radius: f64,
        /// Length along z (m), ≥ 0, from −length/2 to +length/2.
        length: f64,
    },
    /// `<capsule radius length>` (an extension of the URDF spec, as urdf-rs reads it): a cylinder
    /// along the local z axis with a hemisphere of the same radius on each end.
    Capsule {
        /// Radius (m), > 0.
        radius: f64,
        /// Length of the cylinder part along z (m), ≥ 0; the capsule spans length + 2·radius.
        length: f64,
    },
    /// `<mesh filename scale>`: a mesh file, its vertex coordinates multiplied by `scale`.
    Mesh {
        /// The filename exactly as written: `package://…`, `file://…`, relative (to the URDF's
        /// folder, by convention) or absolute. Never empty.
        filename: String,
        /// Per-axis scale factors, each finite and nonzero; `1 1 1` if absent.
        scale: Vector3<f64>,
    },
}

/// The shapes a `<geometry>` may hold, as error messages list them.
const SUPPORTED: &str =
    "<box size>, <cylinder radius length>, <sphere radius>, <capsule radius length>, <mesh filename [scale]>";

/// What a number read from a `<collision>` must be.
#[derive(Debug, Clone, Copy)]
enum Rule {
    /// Any finite number (an `rpy` angle).
    Finite,
    /// A coordinate: finite, within ±[`LENGTH_LIMIT`].
    Coordinate,
    /// A size: finite, ≥ 0, at most [`LENGTH_LIMIT`].
    Size,
    /// A radius: finite, > 0, at most [`LENGTH_LIMIT`].
    Radius,
    /// A scale factor: finite, nonzero, within ±[`LENGTH_LIMIT`].
    Scale,
}

impl Rule {
    /// Why `v` breaks the rule, or `None` if it does not.
    fn check(self, v: f64) -> Option<String> {
        if !v.is_finite() {
            return Some("not a finite number".into());
        }
        let beyond = || Some(format!("beyond ±{LENGTH_LIMIT:e} (kinetik_core::LENGTH_LIMIT)"));
        match self {
            Rule::Finite => None,
            Rule::Size if v < 0.0 => Some("negative; a size must be ≥ 0".into()),
            Rule::Radius if v <= 0.0 => Some("a radius must be > 0".into()),
            Rule::Scale if v == 0.0 => Some("a scale factor must be nonzero".into()),
            _ if v.abs() > LENGTH_LIMIT => beyond(),
            _ => None,
        }
    }
}

/// Reads the elements of one `<collision>`, making errors that name its link.
struct Reader<'r> {
    link: &'r str,
    name: Option<&'r str>,
    at: &'r dyn Fn(usize) -> At,
}

impl Reader<'_> {
    fn fail(&self, field: impl Into<String>, message: impl Into<String>, offset: usize) -> UrdfError {
        UrdfError::Collision {
            link: self.link.to_owned(),
            collision: self.name.map(Box::from),
            field: field.into().into_boxed_str(),
            message: message.into(),
            at: (self.at)(offset),
        }
    }

    /// The required number `attr` of `el`.
    fn number(&self, el: &xml::Element<'_>, attr: &str, rule: Rule) -> Result<f64, UrdfError> {
        let field = format!("<{} {attr}>", el.name);
        let Some(raw) = el.attr(attr) else { return Err(self.fail(field, "is missing", el.start)) };
        let v: f64 =
            raw.trim().parse().map_err(|_| self.fail(&field, format!("is `{}`: not a number", clip(raw)), el.start))?;
        match rule.check(v) {
            Some(why) => Err(self.fail(field, format!("is `{}`: {why}", clip(raw)), el.start)),
            None => Ok(v),
        }
    }

    /// The three numbers of attribute `attr` of `el`, `None` if the attribute is absent.
    fn triple(&self, el: &xml::Element<'_>, attr: &str, rule: Rule) -> Result<Option<Vector3<f64>>, UrdfError> {
        let Some(raw) = el.attr(attr) else { return Ok(None) };
        let field = format!("<{} {attr}>", el.name);
        let tokens: Vec<&str> = raw.split_whitespace().collect();
        let numbers: Vec<f64> = tokens.iter().filter_map(|t| t.parse().ok()).collect();
        if tokens.len() != 3 || numbers.len() != 3 {
            let message = format!("is `{}`: expected three numbers separated by spaces", clip(raw));
            return Err(self.fail(field, message, el.start));
        }
        for ((axis, token), &v) in ["x", "y", "z"].iter().zip(&tokens).zip(&numbers) {
            if let Some(why) = rule.check(v) {
                return Err(self.fail(format!("{field} {axis}"), format!("is `{}`: {why}", clip(token)), el.start));
            }
        }
        Ok(Some(Vector3::new(numbers[0], numbers[1], numbers[2])))
    }
}

/// Reads one `<collision>` element `el` of link `link`; `at` gives the file and line of a byte
/// offset.
pub(crate) fn read(el: &xml::Element<'_>, link: &str, at: &dyn Fn(usize) -> At) -> Result<CollisionElement, UrdfError> {
    let name = el.attr("name");
    let r = Reader { link, name, at };
    let origin = match el.child("origin") {
        Some(o) => {
            let xyz = r.triple(o, "xyz", Rule::Coordinate)?.unwrap_or_default();
            let rpy = r.triple(o, "rpy", Rule::Finite)?.unwrap_or_default();
            // As for joints: nalgebra's from_euler_angles(roll, pitch, yaw) is URDF's rpy.
            Isometry3::from_parts(Translation3::from(xyz), UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z))
        }
        None => Isometry3::identity(),
    };
    let Some(g) = el.child("geometry") else {
        let message = format!("is missing; a <collision> needs a <geometry> holding one of {SUPPORTED}");
        return Err(r.fail("<geometry>", message, el.start));
    };
    let shape = match g.children.as_slice() {
        [] => return Err(r.fail("<geometry>", format!("is empty; it must hold one of {SUPPORTED}"), g.start)),
        [shape] => shape,
        [_, second, ..] => {
            let names: Vec<String> = g.children.iter().take(3).map(|c| format!("<{}>", clip(c.name))).collect();
            let more = if g.children.len() > 3 { ", …" } else { "" };
            let message = format!(
                "holds {} shapes ({}{more}); it must hold one: write one <collision> per shape",
                g.children.len(),
                names.join(", ")
            );
            return Err(r.fail("<geometry>", message, second.start));
        }
    };
    let geometry = match shape.name {
        "sphere" => Geometry::Sphere { radius: r.number(shape, "radius", Rule::Radius)? },
        "box" => match r.triple(shape, "size", Rule::Size)? {
            Some(size) => Geometry::Box { size },
            None => return Err(r.fail("<box size>", "is missing", shape.start)),
        },
        "cylinder" => Geometry::Cylinder {
            radius: r.number(shape, "radius", Rule::Radius)?,
            length: r.number(shape, "length", Rule::Size)?,
        },
        "capsule" => Geometry::Capsule {
            radius: r.number(shape, "radius", Rule::Radius)?,
            length: r.number(shape, "length", Rule::Size)?,
        },
        "mesh" => {
            let filename = match shape.attr("filename") {
                None => return Err(r.fail("<mesh filename>", "is missing", shape.start)),
                Some(f) if f.trim().is_empty() => {
                    return Err(r.fail("<mesh filename>", "is empty; it must name a mesh file", shape.start));
                }
                Some(f) => f.to_owned(),
            };
            let scale = r.triple(shape, "scale", Rule::Scale)?.unwrap_or_else(|| Vector3::repeat(1.0));
            Geometry::Mesh { filename, scale }
        }
        other => {
            let message = format!("holds an unknown shape <{}>; the supported shapes are {SUPPORTED}", clip(other));
            return Err(r.fail("<geometry>", message, shape.start));
        }
    };
    Ok(CollisionElement {
        link: link.to_owned(),
        name: name.map(str::to_owned),
        line: at(el.start).line.unwrap_or(0),
        origin,
        geometry,
    })
}

impl Urdf {
    /// Every `<collision>` element of every `<link>`, in file order.
    pub fn collisions(&self) -> &[CollisionElement] {
        &self.collisions
    }

    /// Where link `link`'s geometry sits on a rig built from this URDF ([`chain`](Urdf::chain),
    /// [`chains`](Urdf::chains) or [`whole_tree`](Urdf::whole_tree)): the rig link it is rigidly
    /// attached to, and the fixed transform from that rig link's frame to `link`'s frame (so
    /// `link`'s pose is the rig link's pose times it).
    ///
    /// - A link in the rig is attached to itself, with the identity.
    /// - A link below a rig link but not in the rig (a camera or finger hanging off a chain
    ///   link, a tool frame past the tip) is attached to its nearest ancestor in the rig.
    /// - A link that is not below any rig link (the base's ancestors and their other branches)
    ///   is attached to the rig's root ([`LinkId::ROOT`]), the transform computed through the
    ///   lowest common ancestor of the two.
    ///
    /// Joints on the way are not in the rig; each is held at 0 clamped into its `<limit>`
    /// (continuous joints at 0, floating and planar ones at their origin). A `<mimic>` joint is
    /// held the same way, at its own 0 clamped into its own limits: a fixed transform cannot
    /// follow a leader.
    ///
    /// `None` if this URDF has no link `link`, or if the rig is not one of this URDF's (its root
    /// is no link here).
    pub fn attachment(&self, rig: &Rig, link: &str) -> Option<(LinkId, Isometry3<f64>)> {
        let start = *self.link_index.get(link)?;
        let in_rig = |l: usize| rig.link_id(&self.links[l].name).ok();
        // Up from `link` to the first link in the rig: t = T(that link → `link`).
        let mut t = Isometry3::identity();
        let mut cur = start;
        loop {
            if let Some(id) = in_rig(cur) {
                return Some((id, t));
            }
            let Some(j) = self.parent_joint[cur] else { break };
            t = self.held(j) * t;
            cur = self.joints[j].parent;
        }
        // No rig link above `link`: through the lowest common ancestor `a` of `link` and the rig's
        // root `b`, T(b → link) = T(a → b)⁻¹ · T(a → link). First T(a → b) for every ancestor a of
        // b (b included), then up from `link` to the first of them.
        let base = *self.link_index.get(rig.links().first()?.name.as_str())?;
        let mut to_base: HashMap<usize, Isometry3<f64>> = HashMap::new();
        let (mut cur, mut t) = (base, Isometry3::identity());
        loop {
            to_base.insert(cur, t);
            let Some(j) = self.parent_joint[cur] else { break };
            t = self.held(j) * t;
            cur = self.joints[j].parent;
        }
        let (mut cur, mut t) = (start, Isometry3::identity());
        loop {
            if let Some(a_to_base) = to_base.get(&cur) {
                return Some((LinkId::ROOT, a_to_base.inverse() * t));
            }
            // The root is an ancestor of both, so the walk ends there at the latest.
            let j = self.parent_joint[cur]?;
            t = self.held(j) * t;
            cur = self.joints[j].parent;
        }
    }

    /// The fixed transform from joint `j`'s parent frame to its child frame with the joint held
    /// at 0 clamped into its limits.
    fn held(&self, j: usize) -> Isometry3<f64> {
        let info = &self.joints[j];
        // max/min rather than clamp, which panics on inverted limits (they were refused anyway).
        let v = 0.0f64.max(info.limits.lower).min(info.limits.upper);
        let motion = match info.kind {
            Kind::Revolute | Kind::Continuous => JointKind::revolute(info.axis).motion(v),
            Kind::Prismatic => JointKind::prismatic(info.axis).motion(v),
            Kind::Fixed | Kind::Unsupported(_) => Isometry3::identity(),
        };
        info.origin * motion
    }

    /// Whether links `a` and `b` are joined directly by a joint (one the parent, the other the
    /// child). `false` for unknown names and for `a == b`.
    pub fn adjacent(&self, a: &str, b: &str) -> bool {
        let (Some(&a), Some(&b)) = (self.link_index.get(a), self.link_index.get(b)) else { return false };
        let parent = |l: usize| self.parent_joint[l].map(|j| self.joints[j].parent);
        parent(a) == Some(b) || parent(b) == Some(a)
    }
}
