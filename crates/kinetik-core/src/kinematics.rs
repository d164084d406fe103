//! Forward kinematics and geometric Jacobians, through one code path.
//!
//! [`Kinematics::update`] makes one pass over the joints in topological order and stores the
//! links' world frames (relative to the root). Fixed joints are folded into the next joint's
//! origin when the rig is built, so a pass multiplies only movable joints, plus one product for
//! each fixed link whose frame is wanted. A workspace made for a [`Problem`](crate::Problem)
//! computes only the frames its terms read ([`Kinematics::for_links`]); [`Kinematics::new`]
//! computes all of them. Jacobian columns are then read off those same frames: for a revolute
//! joint with world axis `a` through world point `o`, the column of a point `p` is
//! `(a × (p − o), a)`; for a prismatic joint it is `(a, 0)`. Nothing is recomputed and nothing is
//! allocated after construction.

use nalgebra::{DMatrix, Isometry3, UnitQuaternion, Vector3};

use crate::error::{Error, Result, check_all_finite};
use crate::rig::{Actuation, JointKind, LinkId, Rig};

/// Caller-owned storage for the world frames of a rig's links, and the joints an update computes.
/// The default holds no frames (for no rig yet).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Kinematics {
    frames: Vec<Isometry3<f64>>,
    /// The joints [`update`](Self::update) computes, in topological order.
    plan: Vec<u32>,
}

impl Kinematics {
    /// Storage for all of `rig`'s frames (identity until [`update`](Self::update)).
    pub fn new(rig: &Rig) -> Self {
        Kinematics {
            frames: vec![Isometry3::identity(); rig.link_count()],
            plan: (0..rig.joints().len() as u32).collect(),
        }
    }

    /// Storage for `rig`'s frames whose updates compute only those of `links` (and the movable
    /// joints above them, which their Jacobians read): the other frames keep stale values. For
    /// evaluations that read only those links (a problem's goals and terms).
    pub fn for_links(rig: &Rig, links: impl IntoIterator<Item = LinkId>) -> Self {
        Kinematics { frames: vec![Isometry3::identity(); rig.link_count()], plan: rig.joints_for(links) }
    }

    /// Whether every frame is computed by an update ([`new`](Self::new)), not only some
    /// ([`for_links`](Self::for_links)).
    pub fn is_complete(&self) -> bool {
        // Joint i moves link i + 1: a plan of every joint has one entry fewer than the frames.
        self.plan.len() + 1 == self.frames.len()
    }

    /// The joints an update computes, in topological order.
    pub fn plan(&self) -> &[u32] {
        &self.plan
    }

    /// Computes every link frame for parameters `q`. Checks `q`'s length and finiteness.
    pub fn update(&mut self, rig: &Rig, q: &[f64]) -> Result<()> {
        check_q(rig, q)?;
        if self.frames.len() != rig.link_count() {
            return Err(Error::WrongLength {
                what: "kinematics workspace (links)".into(),
                expected: rig.link_count(),
                got: self.frames.len(),
            });
        }
        self.update_unchecked(rig, q);
        Ok(())
    }

    /// [`update`](Self::update) without the checks, for callers that made them once at setup.
    ///
    /// `q.len()` must be `rig.dof()` and the workspace must be this rig's; both are checked by
    /// `debug_assert!` only. Values out of range give wrong frames, not undefined behaviour.
    #[inline]
    pub fn update_unchecked(&mut self, rig: &Rig, q: &[f64]) {
        debug_assert_eq!(q.len(), rig.dof());
        debug_assert_eq!(self.frames.len(), rig.link_count());
        self.frames[0] = Isometry3::identity();
        // The frame just written, kept in registers: in a chain, a joint's anchor is usually the
        // previous step's child. Reading it back from `frames` instead stalls on store-to-load
        // forwarding (perf, Panda: a quarter of the FK's samples sat on that load).
        let (mut last, mut last_link) = (Isometry3::identity(), 0);
        let joints = rig.joints();
        for &i in &self.plan {
            let i = i as usize;
            let joint = &joints[i];
            let fold = rig.fold_of(i);
            let p = fold.anchor.index();
            let parent = if p == last_link { last } else { self.frames[p] };
            let v = joint_value(joint.actuation, q);
            let f = match joint.kind {
                JointKind::Revolute { .. } => {
                    // parent · origin · motion(v), the origin's and the motion's rotations
                    // combined first (`Fold::turn`).
                    let (s, c) = crate::trig::sin_cos(0.5 * v);
                    let local = nalgebra::Quaternion::from(fold.origin.rotation.coords * c + fold.turn.coords * s);
                    Isometry3::from_parts(
                        (parent.translation.vector + parent.rotation * fold.origin.translation.vector).into(),
                        UnitQuaternion::new_unchecked(parent.rotation.quaternion() * local),
                    )
                }
                JointKind::Prismatic { axis } => {
                    let mut f = parent * fold.origin;
                    f.translation.vector += f.rotation * (axis.into_inner() * v);
                    f
                }
                JointKind::Fixed => parent * fold.origin,
            };
            self.frames[i + 1] = f;
            (last, last_link) = (f, i + 1);
        }
    }

