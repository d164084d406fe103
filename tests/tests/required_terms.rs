//! Required terms (`Term::required`, the mechanism collision clearances use): success needs
//! their slack ≥ 0, the goal test waits for it, and the goal-priority stage keeps them.
//!
//! The rig is the notes' two-limb arm (eq. 2), whose two elbow solutions for a target at
//! distance d are φ = ±acos((d² − a² − b²)/(2ab)) (law of cosines; `docs/design.md`, "The
//! two-limb arm"). The required constraint is φ ≥ 0, penalised as `min(0, φ − margin)/√μ`:
//! only the elbow-up solution satisfies it, and that is the reference every solve is checked
//! against.

use kinetik::nalgebra::{DMatrixViewMut, Point3};
use kinetik::{
    Abandon, Attempt, EvalContext, Goal, Problem, Regularization, RestartOptions, Slack, SolveReport, Solver,
    SolverConfig, SolverKind, Term, Termination, rigs,
};

const A: f64 = 1.0;
const B: f64 = 0.7;
const TARGET: (f64, f64) = (1.2, 0.5);
const MARGIN: f64 = 0.05;

/// φ ≥ 0 as a clearance would be: residual `min(0, φ − margin)/√μ`, slack φ.
#[derive(Debug)]
struct ElbowUp {
    required: bool,
    /// Its rescue limit (`Term::rescue_limit`), if any.
    rescue: Option<f64>,
}

