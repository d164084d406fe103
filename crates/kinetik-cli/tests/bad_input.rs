//! Every bad-input case of the contract: exit code 2, one line on stderr naming the file, the
//! line and the column where they apply, nothing on stdout, and no output file: neither a new
//! one, nor a temporary left behind, nor a change to one that was already there.

mod common;

use std::path::{Path, PathBuf};

use common::{kinetik, listing, urdf_data};

struct Files {
    dir: tempfile::TempDir,
}

impl Files {
    fn new() -> Files {
        let f = Files { dir: tempfile::tempdir().unwrap() };
        let configs = "q0,q1,q2,q3,q4,q5,q6\n0,0,0,-1,0,1,0\n";
        f.put("ok.csv", configs);
        f.put("nan.csv", &format!("{configs}0.1,0.2,NaN,-1,0,1,0\n"));
        f.put("abc.csv", &format!("{configs}0.1,0.2,abc,-1,0,1,0\n"));
        f.put("empty_field.csv", &format!("{configs}0.1,0.2,,-1,0,1,0\n"));
        f.put("inf.csv", &format!("{configs}0.1,0.2,inf,-1,0,1,0\n"));
        f.put("six.csv", "q0,q1,q2,q3,q4,q5\n0,0,0,-1,0,1\n");
        f.put("eight.csv", "q0,q1,q2,q3,q4,q5,q6,q7\n0,0,0,-1,0,1,0,0\n");
        f.put("short_row.csv", &format!("{configs}0,0,0,-1,0,1\n"));
        f.put("dup.csv", "q0,q1,q2,q3,q4,q5,q6,q6\n0,0,0,-1,0,1,0,5\n");
        f.put("two_rows.csv", &format!("{configs}{}", &configs[21..]));
        let targets = "x,y,z,qw,qx,qy,qz\n0.3,0,0.5,0,1,0,0\n";
        f.put("t.csv", targets);
        f.put("t3.csv", &format!("{targets}0.3,0.1,0.5,0,1,0,0\n0.3,0.2,0.5,0,1,0,0\n"));
        f.put("t_noqz.csv", "x,y,z,qw,qx,qy\n0.3,0,0.5,0,1,0\n");
        f.put("t_noz.csv", "x,y,qw,qx,qy,qz\n0.3,0,0,1,0,0\n");
        f.put("t_nan.csv", &format!("{targets}0.3,nan,0.5,0,1,0,0\n"));
        f.put("t_word.csv", &format!("{targets}0.3,0.1,0.5,0,one,0,0\n"));
        f
    }

