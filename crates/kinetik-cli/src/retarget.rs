//! `kinetik retarget`: a BVH clip in, the same hierarchy out, with chosen end-effectors pinned.
//!
//! Every frame is a small IK problem on the clip's rig ([`kinetik_bvh::Bvh::rig`]):
//!
//! - a position goal per pin (a BVH joint, or an End Site link `<joint>_end`): by default the
//!   pin's target is where the clip itself puts it in that frame; with `--lock-contacts` a pin
//!   in contact (its height, along `--up` in the rig's base frame, at most the contact height,
//!   and its speed at most the contact speed) is held where the contact began, until it leaves;
//! - a pull towards the clip's own pose of that frame, `Σ εᵢ (θᵢ − θ_clip,i)²`, so that the rest
//!   of the body follows the clip (ε = `--follow-weight`·H² on rotation channels, H the figure's
//!   height, and 1 on position channels: the root keeps the clip's path and the limbs bend to
//!   reach the pins; both are free of the clip's length unit);
//! - eq. 23's `Σ εᵢ (θᵢ − θ_old,i)²` towards the previous frame's solution, with ε a millionth
//!   of the follow weights ([`SMOOTHING`]);
//! - each frame solved by a [`Tracker`] from the previous frame's solution moved by the clip's
//!   own motion since then, until an iteration lowers f by less than [`FRAME_DECREASE`] of itself.
//!
//! The result is written as BVH atomically (temporary file, then rename).

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use kinetik::kinematics::Kinematics;
use kinetik::nalgebra::{Isometry3, Vector3};
use kinetik::{
    Goal, LinkId, Problem, Regularization, RestartOptions, SolverConfig, SolverKind, SolverOptions, Tracker,
};

use crate::CliError;
use std::io::Write;

use crate::output::{Input, Output};

/// Eq. 23's frame-to-frame smoothing, `Σ εᵢ (θᵢ − θ_old,i)²`, as a fraction of the follow
/// weights (so that it too is free of the length unit): a faint tie-breaker beside the pull
/// towards the clip.
const SMOOTHING: f64 = 1e-6;
/// The follow weight of position channels (the root's path).
const POSITION_FOLLOW: f64 = 1.0;
/// A frame's solve stops once an iteration lowers f by less than this fraction of it: on a real
/// 7184-frame clip the angles are then within 0.01° of a fully converged solve on 95 % of the
/// frames and 0.2° on all (docs/benchmarks.md, "Retargeting a real clip"), in a quarter of its
/// iterations.
const FRAME_DECREASE: f64 = 1e-6;

/// Which axis of the rig's base frame points up.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Up {
    /// y up (the usual BVH convention).
    Y,
    /// z up.
    Z,
}

/// `kinetik retarget` arguments.
#[derive(Args, Debug)]
#[command(after_long_help = "\
Semantics: the clip's own pose in each frame is the reference. Each pin (a BVH joint name, or an \
End Site link named <joint>_end) gets a position goal: by default at the position the clip gives \
it in that frame. With --lock-contacts, a pin whose height (its coordinate along --up in the \
rig's base frame, i.e. the BVH file's world frame; BVH files are usually y-up) is at most \
--contact-height and whose speed is at most --contact-speed is locked at the position where the \
contact began, for as long as the contact lasts (no foot sliding); then it follows the clip again. \
Each frame is solved warm-started from the previous frame's solution moved by the clip's own \
motion since that frame (with a pull of a millionth of the follow weights towards the previous \
solution), with a pull towards the clip's frame (--follow-weight times the figure's height \
squared on rotation channels, 1 on position channels, so that the result does not depend on the \
clip's length unit) so the rest of the body follows the clip. Lengths are in rig units: file \
units times --scale. The output has the input's hierarchy and frame count; it is written to a \
temporary file and renamed into place, so it is never half-written.")]
pub(crate) struct RetargetArgs {
    /// The input clip.
    #[arg(long, value_name = "IN.bvh")]
    pub(crate) bvh: PathBuf,
    /// End-effectors to pin: BVH joint names or End Site links (`<joint>_end`), comma-separated
    /// or repeated.
    #[arg(long = "tip", visible_alias = "pin", value_name = "LINK[,LINK...]", value_delimiter = ',', required = true)]
    pub(crate) pin: Vec<String>,
    /// The output clip (same hierarchy, same frame count).
    #[arg(long, value_name = "OUT.bvh")]
    pub(crate) out: PathBuf,
    /// Solver (see `kinetik solvers`).
    #[arg(long, default_value = "lm")]
    pub(crate) solver: String,
    /// Lock a pin while it touches the floor (low and slow) at the position where the contact
    /// began.
    #[arg(long)]
    pub(crate) lock_contacts: bool,
    /// Contact height H in rig units along --up (default, per pin: its lowest height in the clip
    /// plus 5 % of the figure's height in the first frame).
    #[arg(long, value_name = "H", requires = "lock_contacts", allow_hyphen_values = true)]
    pub(crate) contact_height: Option<f64>,
    /// Largest speed of a pin in contact, rig units per second (default: half the figure's
    /// height per second). The speed of frame k is |p_k − p_{k−1}| / frame time.
    #[arg(long, value_name = "V", requires = "lock_contacts", allow_hyphen_values = true)]
    pub(crate) contact_speed: Option<f64>,
    /// The up axis of the rig's base frame (the BVH world frame), for contact heights.
    #[arg(long, value_enum, default_value = "y")]
    pub(crate) up: Up,
    /// File units to rig units (OFFSETs and position channels), e.g. 0.01 for centimetres to
    /// metres, within [1e-6, 1e6]; the output is written back in file units.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub(crate) scale: f64,
    /// Weight of the pull towards the clip's pose on rotation channels, per rad² and per the
    /// figure's height squared (its height in the first frame, in rig units): the same clip in
    /// centimetres or in metres gives the same result.
    #[arg(long, default_value_t = 1e-6, allow_hyphen_values = true)]
    pub(crate) follow_weight: f64,
    /// Iteration cap per frame.
    #[arg(long, default_value_t = 100)]
    pub(crate) max_iters: usize,
}

