//! End-to-end: `kinetik fk` then `kinetik solve` recovers the poses, checked by running `kinetik fk`
//! again on the solved joint values (an independent check of the solver's own error report);
//! the `--init` modes; and `--threads`.

mod common;

use std::path::Path;

use common::{Csv, kinetik_ok, random_configs, write_configs};

const POS_TOL: f64 = 1e-4;
const ROT_TOL: f64 = 1e-3;

fn p(path: &Path) -> &str {
    path.to_str().expect("UTF-8 temp path")
}

/// The header `solve` must write for `n` joints (`tracking`: with `--init previous`, which adds
/// each row's largest joint change, `max_dq`).
fn solve_header(n: usize, tracking: bool) -> Vec<String> {
    let mut h: Vec<String> =
        ["row", "success", "pos_err", "rot_err", "iterations", "solve_ns"].map(String::from).to_vec();
    if tracking {
        h.push("max_dq".into());
    }
    h.extend(common::q_header(n));
    h
}

/// fk on `configs` into `out`, read back.
fn fk(rig: &str, configs: &Path, out: &Path) -> Csv {
    fk_with(&["--rig", rig], configs, out)
}

/// fk with the rig given by `rig` (`--rig NAME` or `--urdf FILE --tip LINK`).
fn fk_with(rig: &[&str], configs: &Path, out: &Path) -> Csv {
    let mut args = vec!["fk"];
    args.extend_from_slice(rig);
    args.extend(["--configs", p(configs), "--out", p(out)]);
    kinetik_ok(&args);
    let t = Csv::read(out);
    assert_eq!(t.header, ["x", "y", "z", "qw", "qx", "qy", "qz"]);
    t
}

/// Runs solve and checks the shape of its output file and its stdout summary.
fn solve(rig: &str, n: usize, targets: &Path, out: &Path, extra: &[&str]) -> Csv {
    solve_with(&["--rig", rig], n, targets, out, extra)
}

fn solve_with(rig: &[&str], n: usize, targets: &Path, out: &Path, extra: &[&str]) -> Csv {
    let mut args = vec!["solve"];
    args.extend_from_slice(rig);
    args.extend(["--targets", p(targets), "--out", p(out)]);
    args.extend_from_slice(extra);
    let stdout = kinetik_ok(&args);
    assert!(stdout.contains("success") && stdout.contains('%'), "summary: {stdout}");
    for word in ["median", "p95", "mean", "µs"] {
        assert!(stdout.contains(word), "summary lacks `{word}`: {stdout}");
    }
    let t = Csv::read(out);
    let tracking = extra.windows(2).any(|w| w == ["--init", "previous"]);
    assert_eq!(t.header, solve_header(n, tracking));
    let rows = t.column("row");
    assert_eq!(rows, (0..rows.len()).map(|i| i as f64).collect::<Vec<_>>(), "row column in order");
    t
}

/// fk → solve → fk on the solved q: every row succeeds and the recovered tip poses match.
fn round_trip(rig_name: &str, rig: &kinetik::Rig, seed: u64, count: usize, position_only: bool, extra: &[&str]) {
    round_trip_with(&["--rig", rig_name], rig, seed, count, position_only, extra);
}

fn round_trip_with(
    rig_args: &[&str],
    rig: &kinetik::Rig,
    seed: u64,
    count: usize,
    position_only: bool,
    extra: &[&str],
) {
    let rig_name = rig_args.join(" ");
    let rig_name = rig_name.as_str();
    let dir = tempfile::tempdir().unwrap();
    let (configs, poses, solved, check) = (
        dir.path().join("q.csv"),
        dir.path().join("poses.csv"),
        dir.path().join("sol.csv"),
        dir.path().join("check.csv"),
    );
    let n = rig.dof();
    let qs = random_configs(rig, count, seed, 0.05);
    write_configs(&configs, &qs);
    let want = fk_with(rig_args, &configs, &poses).poses();
    assert_eq!(want.len(), count);

    let mut args = vec!["--restarts", "20"];
    if position_only {
        args.extend(["--goal", "position"]);
    }
    args.extend_from_slice(extra);
    let sol = solve_with(rig_args, n, &poses, &solved, &args);
    assert_eq!(sol.rows.len(), count);
    let (success, pos_err, rot_err) = (sol.column("success"), sol.column("pos_err"), sol.column("rot_err"));

    // The solve output has q0..q{n-1} among other columns: fk must take it as is.
    let got = fk_with(rig_args, &solved, &check).poses();
    let limits = rig.limits();
    for (i, q) in sol.qs(n).iter().enumerate() {
        let ctx = format!("{rig_name} row {i} ({})", if position_only { "position" } else { "pose" });
        assert_eq!(success[i], 1.0, "{ctx}: not solved: pos_err {} rot_err {}", pos_err[i], rot_err[i]);
        assert!(pos_err[i] < POS_TOL && rot_err[i] < ROT_TOL, "{ctx}: {} {}", pos_err[i], rot_err[i]);
        for (j, (v, l)) in q.iter().zip(limits).enumerate() {
            assert!(*v >= l.lower && *v <= l.upper, "{ctx}: q{j} = {v} outside [{}, {}]", l.lower, l.upper);
        }
        let d = got[i].distance(&want[i]);
        assert!(d < POS_TOL, "{ctx}: recovered tip {:?} is {d} m from {:?}", got[i].p, want[i].p);
        // The reported error is the real one.
        assert!((d - pos_err[i]).abs() < 1e-9, "{ctx}: pos_err says {} but fk gives {d}", pos_err[i]);
        if position_only {
            assert_eq!(rot_err[i], 0.0, "{ctx}: position goals report no rotation error");
        } else {
            let a = got[i].angle(&want[i]);
            assert!(a < ROT_TOL, "{ctx}: recovered orientation is {a} rad off");
            assert!((a - rot_err[i]).abs() < 1e-6, "{ctx}: rot_err says {} but fk gives {a}", rot_err[i]);
        }
    }
}

