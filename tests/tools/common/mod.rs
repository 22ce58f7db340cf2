//! What the tools crate's tests share: the packaged files in dist/ and the
//! `actuator-fmus` binary run as a user's shell runs it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A packaged file; the tools crate sits one level below the repository root.
pub fn dist(name: &str) -> PathBuf {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../dist")
        .join(name);
    assert!(
        path.exists(),
        "{} missing: run scripts/build.sh",
        path.display()
    );
    path
}

/// `actuator-fmus <command> <args>` with a backtrace requested, as a
/// user's shell may have it (no error may show one).
pub fn command(command: &str, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_actuator-fmus"))
        .arg(command)
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("binary runs")
}

/// Standard output of a command that must succeed.
pub fn ok(command_name: &str, args: &[&str]) -> String {
    let o = command(command_name, args);
    assert!(
        o.status.success(),
        "{command_name} {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}
