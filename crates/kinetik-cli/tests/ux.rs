//! What a new user meets (issue 15, the parts done so far): `-` for stdin and stdout, numbers in
//! their shortest round-trip form, and the joints table (in reference.rs).

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use kinetik::kinematics::link_pose;

fn run_with_stdin(args: &[&str], input: &str) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kinetik"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    match child.stdin.take().unwrap().write_all(input.as_bytes()) {
        Ok(()) => {}
        // A run that refuses its arguments exits without reading its input: the pipe may close
        // before (or while) the input is written (CI saw it, 2026-12-22).
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        Err(e) => panic!("writing the child's stdin: {e}"),
    }
    child.wait_with_output().unwrap()
}

/// `--targets -` reads stdin and `--out -` writes the rows to stdout, the summary to stderr; the
/// rows equal those of a run on files.
#[test]
fn dash_means_stdin_and_stdout() {
    let d = tempfile::tempdir().unwrap();
    let targets = "x,y,z,qw,qx,qy,qz\n0.088,0,0.926,0,1,0,0\n0.3,0.1,0.5,0,1,0,0\n";
    let out = run_with_stdin(&["solve", "--rig", "panda", "--targets", "-", "--out", "-"], targets);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = String::from_utf8(out.stdout).unwrap();
    assert!(rows.starts_with("row,success,"), "{rows}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("2 targets"));
    let t = d.path().join("t.csv");
    std::fs::write(&t, targets).unwrap();
    let o = d.path().join("o.csv");
    common::kinetik_ok(["solve", "--rig", "panda", "--targets", t.to_str().unwrap(), "--out", o.to_str().unwrap()]);
    let strip = |s: &str| {
        s.lines()
            .map(|l| l.split(',').enumerate().filter(|(i, _)| *i != 5).map(|(_, f)| f).collect::<Vec<_>>().join(","))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        strip(&rows),
        strip(&std::fs::read_to_string(&o).unwrap()),
        "stdin/stdout and files differ (solve_ns aside)"
    );
    // Standard input is read once: two inputs cannot both be `-`. The refusal comes before any
    // input is read: an input larger than a pipe's buffer makes the closed pipe certain.
    let big = format!("{targets}{}", "0.3,0.1,0.5,0,1,0,0\n".repeat(50_000));
    let out = run_with_stdin(&["solve", "--rig", "panda", "--targets", "-", "--init", "-", "--out", "-"], &big);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("standard input"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // No file named `-` appears.
    assert!(!std::path::Path::new("-").exists() && !d.path().join("-").exists());
}

/// Every number is written in the shortest form that reads back to the same f64 (ryu), so
/// parsing the text gives the library's own FK bit for bit, and tiny values are in exponent form
/// (`2.220446049250313e-16`, not 0.000000000000000222…).
#[test]
fn numbers_round_trip_bit_for_bit_in_shortest_form() {
    let rig = kinetik::rigs::panda();
    let tip = rig.link_id(kinetik::rigs::TIP).unwrap();
    let qs = common::random_configs(&rig, 50, 9, 1e-3);
    let mut text = String::from("q0,q1,q2,q3,q4,q5,q6\n");
    for q in &qs {
        text += &(q.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(",") + "\n");
    }
    text += "0.1,0,0,-1,0,1,0\n"; // joint 3 at 0: some orientation entries are rounding-sized
    let mut all = qs.clone();
    all.push(vec![0.1, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0]);
    let out = run_with_stdin(&["fk", "--rig", "panda", "--configs", "-", "--out", "-"], &text);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = String::from_utf8(out.stdout).unwrap();
    let mut saw_exponent = false;
    for (line, q) in rows.lines().skip(1).zip(&all) {
        let x = link_pose(&rig, tip, q).unwrap();
        let (t, r) = (x.translation.vector, x.rotation.quaternion());
        let want = [t.x, t.y, t.z, r.w, r.i, r.j, r.k];
        for (field, w) in line.split(',').zip(want) {
            let v: f64 = field.parse().unwrap();
            assert_eq!(v.to_bits(), w.to_bits(), "`{field}` is not {w:?}");
            assert!(field.len() <= 24, "`{field}` is not in shortest form");
            saw_exponent |= field.contains('e');
        }
    }
    assert!(saw_exponent, "no value needed the exponent form: {rows}");
}

/// Flags mean one thing everywhere (issue 15): `compare` counts with `--count` (and says so when
/// given `--targets`, which names a file in `solve`), `retarget` takes `--tip` as the other
/// commands do (`--pin` stays an alias), and `kinetik solvers` lists every solver.
#[test]
fn flags_mean_one_thing() {
    let out = common::kinetik(["compare", "--rig", "two-limb", "--targets", "5"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--count") && err.lines().count() == 1, "{err}");
    let listed = common::kinetik_ok(["solvers"]);
    for k in kinetik::SolverKind::ALL {
        assert!(listed.lines().any(|l| l.starts_with(k.name())), "{} missing from:\n{listed}", k.name());
    }
    let help = String::from_utf8(common::kinetik(["solve", "--help"]).stdout).unwrap();
    assert!(help.contains("gauss-newton") && help.contains("kinetik solvers"), "{help}");
    let help = String::from_utf8(common::kinetik(["retarget", "--help"]).stdout).unwrap();
    assert!(help.contains("--tip") && help.contains("pin"), "{help}");
}

/// Every command of the README's `kinetik` block runs as pasted (issue 15: the prior example
/// read the fk output, and the files it named did not exist), on the inputs in `examples/`,
/// copied to a temporary folder so the outputs land there.
#[test]
fn the_readme_commands_run_as_pasted() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let block = readme.split("## The `kinetik` command").nth(1).unwrap();
    let block = block.split("```sh\n").nth(1).unwrap().split("```").next().unwrap();
    let d = tempfile::tempdir().unwrap();
    for e in std::fs::read_dir(root.join("examples")).unwrap() {
        let p = e.unwrap().path();
        let to = d.path().join(p.file_name().unwrap());
        if p.is_dir() {
            // A folder of inputs (the collision test arm): linked, read in place.
            std::os::unix::fs::symlink(p.canonicalize().unwrap(), to).unwrap();
        } else {
            std::fs::copy(&p, to).unwrap(); // follows the links
        }
    }
    let joined = block.replace("\\\n", " ");
    let mut ran = 0;
    for line in joined.lines() {
        let cmd = line.split(" #").next().unwrap().trim();
        if cmd.is_empty() || cmd.starts_with("cd ") {
            continue;
        }
        let args: Vec<&str> = cmd.split_whitespace().collect();
        assert_eq!(args[0], "kinetik", "{cmd}");
        let out = Command::new(env!("CARGO_BIN_EXE_kinetik")).args(&args[1..]).current_dir(d.path()).output().unwrap();
        assert!(out.status.success(), "`{cmd}` failed: {}", String::from_utf8_lossy(&out.stderr));
        ran += 1;
    }
    assert!(ran >= 10, "only {ran} commands found in the README block");
}

/// Off a terminal a run reports progress on stderr every few seconds (issue 15: piped runs were
/// silent throughout); `--quiet` silences it. The period is shortened here to 0 s.
#[test]
fn piped_runs_report_progress_unless_quiet() {
    let d = tempfile::tempdir().unwrap();
    let t = d.path().join("t.csv");
    std::fs::write(&t, "x,y,z,qw,qx,qy,qz\n0.088,0,0.926,0,1,0,0\n0.3,0.1,0.5,0,1,0,0\n").unwrap();
    let o = d.path().join("o.csv");
    let run = |quiet: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_kinetik"));
        c.args(["solve", "--rig", "panda", "--targets", t.to_str().unwrap(), "--out", o.to_str().unwrap()]);
        if quiet {
            c.arg("--quiet");
        }
        let out = c.env("KINETIK_PROGRESS_SECS", "0").stderr(Stdio::piped()).output().unwrap();
        assert!(out.status.success());
        String::from_utf8(out.stderr).unwrap()
    };
    let loud = run(false);
    assert!(loud.lines().any(|l| l.starts_with("kinetik: ") && l.contains(" rows, ")), "{loud}");
    assert_eq!(run(true), "", "--quiet printed progress");
}

/// `compare --plot` naming a file, not a folder, fails before the comparison runs (issue 15: it
/// failed only after the whole run): exit 2, one line, and no table on stdout.
#[test]
fn compare_checks_its_plot_folder_before_the_work() {
    let d = tempfile::tempdir().unwrap();
    let file = d.path().join("plots");
    std::fs::write(&file, "a file").unwrap();
    let out = common::kinetik(["compare", "--rig", "panda", "--count", "200", "--plot", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
    assert!(out.stdout.is_empty(), "the comparison ran first: {}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "a file");
}
