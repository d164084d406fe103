//! `kinetik fk` and `kinetik solve`.

use std::path::Path;
use std::time::Instant;

use kinetik::kinematics::{Kinematics, check_q};
use kinetik::nalgebra::{Isometry3, Point3};
use kinetik::{
    GaussianPrior, Goal, GoalId, PosePrior, Problem, Regularization, RestartOptions, RestartOrder, SolveReport, Solver,
    SolverConfig, SolverKind, SolverOptions, TermId,
};

use kinetik::kinetik_core::numeric::max_or_nan;

use crate::csvio::{CsvStream, Table, num};
use crate::output::{self, CsvOut, Input};
use crate::source::Loaded;
use crate::{CliError, DistanceArgs, GoalArg, PriorKind, RigArgs, SolveArgs, collide, source};

/// The pose columns of one tip.
const POSE_COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];

fn q_names(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("q{i}")).collect()
}

/// Rows per chunk of a streamed run: enough to keep both threads busy, few enough that memory
/// stays a few megabytes whatever the file's length.
pub const CHUNK_ROWS: usize = 4096;

/// `kinetik fk`: streamed, a chunk of rows at a time.
pub fn fk(args: &RigArgs, configs: &Path, out: &Path) -> Result<(), CliError> {
    let mut inputs = vec![Input { flag: "--configs", path: configs }];
    if let Some(u) = &args.urdf {
        inputs.push(Input { flag: "--urdf", path: u });
    }
    output::check("--out", out, &inputs)?;
    one_stdin(&inputs)?;
    let loaded = source::load(args, true)?;
    let rig = &loaded.rig;
    let mut stream = CsvStream::open(configs)?;
    stream.header_table().joint_values(rig.dof())?; // the columns, before any work
    let header: Vec<String> = (0..loaded.tips.len())
        .flat_map(|i| {
            let p = loaded.prefix(i);
            POSE_COLUMNS.map(move |c| format!("{p}{c}"))
        })
        .collect();
    let mut w = CsvOut::create("--out", out, &inputs, &header)?;
    let mut row = Vec::with_capacity(7 * loaded.tips.len());
    each_config(&mut stream, rig, |k| {
        row.clear();
        for (_, tip) in &loaded.tips {
            let x = k.frame(*tip);
            let (t, r) = (x.translation.vector, x.rotation.quaternion());
            for v in [t.x, t.y, t.z, r.w, r.i, r.j, r.k] {
                row.push(finite(v)?);
            }
        }
        w.row(&row)
    })?;
    w.finish()
}

/// FK of every configuration row of `stream` (columns q0..), streamed a chunk at a time, then
/// `f` on its frames; a bad row is an error naming its file and line.
fn each_config(
    stream: &mut CsvStream,
    rig: &kinetik::Rig,
    mut f: impl FnMut(&Kinematics) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let mut k = Kinematics::new(rig);
    loop {
        let table = stream.next_table(CHUNK_ROWS)?;
        if table.len() == 0 {
            return Ok(());
        }
        for (r, q) in table.joint_values(rig.dof())?.iter().enumerate() {
            k.update(rig, q).map_err(|e| CliError::input(format!("{}:{}: {e}", table.path(), table.line(r))))?;
            f(&k)?;
        }
    }
}

