//! What every command-line test does: run the binary, read what it said, and check a refusal.
#![allow(dead_code)] // each test file uses its own part

use std::path::Path;
use std::process::{Command, Output};

/// Runs `wbv ARGS` in the current folder.
pub fn wbv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wbv")).args(args).output().expect("run wbv")
}

/// Runs `wbv ARGS` in `cwd`.
pub fn wbv_in(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wbv")).args(args).current_dir(cwd).output().expect("run wbv")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The one JSON object on stdout of a successful run.
pub fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "wbv failed: {}", stderr(o));
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", stdout(o)))
}

/// Asserts a refusal: the exit code, every fragment in the message, and no panic.
pub fn refused(o: &Output, code: i32, fragments: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "exit code; stderr: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    for f in fragments {
        assert!(err.contains(f), "message lacks {f:?}: {err}");
    }
}

/// A failure (exit code 1) with every `needle` in its message, and no panic.
pub fn fails_with(o: &Output, needles: &[&str]) {
    refused(o, 1, needles)
}
