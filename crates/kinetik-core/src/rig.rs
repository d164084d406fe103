//! The rig: a tree of links joined by joints, stored as an arena in topological order.
//!
//! Link 0 is the root (the base frame). Joint `i` connects its parent link to link `i + 1`,
//! and every joint comes after the joint of its parent link, so one forward pass over the
//! joints computes every frame. There are no pointers between nodes, only indices, so a rig is
//! cheap to clone, `Send + Sync`, and immutable once built.

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{Error, Result, check_finite, check_length};

/// Index of a link in a [`Rig`]. Link 0 is the root.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LinkId(pub(crate) u32);

impl LinkId {
    /// The root link (the rig's base frame).
    pub const ROOT: LinkId = LinkId(0);

    /// The link at arena index `index` (ids are checked wherever they are used).
    pub fn new(index: usize) -> LinkId {
        LinkId(u32::try_from(index).unwrap_or(u32::MAX))
    }

    /// The arena index of this link.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of a joint in a [`Rig`], in topological order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct JointId(pub(crate) u32);

impl JointId {
    /// The arena index of this joint.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The link this joint moves (its child).
    pub fn child(self) -> LinkId {
        LinkId(self.0 + 1)
    }
}

/// How a joint moves its child link relative to the joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Rotation by θ radians about a unit axis through the joint frame's origin.
    Revolute {
        /// Axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// Translation by θ metres along a unit axis.
    Prismatic {
        /// Axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
    /// No motion: the child is rigidly attached.
    Fixed,
}

impl JointKind {
    /// A revolute joint about `axis` (normalised; zero length is rejected by the builder).
    pub fn revolute(axis: Vector3<f64>) -> JointKind {
        JointKind::Revolute { axis: Unit::new_unchecked(axis) }
    }

    /// A prismatic joint along `axis` (normalised by the builder).
    pub fn prismatic(axis: Vector3<f64>) -> JointKind {
        JointKind::Prismatic { axis: Unit::new_unchecked(axis) }
    }

    /// Whether the joint has a parameter.
    pub fn is_movable(&self) -> bool {
        !matches!(self, JointKind::Fixed)
    }

    /// The motion of the child for joint value `v`: the transform applied after the joint origin.
    #[inline]
    pub fn motion(&self, v: f64) -> Isometry3<f64> {
        match self {
            JointKind::Revolute { axis } => Isometry3::from_parts(Translation3::identity(), rotation_about(axis, v)),
            JointKind::Prismatic { axis } => {
                Isometry3::from_parts(Translation3::from(axis.into_inner() * v), UnitQuaternion::identity())
            }
            JointKind::Fixed => Isometry3::identity(),
        }
    }
}

/// The rotation by `angle` about the unit `axis`: nalgebra's `from_axis_angle`, with the
/// half-angle's sine and cosine from the inlined kernel FK uses (`trig`).
#[inline]
pub(crate) fn rotation_about(axis: &Unit<Vector3<f64>>, angle: f64) -> UnitQuaternion<f64> {
    let (s, c) = crate::trig::sin_cos(0.5 * angle);
    let a = axis.as_ref();
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(c, a.x * s, a.y * s, a.z * s))
}

/// Where a movable joint takes its value from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuation {
    /// A fixed joint: no value.
    None,
    /// The joint's own entry `θ[dof]` of the parameter vector.
    Dof(usize),
    /// Another joint's parameter: value = `multiplier · θ[dof] + offset` (URDF `<mimic>`).
    Mimic {
        /// The parameter it follows.
        dof: usize,
        /// Gear ratio.
        multiplier: f64,
        /// Offset (rad or m).
        offset: f64,
    },
}

/// Lower and upper limit of a joint parameter (rad or m). Infinite ends mean unlimited.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl Limits {
    /// No limit at all (a continuous joint).
    pub const UNLIMITED: Limits = Limits { lower: f64::NEG_INFINITY, upper: f64::INFINITY };

    /// `[lower, upper]`.
    pub fn new(lower: f64, upper: f64) -> Limits {
        Limits { lower, upper }
    }

    /// Whether both ends are finite.
    pub fn is_bounded(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }
}

