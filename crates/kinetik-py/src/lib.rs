//! kinetik for Python (`import kinetik`): robots from URDF or the built-in rigs, forward
//! kinematics and batch IK on numpy arrays with the GIL released, and a frame-by-frame tracker.
//!
//! The solve path is the `kinetik solve` command's, option for option (the library's defaults:
//! LM, 50 seeded restarts (100 with collision checking), a goal tolerance a tenth of the success tolerances; tracking with
//! `init="previous"` adds eq. 23, the pull towards the middle of the limits and a settled first
//! row; collision checking adds the clearance term and needs its constraint for success), so the
//! same input gives the same output as the CLI. See `docs/python.md`.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use kinetik::collision::{ClearanceTerm, CollisionModel, CollisionOptions, DEFAULT_MU, Obstacle, scene};
use kinetik::kinematics::{Kinematics, check_q};
use kinetik::nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion};
use kinetik::urdf::Urdf;
use kinetik::{
    Goal, GoalId, LinkId, Problem, Regularization, RestartOptions, RestartOrder, Rig, SolveReport, Solver,
    SolverConfig, SolverKind, SolverOptions, TRACKING_REST_PULL, TRACKING_SMOOTHING, TermId, Tracker,
};
use numpy::ndarray::{Array1, Array2, ArrayViewD, Ix1, Ix2};
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLikeDyn, PyArrayMethods};
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};

pyo3::create_exception!(
    _kinetik,
    Error,
    PyValueError,
    "Bad input to kinetik: a malformed URDF, an unknown link, a target of the wrong shape, a value out of range. \
     The message names the file and line, the argument, or the row and column."
);

fn err(e: impl std::fmt::Display) -> PyErr {
    Error::new_err(e.to_string())
}

// `solve`'s default `margin=0.005` (written out in its signature, so that `help()` shows it) is
// the CLI's `--margin` default.
const _: () = assert!(0.005 == kinetik::collision::DEFAULT_MARGIN);

/// Two link names: an SRDF's disabled pair, or the pair of a clearance (the second may be
/// `obstacle N`).
type LinkPair = (String, String);

/// An SRDF: its file (absolute, for messages) and text.
type SrdfFile = (PathBuf, String);

/// A URDF robot's description: what it pickles by, and what collision checking reads.
#[derive(Clone)]
struct UrdfSource {
    /// The URDF text.
    text: String,
    /// The file it was read from (absolute): relative mesh paths resolve against its folder.
    /// `None` for URDF text, whose relative mesh paths resolve against the current directory.
    path: Option<PathBuf>,
    /// The SRDF: its file (absolute, for messages) and text.
    srdf: Option<SrdfFile>,
    /// The folders `package://` resolves in (absolute), before `ROS_PACKAGE_PATH`.
    package_paths: Vec<PathBuf>,
}

/// Where a robot came from, so that it pickles by its description (workers rebuild it).
#[derive(Clone)]
enum Source {
    Builtin(String),
    Urdf(Box<UrdfSource>),
}

/// A robot: its rig, the end-effector links (tips) whose poses `fk` returns and `solve` targets.
#[pyclass(module = "kinetik", frozen)]
struct Robot {
    rig: Rig,
    tips: Vec<(String, LinkId)>,
    base: Option<String>,
    source: Source,
    /// The parsed URDF (of the text) and the SRDF's disabled pairs, for URDF robots.
    urdf: Option<(Urdf, Vec<LinkPair>)>,
}

/// `m`, prefixed by `file` unless it names it already.
fn in_file(file: Option<&str>, m: String) -> String {
    match file {
        Some(f) if !m.contains(f) => format!("{f}: {m}"),
        _ => m,
    }
}

/// `p` made absolute against the current directory (not resolving links), so that a pickled
/// robot names the same files in a worker whatever its directory.
fn absolute(p: &Path, what: &str) -> PyResult<PathBuf> {
    std::path::absolute(p).map_err(|e| err(format!("{what} {}: {e}", p.display())))
}

/// The SRDF file and package folders of `from_urdf` and `from_urdf_string`, read now.
fn extras(srdf: Option<PathBuf>, package_paths: Option<Vec<PathBuf>>) -> PyResult<(Option<SrdfFile>, Vec<PathBuf>)> {
    let srdf = match srdf {
        None => None,
        Some(p) => {
            let text =
                std::fs::read_to_string(&p).map_err(|e| err(format!("cannot read SRDF file {}: {e}", p.display())))?;
            Some((absolute(&p, "srdf")?, text))
        }
    };
    let dirs =
        package_paths.unwrap_or_default().iter().map(|d| absolute(d, "package_paths")).collect::<PyResult<_>>()?;
    Ok((srdf, dirs))
}

