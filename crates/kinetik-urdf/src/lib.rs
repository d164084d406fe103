//! URDF robot descriptions to kinetik rigs.
//!
//! ```
//! use kinetik_urdf::{parse_str, LoadOptions};
//!
//! let urdf = parse_str(
//!     r#"<robot name="arm">
//!          <link name="base"/> <link name="upper"/> <link name="tool"/>
//!          <joint name="shoulder" type="revolute">
//!            <parent link="base"/> <child link="upper"/> <axis xyz="0 0 1"/>
//!            <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>
//!          </joint>
//!          <joint name="flange" type="fixed">
//!            <parent link="upper"/> <child link="tool"/> <origin xyz="0.5 0 0"/>
//!          </joint>
//!        </robot>"#,
//!     &LoadOptions::default(),
//! )?;
//! let rig = urdf.chain("base", "tool")?;
//! assert_eq!(rig.dof(), 1);
//! assert_eq!(rig.dof_names().collect::<Vec<_>>(), ["shoulder"]);
//! # Ok::<(), kinetik_urdf::UrdfError>(())
//! ```
//!
//! # What is read, and what is ignored
//!
//! For kinematics, only `<robot>`'s `<link name>`s and `<joint>`s matter. Each link's `<collision>`
//! elements are read too, as [`CollisionElement`]s ([`Urdf::collisions`]): the `name`, `<origin xyz
//! rpy>` and the one shape in `<geometry>` — `<box size>`, `<cylinder radius length>`, `<sphere
//! radius>`, `<capsule radius length>` (as urdf-rs reads it) or `<mesh filename scale>` (the
//! filename kept as written, the mesh not opened). A `<collision>` that cannot be read is an error
//! ([`UrdfError::Collision`]) naming the link, the field and the line: no `<geometry>`, none or
//! several shapes in it, an unknown shape, a size that is not finite, negative (zero for a radius)
//! or beyond [`kinetik_core::LENGTH_LIMIT`], a zero or non-finite mesh scale, an empty filename.
//! [`Urdf::attachment`] says where a link's geometry sits on a rig, [`Urdf::adjacent`] which links
//! a joint joins, and [`load_srdf`] reads an SRDF's `<disable_collisions>` pairs.
//!
//! Everything else — `<visual>` and `<inertial>` (with meshes or geometry kinds urdf-rs does
//! not know), `<material>`, `<transmission>` (ROS 1 or ROS 2 style), `<gazebo>` and its
//! sensors and plugins, `<ros2_control>`, and any custom element or attribute — is ignored, but
//! the whole document must still be well-formed XML. Each `<joint>` is parsed by urdf-rs, on its
//! own, so its errors can be tied to a joint name and line; urdf-rs ignores unknown children and
//! attributes of a joint (`<dynamics D="1" K="7000">`, `<safety_controller>`, custom tags).
//!
//! # Joints
//!
//! - `revolute`: limits from `<limit lower upper>`; `continuous`: the same motion, unlimited;
//!   `prismatic`: limits; `fixed`. Revolute and prismatic joints need a `<limit>` (as in the
//!   URDF spec and urdfdom; urdf-rs would otherwise read the range as [0, 0]).
//! - `<origin xyz rpy>`: the rotation is fixed-axis roll–pitch–yaw, `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
//!   `<axis>` defaults to (1, 0, 0); it is normalised; a zero axis is an error.
//! - `floating`, `planar` (and urdf-rs's `spherical`): an error naming the joint when the joint
//!   is part of the requested rig, or a fixed joint with [`LoadOptions::floating_as_fixed`].
//!   Such joints elsewhere in the file do not matter.
//! - `<mimic joint multiplier offset>` (defaults 1 and 0): the joint's value is
//!   `multiplier · leader + offset`, a [`kinetik_core::JointSpec::mimic`]; chains of mimics are
//!   composed. A mimicking joint has no parameter of its own and its `<limit>` is not used.
//!   If the leader is not part of the requested rig, [`LoadOptions::mimic_leader_outside`]
//!   decides: by default ([`MimicPolicy::Independent`]) the joint gets its own parameter with its
//!   own limits; [`MimicPolicy::Error`] makes it an error. `<mimic>` on a fixed joint is ignored.
//!
//! # Parameter order
//!
//! [`Urdf::chain`] orders θ as the movable joints from base to tip. [`Urdf::whole_tree`] and
//! [`Urdf::chains`] keep the file's joint order (kinetik-core moves a joint listed before its
//! parent joint after it, the only change it makes). Link names in the rig are the URDF link
//! names; the rig's root is the base link.
//!
//! # Errors
//!
//! Malformed XML, missing attributes, undefined links, duplicate names, cycles, non-finite
//! numbers, inverted limits and unreadable `<collision>` elements are [`UrdfError`]s whose
//! messages name the file, element, joint or link and line; nothing here panics on any input.
//!
//! # Limits on hostile input
//!
//! - Elements nested deeper than [`MAX_DEPTH`] (64) are [`UrdfError::TooDeep`], found by the
//!   pre-scan before urdf-rs (which parses recursively) sees the text.
//! - Lengths beyond [`kinetik_core::LENGTH_LIMIT`] (±1e100) are [`UrdfError::OutOfRange`]:
//!   `<origin xyz>` components, and a prismatic joint's `<limit lower/upper>` and `<mimic
//!   offset/multiplier>` (infinite prismatic limits still mean "unlimited"). Revolute limits,
//!   `rpy` angles and revolute mimic values may be any finite number. In `<collision>`, the
//!   same limit holds for `<origin xyz>`, sizes and mesh scale factors
//!   ([`UrdfError::Collision`]).
//! - An axis is normalised without overflow (`0 1e200 1e200` is a fine direction); a zero axis
//!   (norm below 1e-12) stays an error.
//! - A rig with more than [`kinetik_core::MAX_DOF`] (2000) parameters is a [`UrdfError::Core`]
//!   naming the first joint over the cap and its line; a chain with no parameter at all is
//!   [`UrdfError::NoMovableJoint`].
//! - Error messages quote at most 48 characters of a name or value; longer input is cut to
//!   its first 40 characters and `… (N bytes)`.
//! - Loading is linear in the file size (a 10 000-joint chain loads in well under a second).