/// One joint of a rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name, unique in the rig.
    pub name: String,
    /// Motion type and axis.
    pub kind: JointKind,
    /// Fixed transform from the parent link's frame to the joint frame.
    pub origin: Isometry3<f64>,
    /// The parent link.
    pub parent: LinkId,
    /// Where the joint value comes from.
    pub actuation: Actuation,
}

/// A link (a coordinate frame) of a rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Link name, unique in the rig.
    pub name: String,
    /// The joint whose child this link is; `None` for the root.
    pub parent_joint: Option<JointId>,
}

/// A kinematic tree, immutable once built: an arena of links and joints in topological order.
///
/// Link 0 is the root; joint `i` moves link `i + 1` and its parent link has a smaller index, so
/// one forward pass computes every frame. Indices, not pointers: cheap to clone, `Send + Sync`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    links: Vec<Link>,
    joints: Vec<Joint>,
    /// For each parameter (dof) the joint that owns it.
    dof_joints: Vec<JointId>,
    /// Limits per dof.
    limits: Vec<Limits>,
    link_index: HashMap<String, LinkId>,
    joint_index: HashMap<String, JointId>,
    /// Per joint: its origin with the fixed joints above it folded in (docs/design.md,
    /// "Folded fixed joints").
    folds: Vec<Fold>,
    /// Per link: the nearest movable joint at or above it (`None` below the root's fixed
    /// joints only), the first Jacobian column a point on the link has.
    moving_joint: Vec<Option<JointId>>,
}

/// A joint's step of forward kinematics with the fixed joints above it folded in: its frame is
/// `frame(anchor) · origin · motion(θ)`, where `anchor` is the nearest link above it whose parent
/// joint moves (or the root), and `origin` the product of the fixed origins from there and the
/// joint's own, formed once when the rig is built.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fold {
    /// The link whose frame the joint's is computed from.
    pub(crate) anchor: LinkId,
    /// The fixed transform from `anchor`'s frame to the joint frame.
    pub(crate) origin: Isometry3<f64>,
    /// For a revolute joint about the unit axis `a`: `origin.rotation ⊗ (0, a)`, so that the
    /// rotated joint frame's orientation `origin.rotation ⊗ (cos θ/2, sin θ/2 · a)` is
    /// `cos θ/2 · origin.rotation + sin θ/2 · turn`, one quaternion product fewer per joint.
    /// Zero for other kinds.
    pub(crate) turn: nalgebra::Quaternion<f64>,
}

impl Rig {
    /// Starts a rig whose root link is called `root`.
    pub fn builder(root: impl Into<String>) -> RigBuilder {
        RigBuilder::new(root)
    }

    /// All links, root first, in topological order (`links()[i + 1]` is joint `i`'s child).
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints in topological order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The joint's step with the fixed joints above it folded in.
    #[inline]
    pub(crate) fn fold_of(&self, joint: usize) -> &Fold {
        &self.folds[joint]
    }

    /// The nearest movable joint at or above `link` (the last joint a Jacobian walk from the
    /// link visits first); `None` if only fixed joints lie between it and the root.
    #[inline]
    pub fn moving_joint(&self, link: LinkId) -> Option<JointId> {
        self.moving_joint.get(link.index()).copied().flatten()
    }

    /// The joints forward kinematics must compute for the frames of `links` to be right: the
    /// movable joints above each link and, for a link below a fixed joint, that joint (its frame
    /// is one product from its anchor), in topological order. Fixed joints are otherwise folded
    /// into the next joint's origin; joints below or beside every listed link are left out.
    pub fn joints_for(&self, links: impl IntoIterator<Item = LinkId>) -> Vec<u32> {
        let mut need = vec![false; self.joints.len()];
        for l in links {
            let Some(j) = self.links.get(l.index()).and_then(|x| x.parent_joint) else {
                continue; // the root (or an id another check rejects)
            };
            need[j.index()] = true;
            let mut cur = self.moving_joint(self.joints[j.index()].parent);
            while let Some(m) = cur {
                if std::mem::replace(&mut need[m.index()], true) {
                    break; // the rest of the path is marked
                }
                cur = self.moving_joint(self.joints[m.index()].parent);
            }
        }
        (0..self.joints.len() as u32).filter(|&j| need[j as usize]).collect()
    }

