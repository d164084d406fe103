//! `kinetik`: solve IK from CSV files, run forward kinematics, list rigs and joints, retarget
//! BVH clips, and compare every compiled-in solver on the same seeded targets (`kinetik
//! compare`, the main job).
//!
//! The command-line interface is a contract (see the README); bad input prints one line naming
//! the file, line and column, exits with code 2, and leaves no partial output file.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

mod collide;
mod compare;
mod csvio;
mod output;
mod progress;
mod retarget;
mod solve;
mod source;

/// Prints one line on stdout. A closed pipe (`kinetik rigs | head -1`) ends the process quietly
/// with 141 (128 + SIGPIPE, as a shell reports a command killed by it); any other write error is
/// one line on stderr and exit 2. Never a panic, which `println!` would be.
pub(crate) fn say_line(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{args}").and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(141);
        }
        eprintln!("kinetik: error: cannot write to stdout: {e}");
        std::process::exit(2);
    }
}

/// `println!` for the summaries, through [`say_line`].
macro_rules! say {
    ($($t:tt)*) => { $crate::say_line(format_args!($($t)*)) };
}
pub(crate) use say;

/// An error for the user: one line, and the exit code.
#[derive(Debug, Clone)]
pub(crate) struct CliError {
    message: String,
    code: u8,
}

impl CliError {
    /// Bad input (a file, a column, a name): exit code 2.
    pub fn input(message: impl Into<String>) -> Self {
        CliError { message: message.into(), code: 2 }
    }

    /// A broken invariant of kinetik itself (a bug, not the input): exit code 1.
    pub fn internal(message: impl Into<String>) -> Self {
        CliError { message: message.into(), code: 1 }
    }
}

impl From<kinetik::Error> for CliError {
    fn from(e: kinetik::Error) -> Self {
        CliError::input(e.to_string())
    }
}

impl From<kinetik::kinetik_core::Error> for CliError {
    fn from(e: kinetik::kinetik_core::Error) -> Self {
        CliError::input(e.to_string())
    }
}

#[derive(Parser)]
#[command(
    name = "kinetik",
    version,
    about = "Inverse kinematics: solve, fk, joints, rigs, retarget, compare",
    // `--scale -1` is a value, not a flag: a usage error then says what is wrong with it.
    allow_negative_numbers = true
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
    /// No progress output (off a terminal, a line every 5 s on stderr otherwise).
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Cmd {
    /// List the built-in rigs (name, DOF, links).
    Rigs,
    /// List the solvers (name, what it is good for), one a line, for --solver and --solvers.
    Solvers,
    /// The joints behind the columns q0..q{n-1}, in order: name, type, limits (with units), and
    /// the link each joint moves (parent → child).
    #[command(allow_negative_numbers = true)]
    Joints(JointsArgs),
    /// Forward kinematics: tip poses for the configurations in a CSV file.
    #[command(allow_negative_numbers = true)]
    Fk(FkArgs),
    /// Solve IK for the targets in a CSV file (one goal per --tip).
    #[command(allow_negative_numbers = true)]
    Solve(SolveArgs),
    /// The smallest clearance of kinetik's collision geometry (and its pair) for the
    /// configurations in a CSV file.
    #[command(allow_negative_numbers = true)]
    Distance(DistanceArgs),
    /// Retarget a BVH clip: pin end-effectors where the clip puts them (or lock them while in
    /// contact with the floor), solve every frame warm-started, write a BVH.
    #[command(allow_negative_numbers = true)]
    Retarget(retarget::RetargetArgs),
    /// Run every compiled-in solver on the same seeded reachable targets; print a table and
    /// write convergence plots.
    #[command(allow_negative_numbers = true)]
    Compare(CompareArgs),
}

/// Where the rig comes from.
#[derive(Args, Clone, Debug)]
pub(crate) struct RigArgs {
    /// A URDF file (needs --tip).
    #[arg(long, conflicts_with = "rig")]
    pub(crate) urdf: Option<PathBuf>,
    /// The end-effector link; give it several times for several goals. With --urdf the joints
    /// are those on the union of the chains from the base to every tip, in the file's order
    /// (one tip: base to tip); with --rig the whole rig's joints are kept.
    #[arg(long, value_name = "LINK")]
    pub(crate) tip: Vec<String>,
    /// The base link of the chain (URDF only; default: the file's root link).
    #[arg(long, requires = "urdf")]
    pub(crate) base: Option<String>,
    /// A built-in rig (see `kinetik rigs`).
    #[arg(long)]
    pub(crate) rig: Option<String>,
}

/// `kinetik joints` arguments.
#[derive(Args)]
struct JointsArgs {
    #[command(flatten)]
    rig: RigArgs,
    /// Output format: an aligned table, or CSV (column, name, type, lower, upper, unit, parent,
    /// child) for scripts.
    #[arg(long, value_enum, default_value = "table")]
    format: Format,
}