fn build_robot(source: Source, tips: Vec<String>, base: Option<String>) -> PyResult<Robot> {
    for (i, t) in tips.iter().enumerate() {
        if tips[..i].contains(t) {
            return Err(err(format!("tips: `{t}` is given more than once")));
        }
    }
    let mut parsed = None;
    let rig = match &source {
        Source::Builtin(name) => {
            if base.is_some() {
                return Err(err("base works with URDF robots only"));
            }
            kinetik::rigs::builtin(name).map_err(|_| {
                err(format!("unknown rig `{name}` (built-in: {}, chain-N)", kinetik::rigs::BUILTIN_NAMES.join(", ")))
            })?
        }
        Source::Urdf(u) => {
            let file = u.path.as_ref().map(|p| p.display().to_string());
            let at = |m: String| err(in_file(file.as_deref(), m));
            if tips.is_empty() {
                return Err(at("a URDF robot needs tips=[LINK, ...] (the end-effector links)".into()));
            }
            let urdf = kinetik::urdf::parse_str(&u.text, &Default::default()).map_err(|e| at(e.to_string()))?;
            let b = base.clone().unwrap_or_else(|| urdf.root_link().to_owned());
            let names: Vec<&str> = tips.iter().map(String::as_str).collect();
            let rig = match names.as_slice() {
                [one] => urdf.chain(&b, one),
                many => urdf.chains(&b, many),
            }
            .map_err(|e| at(e.to_string()))?;
            for t in &tips {
                rig.link_id(t).map_err(|_| at(format!("tips: the robot has no link `{t}`")))?;
            }
            let disabled = match &u.srdf {
                None => Vec::new(),
                Some((path, text)) => kinetik::urdf::parse_srdf(text, &urdf)
                    .map_err(|e| err(in_file(Some(&path.display().to_string()), e.to_string())))?,
            };
            parsed = Some((urdf, disabled));
            rig
        }
    };
    let mut tip_ids = Vec::new();
    if tips.is_empty() {
        let id = rig.link_id(kinetik::rigs::TIP).map_err(|_| {
            err(format!(
                "this rig has several end-effectors; choose them with tips=[...] (e.g. {})",
                kinetik::rigs::HUMANOID_EFFECTORS.join(", ")
            ))
        })?;
        tip_ids.push((kinetik::rigs::TIP.to_owned(), id));
    }
    for t in tips {
        let id = rig.link_id(&t).map_err(|_| err(format!("tips: the robot has no link `{t}`")))?;
        tip_ids.push((t, id));
    }
    Ok(Robot { rig, tips: tip_ids, base, source, urdf: parsed })
}

/// A scene row's name for the shape codes of the numeric form (0 sphere, 1 box, 2 capsule,
/// 3 cylinder, 4 halfspace: [`scene::SHAPES`]' order).
fn shape_of(v: &Bound<'_, PyAny>) -> Result<String, String> {
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(s.to_string());
    }
    let code: f64 = v
        .extract()
        .map_err(|_| format!("expected a shape name ({}) or code 0–4, got {}", scene::SHAPES.join(", "), repr(v)))?;
    if code.fract() == 0.0 && (0.0..scene::SHAPES.len() as f64).contains(&code) {
        return Ok(scene::SHAPES[code as usize].to_owned());
    }
    let codes: Vec<String> = scene::SHAPES.iter().enumerate().map(|(i, s)| format!("{i} {s}")).collect();
    Err(format!("shape code {code} is not one of {}", codes.join(", ")))
}

/// A short `repr` of a Python value for a message.
fn repr(v: &Bound<'_, PyAny>) -> String {
    let r = v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
    kinetik::kinetik_core::text::clip(&r).to_string()
}

