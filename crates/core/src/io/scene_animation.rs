//! The `animation` field of a scene file: keys of control-point targets over time.
//!
//! ```json
//! "animation": {"keys": [{"time": 0.0, "deformed": [[0, 0, 0], [1, 0, 0], ...]},
//!                        {"time": 1.5, "deformed": [[0, 0.2, 0], [1, 0, 0], ...]}]}
//! ```
//! `time` is in seconds, 0 or later, strictly ascending; `deformed` has one position per
//! control point, in the order of `control_points`.

use crate::animation::{Animation, AnimationError, PoseKey};
use glam::DVec3;
use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AnimationFile {
    keys: Vec<KeyFile>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct KeyFile {
    time: f64,
    deformed: Vec<[f64; 3]>,
}

impl AnimationFile {
    pub(super) fn new(animation: &Animation) -> Self {
        Self {
            keys: animation
                .keys()
                .iter()
                .map(|key| KeyFile {
                    time: key.time_s,
                    deformed: key.targets.iter().map(|p| p.to_array()).collect(),
                })
                .collect(),
        }
    }

    /// The checked animation of a scene with `point_count` control points.
    pub(super) fn into_animation(self, point_count: usize) -> Result<Animation, AnimationError> {
        let keys = self
            .keys
            .into_iter()
            .map(|key| PoseKey {
                time_s: key.time,
                targets: key.deformed.into_iter().map(DVec3::from_array).collect(),
            })
            .collect();
        Animation::new(keys, point_count)
    }
}

#[cfg(test)]
mod tests {
    use crate::io::scene::Description;
    use std::path::Path;

    const POINTS: &str = r#""control_points": [{"rest": [0, 0, 0]}, {"rest": [1, 0, 0]}]"#;

    fn scene(animation: &str) -> String {
        format!(r#"{{"version": 1, "mesh": "m.obj", {POINTS}{animation}}}"#)
    }

    fn error(animation: &str) -> String {
        Description::parse(&scene(animation), Path::new("anim.json"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn keys_round_trip_and_scenes_without_them_save_without_the_field() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        let text = scene(
            r#", "animation": {"keys": [{"time": 0, "deformed": [[0, 0, 0], [1, 0, 0]]},
                {"time": 1.25, "deformed": [[0, 0.5, 0], [1, 0, 2]]}]}"#,
        );
        let loaded = Description::parse(&text, &path).unwrap();
        let animation = loaded.animation.as_ref().unwrap();
        assert_eq!(animation.keys()[1].time_s, 1.25);
        assert_eq!(animation.keys()[1].targets[1].z, 2.0);
        loaded.save(&path).unwrap();
        assert_eq!(Description::load(&path).unwrap(), loaded);

        let still = Description::parse(&scene(""), &path).unwrap();
        assert_eq!(still.animation, None);
        still.save(&path).unwrap();
        let saved = std::fs::read_to_string(&path).unwrap();
        assert!(!saved.contains("animation"), "{saved}");
    }

    #[test]
    fn bad_keys_name_the_file_the_key_and_the_fix() {
        let count = error(r#", "animation": {"keys": [{"time": 0, "deformed": [[0, 0, 0]]}]}"#);
        assert!(
            count.starts_with("scene anim.json: \"animation\": key 0 (at 0 s) has 1 deformed positions, but there are 2 control points")
                && count.contains("one position per control point"),
            "{count}"
        );
        let two = r#"[[0, 0, 0], [1, 0, 0]]"#;
        let duplicate = error(&format!(
            r#", "animation": {{"keys": [{{"time": 1, "deformed": {two}}}, {{"time": 1, "deformed": {two}}}]}}"#
        ));
        assert!(
            duplicate.contains("key 1 is at 1 s, not after key 0 at 1 s"),
            "{duplicate}"
        );
        let negative = error(&format!(
            r#", "animation": {{"keys": [{{"time": -1, "deformed": {two}}}]}}"#
        ));
        assert!(negative.contains("before the start"), "{negative}");
        let empty = error(r#", "animation": {"keys": []}"#);
        assert!(empty.contains("no keys"), "{empty}");
        let huge = error(&format!(
            r#", "animation": {{"keys": [{{"time": 1e999, "deformed": {two}}}]}}"#
        ));
        assert!(
            huge.contains("out of range") && huge.contains("line 1"),
            "{huge}"
        );
        let typo = error(&format!(
            r#", "animation": {{"keys": [{{"times": 0, "deformed": {two}}}]}}"#
        ));
        assert!(typo.contains("unknown field `times`"), "{typo}");
    }

    #[test]
    fn saving_keys_that_do_not_fit_the_points_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        let text =
            scene(r#", "animation": {"keys": [{"time": 0, "deformed": [[0, 0, 0], [1, 0, 0]]}]}"#);
        let mut loaded = Description::parse(&text, &path).unwrap();
        loaded.control_points.pop();
        let refused = loaded.save(&path).unwrap_err().to_string();
        assert!(
            refused.contains("2 deformed positions, but there are 1"),
            "{refused}"
        );
        assert!(!path.exists());
    }
}