/// How `joints` prints.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Format {
    /// Aligned columns for reading.
    Table,
    /// Comma-separated values with a header, for scripts.
    Csv,
}

#[derive(Args)]
struct FkArgs {
    #[command(flatten)]
    rig: RigArgs,
    /// Input CSV with a header row and columns q0..q{n-1}.
    #[arg(long)]
    configs: PathBuf,
    /// Output CSV: x,y,z,qw,qx,qy,qz per input row (several --tip: LINK.x,...,LINK.qz for each
    /// tip in --tip order).
    #[arg(long)]
    out: PathBuf,
}

/// Which goal a target row describes.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum GoalArg {
    /// Position and orientation (columns x,y,z,qw,qx,qy,qz).
    Pose,
    /// Position only (columns x,y,z).
    Position,
}

/// The kind of pose prior read from `--prior`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PriorKind {
    /// Σ ε (θ − θ̂)², θ̂ the reference pose nearest to θ.
    Nearest,
    /// w (θ − μ)ᵀ Σ⁻¹ (θ − μ), μ and Σ fitted to the reference poses.
    Gaussian,
}

/// `kinetik solve` arguments.
#[derive(Args, Debug)]
pub(crate) struct SolveArgs {
    #[command(flatten)]
    pub(crate) rig: RigArgs,
    /// Input CSV: a header row; x,y,z and, for pose goals, qw,qx,qy,qz (other columns ignored).
    /// With several --tip every column is prefixed with the link name: LINK.x, ..., LINK.qz.
    #[arg(long)]
    pub(crate) targets: PathBuf,
    /// Output CSV: row,success,pos_err,rot_err,iterations,solve_ns,q0..q{n-1}. With several
    /// --tip, pos_err and rot_err are the largest over the goals and LINK.pos_err,LINK.rot_err
    /// for each tip (in --tip order) come before q0.
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// A goal's weight, LINK=W (W finite, ≥ 0; default 1 for every tip); repeatable. A heavier
    /// goal wins when goals conflict (e.g. feet pinned harder than the hands reach).
    #[arg(long, value_name = "LINK=W")]
    pub(crate) weight: Vec<String>,
    /// A pose prior: a CSV with columns q0..q{n-1}, one reference pose per row.
    #[arg(long, value_name = "FILE.csv")]
    pub(crate) prior: Option<PathBuf>,
    /// The prior's kind: nearest (pull towards the nearest reference pose) or gaussian (mean and
    /// covariance fitted to the rows, at least 2; ridge 1e-6).
    #[arg(long, value_enum, default_value = "nearest", requires = "prior")]
    pub(crate) prior_kind: PriorKind,
    /// The prior's weight (cost units).
    #[arg(long, default_value_t = 1e-3, requires = "prior", allow_hyphen_values = true)]
    pub(crate) prior_weight: f64,
    /// Solver: lm (Levenberg-Marquardt, the default), gauss-newton, ccd (cyclic coordinate
    /// descent), minpack-lm, argmin-gauss-newton, argmin-lbfgs; `kinetik solvers` says what each
    /// is good for.
    #[arg(long, default_value = "lm", long_help = solver_help())]
    pub(crate) solver: String,
    /// Goal type.
    #[arg(long, value_enum, default_value = "pose")]
    pub(crate) goal: GoalArg,
    /// Initial guess: nearest (the default: the solutions of the three nearest earlier rows of
    /// its block of 256 that succeeded, then the zero pose; with --restarts 0 or 1 the zero
    /// pose alone), zero (clipped into the limits), mid (middle of the limits), previous (for
    /// tracking: the previous row's solution plus its change from the row before, unless some
    /// joint changed by more than 0.1; eq. 23 pulls towards the previous row's solution), or a
    /// CSV file with columns q0..q{n-1} (one row, or one per target).
    #[arg(long, default_value = "nearest")]
    pub(crate) init: String,
    /// Restarts when a solve misses the tolerances (0: none; default 50, or 100 with
    /// --obstacles or --self-collision). Each target stops at the first attempt that meets
    /// them; the starts spread out from the initial guess (see README).
    #[arg(long)]
    pub(crate) restarts: Option<usize>,
    /// Seed of the restart sampler (the same input gives the same output, on any --threads).
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// Wall-time budget per target in milliseconds, over all its attempts (default: none).
    #[arg(long, value_name = "MS", allow_hyphen_values = true)]
    pub(crate) time_budget: Option<f64>,
    /// Position tolerance for success (m).
    #[arg(long, default_value_t = 1e-4, allow_hyphen_values = true)]
    pub(crate) pos_tol: f64,
    /// Rotation tolerance for success (rad).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub(crate) rot_tol: f64,
    /// Iteration cap per solve attempt.
    #[arg(long, default_value_t = 100)]
    pub(crate) max_iters: usize,
    /// Threads for batch solving.
    #[arg(long, default_value_t = 1)]
    pub(crate) threads: usize,
    #[command(flatten)]
    pub(crate) collision: collide::CollisionArgs,
}

