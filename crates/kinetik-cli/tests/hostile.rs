//! Hostile input and the user's files (issue 12): one regression test per class of the
//! adversarial pass. Each says what the old build did; each was seen to fail on it.

mod common;

use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{kinetik, kinetik_ok, urdf_data};

/// A Panda pose target reachable from the zero pose (its FK at θ = 0 by the DH table of
/// docs/design.md: x 0.088, z 0.926, the flange pointing down).
const TARGETS: &str = "x,y,z,qw,qx,qy,qz\n0.088,0,0.926,0,1,0,0\n";

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn s(p: &Path) -> String {
    p.to_str().unwrap().to_owned()
}

/// Exit 2, exactly one line on stderr that contains every `needle`; returns the line.
fn usage_fails(args: &[String], needles: &[&str]) -> String {
    let out = kinetik(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: stderr {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: not one line: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` missing from {err}");
    }
    err
}

fn temporaries(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(".kinetik-"))
        .collect()
}

/// `--out` naming an input, through `./`, a relative path, a symlink or a hard link: refused,
/// and the input is byte for byte what it was. (Old build: the input was overwritten.)
#[test]
fn out_never_names_an_input() {
    let d = dir();
    let t = d.path().join("t.csv");
    std::fs::write(&t, TARGETS).unwrap();
    std::os::unix::fs::symlink(&t, d.path().join("link.csv")).unwrap();
    std::fs::hard_link(&t, d.path().join("hard.csv")).unwrap();
    let configs = d.path().join("c.csv");
    std::fs::write(&configs, "q0,q1,q2,q3,q4,q5,q6\n0,0,0,-1,0,1,0\n").unwrap();
    let spellings = ["t.csv", "./t.csv", "x/../t.csv", "link.csv", "hard.csv"];
    std::fs::create_dir(d.path().join("x")).unwrap();
    for out in spellings {
        let args: Vec<String> =
            ["solve", "--rig", "panda", "--targets", "t.csv", "--out", out].map(String::from).to_vec();
        let o = Command::new(env!("CARGO_BIN_EXE_kinetik")).args(&args).current_dir(d.path()).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--out {out}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("same file as --targets"), "--out {out}: {err}");
        assert_eq!(std::fs::read_to_string(&t).unwrap(), TARGETS, "--out {out} changed the input");
    }
    // Every other input flag.
    let urdf = d.path().join("arm.urdf");
    std::fs::copy(urdf_data("panda.urdf"), &urdf).unwrap();
    let before = std::fs::read(&urdf).unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "fk".into(),
                "--rig".into(),
                "panda".into(),
                "--configs".into(),
                s(&configs),
                "--out".into(),
                s(&configs),
            ],
            "--configs",
        ),
        (
            ["fk", "--urdf", &s(&urdf), "--tip", "panda_link8", "--configs", &s(&configs), "--out", &s(&urdf)]
                .map(String::from)
                .to_vec(),
            "--urdf",
        ),
        (
            ["solve", "--rig", "panda", "--targets", &s(&t), "--init", &s(&configs), "--out", &s(&configs)]
                .map(String::from)
                .to_vec(),
            "--init",
        ),
        (
            ["solve", "--rig", "panda", "--targets", &s(&t), "--prior", &s(&configs), "--out", &s(&configs)]
                .map(String::from)
                .to_vec(),
            "--prior",
        ),
    ];
    let configs_before = std::fs::read(&configs).unwrap();
    for (args, flag) in cases {
        usage_fails(&args, &[&format!("same file as {flag}")]);
    }
    assert_eq!(std::fs::read(&urdf).unwrap(), before);
    assert_eq!(std::fs::read(&configs).unwrap(), configs_before);
    assert!(temporaries(d.path()).is_empty());
}

/// `kinetik retarget --out` naming its `--bvh`: refused, the clip untouched.
#[test]
fn retarget_out_never_names_its_clip() {
    let d = dir();
    let clip = d.path().join("walk.bvh");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinetik-bvh/tests/data");
    let src = std::fs::read_dir(&data)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "bvh"))
        .expect("a BVH test file");
    std::fs::copy(&src, &clip).unwrap();
    let before = std::fs::read(&clip).unwrap();
    std::os::unix::fs::symlink(&clip, d.path().join("same.bvh")).unwrap();
    let out = kinetik(["retarget", "--bvh", &s(&clip), "--pin", "Hips", "--out", &s(&d.path().join("same.bvh"))]);
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("same file as --bvh"));
    assert_eq!(std::fs::read(&clip).unwrap(), before);
}

/// A FIFO (a non-regular file, as `/dev/null` is) is written through and stays a FIFO; the old
/// build renamed a regular file over it. `/dev/full` is an error, exit 2.
#[test]
fn non_regular_outputs_are_written_not_replaced() {
    let d = dir();
    let t = d.path().join("t.csv");
    std::fs::write(&t, TARGETS).unwrap();
    let fifo = d.path().join("pipe");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success(), "mkfifo");
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    kinetik_ok(["solve", "--rig", "panda", "--targets", &s(&t), "--out", &s(&fifo)]);
    let text = reader.join().unwrap();
    assert!(text.starts_with("row,success,"), "{text}");
    assert_eq!(text.lines().count(), 2, "{text}");
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo_like(), "the FIFO was replaced");
    assert!(temporaries(d.path()).is_empty());
    // KINETIK_TEST_NO_DEVICES=1 skips the real devices (for running these tests against an old
    // build, which would replace them).
    let devices = std::env::var_os("KINETIK_TEST_NO_DEVICES").is_none();
    if devices && std::fs::metadata("/dev/full").is_ok_and(|m| !m.is_file()) {
        usage_fails(
            &["solve", "--rig", "panda", "--targets", &s(&t), "--out", "/dev/full"].map(String::from),
            &["/dev/full", "cannot write"],
        );
        assert!(!std::fs::metadata("/dev/full").unwrap().is_file(), "/dev/full was replaced");
    }
    if devices && std::fs::metadata("/dev/null").is_ok_and(|m| !m.is_file()) {
        kinetik_ok(["solve", "--rig", "panda", "--targets", &s(&t), "--out", "/dev/null"]);
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file(), "/dev/null was replaced");
    }
}

trait FifoLike {
    fn is_fifo_like(&self) -> bool;
}

impl FifoLike for std::fs::FileType {
    fn is_fifo_like(&self) -> bool {
        use std::os::unix::fs::FileTypeExt;
        self.is_fifo()
    }
}

/// New outputs honour the umask (0644 under umask 022, 0600 under 077); an existing file keeps
/// its mode (0664 stays 0664). The old build made every output 0600.
#[test]
fn outputs_honour_the_umask_and_keep_a_files_mode() {
    let d = dir();
    let t = d.path().join("t.csv");
    std::fs::write(&t, TARGETS).unwrap();
    let run = |umask: &str, out: &Path| {
        let cmd = format!(
            "umask {umask} && exec '{}' solve --rig panda --targets '{}' --out '{}'",
            env!("CARGO_BIN_EXE_kinetik"),
            t.display(),
            out.display()
        );
        let o = Command::new("sh").arg("-c").arg(cmd).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    let new = d.path().join("new.csv");
    run("022", &new);
    assert_eq!(mode(&new), 0o644);
    let private = d.path().join("private.csv");
    run("077", &private);
    assert_eq!(mode(&private), 0o600);
    let shared = d.path().join("shared.csv");
    std::fs::write(&shared, "old").unwrap();
    std::fs::set_permissions(&shared, std::fs::Permissions::from_mode(0o664)).unwrap();
    let ino = std::fs::metadata(&shared).unwrap().ino();
    run("077", &shared);
    assert_eq!(mode(&shared), 0o664);
    assert_ne!(std::fs::read_to_string(&shared).unwrap(), "old");
    // Replaced atomically (a new inode), not written in place.
    assert_ne!(std::fs::metadata(&shared).unwrap().ino(), ino);
}

/// SIGINT or SIGTERM in the middle of a run leaves no `.kinetik-*.tmp` and no output (old
/// build: the partial temporary stayed). Exit 130.
#[test]
fn an_interrupted_run_leaves_nothing_behind() {
    for signal in ["INT", "TERM"] {
        let d = dir();
        let t = d.path().join("t.csv");
        // Unreachable targets with many restarts: a run of many seconds.
        let mut text = String::from("x,y,z,qw,qx,qy,qz\n");
        for i in 0..20_000 {
            text.push_str(&format!("{},3,3,0,1,0,0\n", i as f64 * 1e-4));
        }
        std::fs::write(&t, text).unwrap();
        let out = d.path().join("out.csv");
        let mut child = Command::new(env!("CARGO_BIN_EXE_kinetik"))
            .args(["solve", "--rig", "panda", "--restarts", "20", "--targets", &s(&t), "--out", &s(&out)])
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let t0 = std::time::Instant::now();
        while temporaries(d.path()).is_empty() {
            assert!(t0.elapsed().as_secs() < 30, "no temporary appeared");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap().success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(130), "SIG{signal}: {status:?}");
        assert!(temporaries(d.path()).is_empty(), "SIG{signal} left {:?}", temporaries(d.path()));
        assert!(!out.exists());
    }
}

/// Usage errors are one line, exit 2, and negative numbers are values: `--scale -1` is refused
/// for being negative, not read as a flag (old build: 3–6 lines of clap output).
#[test]
fn usage_errors_are_one_line() {
    let d = dir();
    let t = d.path().join("t.csv");
    std::fs::write(&t, TARGETS).unwrap();
    let ts = s(&t);
    usage_fails(&["solve", "--rig", "panda", "--targets", &ts, "--out", ""].map(String::from), &["--out"]);
    usage_fails(&["solve", "--rig", "panda", "--targets", &ts].map(String::from), &["--out", "kinetik solve --help"]);
    usage_fails(&["solve", "--bogus"].map(String::from), &["--bogus"]);
    usage_fails(&["frobnicate"].map(String::from), &["frobnicate", "kinetik --help"]);
    usage_fails(&Vec::<String>::new(), &["subcommand"]);
    usage_fails(&["solve", "--max-iters", "-3"].map(String::from), &["-3"]);
    let clip = Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinetik-bvh/tests/data");
    let bvh = std::fs::read_dir(&clip)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "bvh"))
        .unwrap();
    usage_fails(
        &["retarget", "--bvh", &s(&bvh), "--pin", "Hips", "--out", &s(&d.path().join("o.bvh")), "--scale", "-1"]
            .map(String::from),
        &["--scale must be a finite number > 0, got -1"],
    );
    usage_fails(
        &["solve", "--rig", "panda", "--targets", &ts, "--out", &s(&d.path().join("o.csv")), "--pos-tol", "-1e-3"]
            .map(String::from),
        &["--pos-tol must be a finite number ≥ 0, got -0.001"],
    );
    // Help still prints in full, exit 0.
    let h = kinetik(["solve", "--help"]);
    assert_eq!(h.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&h.stdout).lines().count() > 10);
}

/// A 10 MB invalid field is quoted cut, with its length (old build: echoed whole).
#[test]
fn long_fields_are_cut_in_messages() {
    let d = dir();
    let t = d.path().join("t.csv");
    let field = "9".repeat(500_000) + "x";
    std::fs::write(&t, format!("x,y,z,qw,qx,qy,qz\n{field},0,0.9,0,1,0,0\n")).unwrap();
    let err = usage_fails(
        &["solve", "--rig", "panda", "--targets", &s(&t), "--out", &s(&d.path().join("o.csv"))].map(String::from),
        &["t.csv:2", "column `x`", "500001 bytes"],
    );
    assert!(err.len() < 300, "{} bytes: {}", err.len(), &err[..300]);
}

/// Target coordinates beyond ±1e100 (1.3e154 made pos_err inf, exit 0) are refused with the
/// file, line and column; a quaternion with huge components is normalised (old build: "zero").
#[test]
fn huge_numbers_are_refused_or_handled_never_inf() {
    let d = dir();
    let out = d.path().join("o.csv");
    for (v, col) in [("1.3e154", "x"), ("-1e308", "y"), ("2e100", "z")] {
        let t = d.path().join("t.csv");
        let mut row = ["0.088", "0", "0.926", "0", "1", "0", "0"];
        row[["x", "y", "z"].iter().position(|c| *c == col).unwrap()] = v;
        std::fs::write(&t, format!("x,y,z,qw,qx,qy,qz\n{}\n", row.join(","))).unwrap();
        usage_fails(
            &["solve", "--rig", "panda", "--targets", &s(&t), "--out", &s(&out)].map(String::from),
            &["t.csv:2", &format!("column `{col}`"), "beyond"],
        );
        assert!(!out.exists());
    }
    // (1e160, 0, 0, 0) is the identity rotation; as a target it is reachable? Not from the
    // zero pose, but it must be read, solved and written finite.
    let t = d.path().join("q.csv");
    std::fs::write(&t, "x,y,z,qw,qx,qy,qz\n0.088,0,0.926,0,1e160,0,0\n").unwrap();
    kinetik_ok(["solve", "--rig", "panda", "--targets", &s(&t), "--out", &s(&out)]);
    let text = std::fs::read_to_string(&out).unwrap();
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[1], "1", "the scaled quaternion (0,1,0,0) is the zero pose's flange: {text}");
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
}

/// `--targets /dev/zero` (no line break, ever) is refused after MAX_LINE_BYTES instead of being
/// read whole (old build: asked for 4 GB and aborted).
#[test]
fn a_file_without_line_breaks_is_refused_early() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let d = dir();
    let err = usage_fails(
        &["solve", "--rig", "panda", "--targets", "/dev/zero", "--out", &s(&d.path().join("o.csv"))].map(String::from),
        &["/dev/zero:1", "longer than 1048576 bytes"],
    );
    assert!(err.len() < 200);
    let wide = d.path().join("wide.csv");
    let header: Vec<String> = (0..10_001).map(|i| format!("c{i}")).collect();
    std::fs::write(&wide, header.join(",") + "\n").unwrap();
    usage_fails(
        &["fk", "--rig", "panda", "--configs", &s(&wide), "--out", &s(&d.path().join("o.csv"))].map(String::from),
        &["wide.csv:1", "10001 columns"],
    );
}

/// Streaming: more rows than a chunk (4096), with a per-row `--init` file read in step. Each
/// target is the FK of its own init row (computed by `kinetik fk`, checked against the core's
/// independent DH test elsewhere), so a row solved from the right start needs no iteration and
/// returns that start exactly; a misaligned init row would not.
#[test]
fn streamed_rows_stay_in_step_with_their_initial_guesses() {
    let d = dir();
    let n = 4096 + 905;
    let rig = kinetik::rigs::builtin("panda").unwrap();
    let qs = common::random_configs(&rig, n, 7, 1e-3);
    let configs = d.path().join("q.csv");
    common::write_configs(&configs, &qs);
    let targets = d.path().join("t.csv");
    kinetik_ok(["fk", "--rig", "panda", "--configs", &s(&configs), "--out", &s(&targets)]);
    let out = d.path().join("o.csv");
    for threads in ["1", "2"] {
        kinetik_ok([
            "solve",
            "--rig",
            "panda",
            "--targets",
            &s(&targets),
            "--init",
            &s(&configs),
            "--threads",
            threads,
            "--out",
            &s(&out),
        ]);
        let csv = common::Csv::read(&out);
        assert_eq!(csv.rows.len(), n);
        let (q0, it) = (csv.col("q0"), csv.col("iterations"));
        for (i, row) in csv.rows.iter().enumerate() {
            assert_eq!(row[0], i.to_string());
            assert_eq!((row[1].as_str(), row[it].as_str()), ("1", "0"), "row {i} (threads {threads})");
            let q: Vec<f64> = row[q0..].iter().map(|v| v.parse().unwrap()).collect();
            assert_eq!(q, qs[i], "row {i} (threads {threads}) did not start from its own init row");
        }
    }
    // An init file one row short or one row long is an error, and no output appears.
    let short = d.path().join("short.csv");
    common::write_configs(&short, &qs[..n - 1]);
    std::fs::remove_file(&out).unwrap();
    usage_fails(
        &["solve", "--rig", "panda", "--targets", &s(&targets), "--init", &s(&short), "--out", &s(&out)]
            .map(String::from),
        &["short.csv", "fewer"],
    );
    let mut long = qs.clone();
    long.push(qs[0].clone());
    let longf = d.path().join("long.csv");
    common::write_configs(&longf, &long);
    usage_fails(
        &["solve", "--rig", "panda", "--targets", &s(&targets), "--init", &s(&longf), "--out", &s(&out)]
            .map(String::from),
        &["long.csv", "more rows"],
    );
    assert!(!out.exists());
}

/// Finite but huge revolute limits (±1e308: "unlimited" written as a number) made the restart
/// sampler produce inf (hi − lo overflows) and the whole batch was lost. Every row must now be
/// solved and written finite. Targets: FK of configurations within the real Panda limits, so
/// each is reachable.
#[test]
fn huge_revolute_limits_keep_every_row() {
    let d = dir();
    let text = std::fs::read_to_string(urdf_data("panda.urdf")).unwrap();
    // Revolute joints only: a prismatic limit is a length, refused beyond ±1e100.
    let (mut huge, mut revolute) = (String::new(), false);
    for line in text.lines() {
        if line.contains("<joint") {
            revolute = line.contains("type=\"revolute\"");
        }
        if revolute && line.contains("<limit") && line.contains("lower=") {
            let mut l = line.to_owned();
            for (key, v) in [("lower=\"", "-1e308"), ("upper=\"", "1e308")] {
                let a = l.find(key).unwrap() + key.len();
                let b = a + l[a..].find('"').unwrap();
                l.replace_range(a..b, v);
            }
            huge.push_str(&l);
        } else {
            huge.push_str(line);
        }
        huge.push('\n');
    }
    assert!(huge.contains("1e308"));
    let urdf = d.path().join("huge.urdf");
    std::fs::write(&urdf, huge).unwrap();
    let rig = kinetik::rigs::builtin("panda").unwrap();
    let configs = d.path().join("q.csv");
    common::write_configs(&configs, &common::random_configs(&rig, 40, 3, 1e-3));
    let targets = d.path().join("t.csv");
    let base = ["--urdf", &s(&urdf), "--tip", "panda_link8", "--base", "panda_link0"].map(String::from);
    kinetik_ok(["fk"].iter().map(|a| a.to_string()).chain(base.clone()).chain([
        "--configs".into(),
        s(&configs),
        "--out".into(),
        s(&targets),
    ]));
    let out = d.path().join("o.csv");
    for threads in ["1", "2"] {
        kinetik_ok(
            ["solve".to_owned()]
                .into_iter()
                .chain(base.clone())
                .chain(["--targets", &s(&targets), "--out", &s(&out), "--threads", threads].map(String::from)),
        );
        let csv = common::Csv::read(&out);
        assert_eq!(csv.rows.len(), 40);
        for row in &csv.rows {
            for f in row {
                assert!(f.parse::<f64>().is_ok_and(f64::is_finite), "`{f}` in {row:?}");
            }
        }
        let solved = csv.column("success").iter().filter(|v| **v == 1.0).count();
        // As many as with the real limits (40/40 from these seeded starts, 2026-12-17).
        assert_eq!(solved, 40, "{solved}/40 solved with ±1e308 limits");
    }
}

/// `--base` equal to `--tip`, or a chain of only fixed joints, gave exit 0 with 0-DOF rows;
/// now it is refused: "no movable joint between base and tip".
#[test]
fn a_chain_without_a_movable_joint_is_refused() {
    let d = dir();
    let t = d.path().join("t.csv");
    std::fs::write(&t, TARGETS).unwrap();
    let urdf = s(&urdf_data("panda.urdf"));
    for (base, tip) in [("panda_link3", "panda_link3"), ("panda_link7", "panda_link8")] {
        usage_fails(
            &[
                "solve",
                "--urdf",
                &urdf,
                "--base",
                base,
                "--tip",
                tip,
                "--targets",
                &s(&t),
                "--out",
                &s(&d.path().join("o.csv")),
            ]
            .map(String::from),
            &["no movable joint", base, tip],
        );
    }
}

/// Found by an adversarial pass from a fresh clone (after the first round of fixes): each
/// regression here failed on that build.
#[test]
fn second_pass_regressions() {
    let d = dir();
    let t = d.path().join("t.csv");
    std::fs::write(&t, TARGETS).unwrap();
    // `compare --plot` wrote `<stem>.svg` over an input named so.
    let urdf = d.path().join("robot.svg");
    std::fs::copy(urdf_data("panda.urdf"), &urdf).unwrap();
    let before = std::fs::read(&urdf).unwrap();
    usage_fails(
        &[
            "compare",
            "--urdf",
            &s(&urdf),
            "--tip",
            "panda_link8",
            "--count",
            "3",
            "--solvers",
            "lm",
            "--plot",
            &s(d.path()),
        ]
        .map(String::from),
        &["same file as --urdf"],
    );
    assert_eq!(std::fs::read(&urdf).unwrap(), before);
    // A huge `compare --targets` (now `--count`) overflowed or aborted.
    usage_fails(&["compare", "--rig", "two-limb", "--count", "18446744073709551615"].map(String::from), &["--count"]);
    // A closed stdout panicked (exit 101, a backtrace): now exit 141, quietly.
    let mut child = Command::new(env!("CARGO_BIN_EXE_kinetik"))
        .arg("rigs")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before the first line
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(141), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    // `--out FILE/` ran the whole job before failing; now refused first.
    usage_fails(
        &["solve", "--rig", "panda", "--targets", &s(&t), "--out", &format!("{}/", s(&d.path().join("o.csv")))]
            .map(String::from),
        &["ends in `/`"],
    );
    // A dangling symlink was replaced by a regular file; now the file it names is created.
    let link = d.path().join("dl.csv");
    std::os::unix::fs::symlink("made.csv", &link).unwrap();
    kinetik_ok(["solve", "--rig", "panda", "--targets", &s(&t), "--out", &s(&link)]);
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert!(std::fs::read_to_string(d.path().join("made.csv")).unwrap().starts_with("row,"));
    // A CR-only CSV over 1 MiB in all was refused as one long line.
    let cr = d.path().join("cr.csv");
    let mut text = String::from("q0,q1,q2,q3,q4,q5,q6\r");
    while text.len() < (1 << 20) + 1000 {
        text.push_str("0.1,0.2,0.3,-1.5,0.4,1.2,0.5\r");
    }
    std::fs::write(&cr, text).unwrap();
    kinetik_ok(["fk", "--rig", "panda", "--configs", &s(&cr), "--out", &s(&d.path().join("f.csv"))]);
    // A tiny but non-zero quaternion was refused as zero (the huge one was normalised).
    std::fs::write(&t, "x,y,z,qw,qx,qy,qz\n0.088,0,0.926,0,1e-200,0,0\n").unwrap();
    kinetik_ok(["solve", "--rig", "panda", "--targets", &s(&t), "--out", &s(&d.path().join("o.csv"))]);
    // `retarget --scale 1e20` wrote a wrecked clip with exit 0.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../kinetik-bvh/tests/data");
    let bvh = std::fs::read_dir(&data)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "bvh"))
        .unwrap();
    usage_fails(
        &["retarget", "--bvh", &s(&bvh), "--pin", "Hips", "--out", &s(&d.path().join("o.bvh")), "--scale", "1e20"]
            .map(String::from),
        &["--scale must be within"],
    );
}
