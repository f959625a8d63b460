//! Named poses kept while the editor runs, applied to the selected points or to all of them
//! (one undo step), as Blender's pose library does for bones. Its menu is
//! `ui::pose_library_ui`.

use glam::DVec3;

use super::editor::Editor;

#[derive(Clone, Debug, PartialEq)]
pub struct NamedPose {
    pub name: String,
    /// One target per control point, as the points were when it was stored.
    pub targets: Vec<DVec3>,
}

#[derive(Debug, Default)]
pub struct PoseLibrary {
    pub poses: Vec<NamedPose>,
    /// The name typed for the next pose.
    pub new_name: String,
}

impl PoseLibrary {
    /// Stores the current pose under `name` (replacing a pose of that name).
    pub fn store(&mut self, editor: &Editor, name: &str) {
        let name = if name.trim().is_empty() {
            format!("pose {}", self.poses.len() + 1)
        } else {
            name.trim().to_owned()
        };
        self.poses.retain(|pose| pose.name != name);
        self.poses.push(NamedPose {
            name,
            targets: editor.document().deformed_points(),
        });
    }

    /// Puts the selected points (or, with `all`, every point) where pose `index` has them.
    pub fn apply(&self, editor: &mut Editor, index: usize, all: bool) {
        let Some(pose) = self.poses.get(index) else {
            return;
        };
        let count = editor.document().control_points.len();
        if pose.targets.len() != count {
            editor.fail(format!(
                "pose \"{}\" was stored with {} control points and the scene has {count} now; store it again for these points",
                pose.name,
                pose.targets.len()
            ));
            return;
        }
        let points = if all {
            (0..count).collect()
        } else {
            editor.selected().points()
        };
        if points.is_empty() {
            editor.notify("Select the points to pose first (A: all)");
            return;
        }
        let targets: Vec<(usize, DVec3)> = points.iter().map(|&i| (i, pose.targets[i])).collect();
        editor.begin_gesture(format!("Apply pose \"{}\"", pose.name));
        editor.set_targets(&targets);
        editor.end_gesture();
    }
}
