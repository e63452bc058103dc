//! What every end-to-end test of the `sta` binary needs: run it, and check an answer by the
//! command line's rules (success with JSON or text on stdout, or an exit code with exactly one
//! line on stderr).
//!
//! The test binary declares it once (`tests/cli/main.rs`); each test module uses some of it
//! (`use crate::common;`).

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

/// The `sta` binary of this build, as a command to add arguments, environment or pipes to.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sta"))
}

/// Runs `sta args` with the extra environment `env`.
pub fn sta_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = command();
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run sta")
}

/// Runs `sta args`.
pub fn sta(args: &[&str]) -> Output {
    sta_env(args, &[])
}

/// Runs `sta args`: (exit code, or -1 when killed by a signal; stdout; stderr).
pub fn run(args: &[&str]) -> (i32, String, String) {
    let out = sta(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Stdout of `sta args`, which must succeed.
pub fn ok(args: &[&str]) -> Vec<u8> {
    let out = sta(args);
    assert!(
        out.status.success(),
        "sta {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// Stdout of `sta args` as text; the command must succeed.
pub fn ok_text(args: &[&str]) -> String {
    String::from_utf8(ok(args)).expect("utf-8")
}

/// The JSON on stdout of `sta args`, which must succeed.
pub fn json(args: &[&str]) -> Value {
    serde_json::from_slice(&ok(args)).expect("valid JSON")
}

/// Asserts that `sta args` exits with `code` and exactly one line on stderr, `error: …`, that
/// contains `needle` and is no panic; returns that line.
pub fn fails(args: &[&str], code: i32, needle: &str) -> String {
    let out = sta(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    let cmd = args.join(" ");
    assert_eq!(out.status.code(), Some(code), "sta {cmd}: {err}");
    assert_eq!(err.lines().count(), 1, "sta {cmd}: one line: {err}");
    assert!(
        err.starts_with("error: ") && !err.contains("panicked"),
        "sta {cmd}: {err}"
    );
    assert!(err.contains(needle), "sta {cmd}: {err}");
    err
}

/// [`fails`] with any message.
pub fn fails_with(args: &[&str], code: i32) -> String {
    fails(args, code, "")
}

/// The hoisting move of the hoisting tests, `sta CMD --l 8 --l-final 3 --d 20 --system hanging`
/// (the rope from 8 m to 3 m while the trolley moves 20 m), plus `extra`.
pub fn hoisting(cmd: &'static str, extra: &[&str]) -> Vec<&'static str> {
    let mut a: Vec<&'static str> = vec![
        cmd,
        "--l",
        "8",
        "--l-final",
        "3",
        "--d",
        "20",
        "--system",
        "hanging",
    ];
    for e in extra {
        a.push(Box::leak(e.to_string().into_boxed_str()));
    }
    a
}

/// A path named `name` in a temporary directory of this test binary and process.
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "sta-{}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

pub mod json_diff;
pub mod measured;
pub mod svg;
