//! Animated scenes: `cagefree animate` (glTF morph targets at the key times) and
//! `cagefree render --time`.

use std::path::{Path, PathBuf};

use super::{SCENE_POINTS, cagefree, run_ok, stderr_line, teapot_path, write_args, write_command};

/// A key of the teapot scene: its time, and the two points it moves with their targets.
type Key = (f64, [(usize, [f64; 3]); 2]);

/// The teapot scene's 10 points posed in three keys (at 0, 0.5 and 2 s): the rest pose, then
/// interior point 8 raised and hull point 1 pulled out, then interior point 9 lowered and hull
/// point 6 lifted.
const KEYS: [Key; 3] = [
    (0.0, [(8, [0.0, 1.5, 0.0]), (9, [6.0, 2.0, 0.5])]),
    (0.5, [(8, [0.0, 5.0, 0.0]), (1, [22.0, -9.0, -14.0])]),
    (2.0, [(9, [6.0, -3.0, 2.0]), (6, [-18.0, 13.0, 12.0])]),
];

/// The targets of key `key`, one per point.
fn key_targets(key: usize) -> Vec<[f64; 3]> {
    let mut targets = SCENE_POINTS.to_vec();
    for (point, target) in KEYS[key].1 {
        targets[point] = target;
    }
    targets
}

/// A scene of the teapot: posed by `deformed` (one target per point), and with the three
/// [`KEYS`] as its animation when `animated`.
fn write_posed_scene(path: &Path, handles: &str, deformed: &[[f64; 3]], animated: bool) -> PathBuf {
    let points: Vec<serde_json::Value> = SCENE_POINTS
        .iter()
        .zip(deformed)
        .map(|(rest, deformed)| serde_json::json!({"rest": rest, "deformed": deformed}))
        .collect();
    let mut scene = serde_json::json!({
        "version": 1,
        "mesh": teapot_path(),
        "handles": handles,
        "control_points": points,
    });
    if animated {
        let keys: Vec<serde_json::Value> = (0..KEYS.len())
            .map(|k| serde_json::json!({"time": KEYS[k].0, "deformed": key_targets(k)}))
            .collect();
        scene["animation"] = serde_json::json!({ "keys": keys });
    }
    let text = serde_json::to_string_pretty(&scene).expect("JSON values serialize");
    std::fs::write(path, text).expect("the temporary folder is writable");
    path.to_owned()
}

#[test]
fn animate_writes_each_keys_shape_as_deform_gives_it_at_the_key_times() {
    let dir = tempfile::tempdir().unwrap();
    let teapot = cagefree_core::io::read_mesh(&teapot_path()).unwrap();
    let diagonal = teapot.bounds().map(|(lo, hi)| lo.distance(hi)).unwrap();
    for handles in ["paper", "interpolating"] {
        let scene = write_posed_scene(
            &dir.path().join(format!("animated-{handles}.json")),
            handles,
            &SCENE_POINTS,
            true,
        );
        let glb = dir.path().join(format!("anim-{handles}.glb"));
        run_ok(&write_args("animate", &scene, &glb));

        // Our reader gives the rest mesh; the morph targets are read from the same document.
        let rest = cagefree_core::io::read_mesh(&glb).unwrap();
        assert_eq!(rest.triangles, teapot.triangles);
        let (document, buffers) = {
            let gltf = gltf::Gltf::open(&glb).unwrap();
            let blob = gltf.blob.clone().unwrap();
            (gltf.document, blob)
        };
        let mesh = document.meshes().next().unwrap();
        let primitive = mesh.primitives().next().unwrap();
        let reader = primitive.reader(|_| Some(&buffers[..]));
        let targets: Vec<Vec<[f32; 3]>> = reader
            .read_morph_targets()
            .map(|(positions, _, _)| positions.unwrap().collect())
            .collect();
        assert_eq!(targets.len(), KEYS.len());
        let animation = document.animations().next().unwrap();
        let channel = animation.channels().next().unwrap();
        assert_eq!(
            channel.target().property(),
            gltf::animation::Property::MorphTargetWeights
        );
        let times: Vec<f32> = channel
            .reader(|_| Some(&buffers[..]))
            .read_inputs()
            .unwrap()
            .collect();
        let key_times: Vec<f32> = KEYS.iter().map(|(time, _)| *time as f32).collect();
        assert_eq!(times, key_times, "the sampler's times are the key times");

        for (k, target) in targets.iter().enumerate() {
            let posed = write_posed_scene(
                &dir.path().join(format!("key{k}-{handles}.json")),
                handles,
                &key_targets(k),
                false,
            );
            let deformed_path = dir.path().join(format!("key{k}-{handles}.ply"));
            run_ok(&write_args("deform", &posed, &deformed_path));
            let deformed = cagefree_core::io::read_mesh(&deformed_path).unwrap();
            let worst = rest
                .positions
                .iter()
                .zip(target)
                .zip(&deformed.positions)
                .map(|((r, d), expected)| {
                    (r.as_vec3() + glam::Vec3::from_array(*d))
                        .as_dvec3()
                        .distance(*expected)
                })
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-5 * diagonal,
                "{handles}, key {k}: rest + target is {worst} from deform"
            );
        }
    }
}

