//! What the CLI tests share: running the `lightrig` binary.

use std::process::Command;

/// Runs `lightrig ARGS`: (whether it exited with success, its stdout, its
/// stderr).
pub fn lightrig(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lightrig"))
        .args(args)
        .output()
        .expect("run lightrig");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