    /// Ids of all links, root first.
    pub fn link_ids(&self) -> impl Iterator<Item = LinkId> + '_ {
        (0..self.links.len()).map(LinkId::new)
    }

    /// Number of links including the root.
    pub fn link_count(&self) -> usize {
        self.links.len()
    }

    /// Number of parameters: the length of θ.
    pub fn dof(&self) -> usize {
        self.dof_joints.len()
    }

    /// The joint that owns parameter `dof`.
    pub fn dof_joint(&self, dof: usize) -> Option<&Joint> {
        self.dof_joints.get(dof).map(|j| &self.joints[j.index()])
    }

    /// Names of the joints behind θ's entries, in order.
    pub fn dof_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.dof_joints.iter().map(|j| self.joints[j.index()].name.as_str())
    }

    /// Limits of every parameter, in θ's order.
    pub fn limits(&self) -> &[Limits] {
        &self.limits
    }

    /// The link called `name`.
    pub fn link_id(&self, name: &str) -> Result<LinkId> {
        self.link_index.get(name).copied().ok_or_else(|| Error::UnknownLink(name.to_owned()))
    }

    /// The joint called `name`.
    pub fn joint_id(&self, name: &str) -> Result<JointId> {
        self.joint_index.get(name).copied().ok_or_else(|| Error::UnknownJoint(name.to_owned()))
    }

    /// The parameter index of the joint called `name` (an error for fixed or mimic joints).
    pub fn dof_of(&self, name: &str) -> Result<usize> {
        let j = self.joint_id(name)?;
        match self.joints[j.index()].actuation {
            Actuation::Dof(d) => Ok(d),
            _ => Err(Error::UnknownJoint(format!("{name} (not an independent movable joint)"))),
        }
    }

    /// Checks a link id belongs to this rig.
    pub fn check_link(&self, link: LinkId) -> Result<()> {
        if link.index() < self.links.len() {
            Ok(())
        } else {
            Err(Error::IdOutOfRange { what: "link", id: link.index(), len: self.links.len() })
        }
    }

    /// The link of the given id, or an error if the id is not this rig's.
    pub fn link(&self, link: LinkId) -> Result<&Link> {
        self.check_link(link)?;
        Ok(&self.links[link.index()])
    }

    /// The parent link of `link` (`None` for the root).
    pub fn parent_link(&self, link: LinkId) -> Option<LinkId> {
        self.links.get(link.index()).and_then(|l| l.parent_joint).map(|j| self.joints[j.index()].parent)
    }

    /// Whether parameter `dof` moves `link` (its joint is on the path from the root to `link`).
    pub fn dof_moves_link(&self, dof: usize, link: LinkId) -> bool {
        let mut cur = Some(link);
        while let Some(l) = cur {
            let Some(j) = self.links.get(l.index()).and_then(|x| x.parent_joint) else {
                break;
            };
            let joint = &self.joints[j.index()];
            match joint.actuation {
                Actuation::Dof(d) | Actuation::Mimic { dof: d, .. } if d == dof => return true,
                _ => {}
            }
            cur = Some(joint.parent);
        }
        false
    }

    /// Clamps `q` into the joint limits, in place.
    pub fn clamp(&self, q: &mut [f64]) {
        for (x, l) in q.iter_mut().zip(&self.limits) {
            *x = x.clamp(l.lower, l.upper);
        }
    }

    /// The zero pose clipped into the limits (the usual initial guess, §3.1).
    pub fn zero_pose(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.dof()];
        self.clamp(&mut q);
        q
    }

    /// The middle of the limits (0 for an unlimited end).
    pub fn mid_pose(&self) -> Vec<f64> {
        self.limits
            .iter()
            // ½l + ½u rather than ½(l + u), which overflows for limits near f64::MAX.
            .map(|l| if l.is_bounded() { 0.5 * l.lower + 0.5 * l.upper } else { 0.0f64.clamp(l.lower, l.upper) })
            .collect()
    }
}

