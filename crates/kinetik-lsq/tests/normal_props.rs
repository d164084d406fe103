//! The normal equations the solvers form, against nalgebra's own products, and the fast
//! factorisation against nalgebra's Cholesky. The solvers form `JᵀJ` and `Jᵀr` from the dense
//! rows plus the diagonal of the θ-only blocks, with unrolled kernels up to 8 parameters and
//! column dot products above; the reference here is the full `J.transpose() * J` of the stored
//! Jacobian, whatever the block order, size or structure.

use kinetik_core::kinematics::link_pose;
use kinetik_core::nalgebra::{DMatrix, DVector, Point3};
use kinetik_core::{GaussianPrior, Goal, JointLimitPenalty, LinkId, PosePrior, Problem, Regularization};
use kinetik_lsq::NormalEquations;
use kinetik_lsq::linalg::{Envelope, cholesky_solve, cholesky_solve_envelope};
use kinetik_testkit::strategies::rig_and_q;
use proptest::prelude::*;

/// Adds block `kind` (0 pose goal, 1 position goal, 2 regularisation, 3 pose prior, 4 soft
/// limits, 5 Gaussian prior) to `p`.
fn add_block(p: &mut Problem, kind: u8, q: &[f64]) {
    let rig = p.rig().clone();
    let n = rig.dof();
    let tip = LinkId::new(rig.link_count() - 1);
    let shifted: Vec<f64> = q.iter().map(|x| x + 0.3).collect();
    match kind {
        0 => {
            let target = link_pose(&rig, tip, &shifted).unwrap();
            p.add_goal(Goal::pose(tip, target)).unwrap();
        }
        1 => {
            let mid = LinkId::new(rig.link_count() / 2);
            let t = link_pose(&rig, mid, &shifted).unwrap();
            p.add_goal(Goal::position(mid, Point3::from(t.translation.vector)).with_weight(2.0)).unwrap();
        }
        2 => {
            let w: Vec<f64> = (0..n).map(|i| 0.1 + 0.05 * i as f64).collect();
            p.add_term(Regularization::new(w, vec![0.2; n])).unwrap();
        }
        3 => {
            p.add_term(PosePrior::nearest(vec![vec![1.0; n], vec![-1.0; n]], 0.3)).unwrap();
        }
        4 => {
            // Tight limits, so that some rows are active (non-zero) at q.
            p.add_term(JointLimitPenalty::new(vec![-0.5; n], vec![0.5; n], 1e-2)).unwrap();
        }
        _ => {
            let cov: Vec<f64> =
                (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.3 / (1.0 + (k / n + k % n) as f64) }).collect();
            p.add_term(GaussianPrior::new(vec![0.1; n], &cov, 0.5).unwrap()).unwrap();
        }
    }
}