/// The obstacles of `solve(obstacles=...)` and `distance`: rows `[shape, x, y, z, qw, qx, qy,
/// qz, sx, sy, sz]` (shape a name or a code), as a list or an N × 11 array. Errors name the
/// row and the column.
fn read_obstacles(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Obstacle>> {
    let width = scene::COLUMNS.len();
    let columns = scene::COLUMNS.join(", ");
    if obj.is_instance_of::<PyString>() {
        return Err(err(format!("obstacles: expected rows [{columns}] or an N × {width} array, got a str")));
    }
    if let Ok(shape) = obj.getattr("shape")
        && let Ok(dims) = shape.extract::<Vec<usize>>()
        && (dims.len() != 2 || dims[1] != width)
    {
        return Err(err(format!("obstacles: expected an N × {width} array ({columns}), got shape {}", repr(&shape))));
    }
    let rows = obj
        .try_iter()
        .map_err(|_| err(format!("obstacles: expected rows [{columns}] or an N × {width} array, got {}", repr(obj))))?;
    let mut out = Vec::new();
    for (i, row) in rows.enumerate() {
        let row = row?;
        let bad_row =
            |got: String| err(format!("obstacles[{i}]: expected a row of {width} values ({columns}), got {got}"));
        if row.is_instance_of::<PyString>() {
            return Err(bad_row(repr(&row)));
        }
        let values: Vec<Bound<'_, PyAny>> =
            row.try_iter().map_err(|_| bad_row(repr(&row)))?.collect::<PyResult<_>>()?;
        if values.len() != width {
            return Err(bad_row(format!("{} values", values.len())));
        }
        let at = |c: usize, m: String| err(format!("obstacles[{i}], column `{}`: {m}", scene::COLUMNS[c]));
        let shape = shape_of(&values[0]).map_err(|m| at(0, m))?;
        let mut v = [0.0; 10];
        for (c, x) in v.iter_mut().enumerate() {
            let cell = &values[c + 1];
            if cell.is_instance_of::<PyString>() {
                return Err(at(c + 1, format!("{} is not a number", repr(cell))));
            }
            *x = cell.extract().map_err(|_| at(c + 1, format!("{} is not a number", repr(cell))))?;
        }
        out.push(scene::obstacle(&shape, &v).map_err(|e| at(e.column, e.message))?);
    }
    Ok(out)
}

/// Rows of a 1-D or 2-D float array with `width` columns, copied only where the layout is not
/// contiguous.
fn rows(a: &ArrayViewD<'_, f64>, width: usize, what: &str) -> PyResult<Vec<Vec<f64>>> {
    let m = match a.ndim() {
        1 => a.view().into_dimensionality::<Ix1>().map(|v| v.insert_axis(numpy::ndarray::Axis(0))).map_err(err)?,
        2 => a.view().into_dimensionality::<Ix2>().map_err(err)?,
        n => return Err(err(format!("{what}: expected a 1-D or 2-D array, got {n} dimensions"))),
    };
    if m.ncols() != width {
        return Err(err(format!("{what}: expected {width} columns, got {}", m.ncols())));
    }
    let out: Vec<Vec<f64>> = m.rows().into_iter().map(|r| r.to_vec()).collect();
    for (i, r) in out.iter().enumerate() {
        for (j, v) in r.iter().enumerate() {
            if !v.is_finite() {
                return Err(err(format!("{what}[{i}, {j}]: {v} is not a finite number")));
            }
        }
    }
    Ok(out)
}

/// The frame of tip columns `c..c+3` (position) or `c..c+7` (pose) of a target row.
fn frame(row: &[f64], c: usize, pose: bool, at: &str) -> PyResult<Isometry3<f64>> {
    for (k, v) in row[c..c + 3].iter().enumerate() {
        if v.abs() > kinetik::LENGTH_LIMIT {
            return Err(err(format!(
                "{at}, column {}: {v:e} is beyond ±{:e}, the range kinetik represents",
                c + k,
                kinetik::LENGTH_LIMIT
            )));
        }
    }
    let t = Translation3::new(row[c], row[c + 1], row[c + 2]);
    if !pose {
        return Ok(Isometry3::from_parts(t, UnitQuaternion::identity()));
    }
    let q = Quaternion::new(row[c + 3], row[c + 4], row[c + 5], row[c + 6]);
    let u = kinetik::kinetik_core::numeric::normalize_quaternion(&q)
        .ok_or_else(|| err(format!("{at}: the quaternion (qw, qx, qy, qz) is zero")))?;
    Ok(Isometry3::from_parts(t, u))
}

/// The starts of a solve.
enum Init {
    /// As `kinetik solve --init nearest`: the nearest earlier rows' solutions, then this start.
    Nearest(Vec<f64>),
    Fixed(Vec<f64>),
    PerRow(Vec<Vec<f64>>),
    Previous,
}

/// One solved row.
struct Row {
    q: Vec<f64>,
    success: bool,
    pos_err: f64,
    rot_err: f64,
    iterations: usize,
    solve_ns: u64,
    /// With collision checking: the smallest clearance (m), the report's constraint slack.
    min_dist: Option<f64>,
}

/// A thread's problem, goals, tracking term, solver and report.
type State = (Problem, Vec<GoalId>, Option<TermId>, Box<dyn Solver + Send>, SolveReport);

/// Everything a solve needs, with no Python object in it (it runs with the GIL released).
struct Job {
    rig: Rig,
    tips: Vec<LinkId>,
    pose: bool,
    targets: Vec<Vec<Isometry3<f64>>>,
    init: Init,
    kind: SolverKind,
    config: SolverConfig,
    threads: usize,
    pos_tol: f64,
    rot_tol: f64,
    /// With collision checking: the model and the margin of its clearance term.
    collision: Option<(Arc<CollisionModel>, f64)>,
}

impl Job {
    fn state(&self, config: &SolverConfig, tracking: bool) -> Result<State, String> {
        let mut p = Problem::new(self.rig.clone());
        let mut ids = Vec::with_capacity(self.tips.len());
        for tip in &self.tips {
            let g = if self.pose {
                Goal::pose(*tip, Isometry3::identity())
            } else {
                Goal::position(*tip, Point3::origin())
            };
            ids.push(p.add_goal(g).map_err(|e| e.to_string())?);
        }
        // As `kinetik solve`: the clearance term after the goals, before the tracking terms.
        if let Some((model, margin)) = &self.collision {
            let term = ClearanceTerm::new(model.clone(), *margin, DEFAULT_MU).map_err(|e| e.to_string())?;
            p.add_term(term).map_err(|e| e.to_string())?;
        }
        let smooth = if tracking {
            p.add_term(Regularization::toward(self.rig.mid_pose(), TRACKING_REST_PULL)).map_err(|e| e.to_string())?;
            Some(
                p.add_term(Regularization::toward(self.rig.zero_pose(), TRACKING_SMOOTHING))
                    .map_err(|e| e.to_string())?,
            )
        } else {
            None
        };
        let s = self.kind.build(config).map_err(|e| e.to_string())?;
        Ok((p, ids, smooth, s, SolveReport::default()))
    }

    /// Row i from `q0`, eq. 23's reference (tracking only) at `reference`.
    fn solve_row(
        &self,
        st: &mut State,
        i: usize,
        q0: &[f64],
        reference: &[f64],
        guesses: &[&[f64]],
    ) -> Result<Row, String> {
        let (p, ids, smooth, s, report) = st;
        for (id, t) in ids.iter().zip(&self.targets[i]) {
            p.set_goal_target(*id, *t).map_err(|e| format!("targets[{i}]: {e}"))?;
        }
        if let Some(id) = smooth {
            p.set_regularization_reference(*id, reference).map_err(|e| e.to_string())?;
        }
        let t0 = Instant::now();
        s.solve_with_guesses(p, guesses, q0, report).map_err(|e| e.to_string())?;
        let solve_ns = t0.elapsed().as_nanos() as u64;
        let errs: Vec<(f64, f64)> =
            report.goal_errors.iter().map(|e| (e.position, if self.pose { e.rotation } else { 0.0 })).collect();
        let max = |v: &mut dyn Iterator<Item = f64>| kinetik::kinetik_core::numeric::max_or_nan(v);
        // Success: the goals met, the limits held, and no overlap of kinetik's geometry.
        let success = errs.iter().all(|&(a, b)| a <= self.pos_tol && b <= self.rot_tol)
            && p.bounds().contains(&report.q, 0.0)
            && report.constraints_hold();
        let min_dist = match (&self.collision, report.constraint) {
            (None, _) => None,
            (Some(_), Some(c)) => Some(c.value),
            (Some(_), None) => return Err(format!("targets[{i}]: a solve with collision checking had no clearance")),
        };
        Ok(Row {
            q: report.q.clone(),
            success,
            pos_err: max(&mut errs.iter().map(|e| e.0)),
            rot_err: max(&mut errs.iter().map(|e| e.1)),
            iterations: report.iterations,
            solve_ns,
            min_dist,
        })
    }

    fn run(&self) -> Result<Vec<Row>, String> {
        match &self.init {
            Init::Previous => {
                // As `kinetik solve --init previous`: the first (cold) row settles past the goal
                // tolerance; every row starts from the start the two before predict
                // (`kinetik::predicted_start`), eq. 23 towards the one before.
                let mut first = self.config.clone();
                if let Some(o) = first.options.as_mut() {
                    o.goal_tolerance = None;
                }
                let mut st0 = self.state(&first, true)?;
                let mut st = self.state(&self.config, true)?;
                let mut q = self.rig.zero_pose();
                let (mut older, mut start): (Option<Vec<f64>>, Vec<f64>) = (None, q.clone());
                let mut out = Vec::with_capacity(self.targets.len());
                for i in 0..self.targets.len() {
                    match &older {
                        Some(o) => kinetik::predicted_start(&q, o, &mut start),
                        None => start.clone_from(&q),
                    }
                    let r = self.solve_row(if i == 0 { &mut st0 } else { &mut st }, i, &start, &q, &[])?;
                    older = Some(std::mem::replace(&mut q, r.q.clone()));
                    out.push(r);
                }
                Ok(out)
            }
            Init::Nearest(q0) => kinetik::nearest::map_nearest(
                &self.targets,
                self.rig.dof(),
                self.pose,
                self.threads,
                || self.state(&self.config, false),
                |st, i, guess| {
                    let st = st.as_mut().map_err(|e| e.clone())?;
                    let mut r = self.solve_row(st, i, q0, q0, guess.starts())?;
                    r.solve_ns += guess.search.as_nanos() as u64; // the search is part of the solve
                    Ok(r)
                },
                |r: &Row| r.success.then_some(r.q.as_slice()),
            ),
            Init::Fixed(q0) => self.batch(|_| q0),
            Init::PerRow(qs) => self.batch(|i| &qs[i]),
        }
    }

    fn batch<'a>(&'a self, start: impl Fn(usize) -> &'a [f64] + Sync) -> Result<Vec<Row>, String> {
        kinetik::batch::map_chunks(
            &self.targets,
            self.threads,
            || self.state(&self.config, false),
            |st, i, _| match st {
                Ok(st) => self.solve_row(st, i, start(i), start(i), &[]),
                Err(e) => Err(e.clone()),
            },
        )
        .into_iter()
        .collect()
    }
}