/// `kinetik distance` arguments.
#[derive(Args)]
pub(crate) struct DistanceArgs {
    #[command(flatten)]
    pub(crate) rig: RigArgs,
    /// Input CSV with columns q0..q{n-1}.
    #[arg(long)]
    pub(crate) configs: PathBuf,
    /// Output CSV: min_dist,link_a,link_b per configuration (the smallest clearance of
    /// kinetik's geometry, m, and its pair; link_b may be `obstacle N`, the scene's N-th row).
    #[arg(long)]
    pub(crate) out: PathBuf,
    #[command(flatten)]
    pub(crate) collision: collide::CollisionArgs,
}

/// `kinetik compare` arguments.
#[derive(Args, Debug)]
pub(crate) struct CompareArgs {
    /// A built-in rig (default: all of them).
    #[arg(long, conflicts_with = "urdf")]
    pub(crate) rig: Option<String>,
    /// A URDF file instead (needs --tip).
    #[arg(long, requires = "tip")]
    pub(crate) urdf: Option<PathBuf>,
    /// The end-effector link for --urdf.
    #[arg(long)]
    pub(crate) tip: Option<String>,
    /// Comma-separated solver names (default: every compiled-in solver).
    #[arg(long, value_delimiter = ',')]
    pub(crate) solvers: Vec<String>,
    /// Targets per rig (a count: `solve --targets` names a file).
    #[arg(long, default_value_t = 200)]
    pub(crate) count: usize,
    /// Not a flag of `compare`: refused with a pointer to --count.
    #[arg(long, hide = true)]
    pub(crate) targets: Option<String>,
    /// Seed of the targets.
    #[arg(long, default_value_t = 2026)]
    pub(crate) seed: u64,
    /// Restarts per solve (default: the library's, 50, or 100 with --obstacles or
    /// --self-collision); every other setting is the library's default.
    #[arg(long)]
    pub(crate) restarts: Option<usize>,
    /// Folder for the convergence plots (SVG and PNG).
    #[arg(long, default_value = "kinetik-compare")]
    pub(crate) plot: PathBuf,
    /// Collision checking for the --urdf case: targets are then FK of configurations at least
    /// --margin clear, and success also needs no overlap.
    #[command(flatten)]
    pub(crate) collision: collide::CollisionArgs,
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.cmd {
        Cmd::Solvers => {
            for (name, what) in SOLVERS {
                let built = name.parse::<kinetik::SolverKind>().is_ok_and(|k| k.is_available());
                say!("{name:<20} {what}{}", if built { "" } else { " (not compiled in)" });
            }
            Ok(())
        }
        Cmd::Rigs => {
            say!("{:<10} {:>4} {:>6}", "rig", "dof", "links");
            for name in kinetik::rigs::BUILTIN_NAMES {
                let rig = kinetik::rigs::builtin(name)?;
                say!("{name:<10} {:>4} {:>6}", rig.dof(), rig.link_count());
            }
            say!("chain-N    (a spatial serial chain of N joints)");
            Ok(())
        }
        Cmd::Joints(args) => {
            let loaded = source::load(&args.rig, false)?;
            let rig = &loaded.rig;
            let rows: Vec<[String; 8]> = rig
                .joints()
                .iter()
                .enumerate()
                .filter_map(|(k, j)| match j.actuation {
                    kinetik::Actuation::Dof(d) => Some((d, k, j)),
                    _ => None,
                })
                .map(|(d, k, j)| {
                    let (kind, unit) = match j.kind {
                        kinetik::JointKind::Prismatic { .. } => ("prismatic", "m"),
                        _ => ("revolute", "rad"),
                    };
                    let l = rig.limits()[d];
                    [
                        format!("q{d}"),
                        j.name.clone(),
                        kind.to_owned(),
                        csvio::num(l.lower),
                        csvio::num(l.upper),
                        unit.to_owned(),
                        rig.links()[j.parent.index()].name.clone(),
                        rig.links()[k + 1].name.clone(),
                    ]
                })
                .collect();
            match args.format {
                Format::Csv => {
                    say!("column,name,type,lower,upper,unit,parent,child");
                    for r in &rows {
                        let quoted: Vec<String> = r.iter().map(|f| csv_field(f)).collect();
                        say!("{}", quoted.join(","));
                    }
                }
                Format::Table => {
                    let head = ["column", "name", "type", "lower", "upper", "unit", "parent → child"];
                    let cells: Vec<[String; 7]> = rows
                        .iter()
                        .map(|r| {
                            [
                                r[0].clone(),
                                r[1].clone(),
                                r[2].clone(),
                                r[3].clone(),
                                r[4].clone(),
                                r[5].clone(),
                                format!("{} → {}", r[6], r[7]),
                            ]
                        })
                        .collect();
                    let width = |c: usize| {
                        cells.iter().map(|r| r[c].chars().count()).chain([head[c].chars().count()]).max().unwrap_or(0)
                    };
                    let w: Vec<usize> = (0..7).map(width).collect();
                    let line = |r: [&str; 7]| {
                        let mut s = String::new();
                        for (c, v) in r.iter().enumerate() {
                            let pad = w[c] - v.chars().count();
                            // Numbers right-aligned, text left-aligned.
                            if c == 3 || c == 4 {
                                s.push_str(&" ".repeat(pad));
                                s.push_str(v);
                            } else {
                                s.push_str(v);
                                if c < 6 {
                                    s.push_str(&" ".repeat(pad));
                                }
                            }
                            if c < 6 {
                                s.push_str("  ");
                            }
                        }
                        s
                    };
                    say!("{}", line(head));
                    for r in &cells {
                        say!("{}", line([&r[0], &r[1], &r[2], &r[3], &r[4], &r[5], &r[6]].map(|x| x.as_str())));
                    }
                }
            }
            Ok(())
        }
        Cmd::Fk(args) => solve::fk(&args.rig, &args.configs, &args.out),
        Cmd::Solve(args) => solve::solve(&args),
        Cmd::Distance(args) => solve::distance(&args),
        Cmd::Retarget(args) => retarget::retarget(&args),
        Cmd::Compare(args) => compare::compare(&args),
    }
}

