//! BVH motion-capture files to kinetik rigs and joint values, and back.
//!
//! ```
//! use kinetik_bvh::parse_str;
//! use kinetik_core::kinematics::link_pose;
//!
//! let bvh = parse_str(
//!     "HIERARCHY
//!      ROOT Hips
//!      {
//!        OFFSET 0 0 0
//!        CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
//!        JOINT Chest
//!        {
//!          OFFSET 0 10 0
//!          CHANNELS 3 Zrotation Xrotation Yrotation
//!          End Site
//!          {
//!            OFFSET 0 5 0
//!          }
//!        }
//!      }
//!      MOTION
//!      Frames: 1
//!      Frame Time: 0.0333333
//!      1 2 3 90 0 0 0 0 0",
//! )?;
//! let rig = bvh.rig()?;
//! assert_eq!(rig.dof(), 9); // one parameter per channel, in the file's order
//! let theta = bvh.frame(0).unwrap(); // radians for rotations
//! let head = link_pose(&rig, rig.link_id("Chest_end")?, &theta)?;
//! // Hips is at (1, 2, 3), turned 90° about z: "up" (y) becomes −x.
//! assert!((head.translation.vector - kinetik_core::nalgebra::Vector3::new(-14.0, 2.0, 3.0)).norm() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # What is read
//!
//! `HIERARCHY`, then one or more `ROOT` trees of `JOINT`s and `End Site`s, each body holding
//! `OFFSET x y z` and (optionally, default none) `CHANNELS n name…` with 0 to 6 distinct channels
//! among `Xposition Yposition Zposition Xrotation Yrotation Zrotation` in any order; then
//! `MOTION`, `Frames: N`, `Frame Time: t` and N rows, one per line, of one number per channel.
//! Keywords and channel names are matched in any letter case; tokens may be separated by any
//! whitespace (tabs, CRLF or CR line ends, trailing spaces); `{` and `}` need no space around
//! them; `Frames:12` and `Frame Time : 0.01` are accepted; a UTF-8 byte-order mark is skipped;
//! the `HIERARCHY` keyword may be omitted. A joint's name is the rest of its `ROOT`/`JOINT` line
//! up to a brace (words joined by one space), so `mixamorig:Hips` and `Left Hip` both work.
//! Everything else — a malformed number, NaN or infinity, an unknown or repeated channel, a
//! missing brace or `OFFSET`, a truncated file, a row with the wrong number of values, a
//! `Frames:` count that does not match the rows — is a [`BvhError`] naming the file, line and
//! joint or token. Nothing here panics on any input, and nesting depth is not limited by the
//! stack (the parser and writer are iterative).
//!
//! # Limits on hostile input
//!
//! - At most [`MAX_DEPTH`] (256) nested joints, [`MAX_JOINTS`] (10 000) joints and End Sites
//!   together, and [`MAX_CHANNELS`] (2000, [`kinetik_core::MAX_DOF`]) channels: beyond them, a
//!   [`BvhError::TooLarge`] at the `JOINT`, `End Site` or `CHANNELS` line, found before anything
//!   of that size is allocated.
//! - OFFSETs and position-channel values beyond [`kinetik_core::LENGTH_LIMIT`] (±1e100) are
//!   [`BvhError::OutOfRange`] (file, line, joint or frame and channel), and so is a
//!   [`Bvh::set_scale`] that would take one beyond it; forward kinematics then stays finite.
//!   Rotation values may be any finite number of degrees.
//! - Memory is sized by the text read, never by the `Frames:` header.
//! - Error messages quote at most 48 characters of a token or name; longer ones are cut to
//!   their first 40 characters and `… (N bytes)`.
//!
//! # Semantics (and their source)
//!
//! A joint's transform relative to its parent joint's frame is
//!
//! ```text
//! M = Translate(OFFSET) · Translate(p) · R_c1 · R_c2 · R_c3
//! ```
//!
//! where `p` collects the joint's position channels (along the *parent's* axes) and
//! `c1, c2, c3` are its rotation channels in the order listed: each rotation is about an axis
//! of the frame already rotated by the channels before it (intrinsic rotations), so for the
//! common `Zrotation Xrotation Yrotation` the rotation is `Rz · Rx · Ry` (column vectors). This
//! is J. Thingvold's Biovision description ("Biovision BVH", University of Wisconsin CS 838,
//! 1999, research.cs.wisc.edu/graphics/Courses/cs-838-1999/Jeff/BVH.html), which for that
//! channel order concatenates the matrices "from left to right Y, X and Z", `vR = vYXZ`, with row
//! vectors — the transpose of `Rz · Rx · Ry` — and applies the translation after the rotation
//! (row vectors) i.e. before it (column vectors); M. Meredith and S. Maddock, "Motion Capture
//! File Formats Explained" (University of Sheffield, 2001) describe the format the same way.
//! The root's position channels (and, in files that have them, any joint's) therefore move it
//! along its parent frame's axes; a position channel listed after a rotation channel still
//! translates along the parent's axes (as in Blender's importer).
//!
//! # The rig
//!
//! [`Bvh::rig`] builds a [`kinetik_core::Rig`]:
//!
//! - The base link is called `world` ([`Bvh::set_base_link`] changes it); every `ROOT` hangs
//!   off it.
//! - **One link per BVH joint, named exactly as the joint**, placed at the joint (its frame is
//!   `M` above, composed down the tree), so goals can name BVH joints.
//! - Each channel is a one-parameter joint named [`channel_joint_name`] `"<joint>.<channel>"`,
//!   e.g. `Hips.Xposition` (prismatic along x) or `LeftKnee.Zrotation` (revolute about z);
//!   the position channels of a joint come first (in their listed order), then its rotation
//!   channels in their listed order. The first one carries the OFFSET as its origin. The link
//!   between two channels is named like the channel joint before it (`LeftKnee.Zrotation` is
//!   the frame after the z rotation); the last channel's child is the link named after the BVH
//!   joint. A joint with no channels is one fixed joint named like the joint.
//! - Each `End Site` is a fixed joint and a link named [`end_site_name`]: `"<joint>_end"`
//!   (a second End Site of the same joint: `"<joint>_end2"`, and so on).
//! - No joint limits (BVH has none).
//!
//! Generated names that clash with a BVH joint's name (a joint called `Hips_end` beside an
//! End Site of `Hips`, or one called `world`) are a [`BvhError::Core`] naming the joint.
//!
//! # Joint values, units
//!
//! θ has one entry per channel, in the file's channel order across the whole file (joints in
//! file order, each joint's channels in its CHANNELS order) — except that within one joint,
//! position channels listed after rotation channels are moved before them, as their joints are
//! in the rig. For the usual files (positions first, or only on the root) a MOTION row maps 1:1
//! onto θ; [`Bvh::theta_columns`] gives the mapping in every case. [`Bvh::frame`] and
//! [`Bvh::frames`] convert rotations from degrees to radians and multiply positions (and
//! OFFSETs in the rig) by [`Bvh::scale`] (1 by default: file units; 0.01 turns the usual
//! centimetres into metres). [`Bvh::with_frames`] goes back: radians in, degrees out, positions
//! divided by the scale.
//!
//! # Writing
//!
//! [`write`](fn@crate::write) prints the hierarchy (tabs, one keyword per line, End Sites after child joints)
//! and the motion; numbers are printed in Rust's shortest form that parses back to the same
//! `f64`, so parse → write → parse reproduces every value exactly.