/// The result of [`Robot::solve`]: numpy arrays of length m (`q` is m × dof).
#[pyclass(module = "kinetik", frozen)]
struct Solution {
    /// The solutions, one row per target (m × dof).
    #[pyo3(get)]
    q: Py<PyArray2<f64>>,
    /// Whether every goal of the row met the tolerances within the limits.
    #[pyo3(get)]
    success: Py<PyArray1<bool>>,
    /// The largest position error over the row's goals (m).
    #[pyo3(get)]
    pos_err: Py<PyArray1<f64>>,
    /// The largest rotation error over the row's goals (rad; 0 for position goals).
    #[pyo3(get)]
    rot_err: Py<PyArray1<f64>>,
    /// Iterations over all attempts.
    #[pyo3(get)]
    iterations: Py<PyArray1<i64>>,
    /// Wall time of the row's solve, in nanoseconds.
    #[pyo3(get)]
    solve_ns: Py<PyArray1<i64>>,
    /// With collision checking: the smallest clearance of kinetik's geometry at the row's
    /// solution (m; negative: overlapping). `None` without collision checking.
    #[pyo3(get)]
    min_dist: Option<Py<PyArray1<f64>>>,
}

#[pymethods]
impl Solution {
    fn __repr__(&self, py: Python<'_>) -> String {
        let s = self.success.bind(py).readonly();
        let ok = s.as_array().iter().filter(|b| **b).count();
        format!("Solution({} targets, {ok} solved)", s.as_array().len())
    }
}

/// A frame-by-frame tracker (eq. 23): each `step(target)` solves warm from the last solution.
#[pyclass(module = "kinetik")]
struct RobotTracker {
    /// Behind a mutex: a Python class must be shareable between threads.
    tracker: std::sync::Mutex<Tracker<Box<dyn Solver + Send>>>,
    goals: usize,
    pose: bool,
    pos_tol: f64,
    rot_tol: f64,
    /// Wall time of the last step's solve, in nanoseconds.
    last_ns: std::sync::atomic::AtomicU64,
}

