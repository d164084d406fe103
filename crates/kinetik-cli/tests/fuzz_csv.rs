//! The CSV readers of `kinetik fk` and `kinetik solve` against damaged input: arbitrary bytes,
//! and valid files with fields, bytes and lines mutated. Whatever the input, the binary exits
//! with 0 or 2 (never a panic's 101, never a signal); on failure it prints one line on stderr
//! and leaves no output file (a fresh one is not created, an existing one is not touched, and no
//! temporary file is left behind).
//!
//! Each case spawns the binary, so the default is 100 cases (about 2 ms each); `PROPTEST_CASES` changes it and
//! `KINETIK_FUZZ_SEED` the seed (scripts/fuzz.sh runs this with more). The generator is the
//! seeded SplitMix64 of `common` (this crate has no proptest), so a failure names its seed and
//! case, and is reproduced by running with those.

mod common;

use std::path::Path;

use common::{Rng, kinetik, listing};

fn cases() -> u64 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(100)
}

fn seed() -> u64 {
    std::env::var("KINETIK_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(2026)
}

struct Gen(Rng);

impl Gen {
    fn below(&mut self, n: usize) -> usize {
        ((self.0.next_f64() * n as f64) as usize).min(n.saturating_sub(1))
    }

    fn chance(&mut self, p: f64) -> bool {
        self.0.next_f64() < p
    }

    fn pick<'a>(&mut self, v: &[&'a str]) -> &'a str {
        v[self.below(v.len())]
    }

    fn number(&mut self) -> String {
        format!("{}", self.0.uniform(-2.0, 2.0))
    }
}

/// Field values that are hard for a reader: not numbers, not finite, huge, odd spellings,
/// quoting, separators and line ends inside fields, non-ASCII.
const WEIRD: &[&str] = &[
    "",
    " ",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "infinity",
    "1e309",
    "-1e309",
    "1e308",
    "4e-324",
    "-0",
    "0x10",
    "1_000",
    "1,5",
    "\"1\"",
    "\"1",
    "1\"",
    "\"\"",
    "\"a,b\"",
    "\"1\n2\"",
    "\r",
    "\n",
    "\t1",
    "１",
    "é",
    "\u{feff}0",
    "q0",
    "x",
    "--1",
    "+1",
    ".5",
    "5.",
    "1e",
    "e5",
    "0.1.2",
    "999999999999999999999999",
    // Finite but huge (issue 12): overflowing norms, quaternions, the ±1e100 length range.
    "1.3e154",
    "-1e308",
    "1e160",
    "1e100",
    "-1e101",
    "1e-320",
];

/// Bytes spliced into files: separators, quotes, line ends, NUL.
const SPICE: &[u8] = b",\"\n\r\0 ;.e-";

const CONFIG_HEADER: &str = "q0,q1,q2,q3,q4,q5,q6";
const TARGET_HEADER: &str = "x,y,z,qw,qx,qy,qz";

/// A valid file: `header` and `rows` rows of `cols` numbers.
fn valid(g: &mut Gen, header: &str, rows: usize) -> Vec<Vec<String>> {
    let cols = header.split(',').count();
    let mut t = vec![header.split(',').map(str::to_owned).collect::<Vec<_>>()];
    for _ in 0..rows {
        let mut r: Vec<String> = (0..cols).map(|_| g.number()).collect();
        if header == TARGET_HEADER {
            r[0] = format!("{}", g.0.uniform(0.2, 0.5)); // mostly reachable for the Panda
            r[3] = "1".into();
        }
        t.push(r);
    }
    t
}

/// A damaged file: a valid one with some fields, headers and lines changed, then maybe some
/// bytes flipped, inserted, deleted or the whole cut short; or arbitrary bytes.
fn damaged(g: &mut Gen, header: &str) -> Vec<u8> {
    if g.chance(0.15) {
        let n = g.below(200);
        return (0..n).map(|_| g.below(256) as u8).collect();
    }
    let rows = 1 + g.below(4);
    let mut t = valid(g, header, rows);
    for _ in 0..g.below(3) {
        // Data rows mostly; the header only by its own mutation.
        let r = 1 + g.below(t.len() - 1);
        match g.below(6) {
            0 | 1 => {
                let c = g.below(t[r].len());
                t[r][c] = g.pick(WEIRD).to_owned();
            }
            2 => {
                let c = g.below(t[r].len());
                t[r].remove(c);
            }
            3 => t[r].push(g.pick(WEIRD).to_owned()),
            4 => {
                let c = g.below(t[0].len());
                t[0][c] = g.pick(&["q0", "x", "qw", "q7", "q99", "", "Q0", " q0 "]).to_owned();
            }
            _ => {
                let line = t[r].clone();
                t.insert(r, line);
            }
        }
    }
    let eol = if g.chance(0.2) { "\r\n" } else { "\n" };
    let mut bytes: Vec<u8> = t.iter().map(|r| r.join(",")).collect::<Vec<_>>().join(eol).into_bytes();
    if g.chance(0.8) {
        bytes.extend_from_slice(eol.as_bytes());
    }
    for _ in 0..if g.chance(0.3) { 1 + g.below(3) } else { 0 } {
        if bytes.is_empty() {
            break;
        }
        let at = g.below(bytes.len());
        match g.below(3) {
            0 => bytes[at] = g.below(256) as u8,
            1 => bytes.insert(at, SPICE[g.below(SPICE.len())]),
            _ => {
                bytes.remove(at);
            }
        }
    }
    if g.chance(0.1) {
        let cut = g.below(bytes.len() + 1);
        bytes.truncate(cut);
    }
    bytes
}

