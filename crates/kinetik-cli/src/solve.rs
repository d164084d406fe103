//! `kinetik fk` and `kinetik solve`.

use std::path::Path;
use std::time::Instant;

use kinetik::kinematics::{Kinematics, check_q};
use kinetik::nalgebra::{Isometry3, Point3};
use kinetik::{
    GaussianPrior, Goal, GoalId, PosePrior, Problem, Regularization, RestartOptions, RestartOrder, SolveReport, Solver,
    SolverConfig, SolverKind, SolverOptions, TermId,
};

use crate::csvio::{Table, num, write_atomic};
use crate::source::Loaded;
use crate::{CliError, GoalArg, PriorKind, RigArgs, SolveArgs, source};

/// The pose columns of one tip.
const POSE_COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

fn q_names(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("q{i}")).collect()
}

/// `kinetik fk`.
pub fn fk(args: &RigArgs, configs: &Path, out: &Path) -> Result<(), CliError> {
    let loaded = source::load(args, true)?;
    let rig = &loaded.rig;
    let table = Table::read(configs)?;
    let qs = table.joint_values(rig.dof())?;
    let mut k = Kinematics::new(rig);
    let mut rows = Vec::with_capacity(qs.len());
    for q in &qs {
        k.update(rig, q)?;
        let mut row = Vec::with_capacity(7 * loaded.tips.len());
        for (_, tip) in &loaded.tips {
            let x = k.frame(*tip);
            let (t, r) = (x.translation.vector, x.rotation.quaternion());
            row.extend([t.x, t.y, t.z, r.w, r.i, r.j, r.k].map(num));
        }
        rows.push(row);
    }
    let header: Vec<String> = (0..loaded.tips.len())
        .flat_map(|i| {
            let p = loaded.prefix(i);
            POSE_COLUMNS.map(move |c| format!("{p}{c}"))
        })
        .collect();
    write_atomic(out, &header, &rows)
}

/// The initial guesses for every target row.
enum Init {
    Fixed(Vec<f64>),
    PerRow(Vec<Vec<f64>>),
    Previous(Vec<f64>),
}

fn init(spec: &str, rig: &kinetik::Rig, rows: usize) -> Result<Init, CliError> {
    Ok(match spec {
        "zero" => Init::Fixed(rig.zero_pose()),
        "mid" => Init::Fixed(rig.mid_pose()),
        "previous" => Init::Previous(rig.zero_pose()),
        file => {
            let t = Table::read(Path::new(file))?;
            let qs = t.joint_values(rig.dof())?;
            match qs.len() {
                1 => Init::Fixed(qs.into_iter().next().expect("one row")),
                n if n == rows => Init::PerRow(qs),
                n => {
                    return Err(CliError::input(format!("{file}: has {n} rows; need 1 or one per target ({rows})")));
                }
            }
        }
    })
}

/// A thread's problem, goals, solver and report.
/// A thread's problem, its goals, the tracking regulariser (eq. 23) if any, solver and report.
type State = (Problem, Vec<GoalId>, Option<TermId>, Box<dyn Solver + Send>, SolveReport);

/// One solved row.
struct Row {
    success: bool,
    pos_err: f64,
    rot_err: f64,
    /// Per goal: (position error, rotation error).
    goal_errs: Vec<(f64, f64)>,
    iterations: usize,
    solve_ns: u128,
    /// With `--init previous`: the largest joint change from the previous row's solution.
    max_dq: Option<f64>,
    q: Vec<f64>,
}

/// `--weight LINK=W` for every tip (default 1), in --tip order.
fn weights(specs: &[String], loaded: &Loaded) -> Result<Vec<f64>, CliError> {
    let mut w = vec![None; loaded.tips.len()];
    for spec in specs {
        let Some((link, value)) = spec.split_once('=') else {
            return Err(CliError::input(format!("--weight {spec}: expected LINK=W, e.g. left_toe=100")));
        };
        let (link, value) = (link.trim(), value.trim());
        let tips: Vec<&str> = loaded.tips.iter().map(|(n, _)| n.as_str()).collect();
        let Some(i) = tips.iter().position(|t| *t == link) else {
            return Err(CliError::input(format!(
                "--weight {spec}: `{link}` is not one of the --tip links ({})",
                tips.join(", ")
            )));
        };
        let v: f64 = value.parse().ok().filter(|v: &f64| v.is_finite() && *v >= 0.0).ok_or_else(|| {
            CliError::input(format!("--weight {spec}: the weight `{value}` is not a finite number ≥ 0"))
        })?;
        if w[i].replace(v).is_some() {
            return Err(CliError::input(format!("--weight {spec}: `{link}` is weighted more than once")));
        }
    }
    Ok(w.into_iter().map(|v| v.unwrap_or(1.0)).collect())
}

/// The pose prior of `--prior FILE --prior-kind K --prior-weight W`, if any.
enum Prior {
    Nearest(PosePrior),
    Gaussian(GaussianPrior),
}