    /// The world frame of `link` after the last update (stale if `link` is outside the links
    /// of [`for_links`](Self::for_links)). Out-of-range ids give the root frame.
    #[inline]
    pub fn frame(&self, link: LinkId) -> &Isometry3<f64> {
        self.frames.get(link.index()).unwrap_or(&self.frames[0])
    }

    /// All link frames, in the rig's link order (stale outside the plan unless
    /// [complete](Self::is_complete)).
    pub fn frames(&self) -> &[Isometry3<f64>] {
        &self.frames
    }

    /// All link frames, to overwrite: for a solver that moves one joint and updates the frames
    /// that joint moves itself (CCD's O(1) substep, with the same products as
    /// [`update_unchecked`](Self::update_unchecked)). The frames are those of a θ only if every
    /// frame below a changed joint is updated.
    pub fn frames_mut(&mut self) -> &mut [Isometry3<f64>] {
        &mut self.frames
    }

    /// Calls `f(dof, linear, angular)` for every joint on the path from the root to `link` that
    /// moves it, with that joint's Jacobian column for the world point `point`: the velocity of
    /// `point` and the angular velocity of `link` per unit rate of `θ[dof]`. Mimic joints report
    /// their column times the multiplier under the dof they follow, so a caller *adds* columns.
    #[inline]
    pub fn for_each_column(
        &self,
        rig: &Rig,
        link: LinkId,
        point: &Vector3<f64>,
        mut f: impl FnMut(usize, Vector3<f64>, Vector3<f64>),
    ) {
        // Movable joints only: fixed ones add no column (and are folded out of the frames).
        let mut cur = rig.moving_joint(link);
        while let Some(j) = cur {
            let joint = &rig.joints()[j.index()];
            let (dof, m) = match joint.actuation {
                Actuation::Dof(d) => (Some(d), 1.0),
                Actuation::Mimic { dof, multiplier, .. } => (Some(dof), multiplier),
                Actuation::None => (None, 0.0),
            };
            if let Some(dof) = dof {
                let frame = &self.frames[j.index() + 1];
                // One call site for `f`, so the compiler inlines the caller's closure (with two,
                // the goal's column update stayed a call per column: half its Jacobian's cost).
                let column = match joint.kind {
                    JointKind::Revolute { axis } => {
                        let a = frame.rotation * axis.into_inner();
                        let o = frame.translation.vector;
                        Some((m * a.cross(&(point - o)), m * a))
                    }
                    JointKind::Prismatic { axis } => Some((m * (frame.rotation * axis.into_inner()), Vector3::zeros())),
                    JointKind::Fixed => None,
                };
                if let Some((lin, ang)) = column {
                    f(dof, lin, ang);
                }
            }
            cur = rig.moving_joint(joint.parent);
        }
    }

    /// The 6×n geometric Jacobian of the point `local_point` (in `link`'s frame) and of `link`'s
    /// orientation: rows 0–2 linear velocity, rows 3–5 angular velocity, both in the root frame.
    /// Columns of parameters that do not move `link` are zero. `out` is resized only if its
    /// shape is wrong (no allocation when reused).
    pub fn jacobian(&self, rig: &Rig, link: LinkId, local_point: &Vector3<f64>, out: &mut DMatrix<f64>) -> Result<()> {
        rig.check_link(link)?;
        if out.nrows() != 6 || out.ncols() != rig.dof() {
            *out = DMatrix::zeros(6, rig.dof());
        } else {
            out.fill(0.0);
        }
        let p = self.frame(link) * nalgebra::Point3::from(*local_point);
        self.for_each_column(rig, link, &p.coords, |d, lin, ang| {
            for k in 0..3 {
                out[(k, d)] += lin[k];
                out[(k + 3, d)] += ang[k];
            }
        });
        Ok(())
    }
}

/// The value of a joint for parameters `q`.
#[inline]
pub fn joint_value(actuation: Actuation, q: &[f64]) -> f64 {
    match actuation {
        Actuation::None => 0.0,
        Actuation::Dof(d) => q[d],
        Actuation::Mimic { dof, multiplier, offset } => multiplier * q[dof] + offset,
    }
}

/// Checks `q` has the rig's length and only finite entries.
pub fn check_q(rig: &Rig, q: &[f64]) -> Result<()> {
    if q.len() != rig.dof() {
        return Err(Error::WrongLength { what: "θ".into(), expected: rig.dof(), got: q.len() });
    }
    check_all_finite("θ", q)?;
    // A prismatic parameter is a length: keep it where the kinematics stays finite.
    for (i, &v) in q.iter().enumerate() {
        if v.abs() > crate::LENGTH_LIMIT
            && rig.dof_joint(i).is_some_and(|j| matches!(j.kind, crate::JointKind::Prismatic { .. }))
        {
            return Err(Error::OutOfRange {
                what: format!("θ[{i}] (prismatic)"),
                value: v,
                limit: crate::LENGTH_LIMIT,
            });
        }
    }
    Ok(())
}

/// Forward kinematics of one link, allocating a fresh workspace: for one-off queries and tests.
pub fn link_pose(rig: &Rig, link: LinkId, q: &[f64]) -> Result<Isometry3<f64>> {
    rig.check_link(link)?;
    let mut k = Kinematics::new(rig);
    k.update(rig, q)?;
    Ok(*k.frame(link))
}