/// Goals on the links `picks` names (link index, pose or position), at targets FK puts 0.2 rad
/// from `q`, and a regulariser (a diagonal block) if `diagonal`.
fn goals_problem(rig: &kinetik_core::Rig, q: &[f64], picks: &[(usize, bool)], diagonal: bool) -> Problem {
    let n = rig.dof();
    let mut p = Problem::new(rig.clone());
    for &(l, pose) in picks {
        let link = LinkId::new(1 + l % (rig.link_count() - 1));
        let target = link_pose(rig, link, &q.iter().map(|x| x + 0.2).collect::<Vec<_>>()).unwrap();
        let goal =
            if pose { Goal::pose(link, target) } else { Goal::position(link, Point3::from(target.translation.vector)) };
        p.add_goal(goal).unwrap();
    }
    if diagonal {
        p.add_term(Regularization::new(vec![0.3; n], vec![0.1; n])).unwrap();
    }
    p
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn normal_equations_equal_full_products(
        (rig, q) in rig_and_q(12),
        kinds in prop::collection::vec(0u8..6, 1..6),
    ) {
        let mut p = Problem::new(rig.clone());
        for &k in &kinds {
            add_block(&mut p, k, &q);
        }
        let mut ws = p.workspace();
        p.evaluate(&q, &mut ws, true).unwrap();
        let j = ws.jacobian().clone();
        let r = ws.residual().clone();
        let (a_ref, g_ref) = (j.transpose() * &j, j.transpose() * &r);
        let mut ne = NormalEquations::new(rig.dof());
        ne.assemble(&ws);
        let scale = 1.0 + a_ref.amax();
        let da = (&ne.a - &a_ref).amax();
        let dg = (&ne.g - &g_ref).amax();
        prop_assert!(da <= 1e-12 * scale, "JᵀJ off by {da} (n {}, blocks {kinds:?})", rig.dof());
        prop_assert!(dg <= 1e-12 * (1.0 + g_ref.amax()), "Jᵀr off by {dg} (n {}, blocks {kinds:?})", rig.dof());
        // Symmetric by construction, exactly.
        prop_assert_eq!(&ne.a, &ne.a.transpose());
    }

    /// One goal, up to 8 parameters: the fixed-size kernels (3 or 6 rows, both sizes constants)
    /// against nalgebra's products, bit for bit in the symmetry and to rounding in the values.
    #[test]
    fn one_goal_kernels_equal_full_products((rig, q) in rig_and_q(8), kind in 0u8..2) {
        let mut p = Problem::new(rig.clone());
        add_block(&mut p, kind, &q);
        let mut ws = p.workspace();
        p.evaluate(&q, &mut ws, true).unwrap();
        let (j, r) = (ws.jacobian().clone(), ws.residual().clone());
        prop_assert_eq!(j.nrows(), if kind == 0 { 6 } else { 3 });
        let (a_ref, g_ref) = (j.transpose() * &j, j.transpose() * &r);
        let mut ne = NormalEquations::new(rig.dof());
        ne.a.fill(f64::NAN); // every entry must be written
        ne.g.fill(f64::NAN);
        ne.assemble(&ws);
        let da = (&ne.a - &a_ref).amax();
        let dg = (&ne.g - &g_ref).amax();
        prop_assert!(da <= 1e-12 * (1.0 + a_ref.amax()), "JᵀJ off by {da} (n {})", rig.dof());
        prop_assert!(dg <= 1e-12 * (1.0 + g_ref.amax()), "Jᵀr off by {dg} (n {})", rig.dof());
        prop_assert_eq!(&ne.a, &ne.a.transpose());
    }

    /// The envelope's own order (the columns shared by the most goals last) changes only the
    /// order of the work: on trees with several goals, narrow bounds (some of them at θ, so that
    /// parameters are active, others pinned), a regulariser or not, and a damping that differs
    /// per parameter (so the system's diagonal must be damped by the parameter's own index):
    /// - with λ > 0, the step in the box equals the dense factorisation's (the buffers made
    ///   without the rows' column blocks), and `solve` alone with the active set equals
    ///   nalgebra's Cholesky of the reduced system;
    /// - with λ = 0 (a singular system falls back to the pivoted factorisation), the step still
    ///   zeroes the model's gradient on every parameter it leaves off a bound.
    #[test]
    fn reordered_envelope_steps_equal_the_dense_ones(
        (rig, q) in rig_and_q(20),
        picks in prop::collection::vec((0usize..1000, any::<bool>()), 2..5),
        widths in prop::collection::vec((prop_oneof![Just(0.0), 0.0f64..0.3], prop_oneof![Just(0.0), 0.0f64..0.3]), 20),
        diagonal in any::<bool>(),
        lambda in prop_oneof![Just(0.0), 1e-4f64..1.0],
    ) {
        let n = rig.dof();
        let mut p = goals_problem(&rig, &q, &picks, diagonal);
        for i in 0..n {
            let (below, above) = widths[i];
            p.set_bounds(i, q[i] - below, q[i] + above).unwrap();
        }
        let mut ws = p.workspace();
        p.evaluate(&q, &mut ws, true).unwrap();
        let m = p.residual_dim();
        let damp = move |i: usize, aii: f64| lambda * (1.0 + aii + 0.01 * i as f64);
        let mut sparse = NormalEquations::with_structure(n, m, ws.structure());
        let mut dense = NormalEquations::with_residuals(n, 0);
        for ne in [&mut sparse, &mut dense] {
            ne.assemble(&ws);
            ne.update_active_set(&q, p.bounds());
            ne.solve_in_box(&q, p.bounds(), |ne| {
                ne.solve(damp, 1e-14);
            });
        }
        let (a, g, s) = (&sparse.a, &sparse.g, &sparse.step);
        let (lo, hi) = (p.bounds().lower(), p.bounds().upper());
        let scale = 1e-7 * (1.0 + a.amax() * s.amax() + g.amax());
        for i in 0..n {
            let t = q[i] + s[i];
            prop_assert!(t >= lo[i] - 1e-12 && t <= hi[i] + 1e-12, "dof {i}: {t} outside [{}, {}]", lo[i], hi[i]);
            if sparse.active[i] {
                prop_assert_eq!(s[i], 0.0);
            } else if (t - lo[i]).abs() > 1e-12 && (t - hi[i]).abs() > 1e-12 {
                let grad = (0..n).map(|k| a[(i, k)] * s[k]).sum::<f64>() + damp(i, a[(i, i)]) * s[i] + g[i];
                prop_assert!(grad.abs() <= scale, "dof {i}: model gradient {grad} (λ {lambda}, reordered {})", sparse.reorders());
            }
        }
        if lambda == 0.0 {
            return Ok(());
        }
        let d = (&sparse.step - &dense.step).amax();
        prop_assert!(d <= 1e-9 * (1.0 + dense.step.amax()), "box steps differ by {d} (n {n}, reordered {})", sparse.reorders());
        // `solve` alone with the active set, against the reduced system by nalgebra.
        sparse.solve(damp, 1e-14);
        let free: Vec<usize> = (0..n).filter(|&i| !sparse.active[i]).collect();
        let k = free.len();
        if k > 0 {
            let a = &sparse.a;
            let red = DMatrix::from_fn(k, k, |r, c| a[(free[r], free[c])] + if r == c { damp(free[r], a[(free[r], free[r])]) } else { 0.0 });
            let b = DVector::from_fn(k, |r, _| -sparse.g[free[r]]);
            let reference = red.cholesky().expect("SPD: λ > 0").solve(&b);
            for (r, &i) in free.iter().enumerate() {
                let e = (sparse.step[i] - reference[r]).abs();
                prop_assert!(e <= 1e-9 * (1.0 + reference.amax()), "dof {i}: {} against {}", sparse.step[i], reference[r]);
            }
        }
        for i in (0..n).filter(|&i| sparse.active[i]) {
            prop_assert_eq!(sparse.step[i], 0.0);
        }
    }

    /// A step kept in the box by pinning: inside the bounds before any projection, pinned
    /// parameters exactly on a bound, and for every other free parameter the damped model's
    /// gradient `[(JᵀJ + λI) s + Jᵀr]ᵢ` zero (checked with nalgebra's products): the step is the
    /// model's minimiser on the face of the box it reaches. The dual form gives the same step.
    #[test]
    fn steps_in_the_box_minimise_the_model_on_their_face(
        (rig, q) in rig_and_q(10),
        kinds in prop::collection::vec(0u8..6, 1..4),
        widths in prop::collection::vec((prop_oneof![Just(0.0), 0.0f64..0.3], prop_oneof![Just(0.0), 0.0f64..0.3]), 10),
        lambda in 1e-6f64..1.0,
    ) {
        let n = rig.dof();
        let mut p = Problem::new(rig.clone());
        for &k in &kinds {
            add_block(&mut p, k, &q);
        }
        // Narrow bounds around q (some touching it), so that steps cross them.
        for i in 0..n {
            let (below, above) = widths[i];
            p.set_bounds(i, q[i] - below, q[i] + above).unwrap();
        }
        let mut ws = p.workspace();
        p.evaluate(&q, &mut ws, true).unwrap();
        let (j, r) = (ws.jacobian().clone(), ws.residual().clone());
        let (a, g) = (j.transpose() * &j, j.transpose() * &r);
        let m = p.residual_dim();
        let mut ne = NormalEquations::with_residuals(n, m);
        ne.assemble(&ws);
        ne.update_active_set(&q, p.bounds());
        let active = ne.active.clone();
        ne.solve_in_box(&q, p.bounds(), |ne| {
            ne.solve(|_, _| lambda, 1e-14);
        });
        let s = ne.step.clone();
        let (lo, hi) = (p.bounds().lower(), p.bounds().upper());
        let model_grad = (&a + DMatrix::identity(n, n) * lambda) * &s + &g;
        let scale = 1e-9 * (1.0 + a.amax() * s.amax() + g.amax());
        for i in 0..n {
            let t = q[i] + s[i];
            prop_assert!(t >= lo[i] - 1e-12 && t <= hi[i] + 1e-12, "dof {i}: {t} outside [{}, {}]", lo[i], hi[i]);
            let on_bound = (t - lo[i]).abs() <= 1e-12 || (t - hi[i]).abs() <= 1e-12;
            if active[i] {
                prop_assert_eq!(s[i], 0.0);
            } else if !on_bound {
                prop_assert!(model_grad[i].abs() <= scale, "dof {i}: model gradient {} (λ {lambda})", model_grad[i]);
            }
        }
        // The dual form with the same pins (when it is well posed) gives the same step.
        let mut dual = NormalEquations::with_residuals(n, m);
        dual.assemble(&ws);
        dual.assemble_dual(&ws);
        dual.update_active_set(&q, p.bounds());
        dual.solve_in_box(&q, p.bounds(), |ne| {
            if !ne.solve_dual(&ws, lambda, 1e-14) {
                ne.solve(|_, _| lambda, 1e-14);
            }
        });
        let d = (&dual.step - &s).amax();
        prop_assert!(d <= 1e-7 * (1.0 + s.amax()), "dual and primal steps differ by {d}");
        // And the Woodbury form over the dense rows, when the problem has diagonal blocks
        // (regularisers, priors on θ, soft limits): the same step again.
        let mut wood = NormalEquations::with_structure(n, m, ws.structure());
        wood.assemble(&ws);
        wood.assemble_dual(&ws);
        wood.update_active_set(&q, p.bounds());
        wood.solve_in_box(&q, p.bounds(), |ne| {
            if !ne.solve_dual(&ws, lambda, 1e-14) {
                ne.solve(|_, _| lambda, 1e-14);
            }
        });
        let d = (&wood.step - &s).amax();
        prop_assert!(d <= 1e-7 * (1.0 + s.amax()), "Woodbury and primal steps differ by {d} (blocks {kinds:?})");
    }

    /// With goals on several links of a random tree (and diagonal blocks at times), `JᵀJ` and
    /// `Jᵀr` formed from the goals' column blocks equal nalgebra's full products, and the
    /// envelope factorisation solves `(JᵀJ + λI) x = b` as nalgebra's Cholesky does: the
    /// blocks' columns leave out no nonzero of J, and the factor keeps to the envelope.
    #[test]
    fn column_blocks_give_the_full_products_and_solve(
        (rig, q) in rig_and_q(20),
        picks in prop::collection::vec((0usize..1000, any::<bool>()), 1..5),
        diagonal in any::<bool>(),
        ridge in 1e-4f64..1.0,
    ) {
        let n = rig.dof();
        let p = goals_problem(&rig, &q, &picks, diagonal);
        let mut ws = p.workspace();
        // Assembled first at another point: the block path rewrites only the blocks' entries,
        // so what it leaves from an earlier assembly must not show.
        let mut ne = NormalEquations::with_structure(n, p.residual_dim(), ws.structure());
        p.evaluate(&q.iter().map(|x| x - 0.7).collect::<Vec<_>>(), &mut ws, true).unwrap();
        ne.assemble(&ws);
        p.evaluate(&q, &mut ws, true).unwrap();
        let j = ws.jacobian().clone();
        let r = ws.residual().clone();
        let (a_ref, g_ref) = (j.transpose() * &j, j.transpose() * &r);
        ne.assemble(&ws);
        let scale = 1.0 + a_ref.amax();
        let da = (&ne.a - &a_ref).amax();
        let dg = (&ne.g - &g_ref).amax();
        let sparse = ne.uses_column_blocks();
        prop_assert!(da <= 1e-12 * scale, "JᵀJ off by {da} (n {n}, sparse {sparse})");
        prop_assert!(dg <= 1e-12 * (1.0 + g_ref.amax()), "Jᵀr off by {dg} (n {n}, sparse {sparse})");
        prop_assert_eq!(&ne.a, &ne.a.transpose());
        let a0 = &a_ref + DMatrix::identity(n, n) * ridge;
        let b0 = DVector::from_fn(n, |i, _| (i as f64 * 0.7).sin());
        let reference = a0.clone().cholesky().expect("SPD by construction").solve(&b0);
        let (mut a, mut x) = (a0.clone(), b0.clone());
        prop_assert!(cholesky_solve_envelope(&mut a, &mut x, &Envelope::from_blocks(n, ws.structure().column_blocks().unwrap()), 1e-14));
        let cond = a0.clone().symmetric_eigenvalues().amax() / ridge;
        let d = (&x - &reference).amax();
        prop_assert!(d <= 1e-13 * cond * (1.0 + reference.amax()), "n {n}: off by {d}, cond {cond:e}");
    }

    #[test]
    fn fast_factorisation_matches_nalgebra_cholesky(
        n in 1usize..14,
        entries in prop::collection::vec(-1.0f64..1.0, 14 * 20),
        rhs in prop::collection::vec(-1.0f64..1.0, 14),
        ridge in 1e-6f64..1.0,
    ) {
        let m = n + 3;
        let j = DMatrix::from_fn(m, n, |r, c| entries[r * n + c]);
        let a0 = j.transpose() * &j + DMatrix::identity(n, n) * ridge;
        let b0 = DVector::from_fn(n, |i, _| rhs[i]);
        let reference = a0.clone().cholesky().expect("SPD by construction").solve(&b0);
        let (mut a, mut x) = (a0.clone(), b0.clone());
        prop_assert!(cholesky_solve(&mut a, &mut x, 1e-14));
        let cond = a0.clone().symmetric_eigenvalues().amax() / ridge;
        let d = (&x - &reference).amax();
        prop_assert!(d <= 1e-13 * cond * (1.0 + reference.amax()), "n {n}: off by {d}, cond {cond:e}");
    }
}