/// `kinetik distance`: the smallest clearance of kinetik's geometry and its pair, per
/// configuration, streamed.
pub fn distance(a: &DistanceArgs) -> Result<(), CliError> {
    let mut inputs = vec![Input { flag: "--configs", path: &a.configs }];
    if let Some(u) = &a.rig.urdf {
        inputs.push(Input { flag: "--urdf", path: u });
    }
    for (flag, path) in a.collision.inputs() {
        inputs.push(Input { flag, path });
    }
    output::check("--out", &a.out, &inputs)?;
    one_stdin(&inputs)?;
    if !a.collision.enabled() {
        return Err(CliError::input("distance needs --obstacles FILE.csv or --self-collision"));
    }
    let loaded = source::load(&a.rig, false)?;
    let model = collide::model(&a.collision, &a.rig, &loaded)?.expect("enabled");
    let rig = &loaded.rig;
    let mut stream = CsvStream::open(&a.configs)?;
    stream.header_table().joint_values(rig.dof())?;
    let header: Vec<String> = ["min_dist", "link_a", "link_b"].map(String::from).to_vec();
    let mut w = CsvOut::create("--out", &a.out, &inputs, &header)?;
    each_config(&mut stream, rig, |k| {
        let (d, pair) = model.clearance(k).expect("the model has pairs");
        let (la, lb) = model.pair_names(pair);
        w.row(&[finite(d)?, la.to_owned(), lb.to_owned()])
    })?;
    w.finish()
}