#[test]
fn round_trip_panda_pose() {
    round_trip("panda", &kinetik::rigs::panda(), 11, 10, false, &[]);
}

#[test]
fn round_trip_panda_position() {
    round_trip("panda", &kinetik::rigs::panda(), 12, 10, true, &[]);
}

#[test]
fn round_trip_ur5_pose() {
    round_trip("ur5", &kinetik::rigs::ur5(), 13, 10, false, &[]);
}

#[test]
fn round_trip_ur5_position() {
    round_trip("ur5", &kinetik::rigs::ur5(), 14, 10, true, &[]);
}

#[test]
fn round_trip_urdf() {
    let urdf = common::urdf_data("panda.urdf");
    let rig = ["--urdf", urdf.to_str().unwrap(), "--tip", "panda_link8"];
    round_trip_with(&rig, &kinetik::rigs::panda(), 17, 4, false, &[]);
}

#[test]
fn round_trip_from_mid_pose() {
    round_trip("panda", &kinetik::rigs::panda(), 15, 6, false, &["--init", "mid"]);
    round_trip("ur5", &kinetik::rigs::ur5(), 16, 6, true, &["--init", "mid"]);
}

/// The middle of the limits, from the limits themselves.
fn mid(rig: &kinetik::Rig) -> Vec<f64> {
    rig.limits().iter().map(|l| 0.5 * (l.lower + l.upper)).collect()
}

/// A target at the pose of `q` and `--init` naming a start at `q` itself: the solver starts at
/// the answer, so it must return `q` unchanged.
fn starts_at(q: &[f64], init: &[&str]) -> Vec<f64> {
    let dir = tempfile::tempdir().unwrap();
    let (configs, poses, solved) = (dir.path().join("q.csv"), dir.path().join("poses.csv"), dir.path().join("s.csv"));
    write_configs(&configs, &[q.to_vec()]);
    fk("panda", &configs, &poses);
    let mut args = vec!["--restarts", "0"];
    args.extend_from_slice(init);
    let sol = solve("panda", q.len(), &poses, &solved, &args);
    assert_eq!(sol.column("success"), [1.0]);
    assert!(sol.column("iterations")[0] <= 1.0, "started at the answer: {:?}", sol.column("iterations"));
    sol.qs(q.len()).remove(0)
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len());
    for (j, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}: q{j} = {x}, expected {y}");
    }
}

#[test]
fn init_zero_and_mid_start_where_the_contract_says() {
    let rig = kinetik::rigs::panda();
    // The zero pose clipped into the limits: only joint 4 (range [-3.0718, -0.0698]) moves.
    let zero = [0.0, 0.0, 0.0, -0.0698, 0.0, 0.0, 0.0];
    assert_close(&starts_at(&zero, &[]), &zero, 1e-9, "default init (zero)");
    assert_close(&starts_at(&zero, &["--init", "zero"]), &zero, 1e-9, "--init zero");
    let m = mid(&rig);
    assert_close(&starts_at(&m, &["--init", "mid"]), &m, 1e-9, "--init mid");
}