fn bvh_error(e: kinetik_bvh::BvhError) -> CliError {
    CliError::input(e.to_string())
}

fn check_number(name: &str, v: f64, positive: bool) -> Result<(), CliError> {
    if v.is_finite() && (if positive { v > 0.0 } else { v >= 0.0 }) {
        Ok(())
    } else {
        Err(CliError::input(format!("{name} must be a finite number {} 0, got {v}", if positive { ">" } else { "≥" })))
    }
}

/// `kinetik retarget`.
pub fn retarget(a: &RetargetArgs) -> Result<(), CliError> {
    let kind: SolverKind = a.solver.parse()?;
    check_number("--scale", a.scale, true)?;
    // Beyond this range the clip's numbers lose the digits the solve needs (1e20 left pins 27
    // file units off; 5e-324 is subnormal and wrote 35.2 back as 35).
    if !(1e-6..=1e6).contains(&a.scale) {
        return Err(CliError::input(format!("--scale must be within [1e-6, 1e6], got {}", a.scale)));
    }
    check_number("--follow-weight", a.follow_weight, false)?;
    if let Some(h) = a.contact_height
        && !h.is_finite()
    {
        return Err(CliError::input(format!("--contact-height must be a finite number, got {h}")));
    }
    if let Some(v) = a.contact_speed {
        check_number("--contact-speed", v, false)?;
    }
    if a.max_iters == 0 {
        return Err(CliError::input("--max-iters must be ≥ 1"));
    }
    let file = a.bvh.display().to_string();
    // The output is checked and opened before the work (never the input, never a directory).
    let mut output = Output::open("--out", &a.out, &[Input { flag: "--bvh", path: &a.bvh }])?;
    let mut bvh = kinetik_bvh::load_file(&a.bvh).map_err(bvh_error)?;
    bvh.set_scale(a.scale).map_err(bvh_error)?;
    let rig = bvh.rig().map_err(bvh_error)?;
    let clip = bvh.frames();
    if clip.is_empty() {
        return Err(CliError::input(format!("{file}: the clip has no frames")));
    }

    // Pins: BVH joints and End Sites, by name.
    let names: Vec<String> = bvh
        .joints()
        .iter()
        .flat_map(|j| {
            std::iter::once(j.name.clone())
                .chain((0..j.end_sites.len()).map(|k| kinetik_bvh::end_site_name(&j.name, k)))
        })
        .collect();
    let mut pins: Vec<(String, LinkId)> = Vec::with_capacity(a.pin.len());
    for p in &a.pin {
        let p = p.trim();
        if !names.iter().any(|n| n == p) {
            return Err(CliError::input(format!(
                "--pin {p}: {file} has no joint or End Site `{p}` (names: {})",
                names.join(", ")
            )));
        }
        if pins.iter().any(|(n, _)| n == p) {
            return Err(CliError::input(format!("--pin {p} is given more than once")));
        }
        pins.push((p.to_owned(), rig.link_id(p)?));
    }

    // Where the clip puts every pin, and the figure's height in the first frame.
    let up = match a.up {
        Up::Y => Vector3::y(),
        Up::Z => Vector3::z(),
    };
    let mut k = Kinematics::new(&rig);
    let mut clip_pos: Vec<Vec<Vector3<f64>>> = Vec::with_capacity(clip.len());
    let mut figure = 0.0;
    for (f, q) in clip.iter().enumerate() {
        k.update(&rig, q)?;
        if f == 0 {
            let h = k.frames().iter().map(|x| x.translation.vector.dot(&up));
            let (lo, hi) = h.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
            figure = hi - lo;
        }
        clip_pos.push(pins.iter().map(|(_, l)| k.frame(*l).translation.vector).collect());
    }

    // Targets: the clip's positions, or the contact positions while a pin is locked.
    let dt = if bvh.frame_time() > 0.0 { bvh.frame_time() } else { 1.0 };
    let speed_limit = a.contact_speed.unwrap_or(0.5 * figure);
    let mut targets = clip_pos.clone();
    let mut locked_frames = 0usize;
    if a.lock_contacts {
        for p in 0..pins.len() {
            let lowest = clip_pos.iter().map(|f| f[p].dot(&up)).fold(f64::INFINITY, f64::min);
            let height = a.contact_height.unwrap_or(lowest + 0.05 * figure);
            let mut lock: Option<Vector3<f64>> = None;
            for f in 0..clip.len() {
                let pos = clip_pos[f][p];
                let speed = match f {
                    0 if clip.len() > 1 => (clip_pos[1][p] - pos).norm() / dt,
                    0 => 0.0,
                    _ => (pos - clip_pos[f - 1][p]).norm() / dt,
                };
                if pos.dot(&up) <= height && speed <= speed_limit {
                    targets[f][p] = *lock.get_or_insert(pos);
                    locked_frames += 1;
                } else {
                    lock = None;
                }
            }
        }
    }

    // The problem: pins and the pull towards the clip; the Tracker adds eq. 23's smoothing.
    let mut problem = Problem::new(rig.clone());
    let goals = pins
        .iter()
        .enumerate()
        .map(|(p, (_, l))| problem.add_goal(Goal::position(*l, targets[0][p].into())))
        .collect::<Result<Vec<_>, _>>()?;
    // Σ εᵢ (θᵢ − θ_clip,i)²: the pull towards the clip's own pose, moved every frame. Rotation
    // weights scale with the figure's height squared, as the position rows' costs do with the
    // length unit (a figure of no height, a single point, counts as 1).
    let height = if figure.is_finite() && figure > 0.0 { figure } else { 1.0 };
    let weights: Vec<f64> = (0..rig.dof())
        .map(|d| {
            let rotation = bvh.theta_channel(d).is_none_or(|(_, c)| c.is_rotation());
            if rotation { a.follow_weight * height * height } else { POSITION_FOLLOW }
        })
        .collect();
    let smooth = weights.iter().map(|w| SMOOTHING * w).collect();
    let follow = problem.add_term(Regularization::new(weights, clip[0].clone()))?;
    let options =
        SolverOptions { max_iterations: a.max_iters, cost_decrease_tolerance: FRAME_DECREASE, ..Default::default() };
    // A clip is tracked frame to frame: no restarts, no jumps to other branches.
    let solver = kind.build(&SolverConfig { options: Some(options), restarts: RestartOptions::off() })?;
    let mut tracker = Tracker::with_smoothing_weights(problem, solver, &clip[0], smooth)?;

    let mut out = Vec::with_capacity(clip.len());
    let (mut start, mut last) = (clip[0].clone(), clip[0].clone());
    let (mut max_err, mut total_ns) = (0.0f64, 0u128);
    let mut ticker = crate::progress::Ticker::new("frames", Some(clip.len() as u64));
    for (f, q) in clip.iter().enumerate() {
        ticker.add(1);
        tracker.problem_mut().set_regularization_reference(follow, q)?;
        last.copy_from_slice(tracker.q());
        for (p, g) in goals.iter().enumerate() {
            tracker.set_target(*g, Isometry3::translation(targets[f][p].x, targets[f][p].y, targets[f][p].z))?;
        }
        let t0 = Instant::now();
        // The start: the last solution moved by the clip's own motion since the last frame (the
        // root's path and the limbs off the pins then start where they end).
        if f > 0 {
            for (i, s) in start.iter_mut().enumerate() {
                *s = last[i] + (q[i] - clip[f - 1][i]);
            }
        } else {
            start.copy_from_slice(&last);
        }
        let report = tracker.step_from(&start)?;
        total_ns += t0.elapsed().as_nanos();
        max_err =
            kinetik::kinetik_core::numeric::max_or_nan(report.goal_errors.iter().map(|e| e.position).chain([max_err]));
        out.push(report.q.clone());
    }
    let result = bvh.with_frames(out).map_err(bvh_error)?;
    if !max_err.is_finite() {
        return Err(CliError::internal(format!(
            "a pin error is not finite ({max_err}); this is a bug, please report it"
        )));
    }
    let text = kinetik_bvh::write(&result);
    output.write_all(text.as_bytes()).map_err(|e| CliError::input(format!("{}: cannot write: {e}", output.name())))?;
    output.finish()?;
    crate::say!(
        "{} frames, {} pins ({locked_frames} pin-frames locked), solver {kind}: max pin error {max_err:.3e}, mean {:.1} µs per frame",
        clip.len(),
        pins.len(),
        total_ns as f64 / 1000.0 / clip.len() as f64
    );
    Ok(())
}