mod collision;
mod error;
use kinetik_core::text as quote;
mod srdf;
mod xml;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use kinetik_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::numeric::{norm3, normalize3};
use kinetik_core::{JointKind, JointSpec, LENGTH_LIMIT, Limits, MAX_DOF, Rig, RigBuilder};

pub use collision::{CollisionElement, Geometry};
pub use error::{At, UrdfError};
use quote::clip;
pub use srdf::{load_srdf, parse_srdf};

/// The deepest element nesting a document may have, the `<robot>` element counting as depth 1:
/// 64. Real URDFs stay below 10 (`<robot><link><visual><geometry><mesh>` is 5; `<gazebo>`
/// plugin blocks add a few). The pre-scan refuses deeper documents with
/// [`UrdfError::TooDeep`] before urdf-rs, which parses recursively, sees the text (20 000
/// nested elements inside a `<joint>` overflowed its stack and aborted the process).
pub const MAX_DEPTH: usize = 64;

/// What to do with a `<mimic>` whose leader joint is not part of the extracted rig.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MimicPolicy {
    /// The mimicking joint becomes an independent parameter with its own `<limit>`.
    #[default]
    Independent,
    /// Return [`UrdfError::Mimic`].
    Error,
}

/// Options for [`load_file`] and [`parse_str`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LoadOptions {
    /// Turn `floating`, `planar` and `spherical` joints into fixed joints (at their origin)
    /// instead of failing when they are part of a requested rig.
    pub floating_as_fixed: bool,
    /// What to do with a mimic joint whose leader is outside the requested rig.
    pub mimic_leader_outside: MimicPolicy,
}

/// Reads and checks the URDF file at `path`. Error messages name the file.
pub fn load_file(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Urdf, UrdfError> {
    let path = path.as_ref();
    let text = read_utf8(path, |source| UrdfError::Io { path: path.to_owned(), source })?;
    parse(&text, Some(path.to_owned()), options)
}

/// The text of the file at `path`; `io` wraps a read error, and invalid UTF-8 is
/// [`UrdfError::Xml`] at its line and column.
fn read_utf8(path: &Path, io: impl FnOnce(std::io::Error) -> UrdfError) -> Result<String, UrdfError> {
    let bytes = std::fs::read(path).map_err(io)?;
    String::from_utf8(bytes).map_err(|e| {
        let (line, column) = xml::line_col(&String::from_utf8_lossy(e.as_bytes()), e.utf8_error().valid_up_to());
        UrdfError::Xml {
            at: At { file: Some(path.to_owned()), line: Some(line) },
            column,
            message: "the file is not valid UTF-8".into(),
        }
    })
}

/// Parses `src` (of `file`) as XML, nested at most [`MAX_DEPTH`] deep, and checks that its root
/// element is `<robot>` (`document` names the kind in the message: "a URDF document").
fn parse_robot_xml<'s>(
    src: &'s str,
    lines: &xml::LineIndex,
    file: &Option<PathBuf>,
    document: &str,
) -> Result<xml::Element<'s>, UrdfError> {
    let root = xml::parse(src, MAX_DEPTH).map_err(|e| {
        let (line, column) = lines.line_col(src, e.offset);
        let at = At { file: file.clone(), line: Some(line) };
        if e.too_deep {
            // The element's name: the text after `<` up to a space, `/` or `>`.
            let tag = src[e.offset + 1..].split(|c: char| c.is_whitespace() || c == '/' || c == '>').next();
            UrdfError::TooDeep { element: tag.unwrap_or_default().to_owned(), max: MAX_DEPTH, at }
        } else {
            UrdfError::Xml { at, column, message: e.message }
        }
    })?;
    if root.name != "robot" {
        let (line, column) = lines.line_col(src, root.start);
        return Err(UrdfError::Xml {
            at: At { file: file.clone(), line: Some(line) },
            column,
            message: format!("the root element is <{}>; {document}'s root is <robot>", clip(root.name)),
        });
    }
    Ok(root)
}