#[pymethods]
impl RobotTracker {
    /// Solves the next frame for `target` (7 × tips values for pose goals, 3 × tips for position
    /// goals); returns `(q, ok)`, `ok` when every goal meets the tolerances within the limits.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        target: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, bool)> {
        let w = if self.pose { 7 } else { 3 };
        let row = rows(&target.as_array(), w * self.goals, "target")?.remove(0);
        let mut tracker = self.tracker.lock().unwrap_or_else(|e| e.into_inner());
        for g in 0..self.goals {
            let f = frame(&row, w * g, self.pose, "target")?;
            tracker.set_target(GoalId::from_index(g), f).map_err(err)?;
        }
        let (pos_tol, rot_tol, pose) = (self.pos_tol, self.rot_tol, self.pose);
        let t = &mut *tracker;
        let t0 = Instant::now();
        let ok = py.detach(|| -> Result<bool, String> {
            let r = t.step().map_err(|e| e.to_string())?;
            Ok(r.goals_met(pos_tol, if pose { rot_tol } else { f64::INFINITY }))
        });
        self.last_ns.store(t0.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
        let ok = ok.map_err(err)?;
        let ok = ok && tracker.problem().bounds().contains(tracker.q(), 0.0);
        Ok((tracker.q().to_vec().into_pyarray(py), ok))
    }

    /// Wall time of the last step's solve in nanoseconds (without the Python call around it).
    #[getter]
    fn solve_ns(&self) -> u64 {
        self.last_ns.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// The last solution (or the start).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.tracker.lock().unwrap_or_else(|e| e.into_inner()).q().to_vec().into_pyarray(py)
    }
}

fn parse_kind(solver: &str) -> PyResult<SolverKind> {
    solver.parse::<SolverKind>().map_err(err)
}

#[pymethods]
impl Robot {
    /// A robot from a URDF file: the chain from `base` (default: the root link) to each tip.
    /// `srdf`: an SRDF file whose `<disable_collisions>` pairs self-collision checking skips;
    /// `package_paths`: folders `package://PKG/...` meshes resolve in, as `DIR/PKG/...`, before
    /// `ROS_PACKAGE_PATH`. Meshes are read when a solve or distance checks collisions (relative
    /// mesh paths against the URDF file's folder).
    #[staticmethod]
    #[pyo3(signature = (path, tips, base=None, srdf=None, package_paths=None))]
    fn from_urdf(
        path: PathBuf,
        tips: Vec<String>,
        base: Option<String>,
        srdf: Option<PathBuf>,
        package_paths: Option<Vec<PathBuf>>,
    ) -> PyResult<Robot> {
        // Read here so that the robot pickles by its text; the loader's messages name the file.
        let text = std::fs::read_to_string(&path).map_err(|e| err(format!("{}: cannot read: {e}", path.display())))?;
        let path = absolute(&path, "path")?;
        let (srdf, package_paths) = extras(srdf, package_paths)?;
        build_robot(Source::Urdf(Box::new(UrdfSource { text, path: Some(path), srdf, package_paths })), tips, base)
    }

    /// A robot from URDF text; `srdf` (a file) and `package_paths` as for `from_urdf`.
    /// Relative mesh paths of the text resolve against the current directory (at the time a
    /// solve or distance reads them).
    #[staticmethod]
    #[pyo3(signature = (text, tips, base=None, srdf=None, package_paths=None))]
    fn from_urdf_string(
        text: String,
        tips: Vec<String>,
        base: Option<String>,
        srdf: Option<PathBuf>,
        package_paths: Option<Vec<PathBuf>>,
    ) -> PyResult<Robot> {
        let (srdf, package_paths) = extras(srdf, package_paths)?;
        build_robot(Source::Urdf(Box::new(UrdfSource { text, path: None, srdf, package_paths })), tips, base)
    }

    /// A built-in rig (`two-limb`, `panda`, `ur5`, `humanoid`, `chain-N`); tips default to the
    /// rig's `tip` link where it has one.
    #[staticmethod]
    #[pyo3(signature = (name, tips=None))]
    fn builtin(name: String, tips: Option<Vec<String>>) -> PyResult<Robot> {
        build_robot(Source::Builtin(name), tips.unwrap_or_default(), None)
    }

    /// Rebuilds a pickled robot.
    #[staticmethod]
    #[pyo3(signature = (kind, text, tips, base, path=None, srdf=None, package_paths=Vec::new()))]
    fn _restore(
        kind: &str,
        text: String,
        tips: Vec<String>,
        base: Option<String>,
        path: Option<PathBuf>,
        srdf: Option<SrdfFile>,
        package_paths: Vec<PathBuf>,
    ) -> PyResult<Robot> {
        let source = if kind == "builtin" {
            Source::Builtin(text)
        } else {
            Source::Urdf(Box::new(UrdfSource { text, path, srdf, package_paths }))
        };
        build_robot(source, tips, base)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let r = slf.get();
        let py = slf.py();
        let tips: Vec<String> =
            if matches!(r.source, Source::Builtin(_)) && r.tips.len() == 1 && r.tips[0].0 == kinetik::rigs::TIP {
                Vec::new()
            } else {
                r.tips.iter().map(|t| t.0.clone()).collect()
            };
        let mut args = vec![
            PyString::new(py, if matches!(r.source, Source::Builtin(_)) { "builtin" } else { "urdf" }).into_any(),
            PyString::new(
                py,
                match &r.source {
                    Source::Builtin(n) => n,
                    Source::Urdf(u) => &u.text,
                },
            )
            .into_any(),
            tips.into_pyobject(py)?.into_any(),
            r.base.clone().into_pyobject(py)?.into_any(),
        ];
        if let Source::Urdf(u) = &r.source {
            args.push(u.path.clone().into_pyobject(py)?.into_any());
            args.push(u.srdf.clone().into_pyobject(py)?.into_any());
            args.push(u.package_paths.clone().into_pyobject(py)?.into_any());
        }
        let f = slf.get_type().getattr("_restore")?;
        Ok((f, PyTuple::new(py, args)?))
    }

