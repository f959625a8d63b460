//! The scene file: a [`Scene`] as JSON, its mesh named by a path.
//!
//! ```json
//! {"version": 1, "mesh": "bunny.obj", "handles": "paper",
//!  "coordinates": "smooth", "locality": 2,
//!  "control_points": [{"rest": [0, 0, 0], "deformed": [0, 0.1, 0]}, ...]}
//! ```
//! `mesh` is relative to the scene file; `deformed` defaults to `rest`. `coordinates` defaults
//! to `"paper"` (scenes written before the smooth mode load unchanged, and a paper scene is
//! written without it); `locality`, the smooth mode's γ, to
//! [`DEFAULT_LOCALITY`](crate::smooth::DEFAULT_LOCALITY). An optional `"animation"` holds
//! keyframes of the points' targets ([`super::scene_animation`]).

use super::scene_animation::AnimationFile;
use crate::animation::{Animation, AnimationError};
use crate::atomic_file::write_atomically;
use crate::coordinates::CoordinateMode;
use crate::coordinates::HandleMode;
use crate::io::{MeshIoError, read_mesh_and_inputs};
use crate::mesh::Mesh;
use crate::scene::{ControlPoint, Scene};
use crate::smooth::{Locality, SmoothError};
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::input_file::{OpenError, open_regular_file};

pub const SCENE_VERSION: u32 = 1;

/// The UTF-8 byte-order mark some Windows editors (Notepad) put at the start of a text file.
const BYTE_ORDER_MARK: &str = "\u{feff}";

/// A scene file read, with its mesh: the [`Scene`], where its mesh came from, and every file
/// the mesh was read from (the mesh file, then a glTF's buffers and images), which a command
/// that writes refuses as its output.
#[derive(Clone, Debug)]
pub struct SceneRead {
    pub scene: Scene,
    pub mesh_path: PathBuf,
    pub mesh_inputs: Vec<PathBuf>,
}

/// What a scene file says before its mesh is read: everything of a [`Scene`] but the mesh,
/// which it names (resolved against the scene file's folder).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Description {
    pub(super) mesh_path: PathBuf,
    pub(super) handles: HandleMode,
    pub(super) coordinates: CoordinateMode,
    pub(super) control_points: Vec<ControlPoint>,
    pub(super) animation: Option<Animation>,
}

impl Description {
    /// Writes what it describes, for the tests of reading and writing.
    #[cfg(test)]
    pub(super) fn save(&self, path: &Path) -> Result<(), SceneError> {
        let scene = self.clone().with_mesh(Arc::default());
        write_scene(path, &scene, &self.mesh_path)
    }

    fn with_mesh(self, mesh: Arc<Mesh>) -> Scene {
        Scene {
            mesh,
            control_points: self.control_points,
            handles: self.handles,
            coordinates: self.coordinates,
            animation: self.animation,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error(
        "cannot read scene {}: {source}; check that the file exists and is readable",
        file.display()
    )]
    Read {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("scene {} is {kind}, not a file; give the path of a scene file (.json)", file.display())]
    NotAFile { file: PathBuf, kind: &'static str },
    #[error(
        "cannot write scene {}: {source}; check that the folder exists and is writable",
        file.display()
    )]
    Write {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error(
        "scene {}, line {line}, column {column}: {problem}; fix the JSON there",
        file.display()
    )]
    Syntax {
        file: PathBuf,
        line: usize,
        column: usize,
        problem: String,
    },
    #[error(
        "scene {}: \"version\" is {found}, but this cagefree reads version {SCENE_VERSION}; save the scene with a matching cagefree",
        file.display()
    )]
    Version { file: PathBuf, found: u32 },
    #[error(
        "scene {}: \"mesh\" is empty; set it to the mesh file's path, relative to the scene's folder",
        file.display()
    )]
    EmptyMeshPath { file: PathBuf },
    #[error("scene {}: \"locality\": {problem}", file.display())]
    Locality {
        file: PathBuf,
        #[source]
        problem: SmoothError,
    },
    #[error(
        "scene {}: \"locality\" is the smooth coordinates' γ, but \"coordinates\" is \"paper\"; set \"coordinates\": \"smooth\" or remove \"locality\"",
        file.display()
    )]
    LocalityWithoutSmooth { file: PathBuf },
    #[error(
        "scene {}: control point {point}: \"rotation\" has length {length}, but a rotation is a unit quaternion [x, y, z, w]; divide it by its length, or remove it for no rotation",
        file.display()
    )]
    NotARotation {
        file: PathBuf,
        point: usize,
        length: f64,
    },
    /// The mesh the scene names could not be read; the message names the mesh file.
    #[error(transparent)]
    Mesh(#[from] MeshIoError),
    #[error("scene {}: \"animation\": {problem}", file.display())]
    Animation {
        file: PathBuf,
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
    #[serde(default, skip_serializing_if = "CoordinatesFile::is_paper")]
    coordinates: CoordinatesFile,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    locality: Option<f64>,
    #[serde(default)]
    control_points: Vec<PointFile>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    animation: Option<AnimationFile>,
}

/// `"coordinates"` as spelled in the file; its locality is a key of its own.
#[derive(Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum CoordinatesFile {
    #[default]
    Paper,
    Smooth,
}