#[test]
fn init_from_file() {
    let rig = kinetik::rigs::panda();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (configs, poses, solved, one) = (d.join("q.csv"), d.join("poses.csv"), d.join("sol.csv"), d.join("one.csv"));
    let qs = random_configs(&rig, 5, 21, 0.05);
    write_configs(&configs, &qs);
    fk("panda", &configs, &poses);
    // One start per target, each the target's own configuration: nothing to do.
    let init = configs.to_str().unwrap();
    let sol = solve("panda", 7, &poses, &solved, &["--init", init, "--restarts", "0"]);
    assert_eq!(sol.column("success"), [1.0; 5]);
    for (i, (got, want)) in sol.qs(7).iter().zip(&qs).enumerate() {
        assert_close(got, want, 1e-9, &format!("row {i} started at its answer"));
        assert!(sol.column("iterations")[i] <= 1.0);
    }
    // One row: every target starts from it. Row 2's configuration solves row 2 at once.
    write_configs(&one, &[qs[2].clone()]);
    let sol = solve("panda", 7, &poses, &solved, &["--init", one.to_str().unwrap(), "--restarts", "0"]);
    assert_close(&sol.qs(7)[2], &qs[2], 1e-9, "row 2 from the one-row init file");
    assert!(sol.column("iterations")[2] <= 1.0);
    let iters = sol.column("iterations");
    assert!(iters.iter().enumerate().any(|(i, &n)| i != 2 && n > 1.0), "the other rows had work to do: {iters:?}");
}

#[test]
fn init_previous_tracks_a_smooth_trajectory() {
    let rig = kinetik::rigs::panda();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (configs, poses, tracked, cold, check) =
        (d.join("q.csv"), d.join("poses.csv"), d.join("prev.csv"), d.join("zero.csv"), d.join("check.csv"));
    let c = mid(&rig);
    let frames = 25;
    let qs: Vec<Vec<f64>> = (0..frames)
        .map(|k| {
            let t = k as f64 / frames as f64 * std::f64::consts::TAU;
            c.iter().enumerate().map(|(j, cj)| cj + 0.3 * (t + j as f64).sin()).collect()
        })
        .collect();
    write_configs(&configs, &qs);
    let want = fk("panda", &configs, &poses).poses();

    let sol = solve("panda", 7, &poses, &tracked, &["--init", "previous", "--restarts", "20"]);
    assert_eq!(sol.column("success"), vec![1.0; frames], "every frame tracked");
    let got = fk("panda", &tracked, &check).poses();
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!(g.distance(w) < POS_TOL && g.angle(w) < ROT_TOL, "frame {i}: {g:?} vs {w:?}");
    }
    // Warm starts: each frame begins at the last one's answer, a small step away, so the path
    // in joint space is continuous and each frame after the first needs few iterations.
    let q = sol.qs(7);
    let max_dq = sol.column("max_dq");
    for k in 1..frames {
        let step = q[k].iter().zip(&q[k - 1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(step < 0.3, "frame {k}: joint-space jump of {step} rad");
        // The reported largest joint change is the one between the rows written.
        assert!((max_dq[k] - step).abs() <= 1e-12 * step.max(1.0), "frame {k}: max_dq {} vs {step}", max_dq[k]);
    }
    let iters = sol.column("iterations");
    let warm: f64 = iters[1..].iter().sum::<f64>() / (frames - 1) as f64;
    let cold_sol = solve("panda", 7, &poses, &cold, &["--init", "zero", "--restarts", "20"]);
    let cold_iters = cold_sol.column("iterations");
    let cold_mean: f64 = cold_iters[1..].iter().sum::<f64>() / (frames - 1) as f64;
    assert!(warm * 2.0 < cold_mean, "warm starts should save iterations: {warm} vs {cold_mean} from zero");
}

#[test]
fn threads_do_not_change_the_answers() {
    let rig = kinetik::rigs::panda();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (configs, poses, one, two) = (d.join("q.csv"), d.join("poses.csv"), d.join("t1.csv"), d.join("t2.csv"));
    write_configs(&configs, &random_configs(&rig, 12, 31, 0.05));
    let mut t = fk("panda", &configs, &poses);
    // Some unreachable targets (2 m out; the Panda reaches under 1.2 m), so success is mixed.
    for i in [1, 6, 7, 10] {
        t.rows[i][0] = "2.0".into();
    }
    let mut s = t.header.join(",") + "\n";
    for r in &t.rows {
        s += &(r.join(",") + "\n");
    }
    std::fs::write(&poses, s).unwrap();
    let args = |threads: &'static str| ["--restarts", "2", "--threads", threads];
    let a = solve("panda", 7, &poses, &one, &args("1"));
    let b = solve("panda", 7, &poses, &two, &args("2"));
    let (sa, sb) = (a.column("success"), b.column("success"));
    assert_eq!(sa, sb, "success column, --threads 1 vs 2");
    assert!(sa.contains(&0.0) && sa.contains(&1.0), "mixed outcomes expected: {sa:?}");
    for i in [1, 6, 7, 10] {
        assert_eq!(sa[i], 0.0, "row {i} is unreachable");
    }
    assert_eq!(a.qs(7), b.qs(7), "the same q for each row whatever the thread count");
    // And a rerun with the same seed repeats itself.
    let c = solve("panda", 7, &poses, &two, &args("1"));
    assert_eq!((c.column("success"), c.qs(7)), (sa, a.qs(7)), "same seed, same answers");
}

#[test]
fn position_targets_by_column_name_with_tolerances_and_iteration_cap() {
    let dir = tempfile::tempdir().unwrap();
    let (targets, out) = (dir.path().join("t.csv"), dir.path().join("s.csv"));
    // Columns found by name, in any order; other columns (a quoted label) ignored; no quaternion.
    std::fs::write(&targets, "label,z,y,x\n\"near, reachable\",0.5,0.1,0.4\nfar,0.5,0,3\n").unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["--goal", "position"];
        args.extend_from_slice(extra);
        solve("panda", 7, &targets, &out, &args)
    };
    // The far target is 3 m out; the Panda's shoulder is at z = 0.333 and the arm reaches
    // about 1 m beyond it, so no solver can get within 1.5 m.
    let far_floor = ((3.0f64).powi(2) + (0.5f64 - 0.333).powi(2)).sqrt() - 1.5;
    for (extra, pos_tol, cap) in [
        (vec!["--max-iters", "3", "--restarts", "0"], 1e-4, 3.0),
        (vec!["--max-iters", "3", "--restarts", "4"], 1e-4, 15.0),
        (vec!["--restarts", "10"], 1e-4, f64::INFINITY),
        (vec!["--restarts", "0", "--pos-tol", "10"], 10.0, f64::INFINITY),
    ] {
        let sol = run(&extra);
        let (ok, err, it) = (sol.column("success"), sol.column("pos_err"), sol.column("iterations"));
        assert_eq!(ok.len(), 2);
        assert!(err[1] > far_floor, "{extra:?}: far target at {} m", err[1]);
        for i in 0..2 {
            assert_eq!(ok[i] == 1.0, err[i] <= pos_tol, "{extra:?} row {i}: success {} with pos_err {}", ok[i], err[i]);
            assert!(it[i] <= cap, "{extra:?} row {i}: {} iterations, cap {cap}", it[i]);
        }
        if extra.contains(&"10") && pos_tol < 1.0 {
            assert_eq!(ok[0], 1.0, "the near target is reachable");
        }
    }
}