/// At most one input may be `-` (standard input can be read once).
fn one_stdin(inputs: &[Input<'_>]) -> Result<(), CliError> {
    let flags: Vec<&str> = inputs.iter().filter(|i| output::is_stdio(i.path)).map(|i| i.flag).collect();
    if flags.len() > 1 {
        return Err(CliError::input(format!(
            "{} all read `-`: standard input can be given to one of them",
            flags.join(", ")
        )));
    }
    Ok(())
}

/// `v` as written, or an error if it is not finite: no NaN or inf reaches an output file (the
/// input ranges make this unreachable; the check keeps it so).
fn finite(v: f64) -> Result<String, CliError> {
    if v.is_finite() {
        Ok(num(v))
    } else {
        Err(CliError::internal(format!("a result is not finite ({v}); this is a bug, please report it")))
    }
}

/// The initial guesses for the target rows.
enum Init {
    /// One guess for every row: zero, mid, or a file of one row.
    Fixed(Vec<f64>),
    /// A file of one row per target, read in step with the targets.
    PerRow(Box<InitRows>),
    /// The previous row's solution (the first row starts from the zero pose).
    Previous(Vec<f64>),
    /// The solutions of the nearest earlier targets of the row's block, then this start (the
    /// zero pose).
    Nearest(Vec<f64>),
}

/// A `--init` file of one row per target, streamed in step with the targets.
struct InitRows {
    stream: CsvStream,
    /// Rows read ahead: (line, θ).
    ahead: std::collections::VecDeque<(u64, Vec<f64>)>,
    dof: usize,
    /// Rows handed out so far.
    used: usize,
}

impl InitRows {
    fn fill(&mut self, want: usize) -> Result<(), CliError> {
        while self.ahead.len() < want {
            let t = self.stream.next_table(CHUNK_ROWS)?;
            if t.len() == 0 {
                break;
            }
            let qs = t.joint_values(self.dof)?;
            self.ahead.extend(qs.into_iter().enumerate().map(|(r, q)| (t.line(r), q)));
        }
        Ok(())
    }

    /// The guesses of the next `n` target rows (`targets` names the targets file).
    fn take(&mut self, n: usize, targets: &str) -> Result<Vec<(u64, Vec<f64>)>, CliError> {
        self.fill(n)?;
        if self.ahead.len() < n {
            return Err(CliError::input(format!(
                "{}: has {} rows, fewer than {targets}; need 1 row, or one per target",
                self.stream.header_table().path(),
                self.used + self.ahead.len()
            )));
        }
        self.used += n;
        Ok(self.ahead.drain(..n).collect())
    }

    /// After the last target row: the file must have no more rows.
    fn end(&mut self, targets: &str) -> Result<(), CliError> {
        self.fill(1)?;
        if self.ahead.is_empty() {
            return Ok(());
        }
        Err(CliError::input(format!(
            "{}: has more rows than the {} of {targets}; need 1 row, or one per target",
            self.stream.header_table().path(),
            self.used
        )))
    }
}

fn init(spec: &str, rig: &kinetik::Rig) -> Result<Init, CliError> {
    Ok(match spec {
        "zero" => Init::Fixed(rig.zero_pose()),
        "mid" => Init::Fixed(rig.mid_pose()),
        "previous" => Init::Previous(rig.zero_pose()),
        "nearest" => Init::Nearest(rig.zero_pose()),
        file => {
            let stream = CsvStream::open(Path::new(file))?;
            let mut rows = InitRows { stream, ahead: Default::default(), dof: rig.dof(), used: 0 };
            rows.fill(2)?;
            match rows.ahead.len() {
                0 => return Err(CliError::input(format!("{file}: has no rows; need 1, or one per target"))),
                1 => Init::Fixed(rows.ahead.pop_front().expect("one row").1),
                _ => Init::PerRow(Box::new(rows)),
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
    /// With collision checking: the smallest clearance (m).
    min_dist: Option<f64>,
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

// Tracking (`--init previous`) uses the library's tracking defaults: eq. 23 with
// TRACKING_SMOOTHING and the pull TRACKING_REST_PULL towards the middle of the limits.
use kinetik::{TRACKING_REST_PULL, TRACKING_SMOOTHING};

/// `kinetik solve`: streamed, [`CHUNK_ROWS`] targets at a time (read, solved on the threads,
/// written in order), so that memory does not grow with the number of rows; the output file
/// appears only when every row is written.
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
    let mut inputs = vec![Input { flag: "--targets", path: &a.targets }];
    if let Some(u) = &a.rig.urdf {
        inputs.push(Input { flag: "--urdf", path: u });
    }
    if let Some(p) = &a.prior {
        inputs.push(Input { flag: "--prior", path: p });
    }
    if !matches!(a.init.as_str(), "zero" | "mid" | "previous" | "nearest") {
        inputs.push(Input { flag: "--init", path: Path::new(&a.init) });
    }
    for (flag, path) in a.collision.inputs() {
        inputs.push(Input { flag, path });
    }
    output::check("--out", &a.out, &inputs)?;
    one_stdin(&inputs)?;
    let loaded = source::load(&a.rig, true)?;
    let collision = collide::model(&a.collision, &a.rig, &loaded)?;
    let goal_weights = weights(&a.weight, &loaded)?;
    let prior = prior(a, loaded.rig.dof())?;
    let mut stream = CsvStream::open(&a.targets)?;
    let targets_name = a.targets.display().to_string();
    let with_rotation = a.goal == GoalArg::Pose;
    for i in 0..loaded.tips.len() {
        stream.header_table().frames(&loaded.prefix(i), with_rotation)?; // the columns, before any work
    }
    let tips: Vec<kinetik::LinkId> = loaded.tips.iter().map(|(_, l)| *l).collect();
    let rig = loaded.rig.clone();
    let mut start = init(&a.init, &rig)?;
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
        max_restarts: a.restarts.unwrap_or_else(|| kinetik::default_max_restarts(collision.is_some())),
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
        // The output has no initial cost: not computing it saves a clearance search per solve.
        options: Some(SolverOptions {
            max_iterations: a.max_iters,
            time_budget,
            record_initial_cost: false,
            ..kind.options_for(&restarts)
        }),
        restarts,
    };
    let goal = |tip: kinetik::LinkId, t: &Isometry3<f64>| match a.goal {
        GoalArg::Pose => Goal::pose(tip, *t),
        GoalArg::Position => Goal::position(tip, Point3::from(t.translation.vector)),
    };
    // Each thread's own problem, solver and report (built once per thread and chunk).
    let make_state_with = |config: &SolverConfig| -> Result<State, CliError> {
        let mut p = Problem::new(rig.clone());
        let mut ids = Vec::with_capacity(tips.len());
        for (tip, w) in tips.iter().zip(&goal_weights) {
            ids.push(p.add_goal(goal(*tip, &Isometry3::identity()).with_weight(*w))?);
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
        if let Some(m) = &collision {
            p.add_term(collide::term(m, &a.collision)?)?;
        }
        let smooth = if tracking {
            p.add_term(Regularization::toward(rig.mid_pose(), TRACKING_REST_PULL))?;
            Some(p.add_term(Regularization::toward(rig.zero_pose(), TRACKING_SMOOTHING))?)
        } else {
            None
        };
        Ok((p, ids, smooth, kind.build(config)?, SolveReport::default()))
    };
    let make_state = || make_state_with(&config);
    make_state()?; // configuration errors surface before any work
    let n = rig.dof();
    let multi = loaded.tips.len() > 1;
    let mut header: Vec<String> =
        ["row", "success", "pos_err", "rot_err", "iterations", "solve_ns"].map(String::from).to_vec();
    if tracking {
        header.push("max_dq".into());
    }
    if multi {
        for (name, _) in &loaded.tips {
            header.extend([format!("{name}.pos_err"), format!("{name}.rot_err")]);
        }
    }
    if collision.is_some() {
        header.push("min_dist".into());
    }
    header.extend(q_names(n));
    let mut out = CsvOut::create("--out", &a.out, &inputs, &header)?;

    // One row's solve. `q0` was checked against the rig by the caller, with its file and line.
    let solve_row = |state: &mut Result<State, CliError>,
                     target: &[Isometry3<f64>],
                     q0: &[f64],
                     reference: &[f64],
                     guesses: &[&[f64]]|
     -> Result<Row, CliError> {
        let (p, ids, smooth, s, report) = state.as_mut().map_err(|e| e.clone())?;
        for (id, t) in ids.iter().zip(target) {
            p.set_goal_target(*id, *t)?;
        }
        if let Some(id) = smooth {
            p.set_regularization_reference(*id, reference)?;
        }
        let t0 = Instant::now();
        s.solve_with_guesses(p, guesses, q0, report)?;
        let solve_ns = t0.elapsed().as_nanos();
        let goal_errs: Vec<(f64, f64)> = report
            .goal_errors
            .iter()
            .map(|e| (e.position, if a.goal == GoalArg::Pose { e.rotation } else { 0.0 }))
            .collect();
        // NaN-keeping maxima: a NaN must reach the finiteness check, not vanish in a fold.
        let pos_err = max_or_nan(goal_errs.iter().map(|e| e.0));
        let rot_err = max_or_nan(goal_errs.iter().map(|e| e.1));
        // Success: the goals met, the limits held, and no overlap of kinetik's geometry.
        let success = goal_errs.iter().all(|&(p, r)| p <= a.pos_tol && r <= a.rot_tol)
            && p.bounds().contains(&report.q, 0.0)
            && report.constraints_hold();
        let min_dist = report.constraint.map(|c| c.value);
        Ok(Row {
            success,
            pos_err,
            rot_err,
            goal_errs,
            iterations: report.iterations,
            solve_ns,
            max_dq: None,
            min_dist,
            q: report.q.clone(),
        })
    };
    // A start from a file, checked with its location.
    let checked = |file: &str, line: u64, q: &[f64]| -> Result<(), CliError> {
        check_q(&rig, q).map_err(|e| CliError::input(format!("{file}:{line}: {e}")))
    };
    let (mut times, mut solved, mut index) = (Vec::new(), 0usize, 0usize);
    let mut st = make_state();
    let mut ticker = crate::progress::Ticker::new("rows", None);
    // Tracking: the pose before the last row's solution, and the predicted start.
    let (mut older, mut predicted): (Option<Vec<f64>>, Vec<f64>) = (None, Vec::new());
    // A track's first row is solved cold, and is where a jump is expected anyway: it runs past
    // the goal tolerance until the whole cost settles, so that the rest pull and eq. 23 do not
    // move the posture over the next frames instead (docs/benchmarks.md, "Tracking").
    let mut first = tracking.then(|| {
        let mut c = config.clone();
        if let Some(o) = c.options.as_mut() {
            o.goal_tolerance = None;
        }
        make_state_with(&c)
    });
    loop {
        let table = stream.next_table(CHUNK_ROWS)?;
        if table.len() == 0 {
            break;
        }
        // Per tip, every row's frame; then per row, every tip's frame.
        let per_tip: Vec<Vec<Isometry3<f64>>> =
            (0..loaded.tips.len()).map(|i| table.frames(&loaded.prefix(i), with_rotation)).collect::<Result<_, _>>()?;
        let targets: Vec<Vec<Isometry3<f64>>> =
            (0..table.len()).map(|r| per_tip.iter().map(|t| t[r]).collect()).collect();
        let rows: Vec<Row> = match &mut start {
            Init::Previous(q) => {
                let mut rows = Vec::with_capacity(targets.len());
                for t in &targets {
                    let state = match first.as_mut() {
                        Some(f) => f,
                        None => &mut st,
                    };
                    // From the start the last two rows predict, as `Tracker::step`; eq. 23's
                    // reference is the last row's solution.
                    match &older {
                        Some(o) => kinetik::predicted_start(q, o, &mut predicted),
                        None => predicted.clone_from(q),
                    }
                    let mut r = solve_row(state, t, &predicted, q, &[])?;
                    first = None;
                    r.max_dq = Some(max_or_nan(r.q.iter().zip(q.iter()).map(|(a, b)| (a - b).abs())));
                    older = Some(std::mem::replace(q, r.q.clone()));
                    rows.push(r);
                }
                rows
            }
            Init::Fixed(q0) => {
                checked(&a.init, 1, q0)?;
                run_batch(&targets, a.threads, make_state, |st, i| solve_row(st, &targets[i], q0, q0, &[]))?
            }
            Init::Nearest(q0) => kinetik::nearest::map_nearest(
                &targets,
                n,
                a.goal == GoalArg::Pose,
                a.threads,
                make_state,
                |st, i, guess| {
                    let mut r = solve_row(st, &targets[i], q0, q0, guess.starts())?;
                    r.solve_ns += guess.search.as_nanos(); // the search is part of the solve
                    Ok::<_, CliError>(r)
                },
                |r: &Row| r.success.then_some(r.q.as_slice()),
            )?,
            Init::PerRow(file) => {
                let qs = file.take(targets.len(), &targets_name)?;
                for (line, q) in &qs {
                    checked(&a.init, *line, q)?;
                }
                run_batch(&targets, a.threads, make_state, |st, i| solve_row(st, &targets[i], &qs[i].1, &qs[i].1, &[]))?
            }
        };
        for r in &rows {
            let mut v = vec![
                index.to_string(),
                u8::from(r.success).to_string(),
                finite(r.pos_err)?,
                finite(r.rot_err)?,
                r.iterations.to_string(),
                r.solve_ns.to_string(),
            ];
            if let Some(d) = r.max_dq {
                v.push(finite(d)?);
            }
            if multi {
                for &(p, r) in &r.goal_errs {
                    v.extend([finite(p)?, finite(r)?]);
                }
            }
            if collision.is_some() {
                let d =
                    r.min_dist.ok_or_else(|| CliError::internal("a solve with collision checking had no clearance"))?;
                v.push(finite(d)?);
            }
            for x in &r.q {
                v.push(finite(*x)?);
            }
            out.row(&v)?;
            ticker.add(1);
            times.push(r.solve_ns as f64 / 1000.0);
            solved += usize::from(r.success);
            index += 1;
        }
    }
    if index == 0 {
        return Err(CliError::input(format!("{targets_name}: no target rows")));
    }
    if let Init::PerRow(file) = &mut start {
        file.end(&targets_name)?;
    }
    out.finish()?;
    let s = crate::compare::Stats::of(&times);
    let summary = format!(
        "{} targets, solver {}: success {:.2}%, median {:.1} µs, p95 {:.1} µs, mean {:.1} µs",
        index,
        kind,
        100.0 * solved as f64 / index as f64,
        s.median,
        s.p95,
        s.mean
    );
    // With `--out -` the rows are on stdout: the summary goes to stderr.
    if output::is_stdio(&a.out) {
        eprintln!("{summary}");
    } else {
        crate::say!("{summary}");
    }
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
