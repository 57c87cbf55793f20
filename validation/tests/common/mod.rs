//! Helpers shared by the integration tests (`mod common;` in each test file that uses them).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `validation` binary of this build.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_validation"))
}

/// An empty folder `validation-NAME-PID` in the temporary directory (removed first if a
/// run before left it).
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("validation-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A file's bytes; a missing file fails the test with its path.
pub fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}