#[test]
fn render_at_a_time_is_the_pose_at_that_time() {
    let dir = tempfile::tempdir().unwrap();
    let animated = write_posed_scene(
        &dir.path().join("animated.json"),
        "paper",
        &SCENE_POINTS,
        true,
    );
    let render = |scene: &Path, time: Option<&str>, out: &str| -> Vec<u8> {
        let out = dir.path().join(out);
        let mut args = write_args("render", scene, &out);
        args.extend(["--size", "160x120"]);
        if let Some(time) = time {
            args.extend(["--time", time]);
        }
        run_ok(&args);
        std::fs::read(out).unwrap()
    };
    let posed = |targets: &[[f64; 3]], name: &str| {
        write_posed_scene(&dir.path().join(name), "paper", targets, false)
    };
    for (k, time) in ["0", "0.5", "2"].into_iter().enumerate() {
        let at_key = render(&animated, Some(time), &format!("t{k}.png"));
        let key_pose = render(
            &posed(&key_targets(k), &format!("k{k}.json")),
            None,
            &format!("k{k}.png"),
        );
        assert!(
            at_key == key_pose,
            "render --time {time} differs from key {k}'s pose"
        );
    }
    // Between keys 1 and 2 (at 1.25 s, half way) the targets are the average of both keys'.
    let (one, two) = (key_targets(1), key_targets(2));
    let halfway: Vec<[f64; 3]> = one
        .iter()
        .zip(&two)
        .map(|(a, b)| std::array::from_fn(|i| a[i] + 0.5 * (b[i] - a[i])))
        .collect();
    let between = render(&animated, Some("1.25"), "between.png");
    assert!(between == render(&posed(&halfway, "halfway.json"), None, "halfway.png"));
    assert!(between != render(&animated, Some("0.5"), "again.png"));
    // Outside the keys the first and last poses hold.
    assert!(
        render(&animated, Some("-1"), "before.png") == render(&animated, Some("0"), "zero.png")
    );
    assert!(render(&animated, Some("9"), "after.png") == render(&animated, Some("2"), "end.png"));
}

#[test]
fn animate_and_render_time_refuse_a_scene_without_keys_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let still = write_posed_scene(
        &dir.path().join("still.json"),
        "paper",
        &SCENE_POINTS,
        false,
    );
    let out = dir.path().join("anim.glb");
    let output = write_command("animate", &still, &out);
    let line = stderr_line(&output);
    assert!(
        line.contains("still.json") && line.contains("no \"animation\""),
        "{line}"
    );
    assert!(!out.exists());
    let png = dir.path().join("shot.png");
    let mut args = write_args("render", &still, &png);
    args.extend(["--time", "1"]);
    let output = cagefree(&args);
    assert!(stderr_line(&output).contains("no \"animation\""));
    let animated = write_posed_scene(
        &dir.path().join("animated.json"),
        "paper",
        &SCENE_POINTS,
        true,
    );
    let output = write_command("animate", &animated, Path::new("anim.ply"));
    assert!(stderr_line(&output).contains(".glb"));
    let mut args = write_args("render", &animated, &png);
    args.extend(["--time", "nan"]);
    let output = cagefree(&args);
    assert!(!output.status.success());
}
