//! The `kinetik` CLI's CSV reader (crates/kinetik-cli/src/csvio.rs, compiled in here since the
//! CLI is a binary crate): bytes → a file → `CsvStream` chunks, then every accessor the commands use.
//! Any input must give `Ok` or a `CliError`, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

/// The CLI's error type, as csvio.rs uses it.
#[derive(Debug)]
#[allow(dead_code)]
pub(crate) struct CliError {
    message: String,
}

impl CliError {
    pub fn input(message: impl Into<String>) -> Self {
        CliError { message: message.into() }
    }
}

#[allow(dead_code)]
#[path = "../../crates/kinetik-cli/src/csvio.rs"]
mod csvio;

fuzz_target!(|data: &[u8]| {
    thread_local! {
        static PATH: std::path::PathBuf =
            std::env::temp_dir().join(format!("kinetik-fuzz-csv-{}.csv", std::process::id()));
    }
    PATH.with(|path| {
        std::fs::write(path, data).expect("write the input file");
        // Read as the commands do: in chunks (of 3 rows here, so chunk edges are exercised).
        let Ok(mut stream) = csvio::CsvStream::open(path) else { return };
        loop {
            let Ok(t) = stream.next_table(3) else { return };
            if t.len() == 0 {
                break;
            }
            for n in [0, 2, 7] {
                if let Ok(rows) = t.joint_values(n) {
                    assert!(rows.iter().flatten().all(|v| v.is_finite()));
                }
            }
            for prefix in ["", "hand."] {
                for rot in [true, false] {
                    // An accepted frame is finite, within the length range, and a unit rotation
                    // (issue 12: 1.3e154 and (1e160, 0, 0, 0) slipped through or were refused).
                    if let Ok(frames) = t.frames(prefix, rot) {
                        for f in frames {
                            let p = f.translation.vector;
                            assert!(p.iter().all(|v| v.is_finite() && v.abs() <= kinetik::kinetik_core::LENGTH_LIMIT));
                            assert!((f.rotation.coords.norm() - 1.0).abs() < 1e-12);
                        }
                    }
                }
            }
            let _ = t.numbers(&["x".to_owned(), "q0".to_owned()]);
            let _ = t.column("qw");
        }
    });
});
