//! The error type of kinetik-urdf.

use std::path::PathBuf;

pub use kinetik_core::At;

use crate::quote::clip;

/// Everything that can go wrong reading a URDF file (or an SRDF file for it) or extracting a
/// rig from it.
///
/// Every message names the file (when loading from one), the element and the joint or link
/// concerned, and the line where it can be recovered.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read URDF file {}: {source}", path.display())]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The document is not well-formed XML, or its root element is not `<robot>`.
    #[error("malformed XML{at}, column {column}: {message}")]
    Xml {
        /// File and line.
        at: At,
        /// 1-based column, in characters.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// An element that is well-formed XML but not valid URDF (or SRDF): a missing attribute or
    /// child (`name`, `type`, `<parent>`, `velocity` of `<limit>`, `link1` of
    /// `<disable_collisions>`, …), an unknown joint type, a number that does not parse.
    /// `element` names it, e.g. ``joint `panda_joint1` `` or `<link>`.
    #[error("{element}{at}: {message}")]
    Invalid {
        /// The element, with its name when it has one.
        element: String,
        /// File and line.
        at: At,
        /// What is wrong (urdf-rs's message where it is the one that noticed).
        message: String,
    },
    /// Two `<link>`s or two `<joint>`s with the same name.
    #[error("{what} `{n}`{at}: duplicate {what} name (first defined on line {first_line})", n = clip(.name))]
    DuplicateName {
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The repeated name.
        name: String,
        /// The second definition.
        at: At,
        /// Line of the first definition.
        first_line: usize,
    },
    /// A joint whose `<parent>` or `<child>` names a link that no `<link>` element defines.
    #[error("joint `{j}`{at}: {role} link `{l}` is not defined by any <link> element", j = clip(.joint), l = clip(.link))]
    UndefinedLink {
        /// The joint.
        joint: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The link name as written.
        link: String,
        /// File and line of the joint.
        at: At,
    },
    /// A link that is the child of two joints.
    #[error(
        "joint `{s}`{at}: its child link `{l}` is already the child of joint `{f}`",
        s = clip(.second), l = clip(.link), f = clip(.first)
    )]
    TwoParents {
        /// The link.
        link: String,
        /// One joint naming it as child.
        first: String,
        /// The other (its line is in `at`).
        second: String,
        /// File and line of the second joint.
        at: At,
    },
    /// Joints whose parents loop back on themselves.
    #[error("joint `{j}`{at}: part of a cycle (its chain of parent links never reaches a root)", j = clip(.joint))]
    Cycle {
        /// One joint on the cycle.
        joint: String,
        /// File and line of that joint.
        at: At,
    },
    /// The tree has no root link or more than one (a URDF is one tree).
    #[error("robot{at}: {message}")]
    Root {
        /// File.
        at: At,
        /// What is wrong, naming the candidate roots.
        message: String,
    },
    /// A floating, planar or spherical joint in the requested rig (kinetik joints have one
    /// degree of freedom). [`LoadOptions::floating_as_fixed`](crate::LoadOptions) makes them fixed instead.
    #[error(
        "joint `{j}`{at}: type `{kind}` is not supported (kinetik joints have one degree of freedom); set LoadOptions::floating_as_fixed to treat it as fixed",
        j = clip(.joint)
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// `floating`, `planar` or `spherical`.
        kind: &'static str,
        /// File and line.
        at: At,
    },
    /// A revolute, continuous or prismatic joint with a zero `<axis xyz>`.
    #[error("joint `{j}`{at}: <axis xyz=\"{x}\"> has zero length", j = clip(.joint), x = clip(.xyz))]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// The axis as written.
        xyz: String,
        /// File and line of the `<axis>` element.
        at: At,
    },
    /// NaN or infinity where a finite number is needed (origin, axis, mimic), or NaN in a limit.
    #[error("joint `{j}`{at}: {field} is not finite ({value})", j = clip(.joint))]
    NonFinite {
        /// The joint.
        joint: String,
        /// Which value, e.g. `<origin xyz>`.
        field: String,
        /// The value as parsed.
        value: f64,
        /// File and line of the element holding it.
        at: At,
    },
    /// `<limit lower upper>` with lower > upper.
    #[error("joint `{j}`{at}: <limit> lower {lower} > upper {upper}", j = clip(.joint))]
    InvalidLimits {
        /// The joint.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
        /// File and line of the `<limit>` element.
        at: At,
    },
    /// A revolute or prismatic joint without `<limit>` (URDF requires one; urdf-rs would read
    /// it as the range [0, 0]).
    #[error(
        "joint `{j}`{at}: a {kind} joint needs a <limit lower=… upper=… effort=… velocity=…> element",
        j = clip(.joint)
    )]
    MissingLimit {
        /// The joint.
        joint: String,
        /// `revolute` or `prismatic`.
        kind: &'static str,
        /// File and line of the joint.
        at: At,
    },
    /// A `<mimic>` that cannot be honoured: unknown or unsuitable leader joint, a mimic cycle,
    /// or (with [`MimicPolicy::Error`](crate::MimicPolicy)) a leader outside the requested rig.
    #[error("joint `{j}`{at}: <mimic joint=\"{l}\">: {message}", j = clip(.joint), l = clip(.leader))]
    Mimic {
        /// The mimicking joint.
        joint: String,
        /// The joint named in `<mimic joint>`.
        leader: String,
        /// What is wrong.
        message: String,
        /// File and line of the `<mimic>` element.
        at: At,
    },
    /// A link name given to [`Urdf::chain`](crate::Urdf::chain) or
    /// [`Urdf::chains`](crate::Urdf::chains) that the file does not define.
    #[error("no link `{l}`{at}", l = clip(.link))]
    UnknownLink {
        /// The name asked for.
        link: String,
        /// The file.
        at: At,
    },
    /// A tip link that is not below the base link.
    #[error(
        "link `{t}`{at} is not below link `{b}`: the path from `{t}` up to the root (`{r}`) does not pass through `{b}`",
        t = clip(.tip), b = clip(.base), r = clip(.root)
    )]
    NotBelow {
        /// The base asked for.
        base: String,
        /// The tip asked for (its line is in `at`).
        tip: String,
        /// The tree's root.
        root: String,
        /// File and line of the tip's `<link>`.
        at: At,
    },
    /// Elements nested deeper than [`MAX_DEPTH`](crate::MAX_DEPTH) (urdf-rs parses an element
    /// recursively, and a hostile file nested 20 000 deep overflowed its stack).
    #[error("<{e}>{at}: elements nested deeper than {max} (kinetik_urdf::MAX_DEPTH)", e = clip(.element))]
    TooDeep {
        /// The first element too deep, by tag name.
        element: String,
        /// The cap.
        max: usize,
        /// File and line of that element.
        at: At,
    },
    /// A length beyond [`LENGTH_LIMIT`](kinetik_core::LENGTH_LIMIT) (±1e100): an `<origin xyz>`
    /// component, a prismatic joint's `<limit lower/upper>` or `<mimic offset/multiplier>`, where
    /// forward kinematics and costs would overflow to infinity or NaN.
    #[error("joint `{j}`{at}: {field} is {value:e}, beyond ±{limit:e} (kinetik_core::LENGTH_LIMIT)", j = clip(.joint))]
    OutOfRange {
        /// The joint.
        joint: String,
        /// Which value, e.g. `<origin xyz> x`.
        field: String,
        /// The value as parsed.
        value: f64,
        /// The largest magnitude allowed.
        limit: f64,
        /// File and line of the element holding it.
        at: At,
    },
    /// [`Urdf::chain`](crate::Urdf::chain) or [`Urdf::chains`](crate::Urdf::chains) between
    /// links with no movable joint on the way (the base is the tip, or only fixed joints lie
    /// between): a rig with nothing to solve for.
    #[error("no movable joint between base `{b}` and {t}{at}", b = clip(.base), t = tip_list(.tips))]
    NoMovableJoint {
        /// The base asked for.
        base: String,
        /// The tips asked for.
        tips: Vec<String>,
        /// The file, and the line of the tip's `<link>` for one tip.
        at: At,
    },
    /// A link's `<collision>` element that cannot be read: no `<geometry>`, an empty or unknown
    /// shape (the message lists the supported ones), a size that is missing, not a number, not
    /// finite, negative (zero for a radius) or beyond [`LENGTH_LIMIT`](kinetik_core::LENGTH_LIMIT),
    /// an `<origin>` that is not three finite numbers, a zero mesh scale or an empty mesh
    /// filename.
    #[error("link `{l}`{at}: {c}: {field} {message}", l = clip(.link), c = collision_tag(.collision.as_deref()))]
    Collision {
        /// The link holding the `<collision>`.
        link: String,
        /// The `<collision name>`, if it has one.
        collision: Option<Box<str>>,
        /// The value or element at fault, e.g. `<sphere radius>`, `<box size> y`, `<geometry>`.
        // This and `collision` are `Box<str>` rather than `String` to keep `UrdfError` small.
        field: Box<str>,
        /// What is wrong with it, quoting the value as written.
        message: String,
        /// File and line of the element holding the value (of the `<collision>` itself when
        /// its `<geometry>` is missing).
        at: At,
    },
    /// The SRDF file could not be read.
    #[error("cannot read SRDF file {}: {source}", path.display())]
    SrdfIo {
        /// The path as given.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An SRDF `<disable_collisions>` naming a link that the URDF does not define.
    #[error(
        "<disable_collisions {attribute}=\"{l}\">{at}: the URDF (robot `{r}`) has no link `{l}`",
        l = clip(.link), r = clip(.robot)
    )]
    SrdfUnknownLink {
        /// `"link1"` or `"link2"`.
        attribute: &'static str,
        /// The link name as written.
        link: String,
        /// The URDF's `<robot name>`.
        robot: String,
        /// File and line of the `<disable_collisions>` element.
        at: At,
    },
    /// An error from kinetik-core while building the rig, with the URDF element it concerns.
    // The core's message names the joint whole: cut it like every quoted input.
    #[error("{element}{at}: {s}", s = kinetik_core::text::clip_to(&.source.to_string(), 300, 240))]
    Core {
        /// The element, e.g. ``joint `x` ``, or `robot`.
        element: String,
        /// File and line.
        at: At,
        /// The core error (boxed to keep `UrdfError` small).
        source: Box<kinetik_core::Error>,
    },
}

impl From<kinetik_core::Error> for UrdfError {
    fn from(source: kinetik_core::Error) -> Self {
        UrdfError::Core { element: "robot".into(), at: At::default(), source: Box::new(source) }
    }
}

/// `<collision>` or `<collision name="n">` (the name clipped).
fn collision_tag(name: Option<&str>) -> String {
    match name {
        Some(n) => format!("<collision name=\"{}\">", clip(n)),
        None => "<collision>".to_owned(),
    }
}

/// "tip `a`" or "tips `a`, `b`" (at most six, each clipped).
fn tip_list(tips: &[String]) -> String {
    let names: Vec<String> = tips.iter().take(6).map(|t| format!("`{}`", clip(t))).collect();
    let more = if tips.len() > 6 { format!(", … ({} in all)", tips.len()) } else { String::new() };
    format!("tip{} {}{more}", if tips.len() == 1 { "" } else { "s" }, names.join(", "))
}