    /// Number of joint parameters (the length of q).
    #[getter]
    fn dof(&self) -> usize {
        self.rig.dof()
    }

    /// The joints behind q's entries, in order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.rig.dof_names().map(str::to_owned).collect()
    }

    /// The tip links, in the order of fk's and solve's columns.
    #[getter]
    fn tips(&self) -> Vec<String> {
        self.tips.iter().map(|t| t.0.clone()).collect()
    }

    /// Joint limits, dof × 2 (lower, upper; ±inf where unlimited).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let l = self.rig.limits();
        Array2::from_shape_fn((l.len(), 2), |(i, j)| if j == 0 { l[i].lower } else { l[i].upper }).into_pyarray(py)
    }

    /// Forward kinematics: q of shape (dof,) or (m, dof) → poses (m, 7 × tips), per tip
    /// x, y, z, qw, qx, qy, qz in the base frame.
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let qs = rows(&q.as_array(), self.rig.dof(), "q")?;
        let (rig, tips) = (&self.rig, &self.tips);
        let out = py.detach(|| -> Result<Array2<f64>, String> {
            let mut k = Kinematics::new(rig);
            let mut out = Array2::zeros((qs.len(), 7 * tips.len()));
            for (i, q) in qs.iter().enumerate() {
                k.update(rig, q).map_err(|e| format!("q[{i}]: {e}"))?;
                for (t, (_, id)) in tips.iter().enumerate() {
                    let x = k.frame(*id);
                    let (p, r) = (x.translation.vector, x.rotation.quaternion());
                    for (c, v) in [p.x, p.y, p.z, r.w, r.i, r.j, r.k].into_iter().enumerate() {
                        out[(i, 7 * t + c)] = v;
                    }
                }
            }
            Ok(out)
        });
        Ok(out.map_err(err)?.into_pyarray(py))
    }

    /// Batch IK, as `kinetik solve` does it (see docs/python.md for every argument). With
    /// `obstacles` (rows `[shape, x, y, z, qw, qx, qy, qz, sx, sy, sz]`, or an N × 11 array
    /// whose shape column is a code: 0 sphere, 1 box, 2 capsule, 3 cylinder, 4 halfspace) or
    /// `self_collision=True`, as `kinetik solve --obstacles/--self-collision --margin`.
    #[pyo3(signature = (targets, goal="pose", init=None, threads=1, seed=None, restarts=None, pos_tol=1e-4, rot_tol=1e-3, solver="lm", max_iters=100, time_budget_ms=None, obstacles=None, self_collision=false, margin=0.005))]
    #[allow(clippy::too_many_arguments)]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        targets: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        goal: &str,
        init: Option<Bound<'py, PyAny>>,
        threads: usize,
        seed: Option<u64>,
        restarts: Option<usize>,
        pos_tol: f64,
        rot_tol: f64,
        solver: &str,
        max_iters: usize,
        time_budget_ms: Option<f64>,
        obstacles: Option<Bound<'py, PyAny>>,
        self_collision: bool,
        margin: f64,
    ) -> PyResult<Solution> {
        let kind = parse_kind(solver)?;
        let pose = match goal {
            "pose" => true,
            "position" => false,
            g => return Err(err(format!("goal: `{g}` is neither \"pose\" nor \"position\""))),
        };
        for (name, v) in [("pos_tol", pos_tol), ("rot_tol", rot_tol)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(err(format!("{name} must be a finite number ≥ 0, got {v}")));
            }
        }
        if max_iters == 0 {
            return Err(err("max_iters must be ≥ 1"));
        }
        if threads == 0 {
            return Err(err("threads must be ≥ 1"));
        }
        if !(margin.is_finite() && (0.0..=1e3).contains(&margin)) {
            return Err(err(format!("margin must be a length in [0, 1000] m, got {margin}")));
        }
        let time_budget = match time_budget_ms {
            None => None,
            Some(ms) if ms.is_finite() && ms > 0.0 && ms <= 1e12 => Some(Duration::from_secs_f64(ms / 1000.0)),
            Some(ms) => return Err(err(format!("time_budget_ms must be a finite number > 0, got {ms}"))),
        };
        let w = if pose { 7 } else { 3 };
        let raw = rows(&targets.as_array(), w * self.tips.len(), "targets")?;
        if raw.is_empty() {
            return Err(err("targets: no rows"));
        }
        let mut frames = Vec::with_capacity(raw.len());
        for (i, r) in raw.iter().enumerate() {
            let at = format!("targets[{i}]");
            frames.push((0..self.tips.len()).map(|g| frame(r, w * g, pose, &at)).collect::<PyResult<Vec<_>>>()?);
        }
        let dof = self.rig.dof();
        let init = match init {
            None => Init::Nearest(self.rig.zero_pose()),
            Some(v) => match v.extract::<String>() {
                Ok(s) => match s.as_str() {
                    "nearest" => Init::Nearest(self.rig.zero_pose()),
                    "zero" => Init::Fixed(self.rig.zero_pose()),
                    "mid" => Init::Fixed(self.rig.mid_pose()),
                    "previous" => Init::Previous,
                    o => {
                        return Err(err(format!(
                            "init: `{o}` is not \"nearest\", \"zero\", \"mid\", \"previous\" or an array"
                        )));
                    }
                },
                Err(_) => {
                    let a: PyArrayLikeDyn<'py, f64, AllowTypeChange> = v.extract()?;
                    let qs = rows(&a.as_array(), dof, "init")?;
                    for (i, q) in qs.iter().enumerate() {
                        check_q(&self.rig, q).map_err(|e| err(format!("init[{i}]: {e}")))?;
                    }
                    match (a.as_array().ndim(), qs.len()) {
                        (1, _) | (_, 1) => Init::Fixed(qs.into_iter().next().expect("one row")),
                        (_, n) if n == frames.len() => Init::PerRow(qs),
                        (_, n) => {
                            return Err(err(format!(
                                "init: has {n} rows; need 1 or one per target ({})",
                                frames.len()
                            )));
                        }
                    }
                }
            },
        };
        if matches!(init, Init::Previous) && threads > 1 {
            return Err(err("init=\"previous\" warm-starts each row from the one before: use threads=1"));
        }
        let tracking = matches!(init, Init::Previous);
        let collision = self.collision_model(py, obstacles.as_ref(), self_collision)?.map(|m| (m, margin));
        let restart_options = RestartOptions {
            max_restarts: restarts.unwrap_or_else(|| kinetik::default_max_restarts(collision.is_some())),
            seed: seed.unwrap_or(0),
            position_tolerance: pos_tol,
            rotation_tolerance: rot_tol,
            order: if tracking { RestartOrder::Near } else { RestartOrder::Uniform },
            ..Default::default()
        };
        let config = SolverConfig {
            options: Some(SolverOptions {
                max_iterations: max_iters,
                time_budget,
                // As the CLI: `Solution` has no initial cost, so no clearance search at θ₀.
                record_initial_cost: false,
                ..kind.options_for(&restart_options)
            }),
            restarts: restart_options,
        };
        let job = Job {
            rig: self.rig.clone(),
            tips: self.tips.iter().map(|t| t.1).collect(),
            pose,
            targets: frames,
            init,
            kind,
            config,
            threads,
            pos_tol,
            rot_tol,
            collision,
        };
        job.state(&job.config, false).map_err(err)?; // configuration errors before any work
        let solved = py.detach(|| job.run()).map_err(err)?;
        let m = solved.len();
        let q = Array2::from_shape_fn((m, dof), |(i, j)| solved[i].q[j]);
        Ok(Solution {
            q: q.into_pyarray(py).unbind(),
            success: Array1::from_iter(solved.iter().map(|r| r.success)).into_pyarray(py).unbind(),
            pos_err: Array1::from_iter(solved.iter().map(|r| r.pos_err)).into_pyarray(py).unbind(),
            rot_err: Array1::from_iter(solved.iter().map(|r| r.rot_err)).into_pyarray(py).unbind(),
            iterations: Array1::from_iter(solved.iter().map(|r| r.iterations as i64)).into_pyarray(py).unbind(),
            solve_ns: Array1::from_iter(solved.iter().map(|r| r.solve_ns as i64)).into_pyarray(py).unbind(),
            min_dist: job.collision.map(|_| {
                Array1::from_iter(solved.iter().map(|r| r.min_dist.unwrap_or(f64::NAN))).into_pyarray(py).unbind()
            }),
        })
    }

    /// The smallest clearance of kinetik's geometry per configuration and its pair, as
    /// `kinetik distance`: configs (dof,) or (m, dof) → (min_dist (m,) in m, [(link_a, link_b)]),
    /// link_b a link or `obstacle N` (the N-th obstacle row, from 1). `obstacles` and
    /// `self_collision` as for `solve`; one of them is needed.
    #[pyo3(signature = (configs, obstacles=None, self_collision=false))]
    fn distance<'py>(
        &self,
        py: Python<'py>,
        configs: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        obstacles: Option<Bound<'py, PyAny>>,
        self_collision: bool,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Vec<LinkPair>)> {
        if obstacles.is_none() && !self_collision {
            return Err(err("distance needs obstacles=[...] or self_collision=True"));
        }
        let qs = rows(&configs.as_array(), self.rig.dof(), "configs")?;
        let model = self.collision_model(py, obstacles.as_ref(), self_collision)?.expect("checking is on");
        let rig = &self.rig;
        let (d, pairs) = py
            .detach(|| -> Result<(Vec<f64>, Vec<LinkPair>), String> {
                let mut k = Kinematics::new(rig);
                let (mut d, mut pairs) = (Vec::with_capacity(qs.len()), Vec::with_capacity(qs.len()));
                for (i, q) in qs.iter().enumerate() {
                    k.update(rig, q).map_err(|e| format!("configs[{i}]: {e}"))?;
                    let (v, pair) = model.clearance(&k).ok_or("the collision model has no pair")?;
                    let (a, b) = model.pair_names(pair);
                    d.push(v);
                    pairs.push((a.to_owned(), b.to_owned()));
                }
                Ok((d, pairs))
            })
            .map_err(err)?;
        Ok((d.into_pyarray(py), pairs))
    }

    /// A frame-by-frame tracker from the pose `q0` (kinetik's tracking defaults:
    /// `SolverKind::tracker`).
    #[pyo3(signature = (q0, goal="pose", solver="lm", pos_tol=1e-4, rot_tol=1e-3))]
    fn tracker<'py>(
        &self,
        q0: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        goal: &str,
        solver: &str,
        pos_tol: f64,
        rot_tol: f64,
    ) -> PyResult<RobotTracker> {
        let pose = match goal {
            "pose" => true,
            "position" => false,
            g => return Err(err(format!("goal: `{g}` is neither \"pose\" nor \"position\""))),
        };
        let q0 = rows(&q0.as_array(), self.rig.dof(), "q0")?.remove(0);
        check_q(&self.rig, &q0).map_err(|e| err(format!("q0: {e}")))?;
        let mut p = Problem::new(self.rig.clone());
        let mut k = Kinematics::new(&self.rig);
        k.update(&self.rig, &q0).map_err(err)?;
        for (_, id) in &self.tips {
            let x = *k.frame(*id);
            let g = if pose { Goal::pose(*id, x) } else { Goal::position(*id, Point3::from(x.translation.vector)) };
            p.add_goal(g).map_err(err)?;
        }
        let tracker = parse_kind(solver)?.tracker(p, &q0).map_err(err)?;
        Ok(RobotTracker {
            tracker: std::sync::Mutex::new(tracker),
            goals: self.tips.len(),
            pose,
            pos_tol,
            rot_tol,
            last_ns: Default::default(),
        })
    }

    fn __repr__(&self) -> String {
        format!("Robot(dof={}, tips={:?})", self.rig.dof(), self.tips.iter().map(|t| t.0.as_str()).collect::<Vec<_>>())
    }
}