/// `--solver`'s long help (`kinetik solve --help`): every solver and what it is good for.
fn solver_help() -> String {
    let mut h = String::from("The solver (`kinetik solvers` prints this list):");
    for (name, what) in SOLVERS {
        h.push_str(&format!("\n  {name:<20} {what}"));
    }
    h
}

/// The solvers and what each is good for (the `solvers` command and the --solver help).
const SOLVERS: [(&str, &str); 6] = [
    ("lm", "Levenberg-Marquardt: the default; robust from far starts and at singular poses"),
    ("gauss-newton", "Gauss-Newton: undamped, fastest near a solution, fragile far from one"),
    ("ccd", "cyclic coordinate descent: cheap O(1) substeps, best for position goals on chains"),
    ("minpack-lm", "the levenberg-marquardt crate (MINPACK's LM), for comparison"),
    ("argmin-gauss-newton", "argmin's Gauss-Newton with line search, for comparison"),
    ("argmin-lbfgs", "argmin's L-BFGS on the cost, for comparison"),
];

/// A CSV field, quoted where it holds a separator, quote or line break.
fn csv_field(f: &str) -> String {
    if f.contains([',', '"', '\n', '\r']) { format!("\"{}\"", f.replace('"', "\"\"")) } else { f.to_owned() }
}

/// One line for the user: control characters (a quoted line break in an echoed field) escaped.
fn one_line(message: &str) -> String {
    message.chars().map(|c| if c.is_control() { c.escape_default().to_string() } else { c.to_string() }).collect()
}

/// A usage error from clap as one line, exit 2: clap's first line (without its `error: `), and
/// where to look for the rest. Help and version requests print as clap prints them.
fn usage_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    // clap's message is its lines up to the usage and tips (a list of missing arguments spans
    // several): joined into one.
    let text = e.render().to_string();
    let body: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("tip:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let joined = if body.is_empty() { "invalid usage".to_owned() } else { body.join(" ") };
    let first = joined.strip_prefix("error: ").unwrap_or(&joined);
    let first =
        if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand { "a subcommand is needed" } else { first };
    let sub = std::env::args().nth(1).filter(|a| !a.starts_with('-') && e.kind() != ErrorKind::InvalidSubcommand);
    let help = match sub {
        Some(sub) => format!("kinetik {sub} --help"),
        None => "kinetik --help".to_owned(),
    };
    eprintln!("kinetik: error: {} (see `{}`)", one_line(&crate::csvio::excerpt_long(first)), one_line(&help));
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    output::install_signal_cleanup();
    progress::set_quiet(cli.quiet);
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line, whatever the input echoed into the message (a quoted CSV field may hold
            // a line break): control characters are shown escaped.
            eprintln!("kinetik: error: {}", one_line(&e.message));
            ExitCode::from(e.code)
        }
    }
}