/// A joint as given to the [`RigBuilder`], referring to links by name.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Joint name.
    pub name: String,
    /// Parent link name.
    pub parent: String,
    /// Child link name (a new link).
    pub child: String,
    /// Motion type.
    pub kind: JointKind,
    /// Transform from parent link frame to joint frame.
    pub origin: Isometry3<f64>,
    /// Limits (movable joints only; `None` = unlimited).
    pub limits: Option<Limits>,
    /// `Some((joint, multiplier, offset))` to follow another joint's value.
    pub mimic: Option<(String, f64, f64)>,
}

impl JointSpec {
    /// A joint from `parent` to `child`, with identity origin, no limits, no mimic.
    pub fn new(name: impl Into<String>, parent: impl Into<String>, child: impl Into<String>, kind: JointKind) -> Self {
        JointSpec {
            name: name.into(),
            parent: parent.into(),
            child: child.into(),
            kind,
            origin: Isometry3::identity(),
            limits: None,
            mimic: None,
        }
    }

    /// Sets the origin transform.
    pub fn origin(mut self, origin: Isometry3<f64>) -> Self {
        self.origin = origin;
        self
    }

    /// Sets the origin to a pure translation.
    pub fn at(mut self, x: f64, y: f64, z: f64) -> Self {
        self.origin = Isometry3::translation(x, y, z);
        self
    }

    /// Sets limits `[lower, upper]`.
    pub fn limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits = Some(Limits::new(lower, upper));
        self
    }

    /// Makes this joint follow `joint`: value = multiplier · value(joint) + offset.
    pub fn mimic(mut self, joint: impl Into<String>, multiplier: f64, offset: f64) -> Self {
        self.mimic = Some((joint.into(), multiplier, offset));
        self
    }
}

/// Collects links and joints in any order, then validates and sorts them into a [`Rig`].
#[derive(Debug, Clone)]
pub struct RigBuilder {
    root: String,
    joints: Vec<JointSpec>,
}

impl RigBuilder {
    /// A builder whose root link is `root`.
    pub fn new(root: impl Into<String>) -> Self {
        RigBuilder { root: root.into(), joints: Vec::new() }
    }

    /// Adds a joint (its child link is created with it).
    pub fn joint(mut self, spec: JointSpec) -> Self {
        self.joints.push(spec);
        self
    }

    /// Adds a joint by mutable reference (for loops).
    pub fn push(&mut self, spec: JointSpec) -> &mut Self {
        self.joints.push(spec);
        self
    }