impl Robot {
    /// The collision model of `solve` and `distance`, or `None` when checking is off, built as
    /// `kinetik solve`'s (the CLI's `collide::model`): the URDF's geometry (meshes read now,
    /// `package://` in the robot's package paths, then the environment's `ROS_PACKAGE_PATH`), the
    /// obstacles, self pairs less the SRDF's; an error without a URDF or without a pair to check.
    fn collision_model(
        &self,
        py: Python<'_>,
        obstacles: Option<&Bound<'_, PyAny>>,
        self_collision: bool,
    ) -> PyResult<Option<Arc<CollisionModel>>> {
        if obstacles.is_none() && !self_collision {
            return Ok(None);
        }
        let (Source::Urdf(u), Some((parsed, disabled))) = (&self.source, &self.urdf) else {
            return Err(err(
                "collision checking needs the robot's geometry: load it with Robot.from_urdf (built-in rigs have none)",
            ));
        };
        let obstacles = match obstacles {
            Some(o) => read_obstacles(o)?,
            None => Vec::new(),
        };
        let options = CollisionOptions {
            package_paths: u.package_paths.clone(),
            ros_package_path: std::env::var("ROS_PACKAGE_PATH").ok(),
            self_collision,
            disabled: disabled.clone(),
        };
        let rig = &self.rig;
        let m = py
            .detach(|| -> Result<CollisionModel, String> {
                let from_file;
                let urdf = match &u.path {
                    None => parsed,
                    Some(path) => {
                        // The file itself, as the CLI loads it: mesh paths relative to its folder
                        // and messages naming it. It must still hold the robot's text.
                        let now = std::fs::read_to_string(path)
                            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
                        if now != u.text {
                            return Err(format!(
                                "{}: the file has changed since the robot was loaded from it (collision checking reads \
                                 its geometry from the file): load the robot again",
                                path.display()
                            ));
                        }
                        from_file = kinetik::urdf::load_file(path, &Default::default()).map_err(|e| e.to_string())?;
                        &from_file
                    }
                };
                CollisionModel::from_urdf(urdf, rig, obstacles, &options).map_err(|e| e.to_string())
            })
            .map_err(err)?;
        if m.pairs().is_empty() {
            let file = u.path.as_ref().map_or_else(|| "the URDF text".to_owned(), |p| p.display().to_string());
            return Err(err(format!(
                "{file}: no pair to check: {} collision bodies on moving links, {} obstacles{}",
                m.bodies().len(),
                m.obstacles().len(),
                if self_collision { ", and no self pair left" } else { "" }
            )));
        }
        if !m.overlapping_at_reference().is_empty() {
            let names: Vec<String> = m.overlapping_at_reference().iter().map(|(a, b)| format!("{a}–{b}")).collect();
            let note = format!(
                "{} self pairs overlap at the zero pose and are not checked (list them in an SRDF to silence this): {}",
                names.len(),
                kinetik::kinetik_core::text::clip(&names.join(", "))
            );
            let note = std::ffi::CString::new(note.replace('\0', " ")).expect("no NUL");
            PyErr::warn(py, &py.get_type::<PyUserWarning>(), &note, 1)?;
        }
        Ok(Some(Arc::new(m)))
    }
}

/// The built-in rig names.
#[pyfunction]
fn builtin_rigs() -> Vec<String> {
    kinetik::rigs::BUILTIN_NAMES.iter().map(|s| s.to_string()).collect()
}

/// The solver names `solve(solver=...)` takes.
#[pyfunction]
fn solvers() -> Vec<String> {
    SolverKind::available().map(|k| k.to_string()).collect()
}

#[pymodule]
fn _kinetik(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_class::<Solution>()?;
    m.add_class::<RobotTracker>()?;
    m.add("Error", m.py().get_type::<Error>())?;
    m.add_function(wrap_pyfunction!(builtin_rigs, m)?)?;
    m.add_function(wrap_pyfunction!(solvers, m)?)?;
    Ok(())
}
