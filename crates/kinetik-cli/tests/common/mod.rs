//! Helpers shared by the `kinetik` end-to-end tests: run the binary, write and read CSV files,
//! and a seeded generator of its own (so the test data does not come from the code under test).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The data folder of the URDF crate (files written from published robot parameters).
pub fn urdf_data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinetik-urdf/tests/data").join(name)
}

/// The FK reference table of the core crate (an independent pure-Python DH product).
pub fn fk_arms_csv() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinetik-core/tests/data/fk_arms.csv")
}

/// Runs `kinetik` with `args` and returns its output.
pub fn kinetik<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_kinetik")).args(args).output().expect("run the kinetik binary")
}

/// Runs `kinetik` and asserts it succeeded; returns stdout.
pub fn kinetik_ok<I, S>(args: I) -> String
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let args: Vec<std::ffi::OsString> = args.into_iter().map(|a| a.as_ref().to_owned()).collect();
    let out = kinetik(&args);
    assert!(
        out.status.success(),
        "kinetik {:?} failed with {:?}\nstderr: {}",
        args,
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// Writes a CSV file with `header` and numeric `rows` (full round-trip precision).
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        let fields: Vec<String> = r.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&fields.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).expect("write a test CSV");
}

/// `q0..q{n-1}`.
pub fn q_header(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("q{i}")).collect()
}

/// Writes configurations under the header `q0..q{n-1}`.
pub fn write_configs(path: &Path, qs: &[Vec<f64>]) {
    let h = q_header(qs[0].len());
    let h: Vec<&str> = h.iter().map(String::as_str).collect();
    write_csv(path, &h, qs);
}

/// A CSV file read back: header and every field as a string.
pub struct Csv {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    pub fn read(path: &Path) -> Csv {
        let mut rdr = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
        let header = rdr.headers().expect("header").iter().map(str::to_owned).collect();
        let rows = rdr.records().map(|r| r.expect("record").iter().map(str::to_owned).collect()).collect();
        Csv { header, rows }
    }

    pub fn col(&self, name: &str) -> usize {
        self.header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }

    /// The named columns of every row, as numbers.
    pub fn numbers(&self, names: &[&str]) -> Vec<Vec<f64>> {
        let cols: Vec<usize> = names.iter().map(|n| self.col(n)).collect();
        self.rows
            .iter()
            .map(|r| cols.iter().map(|&c| r[c].parse::<f64>().unwrap_or_else(|e| panic!("`{}`: {e}", r[c]))).collect())
            .collect()
    }

    /// One column as numbers.
    pub fn column(&self, name: &str) -> Vec<f64> {
        self.numbers(&[name]).into_iter().map(|r| r[0]).collect()
    }

    /// The q columns of every row.
    pub fn qs(&self, n: usize) -> Vec<Vec<f64>> {
        let h = q_header(n);
        self.numbers(&h.iter().map(String::as_str).collect::<Vec<_>>())
    }

    /// Poses `x,y,z,qw,qx,qy,qz`.
    pub fn poses(&self) -> Vec<Pose> {
        self.numbers(&["x", "y", "z", "qw", "qx", "qy", "qz"])
            .into_iter()
            .map(|v| Pose { p: [v[0], v[1], v[2]], q: [v[3], v[4], v[5], v[6]] })
            .collect()
    }
}

/// A tip pose as the CLI prints it: position and unit quaternion (w, x, y, z).
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    pub p: [f64; 3],
    pub q: [f64; 4],
}

impl Pose {
    pub fn distance(&self, o: &Pose) -> f64 {
        (0..3).map(|i| (self.p[i] - o.p[i]).powi(2)).sum::<f64>().sqrt()
    }

    /// Angle between the two orientations (the quaternions need not share a sign).
    pub fn angle(&self, o: &Pose) -> f64 {
        let dot: f64 = (0..4).map(|i| self.q[i] * o.q[i]).sum::<f64>().abs();
        let n = |q: &[f64; 4]| q.iter().map(|v| v * v).sum::<f64>().sqrt();
        2.0 * (dot / (n(&self.q) * n(&o.q))).min(1.0).acos()
    }

    /// Rotation matrix of the (unit) quaternion, row-major.
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        let [w, x, y, z] = self.q;
        [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
            [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
            [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
        ]
    }
}

/// The project's seeded generator (SplitMix64, itself checked against the published reference
/// sequence in kinetik-core); the same numbers as the copy these tests used to carry.
pub use kinetik::sampling::SplitMix64 as Rng;

/// `count` configurations of `rig`, uniform within its limits shrunk by `margin` on each side
/// (unbounded joints: within ±π).
pub fn random_configs(rig: &kinetik::Rig, count: usize, seed: u64, margin: f64) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            rig.limits()
                .iter()
                .map(|l| {
                    let (lo, hi) =
                        if l.is_bounded() { (l.lower, l.upper) } else { (-std::f64::consts::PI, std::f64::consts::PI) };
                    rng.uniform(lo + margin, hi - margin)
                })
                .collect()
        })
        .collect()
}

/// Every file name in `dir`, sorted.
pub fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into())
        .collect();
    v.sort();
    v
}

/// The joint names of `kinetik joints --format csv` output (column `name`), in order.
pub fn joint_names(csv_text: &str) -> Vec<String> {
    let mut lines = csv_text.lines();
    assert_eq!(lines.next(), Some("column,name,type,lower,upper,unit,parent,child"), "{csv_text}");
    lines.map(|l| l.split(',').nth(1).expect("a name field").to_owned()).collect()
}