    /// Validates and builds the rig.
    ///
    /// Joints are placed in a stable topological order: the given order wherever it is already
    /// topological, so θ follows the order the joints were given in for chains and for files
    /// that list parents first. Errors: duplicate names, a link with two parents, an unknown
    /// parent, a cycle, a zero axis, NaN or inverted limits, a non-finite origin, a mimic of an
    /// unknown or non-movable joint.
    pub fn build(self) -> Result<Rig> {
        let RigBuilder { root, joints } = self;
        // Names.
        let mut child_of: HashMap<&str, usize> = HashMap::new();
        let mut joint_names: HashMap<&str, usize> = HashMap::new();
        for (i, j) in joints.iter().enumerate() {
            if joint_names.insert(j.name.as_str(), i).is_some() {
                return Err(Error::DuplicateName { what: "joint", name: j.name.clone() });
            }
            if j.child == root {
                return Err(Error::Cycle { joint: j.name.clone() });
            }
            if let Some(&other) = child_of.get(j.child.as_str()) {
                return Err(Error::TwoParents {
                    link: j.child.clone(),
                    first: joints[other].name.clone(),
                    second: j.name.clone(),
                });
            }
            child_of.insert(j.child.as_str(), i);
        }
        let dof = joints.iter().filter(|j| j.kind.is_movable() && j.mimic.is_none()).count();
        if dof > crate::MAX_DOF {
            return Err(Error::TooManyDofs { dof, max: crate::MAX_DOF });
        }
        for j in &joints {
            if j.parent != root && !child_of.contains_key(j.parent.as_str()) {
                return Err(Error::UnknownParent { joint: j.name.clone(), parent: j.parent.clone() });
            }
            validate_spec(j)?;
        }
        // Stable topological order: repeatedly sweep, placing every joint whose parent is placed.
        let mut placed_link: HashMap<&str, LinkId> = HashMap::new();
        placed_link.insert(root.as_str(), LinkId::ROOT);
        let mut order: Vec<usize> = Vec::with_capacity(joints.len());
        let mut done = vec![false; joints.len()];
        loop {
            let before = order.len();
            for (i, j) in joints.iter().enumerate() {
                if !done[i] && placed_link.contains_key(j.parent.as_str()) {
                    done[i] = true;
                    placed_link.insert(j.child.as_str(), LinkId(order.len() as u32 + 1));
                    order.push(i);
                }
            }
            if order.len() == joints.len() {
                break;
            }
            if order.len() == before {
                let i = done.iter().position(|d| !d).unwrap_or(0);
                return Err(Error::Cycle { joint: joints[i].name.clone() });
            }
        }
        // Arena.
        let mut links = vec![Link { name: root.clone(), parent_joint: None }];
        let mut out_joints = Vec::with_capacity(joints.len());
        let mut dof_joints = Vec::new();
        let mut limits = Vec::new();
        let mut joint_index = HashMap::new();
        for (k, &i) in order.iter().enumerate() {
            let spec = &joints[i];
            let actuation = if spec.kind.is_movable() && spec.mimic.is_none() {
                dof_joints.push(JointId(k as u32));
                limits.push(spec.limits.unwrap_or(Limits::UNLIMITED));
                Actuation::Dof(dof_joints.len() - 1)
            } else {
                Actuation::None
            };
            let kind = match spec.kind {
                JointKind::Revolute { axis } => JointKind::Revolute { axis: unit_axis(spec, &axis)? },
                JointKind::Prismatic { axis } => JointKind::Prismatic { axis: unit_axis(spec, &axis)? },
                JointKind::Fixed => JointKind::Fixed,
            };
            out_joints.push(Joint {
                name: spec.name.clone(),
                kind,
                origin: spec.origin,
                parent: placed_link[spec.parent.as_str()],
                actuation,
            });
            links.push(Link { name: spec.child.clone(), parent_joint: Some(JointId(k as u32)) });
            joint_index.insert(spec.name.clone(), JointId(k as u32));
        }
        // Mimics refer to other joints' dofs; resolve after all dofs are numbered.
        for (k, &i) in order.iter().enumerate() {
            let spec = &joints[i];
            if let (true, Some((of, multiplier, offset))) = (spec.kind.is_movable(), &spec.mimic) {
                let target = joint_index.get(of).ok_or_else(|| Error::UnknownJoint(of.clone()))?;
                let Actuation::Dof(dof) = out_joints[target.index()].actuation else {
                    return Err(Error::UnknownJoint(format!(
                        "{of} (mimicked by `{}`, but not an independent movable joint)",
                        spec.name
                    )));
                };
                check_finite(|| format!("mimic multiplier of joint `{}`", spec.name), *multiplier)?;
                check_finite(|| format!("mimic offset of joint `{}`", spec.name), *offset)?;
                out_joints[k].actuation = Actuation::Mimic { dof, multiplier: *multiplier, offset: *offset };
            }
        }
        let mut link_index = HashMap::new();
        for (i, l) in links.iter().enumerate() {
            if link_index.insert(l.name.clone(), LinkId(i as u32)).is_some() {
                return Err(Error::DuplicateName { what: "link", name: l.name.clone() });
            }
        }
        let (folds, moving_joint) = fold(&links, &out_joints);
        Ok(Rig { links, joints: out_joints, dof_joints, limits, link_index, joint_index, folds, moving_joint })
    }
}

