//! Mesh files: where a URDF's `<mesh filename>` is, and its vertices.
//!
//! Only the vertices matter (a capsule that contains them contains the mesh), so STL (binary
//! and ASCII, through `stl_io`'s triangle stream) and OBJ (its `v` lines) are read as point
//! sets; other formats are an error that says which are read.

use std::collections::HashSet;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use kinetik_core::LENGTH_LIMIT;
use kinetik_core::nalgebra::{Point3, Vector3};

/// The largest mesh file read (bytes): 512 MiB, far above real collision meshes (a few MB).
pub const MAX_MESH_BYTES: u64 = 512 << 20;

/// The most distinct vertices a mesh may have: 4 million (a fine visual mesh has a few hundred
/// thousand; collision meshes, hundreds).
pub const MAX_VERTICES: usize = 4_000_000;

/// Where a mesh file name may point, in the order tried.
///
/// - `package://PKG/REST`: `DIR/PKG/REST` for each `--package-path DIR`, then for each entry of
///   `ROS_PACKAGE_PATH`; and `DIR/REST` where `DIR` itself is named `PKG`.
/// - `file://PATH`: `PATH`.
/// - A relative path: against the URDF's folder. An absolute path: itself.
pub fn candidates(
    filename: &str,
    urdf_dir: &Path,
    package_paths: &[PathBuf],
    ros_package_path: Option<&str>,
) -> Vec<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (pkg, tail) = rest.split_once('/').unwrap_or((rest, ""));
        let mut dirs: Vec<PathBuf> = package_paths.to_vec();
        if let Some(ros) = ros_package_path {
            dirs.extend(ros.split(':').filter(|s| !s.is_empty()).map(PathBuf::from));
        }
        let mut out = Vec::new();
        for d in &dirs {
            out.push(d.join(pkg).join(tail));
            if d.file_name().is_some_and(|n| n == pkg) {
                out.push(d.join(tail));
            }
        }
        return out;
    }
    if let Some(path) = filename.strip_prefix("file://") {
        return vec![PathBuf::from(path)];
    }
    let p = Path::new(filename);
    if p.is_absolute() { vec![p.to_path_buf()] } else { vec![urdf_dir.join(p)] }
}

/// The vertices of the mesh at `path`, scaled by `scale` (duplicates removed).
pub fn read_vertices(path: &Path, scale: &Vector3<f64>) -> Result<Vec<Point3<f64>>, String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file".into());
    }
    if meta.len() > MAX_MESH_BYTES {
        return Err(format!("{} bytes, more than the {MAX_MESH_BYTES} read", meta.len()));
    }
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let raw = match ext.as_deref() {
        Some("stl") => read_stl(path)?,
        Some("obj") => read_obj(path)?,
        other => {
            return Err(format!(
                "mesh format {} is not read: convert it to STL (binary or ASCII) or OBJ",
                other.map_or_else(|| "without an extension".to_owned(), |e| format!(".{e}"))
            ));
        }
    };
    if raw.is_empty() {
        return Err("the mesh has no vertices".into());
    }
    let mut out = Vec::with_capacity(raw.len());
    for v in raw {
        let p = Point3::new(v[0] * scale.x, v[1] * scale.y, v[2] * scale.z);
        if !p.iter().all(|x| x.is_finite() && x.abs() <= LENGTH_LIMIT) {
            return Err(format!("a vertex is not a finite length within ±{LENGTH_LIMIT:e} m: {:?}", v));
        }
        out.push(p);
    }
    Ok(out)
}

fn read_stl(path: &Path) -> Result<Vec<[f64; 3]>, String> {
    let mut f = BufReader::new(File::open(path).map_err(|e| e.to_string())?);
    let reader = stl_io::create_stl_reader(&mut f).map_err(|e| format!("not an STL file: {e}"))?;
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for (i, t) in reader.enumerate() {
        let t = t.map_err(|e| format!("triangle {}: {e} (truncated or malformed STL)", i + 1))?;
        for v in t.vertices {
            let key = [v.0[0].to_bits(), v.0[1].to_bits(), v.0[2].to_bits()];
            if seen.insert(key) {
                if out.len() == MAX_VERTICES {
                    return Err(format!("more than {MAX_VERTICES} vertices"));
                }
                out.push([f64::from(v.0[0]), f64::from(v.0[1]), f64::from(v.0[2])]);
            }
        }
    }
    Ok(out)
}

fn read_obj(path: &Path) -> Result<Vec<[f64; 3]>, String> {
    let f = BufReader::new(File::open(path).map_err(|e| e.to_string())?);
    let mut out = Vec::new();
    for (i, line) in f.lines().enumerate() {
        let line = line.map_err(|e| format!("line {}: {e}", i + 1))?;
        let mut it = line.split_whitespace();
        if it.next() != Some("v") {
            continue;
        }
        let mut v = [0.0; 3];
        for x in &mut v {
            *x = it
                .next()
                .and_then(|s| s.parse::<f64>().ok())
                .ok_or_else(|| format!("line {}: a vertex needs three numbers", i + 1))?;
        }
        if out.len() == MAX_VERTICES {
            return Err(format!("more than {MAX_VERTICES} vertices"));
        }
        out.push(v);
    }
    Ok(out)
}