fn prior(a: &SolveArgs, dof: usize) -> Result<Option<Prior>, CliError> {
    let Some(path) = &a.prior else { return Ok(None) };
    let name = path.display();
    if !(a.prior_weight.is_finite() && a.prior_weight >= 0.0) {
        return Err(CliError::input(format!("--prior-weight must be a finite number ≥ 0, got {}", a.prior_weight)));
    }
    let poses = Table::read(path)?.joint_values(dof)?;
    Ok(Some(match a.prior_kind {
        PriorKind::Nearest => {
            if poses.is_empty() {
                return Err(CliError::input(format!("{name}: no reference poses (rows)")));
            }
            Prior::Nearest(PosePrior::nearest(poses, a.prior_weight))
        }
        PriorKind::Gaussian => {
            if poses.len() < 2 {
                return Err(CliError::input(format!(
                    "{name}: a gaussian prior needs at least 2 reference poses (rows) to fit a covariance, got {}",
                    poses.len()
                )));
            }
            Prior::Gaussian(
                GaussianPrior::from_samples(&poses, a.prior_weight, 1e-6)
                    .map_err(|e| CliError::input(format!("{name}: {e}")))?,
            )
        }
    }))
}

/// ε of the tracking regulariser (eq. 23) with `--init previous`: the tracker's documented
/// choice (docs/design.md, "Tracking"), small enough that the regularised minimum lies within
/// the goal tolerance.
const TRACKING_SMOOTHING: f64 = 1e-6;

