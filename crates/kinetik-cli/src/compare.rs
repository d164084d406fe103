//! `kinetik compare`: every compiled-in solver on the same seeded, reachable targets of the
//! built-in rigs (or one URDF chain); a table of success and timing, and convergence plots.

use std::path::Path;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use kinetik::kinematics::Kinematics;
use kinetik::nalgebra::{Isometry3, Point3};
use kinetik::sampling::{SplitMix64, sample_within};
use kinetik::{
    Goal, GoalId, LinkId, Problem, RestartOptions, Rig, SolveReport, SolverConfig, SolverKind, SolverOptions, rigs,
};
use plotters::prelude::*;

use std::io::Write;

use crate::output::{self, Input};
use crate::{CliError, CompareArgs, source};

/// Median, 95th percentile and mean of a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    /// Median.
    pub median: f64,
    /// 95th percentile (nearest rank).
    pub p95: f64,
    /// Mean.
    pub mean: f64,
}

impl Stats {
    /// Statistics of `v` (all NaN for an empty sample).
    pub fn of(v: &[f64]) -> Stats {
        if v.is_empty() {
            return Stats { median: f64::NAN, p95: f64::NAN, mean: f64::NAN };
        }
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let rank = |p: f64| s[((p * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1];
        let median = if s.len() % 2 == 1 { s[s.len() / 2] } else { 0.5 * (s[s.len() / 2 - 1] + s[s.len() / 2]) };
        Stats { median, p95: rank(0.95), mean: s.iter().sum::<f64>() / s.len() as f64 }
    }
}

/// One rig's comparison problem: goals on one or several links, and target sets for them.
struct Case {
    name: String,
    rig: Rig,
    /// Collision checking: the model, and the clearance term's margin.
    collision: Option<(std::sync::Arc<kinetik::collision::CollisionModel>, crate::collide::CollisionArgs)>,
    /// (link, whether the goal is a full pose).
    goals: Vec<(LinkId, bool)>,
    /// Per target: one frame per goal.
    targets: Vec<Vec<Isometry3<f64>>>,
}

impl Case {
    fn new(name: String, rig: Rig, goals: Vec<(LinkId, bool)>, count: usize, seed: u64) -> Case {
        Self::with_collision(name, rig, goals, count, seed, None)
    }

    /// With collision checking, targets come from configurations at least the margin clear of
    /// kinetik's geometry (so each has a solution that succeeds), drawn from the same sequence.
    fn with_collision(
        name: String,
        rig: Rig,
        goals: Vec<(LinkId, bool)>,
        count: usize,
        seed: u64,
        collision: Option<(std::sync::Arc<kinetik::collision::CollisionModel>, crate::collide::CollisionArgs)>,
    ) -> Case {
        let p = Problem::new(rig.clone());
        let mut rng = SplitMix64::new(seed);
        let mut q = vec![0.0; rig.dof()];
        let mut k = Kinematics::new(&rig);
        let mut targets = Vec::with_capacity(count);
        while targets.len() < count {
            sample_within(p.bounds(), &mut rng, &mut q);
            k.update_unchecked(&rig, &q);
            if let Some((m, a)) = &collision
                && m.clearance(&k).is_none_or(|(d, _)| d.is_nan() || d < a.margin)
            {
                continue;
            }
            targets.push(goals.iter().map(|(l, _)| *k.frame(*l)).collect());
        }
        Case { name, rig, collision, goals, targets }
    }

    fn problem(&self) -> Result<(Problem, Vec<GoalId>), CliError> {
        let mut p = Problem::new(self.rig.clone());
        let mut ids = Vec::new();
        for (i, (l, pose)) in self.goals.iter().enumerate() {
            let t = self.targets.first().map_or(Isometry3::identity(), |t| t[i]);
            let g = if *pose { Goal::pose(*l, t) } else { Goal::position(*l, Point3::from(t.translation.vector)) };
            ids.push(p.add_goal(g)?);
        }
        if let Some((m, a)) = &self.collision {
            p.add_term(crate::collide::term(m, a)?)?;
        }
        Ok((p, ids))
    }

    fn describe(&self) -> String {
        let kind = if self.goals.iter().all(|g| g.1) { "pose" } else { "position" };
        format!("{} {kind} goal{}", self.goals.len(), if self.goals.len() == 1 { "" } else { "s" })
    }
}

fn cases(args: &CompareArgs) -> Result<Vec<Case>, CliError> {
    let one = |name: &str| -> Result<Case, CliError> {
        let rig = source::builtin(name)?;
        let goals = if name == "humanoid" {
            rigs::HUMANOID_EFFECTORS[..4]
                .iter()
                .map(|n| rig.link_id(n).map(|l| (l, false)))
                .collect::<Result<_, _>>()?
        } else {
            vec![(rig.link_id(rigs::TIP)?, true)]
        };
        Ok(Case::new(name.to_owned(), rig, goals, args.count, args.seed))
    };
    if let Some(path) = &args.urdf {
        let rig_args =
            crate::RigArgs { urdf: Some(path.clone()), tip: args.tip.iter().cloned().collect(), base: None, rig: None };
        let loaded = source::load(&rig_args, true)?;
        let tip = loaded.tips[0].1;
        let name = path.file_stem().map_or("urdf".into(), |s| s.to_string_lossy().into_owned());
        let collision =
            crate::collide::model(&args.collision, &rig_args, &loaded)?.map(|m| (m, args.collision.clone()));
        return Ok(vec![Case::with_collision(name, loaded.rig, vec![(tip, true)], args.count, args.seed, collision)]);
    }
    match &args.rig {
        Some(name) => Ok(vec![one(name)?]),
        None => rigs::BUILTIN_NAMES.iter().map(|n| one(n)).collect(),
    }
}

/// One solver's results on one case.
struct Outcome {
    solver: SolverKind,
    success: f64,
    micros: Stats,
    iterations: f64,
    evaluations: f64,
    /// Median cost after each iteration (index 0: the start), for the plot, with the 10th and
    /// 90th percentiles over the plotted targets.
    curve: Vec<f64>,
    p10: Vec<f64>,
    p90: Vec<f64>,
    /// Time of every solve that met the tolerances (µs), sorted: the performance profile.
    solved_micros: Vec<f64>,
    /// Targets solved in all (the profile's denominator).
    targets: usize,
    /// Targets in the convergence plot.
    plotted: usize,
}

/// Targets whose histories go into the convergence plot.
const PLOT_TARGETS: usize = 50;

/// The most targets per rig `compare` takes (its tables hold every solve's time).
const MAX_TARGETS: usize = 1_000_000;

/// `kinetik compare`.
pub fn compare(args: &CompareArgs) -> Result<(), CliError> {
    if let Some(t) = &args.targets {
        return Err(CliError::input(format!(
            "compare takes --count N, the number of targets per rig (--targets {t}: in solve, --targets names a CSV file)"
        )));
    }
    if args.count == 0 || args.count > MAX_TARGETS {
        return Err(CliError::input(format!("--count must be between 1 and {MAX_TARGETS}, got {}", args.count)));
    }
    let kinds: Vec<SolverKind> = if args.solvers.is_empty() {
        SolverKind::available().collect()
    } else {
        args.solvers.iter().map(|s| s.parse::<SolverKind>()).collect::<Result<_, _>>()?
    };
    for k in &kinds {
        if !k.is_available() {
            return Err(kinetik::Error::NotCompiled { name: k.name(), feature: k.feature() }.into());
        }
    }
    if args.collision.enabled() && args.urdf.is_none() {
        return Err(CliError::input(
            "collision checking in compare needs --urdf FILE --tip LINK (built-in rigs have no geometry)",
        ));
    }
    let cases = cases(args)?;
    // The outputs, checked before the work: the folder, and no plot file that is an input.
    std::fs::create_dir_all(&args.plot)
        .map_err(|e| CliError::input(format!("{}: cannot create the plot folder: {e}", args.plot.display())))?;
    let inputs: Vec<Input<'_>> = args.urdf.iter().map(|p| Input { flag: "--urdf", path: p }).collect();
    for case in &cases {
        for ext in ["svg", "png"] {
            output::check("--plot", &args.plot.join(format!("{}.{ext}", case.name)), &inputs)?;
        }
    }
    let max_restarts = args.restarts.unwrap_or_else(|| kinetik::default_max_restarts(args.collision.enabled()));
    let restarts = RestartOptions { max_restarts, ..Default::default() };
    let total = cases.len() * kinds.len() * (args.count + args.count.min(PLOT_TARGETS));
    let progress = Progress::new(total as u64);
    let mut all = Vec::new();
    for case in &cases {
        let mut outcomes = Vec::new();
        for &kind in &kinds {
            outcomes.push(run_one(case, kind, &restarts, &progress)?);
        }
        all.push((case, outcomes));
    }
    progress.finish();
    crate::say!(
        "{} targets per rig (seed {}), from the zero pose, library defaults, {} restarts; success: errors < 1e-4 m and 1e-3 rad, within limits{}",
        args.count,
        args.seed,
        max_restarts,
        if args.collision.enabled() { ", no overlap (margin-clear targets)" } else { "" }
    );
    crate::say!(
        "{:<10} {:<20} {:<20} {:>9} {:>11} {:>11} {:>11} {:>10} {:>10}",
        "rig",
        "goals",
        "solver",
        "success",
        "median µs",
        "p95 µs",
        "mean µs",
        "iters",
        "evals"
    );
    for (case, outcomes) in &all {
        for o in outcomes {
            crate::say!(
                "{:<10} {:<20} {:<20} {:>8.2}% {:>11.1} {:>11.1} {:>11.1} {:>10.1} {:>10.1}",
                case.name,
                case.describe(),
                o.solver.name(),
                100.0 * o.success,
                o.micros.median,
                o.micros.p95,
                o.micros.mean,
                o.iterations,
                o.evaluations
            );
        }
    }
    for (case, outcomes) in &all {
        plot(&args.plot, case, outcomes, &inputs)?;
    }
    crate::say!("plots (convergence, performance profile): {}", args.plot.join("<rig>.{svg,png}").display());
    Ok(())
}

fn run_one(case: &Case, kind: SolverKind, restarts: &RestartOptions, progress: &Progress) -> Result<Outcome, CliError> {
    let (mut problem, ids) = case.problem()?;
    let q0 = case.rig.zero_pose();
    // The library's defaults (`options: None`), as a user gets them.
    let mut config = SolverConfig { restarts: restarts.clone(), options: None };
    let base = kind.options_for(restarts);
    let mut solver = kind.build(&config)?;
    let mut report = SolveReport::default();
    let (mut times, mut ok, mut iters, mut evals) = (Vec::with_capacity(case.targets.len()), 0, 0, 0);
    let mut solved_micros = Vec::with_capacity(case.targets.len());
    for t in &case.targets {
        for (id, x) in ids.iter().zip(t) {
            problem.set_goal_target(*id, *x)?;
        }
        let t0 = Instant::now();
        solver.solve_into(&problem, &q0, &mut report)?;
        let us = t0.elapsed().as_secs_f64() * 1e6;
        times.push(us);
        let met = case.goals.iter().zip(&report.goal_errors).all(|((_, pose), e)| {
            e.position < restarts.position_tolerance && (!pose || e.rotation < restarts.rotation_tolerance)
        });
        let met = met && problem.bounds().contains(&report.q, 0.0) && report.constraints_hold();
        ok += usize::from(met);
        if met {
            solved_micros.push(us);
        }
        iters += report.iterations;
        evals += report.residual_evaluations;
        progress.inc();
    }
    // A second pass with the history on, for the convergence plot (kept out of the timings).
    config.options = Some(SolverOptions { record_history: true, ..base });
    let mut solver = kind.build(&config)?;
    let mut per_target: Vec<Vec<f64>> = Vec::new();
    for t in case.targets.iter().take(PLOT_TARGETS) {
        for (id, x) in ids.iter().zip(t) {
            problem.set_goal_target(*id, *x)?;
        }
        solver.solve_into(&problem, &q0, &mut report)?;
        let start = report.history.first().map_or(report.final_cost, |h| h.cost + h.cost_change);
        per_target.push(std::iter::once(start).chain(report.history.iter().map(|h| h.cost)).collect());
        progress.inc();
    }
    // A target that stopped holds its final cost for the later iterations.
    let len = per_target.iter().map(Vec::len).max().unwrap_or(1);
    let (mut curve, mut p10, mut p90) = (Vec::with_capacity(len), Vec::with_capacity(len), Vec::with_capacity(len));
    for k in 0..len {
        let mut v: Vec<f64> = per_target.iter().map(|c| c[k.min(c.len() - 1)]).collect();
        v.sort_by(f64::total_cmp);
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        curve.push(at(0.5));
        p10.push(at(0.1));
        p90.push(at(0.9));
    }
    solved_micros.sort_by(f64::total_cmp);
    let n = case.targets.len() as f64;
    Ok(Outcome {
        solver: kind,
        success: ok as f64 / n,
        micros: Stats::of(&times),
        iterations: iters as f64 / n,
        evaluations: evals as f64 / n,
        curve,
        p10,
        p90,
        solved_micros,
        targets: case.targets.len(),
        plotted: per_target.len(),
    })
}

/// Cost floor of the log-scale plot (a converged solve reaches 1e-30 and below).
const PLOT_FLOOR: f64 = 1e-30;

fn plot(dir: &Path, case: &Case, outcomes: &[Outcome], inputs: &[Input<'_>]) -> Result<(), CliError> {
    register_font();
    let svg_path = dir.join(format!("{}.svg", case.name));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLOT_SIZE).into_drawing_area();
        draw(&root, case, outcomes)
            .map_err(|e| CliError::input(format!("{}: cannot draw: {e}", svg_path.display())))?;
        root.present().map_err(|e| CliError::input(format!("{}: cannot draw: {e}", svg_path.display())))?;
    }
    write_bytes(&svg_path, svg.as_bytes(), inputs)?;
    // plotters encodes a PNG only into a file: a private temporary (removed on drop, and by the
    // signal handler), whose bytes then go through `output` like every other output.
    let png_path = dir.join(format!("{}.png", case.name));
    let fail = |e: &dyn std::fmt::Display| CliError::input(format!("{}: cannot write: {e}", png_path.display()));
    let tmp = tempfile::Builder::new().prefix(".kinetik-").suffix(".png").tempfile_in(dir).map_err(|e| fail(&e))?;
    output::register(tmp.path());
    let drawn = (|| -> Result<Vec<u8>, String> {
        let root = BitMapBackend::new(tmp.path(), PLOT_SIZE).into_drawing_area();
        draw(&root, case, outcomes).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
        drop(root);
        std::fs::read(tmp.path()).map_err(|e| e.to_string())
    })();
    output::unregister(tmp.path());
    write_bytes(&png_path, &drawn.map_err(|e| fail(&e))?, inputs)
}

/// Writes `bytes` to `path` through [`output::Output`]: atomic, never over an input, modes kept.
fn write_bytes(path: &Path, bytes: &[u8], inputs: &[Input<'_>]) -> Result<(), CliError> {
    let mut o = output::Output::open("--plot", path, inputs)?;
    o.write_all(bytes).map_err(|e| CliError::input(format!("{}: cannot write: {e}", path.display())))?;
    o.finish()
}

/// Width and height of a plot: two panels and the legend strip.
const PLOT_SIZE: (u32, u32) = (1320, 540);

/// A fixed colour per solver, whatever `--solvers` selects (no yellow: it is faint on white).
fn solver_color(kind: SolverKind) -> RGBColor {
    match kind.name() {
        "lm" => RGBColor(31, 119, 180),
        "gauss-newton" => RGBColor(214, 39, 40),
        "ccd" => RGBColor(44, 160, 44),
        "minpack-lm" => RGBColor(148, 103, 189),
        "argmin-gauss-newton" => RGBColor(140, 86, 75),
        _ => RGBColor(227, 119, 194),
    }
}

/// Two panels and a legend: the convergence (median cost per iteration with its 10–90 % band,
/// log iteration axis so CCD's hundreds of sweeps do not squeeze the others) and the
/// performance profile (share of all targets solved within a time per solve, log time axis:
/// the plot solver benchmarks are read by). Axis ranges follow the data.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    case: &Case,
    outcomes: &[Outcome],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let targets = outcomes.first().map_or(0, |o| o.targets);
    let plotted = outcomes.first().map_or(0, |o| o.plotted);
    let (title, body) = root.split_vertically(40);
    title.titled(
        &format!("{}: {}, {targets} targets from the zero pose (library defaults)", case.name, case.describe()),
        ("sans-serif", 20),
    )?;
    let (panels, legend) = body.split_horizontally(PLOT_SIZE.0 - 230);
    let (left, right) = panels.split_horizontally((PLOT_SIZE.0 - 230) / 2);

    // Convergence: log10 cost against log10(iteration + 1).
    let lg = |c: f64| c.max(PLOT_FLOOR).log10();
    let all = || outcomes.iter().flat_map(|o| o.p10.iter().chain(&o.p90).chain(&o.curve)).map(|c| lg(*c));
    let ymax = all().fold(f64::NEG_INFINITY, f64::max).ceil().max(-29.0) + 0.5;
    let ymin = (all().fold(f64::INFINITY, f64::min).floor() - 0.5).min(ymax - 1.0);
    let max_iter = outcomes.iter().map(|o| o.curve.len()).max().unwrap_or(2).max(2) as f64;
    let mut chart = ChartBuilder::on(&left)
        .caption(format!("convergence: median and 10–90 % of {plotted} targets"), ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d((1f64..max_iter).log_scale(), ymin..ymax)?;
    chart
        .configure_mesh()
        .x_desc("iteration + 1 (log scale)")
        .y_desc("log10 cost f = ‖r‖² (m², rad²)")
        .x_labels(8)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", 13))
        .draw()?;
    for o in outcomes {
        let c = solver_color(o.solver);
        let band: Vec<(f64, f64)> = o
            .p90
            .iter()
            .enumerate()
            .map(|(k, v)| (k as f64 + 1.0, lg(*v)))
            .chain(o.p10.iter().enumerate().rev().map(|(k, v)| (k as f64 + 1.0, lg(*v))))
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.15).filled())))?;
        chart.draw_series(LineSeries::new(
            o.curve.iter().enumerate().map(|(k, v)| (k as f64 + 1.0, lg(*v))),
            c.stroke_width(2),
        ))?;
    }

    // Performance profile: the share of all targets solved within t µs.
    let tmin = outcomes.iter().filter_map(|o| o.solved_micros.first()).fold(f64::INFINITY, |a, b| a.min(*b));
    let tmax = outcomes.iter().filter_map(|o| o.solved_micros.last()).fold(0.0f64, |a, b| a.max(*b));
    let (tmin, tmax) = if tmin.is_finite() && tmax > 0.0 { (tmin * 0.8, tmax * 1.25) } else { (1.0, 10.0) };
    let mut chart = ChartBuilder::on(&right)
        .caption("performance profile: targets solved within a time", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d((tmin..tmax).log_scale(), 0f64..100.0)?;
    chart
        .configure_mesh()
        .x_desc("time per solve, µs (log scale)")
        .y_desc("solved, % of all targets")
        .x_labels(8)
        .x_label_formatter(&|x| if *x >= 1.0 { format!("{x:.0}") } else { format!("{x:.2}") })
        .y_label_formatter(&|y| format!("{y:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", 13))
        .draw()?;
    for o in outcomes {
        let c = solver_color(o.solver);
        let n = o.targets.max(1) as f64;
        let steps = std::iter::once((tmin, 0.0)).chain(
            o.solved_micros
                .iter()
                .enumerate()
                .flat_map(|(i, t)| [(*t, 100.0 * i as f64 / n), (*t, 100.0 * (i + 1) as f64 / n)]),
        );
        let last = 100.0 * o.solved_micros.len() as f64 / n;
        chart.draw_series(LineSeries::new(steps.chain(std::iter::once((tmax, last))), c.stroke_width(2)))?;
    }

    // The legend, outside both panels: colour, solver, success.
    legend.fill(&WHITE)?;
    for (i, o) in outcomes.iter().enumerate() {
        let y = 60 + 26 * i as i32;
        let c = solver_color(o.solver);
        legend.draw(&PathElement::new(vec![(8, y), (34, y)], c.stroke_width(3)))?;
        legend.draw(&Text::new(
            format!("{} {:.1} %", o.solver.name(), 100.0 * o.success),
            (40, y - 8),
            ("sans-serif", 14).into_font(),
        ))?;
    }
    Ok(())
}