    fn put(&self, name: &str, text: &str) {
        std::fs::write(self.path(name), text).unwrap();
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn s(&self, name: &str) -> String {
        self.path(name).to_str().unwrap().to_owned()
    }
}

/// Runs `args` twice, once with `out` absent and once with it holding other bytes, and checks
/// the failure each time. `names` must all appear in the message.
fn fails(f: &Files, args: &[String], out: Option<&Path>, names: &[String]) {
    for existing in [false, true] {
        let old = b"precious,bytes\n1,2\n";
        if let Some(o) = out {
            if existing {
                std::fs::write(o, old).unwrap();
            } else {
                let _ = std::fs::remove_file(o);
            }
        }
        let before = listing(f.dir.path());
        let run = kinetik(args);
        let (stdout, stderr) = (String::from_utf8_lossy(&run.stdout), String::from_utf8_lossy(&run.stderr));
        let ctx = format!("kinetik {}", args.join(" "));
        assert_eq!(run.status.code(), Some(2), "{ctx}: exit code; stderr: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{ctx}: one line on stderr, got:\n{stderr}");
        assert!(stderr.ends_with('\n'), "{ctx}: the line ends: {stderr:?}");
        assert!(stdout.is_empty(), "{ctx}: nothing on stdout, got:\n{stdout}");
        for n in names {
            assert!(stderr.contains(n.as_str()), "{ctx}: the message should name `{n}`: {stderr}");
        }
        assert_eq!(listing(f.dir.path()), before, "{ctx}: no file created or removed");
        if let Some(o) = out {
            if existing {
                assert_eq!(std::fs::read(o).unwrap(), old, "{ctx}: the existing output is untouched");
            } else {
                assert!(!o.exists(), "{ctx}: no output file");
            }
        }
    }
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

fn fk_fails(f: &Files, rig: &[&str], configs: &str, names: &[String]) {
    let out = f.path("out.csv");
    let mut args = strings(&["fk"]);
    args.extend(strings(rig));
    args.extend(["--configs".into(), f.s(configs), "--out".into(), f.s("out.csv")]);
    fails(f, &args, Some(&out), names);
}

fn solve_fails(f: &Files, targets: &str, extra: &[&str], names: &[String]) {
    let out = f.path("out.csv");
    let mut args = strings(&["solve", "--rig", "panda", "--targets"]);
    args.extend([f.s(targets), "--out".into(), f.s("out.csv")]);
    args.extend(strings(extra));
    fails(f, &args, Some(&out), names);
}

#[test]
fn missing_files() {
    let f = Files::new();
    fk_fails(&f, &["--rig", "panda"], "nowhere.csv", &[f.s("nowhere.csv")]);
    solve_fails(&f, "nowhere.csv", &[], &[f.s("nowhere.csv")]);
    solve_fails(&f, "t.csv", &["--init", &f.s("nowhere.csv")], &[f.s("nowhere.csv")]);
    let urdf = f.s("nowhere.urdf");
    fk_fails(&f, &["--urdf", &urdf, "--tip", "panda_link8"], "ok.csv", std::slice::from_ref(&urdf));
    fails(&f, &strings(&["joints", "--urdf", &urdf, "--tip", "panda_link8"]), None, &[urdf]);
}

#[test]
fn missing_columns() {
    let f = Files::new();
    fk_fails(&f, &["--rig", "panda"], "six.csv", &[f.s("six.csv"), "q6".into()]);
    solve_fails(&f, "t_noqz.csv", &[], &[f.s("t_noqz.csv"), "qz".into()]);
    solve_fails(&f, "t_noz.csv", &["--goal", "position"], &[f.s("t_noz.csv"), "`z`".into()]);
    solve_fails(&f, "t.csv", &["--init", &f.s("six.csv")], &[f.s("six.csv"), "q6".into()]);
}

#[test]
fn bad_numbers_name_file_line_and_column() {
    let f = Files::new();
    for file in ["nan.csv", "abc.csv", "empty_field.csv", "inf.csv"] {
        fk_fails(&f, &["--rig", "panda"], file, &[format!("{}:3", f.s(file)), "q2".into()]);
        solve_fails(&f, "t.csv", &["--init", &f.s(file)], &[format!("{}:3", f.s(file)), "q2".into()]);
    }
    solve_fails(&f, "t_nan.csv", &[], &[format!("{}:3", f.s("t_nan.csv")), "`y`".into()]);
    solve_fails(&f, "t_word.csv", &[], &[format!("{}:3", f.s("t_word.csv")), "qx".into()]);
}

#[test]
fn wrong_joint_count() {
    let f = Files::new();
    // Too few q columns for the Panda's 7 joints, too many, and a row shorter than the header.
    fk_fails(&f, &["--rig", "panda"], "six.csv", &[f.s("six.csv"), "q6".into()]);
    fk_fails(&f, &["--rig", "panda"], "eight.csv", &[f.s("eight.csv"), "q7".into()]);
    fk_fails(&f, &["--rig", "ur5"], "ok.csv", &[f.s("ok.csv"), "q6".into()]);
    fk_fails(&f, &["--rig", "panda"], "short_row.csv", &[format!("{}:3", f.s("short_row.csv"))]);
    // A column given twice: which one is meant is not known.
    fk_fails(&f, &["--rig", "panda"], "dup.csv", &[f.s("dup.csv"), "q6".into()]);
    solve_fails(&f, "t.csv", &["--init", &f.s("eight.csv")], &[f.s("eight.csv"), "q7".into()]);
    // An init file with neither one row nor one per target.
    solve_fails(&f, "t3.csv", &["--init", &f.s("two_rows.csv")], &[f.s("two_rows.csv")]);
}

#[test]
fn unknown_names() {
    let f = Files::new();
    let urdf = urdf_data("panda.urdf").to_str().unwrap().to_owned();
    fk_fails(&f, &["--rig", "panda", "--tip", "no_such_link"], "ok.csv", &["no_such_link".into()]);
    fk_fails(&f, &["--urdf", &urdf, "--tip", "no_such_link"], "ok.csv", &["no_such_link".into()]);
    fk_fails(&f, &["--urdf", &urdf, "--tip", "panda_link8", "--base", "no_base"], "ok.csv", &["no_base".into()]);
    fk_fails(&f, &["--rig", "no-such-rig"], "ok.csv", &["no-such-rig".into()]);
    // --base belongs to --urdf; with --rig it must not be dropped silently.
    fk_fails(&f, &["--rig", "panda", "--base", "base"], "ok.csv", &["--base".into()]);
    solve_fails(&f, "t.csv", &["--tip", "no_such_link"], &["no_such_link".into()]);
    solve_fails(&f, "t.csv", &["--solver", "no-such-solver"], &["no-such-solver".into()]);
    fails(&f, &strings(&["joints", "--rig", "no-such-rig"]), None, &["no-such-rig".into()]);
    fails(&f, &strings(&["joints", "--urdf", &urdf, "--tip", "no_such_link"]), None, &["no_such_link".into()]);
    // compare: nothing drawn, not even the plot folder.
    let plots = f.s("plots");
    for (args, name) in [
        (vec!["compare", "--rig", "no-such-rig", "--count", "2", "--plot", &plots], "no-such-rig"),
        (
            vec!["compare", "--rig", "two-limb", "--solvers", "lm,no-such-solver", "--count", "2", "--plot", &plots],
            "no-such-solver",
        ),
    ] {
        fails(&f, &strings(&args), None, &[name.into()]);
    }
}

#[test]
fn output_that_cannot_be_written_leaves_no_temporary() {
    let f = Files::new();
    std::fs::create_dir(f.path("a_folder")).unwrap();
    let args = strings(&["fk", "--rig", "panda", "--configs", &f.s("ok.csv"), "--out", &f.s("a_folder")]);
    fails(&f, &args, None, &[f.s("a_folder")]);
    let args = strings(&["fk", "--rig", "panda", "--configs", &f.s("ok.csv"), "--out", &f.s("no_folder/out.csv")]);
    fails(&f, &args, None, &[f.s("no_folder/out.csv")]);
}

// A solver that exists but is not compiled in cannot be produced here: the binary under test
// is built with the default `all-solvers` feature, which compiles in every kind kinetik knows.