/// Runs `args`, then checks the contract against the output file `out` and the folder.
fn check_run(ctx: &str, dir: &Path, args: &[String], out: &Path, existing: bool) -> bool {
    let old = b"precious,bytes\n1,2\n";
    if existing {
        std::fs::write(out, old).unwrap();
    } else {
        let _ = std::fs::remove_file(out);
    }
    let before = listing(dir);
    let run = kinetik(args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    let code = run.status.code();
    if std::env::var_os("KINETIK_FUZZ_VERBOSE").is_some() {
        println!("{code:?}: {}", stderr.trim_end());
    }
    assert!(matches!(code, Some(0 | 2)), "{ctx}: exit {code:?} (a panic is 101, None a signal); stderr:\n{stderr}");
    if code == Some(2) {
        let lines = stderr.trim_end().lines().count();
        assert!(lines == 1, "{ctx}: one line on stderr, got:\n{stderr}");
        assert!(stderr.starts_with("kinetik: error: "), "{ctx}: {stderr}");
        // Quoted input is cut (a field at most 40 characters): no message near a line's length.
        assert!(stderr.len() < 1000, "{ctx}: a {}-byte message", stderr.len());
        assert_eq!(listing(dir), before, "{ctx}: a file was created or removed");
        if existing {
            assert_eq!(std::fs::read(out).unwrap(), old, "{ctx}: the existing output was changed");
        } else {
            assert!(!out.exists(), "{ctx}: an output file was left");
        }
    } else {
        assert!(out.exists(), "{ctx}: success without an output file");
        // No NaN or inf in any output field (issue 12: 1.3e154 gave pos_err = inf, exit 0).
        let text = std::fs::read_to_string(out).unwrap();
        for field in text.lines().skip(1).flat_map(|l| l.split(',')) {
            if let Ok(v) = field.parse::<f64>() {
                assert!(v.is_finite(), "{ctx}: `{field}` in the output");
            }
        }
        let mut after = listing(dir);
        after.retain(|f| !f.starts_with(".kinetik-"));
        assert_eq!(after.len(), listing(dir).len(), "{ctx}: a temporary file was left");
    }
    code == Some(0)
}

#[test]
fn damaged_csv_files_never_crash_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let (input, out, init) = (dir.path().join("in.csv"), dir.path().join("out.csv"), dir.path().join("init.csv"));
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let seed = seed();
    let mut g = Gen(Rng::new(seed));
    let (mut ok, mut failed) = (0, 0);
    for case in 0..cases() {
        let existing = g.chance(0.3);
        let (args, ctx) = match g.below(4) {
            0 => {
                std::fs::write(&input, damaged(&mut g, CONFIG_HEADER)).unwrap();
                let args = vec![
                    "fk".into(),
                    "--rig".into(),
                    "panda".into(),
                    "--configs".into(),
                    s(&input),
                    "--out".into(),
                    s(&out),
                ];
                (args, "fk")
            }
            1 => {
                std::fs::write(&input, damaged(&mut g, "q0,q1")).unwrap();
                let args = vec![
                    "fk".into(),
                    "--rig".into(),
                    "two-limb".into(),
                    "--configs".into(),
                    s(&input),
                    "--out".into(),
                    s(&out),
                ];
                (args, "fk two-limb")
            }
            2 => {
                std::fs::write(&input, damaged(&mut g, TARGET_HEADER)).unwrap();
                let goal = if g.chance(0.3) { "position" } else { "pose" };
                let args = vec![
                    "solve".into(),
                    "--rig".into(),
                    "panda".into(),
                    "--targets".into(),
                    s(&input),
                    "--out".into(),
                    s(&out),
                    "--goal".into(),
                    goal.into(),
                    "--max-iters".into(),
                    "20".into(),
                ];
                (args, "solve")
            }
            _ => {
                // A valid targets file with a damaged initial-guess file.
                let t = valid(&mut g, TARGET_HEADER, 2);
                let text: String = t.iter().map(|r| r.join(",") + "\n").collect();
                std::fs::write(&input, text).unwrap();
                std::fs::write(&init, damaged(&mut g, CONFIG_HEADER)).unwrap();
                let args = vec![
                    "solve".into(),
                    "--rig".into(),
                    "panda".into(),
                    "--targets".into(),
                    s(&input),
                    "--out".into(),
                    s(&out),
                    "--init".into(),
                    s(&init),
                    "--max-iters".into(),
                    "20".into(),
                ];
                (args, "solve --init")
            }
        };
        let damaged_file = if ctx == "solve --init" { &init } else { &input };
        let bytes = std::fs::read(damaged_file).unwrap();
        let ctx = format!("seed {seed}, case {case} ({ctx}); damaged file {:?}", String::from_utf8_lossy(&bytes));
        if check_run(&ctx, dir.path(), &args, &out, existing) {
            ok += 1;
        } else {
            failed += 1;
        }
        let _ = std::fs::remove_file(&out);
    }
    println!("fuzz_csv: {} cases (seed {seed}): {ok} accepted, {failed} rejected", cases());
}

#[test]
fn a_quoted_line_break_keeps_the_error_on_one_line() {
    // Found by `damaged_csv_files_never_crash_the_cli` (seed 77, case 37). The message names the
    // field as it is (csvio.rs, `Table::number`: "`{field}` is not a number"); the contract is
    // one line on stderr, so the field should be escaped (e.g. with `{field:?}`).
    let dir = tempfile::tempdir().unwrap();
    let (input, out) = (dir.path().join("in.csv"), dir.path().join("out.csv"));
    std::fs::write(&input, "q0,q1\n0.1,\"1\n2\"\n").unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_owned();
    let run = kinetik(["fk", "--rig", "two-limb", "--configs", &s(&input), "--out", &s(&out)]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2));
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line on stderr, got:\n{stderr}");
}