#[test]
fn nearest_starts_are_the_default_and_reset_at_each_block() {
    // `--init nearest` (the default) starts a row from the solutions of the nearest earlier rows
    // of its block of 256 (kinetik::nearest::BLOCK), then from the zero pose. So a block's first
    // row is solved exactly as with `--init zero`, later rows differ from it, and the answers
    // do not depend on --threads.
    let rig = kinetik::rigs::panda();
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (configs, poses) = (d.join("q.csv"), d.join("poses.csv"));
    write_configs(&configs, &random_configs(&rig, 300, 77, 0.05));
    fk("panda", &configs, &poses);
    let default = solve("panda", 7, &poses, &d.join("a.csv"), &[]);
    let nearest = solve("panda", 7, &poses, &d.join("b.csv"), &["--init", "nearest", "--threads", "2"]);
    let zero = solve("panda", 7, &poses, &d.join("c.csv"), &["--init", "zero"]);
    assert_eq!(default.qs(7), nearest.qs(7), "the default is nearest, on any --threads");
    assert_eq!(default.column("iterations"), nearest.column("iterations"));
    let (qn, qz) = (nearest.qs(7), zero.qs(7));
    let (itn, itz) = (nearest.column("iterations"), zero.column("iterations"));
    for row in [0, kinetik::nearest::BLOCK] {
        assert_eq!((&qn[row], itn[row]), (&qz[row], itz[row]), "row {row} starts a block: no guess");
    }
    let differ = (1..300).filter(|&i| i != kinetik::nearest::BLOCK && itn[i] != itz[i]).count();
    assert!(differ > 100, "only {differ} rows differ from --init zero: the guesses were not used");
    assert!(nearest.column("success").iter().all(|&s| s == 1.0), "every reachable target solved");
    // Fewer iterations overall, the point of the default (docs/design.md, "Nearest starts").
    assert!(itn.iter().sum::<f64>() < itz.iter().sum::<f64>());
}