mod error;
mod parse;
use kinetik_core::text as quote;
mod write;

use std::fmt;
use std::path::{Path, PathBuf};

use kinetik_core::nalgebra::{Isometry3, Vector3};
use kinetik_core::{JointKind, JointSpec, LENGTH_LIMIT, Rig, RigBuilder};

pub use error::{At, BvhError};
pub use write::{write, write_file};

use quote::clip;

/// The deepest joint nesting a hierarchy may have, a `ROOT` being depth 1: 256. Motion-capture
/// skeletons stay below 20 (hips, spine, shoulder, arm, forearm, hand and three finger bones
/// is 12). Deeper files are [`BvhError::TooLarge`] at the `JOINT` that crosses the cap.
pub const MAX_DEPTH: usize = 256;

/// The most `ROOT`s, `JOINT`s and `End Site`s a hierarchy may have together: 10 000 (a full
/// body with fingers and face has a few hundred). Each becomes a link of the rig.
pub const MAX_JOINTS: usize = 10_000;

/// The most channels a hierarchy may have: [`kinetik_core::MAX_DOF`] (2000), since each channel
/// is a parameter of the rig. A file with more is refused at its `CHANNELS` line, before
/// anything of that size is allocated.
pub const MAX_CHANNELS: usize = kinetik_core::MAX_DOF;

