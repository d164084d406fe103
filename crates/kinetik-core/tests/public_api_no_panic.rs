//! Nothing reachable from kinetik-core's public constructors and setters panics, whatever it is
//! fed (NaN, ±inf, huge, negative, empty, wrong lengths, arbitrary names, duplicate names,
//! self-parents), and invalid input is a typed `Err`, never an `Ok` holding NaN or inf.
//!
//! Each property states which inputs are valid and checks `Ok` exactly for those; an `Ok` is then
//! evaluated at a moderate θ and must give finite numbers. Calls run under `catch_unwind` so a
//! panic is reported with the input that caused it. `PROPTEST_CASES` raises the case counts.

use std::panic::{AssertUnwindSafe, catch_unwind};

use kinetik_core::nalgebra::{DMatrixViewMut, Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use kinetik_core::rigs::{self, DhConvention, DhRow};
use kinetik_core::{
    Constraint, ConstraintPenalty, Error, EvalContext, GaussianPrior, Goal, GoalId, JointKind, JointLimitPenalty,
    JointSpec, Kinematics, LinkId, OneSidedPenalty, PosePrior, Problem, Regularization, RestartOptions, Rig,
    RigBuilder, Side, SolverOptions, check,
};
use proptest::prelude::*;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// Runs `f`, turning a panic into a test failure that names `what`.
fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(e) => {
            let msg = e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| (*s).to_owned()));
            panic!("{what} panicked: {}", msg.unwrap_or_default())
        }
    }
}

/// Any f64, with the special values and extremes much more likely than uniform bits give them.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0f64..10.0,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::MAX),
        1 => Just(f64::MIN),
        1 => Just(f64::MIN_POSITIVE),
        1 => Just(5e-324),
        1 => Just(1e-300),
        1 => Just(1e300),
        1 => Just(-1e-9),
        1 => any::<f64>(),
    ]
}

/// Finite and moderate, so that evaluating a term built from them cannot overflow.
fn moderate(v: f64) -> bool {
    v.is_finite() && v.abs() <= 1e50
}

/// A penalty parameter whose 1/μ cannot overflow a moderate cost.
fn moderate_mu(mu: f64) -> bool {
    (1e-50..=1e50).contains(&mu)
}

fn name() -> impl Strategy<Value = String> {
    prop_oneof![3 => "[a-c]{1,2}", 1 => Just(String::new()), 1 => any::<String>()]
}

/// A valid rig to hang terms on: a chain of `n` revolute joints (n ≥ 1).
fn chain(n: usize) -> Rig {
    rigs::serial_chain(n, 0.3, false).unwrap()
}

fn is_valid_limits(l: f64, u: f64) -> bool {
    !l.is_nan() && !u.is_nan() && l <= u && l < f64::INFINITY && u > f64::NEG_INFINITY
}

// ---------------------------------------------------------------------------------------------
// Rigs
// ---------------------------------------------------------------------------------------------

#[derive(Debug, Clone)]
struct SpecGen {
    name: String,
    parent: String,
    child: String,
    kind: u8,
    axis: [f64; 3],
    xyz: [f64; 3],
    quat: [f64; 4],
    limits: Option<(f64, f64)>,
    mimic: Option<(String, f64, f64)>,
}

fn spec_gen() -> impl Strategy<Value = SpecGen> {
    (
        name(),
        name(),
        name(),
        0u8..3,
        [wild(), wild(), wild()],
        [wild(), wild(), wild()],
        prop_oneof![3 => Just([1.0, 0.0, 0.0, 0.0]), 1 => [wild(), wild(), wild(), wild()]],
        prop::option::of((wild(), wild())),
        prop::option::weighted(0.2, (name(), wild(), wild())),
    )
        .prop_map(|(name, parent, child, kind, axis, xyz, quat, limits, mimic)| SpecGen {
            name,
            parent,
            child,
            kind,
            axis,
            xyz,
            quat,
            limits,
            mimic,
        })
}

impl SpecGen {
    fn spec(&self) -> JointSpec {
        let axis = Vector3::from(self.axis);
        let kind = match self.kind {
            0 => JointKind::revolute(axis),
            1 => JointKind::prismatic(axis),
            _ => JointKind::Fixed,
        };
        let [w, x, y, z] = self.quat;
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(qc(w), qc(x), qc(y), qc(z)));
        let mut s = JointSpec::new(self.name.clone(), self.parent.clone(), self.child.clone(), kind)
            .origin(Isometry3::from_parts(Translation3::from(Vector3::from(self.xyz)), rot));
        if let Some((l, u)) = self.limits {
            s = s.limits(l, u);
        }
        if let Some((of, m, o)) = &self.mimic {
            s = s.mimic(of.clone(), *m, *o);
        }
        s
    }
}

