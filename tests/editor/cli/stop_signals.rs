//! Ctrl+C and SIGTERM during a write leave the old output and no temporary.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::write_args;

/// A scene on a generated grid mesh big enough that writing its coordinates takes a while.
fn large_scene(dir: &Path, side: u32) -> PathBuf {
    let vertex =
        |i: u32, j: u32| glam::DVec3::new(f64::from(i), f64::from(j), 0.3 * f64::from((i + j) % 7));
    let mesh = cagefree_core::Mesh {
        positions: (0..side)
            .flat_map(|j| (0..side).map(move |i| vertex(i, j)))
            .collect(),
        triangles: (0..side - 1)
            .flat_map(|j| {
                (0..side - 1).flat_map(move |i| {
                    let corner = j * side + i;
                    [
                        [corner, corner + 1, corner + side],
                        [corner + 1, corner + side + 1, corner + side],
                    ]
                })
            })
            .collect(),
    };
    let mesh_path = dir.join("grid.ply");
    cagefree_core::io::write_mesh(&mesh_path, &mesh, None).expect("the grid is a valid mesh");
    let (low, high) = (-1.0, f64::from(side));
    let mut points: Vec<String> = (0..8)
        .map(|k| {
            let pick = |bit: u32| if k >> bit & 1 == 1 { high } else { low };
            format!(
                "{{\"rest\": [{}, {}, {}]}}",
                pick(0),
                pick(1),
                3.0 * pick(2) / high
            )
        })
        .collect();
    let mut rng = fastrand::Rng::with_seed(16);
    points.extend((0..24).map(|_| {
        let mut inside = |scale: f64| rng.f64() * scale * 0.8 + scale * 0.1;
        format!(
            "{{\"rest\": [{}, {}, {}]}}",
            inside(high),
            inside(high),
            inside(3.0)
        )
    }));
    let scene = dir.join("large.json");
    let json = format!(
        r#"{{"version": 1, "mesh": "grid.ply", "control_points": [{}]}}"#,
        points.join(", ")
    );
    std::fs::write(&scene, json).expect("the temporary folder is writable");
    scene
}

/// Ctrl+C (SIGINT) or SIGTERM while `coords` writes: the old output stays, and no hidden
/// temporary is left beside it. The signal is sent once the temporary is seen in the output
/// folder, i.e. during the write; a run that finished first is retried on a larger scene.
#[test]
fn a_stop_signal_during_the_write_leaves_the_old_file_and_no_temporary() {
    use std::os::unix::process::ExitStatusExt as _;
    let dir = tempfile::tempdir().unwrap();
    let out_folder = dir.path().join("out");
    std::fs::create_dir(&out_folder).unwrap();
    let out = out_folder.join("alpha.npy");
    for (signal, name) in [(2, "INT"), (15, "TERM")] {
        let mut caught = false;
        for side in [400, 700, 1000] {
            let scene = large_scene(dir.path(), side);
            std::fs::write(&out, "old coordinates").unwrap();
            let mut child = Command::new(env!("CARGO_BIN_EXE_cagefree"))
                .args(write_args("coords", &scene, &out))
                .spawn()
                .unwrap();
            let temporary_seen = loop {
                let names: Vec<String> = std::fs::read_dir(&out_folder)
                    .unwrap()
                    .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
                    .collect();
                if names.iter().any(|name| name.starts_with(".alpha.npy.")) {
                    break true;
                }
                if child.try_wait().unwrap().is_some() {
                    break false;
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            };
            if !temporary_seen {
                continue;
            }
            let kill = Command::new("kill")
                .args([format!("-{name}"), child.id().to_string()])
                .status()
                .unwrap();
            assert!(kill.success());
            let status = child.wait().unwrap();
            if status.success() {
                // The write finished between the look and the signal.
                continue;
            }
            assert_eq!(status.signal(), Some(signal), "{status:?}");
            let names: Vec<String> = std::fs::read_dir(&out_folder)
                .unwrap()
                .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            assert_eq!(names, ["alpha.npy"], "SIG{name} left files behind");
            assert_eq!(std::fs::read_to_string(&out).unwrap(), "old coordinates");
            caught = true;
            break;
        }
        assert!(
            caught,
            "no run of coords was still writing when SIG{name} was sent"
        );
    }
}