impl Term for ElbowUp {
    fn label(&self) -> &str {
        "elbow up"
    }
    fn dim(&self) -> usize {
        1
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn required(&self) -> bool {
        self.required
    }
    fn slack(&self, ctx: &EvalContext<'_>) -> Option<Slack> {
        self.required.then_some(Slack { value: ctx.q[1], at: 7 })
    }
    fn rescue_limit(&self) -> Option<f64> {
        self.rescue
    }
    fn evaluate(&self, ctx: &EvalContext<'_>, r: &mut [f64], j: Option<&mut DMatrixViewMut<'_, f64>>) {
        let c = ctx.q[1] - MARGIN;
        r[0] = 100.0 * c.min(0.0);
        if let (Some(j), true) = (j, c < 0.0) {
            j[(0, 1)] = 100.0;
        }
    }
}

/// The two elbow solutions (shoulder θ, elbow φ) for the target, φ of the first one > 0.
fn elbow_solutions() -> [[f64; 2]; 2] {
    let (tx, ty) = TARGET;
    let d2 = tx * tx + ty * ty;
    let phi = ((d2 - A * A - B * B) / (2.0 * A * B)).acos();
    let theta = |p: f64| ty.atan2(tx) - (B * p.sin()).atan2(A + B * p.cos());
    [[theta(phi), phi], [theta(-phi), -phi]]
}

fn problem(required: bool, pull_down: bool) -> Problem {
    let rig = rigs::two_limb(A, B).unwrap();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut p = Problem::new(rig);
    p.add_goal(Goal::position(tip, Point3::new(TARGET.0, TARGET.1, 0.0))).unwrap();
    p.add_term(ElbowUp { required, rescue: None }).unwrap();
    if pull_down {
        // Strong enough that the whole problem's minimum misses the goal: the goal-priority
        // stage then runs, and must keep the required term.
        let down = elbow_solutions()[1];
        p.add_term(Regularization::toward(down.to_vec(), 0.5)).unwrap();
    }
    p
}

/// One attempt, restarts off: restarts would hide a goal test that ignored the slack.
fn solve(kind: SolverKind, p: &Problem, q0: &[f64]) -> SolveReport {
    let mut s = kind.build(&SolverConfig { restarts: RestartOptions::off(), ..Default::default() }).unwrap();
    let mut r = SolveReport::default();
    s.solve_into(p, q0, &mut r).unwrap();
    r
}

fn kinds() -> impl Iterator<Item = SolverKind> {
    [SolverKind::Lm, SolverKind::GaussNewton, SolverKind::Ccd].into_iter()
}

/// Started exactly on the elbow-down solution, the goal is met at θ₀: a soft term lets the
/// solve stop there (the control), a required one does not, and every solver ends on the
/// elbow-up solution with the slack the term defines (φ) in the report.
#[test]
fn a_required_term_is_part_of_success() {
    let [up, down] = elbow_solutions();
    let tol = RestartOptions::default();
    for kind in kinds() {
        let soft = solve(kind, &problem(false, false), &down);
        assert!(soft.goals_met(tol.position_tolerance, tol.rotation_tolerance), "{kind:?} control: {}", soft.brief());
        assert!(soft.q[1] < 0.0 && soft.constraint.is_none(), "{kind:?} control stays elbow-down: {:?}", soft.q);

        let r = solve(kind, &problem(true, false), &down);
        let c = r.constraint.expect("a required term reports its slack");
        assert_eq!((c.block, c.at), (1, 7), "{kind:?}");
        assert!((c.value - r.q[1]).abs() < 1e-12, "{kind:?}: slack {} is φ = {}", c.value, r.q[1]);
        assert!(r.succeeded(tol.position_tolerance, tol.rotation_tolerance), "{kind:?}: {}", r.brief());
        assert!(
            (r.q[0] - up[0]).abs() < 1e-3 && (r.q[1] - up[1]).abs() < 1e-3,
            "{kind:?} ends elbow-up {:?}, not {:?}",
            up,
            r.q
        );
    }
}

/// The goal-priority stage solves the goals on the masked evaluation; a required term's rows
/// must survive the mask (else the stage could walk into a collision), a soft term's must not.
#[test]
fn the_goal_priority_mask_keeps_required_terms() {
    let down = elbow_solutions()[1];
    for required in [true, false] {
        let p = problem(required, true);
        let mut ws = p.workspace();
        p.evaluate_unchecked(&down, &mut ws, true);
        p.evaluate_terms_masked(&down, &mut ws, true, true);
        let off = p.block_offsets();
        // Row of the elbow term: 100·(φ − margin) at φ < 0; the regulariser's rows are masked.
        let expected = if required { 100.0 * (down[1] - MARGIN) } else { 0.0 };
        assert!((ws.residual()[off[1]] - expected).abs() < 1e-12, "required {required}: {}", ws.residual()[off[1]]);
        assert_eq!(ws.jacobian()[(off[1], 1)], if required { 100.0 } else { 0.0 });
        assert!(ws.residual().rows(off[2], 2).iter().all(|&x| x == 0.0));
    }
}

/// A violated slack is not a success, and the one-line report says so.
#[test]
fn a_violated_slack_is_reported() {
    let down = elbow_solutions()[1];
    let p = problem(true, false);
    let mut r = SolveReport::default();
    let mut s = SolverKind::Lm.build(&SolverConfig { restarts: RestartOptions::off(), ..Default::default() }).unwrap();
    s.solve_into(&p, &down, &mut r).unwrap();
    // One solve from the violated start with restarts off: whatever it reached, the report's
    // verdict follows the slack it carries.
    let c = r.constraint.unwrap();
    assert_eq!(r.constraints_hold(), c.value >= 0.0);
    let mut v = r.clone();
    v.constraint = Some(kinetik::ConstraintSlack { value: -1e-3, ..c });
    assert!(!v.succeeded(1.0, 1.0));
    assert!(v.brief().starts_with("goals met but constraints violated"), "{}", v.brief());
    v.constraint = Some(kinetik::ConstraintSlack { value: f64::NAN, ..c });
    assert!(!v.succeeded(1.0, 1.0), "NaN slack is violated");
}

/// The rescue limit (`Term::rescue_limit`): an attempt whose first stage meets the goals with
/// the slack below the limit is given up for a restart while restarts remain, and only then:
/// the last attempt (or a solve without restarts) still runs the whole problem from there, and a
/// slack above the limit is always rescued. Started on the elbow-down solution (slack φ < 0).
#[test]
fn an_attempt_beyond_rescue_is_given_up_only_while_restarts_remain() {
    let [up, down] = elbow_solutions();
    assert!(down[1] < -0.5, "the elbow-down φ {} is well below the limits used", down[1]);
    let make = |rescue: Option<f64>| {
        let rig = rigs::two_limb(A, B).unwrap();
        let tip = rig.link_id(rigs::TIP).unwrap();
        let mut p = Problem::new(rig);
        p.add_goal(Goal::position(tip, Point3::new(TARGET.0, TARGET.1, 0.0))).unwrap();
        p.add_term(ElbowUp { required: true, rescue }).unwrap();
        p
    };
    let with_restarts_left = Attempt { abandon: Some(Abandon { rule: None, floor: 0.0 }), ..Attempt::single() };
    let near = |q: &[f64], want: &[f64; 2]| (q[0] - want[0]).abs() < 1e-3 && (q[1] - want[1]).abs() < 1e-3;
    for kind in [SolverKind::Lm, SolverKind::GaussNewton] {
        let mut s = kind.build(&SolverConfig { restarts: RestartOptions::off(), ..Default::default() }).unwrap();
        let mut r = SolveReport::default();
        // Beyond rescue, restarts left: given up where the goals were met.
        let p = make(Some(-0.2));
        s.solve_attempt(&p, &down, &mut r, &with_restarts_left).unwrap();
        assert_eq!(r.termination, Termination::Abandoned, "{kind:?}: {}", r.brief());
        assert!(near(&r.q, &down), "{kind:?} stays at {:?}", r.q);
        // The same without restarts left: rescued to the elbow-up solution.
        s.solve_attempt(&p, &down, &mut r, &Attempt::single()).unwrap();
        assert!(r.termination != Termination::Abandoned && near(&r.q, &up), "{kind:?}: {}, {:?}", r.brief(), r.q);
        // A limit below the slack: rescued with restarts left too.
        let p = make(Some(-2.0));
        s.solve_attempt(&p, &down, &mut r, &with_restarts_left).unwrap();
        assert!(r.termination != Termination::Abandoned && near(&r.q, &up), "{kind:?}: {}, {:?}", r.brief(), r.q);
        // And a solver with restarts: the attempt is given up, another start succeeds.
        let mut s = kind.build(&SolverConfig::default()).unwrap();
        let p = make(Some(-0.2));
        s.solve_into(&p, &down, &mut r).unwrap();
        let tol = RestartOptions::default();
        assert!(r.succeeded(tol.position_tolerance, tol.rotation_tolerance) && r.q[1] > 0.0, "{kind:?}: {}", r.brief());
    }
}

/// A required term with slack 1 everywhere and a constant residual: zero (it never binds, and
/// says so through `Term::inactive_above` at `inactive_above`, or leaves the driver to
/// evaluate it), or not zero with `inactive_above` above the slack, so that a driver that took
/// the term's share of the cost as zero there would report the wrong cost.
#[derive(Debug)]
struct Constant {
    inactive_above: Option<f64>,
    residual: f64,
}

impl Term for Constant {
    fn label(&self) -> &str {
        "constant"
    }
    fn dim(&self) -> usize {
        1
    }
    fn uses_kinematics(&self) -> bool {
        false
    }
    fn required(&self) -> bool {
        true
    }
    fn slack(&self, _: &EvalContext<'_>) -> Option<Slack> {
        Some(Slack { value: 1.0, at: 3 })
    }
    fn inactive_above(&self) -> Option<f64> {
        self.inactive_above
    }
    // Constant, so the same a turn away: the goals' angles wrap as they do without the term.
    fn turn_periodic(&self) -> bool {
        true
    }
    fn evaluate(&self, _: &EvalContext<'_>, r: &mut [f64], _: Option<&mut DMatrixViewMut<'_, f64>>) {
        r[0] = self.residual;
    }
}

/// A requirement that holds everywhere must not change the solve (the reference is the same
/// solve without it): the driver's goals-only stage is then the whole attempt, so every target
/// takes the same attempts, iterations and solution, and the report's costs are the whole
/// problem's, evaluated afresh. Regression: an attempt abandoned in the goals-only stage used to
/// go on with the whole problem before its restart (on the collision test arm with a far
/// obstacle, 88 of 300 targets took other paths and 44 % more iterations).
#[test]
fn a_requirement_that_never_binds_changes_nothing() {
    use kinetik::sampling::{SplitMix64, sample_within};
    let rig = rigs::ur5();
    let tip = rig.link_id(rigs::TIP).unwrap();
    let mut rng = SplitMix64::new(2027);
    let mut q = vec![0.0; rig.dof()];
    let bounds = Problem::new(rig.clone()).bounds().clone();
    let targets: Vec<_> = (0..200)
        .map(|_| {
            sample_within(&bounds, &mut rng, &mut q);
            kinetik::kinematics::link_pose(&rig, tip, &q).unwrap()
        })
        .collect();
    let q0 = rig.zero_pose();
    // (inactive_above, residual, whether the solve must equal the one without the term, the
    // weight of a pull towards the zero pose in both problems: a secondary term that can hold
    // the goals off, so that the goal-priority stage runs)
    let cases = [
        (Some(0.5), 0.0, true, None),
        (None, 0.0, true, None),
        (Some(2.0), 0.3, false, None),
        (Some(0.5), 0.0, true, Some(1e-3)),
        (None, 0.0, true, Some(1.0)),
    ];
    for (inactive_above, residual, same, pull) in cases {
        let mut plain = Problem::new(rig.clone());
        let g = plain.add_goal(Goal::pose(tip, targets[0])).unwrap();
        let mut with = Problem::new(rig.clone());
        assert_eq!(with.add_goal(Goal::pose(tip, targets[0])).unwrap(), g);
        if let Some(w) = pull {
            plain.add_term(Regularization::toward(rig.zero_pose(), w)).unwrap();
            with.add_term(Regularization::toward(rig.zero_pose(), w)).unwrap();
        }
        let block = with.add_term(Constant { inactive_above, residual }).unwrap();
        let mut s = SolverKind::Lm.build(&SolverConfig::default()).unwrap();
        let (mut a, mut b) = (SolveReport::default(), SolveReport::default());
        let (mut restarted, mut ws) = (0, with.workspace());
        let case = format!("inactive above {inactive_above:?}, residual {residual}, pull {pull:?}");
        for t in &targets {
            plain.set_goal_target(g, *t).unwrap();
            with.set_goal_target(g, *t).unwrap();
            s.solve_into(&plain, &q0, &mut a).unwrap();
            s.solve_into(&with, &q0, &mut b).unwrap();
            restarted += usize::from(a.restarts > 0);
            if same {
                assert_eq!((a.restarts, a.iterations), (b.restarts, b.iterations), "{case}, {t:?}");
                assert!(a.q.iter().zip(&b.q).all(|(x, y)| (x - y).abs() < 1e-9), "{case}: {:?} vs {:?}", a.q, b.q);
                assert_eq!(a.termination, b.termination, "{case}");
            }
            let c = b.constraint.expect("the slack is reported");
            assert_eq!((c.block, c.value, c.at), (block.index(), 1.0, 3), "{case}");
            let f = with.evaluate_unchecked(&b.q, &mut ws, false);
            assert!((b.final_cost - f).abs() <= 1e-12 * (1.0 + f), "{case}: final {} vs {f}", b.final_cost);
            let f0 = with.evaluate_unchecked(&q0, &mut ws, false);
            assert!((b.initial_cost - f0).abs() <= 1e-12 * (1.0 + f0), "{case}: initial {} vs {f0}", b.initial_cost);
        }
        // The set exercises the restart path, where the two used to part.
        assert!(restarted >= 20, "{case}: only {restarted} of 200 targets restarted");
    }
}

/// `SolverOptions::record_initial_cost` off (the CLI's and Python's choice) skips the
/// evaluation at θ₀ that only the report's `initial_cost` needs with required terms, and
/// changes nothing else: the same point, termination, iterations and costs, one residual
/// evaluation fewer, and `initial_cost` NaN instead of f(θ₀).
#[test]
fn skipping_the_initial_cost_changes_nothing_else() {
    let [up, down] = elbow_solutions();
    let p = problem(true, true);
    let mut ws = p.workspace();
    let mut skipped = 0;
    for q0 in [down.to_vec(), vec![0.0, 0.0], vec![0.3, -1.0], up.to_vec()] {
        let restarts = RestartOptions::default();
        let on = SolverKind::Lm.options_for(&restarts);
        let off = kinetik::SolverOptions { record_initial_cost: false, ..on.clone() };
        let mut a = SolverKind::Lm.build(&SolverConfig { options: Some(on), restarts: restarts.clone() }).unwrap();
        let mut b = SolverKind::Lm.build(&SolverConfig { options: Some(off), restarts }).unwrap();
        let (ra, rb) = (a.solve(&p, &q0).unwrap(), b.solve(&p, &q0).unwrap());
        assert_eq!(
            (&ra.q, ra.termination, ra.iterations, ra.restarts),
            (&rb.q, rb.termination, rb.iterations, rb.restarts)
        );
        assert_eq!((ra.final_cost, ra.constraint), (rb.final_cost, rb.constraint));
        let f0 = p.evaluate_unchecked(&q0, &mut ws, false);
        assert_eq!(ra.initial_cost, f0, "{q0:?}");
        if ra.goals_met(1e-5, 1e-4) && ra.iterations == 0 {
            continue; // a start that meets the goals runs no first stage
        }
        assert!(rb.initial_cost.is_nan(), "{q0:?}: {}", rb.initial_cost);
        assert_eq!(ra.residual_evaluations, rb.residual_evaluations + 1, "{q0:?}");
        skipped += 1;
    }
    assert!(skipped >= 3, "only {skipped} starts ran the first stage");
}
