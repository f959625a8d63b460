//! End-to-end tests of the `cagefree` subcommands, run as processes as a user runs them, one
//! file per command or concern; the scenes they share are written here.

mod animate;
mod bad_input;
mod bench;
mod coords;
mod deform;
mod headless;
mod info;
mod outputs;
mod render;
mod smooth_mode;
#[cfg(unix)]
mod stop_signals;
mod units;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `cagefree` binary built with these tests and waits for it.
pub fn cagefree(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cagefree"))
        .args(args)
        .output()
        .expect("the cagefree binary runs")
}

/// Runs `cagefree` and fails unless it succeeded.
pub fn run_ok(args: &[&str]) {
    let output = cagefree(args);
    assert!(output.status.success(), "{args:?}: {output:?}");
}

/// The arguments `<command> --scene <scene> --out <out>`, which a caller may extend.
pub fn write_args<'a>(command: &'a str, scene: &'a Path, out: &'a Path) -> Vec<&'a str> {
    vec![
        command,
        "--scene",
        scene.to_str().expect("a UTF-8 path"),
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ]
}

/// Runs `cagefree <command> --scene <scene> --out <out>`.
pub fn write_command(command: &str, scene: &Path, out: &Path) -> Output {
    cagefree(&write_args(command, scene, out))
}

/// The single line a command printed on stderr (its error, say), failing if it printed more.
pub fn stderr_line(output: &Output) -> String {
    let text = String::from_utf8_lossy(&output.stderr).trim().to_owned();
    assert_eq!(text.lines().count(), 1, "expected one line, got {text:?}");
    text
}

/// The teapot of `assets/`, which the scenes name.
pub fn teapot_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/teapot.obj")
}

/// A scene on the teapot (about 32 x 16 x 20 units): 8 points around it, two interior points, one of them dragged.
pub fn write_scene(dir: &Path, handles: &str) -> PathBuf {
    write_scene_with(dir, handles, "")
}

/// [`write_scene`] with more top-level keys, `keys` (`"coordinates": "smooth",` for example).
pub fn write_scene_with(dir: &Path, handles: &str, keys: &str) -> PathBuf {
    let scene = dir.join("scene.json");
    let json = format!(
        r#"{{"version": 1, "mesh": {:?}, "handles": "{handles}", {keys} "control_points": [
            {{"rest": [-18, -9, -12]}}, {{"rest": [18, -9, -12]}}, {{"rest": [-18, 9, -12]}}, {{"rest": [18, 9, -12]}},
            {{"rest": [-18, -9, 12]}}, {{"rest": [18, -9, 12]}}, {{"rest": [-18, 9, 12]}}, {{"rest": [18, 9, 12]}},
            {{"rest": [0, 1.5, 0], "deformed": [0, 5, 0]}}, {{"rest": [6, 2, 0.5]}}
        ]}}"#,
        teapot_path().display().to_string()
    );
    std::fs::write(&scene, json).expect("the temporary folder is writable");
    scene
}

/// The rest positions of `write_scene`'s control points.
pub const SCENE_POINTS: [[f64; 3]; 10] = [
    [-18.0, -9.0, -12.0],
    [18.0, -9.0, -12.0],
    [-18.0, 9.0, -12.0],
    [18.0, 9.0, -12.0],
    [-18.0, -9.0, 12.0],
    [18.0, -9.0, 12.0],
    [-18.0, 9.0, 12.0],
    [18.0, 9.0, 12.0],
    [0.0, 1.5, 0.0],
    [6.0, 2.0, 0.5],
];

/// A scene on the teapot with control points `rest`, the mesh and the points scaled by `scale`.
pub fn write_scaled_scene(dir: &Path, scale: f64, rest: &[[f64; 3]]) -> PathBuf {
    let obj = std::fs::read_to_string(teapot_path()).expect("the teapot is in assets/");
    let scaled: String = obj
        .lines()
        .map(|line| match line.strip_prefix("v ") {
            Some(xyz) => {
                let v: Vec<String> = xyz
                    .split_whitespace()
                    .map(|x| {
                        format!(
                            "{:e}",
                            x.parse::<f64>()
                                .expect("the teapot's coordinates are numbers")
                                * scale
                        )
                    })
                    .collect();
                format!("v {}\n", v.join(" "))
            }
            None => format!("{line}\n"),
        })
        .collect();
    let mesh = dir.join(format!("teapot-{scale:e}.obj"));
    std::fs::write(&mesh, scaled).expect("the temporary folder is writable");
    let points: Vec<String> = rest
        .iter()
        .map(|p| {
            let [x, y, z] = p.map(|c: f64| c * scale);
            format!(r#"{{"rest": [{x:e}, {y:e}, {z:e}]}}"#)
        })
        .collect();
    let scene = dir.join(format!("scene-{scale:e}.json"));
    let json = format!(
        r#"{{"version": 1, "mesh": {:?}, "control_points": [{}]}}"#,
        mesh.display().to_string(),
        points.join(", ")
    );
    std::fs::write(&scene, json).expect("the temporary folder is writable");
    scene
}

/// The teapot copied into `dir`, with a scene beside it that names the copy.
pub fn scene_with_local_mesh(dir: &Path) -> (PathBuf, PathBuf) {
    let mesh = dir.join("teapot.obj");
    std::fs::copy(teapot_path(), &mesh).expect("the temporary folder is writable");
    let scene = write_scene(dir, "paper");
    let text = std::fs::read_to_string(&scene)
        .expect("the scene was just written")
        .replace(
            &format!("{:?}", teapot_path().display().to_string()),
            "\"teapot.obj\"",
        );
    std::fs::write(&scene, text).expect("the temporary folder is writable");
    (scene, mesh)
}

/// The matrix `cagefree coords` wrote to `path`, row-major.
pub fn read_npy(path: &Path) -> Vec<f64> {
    let bytes = std::fs::read(path).expect("coords wrote its output");
    npyz::NpyFile::new(&bytes[..])
        .and_then(|npy| npy.into_vec())
        .expect("coords writes a valid .npy")
}