/// `kinetik solve`.
pub fn solve(a: &SolveArgs) -> Result<(), CliError> {
    let kind: SolverKind = a.solver.parse()?;
    for (name, v) in [("--pos-tol", a.pos_tol), ("--rot-tol", a.rot_tol)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(CliError::input(format!("{name} must be a finite number ≥ 0, got {v}")));
        }
    }
    if a.max_iters == 0 {
        return Err(CliError::input("--max-iters must be ≥ 1"));
    }
    if a.threads == 0 {
        return Err(CliError::input("--threads must be ≥ 1"));
    }
    let loaded = source::load(&a.rig, true)?;
    let goal_weights = weights(&a.weight, &loaded)?;
    let prior = prior(a, loaded.rig.dof())?;
    let table = Table::read(&a.targets)?;
    // Per tip, every row's frame; then per row, every tip's frame.
    let per_tip: Vec<Vec<Isometry3<f64>>> = (0..loaded.tips.len())
        .map(|i| table.frames(&loaded.prefix(i), a.goal == GoalArg::Pose))
        .collect::<Result<_, _>>()?;
    let targets: Vec<Vec<Isometry3<f64>>> = (0..table.len()).map(|r| per_tip.iter().map(|t| t[r]).collect()).collect();
    let tips: Vec<kinetik::LinkId> = loaded.tips.iter().map(|(_, l)| *l).collect();
    let rig = loaded.rig.clone();
    if targets.is_empty() {
        return Err(CliError::input(format!("{}: no target rows", a.targets.display())));
    }
    let start = init(&a.init, &rig, targets.len())?;
    if matches!(start, Init::Previous(_)) && a.threads > 1 {
        return Err(CliError::input("--init previous warm-starts each row from the one before: use --threads 1"));
    }
    let time_budget = match a.time_budget {
        None => None,
        Some(ms) if ms.is_finite() && ms > 0.0 && ms <= 1e12 => Some(std::time::Duration::from_secs_f64(ms / 1000.0)),
        Some(ms) => {
            return Err(CliError::input(format!(
                "--time-budget must be a finite number of milliseconds > 0, got {ms}"
            )));
        }
    };
    let tracking = matches!(start, Init::Previous(_));
    let restarts = RestartOptions {
        max_restarts: a.restarts,
        seed: a.seed,
        position_tolerance: a.pos_tol,
        rotation_tolerance: a.rot_tol,
        // Tracking retries near the previous row's solution first, so a frame that misses its
        // warm solve does not jump to another branch.
        order: if tracking { RestartOrder::Near } else { RestartOrder::Uniform },
        ..Default::default()
    };
    // The library's defaults for this kind (a goal tolerance a tenth of the success
    // tolerances), with the caps given here.
    let config = SolverConfig {
        options: Some(SolverOptions { max_iterations: a.max_iters, time_budget, ..kind.options_for(&restarts) }),
        restarts,
    };
    let goal = |tip: kinetik::LinkId, t: &Isometry3<f64>| match a.goal {
        GoalArg::Pose => Goal::pose(tip, *t),
        GoalArg::Position => Goal::position(tip, Point3::from(t.translation.vector)),
    };
    // Each thread's own problem, solver and report (built once per thread).
    let make_state = || -> Result<State, CliError> {
        let mut p = Problem::new(rig.clone());
        let mut ids = Vec::with_capacity(tips.len());
        for (g, (tip, w)) in tips.iter().zip(&goal_weights).enumerate() {
            ids.push(p.add_goal(goal(*tip, &targets[0][g]).with_weight(*w))?);
        }
        match &prior {
            Some(Prior::Nearest(pp)) => {
                p.add_term(pp.clone())?;
            }
            Some(Prior::Gaussian(gp)) => {
                p.add_term(gp.clone())?;
            }
            None => {}
        }
        // Tracking: eq. 23's ε‖θ − θ_old‖², θ_old the previous row's solution, so that a
        // redundant rig does not drift through its null space from frame to frame.
        let smooth = if tracking {
            Some(p.add_term(Regularization::toward(rig.zero_pose(), TRACKING_SMOOTHING))?)
        } else {
            None
        };
        Ok((p, ids, smooth, kind.build(&config)?, SolveReport::default()))
    };
    make_state()?; // configuration errors surface before any work
    let n = rig.dof();
    let solve_row = |state: &mut Result<State, CliError>, i: usize, q0: &[f64]| -> Result<Row, CliError> {
        let (p, ids, smooth, s, report) = state.as_mut().map_err(|e| e.clone())?;
        for (g, id) in ids.iter().enumerate() {
            p.set_goal_target(*id, targets[i][g])?;
        }
        check_q(p.rig(), q0)?;
        if let Some(id) = smooth {
            p.set_regularization_reference(*id, q0)?;
        }
        let t0 = Instant::now();
        s.solve_into(p, q0, report)?;
        let solve_ns = t0.elapsed().as_nanos();
        let goal_errs: Vec<(f64, f64)> = report
            .goal_errors
            .iter()
            .map(|e| (e.position, if a.goal == GoalArg::Pose { e.rotation } else { 0.0 }))
            .collect();
        let pos_err = goal_errs.iter().map(|e| e.0).fold(0.0, f64::max);
        let rot_err = goal_errs.iter().map(|e| e.1).fold(0.0, f64::max);
        let success =
            goal_errs.iter().all(|&(p, r)| p <= a.pos_tol && r <= a.rot_tol) && p.bounds().contains(&report.q, 0.0);
        Ok(Row {
            success,
            pos_err,
            rot_err,
            goal_errs,
            iterations: report.iterations,
            solve_ns,
            max_dq: None,
            q: report.q.clone(),
        })
    };
    let rows: Vec<Row> = match start {
        Init::Previous(mut q) => {
            let mut st = make_state();
            let mut out = Vec::with_capacity(targets.len());
            for i in 0..targets.len() {
                let mut r = solve_row(&mut st, i, &q)?;
                r.max_dq = Some(r.q.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max));
                q.clone_from(&r.q);
                out.push(r);
            }
            out
        }
        Init::Fixed(q0) => run_batch(&targets, a.threads, make_state, |st, i| solve_row(st, i, &q0))?,
        Init::PerRow(qs) => run_batch(&targets, a.threads, make_state, |st, i| solve_row(st, i, &qs[i]))?,
    };
    let mut header: Vec<String> =
        ["row", "success", "pos_err", "rot_err", "iterations", "solve_ns"].map(String::from).to_vec();
    let multi = loaded.tips.len() > 1;
    if tracking {
        header.push("max_dq".into());
    }
    if multi {
        for (name, _) in &loaded.tips {
            header.extend([format!("{name}.pos_err"), format!("{name}.rot_err")]);
        }
    }
    header.extend(q_names(n));
    let out_rows: Vec<Vec<String>> = rows
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut v = vec![
                i.to_string(),
                u8::from(r.success).to_string(),
                num(r.pos_err),
                num(r.rot_err),
                r.iterations.to_string(),
                r.solve_ns.to_string(),
            ];
            if let Some(d) = r.max_dq {
                v.push(num(d));
            }
            if multi {
                v.extend(r.goal_errs.iter().flat_map(|&(p, r)| [num(p), num(r)]));
            }
            v.extend(r.q.iter().map(|x| num(*x)));
            v
        })
        .collect();
    write_atomic(&a.out, &header, &out_rows)?;
    let times: Vec<f64> = rows.iter().map(|r| r.solve_ns as f64 / 1000.0).collect();
    let s = crate::compare::Stats::of(&times);
    let ok = rows.iter().filter(|r| r.success).count();
    println!(
        "{} targets, solver {}: success {:.2}%, median {:.1} µs, p95 {:.1} µs, mean {:.1} µs",
        rows.len(),
        kind,
        100.0 * ok as f64 / rows.len() as f64,
        s.median,
        s.p95,
        s.mean
    );
    Ok(())
}

fn run_batch<T: Sync, S>(
    targets: &[T],
    threads: usize,
    init: impl Fn() -> S + Sync,
    f: impl Fn(&mut S, usize) -> Result<Row, CliError> + Sync,
) -> Result<Vec<Row>, CliError> {
    kinetik::batch::map_chunks(targets, threads, init, |s, i, _| f(s, i)).into_iter().collect()
}