/// Each joint's [`Fold`] and each link's nearest movable joint, in one pass in topological
/// order: a fixed joint's child takes its parent's anchor with the offsets multiplied, a movable
/// joint's child is its own anchor.
fn fold(links: &[Link], joints: &[Joint]) -> (Vec<Fold>, Vec<Option<JointId>>) {
    // Per link: (anchor, offset from the anchor to the link).
    let mut anchor = Vec::with_capacity(links.len());
    anchor.push((LinkId::ROOT, Isometry3::identity()));
    let mut moving = vec![None; links.len()];
    let mut folds = Vec::with_capacity(joints.len());
    for (i, j) in joints.iter().enumerate() {
        let (a, offset) = anchor[j.parent.index()];
        let origin = offset * j.origin;
        let turn = match j.kind {
            JointKind::Revolute { axis } => {
                *origin.rotation.quaternion() * nalgebra::Quaternion::from_imag(axis.into_inner())
            }
            _ => nalgebra::Quaternion::new(0.0, 0.0, 0.0, 0.0),
        };
        folds.push(Fold { anchor: a, origin, turn });
        let child = i + 1;
        if j.kind.is_movable() {
            anchor.push((LinkId(child as u32), Isometry3::identity()));
            moving[child] = Some(JointId(i as u32));
        } else {
            anchor.push((a, origin));
            moving[child] = moving[j.parent.index()];
        }
    }
    (folds, moving)
}

fn validate_spec(j: &JointSpec) -> Result<()> {
    let t = j.origin.translation.vector;
    let r = j.origin.rotation.coords;
    for (c, v) in ["x", "y", "z"].iter().zip(t.iter()) {
        check_length(|| format!("origin {c} of joint `{}`", j.name), *v)?;
    }
    for v in r.iter() {
        check_finite(|| format!("origin rotation of joint `{}`", j.name), *v)?;
    }
    crate::error::check_unit_quaternion(&format!("origin of joint `{}`", j.name), &j.origin.rotation)?;
    match j.kind {
        JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
            unit_axis(j, &axis)?;
        }
        JointKind::Fixed => {}
    }
    if let Some(l) = j.limits {
        if !crate::error::valid_interval(l.lower, l.upper) {
            return Err(Error::InvalidLimits { joint: j.name.clone(), lower: l.lower, upper: l.upper });
        }
        // A prismatic joint's limits are lengths; a revolute joint's may be anything (±1e308 is
        // "unlimited", and the sampler copes with it).
        if matches!(j.kind, JointKind::Prismatic { .. }) {
            for (end, v) in [("lower", l.lower), ("upper", l.upper)] {
                if v.is_finite() {
                    check_length(|| format!("{end} limit of prismatic joint `{}`", j.name), v)?;
                }
            }
        }
    }
    if let (JointKind::Prismatic { .. }, Some((_, m, offset))) = (j.kind, &j.mimic) {
        check_length(|| format!("mimic offset of prismatic joint `{}`", j.name), *offset)?;
        check_length(|| format!("mimic multiplier of prismatic joint `{}`", j.name), *m)?;
    }
    Ok(())
}

/// The joint's axis normalised without overflow (`0 1e200 1e200` is a fine direction); a zero,
/// tiny (below 1e-9) or non-finite axis is an error.
fn unit_axis(j: &JointSpec, axis: &Unit<Vector3<f64>>) -> Result<Unit<Vector3<f64>>> {
    let v = axis.as_ref();
    match crate::numeric::normalize3(v) {
        Some(u) if crate::numeric::norm3(v) >= 1e-9 => Ok(u),
        _ => Err(Error::ZeroAxis { joint: j.name.clone() }),
    }
}
