//! The scene file: a mesh, its control points in insertion order and the handle mode, as JSON.
//!
//! ```json
//! {"version": 1, "mesh": "bunny.obj", "handles": "paper",
//!  "control_points": [{"rest": [0, 0, 0], "deformed": [0, 0.1, 0]}, ...]}
//! ```
//! `mesh` is relative to the scene file; `deformed` defaults to `rest`. An optional
//! `"animation"` holds keyframes of the points' targets ([`super::scene_animation`]).

use super::scene_animation::AnimationFile;
use crate::animation::{Animation, AnimationError};
use crate::atomic_file::write_atomically;
use crate::handles::HandleMode;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub const SCENE_VERSION: u32 = 1;

/// One control point: where it was placed and where it has been dragged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlPoint {
    pub rest: DVec3,
    pub deformed: DVec3,
}

impl ControlPoint {
    pub fn at_rest(rest: DVec3) -> Self {
        Self {
            rest,
            deformed: rest,
        }
    }
}

/// A loaded scene; `mesh_path` is resolved against the scene file's folder.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub mesh_path: PathBuf,
    pub handles: HandleMode,
    pub control_points: Vec<ControlPoint>,
    pub animation: Option<Animation>,
}

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene {file}: {source}; check that the file exists and is readable")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot write scene {file}: {source}; check that the folder exists and is writable")]
    Write {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("scene {file}, line {line}, column {column}: {problem}; fix the JSON there")]
    Syntax {
        file: String,
        line: usize,
        column: usize,
        problem: String,
    },
    #[error(
        "scene {file}: \"version\" is {found}, but this cagefree reads version {SCENE_VERSION}; save the scene with a matching cagefree"
    )]
    Version { file: String, found: u32 },
    #[error("scene {file}: \"animation\": {problem}")]
    Animation {
        file: String,
        #[source]
        problem: AnimationError,
    },
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    version: u32,
    mesh: PathBuf,
    #[serde(default)]
    handles: HandleMode,
    #[serde(default)]
    control_points: Vec<PointFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    animation: Option<AnimationFile>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointFile {
    rest: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    deformed: Option<[f64; 3]>,
}

impl Scene {
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read {
            file: file.clone(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses scene JSON as if read from `path` (which resolves the mesh path).
    pub fn parse(text: &str, path: &Path) -> Result<Self, SceneError> {
        let file = path.display().to_string();
        let raw: SceneFile = serde_json::from_str(text).map_err(|error| SceneError::Syntax {
            file: file.clone(),
            line: error.line(),
            column: error.column(),
            problem: error
                .to_string()
                .split(" at line")
                .next()
                .unwrap_or_default()
                .to_owned(),
        })?;
        if raw.version != SCENE_VERSION {
            return Err(SceneError::Version {
                file,
                found: raw.version,
            });
        }
        // JSON has no NaN or infinity (serde_json rejects out-of-range numbers), so every
        // coordinate read is finite.
        let control_points = raw
            .control_points
            .iter()
            .map(|p| ControlPoint {
                rest: DVec3::from_array(p.rest),
                deformed: DVec3::from_array(p.deformed.unwrap_or(p.rest)),
            })
            .collect();
        let animation = raw
            .animation
            .map(|animation| animation.into_animation(raw.control_points.len()))
            .transpose()
            .map_err(|problem| SceneError::Animation {
                file: file.clone(),
                problem,
            })?;
        let folder = path.parent().unwrap_or(Path::new(""));
        Ok(Self {
            mesh_path: folder.join(raw.mesh),
            handles: raw.handles,
            control_points,
            animation,
        })
    }

    /// Writes the scene atomically; the mesh path is stored relative to the scene's folder
    /// when it lies below it.
    pub fn save(&self, path: &Path) -> Result<(), SceneError> {
        if let Some(animation) = &self.animation {
            animation
                .check_point_count(self.control_points.len())
                .map_err(|problem| SceneError::Animation {
                    file: path.display().to_string(),
                    problem,
                })?;
        }
        let folder = path.parent().unwrap_or(Path::new(""));
        let mesh = relative_to(&self.mesh_path, folder);
        let raw = SceneFile {
            version: SCENE_VERSION,
            mesh,
            handles: self.handles,
            control_points: self
                .control_points
                .iter()
                .map(|p| PointFile {
                    rest: p.rest.to_array(),
                    deformed: (p.deformed != p.rest).then(|| p.deformed.to_array()),
                })
                .collect(),
            animation: self.animation.as_ref().map(AnimationFile::new),
        };
        let write_failed = |source| SceneError::Write {
            file: path.display().to_string(),
            source,
        };
        let json = serde_json::to_string_pretty(&raw).map_err(|e| write_failed(e.into()))?;
        write_atomically(path, |out| out.write_all(json.as_bytes())).map_err(write_failed)
    }

    pub fn rest_points(&self) -> Vec<DVec3> {
        self.control_points.iter().map(|p| p.rest).collect()
    }

    pub fn deformed_points(&self) -> Vec<DVec3> {
        self.control_points.iter().map(|p| p.deformed).collect()
    }
}

fn relative_to(path: &Path, folder: &Path) -> PathBuf {
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let (path_abs, folder_abs) = (absolute(path), absolute(folder));
    path_abs
        .strip_prefix(&folder_abs)
        .map(Path::to_path_buf)
        .unwrap_or(path_abs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_order_mode_and_defaults_deformed_to_rest() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        let text = r#"{"version": 1, "mesh": "m/teapot.obj", "handles": "interpolating",
            "control_points": [{"rest": [1, 2, 3]}, {"rest": [0, 0, 0], "deformed": [0, 1, 0]}]}"#;
        let scene = Scene::parse(text, &path).unwrap();
        assert_eq!(scene.mesh_path, dir.path().join("m/teapot.obj"));
        assert_eq!(scene.handles, HandleMode::Interpolating);
        assert_eq!(scene.control_points[0].deformed, DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(scene.control_points[1].deformed, DVec3::Y);
        scene.save(&path).unwrap();
        assert_eq!(Scene::load(&path).unwrap(), scene);
        let saved = std::fs::read_to_string(&path).unwrap();
        assert!(saved.contains("\"m/teapot.obj\""), "{saved}");
    }

    /// The message of the error that parsing `text` gives.
    fn parse_error(text: &str) -> String {
        Scene::parse(text, Path::new("bad.json"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn errors_name_the_field_and_position() {
        let missing = parse_error(r#"{"version": 1}"#);
        assert!(missing.contains("missing field `mesh`"), "{missing}");
        let typo = parse_error(r#"{"version": 1, "mesh": "a.obj", "handle": "paper"}"#);
        assert!(
            typo.contains("unknown field `handle`") && typo.contains("line 1"),
            "{typo}"
        );
        let mode = parse_error(r#"{"version": 1, "mesh": "a.obj", "handles": "cage"}"#);
        assert!(
            mode.contains("paper") && mode.contains("interpolating"),
            "{mode}"
        );
        let version = Scene::parse(r#"{"version": 2, "mesh": "a.obj"}"#, Path::new("bad.json"));
        assert!(matches!(version, Err(SceneError::Version { found: 2, .. })));
        let short =
            parse_error(r#"{"version": 1, "mesh": "a.obj", "control_points": [{"rest": [1, 2]}]}"#);
        assert!(short.contains("line 1"), "{short}");
        let huge = parse_error(
            r#"{"version": 1, "mesh": "a.obj", "control_points": [{"rest": [1, 2, 1e999]}]}"#,
        );
        assert!(huge.contains("out of range"), "{huge}");
    }
}