impl CoordinatesFile {
    fn is_paper(&self) -> bool {
        *self == Self::Paper
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointFile {
    rest: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    deformed: Option<[f64; 3]>,
    /// A unit quaternion `[x, y, z, w]`; written only when not the identity, so scenes without
    /// turned points read and write as before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rotation: Option<[f64; 4]>,
}

/// How far from 1 a rotation's length may be: what 16 decimal digits written by another program
/// leave after rounding, far below any turn a user sees.
const UNIT_TOLERANCE: f64 = 1e-9;

/// Reads a scene file and the mesh it names. Only a regular file is read (a FIFO or device is
/// refused), and only up to the end of its JSON: trailing white space is fine, anything else an
/// error there.
pub fn read_scene(path: &Path) -> Result<SceneRead, SceneError> {
    let description = Description::load(path)?;
    let (mesh, mesh_inputs) = read_mesh_and_inputs(&description.mesh_path)?;
    Ok(SceneRead {
        mesh_path: description.mesh_path.clone(),
        scene: description.with_mesh(Arc::new(mesh)),
        mesh_inputs,
    })
}

/// Writes `scene` atomically, naming `mesh_path` as its mesh: relative to the scene's folder
/// when it lies below it. The mesh itself is not written.
pub fn write_scene(path: &Path, scene: &Scene, mesh_path: &Path) -> Result<(), SceneError> {
    if let Some(animation) = &scene.animation {
        animation
            .check_point_count(scene.control_points.len())
            .map_err(|problem| SceneError::Animation {
                file: path.to_owned(),
                problem,
            })?;
    }
    let folder = path.parent().unwrap_or(Path::new(""));
    let raw = SceneFile {
        version: SCENE_VERSION,
        mesh: relative_to(mesh_path, folder),
        handles: scene.handles,
        coordinates: match scene.coordinates {
            CoordinateMode::Paper => CoordinatesFile::Paper,
            CoordinateMode::Smooth { .. } => CoordinatesFile::Smooth,
        },
        locality: scene.coordinates.locality().map(Locality::get),
        control_points: scene
            .control_points
            .iter()
            .map(|p| PointFile {
                rest: p.rest.to_array(),
                deformed: (p.deformed != p.rest).then(|| p.deformed.to_array()),
                rotation: (p.rotation != DQuat::IDENTITY).then(|| p.rotation.to_array()),
            })
            .collect(),
        animation: scene.animation.as_ref().map(AnimationFile::new),
    };
    let write_failed = |source| SceneError::Write {
        file: path.to_owned(),
        source,
    };
    let json = serde_json::to_string_pretty(&raw).map_err(|e| write_failed(e.into()))?;
    write_atomically(path, |out| out.write_all(json.as_bytes())).map_err(write_failed)
}

impl Description {
    pub(super) fn load(path: &Path) -> Result<Self, SceneError> {
        let (file, _) = open_regular_file(path).map_err(|error| match error {
            OpenError::Io(source) => SceneError::Read {
                file: path.to_owned(),
                source,
            },
            OpenError::NotAFile(kind) => SceneError::NotAFile {
                file: path.to_owned(),
                kind,
            },
        })?;
        let mut reader = BufReader::new(file);
        let starts_with_mark = reader
            .fill_buf()
            .map_err(|source| SceneError::Read {
                file: path.to_owned(),
                source,
            })?
            .starts_with(BYTE_ORDER_MARK.as_bytes());
        if starts_with_mark {
            reader.consume(BYTE_ORDER_MARK.len());
        }
        let raw = serde_json::from_reader(reader).map_err(syntax_error(path))?;
        Self::from_file(raw, path)
    }

    /// Parses scene JSON as if read from `path` (which resolves the mesh path).
    #[cfg(test)]
    pub(super) fn parse(text: &str, path: &Path) -> Result<Self, SceneError> {
        let text = text.strip_prefix(BYTE_ORDER_MARK).unwrap_or(text);
        let raw = serde_json::from_str(text).map_err(syntax_error(path))?;
        Self::from_file(raw, path)
    }

    fn from_file(raw: SceneFile, path: &Path) -> Result<Self, SceneError> {
        if raw.version != SCENE_VERSION {
            return Err(SceneError::Version {
                file: path.to_owned(),
                found: raw.version,
            });
        }
        if raw.mesh.as_os_str().is_empty() {
            return Err(SceneError::EmptyMeshPath {
                file: path.to_owned(),
            });
        }
        // JSON has no NaN or infinity (serde_json rejects out-of-range numbers), so every
        // coordinate read is finite.
        let control_points = raw
            .control_points
            .iter()
            .enumerate()
            .map(|(index, p)| {
                let rotation = match p.rotation {
                    None => DQuat::IDENTITY,
                    Some(xyzw) => {
                        let q = DQuat::from_array(xyzw);
                        if (q.length() - 1.0).abs() > UNIT_TOLERANCE {
                            return Err(SceneError::NotARotation {
                                file: path.to_owned(),
                                point: index,
                                length: q.length(),
                            });
                        }
                        q.normalize()
                    }
                };
                Ok(ControlPoint {
                    rest: DVec3::from_array(p.rest),
                    deformed: DVec3::from_array(p.deformed.unwrap_or(p.rest)),
                    rotation,
                })
            })
            .collect::<Result<_, _>>()?;
        let animation = raw
            .animation
            .map(|animation| animation.into_animation(raw.control_points.len()))
            .transpose()
            .map_err(|problem| SceneError::Animation {
                file: path.to_owned(),
                problem,
            })?;
        let coordinates = match (raw.coordinates, raw.locality) {
            (CoordinatesFile::Paper, None) => CoordinateMode::Paper,
            (CoordinatesFile::Paper, Some(_)) => {
                return Err(SceneError::LocalityWithoutSmooth {
                    file: path.to_owned(),
                });
            }
            (CoordinatesFile::Smooth, locality) => CoordinateMode::Smooth {
                locality: locality
                    .map_or(Ok(Locality::DEFAULT), Locality::new)
                    .map_err(|problem| SceneError::Locality {
                        file: path.to_owned(),
                        problem,
                    })?,
            },
        };
        let folder = path.parent().unwrap_or(Path::new(""));
        Ok(Self {
            mesh_path: folder.join(raw.mesh),
            handles: raw.handles,
            coordinates,
            control_points,
            animation,
        })
    }
}

/// Turns a serde_json error into one that names the scene and the place in it.
fn syntax_error(path: &Path) -> impl Fn(serde_json::Error) -> SceneError + '_ {
    move |error| SceneError::Syntax {
        file: path.to_owned(),
        line: error.line(),
        column: error.column(),
        problem: error
            .to_string()
            .split(" at line")
            .next()
            .unwrap_or_default()
            .to_owned(),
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
        let scene = Description::parse(text, &path).unwrap();
        assert_eq!(scene.mesh_path, dir.path().join("m/teapot.obj"));
        assert_eq!(scene.handles, HandleMode::Interpolating);
        assert_eq!(scene.control_points[0].deformed, DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(scene.control_points[1].deformed, DVec3::Y);
        scene.save(&path).unwrap();
        assert_eq!(Description::load(&path).unwrap(), scene);
        let saved = std::fs::read_to_string(&path).unwrap();
        assert!(saved.contains("\"m/teapot.obj\""), "{saved}");
    }

    #[test]
    fn the_coordinate_mode_defaults_to_paper_and_round_trips_with_its_locality() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        let old = Description::parse(r#"{"version": 1, "mesh": "a.obj"}"#, &path).unwrap();
        assert_eq!(old.coordinates, CoordinateMode::Paper);
        old.save(&path).unwrap();
        let saved = std::fs::read_to_string(&path).unwrap();
        assert!(
            !saved.contains("coordinates") && !saved.contains("locality"),
            "a paper scene is written as before: {saved}"
        );
        let smooth = Description::parse(
            r#"{"version": 1, "mesh": "a.obj", "coordinates": "smooth"}"#,
            &path,
        )
        .unwrap();
        assert_eq!(smooth.coordinates, CoordinateMode::SMOOTH);
        let text = r#"{"version": 1, "mesh": "a.obj", "coordinates": "smooth", "locality": 3.5}"#;
        let scene = Description::parse(text, &path).unwrap();
        let locality = Locality::new(3.5).unwrap();
        assert_eq!(scene.coordinates, CoordinateMode::Smooth { locality });
        scene.save(&path).unwrap();
        assert_eq!(Description::load(&path).unwrap(), scene);
        let saved = std::fs::read_to_string(&path).unwrap();
        assert!(saved.contains("\"locality\": 3.5"), "{saved}");
    }

    #[test]
    fn a_bad_locality_or_mode_says_how_to_fix_it() {
        for locality in ["0", "-1", "9", "1e300"] {
            let text = format!(
                r#"{{"version": 1, "mesh": "a.obj", "coordinates": "smooth", "locality": {locality}}}"#
            );
            let error = parse_error(&text);
            assert!(
                error.contains("bad.json")
                    && error.contains("\"locality\"")
                    && error.contains("greater than 0 and at most 8"),
                "{error}"
            );
        }
        let paper = parse_error(r#"{"version": 1, "mesh": "a.obj", "locality": 2}"#);
        assert!(
            paper.contains("set \"coordinates\": \"smooth\" or remove \"locality\""),
            "{paper}"
        );
        let mode = parse_error(r#"{"version": 1, "mesh": "a.obj", "coordinates": "harmonic"}"#);
        assert!(mode.contains("paper") && mode.contains("smooth"), "{mode}");
        let text = parse_error(
            r#"{"version": 1, "mesh": "a.obj", "coordinates": "smooth", "locality": "high"}"#,
        );
        assert!(text.contains("line 1"), "{text}");
    }

    /// The message of the error that parsing `text` gives.
    fn parse_error(text: &str) -> String {
        Description::parse(text, Path::new("bad.json"))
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
        let version =
            Description::parse(r#"{"version": 2, "mesh": "a.obj"}"#, Path::new("bad.json"));
        assert!(matches!(version, Err(SceneError::Version { found: 2, .. })));
        let short =
            parse_error(r#"{"version": 1, "mesh": "a.obj", "control_points": [{"rest": [1, 2]}]}"#);
        assert!(short.contains("line 1"), "{short}");
        let huge = parse_error(
            r#"{"version": 1, "mesh": "a.obj", "control_points": [{"rest": [1, 2, 1e999]}]}"#,
        );
        assert!(huge.contains("out of range"), "{huge}");
    }

    #[test]
    fn a_byte_order_mark_is_accepted_in_files_and_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("notepad.json");
        let text = "\u{feff}{\"version\": 1, \"mesh\": \"a.obj\"}";
        std::fs::write(&path, text).unwrap();
        let scene = Description::load(&path).unwrap();
        assert_eq!(scene.mesh_path, dir.path().join("a.obj"));
        assert_eq!(Description::parse(text, &path).unwrap(), scene);
    }

    #[test]
    fn a_turned_point_keeps_its_rotation_and_an_unturned_one_writes_none() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.json");
        let text = r#"{"version": 1, "mesh": "a.obj", "control_points": [
            {"rest": [0, 0, 0]},
            {"rest": [1, 0, 0], "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476]}]}"#;
        let scene = Description::parse(text, &path).unwrap();
        assert_eq!(scene.control_points[0].rotation, DQuat::IDENTITY);
        let quarter = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
        assert!(scene.control_points[1].rotation.angle_between(quarter) < 1e-12);
        scene.save(&path).unwrap();
        assert_eq!(Description::load(&path).unwrap(), scene);
        let saved = std::fs::read_to_string(&path).unwrap();
        assert_eq!(saved.matches("rotation").count(), 1, "{saved}");
    }

    #[test]
    fn a_rotation_that_is_not_a_unit_quaternion_says_how_to_fix_it() {
        let error = parse_error(
            r#"{"version": 1, "mesh": "a.obj", "control_points": [{"rest": [0, 0, 0], "rotation": [0, 0, 1, 1]}]}"#,
        );
        assert!(
            error.contains("bad.json")
                && error.contains("control point 0")
                && error.contains("unit quaternion")
                && error.contains("divide it by its length"),
            "{error}"
        );
    }

    #[test]
    fn an_empty_mesh_path_is_named() {
        let error = parse_error(r#"{"version": 1, "mesh": ""}"#);
        assert!(
            error.contains("bad.json") && error.contains("\"mesh\" is empty"),
            "{error}"
        );
    }

    #[test]
    fn data_after_the_json_is_an_error_at_its_place_and_folders_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("padded.json");
        std::fs::write(&path, "{\"version\": 1, \"mesh\": \"a.obj\"}\n\0\0\0").unwrap();
        let file = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        file.set_len(1 << 40).unwrap();
        let error = Description::load(&path).unwrap_err();
        assert!(
            matches!(error, SceneError::Syntax { line: 2, .. }),
            "{error}"
        );
        let error = Description::load(dir.path()).unwrap_err();
        assert!(matches!(error, SceneError::NotAFile { .. }), "{error}");
        assert!(error.to_string().contains("a directory"), "{error}");
    }
}