/// The largest position-channel value (in magnitude) of the motion, where it is, for checking
/// a new scale without reading every frame again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MaxPosition {
    /// `|value|`, file units.
    pub value: f64,
    /// 0-based frame.
    pub frame: usize,
    /// Column in a row.
    pub column: usize,
    /// Line of the frame row, when read from text.
    pub line: Option<usize>,
}

/// One BVH channel: a translation along or a rotation about an axis of the joint's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Translation along x (file units).
    Xposition,
    /// Translation along y.
    Yposition,
    /// Translation along z.
    Zposition,
    /// Rotation about x (degrees in the file).
    Xrotation,
    /// Rotation about y.
    Yrotation,
    /// Rotation about z.
    Zrotation,
}

impl Channel {
    /// All six channels.
    pub const ALL: [Channel; 6] = [
        Channel::Xposition,
        Channel::Yposition,
        Channel::Zposition,
        Channel::Xrotation,
        Channel::Yrotation,
        Channel::Zrotation,
    ];

    /// The name as written in BVH files, e.g. `Zrotation`.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// The channel called `name`, in any letter case.
    pub fn from_name(name: &str) -> Option<Channel> {
        Channel::ALL.into_iter().find(|c| c.name().eq_ignore_ascii_case(name))
    }

    /// Whether this is a rotation channel (degrees in the file, radians in θ).
    pub fn is_rotation(self) -> bool {
        matches!(self, Channel::Xrotation | Channel::Yrotation | Channel::Zrotation)
    }

    /// The unit axis (x, y or z) the channel moves along or about.
    pub fn axis(self) -> Vector3<f64> {
        match self {
            Channel::Xposition | Channel::Xrotation => Vector3::x(),
            Channel::Yposition | Channel::Yrotation => Vector3::y(),
            Channel::Zposition | Channel::Zrotation => Vector3::z(),
        }
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The rig joint (and intermediate link) name of `channel` of BVH joint `joint`:
/// `"<joint>.<channel>"`, e.g. `Hips.Zrotation`.
pub fn channel_joint_name(joint: &str, channel: Channel) -> String {
    format!("{joint}.{channel}")
}

/// The rig link (and fixed joint) name of the `k`-th (0-based) End Site of BVH joint `joint`:
/// `"<joint>_end"` for the first, `"<joint>_end2"`, `"<joint>_end3"`, … for further ones.
pub fn end_site_name(joint: &str, k: usize) -> String {
    if k == 0 { format!("{joint}_end") } else { format!("{joint}_end{}", k + 1) }
}

/// One `ROOT` or `JOINT` of a BVH hierarchy.
#[derive(Debug, Clone, PartialEq)]
pub struct BvhJoint {
    /// The name, as written (words joined by one space).
    pub name: String,
    /// Index of the parent joint in [`Bvh::joints`]; `None` for a root.
    pub parent: Option<usize>,
    /// `OFFSET`: the joint's position in its parent's frame, in file units.
    pub offset: [f64; 3],
    /// `CHANNELS`, in the order listed.
    pub channels: Vec<Channel>,
    /// The `OFFSET`s of the joint's End Sites (usually none or one).
    pub end_sites: Vec<[f64; 3]>,
    /// Column of the first channel in a row of [`Bvh::raw_frame`]: rows are kept with the
    /// columns in joint order, which is the file's order unless a joint's `CHANNELS` line comes
    /// after one of its child joints (the values are then moved to their joint's place).
    pub column: usize,
    /// 1-based line of the `ROOT`/`JOINT` keyword (0 for joints not read from text).
    pub line: usize,
}

/// A parsed BVH file: the hierarchy and the motion, checked.
///
/// Joints are in file order (a parent before its children, each subtree contiguous). Motion
/// values are kept as written (degrees, file units), one row per frame with the columns in
/// joint order ([`BvhJoint::column`]); [`frame`](Bvh::frame) converts a row to θ.
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    file: Option<PathBuf>,
    joints: Vec<BvhJoint>,
    frame_time: f64,
    frame_count: usize,
    channels: usize,
    /// `frame_count × channels` values, row-major.
    data: Vec<f64>,
    /// For each θ entry, its column in a row.
    theta_columns: Vec<usize>,
    /// For each θ entry, whether it is a rotation.
    theta_rotation: Vec<bool>,
    scale: f64,
    base_link: String,
    /// The largest position-channel value of `data`, if there is one.
    max_position: Option<MaxPosition>,
}

/// Reads and checks the BVH file at `path`. Error messages name the file.
pub fn load_file(path: impl AsRef<Path>) -> Result<Bvh, BvhError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| BvhError::Io { path: path.to_owned(), source })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let prefix = std::str::from_utf8(&e.as_bytes()[..valid]).unwrap_or("");
        BvhError::Encoding { at: At { file: Some(path.to_owned()), line: Some(parse::line_after(prefix)) } }
    })?;
    parse::parse(&text, Some(path.to_owned()))
}

