//! Collision-aware IK: the robot's own geometry and obstacles as a required constraint
//! `C(θ) = d(θ) − margin ≥ 0`, penalised as eq. 25's `(1/μ)‖C(θ)⁻‖²`.
//!
//! - [`CollisionModel::from_urdf`] reads every `<collision>` element (spheres, boxes, cylinders,
//!   capsules, STL and OBJ meshes with `package://` resolved) and replaces it by a capsule that
//!   contains it ([`fit`]), fixed to the rig link that carries it. A clearance kinetik enforces
//!   is therefore a lower bound of the true geometry's.
//! - [`ClearanceTerm`] adds the penalty to a [`Problem`](kinetik_core::Problem) with its exact
//!   Jacobian; it is [required](kinetik_core::Term::required), so a solve succeeds only where
//!   no pair of kinetik's geometry overlaps, and restarts and tracking treat a colliding
//!   solution as a miss.
//! - [`scene::obstacle`] reads the CLI's obstacle rows.
//!
//! The maths, the approximation and its slack, and the pairs checked are in
//! `docs/collision.md`.
//!
//! ```
//! use std::sync::Arc;
//! use kinetik_collision::{ClearanceTerm, CollisionModel, CollisionOptions, scene};
//! use kinetik_core::{Goal, Problem, nalgebra::Point3};
//!
//! let urdf = kinetik_urdf::parse_str(
//!     r#"<robot name="arm">
//!          <link name="base"/>
//!          <link name="upper"><collision><origin xyz="0.25 0 0" rpy="0 1.5708 0"/>
//!            <geometry><cylinder radius="0.05" length="0.5"/></geometry></collision></link>
//!          <joint name="shoulder" type="revolute">
//!            <parent link="base"/> <child link="upper"/> <axis xyz="0 0 1"/>
//!            <limit lower="-3" upper="3" effort="1" velocity="1"/>
//!          </joint>
//!        </robot>"#,
//!     &Default::default(),
//! )?;
//! let rig = urdf.chain("base", "upper")?;
//! // A wall at y = 0.3 whose free side faces the arm.
//! let wall = scene::obstacle("halfspace", &[0.0, 0.3, 0.0, 0.7071, 0.7071, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
//! let model = CollisionModel::from_urdf(&urdf, &rig, vec![wall], &CollisionOptions::default())?;
//! let term = ClearanceTerm::new(Arc::new(model), 0.005, 1e-4)?;
//! let mut p = Problem::new(rig);
//! p.add_term(term)?;
//! assert!(p.has_required_terms());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
pub mod fit;
pub mod geometry;
pub mod mesh;
mod model;
pub mod scene;
mod term;

pub use error::{CollisionError, MeshError};
pub use geometry::{Approach, Capsule, Obstacle, ObstacleShape};
pub use model::{Body, CollisionModel, CollisionOptions, MAX_BODIES, MAX_OBSTACLES, Other, Pair, Placed};
pub use term::{ClearanceTerm, DEFAULT_MARGIN, DEFAULT_MU, MAX_ROWS};