/// Parses and checks a URDF document held in a string.
pub fn parse_str(xml: &str, options: &LoadOptions) -> Result<Urdf, UrdfError> {
    parse(xml, None, options)
}

/// The kinematic content of a URDF document, checked: links, joints, one tree; and the links'
/// collision geometry.
///
/// Build rigs from it with [`whole_tree`](Urdf::whole_tree), [`chain`](Urdf::chain) or
/// [`chains`](Urdf::chains); read the geometry with [`collisions`](Urdf::collisions) and place
/// it on a rig with [`attachment`](Urdf::attachment).
#[derive(Debug, Clone)]
pub struct Urdf {
    file: Option<PathBuf>,
    name: String,
    options: LoadOptions,
    links: Vec<LinkInfo>,
    joints: Vec<JointInfo>,
    link_index: HashMap<String, usize>,
    /// For each link, the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
    root: usize,
    /// Every `<collision>` of every `<link>`, in file order.
    collisions: Vec<CollisionElement>,
}

#[derive(Debug, Clone)]
struct LinkInfo {
    name: String,
    line: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    /// Floating, planar or spherical (the name).
    Unsupported(&'static str),
}

impl Kind {
    fn is_one_dof(self) -> bool {
        matches!(self, Kind::Revolute | Kind::Continuous | Kind::Prismatic)
    }
}

#[derive(Debug, Clone)]
struct Mimic {
    leader: String,
    multiplier: f64,
    offset: f64,
    line: usize,
}

#[derive(Debug, Clone)]
struct JointInfo {
    name: String,
    line: usize,
    kind: Kind,
    parent: usize,
    child: usize,
    origin: Isometry3<f64>,
    axis: Vector3<f64>,
    limits: Limits,
    /// Only for one-DOF joints; resolved to a joint index after all joints are read.
    mimic: Option<(Mimic, usize)>,
}

/// Per-joint facts as read, before link names are resolved.
struct RawJoint {
    info: JointInfo,
    parent: String,
    child: String,
    mimic: Option<Mimic>,
}

fn parse(src: &str, file: Option<PathBuf>, options: &LoadOptions) -> Result<Urdf, UrdfError> {
    let lines = xml::LineIndex::new(src);
    let at = |offset: usize| At { file: file.clone(), line: Some(lines.line(offset)) };
    let root = parse_robot_xml(src, &lines, &file, "a URDF document")?;
    // The <robot> start tag, re-emitted (never self-closing), so that urdf-rs sees the version
    // attribute and namespace declarations a joint may rely on.
    let mut header = String::from("<robot");
    for (k, v) in &root.attrs {
        header.push_str(&format!(" {k}=\"{}\"", xml::escape_attr(v)));
    }
    header.push('>');

    let mut links: Vec<LinkInfo> = Vec::new();
    let mut link_index: HashMap<String, usize> = HashMap::new();
    let mut collisions: Vec<CollisionElement> = Vec::new();
    let mut raw: Vec<RawJoint> = Vec::new();
    let mut joint_index: HashMap<String, usize> = HashMap::new();
    for el in &root.children {
        match el.name {
            "link" => {
                let line = at(el.start).line.unwrap_or(0);
                let Some(name) = el.attr("name") else {
                    return Err(UrdfError::Invalid {
                        element: "<link>".into(),
                        at: at(el.start),
                        message: "missing attribute `name`".into(),
                    });
                };
                if let Some(&first) = link_index.get(name) {
                    return Err(UrdfError::DuplicateName {
                        what: "link",
                        name: name.to_owned(),
                        at: at(el.start),
                        first_line: links[first].line,
                    });
                }
                link_index.insert(name.to_owned(), links.len());
                links.push(LinkInfo { name: name.to_owned(), line });
                for c in el.children.iter().filter(|c| c.name == "collision") {
                    collisions.push(collision::read(c, name, &at)?);
                }
            }
            "joint" => {
                let joint = read_joint(src, &header, el, &at)?;
                if let Some(&first) = joint_index.get(&joint.info.name) {
                    return Err(UrdfError::DuplicateName {
                        what: "joint",
                        name: joint.info.name.clone(),
                        at: at(el.start),
                        first_line: raw[first].info.line,
                    });
                }
                joint_index.insert(joint.info.name.clone(), raw.len());
                raw.push(joint);
            }
            _ => {} // materials, transmissions, gazebo, ros2_control, custom elements
        }
    }
    let file_at = At { file: file.clone(), line: None };
    if links.is_empty() {
        return Err(UrdfError::Root { at: file_at, message: "no <link> elements".into() });
    }

    // Resolve link names; one parent per link.
    let line_at = |line: usize| At { file: file.clone(), line: Some(line) };
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut joints: Vec<JointInfo> = Vec::with_capacity(raw.len());
    let mut mimics: Vec<Option<Mimic>> = Vec::with_capacity(raw.len());
    for (j, r) in raw.into_iter().enumerate() {
        let mut info = r.info;
        for (role, link) in [("parent", &r.parent), ("child", &r.child)] {
            if !link_index.contains_key(link.as_str()) {
                return Err(UrdfError::UndefinedLink {
                    joint: info.name.clone(),
                    role,
                    link: link.clone(),
                    at: line_at(info.line),
                });
            }
        }
        info.parent = link_index[r.parent.as_str()];
        info.child = link_index[r.child.as_str()];
        if let Some(first) = parent_joint[info.child] {
            return Err(UrdfError::TwoParents {
                link: r.child.clone(),
                first: joints[first].name.clone(),
                second: info.name.clone(),
                at: line_at(info.line),
            });
        }
        parent_joint[info.child] = Some(j);
        joints.push(info);
        mimics.push(r.mimic);
    }
    // Cycles: from every link, the chain of parents must reach a root. Each link is walked
    // once (a walk stops at a link already known to reach a root), so this is linear.
    {
        let parent_link = |l: usize| parent_joint[l].map(|j| joints[j].parent);
        if let Some(j) = find_cycle(links.len(), parent_link) {
            let j = parent_joint[j].expect("a link on a cycle has a parent joint");
            return Err(UrdfError::Cycle { joint: joints[j].name.clone(), at: line_at(joints[j].line) });
        }
    }
    let roots: Vec<usize> = (0..links.len()).filter(|&l| parent_joint[l].is_none()).collect();
    if roots.len() != 1 {
        let names: Vec<String> = roots.iter().take(6).map(|&l| format!("`{}`", clip(&links[l].name))).collect();
        return Err(UrdfError::Root {
            at: file_at,
            message: format!(
                "{} links are no joint's child ({}{}); a URDF is one tree with one root link",
                roots.len(),
                names.join(", "),
                if roots.len() > 6 { ", …" } else { "" }
            ),
        });
    }

    // Mimics: the leader must exist and be a one-DOF joint; no mimic cycles.
    for j in 0..joints.len() {
        let Some(m) = mimics[j].take() else { continue };
        if !joints[j].kind.is_one_dof() {
            continue; // <mimic> on a fixed (or floating) joint has nothing to drive: ignored.
        }
        let fail = |message: String| UrdfError::Mimic {
            joint: joints[j].name.clone(),
            leader: m.leader.clone(),
            message,
            at: line_at(m.line),
        };
        let Some(&leader) = joint_index.get(&m.leader) else {
            return Err(fail("there is no joint of that name".into()));
        };
        if leader == j {
            return Err(fail("a joint cannot mimic itself".into()));
        }
        if !joints[leader].kind.is_one_dof() {
            return Err(fail(format!(
                "the leader is a {} joint; only revolute, continuous and prismatic joints can be mimicked",
                joints[leader].kind_name()
            )));
        }
        joints[j].mimic = Some((m, leader));
    }
    if let Some(j) = find_cycle_start(joints.len(), |j| joints[j].mimic.as_ref().map(|(_, leader)| *leader)) {
        let (m, _) = joints[j].mimic.as_ref().expect("a joint whose leaders cycle is a mimic");
        return Err(UrdfError::Mimic {
            joint: joints[j].name.clone(),
            leader: m.leader.clone(),
            message: "the mimic leaders form a cycle".into(),
            at: line_at(m.line),
        });
    }

    Ok(Urdf {
        file,
        name: root.attr("name").unwrap_or_default().to_owned(),
        options: *options,
        links,
        joints,
        link_index,
        parent_joint,
        root: roots[0],
        collisions,
    })
}

/// In the graph of `n` nodes where each has at most one successor `next`, the first node (by
/// index) whose walk of successors never ends, and the node of a cycle where that walk first
/// comes back to itself: `(start, on_cycle)`. Linear: a walk stops at a node already known to
/// end.
fn walk_cycles(n: usize, next: impl Fn(usize) -> Option<usize>) -> Option<(usize, usize)> {
    // 0: not yet seen; 1: on the current walk; 2: its walk ends.
    let mut state = vec![0u8; n];
    let mut walk = Vec::new();
    for start in 0..n {
        let mut cur = Some(start);
        while let Some(c) = cur {
            match state[c] {
                2 => break,
                1 => return Some((start, c)),
                _ => {}
            }
            state[c] = 1;
            walk.push(c);
            cur = next(c);
        }
        for c in walk.drain(..) {
            state[c] = 2;
        }
    }
    None
}

/// A node on a cycle of the successor graph, if there is one (see [`walk_cycles`]).
fn find_cycle(n: usize, next: impl Fn(usize) -> Option<usize>) -> Option<usize> {
    walk_cycles(n, next).map(|(_, on_cycle)| on_cycle)
}

/// The first node whose walk never ends (see [`walk_cycles`]).
fn find_cycle_start(n: usize, next: impl Fn(usize) -> Option<usize>) -> Option<usize> {
    walk_cycles(n, next).map(|(start, _)| start)
}

impl JointInfo {
    fn kind_name(&self) -> &'static str {
        match self.kind {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
            Kind::Unsupported(k) => k,
        }
    }
}

