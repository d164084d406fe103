//! Obstacles from rows of `shape,x,y,z,qw,qx,qy,qz,sx,sy,sz` (the CLI's `--obstacles` file,
//! and the Python package's lists), in the rig's base frame.

use kinetik_core::LENGTH_LIMIT;
use kinetik_core::nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::geometry::{Obstacle, ObstacleShape};

/// The columns of a scene row, in order.
pub const COLUMNS: [&str; 11] = ["shape", "x", "y", "z", "qw", "qx", "qy", "qz", "sx", "sy", "sz"];

/// The shape names a row may give.
pub const SHAPES: [&str; 5] = ["sphere", "box", "capsule", "cylinder", "halfspace"];

/// A bad value in a scene row: the column (0-based, as [`COLUMNS`]) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct RowError {
    /// The column, 0-based.
    pub column: usize,
    /// The message.
    pub message: String,
}

/// One obstacle from a row: `shape` and the ten numbers `x,y,z,qw,qx,qy,qz,sx,sy,sz`.
///
/// `sphere`: sx is the radius. `box`: sx, sy, sz are the full side lengths (as URDF's `<box
/// size>`). `capsule`, `cylinder`: sx is the radius and sy the length along the local z axis
/// (a capsule's length is its core's, without the caps, as in URDF). `halfspace`: the plane
/// through x,y,z whose outward normal is the local +z axis; the free side is +z; the sizes are
/// ignored. The quaternion is normalised (it must not be zero).
pub fn obstacle(shape: &str, v: &[f64; 10]) -> Result<Obstacle, RowError> {
    let err = |column: usize, message: String| RowError { column, message };
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(err(i + 1, format!("{} must be a finite number, got {x}", COLUMNS[i + 1])));
        }
        if i < 3 && x.abs() > LENGTH_LIMIT {
            return Err(err(i + 1, format!("{} is beyond ±{LENGTH_LIMIT:e} m", COLUMNS[i + 1])));
        }
    }
    let q = Quaternion::new(v[3], v[4], v[5], v[6]);
    let n = kinetik_core::numeric::norm(&[v[3], v[4], v[5], v[6]]);
    if n.is_nan() || n <= 1e-12 {
        return Err(err(4, "the quaternion qw,qx,qy,qz is zero".into()));
    }
    let rotation = UnitQuaternion::from_quaternion(q / n);
    let pose = Isometry3::from_parts(Translation3::new(v[0], v[1], v[2]), rotation);
    let size = |i: usize, what: &str| -> Result<f64, RowError> {
        let s = v[7 + i];
        if s.is_nan() || s <= 0.0 || s > LENGTH_LIMIT {
            return Err(err(
                8 + i,
                format!("{} ({what} of a {shape}) must be > 0 and ≤ {LENGTH_LIMIT:e} m, got {s}", COLUMNS[8 + i]),
            ));
        }
        Ok(s)
    };
    let length = |i: usize| -> Result<f64, RowError> {
        let s = v[7 + i];
        if !(0.0..=LENGTH_LIMIT).contains(&s) {
            return Err(err(
                8 + i,
                format!("{} (the length of a {shape}) must be ≥ 0 and ≤ {LENGTH_LIMIT:e} m, got {s}", COLUMNS[8 + i]),
            ));
        }
        Ok(s)
    };
    let shape = match shape.trim().to_ascii_lowercase().as_str() {
        "sphere" => ObstacleShape::Sphere { radius: size(0, "the radius")? },
        "box" => ObstacleShape::Box {
            half: Vector3::new(size(0, "the x side")?, size(1, "the y side")?, size(2, "the z side")?) * 0.5,
        },
        "capsule" => ObstacleShape::Capsule { radius: size(0, "the radius")?, half_length: 0.5 * length(1)? },
        "cylinder" => {
            ObstacleShape::Cylinder { radius: size(0, "the radius")?, half_length: 0.5 * size(1, "the length")? }
        }
        "halfspace" => ObstacleShape::HalfSpace,
        other => {
            return Err(err(
                0,
                format!("unknown shape `{}`: use one of {}", kinetik_core::text::clip(other), SHAPES.join(", ")),
            ));
        }
    };
    Ok(Obstacle { pose, shape })
}
