//! `kinetik compare`: the table and the convergence plots (SVG and PNG, text drawn with the
//! embedded font).

mod common;

use std::process::Command;

#[test]
fn compare_two_limb_writes_table_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("plots");
    let solvers = ["lm", "gauss-newton", "ccd"];
    let stdout = common::kinetik_ok([
        "compare",
        "--rig",
        "two-limb",
        "--count",
        "5",
        "--restarts",
        "2",
        "--solvers",
        &solvers.join(","),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    // The header names the columns of the contract; one row per solver.
    let header = stdout.lines().find(|l| l.starts_with("rig")).unwrap_or_else(|| panic!("no table header:\n{stdout}"));
    for col in ["solver", "success", "median", "p95", "mean", "iters", "evals"] {
        assert!(header.contains(col), "table header lacks `{col}`: {header}");
    }
    let rows: Vec<&str> = stdout.lines().filter(|l| l.starts_with("two-limb")).collect();
    assert_eq!(rows.len(), solvers.len(), "a row per solver:\n{stdout}");
    for (row, s) in rows.iter().zip(solvers) {
        let fields: Vec<&str> = row.split_whitespace().collect();
        assert!(fields.contains(&s), "row for {s}: {row}");
        let pct = fields.iter().find(|f| f.ends_with('%')).unwrap_or_else(|| panic!("no success % in {row}"));
        let pct: f64 = pct.trim_end_matches('%').parse().unwrap();
        assert!((0.0..=100.0).contains(&pct), "{row}");
        // The numbers after the success column: median, p95, mean µs, iterations, evaluations.
        let nums: Vec<f64> = fields.iter().rev().take(5).map(|f| f.parse().unwrap()).collect();
        assert!(nums.iter().all(|v| v.is_finite() && *v >= 0.0), "{row}");
    }

    let png = std::fs::read(plots.join("two-limb.png")).expect("two-limb.png");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert!(png.len() > 5_000, "a real picture, not {} bytes", png.len());
    let svg = std::fs::read_to_string(plots.join("two-limb.svg")).expect("two-limb.svg");
    assert!(svg.contains("<svg"), "an SVG document");
    let texts = svg.matches("<text").count();
    assert!(texts >= 5, "labels drawn as text: {texts}");
    for label in ["iteration", "cost", "lm", "gauss-newton", "ccd", "two-limb"] {
        assert!(svg.contains(label), "the plot shows `{label}`");
    }
    let mut left: Vec<String> = common::listing(&plots);
    left.retain(|n| n.starts_with('.'));
    assert!(left.is_empty(), "no temporary files left: {left:?}");
}

#[test]
fn compare_plots_into_kinetik_compare_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_kinetik"))
        .args(["compare", "--rig", "two-limb", "--count", "2", "--restarts", "0", "--solvers", "lm"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["two-limb.svg", "two-limb.png"] {
        assert!(dir.path().join("kinetik-compare").join(f).is_file(), "kinetik-compare/{f}");
    }
}

#[test]
fn compare_a_urdf_chain() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = common::urdf_data("panda.urdf");
    let stdout = common::kinetik_ok([
        "compare",
        "--urdf",
        urdf.to_str().unwrap(),
        "--tip",
        "panda_link8",
        "--count",
        "3",
        "--restarts",
        "1",
        "--solvers",
        "lm",
        "--plot",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(stdout.lines().filter(|l| l.split_whitespace().any(|w| w == "lm")).count(), 1, "{stdout}");
    // Named after the file.
    assert!(dir.path().join("panda.svg").is_file() && dir.path().join("panda.png").is_file());
}

/// The plot's legend sits in its own strip right of both panels (issue 15: it hid CCD's
/// plateau): in the PNG, the strip holds the legend's entries (coloured marks at their rows) and
/// nothing else, so no curve, band or axis reaches it and the legend covers no data.
#[test]
fn the_legend_is_outside_the_data() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("p");
    let solvers = ["lm", "gauss-newton", "ccd"];
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_kinetik"))
        .args(["compare", "--rig", "two-limb", "--count", "20", "--solvers", &solvers.join(","), "--plot"])
        .arg(&plots)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let file = std::fs::File::open(plots.join("two-limb.png")).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let (w, h, channels) = (info.width as usize, info.height as usize, info.color_type.samples());
    let white = |x: usize, y: usize| buf[(y * w + x) * channels..][..3].iter().all(|&v| v > 245);
    // The strip: the rightmost 230 px below the 40 px title (compare.rs, `draw`).
    let legend_rows: Vec<usize> = (0..solvers.len()).map(|i| 40 + 60 + 26 * i).collect();
    let near_entry = |y: usize| legend_rows.iter().any(|&r| y + 12 >= r && y <= r + 8);
    for y in 40..h {
        for x in (w - 230)..w {
            assert!(white(x, y) || near_entry(y), "a non-legend pixel at ({x}, {y}) in the legend strip");
        }
    }
    for &r in &legend_rows {
        assert!(((w - 230)..(w - 190)).any(|x| !white(x, r)), "no legend mark at row {r}");
    }
}