/// Checks that an `xyz`/`rpy` attribute holds exactly three numbers (urdf-rs silently skips
/// tokens that are not numbers, so `"1 x 2 3"` would read as (1, 2, 3)).
fn check_triple(joint: &str, el: &xml::Element<'_>, attr: &str, at: &At) -> Result<(), UrdfError> {
    let Some(v) = el.attr(attr) else { return Ok(()) };
    let tokens: Vec<&str> = v.split_whitespace().collect();
    if tokens.len() != 3 || tokens.iter().any(|t| t.parse::<f64>().is_err()) {
        return Err(UrdfError::Invalid {
            element: format!("joint `{}`", clip(joint)),
            at: at.clone(),
            message: format!("<{} {attr}=\"{}\">: expected three numbers separated by spaces", el.name, clip(v)),
        });
    }
    Ok(())
}

/// Reads one `<joint>` element with urdf-rs and checks its numbers.
fn read_joint(src: &str, header: &str, el: &xml::Element<'_>, at: &dyn Fn(usize) -> At) -> Result<RawJoint, UrdfError> {
    let joint_at = at(el.start);
    let element = match el.attr("name") {
        Some(n) => format!("joint `{}`", clip(n)),
        None => "<joint>".to_owned(),
    };
    let doc = format!("{header}{}</robot>", &src[el.start..el.end]);
    let robot = urdf_rs::read_from_string(&doc).map_err(|e| {
        let msg = e.to_string();
        UrdfError::Invalid {
            element: element.clone(),
            at: joint_at.clone(),
            // urdf-rs quotes the input it rejects (a joint type, a number): keep it short.
            message: quote::clip_to(msg.strip_prefix("custom: ").unwrap_or(&msg), 200, 160).into_owned(),
        }
    })?;
    let Some(j) = robot.joints.into_iter().next() else {
        return Err(UrdfError::Invalid { element, at: joint_at, message: "urdf-rs read no joint from it".into() });
    };
    let name = j.name.clone();
    let child_at = |child: &str| el.child(child).map_or_else(|| joint_at.clone(), |c| at(c.start));
    if let Some(o) = el.child("origin") {
        check_triple(&name, o, "xyz", &child_at("origin"))?;
        check_triple(&name, o, "rpy", &child_at("origin"))?;
    }
    if let Some(a) = el.child("axis") {
        check_triple(&name, a, "xyz", &child_at("axis"))?;
    }
    let non_finite = |field: &str, value: f64, at: At| UrdfError::NonFinite {
        joint: name.clone(),
        field: field.to_owned(),
        value,
        at,
    };
    for (field, v) in [("xyz", j.origin.xyz), ("rpy", j.origin.rpy)] {
        if let Some(&x) = v.iter().find(|x| !x.is_finite()) {
            return Err(non_finite(&format!("<origin {field}>"), x, child_at("origin")));
        }
    }
    if let Some(&x) = j.axis.xyz.iter().find(|x| !x.is_finite()) {
        return Err(non_finite("<axis xyz>", x, child_at("axis")));
    }
    let out_of_range = |field: String, value: f64, at: At| UrdfError::OutOfRange {
        joint: name.clone(),
        field,
        value,
        limit: LENGTH_LIMIT,
        at,
    };
    for (c, &x) in ["x", "y", "z"].iter().zip(j.origin.xyz.iter()) {
        if x.abs() > LENGTH_LIMIT {
            return Err(out_of_range(format!("<origin xyz> {c}"), x, child_at("origin")));
        }
    }
    let kind = match j.joint_type {
        urdf_rs::JointType::Revolute => Kind::Revolute,
        urdf_rs::JointType::Continuous => Kind::Continuous,
        urdf_rs::JointType::Prismatic => Kind::Prismatic,
        urdf_rs::JointType::Fixed => Kind::Fixed,
        urdf_rs::JointType::Floating => Kind::Unsupported("floating"),
        urdf_rs::JointType::Planar => Kind::Unsupported("planar"),
        urdf_rs::JointType::Spherical => Kind::Unsupported("spherical"),
    };
    // Normalised here, without overflow: `0 1e200 1e200` is a fine direction, though its norm
    // computed plainly is infinite.
    let raw_axis = Vector3::from(*j.axis.xyz);
    let axis = match normalize3(&raw_axis) {
        Some(u) if norm3(&raw_axis) >= 1e-12 => u.into_inner(),
        _ if kind.is_one_dof() => {
            let xyz = el.child("axis").and_then(|a| a.attr("xyz")).unwrap_or_default().to_owned();
            return Err(UrdfError::ZeroAxis { joint: name, xyz, at: child_at("axis") });
        }
        _ => Vector3::x(), // a fixed (or floating) joint's axis is not used
    };
    let limits = match kind {
        Kind::Revolute | Kind::Prismatic => {
            if el.child("limit").is_none() {
                let kind = if kind == Kind::Revolute { "revolute" } else { "prismatic" };
                return Err(UrdfError::MissingLimit { joint: name, kind, at: joint_at });
            }
            let (lower, upper) = (j.limit.lower, j.limit.upper);
            for (field, v) in [("<limit lower>", lower), ("<limit upper>", upper)] {
                if v.is_nan() {
                    return Err(non_finite(field, v, child_at("limit")));
                }
            }
            if lower > upper {
                return Err(UrdfError::InvalidLimits { joint: name, lower, upper, at: child_at("limit") });
            }
            // A prismatic joint's limits are lengths (infinite ones mean "unlimited"); a revolute
            // joint's may be anything, ±1e308 being a common way to write "unlimited".
            if kind == Kind::Prismatic {
                for (field, v) in [("<limit lower>", lower), ("<limit upper>", upper)] {
                    if v.is_finite() && v.abs() > LENGTH_LIMIT {
                        return Err(out_of_range(field.into(), v, child_at("limit")));
                    }
                }
            }
            Limits::new(lower, upper)
        }
        _ => Limits::UNLIMITED,
    };
    let mimic = match &j.mimic {
        Some(m) => {
            let (multiplier, offset) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
            for (field, v) in [("<mimic multiplier>", multiplier), ("<mimic offset>", offset)] {
                if !v.is_finite() {
                    return Err(non_finite(field, v, child_at("mimic")));
                }
                // kinetik-core keeps a prismatic mimic's multiplier and offset within the length range.
                if kind == Kind::Prismatic && v.abs() > LENGTH_LIMIT {
                    return Err(out_of_range(field.into(), v, child_at("mimic")));
                }
            }
            let line = child_at("mimic").line.unwrap_or(0);
            Some(Mimic { leader: m.joint.clone(), multiplier, offset, line })
        }
        None => None,
    };
    let [r, p, y] = *j.origin.rpy;
    let origin = Isometry3::from_parts(
        Translation3::from(Vector3::from(*j.origin.xyz)),
        // nalgebra's from_euler_angles(roll, pitch, yaw) is Rz(yaw)·Ry(pitch)·Rx(roll): URDF's rpy.
        UnitQuaternion::from_euler_angles(r, p, y),
    );
    Ok(RawJoint {
        info: JointInfo {
            name,
            line: joint_at.line.unwrap_or(0),
            kind,
            parent: 0,
            child: 0,
            origin,
            axis,
            limits,
            mimic: None,
        },
        parent: j.parent.link,
        child: j.child.link,
        mimic,
    })
}