/// Every number a built rig holds is finite, and every limit pair is a real interval.
fn assert_rig_sane(rig: &Rig) {
    for j in rig.joints() {
        let o = j.origin;
        assert!(o.translation.vector.iter().chain(o.rotation.coords.iter()).all(|v| v.is_finite()), "{j:?}");
        match j.kind {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
                assert!(axis.iter().all(|v| v.is_finite()) && (axis.norm() - 1.0).abs() < 1e-9, "axis of {j:?}");
            }
            JointKind::Fixed => {}
        }
        if let kinetik_core::Actuation::Mimic { multiplier, offset, .. } = j.actuation {
            assert!(multiplier.is_finite() && offset.is_finite(), "{j:?}");
        }
    }
    // Empty infinite intervals are accepted today (`infinite_empty_limits_are_rejected`); such a
    // rig's poses are not finite, so the rest is skipped for it.
    if rig.limits().iter().any(|l| l.lower == l.upper && l.lower.is_infinite()) {
        return;
    }
    for (i, l) in rig.limits().iter().enumerate() {
        assert!(is_valid_limits(l.lower, l.upper), "dof {i} has limits {l:?}");
    }
    let zero = rig.zero_pose();
    assert!(zero.iter().all(|v| v.is_finite()), "zero pose {zero:?} of {rig:?}");
    // `mid_pose` overflows for limits near f64::MAX (`mid_pose_of_huge_limits_is_finite`).
    if rig.limits().iter().all(|l| l.lower.abs() < 1e307 && l.upper.abs() < 1e307) {
        let mid = rig.mid_pose();
        assert!(mid.iter().all(|v| v.is_finite()), "mid pose {mid:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(512), failure_persistence: None, ..ProptestConfig::default() })]

    /// Arbitrary joints (names, parents, self-parents, duplicates, axes, origins, limits, mimics):
    /// the builder never panics, and a rig it accepts holds only finite numbers and real limits.
    #[test]
    fn rig_builder_never_panics(root in name(), specs in prop::collection::vec(spec_gen(), 0..6), self_parent in any::<bool>()) {
        let mut b = RigBuilder::new(root.clone());
        for (i, g) in specs.iter().enumerate() {
            let mut s = g.spec();
            if self_parent && i == 0 {
                s.parent = s.child.clone();
            }
            b.push(s);
        }
        if let Ok(rig) = no_panic("RigBuilder::build", || b.build()) {
            assert_rig_sane(&rig);
            // Name look-ups with arbitrary strings.
            for g in &specs {
                let _ = no_panic("Rig::link_id", || rig.link_id(&g.child));
                let _ = no_panic("Rig::joint_id", || rig.joint_id(&g.name));
                let _ = no_panic("Rig::dof_of", || rig.dof_of(&g.name));
            }
            let _ = rig.link(LinkId::new(usize::MAX));
        }
    }

    /// Each kind of invalid joint alone is an error of the right kind.
    #[test]
    fn one_bad_joint_is_a_typed_error(axis in [wild(), wild(), wild()], xyz in [wild(), wild(), wild()], l in wild(), u in wild(), m in wild(), o in wild()) {
        let build = |s: JointSpec| no_panic("build", || Rig::builder("base").joint(JointSpec::new("a", "base", "l1", JointKind::revolute(Vector3::z()))).joint(s).build());
        let axis_v = Vector3::from(axis);
        // The axis is normalised without overflow: any finite axis of length ≥ 1e-9 is fine
        // (the reference length is computed in scaled form, independently of the builder).
        let big = axis_v.amax();
        let axis_ok = axis_v.iter().all(|v| v.is_finite()) && big > 0.0 && big * (axis_v / big).norm() >= 1e-9;
        let r = build(JointSpec::new("j", "l1", "l2", JointKind::prismatic(axis_v)));
        assert_eq!(r.is_ok(), axis_ok, "axis {:?}: {:?}", axis, r);
        if !axis_ok { assert!(matches!(r, Err(Error::ZeroAxis { .. })), "{:?}", r); }

        let xyz_ok = xyz.iter().all(|v| v.is_finite() && v.abs() <= kinetik_core::LENGTH_LIMIT);
        let r = build(JointSpec::new("j", "l1", "l2", JointKind::Fixed).at(xyz[0], xyz[1], xyz[2]));
        assert_eq!(r.is_ok(), xyz_ok, "origin {:?}: {:?}", xyz, r);

        let r = build(JointSpec::new("j", "l1", "l2", JointKind::revolute(Vector3::x())).limits(l, u));
        let lim_ok = is_valid_limits(l, u);
        if r.is_ok() != lim_ok {
            panic!("limits [{l}, {u}]: valid {lim_ok}, got {r:?}");
        } else if !lim_ok {
            assert!(matches!(r, Err(Error::InvalidLimits { .. })), "{:?}", r);
        }

        let r = build(JointSpec::new("j", "l1", "l2", JointKind::revolute(Vector3::x())).mimic("a", m, o));
        assert_eq!(r.is_ok(), m.is_finite() && o.is_finite(), "mimic {m} {o}: {:?}", r);
    }

    /// DH tables and serial chains with arbitrary numbers.
    #[test]
    fn rig_constructors_never_panic(
        rows in prop::collection::vec((wild(), wild(), wild(), wild(), any::<bool>(), prop::option::of((wild(), wild()))), 0..5),
        modified in any::<bool>(),
        flange in [wild(), wild(), wild()],
        n in 0usize..40,
        len in wild(),
        planar in any::<bool>(),
        a in wild(),
        b in wild(),
        builtin in prop_oneof![name(), (0u64..200).prop_map(|n| format!("chain-{n}")), any::<u64>().prop_map(|n| format!("chain-{n}")), Just("chain--1".to_owned()), Just("chain-".to_owned())],
    ) {
        let rows: Vec<DhRow> = rows
            .into_iter()
            .map(|(a, alpha, d, theta, p, lim)| {
                let r = if p { DhRow::prismatic(a, alpha, d, theta) } else { DhRow::revolute(a, alpha, d, theta) };
                match lim { Some((l, u)) => r.limits(l, u), None => r }
            })
            .collect();
        let conv = if modified { DhConvention::Modified } else { DhConvention::Standard };
        let f = Isometry3::translation(flange[0], flange[1], flange[2]);
        if let Ok(rig) = no_panic("dh_chain", || rigs::dh_chain(conv, &rows, f)) {
            assert_rig_sane(&rig);
        }
        let r = no_panic("serial_chain", || rigs::serial_chain(n, len, planar));
        assert_eq!(r.is_ok(), n >= 1 && len.is_finite() && len.abs() <= kinetik_core::LENGTH_LIMIT, "serial_chain({n}, {len}): {:?}", r.as_ref().err());
        if let Ok(rig) = no_panic("two_limb", || rigs::two_limb(a, b)) {
            assert!(a.is_finite() && b.is_finite());
            assert_rig_sane(&rig);
        }
        let big = builtin.strip_prefix("chain-").and_then(|n| n.parse::<u64>().ok()).is_some_and(|n| n > 200);
        if !big {
            if let Ok(rig) = no_panic("builtin", || rigs::builtin(&builtin)) {
                assert_rig_sane(&rig);
            }
        } else {
            // chain-N with N up to 100 000 is valid (and slow to build here); beyond, an error.
            let n: u64 = builtin[6..].parse().unwrap();
            if n > 100_000 { assert!(rigs::builtin(&builtin).is_err()); }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Problems and terms
// ---------------------------------------------------------------------------------------------

/// Evaluates `p` at a moderate θ: the cost, residuals and Jacobian must be finite.
fn assert_evaluates_finite(p: &Problem, what: &str) {
    let mut ws = p.workspace();
    for q in [vec![0.0; p.dof()], vec![0.7; p.dof()], vec![-2.5; p.dof()]] {
        let f = no_panic("evaluate", || p.evaluate(&q, &mut ws, true)).unwrap();
        assert!(f.is_finite(), "{what}: cost {f} at {q:?}");
        assert!(ws.residual().iter().all(|v| v.is_finite()), "{what}: residual {:?}", ws.residual());
        assert!(ws.jacobian().iter().all(|v| v.is_finite()), "{what}: jacobian {}", ws.jacobian());
        let mut g = vec![0.0; p.dof()];
        no_panic("gradient", || p.gradient(&q, &mut ws, &mut g)).unwrap();
        assert!(g.iter().all(|v| v.is_finite()), "{what}: gradient {g:?}");
    }
}

/// A quaternion component: finite ones kept below 1e150 so that nalgebra's normalisation does not
/// overflow to a zero "unit" quaternion (that case is `a_non_unit_rotation_is_rejected`).
fn qc(v: f64) -> f64 {
    if v.is_finite() { v.clamp(-1e150, 1e150) } else { v }
}

fn iso(v: &[f64; 7]) -> Isometry3<f64> {
    // Built without normalising, as a caller holding raw numbers might (`from_quaternion` would
    // turn a NaN or zero quaternion into NaN, which must be rejected just the same).
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(qc(v[3]), qc(v[4]), qc(v[5]), qc(v[6]))),
    )
}

fn seven() -> impl Strategy<Value = [f64; 7]> {
    prop_oneof![
        1 => Just([0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0]),
        2 => [wild(), wild(), wild(), wild(), wild(), wild(), wild()],
    ]
}

fn finite_iso(x: &Isometry3<f64>) -> bool {
    x.translation.vector.iter().chain(x.rotation.coords.iter()).all(|v| v.is_finite())
}

fn moderate_iso(x: &Isometry3<f64>) -> bool {
    x.translation.vector.iter().all(|v| moderate(*v)) && finite_iso(x)
}

#[derive(Debug)]
struct UserConstraint {
    dim: usize,
    value: f64,
}

impl Constraint for UserConstraint {
    fn dim(&self) -> usize {
        self.dim
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, c: &mut [f64], jacobian: Option<&mut DMatrixViewMut<'_, f64>>) {
        for (i, ci) in c.iter_mut().enumerate() {
            *ci = self.value - ctx.q[i % ctx.q.len()];
        }
        if let Some(j) = jacobian {
            for i in 0..self.dim {
                j[(i, i % ctx.q.len())] = -1.0;
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(512), failure_persistence: None, ..ProptestConfig::default() })]

    /// Goals: arbitrary link ids, targets, tool frames and weights (whole-goal and per axis).
    #[test]
    fn goals_validate(
        kind in 0u8..3,
        link in prop_oneof![0usize..6, any::<usize>()],
        target in seven(),
        tool in seven(),
        w in prop::option::of(wild()),
        wp in prop::option::of([wild(), wild(), wild()]),
        wr in prop::option::of([wild(), wild(), wild()]),
        new_target in seven(),
        other_id in 0usize..3,
    ) {
        let rig = chain(3);
        let mut p = Problem::new(rig.clone());
        let (t, tl) = (iso(&target), iso(&tool));
        let link_id = LinkId::new(link);
        let mut g = match kind {
            0 => Goal::position(link_id, Point3::from(t.translation.vector)),
            1 => Goal::orientation(link_id, t.rotation),
            _ => Goal::pose(link_id, t),
        };
        g = g.with_tool(tl);
        let mut weights = vec![];
        if let Some(w) = w { g = g.with_weight(w); weights.push(w); }
        if let Some(wp) = wp { g = g.with_position_weights(Vector3::from(wp)); weights.extend(wp); }
        if let Some(wr) = wr { g = g.with_rotation_weights(Vector3::from(wr)); weights.extend(wr); }
        // Every translation (the target's, the tool's) must lie within ±LENGTH_LIMIT.
        let in_range = |x: &Isometry3<f64>| x.translation.vector.iter().all(|v| v.abs() <= kinetik_core::LENGTH_LIMIT);
        let target_ok = match kind {
            0 => t.translation.vector.iter().all(|v| v.is_finite()) && in_range(&t),
            1 => t.rotation.coords.iter().all(|v| v.is_finite()),
            _ => finite_iso(&t) && in_range(&t),
        };
        // The whole-goal weight multiplies the per-axis ones: their product must stay finite too.
        let whole = w.unwrap_or(1.0);
        let products_finite = wp.unwrap_or([1.0; 3]).iter().chain(wr.unwrap_or([1.0; 3]).iter()).all(|a| (whole * a).is_finite());
        let valid = link < rig.link_count()
            && target_ok
            && finite_iso(&tl)
            && in_range(&tl)
            && weights.iter().all(|w| w.is_finite() && *w >= 0.0)
            && products_finite;
        let r = no_panic("add_goal", || p.add_goal(g));
        assert_eq!(r.is_ok(), valid, "add_goal: valid {}, got {:?}", valid, r);
        if let Ok(id) = r {
            if moderate_iso(&t) && moderate_iso(&tl) && weights.iter().all(|w| moderate(*w)) {
                assert_evaluates_finite(&p, "goal");
            }
            let nt = iso(&new_target);
            let r = no_panic("set_goal_target", || p.set_goal_target(id, nt));
            assert_eq!(r.is_ok(), finite_iso(&nt) && in_range(&nt), "set_goal_target: {:?}", r);
            assert!(p.set_goal_target(GoalId::from_index(other_id + 1), nt).is_err());
        }
    }

    /// Regularisation and pose priors: weights, references and poses of any length and value.
    #[test]
    fn regularization_and_pose_priors_validate(
        n in 1usize..4,
        weights in prop::collection::vec(wild(), 0..5),
        reference in prop::collection::vec(wild(), 0..5),
        eps in wild(),
        len in 0usize..5,
        new_ref in prop::collection::vec(wild(), 0..5),
        poses in prop::collection::vec(prop::collection::vec(wild(), 0..5), 0..3),
    ) {
        let rig = chain(n);
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let weight_ok = |w: &f64| w.is_finite() && *w >= 0.0;

        let mut p = Problem::new(rig.clone());
        let r = no_panic("add_term(new)", || p.add_term(Regularization::new(weights.clone(), reference.clone())));
        let valid = weights.len() == n && reference.len() == n && weights.iter().all(weight_ok) && finite(&reference);
        assert_eq!(r.is_ok(), valid, "Regularization::new({:?}, {:?}): {:?}", weights, reference, r);
        if let Ok(id) = r {
            let res = no_panic("set_regularization_reference", || p.set_regularization_reference(id, &new_ref));
            assert_eq!(res.is_ok(), new_ref.len() == n && finite(&new_ref), "{:?}", res);
            if weights.iter().chain(&reference).chain(if res.is_ok() { &new_ref[..] } else { &[] }).all(|v| moderate(*v)) {
                assert_evaluates_finite(&p, "regularization");
            }
        }

        let mut p = Problem::new(rig.clone());
        let r = no_panic("toward_zero", || p.add_term(Regularization::toward_zero(len, eps)));
        assert_eq!(r.is_ok(), len == n && weight_ok(&eps), "toward_zero({len}, {eps}): {:?}", r);
        let r = no_panic("toward", || p.add_term(Regularization::toward(reference.clone(), eps)));
        assert_eq!(r.is_ok(), reference.len() == n && finite(&reference) && weight_ok(&eps), "{:?}", r);

        let mut p = Problem::new(rig.clone());
        let r = no_panic("add_pose_prior", || p.add_term(PosePrior::nearest(poses.clone(), eps)));
        let valid = !poses.is_empty() && poses.iter().all(|q| q.len() == n && finite(q)) && weight_ok(&eps);
        assert_eq!(r.is_ok(), valid, "PosePrior::nearest({:?}, {eps}): {:?}", poses, r);
        if let Ok(id) = r {
            if moderate(eps) && poses.iter().flatten().all(|v| moderate(*v)) {
                assert_evaluates_finite(&p, "pose prior");
            }
            // A pose prior's id is not a regularisation's.
            assert!(p.set_regularization_reference(id, &vec![0.0; n]).is_err());
        }
        let r = no_panic("PosePrior::with_weights", || p.add_term(PosePrior::with_weights(poses.clone(), weights.clone())));
        let valid = !poses.is_empty() && poses.iter().all(|q| q.len() == n && finite(q)) && weights.len() == n && weights.iter().all(weight_ok);
        assert_eq!(r.is_ok(), valid, "{:?}", r);
    }

    /// Gaussian priors: arbitrary means, covariances, weights, samples and ridges.
    #[test]
    fn gaussian_priors_validate(
        n in 0usize..4,
        mean in prop::collection::vec(wild(), 0..4),
        cov in prop::collection::vec(wild(), 0..17),
        diag in prop::option::of(prop::collection::vec(prop_oneof![0.01f64..10.0, wild()], 3)),
        w in wild(),
        samples in prop::collection::vec(prop::collection::vec(wild(), 0..4), 0..5),
        ridge in wild(),
    ) {
        let _ = n;
        // A diagonal covariance sometimes, so the positive-definite path is reached.
        let cov = match diag {
            Some(d) => {
                let k = mean.len();
                let mut c = vec![0.0; k * k];
                for i in 0..k { c[i * k + i] = d[i % 3]; }
                c
            }
            None => cov,
        };
        for (what, r) in [
            ("GaussianPrior::new", no_panic("GaussianPrior::new", || GaussianPrior::new(mean.clone(), &cov, w))),
            ("GaussianPrior::from_samples", no_panic("GaussianPrior::from_samples", || GaussianPrior::from_samples(&samples, w, ridge))),
        ] {
            let Ok(prior) = r else { continue };
            assert!(w.is_finite() && w >= 0.0, "{what}: weight {w} accepted");
            assert!(prior.mean().iter().all(|v| v.is_finite()), "{what}: mean {:?}", prior.mean());
            let k = prior.mean().len();
            if k == 0 { continue; }
            let mut p = Problem::new(chain(k));
            let id = no_panic("add_gaussian_prior", || p.add_term(prior));
            assert!(id.is_ok(), "{what}: {:?}", id);
            // A prior that was accepted is finite at its own mean (where its residual is 0).
            let mut ws = p.workspace();
            let q: Vec<f64> = p.term_mut::<kinetik_core::GaussianPrior>(id.unwrap()).unwrap().mean().to_vec();
            let f = p.evaluate(&q, &mut ws, true).unwrap();
            assert!(f.is_finite() && ws.jacobian().iter().all(|v| v.is_finite()), "{what}: accepted (mean {:?}, cov {:?}, w {w}, samples {:?}, ridge {ridge}) but evaluates to {f}, J {}", mean, cov, samples, ws.jacobian());
        }
        let mut p = Problem::new(chain(2));
        if let Ok(prior) = GaussianPrior::new(mean.clone(), &cov, w) {
            assert_eq!(no_panic("add_gaussian_prior", || p.add_term(prior)).is_ok(), mean.len() == 2);
        }
    }

    /// Penalties: any dof, bound, side, limits and μ.
    #[test]
    fn penalties_validate(
        n in 1usize..4,
        dof in prop_oneof![0usize..5, any::<usize>()],
        bound in wild(),
        at_least in any::<bool>(),
        mu in wild(),
        lower in prop::collection::vec(wild(), 0..5),
        upper in prop::collection::vec(wild(), 0..5),
        cdim in 0usize..4,
        cvalue in wild(),
    ) {
        let rig = chain(n);
        let mu_ok = mu.is_finite() && mu > 0.0;
        let side = if at_least { Side::AtLeast } else { Side::AtMost };
        let mut p = Problem::new(rig.clone());
        let r = no_panic("add_one_sided_penalty", || p.add_term(OneSidedPenalty::new(dof, side, bound, mu)));
        assert_eq!(r.is_ok(), mu_ok && bound.is_finite() && dof < n, "OneSidedPenalty({dof}, {bound}, {mu}): {:?}", r);
        if r.is_ok() && moderate(bound) && moderate_mu(mu) {
            assert_evaluates_finite(&p, "one-sided penalty");
        }

        let mut p = Problem::new(rig.clone());
        let r = no_panic("add_joint_limit_penalty", || p.add_term(JointLimitPenalty::new(lower.clone(), upper.clone(), mu)));
        let pairs_ok = lower.len() == n && upper.len() == n && lower.iter().zip(&upper).all(|(l, u)| is_valid_limits(*l, *u));
        if r.is_ok() != (mu_ok && pairs_ok) {
            // Infinite empty intervals are accepted today: see `infinite_empty_limits_are_rejected`.
            let inf_empty = lower.iter().zip(&upper).any(|(l, u)| l == u && l.is_infinite());
            assert!(r.is_ok() && inf_empty, "JointLimitPenalty({:?}, {:?}, {mu}): {:?}", lower, upper, r);
        } else if r.is_ok() && moderate_mu(mu) && lower.iter().chain(&upper).all(|v| v.is_infinite() || moderate(*v)) {
            assert_evaluates_finite(&p, "joint limit penalty");
        }
        let r = no_panic("JointLimitPenalty::from_rig", || p.add_term(JointLimitPenalty::from_rig(&rig, mu)));
        assert_eq!(r.is_ok(), mu_ok);

        let mut p = Problem::new(rig.clone());
        let c = UserConstraint { dim: cdim, value: cvalue };
        let r = no_panic("add_constraint_penalty", || p.add_term(ConstraintPenalty::new(Box::new(c), mu)));
        assert_eq!(r.is_ok(), mu_ok, "{:?}", r);
        if r.is_ok() && moderate(cvalue) && moderate_mu(mu) {
            assert_evaluates_finite(&p, "constraint penalty");
        }
    }

    /// Bounds: any dof and interval.
    #[test]
    fn set_bounds_validates(n in 1usize..4, dof in prop_oneof![0usize..5, any::<usize>()], l in wild(), u in wild()) {
        let mut p = Problem::new(chain(n));
        let r = no_panic("set_bounds", || p.set_bounds(dof, l, u));
        let valid = dof < n && is_valid_limits(l, u);
        if r.is_ok() != valid {
            assert!(r.is_ok() && l == u && l.is_infinite(), "set_bounds({dof}, {l}, {u}): {:?}", r);
        } else if r.is_ok() {
            assert!(p.bounds().lower()[dof] == l && p.bounds().upper()[dof] == u);
        }
    }

    /// FK, evaluation and the Jacobian checker with arbitrary θ, workspaces and step sizes.
    #[test]
    fn kinematics_and_checks_validate(
        n in 1usize..4,
        q in prop::collection::vec(wild(), 0..5),
        other in 1usize..4,
        link in prop_oneof![0usize..6, any::<usize>()],
        point in [wild(), wild(), wild()],
        h in prop_oneof![Just(1e-6), wild()],
    ) {
        let rig = chain(n);
        let q_ok = q.len() == n && q.iter().all(|v| v.is_finite());
        let mut k = Kinematics::new(&rig);
        let r = no_panic("Kinematics::update", || k.update(&rig, &q));
        assert_eq!(r.is_ok(), q_ok, "{:?}", r);
        if r.is_ok() && q.iter().all(|v| moderate(*v)) {
            assert!(k.frames().iter().all(finite_iso));
        }
        // A workspace made for another rig.
        let mut wrong = Kinematics::new(&chain(other));
        let r = no_panic("Kinematics::update (other rig)", || wrong.update(&rig, &q));
        assert_eq!(r.is_ok(), q_ok && other == n, "{:?}", r);

        let mut p = Problem::new(rig.clone());
        let mut ws = p.workspace();
        assert!(matches!(p.evaluate(&vec![0.0; n], &mut ws, true), Err(Error::EmptyProblem)));
        p.add_goal(Goal::position(LinkId::new(n), Point3::new(0.1, 0.2, 0.3))).unwrap();
        let r = no_panic("evaluate (stale workspace)", || p.evaluate(&vec![0.0; n], &mut ws, true));
        assert!(matches!(r, Err(Error::WorkspaceMismatch { .. })), "{:?}", r);
        let mut ws = p.workspace();
        let r = no_panic("evaluate", || p.evaluate(&q, &mut ws, true));
        assert_eq!(r.is_ok(), q_ok, "{:?}", r);
        let mut errs = vec![];
        assert_eq!(no_panic("goal_errors", || p.goal_errors(&q, &mut ws, &mut errs)).is_ok(), q_ok);
        let mut g = vec![0.0; other];
        assert_eq!(no_panic("gradient", || p.gradient(&vec![0.0; n], &mut ws, &mut g)).is_ok(), other == n);

        let pt = Vector3::from(point);
        let r = no_panic("check_link_jacobian", || check::check_link_jacobian(&rig, LinkId::new(link), &pt, &q, h));
        let args_ok = q_ok && link < rig.link_count();
        if !args_ok {
            assert!(r.is_err(), "check_link_jacobian accepted q {:?}, link {link}", q);
        }
        if let Ok(c) = r {
            // A finite step and point on a moderate θ must give a finite comparison; h = 0 and
            // non-finite points are accepted today: see `jacobian_check_rejects_a_zero_step`.
            let sane = h.is_finite() && h.abs() >= 1e-300 && point.iter().all(|v| moderate(*v)) && q.iter().all(|v| moderate(*v) && (v + h).is_finite() && (v - h).is_finite());
            if sane {
                assert!(c.analytic.iter().chain(c.numeric.iter()).all(|v| v.is_finite()), "h {h}, point {:?}: {:?}", point, c);
            }
        }
        let r = no_panic("check_problem_jacobian", || check::check_problem_jacobian(&p, &q, h));
        if !q_ok {
            assert!(r.is_err());
        }
    }

    /// Options: arbitrary fields; `validate` never panics and accepts only sane values.
    #[test]
    fn options_validate(
        max_iterations in prop_oneof![Just(0usize), 1usize..1000, Just(usize::MAX)],
        tols in [wild(), wild(), wild(), wild()],
        goal in prop::option::of((wild(), wild())),
        max_restarts in prop_oneof![0usize..100, Just(usize::MAX)],
        rtols in [wild(), wild(), wild()],
        window in prop_oneof![0usize..40, Just(usize::MAX)],
        seed in any::<u64>(),
    ) {
        let o = SolverOptions {
            max_iterations,
            cost_tolerance: tols[0],
            cost_decrease_tolerance: tols[1],
            step_tolerance: tols[2],
            gradient_tolerance: tols[3],
            goal_tolerance: goal.map(|(position, rotation)| kinetik_core::GoalTolerance { position, rotation }),
            ..SolverOptions::default()
        };
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        let valid = max_iterations >= 1 && tols.iter().all(|v| nonneg(*v)) && goal.is_none_or(|(a, b)| nonneg(a) && nonneg(b));
        let r = no_panic("SolverOptions::validate", || o.validate());
        assert_eq!(r.is_ok(), valid, "{:?}: {:?}", o, r);
        assert!(r.is_ok() || matches!(r, Err(Error::InvalidOption { .. })));

        let ro = RestartOptions {
            max_restarts,
            seed,
            position_tolerance: rtols[0],
            rotation_tolerance: rtols[1],
            stagnation: Some(kinetik_core::StagnationRule { window, ratio: rtols[2] }),
            order: kinetik_core::RestartOrder::Spread,
        };
        let valid = nonneg(rtols[0]) && nonneg(rtols[1]) && rtols[2] > 0.0 && rtols[2] <= 1.0 && window <= kinetik_core::Stagnation::MAX_WINDOW;
        let r = no_panic("RestartOptions::validate", || ro.validate());
        assert_eq!(r.is_ok(), valid, "{:?}: {:?}", ro, r);
        // The stagnation detector built from any options (valid or not) never panics.
        let rule = ro.stagnation.unwrap_or(kinetik_core::StagnationRule::OFF);
        let mut s = kinetik_core::Stagnation::new(rule, ro.position_tolerance * ro.position_tolerance);
        for c in tols { let _ = no_panic("Stagnation::push", || s.push(c)); }
    }
}

// ---------------------------------------------------------------------------------------------
// Regressions for what the properties found (fixed; see docs/reliability.md)
// ---------------------------------------------------------------------------------------------

#[test]
fn infinite_empty_limits_are_rejected() {
    // An interval with both ends at +inf (or -inf) contains no finite value, yet the builder,
    // `Problem::set_bounds` and `JointLimitPenalty` accept it. The rig's zero pose is then
    // [inf], and a solver's θ (clamped into the bounds) is inf.
    for (l, u) in [(f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY)] {
        let r = Rig::builder("base")
            .joint(JointSpec::new("j", "base", "l1", JointKind::prismatic(Vector3::x())).limits(l, u))
            .build();
        assert!(
            matches!(r, Err(Error::InvalidLimits { .. })),
            "builder accepted [{l}, {u}]: zero pose {:?}",
            r.map(|r| r.zero_pose())
        );
        let mut p = Problem::new(chain(1));
        assert!(p.set_bounds(0, l, u).is_err(), "set_bounds accepted [{l}, {u}]");
        let mut p = Problem::new(chain(1));
        assert!(p.add_term(JointLimitPenalty::new(vec![l], vec![u], 1.0)).is_err(), "penalty accepted [{l}, {u}]");
    }
}

#[test]
fn jacobian_check_rejects_a_zero_step() {
    let rig = chain(2);
    let tip = rig.link_id(rigs::TIP).unwrap();
    let r = check::check_link_jacobian(&rig, tip, &Vector3::zeros(), &[0.1, 0.2], 0.0);
    assert!(r.is_err(), "h = 0 accepted: numeric {:?}", r.map(|c| c.numeric));
    let r = check::check_link_jacobian(&rig, tip, &Vector3::new(f64::NAN, 0.0, 0.0), &[0.1, 0.2], 1e-6);
    assert!(r.is_err(), "a NaN point accepted: analytic {:?}", r.map(|c| c.analytic));
    let mut p = Problem::new(rig.clone());
    p.add_goal(Goal::position(tip, Point3::new(0.1, 0.2, 0.3))).unwrap();
    let r = check::check_problem_jacobian(&p, &[0.1, 0.2], 0.0);
    assert!(r.is_err(), "h = 0 accepted: numeric {:?}", r.map(|c| c.numeric));
}

#[test]
fn an_invalid_goal_weight_is_not_forgotten() {
    // `with_weight` marks a bad weight by setting the position weights to NaN, and
    // `with_position_weights` then overwrites that mark: the NaN weight is silently taken as 0
    // on the rotation rows.
    let rig = chain(2);
    let tip = rig.link_id(rigs::TIP).unwrap();
    for w in [f64::NAN, -1.0] {
        let mut p = Problem::new(rig.clone());
        let g = Goal::pose(tip, Isometry3::identity()).with_weight(w).with_position_weights(Vector3::repeat(1.0));
        let r = p.add_goal(g);
        assert!(matches!(r, Err(Error::NegativeWeight { .. } | Error::NonFinite { .. })), "weight {w}: {r:?}");
    }
}

#[test]
fn a_non_unit_rotation_is_rejected() {
    // `UnitQuaternion::from_quaternion` of (1.8e308, 0, 1.8e308, 0) overflows to the zero
    // quaternion, and `new_unchecked` takes anything; only finiteness is checked, so the goal is
    // accepted and its cost is NaN.
    let zero = UnitQuaternion::new_unchecked(Quaternion::new(0.0, 0.0, 0.0, 0.0));
    let overflowed = UnitQuaternion::from_quaternion(Quaternion::new(f64::MAX, 0.0, f64::MAX, 0.0));
    let rig = chain(2);
    let tip = rig.link_id(rigs::TIP).unwrap();
    for rot in [zero, overflowed] {
        let frame = Isometry3::from_parts(Translation3::identity(), rot);
        let mut p = Problem::new(rig.clone());
        let r = p.add_goal(Goal::orientation(tip, rot));
        assert!(r.is_err(), "orientation target {rot:?} accepted");
        assert!(p.add_goal(Goal::position(tip, Point3::origin()).with_tool(frame)).is_err(), "tool {rot:?} accepted");
        let b = Rig::builder("base")
            .joint(JointSpec::new("j", "base", "l1", JointKind::revolute(Vector3::z())).origin(frame));
        assert!(b.build().is_err(), "joint origin {rot:?} accepted");
    }
}

#[test]
fn mid_pose_of_huge_limits_is_finite() {
    let rig = Rig::builder("base")
        .joint(JointSpec::new("j", "base", "l1", JointKind::revolute(Vector3::x())).limits(1e308, f64::MAX))
        .build()
        .unwrap();
    assert!(rig.mid_pose()[0].is_finite(), "mid pose {:?}", rig.mid_pose());
}

/// Lengths beyond LENGTH_LIMIT (issue 12): a prismatic limit, an origin, a prismatic θ and a
/// target coordinate are typed errors that name the value; a revolute limit of 1e308 is fine.
#[test]
fn lengths_beyond_the_range_are_typed_errors() {
    let prismatic = |lo: f64, hi: f64| {
        Rig::builder("base")
            .joint(JointSpec::new("j", "base", "l1", JointKind::prismatic(Vector3::x())).limits(lo, hi))
            .build()
    };
    assert!(matches!(prismatic(-1e308, 1e308), Err(Error::OutOfRange { .. })));
    assert!(prismatic(-1e100, 1e100).is_ok());
    assert!(prismatic(f64::NEG_INFINITY, f64::INFINITY).is_ok(), "unlimited is not a length");
    let far =
        Rig::builder("base").joint(JointSpec::new("j", "base", "l1", JointKind::Fixed).at(0.0, 2e100, 0.0)).build();
    assert!(matches!(&far, Err(Error::OutOfRange { what, .. }) if what.contains("origin y")), "{far:?}");
    let rig = prismatic(f64::NEG_INFINITY, f64::INFINITY).unwrap();
    assert!(matches!(kinetik_core::kinematics::check_q(&rig, &[1e101]), Err(Error::OutOfRange { .. })));
    let tip = rig.link_id("l1").unwrap();
    let mut p = Problem::new(rig);
    assert!(matches!(p.add_goal(Goal::position(tip, Point3::new(1.3e154, 0.0, 0.0))), Err(Error::OutOfRange { .. })));
    let id = p.add_goal(Goal::position(tip, Point3::new(1.0, 0.0, 0.0))).unwrap();
    assert!(matches!(p.set_goal_target(id, Isometry3::translation(0.0, 0.0, -1e308)), Err(Error::OutOfRange { .. })));
}

/// A rig over MAX_DOF parameters is refused when built (before any n × n matrix exists).
#[test]
fn too_many_dofs_is_a_typed_error() {
    let chain = |n: usize| {
        let mut b = Rig::builder("l0");
        for i in 0..n {
            b.push(JointSpec::new(
                format!("j{i}"),
                format!("l{i}"),
                format!("l{}", i + 1),
                JointKind::revolute(Vector3::z()),
            ));
        }
        b.build()
    };
    assert!(chain(kinetik_core::MAX_DOF).is_ok());
    assert!(matches!(chain(kinetik_core::MAX_DOF + 1), Err(Error::TooManyDofs { .. })));
}
