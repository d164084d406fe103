//! The collision flags of `solve` and `distance`: the obstacle file, self-collision, the SRDF,
//! package paths and the margin (docs/collision.md, "CLI").

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use kinetik::collision::{ClearanceTerm, CollisionModel, CollisionOptions, DEFAULT_MU, Obstacle, scene};

use crate::csvio::excerpt;
use crate::source::Loaded;
use crate::{CliError, RigArgs};

/// Collision checking (on with --obstacles or --self-collision; needs --urdf).
#[derive(Args, Clone, Debug, Default)]
pub(crate) struct CollisionArgs {
    /// Obstacles: a CSV with columns shape,x,y,z,qw,qx,qy,qz,sx,sy,sz in the base frame; shape is
    /// sphere (sx = radius), box (sx,sy,sz = full sides), capsule or cylinder (sx = radius,
    /// sy = length along local z), or halfspace (the plane through x,y,z, free side local +z).
    #[arg(long, value_name = "FILE.csv")]
    pub(crate) obstacles: Option<PathBuf>,
    /// Check the robot's links against each other (adjacent links, links that move together,
    /// --srdf's disabled pairs and pairs overlapping at the zero pose are skipped).
    #[arg(long)]
    pub(crate) self_collision: bool,
    /// An SRDF whose <disable_collisions link1 link2> pairs are not checked.
    #[arg(long, value_name = "FILE.srdf")]
    pub(crate) srdf: Option<PathBuf>,
    /// A folder to resolve package://PKG/... mesh names in, as DIR/PKG/... (repeatable; tried
    /// in order, then ROS_PACKAGE_PATH).
    #[arg(long, value_name = "DIR")]
    pub(crate) package_path: Vec<PathBuf>,
    /// The clearance the solver keeps (m); success needs no overlap (clearance ≥ 0).
    #[arg(long, default_value_t = kinetik::collision::DEFAULT_MARGIN, allow_hyphen_values = true)]
    pub(crate) margin: f64,
}

impl CollisionArgs {
    /// Whether collision checking is on.
    pub(crate) fn enabled(&self) -> bool {
        self.obstacles.is_some() || self.self_collision
    }

    /// The input files named, for the output-path check.
    pub(crate) fn inputs(&self) -> Vec<(&'static str, &Path)> {
        let mut v = Vec::new();
        if let Some(o) = &self.obstacles {
            v.push(("--obstacles", o.as_path()));
        }
        if let Some(s) = &self.srdf {
            v.push(("--srdf", s.as_path()));
        }
        v
    }
}

/// The obstacles of a scene file; a bad row is an error naming file:line:column.
pub(crate) fn read_scene(path: &Path) -> Result<Vec<Obstacle>, CliError> {
    // At most one row more than the cap is read: a huge file is refused without holding it.
    let t = crate::csvio::CsvStream::open(path)?.next_table(kinetik::collision::MAX_OBSTACLES + 1)?;
    if t.len() > kinetik::collision::MAX_OBSTACLES {
        return Err(CliError::input(format!(
            "{}: more than {} obstacle rows, the most kinetik checks",
            t.path(),
            kinetik::collision::MAX_OBSTACLES
        )));
    }
    let cols: Vec<usize> = scene::COLUMNS.iter().map(|c| t.column(c)).collect::<Result<_, _>>()?;
    let mut out = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        let at = |col: usize| format!("{}:{}:{}: column `{}`", t.path(), t.line(r), cols[col] + 1, scene::COLUMNS[col]);
        let mut v = [0.0; 10];
        for (i, x) in v.iter_mut().enumerate() {
            let field = t.text(r, cols[i + 1]).trim();
            *x = field
                .parse::<f64>()
                .map_err(|_| CliError::input(format!("{}: `{}` is not a number", at(i + 1), excerpt(field))))?;
        }
        let o = scene::obstacle(t.text(r, cols[0]), &v)
            .map_err(|e| CliError::input(format!("{}: {}", at(e.column), e.message)))?;
        out.push(o);
    }
    Ok(out)
}

/// The collision model for the loaded rig, or `None` when checking is off. Errors: collision
/// flags without --obstacles or --self-collision, a built-in rig, meshes, the SRDF, the scene,
/// and a model with no pair to check.
pub(crate) fn model(
    args: &CollisionArgs,
    rig_args: &RigArgs,
    loaded: &Loaded,
) -> Result<Option<Arc<CollisionModel>>, CliError> {
    if !args.enabled() {
        if args.srdf.is_some() || !args.package_path.is_empty() {
            return Err(CliError::input("--srdf and --package-path work with --obstacles or --self-collision"));
        }
        return Ok(None);
    }
    if !(args.margin.is_finite() && (0.0..=1e3).contains(&args.margin)) {
        return Err(CliError::input(format!("--margin must be a length in [0, 1000] m, got {}", args.margin)));
    }
    let Some(path) = &rig_args.urdf else {
        return Err(CliError::input(
            "collision checking needs the robot's geometry: give --urdf (built-in rigs have none)",
        ));
    };
    let urdf = kinetik::urdf::load_file(path, &kinetik::urdf::LoadOptions::default())
        .map_err(|e| CliError::input(e.to_string()))?;
    let obstacles = match &args.obstacles {
        Some(p) => read_scene(p)?,
        None => Vec::new(),
    };
    let disabled = match &args.srdf {
        Some(p) => kinetik::urdf::load_srdf(p, &urdf).map_err(|e| CliError::input(e.to_string()))?,
        None => Vec::new(),
    };
    let options = CollisionOptions {
        package_paths: args.package_path.clone(),
        ros_package_path: std::env::var("ROS_PACKAGE_PATH").ok(),
        self_collision: args.self_collision,
        disabled,
    };
    let m = CollisionModel::from_urdf(&urdf, &loaded.rig, obstacles, &options)
        .map_err(|e| CliError::input(e.to_string()))?;
    if m.pairs().is_empty() {
        return Err(CliError::input(format!(
            "{}: no pair to check: {} collision bodies on moving links, {} obstacles{}",
            path.display(),
            m.bodies().len(),
            m.obstacles().len(),
            if args.self_collision { ", and no self pair left" } else { "" }
        )));
    }
    if !m.overlapping_at_reference().is_empty() && !crate::progress::quiet() {
        let names: Vec<String> = m.overlapping_at_reference().iter().map(|(a, b)| format!("{a}–{b}")).collect();
        let (n, pairs) = (names.len(), if names.len() == 1 { "pair overlaps" } else { "pairs overlap" });
        eprintln!(
            "note: {n} self {pairs} at the zero pose and not checked (list them in an SRDF to silence this): {}",
            excerpt(&names.join(", "))
        );
    }
    Ok(Some(Arc::new(m)))
}

/// The clearance term for `model` with the margin of `args`.
pub(crate) fn term(model: &Arc<CollisionModel>, args: &CollisionArgs) -> Result<ClearanceTerm, CliError> {
    ClearanceTerm::new(model.clone(), args.margin, DEFAULT_MU).map_err(|e| CliError::input(e.to_string()))
}
