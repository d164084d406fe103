//! Errors of building a collision model.

use std::path::PathBuf;

use kinetik_core::text::{clip, clip_to};

/// Why a collision model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CollisionError {
    /// A `<mesh>` file that is missing or cannot be read.
    #[error("{0}")]
    Mesh(Box<MeshError>),
    /// A link name that is not in the URDF.
    #[error("{what} names link `{}`, which the URDF does not have", clip(link))]
    UnknownLink {
        /// The name.
        link: String,
        /// Where it was named.
        what: &'static str,
    },
    /// An option out of range (margin, μ).
    #[error("{0}")]
    Invalid(String),
}

/// A `<mesh>` file that is missing or cannot be read: where, and what was tried.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{file}:{line}: link `{}`: mesh `{}`: {reason} (tried: {})",
    clip(link),
    clip_to(filename, 256, 240),
    tried_list(tried)
)]
pub struct MeshError {
    /// The URDF file.
    pub file: String,
    /// The line of the `<collision>` element.
    pub line: usize,
    /// The link.
    pub link: String,
    /// The file name as written in the URDF.
    pub filename: String,
    /// The paths tried, in order.
    pub tried: Vec<PathBuf>,
    /// What went wrong.
    pub reason: String,
}

/// The paths tried, each cut to 256 characters, at most 8 of them (and how many more).
fn tried_list(tried: &[PathBuf]) -> String {
    if tried.is_empty() {
        return "nothing".into();
    }
    let mut s: Vec<String> =
        tried.iter().take(8).map(|p| clip_to(&p.display().to_string(), 256, 240).into_owned()).collect();
    if tried.len() > 8 {
        s.push(format!("and {} more", tried.len() - 8));
    }
    s.join(", ")
}