impl Urdf {
    /// The `name` attribute of `<robot>` (empty if absent).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file this was loaded from (`None` for [`parse_str`]).
    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
    }

    /// The root link: the one link that is no joint's child.
    pub fn root_link(&self) -> &str {
        &self.links[self.root].name
    }

    /// All link names, in file order.
    pub fn link_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.links.iter().map(|l| l.name.as_str())
    }

    /// All joint names, in file order (fixed ones included).
    pub fn joint_names(&self) -> impl Iterator<Item = &str> + '_ {
        self.joints.iter().map(|j| j.name.as_str())
    }

    /// Links that are no joint's parent (the usual tips), in file order.
    pub fn leaf_links(&self) -> impl Iterator<Item = &str> + '_ {
        let parents: HashSet<usize> = self.joints.iter().map(|j| j.parent).collect();
        self.links.iter().enumerate().filter(move |(i, _)| !parents.contains(i)).map(|(_, l)| l.name.as_str())
    }

    /// The whole tree as a rig rooted at [`root_link`](Urdf::root_link), joints in file order.
    pub fn whole_tree(&self) -> Result<Rig, UrdfError> {
        self.build(self.root, (0..self.joints.len()).collect())
    }

    /// The serial chain from `base_link` to `tip_link`: the joints on the path between them,
    /// θ in order from base to tip. `base_link` must be `tip_link` or one of its ancestors.
    ///
    /// A chain without a movable joint (`base_link == tip_link`, or only fixed joints between
    /// them) is [`UrdfError::NoMovableJoint`]: there would be nothing to solve for.
    pub fn chain(&self, base_link: &str, tip_link: &str) -> Result<Rig, UrdfError> {
        let base = self.link(base_link)?;
        let tip = self.link(tip_link)?;
        let mut path = self.path(base, tip)?;
        path.reverse();
        let rig = self.build(base, path)?;
        if rig.dof() == 0 {
            return Err(UrdfError::NoMovableJoint {
                base: base_link.to_owned(),
                tips: vec![tip_link.to_owned()],
                at: self.at(Some(self.links[tip].line)),
            });
        }
        Ok(rig)
    }

    /// The union of the chains from `base_link` to each of `tip_links` (a sub-tree with several
    /// end effectors), joints in file order. As for [`chain`](Urdf::chain), a union without a
    /// movable joint is [`UrdfError::NoMovableJoint`].
    pub fn chains(&self, base_link: &str, tip_links: &[&str]) -> Result<Rig, UrdfError> {
        let base = self.link(base_link)?;
        let mut set = HashSet::new();
        for tip in tip_links {
            set.extend(self.path(base, self.link(tip)?)?);
        }
        let mut joints: Vec<usize> = set.into_iter().collect();
        joints.sort_unstable();
        let rig = self.build(base, joints)?;
        if rig.dof() == 0 {
            let line = match tip_links {
                [tip] => self.link_index.get(*tip).map(|&l| self.links[l].line),
                _ => None,
            };
            return Err(UrdfError::NoMovableJoint {
                base: base_link.to_owned(),
                tips: tip_links.iter().map(|t| (*t).to_owned()).collect(),
                at: self.at(line),
            });
        }
        Ok(rig)
    }

    fn at(&self, line: Option<usize>) -> At {
        At { file: self.file.clone(), line }
    }

    fn link(&self, name: &str) -> Result<usize, UrdfError> {
        self.link_index
            .get(name)
            .copied()
            .ok_or_else(|| UrdfError::UnknownLink { link: name.to_owned(), at: self.at(None) })
    }

    /// Joints from `tip` up to `base` (tip first).
    fn path(&self, base: usize, tip: usize) -> Result<Vec<usize>, UrdfError> {
        let mut path = Vec::new();
        let mut cur = tip;
        while cur != base {
            let Some(j) = self.parent_joint[cur] else {
                return Err(UrdfError::NotBelow {
                    base: self.links[base].name.clone(),
                    tip: self.links[tip].name.clone(),
                    root: self.links[self.root].name.clone(),
                    at: self.at(Some(self.links[tip].line)),
                });
            };
            path.push(j);
            cur = self.joints[j].parent;
        }
        Ok(path)
    }

    /// For a mimic joint: the joint of `set` whose parameter finally drives it, with the composed
    /// multiplier and offset, or `None` if no leader along its chain of mimics is in `set`.
    ///
    /// The driver is the last joint of `set` on the chain: if the chain ends at a free joint in
    /// `set`, that one; otherwise the last set member, whose own leader lies outside `set` (it
    /// gets its own parameter or an error, by [`MimicPolicy`]). Leaders outside `set` are passed
    /// through with their multipliers and offsets, so the composition stays exact.
    fn resolve_mimic(&self, j: usize, set: &HashSet<usize>) -> Option<(usize, f64, f64)> {
        let (mut m, mut o) = (1.0, 0.0);
        let mut cur = j;
        let mut found = None;
        // Mimic cycles were rejected when parsing, so this ends.
        while let Some((mimic, leader)) = &self.joints[cur].mimic {
            // value(j) = m·value(cur) + o, and value(cur) = multiplier·value(leader) + offset.
            o += m * mimic.offset;
            m *= mimic.multiplier;
            cur = *leader;
            if set.contains(&cur) {
                found = Some((cur, m, o));
            }
        }
        found
    }

    fn build(&self, base: usize, joints: Vec<usize>) -> Result<Rig, UrdfError> {
        let set: HashSet<usize> = joints.iter().copied().collect();
        let mut b = RigBuilder::new(self.links[base].name.clone());
        // Parameters so far, and the first joint beyond kinetik-core's cap.
        let mut dof = 0usize;
        let mut over_cap = None;
        for &j in &joints {
            let info = &self.joints[j];
            // `info.axis` is a unit vector (normalised without overflow when read).
            let kind = match info.kind {
                Kind::Revolute | Kind::Continuous => JointKind::revolute(info.axis),
                Kind::Prismatic => JointKind::prismatic(info.axis),
                Kind::Fixed => JointKind::Fixed,
                Kind::Unsupported(_) if self.options.floating_as_fixed => JointKind::Fixed,
                Kind::Unsupported(kind) => {
                    return Err(UrdfError::UnsupportedJoint {
                        joint: info.name.clone(),
                        kind,
                        at: self.at(Some(info.line)),
                    });
                }
            };
            let mut spec = JointSpec::new(
                info.name.clone(),
                self.links[info.parent].name.clone(),
                self.links[info.child].name.clone(),
                kind,
            )
            .origin(info.origin);
            if info.kind != Kind::Continuous && kind.is_movable() {
                spec.limits = Some(info.limits);
            }
            if let Some((mimic, _)) = &info.mimic {
                match self.resolve_mimic(j, &set) {
                    Some((leader, m, o)) => spec = spec.mimic(self.joints[leader].name.clone(), m, o),
                    None if self.options.mimic_leader_outside == MimicPolicy::Independent => {}
                    None => {
                        return Err(UrdfError::Mimic {
                            joint: info.name.clone(),
                            leader: mimic.leader.clone(),
                            message: format!(
                                "the leader is not part of the requested rig (rooted at `{}`); use MimicPolicy::Independent to give this joint its own parameter",
                                self.links[base].name
                            ),
                            at: self.at(Some(mimic.line)),
                        });
                    }
                }
            }
            if kind.is_movable() && spec.mimic.is_none() {
                dof += 1;
                if dof == MAX_DOF + 1 {
                    over_cap = Some(j);
                }
            }
            b.push(spec);
        }
        // Refused here, so the message names the file and the first joint over the cap.
        if let Some(j) = over_cap {
            return Err(UrdfError::Core {
                element: format!("joint `{}`", clip(&self.joints[j].name)),
                at: self.at(Some(self.joints[j].line)),
                source: Box::new(kinetik_core::Error::TooManyDofs { dof, max: MAX_DOF }),
            });
        }
        b.build().map_err(|e| self.core_error(e))
    }

    /// Wraps a kinetik-core error, naming the URDF joint (and its line) it is about.
    fn core_error(&self, source: kinetik_core::Error) -> UrdfError {
        use kinetik_core::Error as E;
        let joint = match &source {
            E::ZeroAxis { joint } | E::InvalidLimits { joint, .. } | E::Cycle { joint } => Some(joint.as_str()),
            E::UnknownParent { joint, .. } => Some(joint.as_str()),
            E::TwoParents { second, .. } => Some(second.as_str()),
            E::DuplicateName { what: "joint", name } => Some(name.as_str()),
            // "origin x of joint `elbow`": the name between the backticks.
            E::NonFinite { what, .. } | E::OutOfRange { what, .. } => what.split('`').nth(1),
            _ => None,
        };
        let found = joint.and_then(|n| self.joints.iter().find(|j| j.name == n));
        let source = Box::new(source);
        match found {
            Some(j) => {
                UrdfError::Core { element: format!("joint `{}`", clip(&j.name)), at: self.at(Some(j.line)), source }
            }
            None => UrdfError::Core { element: format!("robot `{}`", clip(&self.name)), at: self.at(None), source },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn core_errors_name_the_joint_and_line() {
        let urdf = parse_str(
            "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<joint name=\"j\" type=\"fixed\">\n<parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>",
            &LoadOptions::default(),
        )
        .unwrap();
        let e = urdf.core_error(kinetik_core::Error::ZeroAxis { joint: "j".into() });
        assert!(matches!(e, UrdfError::Core { .. }));
        assert_eq!(e.to_string(), "joint `j` (line 4): joint `j` has a zero-length axis");
        let e = urdf.core_error(kinetik_core::Error::EmptyRig);
        assert_eq!(e.to_string(), "robot `r`: the rig has no movable joint");
    }
}