/// A workspace made for another block layout of the same shape is refused, not misread: the
/// solvers' scratch is reused across problems, and the structure decides how `JᵀJ` is formed.
/// The built-in humanoid's hand goals share the spine: the factorisation reorders (a layout the
/// random trees above meet in about a tenth of their cases), and its damped step, with a
/// damping that differs per parameter, equals the dense factorisation's.
#[test]
fn a_shared_trunk_is_factorised_last() {
    let rig = kinetik_core::rigs::humanoid();
    let n = rig.dof();
    let mut p = Problem::new(rig.clone());
    let q: Vec<f64> = rig.mid_pose().iter().enumerate().map(|(i, x)| x + 0.05 * (i as f64).sin()).collect();
    for name in &kinetik_core::rigs::HUMANOID_EFFECTORS[..4] {
        let link = rig.link_id(name).unwrap();
        p.add_goal(Goal::pose(link, link_pose(&rig, link, &rig.mid_pose()).unwrap())).unwrap();
    }
    let mut ws = p.workspace();
    p.evaluate(&q, &mut ws, true).unwrap();
    let damp = |i: usize, aii: f64| 0.1 * (1.0 + aii + 0.01 * i as f64);
    let mut sparse = NormalEquations::with_structure(n, p.residual_dim(), ws.structure());
    assert!(sparse.uses_column_blocks() && sparse.reorders());
    let mut dense = NormalEquations::with_residuals(n, 0);
    for ne in [&mut sparse, &mut dense] {
        ne.assemble(&ws);
        ne.solve(damp, 1e-14);
    }
    let d = (&sparse.step - &dense.step).amax();
    assert!(d <= 1e-10 * (1.0 + dense.step.amax()), "steps differ by {d}");
}

#[test]
fn workspace_of_another_layout_is_refused() {
    let rig = kinetik_core::rigs::panda();
    let n = rig.dof();
    let tip = rig.link_id(kinetik_core::rigs::TIP).unwrap();
    let target = link_pose(&rig, tip, &rig.mid_pose()).unwrap();
    let mut a = Problem::new(rig.clone());
    a.add_goal(Goal::pose(tip, target)).unwrap();
    a.add_term(Regularization::toward_zero(n, 1e-3)).unwrap();
    let mut b = Problem::new(rig.clone());
    b.add_goal(Goal::pose(tip, target)).unwrap();
    let cov: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
    b.add_term(GaussianPrior::new(vec![0.0; n], &cov, 1e-3).unwrap()).unwrap();
    assert_eq!(a.residual_dim(), b.residual_dim());
    let q = rig.mid_pose();
    assert!(b.check(&q, &a.workspace()).is_err());
    assert!(a.check(&q, &a.workspace()).is_ok());
}