/// Parses and checks BVH text held in a string.
pub fn parse_str(text: &str) -> Result<Bvh, BvhError> {
    parse::parse(text, None)
}

impl std::str::FromStr for Bvh {
    type Err = BvhError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_str(s)
    }
}

impl Bvh {
    pub(crate) fn from_parts(
        file: Option<PathBuf>,
        joints: Vec<BvhJoint>,
        frame_time: f64,
        frame_count: usize,
        data: Vec<f64>,
    ) -> Bvh {
        let channels = joints.iter().map(|j| j.channels.len()).sum();
        let mut theta_columns = Vec::with_capacity(channels);
        let mut theta_rotation = Vec::with_capacity(channels);
        for j in &joints {
            for rotations in [false, true] {
                for (k, c) in j.channels.iter().enumerate() {
                    if c.is_rotation() == rotations {
                        theta_columns.push(j.column + k);
                        theta_rotation.push(rotations);
                    }
                }
            }
        }
        Bvh {
            file,
            joints,
            frame_time,
            frame_count,
            channels,
            data,
            theta_columns,
            theta_rotation,
            scale: 1.0,
            base_link: "world".to_owned(),
            max_position: None,
        }
    }

    /// The file this was loaded from (`None` for [`parse_str`]).
    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
    }

    /// All joints, in file order (roots and parents before their children).
    pub fn joints(&self) -> &[BvhJoint] {
        &self.joints
    }

    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&BvhJoint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The number of channels of the whole hierarchy: values per MOTION row, and θ's length.
    pub fn channel_count(&self) -> usize {
        self.channels
    }

    /// The number of frames.
    pub fn frame_count(&self) -> usize {
        self.frame_count
    }

    /// Seconds per frame (`Frame Time:`).
    pub fn frame_time(&self) -> f64 {
        self.frame_time
    }

    /// Sets the seconds per frame written by [`write`](fn@crate::write); must be finite and ≥ 0.
    pub fn set_frame_time(&mut self, seconds: f64) -> Result<(), BvhError> {
        if !(seconds.is_finite() && seconds >= 0.0) {
            return Err(BvhError::InvalidOption {
                name: "frame_time",
                reason: format!("must be finite and ≥ 0, got {seconds}"),
            });
        }
        self.frame_time = seconds;
        Ok(())
    }

    /// The factor from file units to rig units for OFFSETs and position channels (default 1).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Sets the unit scale used by [`rig`](Bvh::rig), [`frame`](Bvh::frame) and
    /// [`with_frames`](Bvh::with_frames), e.g. 0.01 for a file in centimetres and a rig in
    /// metres. Must be finite and > 0, and keep every OFFSET and position value within
    /// ±[`LENGTH_LIMIT`] once scaled ([`BvhError::OutOfRange`] naming the first that is not; the
    /// scale is then unchanged). The file's own numbers are not changed.
    pub fn set_scale(&mut self, scale: f64) -> Result<(), BvhError> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(BvhError::InvalidOption {
                name: "scale",
                reason: format!("must be finite and > 0, got {scale}"),
            });
        }
        for j in &self.joints {
            let offsets = std::iter::once(("OFFSET".to_owned(), &j.offset))
                .chain(j.end_sites.iter().enumerate().map(|(k, e)| (format!("OFFSET of End Site {}", k + 1), e)));
            for (field, o) in offsets {
                for (c, &v) in ["x", "y", "z"].iter().zip(o.iter()) {
                    if (v * scale).abs() > LENGTH_LIMIT {
                        return Err(BvhError::OutOfRange {
                            what: format!("{field} {c} of joint `{}` × scale {scale:e}", clip(&j.name)),
                            value: v * scale,
                            limit: LENGTH_LIMIT,
                            at: At { file: self.file.clone(), line: (j.line > 0).then_some(j.line) },
                        });
                    }
                }
            }
        }
        if let Some(m) = self.max_position
            && m.value * scale > LENGTH_LIMIT
        {
            let name = self.column_channel(m.column).map(|(j, c)| channel_joint_name(&j.name, c)).unwrap_or_default();
            let v = self.data[m.frame * self.channels + m.column];
            return Err(BvhError::OutOfRange {
                what: format!("frame {}, channel `{}` × scale {scale:e}", m.frame, clip(&name)),
                value: v * scale,
                limit: LENGTH_LIMIT,
                at: At { file: self.file.clone(), line: m.line },
            });
        }
        self.scale = scale;
        Ok(())
    }

    /// The name of the rig's base link, the parent of every root (default `world`).
    pub fn base_link(&self) -> &str {
        &self.base_link
    }

    /// Renames the rig's base link (for files with a joint called `world`).
    pub fn set_base_link(&mut self, name: impl Into<String>) {
        self.base_link = name.into();
    }

    /// For each θ entry, its column in a MOTION row ([`raw_frame`](Bvh::raw_frame)). The
    /// identity unless a joint lists position channels after rotation channels.
    pub fn theta_columns(&self) -> &[usize] {
        &self.theta_columns
    }

    /// The joint and channel behind θ entry `dof` (also the order of the rig's dofs).
    pub fn theta_channel(&self, dof: usize) -> Option<(&BvhJoint, Channel)> {
        let col = *self.theta_columns.get(dof)?;
        self.column_channel(col)
    }

    /// The joint and channel of column `col` of a MOTION row.
    pub fn column_channel(&self, col: usize) -> Option<(&BvhJoint, Channel)> {
        let j = self.joints.iter().find(|j| j.column <= col && col < j.column + j.channels.len())?;
        Some((j, j.channels[col - j.column]))
    }

    /// Frame `i` as written in the file: degrees and file units, columns in joint order.
    pub fn raw_frame(&self, i: usize) -> Option<&[f64]> {
        if i >= self.frame_count {
            return None;
        }
        self.data.get(i * self.channels..(i + 1) * self.channels)
    }

    /// Frame `i` as joint values θ for [`rig`](Bvh::rig): radians, positions times
    /// [`scale`](Bvh::scale), in θ order.
    pub fn frame(&self, i: usize) -> Option<Vec<f64>> {
        let mut out = vec![0.0; self.channels];
        self.frame_into(i, &mut out).then_some(out)
    }

    /// [`frame`](Bvh::frame) into a caller's buffer of length [`channel_count`](Bvh::channel_count),
    /// without allocating; `false` (and `out` untouched) if `i` is out of range or `out` has
    /// the wrong length.
    pub fn frame_into(&self, i: usize, out: &mut [f64]) -> bool {
        let Some(row) = self.raw_frame(i) else {
            return false;
        };
        if out.len() != self.channels {
            return false;
        }
        for ((x, &col), &rotation) in out.iter_mut().zip(&self.theta_columns).zip(&self.theta_rotation) {
            *x = if rotation { row[col].to_radians() } else { row[col] * self.scale };
        }
        true
    }

    /// Every frame as joint values (see [`frame`](Bvh::frame)).
    pub fn frames(&self) -> Vec<Vec<f64>> {
        (0..self.frame_count).filter_map(|i| self.frame(i)).collect()
    }

    /// The same hierarchy (and frame time, scale, base link) with the motion replaced by
    /// `frames`, given as joint values of [`rig`](Bvh::rig) (θ order, radians, rig units):
    /// rotations are stored in degrees, positions divided by the scale. Each frame must have
    /// [`channel_count`](Bvh::channel_count) finite values, positions within ±[`LENGTH_LIMIT`]
    /// both in rig and in file units (so that the written file reads back).
    pub fn with_frames(&self, frames: Vec<Vec<f64>>) -> Result<Bvh, BvhError> {
        let mut data = Vec::with_capacity(frames.len().saturating_mul(self.channels));
        let mut row = vec![0.0; self.channels];
        let mut max_position: Option<MaxPosition> = None;
        for (i, theta) in frames.iter().enumerate() {
            if theta.len() != self.channels {
                return Err(BvhError::InvalidFrame {
                    frame: i,
                    message: format!("{} joint values, expected {} (one per channel)", theta.len(), self.channels),
                });
            }
            for (d, ((&v, &col), &rotation)) in
                theta.iter().zip(&self.theta_columns).zip(&self.theta_rotation).enumerate()
            {
                let x = if rotation { v.to_degrees() } else { v / self.scale };
                let name = || {
                    let n = self.column_channel(col).map(|(j, c)| channel_joint_name(&j.name, c)).unwrap_or_default();
                    clip(&n).into_owned()
                };
                if !x.is_finite() {
                    return Err(BvhError::InvalidFrame {
                        frame: i,
                        message: format!("θ[{d}] (`{}`) is not finite ({v})", name()),
                    });
                }
                if !rotation {
                    if v.abs() > LENGTH_LIMIT || x.abs() > LENGTH_LIMIT {
                        return Err(BvhError::InvalidFrame {
                            frame: i,
                            message: format!(
                                "θ[{d}] (`{}`) is {v:e}, {x:e} in file units: beyond ±{LENGTH_LIMIT:e} (kinetik_core::LENGTH_LIMIT)",
                                name()
                            ),
                        });
                    }
                    if max_position.is_none_or(|m| x.abs() > m.value) {
                        max_position = Some(MaxPosition { value: x.abs(), frame: i, column: col, line: None });
                    }
                }
                row[col] = x;
            }
            data.extend_from_slice(&row);
        }
        Ok(Bvh { frame_count: frames.len(), data, max_position, ..self.clone() })
    }

    /// The rig of the hierarchy (see the crate documentation for its links, joints and names).
    pub fn rig(&self) -> Result<Rig, BvhError> {
        let mut b = RigBuilder::new(self.base_link.clone());
        for j in &self.joints {
            let parent = match j.parent {
                Some(p) => self.joints[p].name.clone(),
                None => self.base_link.clone(),
            };
            let o = j.offset;
            let origin = Isometry3::translation(o[0] * self.scale, o[1] * self.scale, o[2] * self.scale);
            let order: Vec<Channel> = j
                .channels
                .iter()
                .filter(|c| !c.is_rotation())
                .chain(j.channels.iter().filter(|c| c.is_rotation()))
                .copied()
                .collect();
            if order.is_empty() {
                b.push(JointSpec::new(j.name.clone(), parent, j.name.clone(), JointKind::Fixed).origin(origin));
            } else {
                let mut prev = parent;
                for (k, &c) in order.iter().enumerate() {
                    let name = channel_joint_name(&j.name, c);
                    let child = if k + 1 == order.len() { j.name.clone() } else { name.clone() };
                    let kind =
                        if c.is_rotation() { JointKind::revolute(c.axis()) } else { JointKind::prismatic(c.axis()) };
                    let spec = JointSpec::new(name, prev, child.clone(), kind);
                    b.push(if k == 0 { spec.origin(origin) } else { spec });
                    prev = child;
                }
            }
            for (k, e) in j.end_sites.iter().enumerate() {
                let name = end_site_name(&j.name, k);
                b.push(JointSpec::new(name.clone(), j.name.clone(), name, JointKind::Fixed).at(
                    e[0] * self.scale,
                    e[1] * self.scale,
                    e[2] * self.scale,
                ));
            }
        }
        b.build().map_err(|e| self.core_error(e))
    }

    /// Ties a core error to the BVH joint whose (generated) names it mentions.
    fn core_error(&self, e: kinetik_core::Error) -> BvhError {
        let name = match &e {
            kinetik_core::Error::DuplicateName { name, .. } => Some(name.as_str()),
            kinetik_core::Error::TwoParents { link, .. } => Some(link.as_str()),
            kinetik_core::Error::Cycle { joint } | kinetik_core::Error::ZeroAxis { joint } => Some(joint.as_str()),
            // "origin x of joint `Hips.Xposition`": the name between the backticks.
            kinetik_core::Error::NonFinite { what, .. } | kinetik_core::Error::OutOfRange { what, .. } => {
                what.split('`').nth(1)
            }
            _ => None,
        };
        let owner = name.and_then(|n| {
            self.joints.iter().rev().find(|j| {
                j.name == n
                    || j.channels.iter().any(|&c| channel_joint_name(&j.name, c) == n)
                    || (0..j.end_sites.len()).any(|k| end_site_name(&j.name, k) == n)
            })
        });
        match owner {
            Some(j) => BvhError::Core {
                element: format!("joint `{}`", clip(&j.name)),
                at: At { file: self.file.clone(), line: (j.line > 0).then_some(j.line) },
                source: Box::new(e),
            },
            None => BvhError::Core {
                element: "hierarchy".into(),
                at: At { file: self.file.clone(), line: None },
                source: Box::new(e),
            },
        }
    }
}