/// Plots need a font even on a bare machine: DejaVu Sans is compiled in.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Progress of the comparison: on a terminal a bar that stays hidden for the first second (so
/// short runs print nothing extra); off a terminal a line every few seconds
/// ([`crate::progress::Ticker`]); nothing with `--quiet`.
struct Progress {
    bar: Option<ProgressBar>,
    ticker: std::cell::RefCell<crate::progress::Ticker>,
    started: Instant,
    shown: std::cell::Cell<bool>,
}

impl Progress {
    fn new(total: u64) -> Self {
        use std::io::IsTerminal;
        let bar = (std::io::stderr().is_terminal() && !crate::progress::quiet()).then(|| {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
            if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} solves, {eta} left") {
                bar.set_style(style);
            }
            bar
        });
        let ticker = std::cell::RefCell::new(crate::progress::Ticker::new("solves", Some(total)));
        Progress { bar, ticker, started: Instant::now(), shown: std::cell::Cell::new(false) }
    }

    fn inc(&self) {
        match &self.bar {
            Some(bar) => {
                bar.inc(1);
                if !self.shown.get() && self.started.elapsed() > Duration::from_secs(1) {
                    self.shown.set(true);
                    bar.set_draw_target(ProgressDrawTarget::stderr());
                }
            }
            None => self.ticker.borrow_mut().add(1),
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
