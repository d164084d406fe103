//! The error type of kinetik-bvh.

use std::path::PathBuf;

pub use kinetik_core::At;

use crate::quote::clip;

/// Everything that can go wrong reading, converting or writing BVH.
///
/// Every message names the file (when loading from one), the line, and the joint, channel or
/// token concerned, so it can be shown to a user as it is.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BvhError {
    /// The file could not be read or written.
    #[error("cannot access BVH file {}: {source}", path.display())]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not valid UTF-8.
    #[error("BVH file{at}: not valid UTF-8")]
    Encoding {
        /// File and the line of the first invalid byte.
        at: At,
    },
    /// A token where another was needed: a missing `{` or `}`, a keyword out of place, a
    /// second `OFFSET` or `CHANNELS` in one joint, a missing joint name.
    #[error("unexpected `{f}`{at}: expected {expected}", f = clip(.found))]
    Syntax {
        /// The token found.
        found: String,
        /// What was expected there (naming the joint whose body it is in).
        expected: String,
        /// File and line of the token.
        at: At,
    },
    /// The file ends in the middle of the hierarchy or of the MOTION header (a truncated file).
    #[error("unexpected end of file{at}: expected {expected}")]
    UnexpectedEof {
        /// What was expected (naming the open joint, if any).
        expected: String,
        /// File and last line.
        at: At,
    },
    /// A `CHANNELS` entry that is not one of `Xposition`, `Yposition`, `Zposition`,
    /// `Xrotation`, `Yrotation`, `Zrotation` (in any letter case).
    #[error(
        "joint `{j}`{at}: `{t}` is not a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)",
        j = clip(.joint),
        t = clip(.token)
    )]
    UnknownChannel {
        /// The joint.
        joint: String,
        /// The token found.
        token: String,
        /// File and line of the token.
        at: At,
    },
    /// The same channel listed twice for one joint.
    #[error("joint `{j}`{at}: channel `{t}` is listed twice", j = clip(.joint), t = clip(.token))]
    DuplicateChannel {
        /// The joint.
        joint: String,
        /// The repeated channel as written.
        token: String,
        /// File and line of the second occurrence.
        at: At,
    },
    /// A `CHANNELS` count that is not an integer from 0 to 6.
    #[error("joint `{j}`{at}: CHANNELS count `{t}` is not an integer from 0 to 6", j = clip(.joint), t = clip(.token))]
    ChannelCount {
        /// The joint.
        joint: String,
        /// The count as written.
        token: String,
        /// File and line of the count.
        at: At,
    },
    /// A token that should be a number (or a frame count) and does not parse.
    #[error("{what}{at}: `{t}` is not a number", t = clip(.token))]
    InvalidNumber {
        /// Which value, e.g. ``OFFSET of joint `Hips` `` or ``frame 3, channel `Hips.Xrotation` ``.
        what: String,
        /// The token.
        token: String,
        /// File and line.
        at: At,
    },
    /// NaN or infinity (written as such, or overflowing `f64`) where a finite number is needed.
    #[error("{what}{at}: `{t}` is not finite", t = clip(.token))]
    NonFinite {
        /// Which value.
        what: String,
        /// The token.
        token: String,
        /// File and line.
        at: At,
    },
    /// Two joints with the same name (links are named after joints, so names must be unique).
    #[error("joint `{n}`{at}: duplicate joint name (first defined on line {first_line})", n = clip(.name))]
    DuplicateJoint {
        /// The repeated name.
        name: String,
        /// The second definition.
        at: At,
        /// Line of the first definition.
        first_line: usize,
    },
    /// A joint or End Site body without `OFFSET`.
    #[error("joint `{j}`{at}: no OFFSET before the closing `}}`", j = clip(.joint))]
    MissingOffset {
        /// The joint (``End Site of `X` `` for an End Site).
        joint: String,
        /// File and line of the closing brace.
        at: At,
    },
    /// A MOTION row with more or fewer numbers than the hierarchy has channels.
    #[error("frame {frame}{at}: {got} values, expected {expected} (one per channel); {detail}")]
    RowLength {
        /// 0-based frame index.
        frame: usize,
        /// Channels in the hierarchy.
        expected: usize,
        /// Values in the row.
        got: usize,
        /// The first extra token, or the channel that has no value.
        detail: String,
        /// File and line of the row.
        at: At,
    },
    /// `Frames: N` does not match the number of rows that follow.
    #[error("`Frames: {declared}`{at} declares {declared} frames, but {found}")]
    FrameCount {
        /// The declared count.
        declared: usize,
        /// What was found instead, e.g. `the file has 2 rows` or an extra row's line.
        found: String,
        /// File and line of the `Frames:` declaration (or of the extra row).
        at: At,
    },
    /// Joint values given to [`Bvh::with_frames`](crate::Bvh::with_frames) of the wrong
    /// length or not finite.
    #[error("frame {frame}: {message}")]
    InvalidFrame {
        /// 0-based frame index.
        frame: usize,
        /// What is wrong.
        message: String,
    },
    /// An option or setting outside its valid range (scale, frame time).
    #[error("option `{name}`: {reason}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A hierarchy beyond the caps that keep a rig within kinetik's range: joints nested deeper
    /// than [`MAX_DEPTH`](crate::MAX_DEPTH), more joints and End Sites than
    /// [`MAX_JOINTS`](crate::MAX_JOINTS), or more channels than
    /// [`MAX_CHANNELS`](crate::MAX_CHANNELS). Found while reading, before anything of that size
    /// is allocated.
    #[error("{element}{at}: {what} (at most {max})")]
    TooLarge {
        /// The joint (or End Site) where the cap was crossed, e.g. ``joint `LeftToe` ``.
        element: String,
        /// Which cap, e.g. `joints nested deeper than kinetik_bvh::MAX_DEPTH`.
        what: &'static str,
        /// The cap.
        max: usize,
        /// File and line of the `JOINT`, `End Site` or `CHANNELS` that crossed it.
        at: At,
    },
    /// An OFFSET or a position-channel value beyond
    /// [`LENGTH_LIMIT`](kinetik_core::LENGTH_LIMIT) (±1e100, in file units, and in rig units
    /// once multiplied by [`Bvh::scale`](crate::Bvh::scale)), where forward kinematics would
    /// overflow.
    #[error("{what}{at}: {value:e} is beyond ±{limit:e} (kinetik_core::LENGTH_LIMIT)")]
    OutOfRange {
        /// Which value, e.g. ``OFFSET y of joint `Knee` `` or ``frame 3, channel `Hips.Xposition` ``.
        what: String,
        /// The value (times the scale, where that is what overflows).
        value: f64,
        /// The largest magnitude allowed.
        limit: f64,
        /// File and line (of the OFFSET or the frame row; of the joint after a scale change).
        at: At,
    },
    /// An error from kinetik-core while building the rig (e.g. a BVH joint whose name clashes
    /// with the base link or with a generated link name), with the BVH joint it concerns.
    // The core's message names the joint whole: cut it like every quoted input.
    #[error("{element}{at}: {s}", s = kinetik_core::text::clip_to(&.source.to_string(), 300, 240))]
    Core {
        /// The element, e.g. ``joint `Hips` ``, or `hierarchy`.
        element: String,
        /// File and line.
        at: At,
        /// The core error (boxed to keep `BvhError` small).
        source: Box<kinetik_core::Error>,
    },
}
