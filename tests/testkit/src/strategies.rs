//! Property-test strategies: random rigs (chains and trees, every joint kind, mimic joints,
//! random limits) and configurations.

use kinetik_core::nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use kinetik_core::{JointKind, JointSpec, Rig, RigBuilder};
use proptest::prelude::*;

/// A joint's random description: parent choice, kind (0 rev, 1 pris, 2 fixed, 3 mimic), axis,
/// origin translation and rotation, and limits choice (0 none, else a random range).
pub type JointDesc = (usize, u8, [f64; 3], [f64; 3], [f64; 3], (u8, f64, f64));

fn vec3(range: f64) -> impl Strategy<Value = [f64; 3]> {
    [-range..range, -range..range, -range..range]
}

/// Up to `max` random joints.
pub fn joint_descs(max: usize) -> impl Strategy<Value = Vec<JointDesc>> {
    prop::collection::vec(
        (0usize..1000, 0u8..4, vec3(1.0), vec3(0.6), vec3(3.1), (0u8..3, -2.5f64..0.0, 0.0f64..2.5)),
        1..=max,
    )
}

/// Builds a rig from descriptions. `tree` allows any earlier link as parent, else a chain;
/// `mimic` allows mimic joints (a mimic joint follows the most recent independent joint).
/// Axes of near-zero length are replaced by z.
pub fn build_rig(descs: &[JointDesc], tree: bool, mimic: bool) -> Rig {
    let mut b = RigBuilder::new("l0");
    let mut last_dof: Option<String> = None;
    for (i, (p, kind, axis, t, r, lim)) in descs.iter().enumerate() {
        let parent = if tree { p % (i + 1) } else { i };
        let mut axis = Vector3::from(*axis);
        if axis.norm() < 1e-3 {
            axis = Vector3::z();
        }
        let origin = Isometry3::from_parts(
            Translation3::from(Vector3::from(*t)),
            UnitQuaternion::from_scaled_axis(Vector3::from(*r)),
        );
        let name = format!("j{i}");
        let k = match kind {
            1 => JointKind::prismatic(axis),
            2 => JointKind::Fixed,
            _ => JointKind::revolute(axis),
        };
        let mut spec = JointSpec::new(name.clone(), format!("l{parent}"), format!("l{}", i + 1), k).origin(origin);
        if lim.0 != 0 && *kind != 2 {
            spec = spec.limits(lim.1, lim.2);
        }
        if mimic
            && *kind == 3
            && let Some(of) = &last_dof
        {
            spec = spec.mimic(of.clone(), 0.5 + (i as f64) * 0.25, 0.1);
        } else if *kind != 2 {
            last_dof = Some(name);
        }
        b.push(spec);
    }
    b.build().expect("random rig is valid")
}

/// A random rig (chain or tree, mimic joints allowed) with at least one dof, and a
/// configuration for it.
pub fn rig_and_q(max: usize) -> impl Strategy<Value = (Rig, Vec<f64>)> {
    (joint_descs(max), any::<bool>())
        .prop_map(|(d, tree)| build_rig(&d, tree, true))
        .prop_filter("needs a dof", |r| r.dof() > 0)
        .prop_flat_map(|rig| {
            let n = rig.dof();
            (Just(rig), prop::collection::vec(-3.0f64..3.0, n))
        })
}
