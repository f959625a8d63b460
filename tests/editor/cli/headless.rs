//! Runs on a headless machine (no `XDG_RUNTIME_DIR`): nothing printed but errors, nothing left.

use std::path::Path;
use std::process::{Command, Output};

use super::{stderr_line, write_args, write_scene};

/// `cagefree` with the environment of a headless machine (CI, ssh, a container): no
/// `XDG_RUNTIME_DIR`, and temporary files in `tmp`, to see what the run leaves there.
fn cagefree_headless(args: &[&str], tmp: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cagefree"))
        .args(args)
        .env_remove("XDG_RUNTIME_DIR")
        .env("TMPDIR", tmp)
        .output()
        .expect("the cagefree binary runs")
}

#[test]
fn without_xdg_runtime_dir_a_render_prints_nothing_on_stderr_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let out = dir.path().join("shot.png");
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let mut args = write_args("render", &scene, &out);
    args.extend(["--size", "160x120"]);
    let output = cagefree_headless(&args, &tmp);
    assert!(output.status.success(), "{output:?}");
    assert_eq!(String::from_utf8_lossy(&output.stderr), "");
    assert!(image::open(&out).is_ok());
    let left: Vec<_> = std::fs::read_dir(&tmp).unwrap().collect();
    assert!(left.is_empty(), "the run left {left:?}");
}

#[test]
fn without_xdg_runtime_dir_bench_of_a_missing_mesh_prints_only_its_error() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.ply");
    let output = cagefree_headless(
        &["bench", "--runs", "1", missing.to_str().unwrap()],
        dir.path(),
    );
    assert!(!output.status.success());
    let line = stderr_line(&output);
    assert!(
        line.starts_with("cagefree: ") && line.contains("missing.ply"),
        "{line}"
    );
}
