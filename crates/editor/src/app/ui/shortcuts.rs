//! Every keyboard shortcut, in one table that both the input handling and the help window read,
//! so the help can never list a key that does nothing.

use egui::{Key, KeyboardShortcut, Modifiers};

use crate::app::model::camera_control::AxisView;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Command {
    Undo,
    Redo,
    Open,
    SaveScene,
    SaveSceneAs,
    ExportDeformedMesh,
    ExportHeatmap,
    ExportAnimation,
    Screenshot,
    DeleteSelected,
    SelectAll,
    Deselect,
    InvertSelection,
    BoxSelect,
    Grab,
    Rotate,
    Scale,
    ResetSelected,
    ResetAll,
    SetKey,
    PlayPause,
    FrameAll,
    View(AxisView),
    ToggleWireframe,
    TogglePartitions,
    ToggleHeatmap,
    ToggleLabels,
    ToggleHandleMode,
    Help,
}

impl Command {
    pub fn description(self) -> &'static str {
        match self {
            Self::Undo => "Undo",
            Self::Redo => "Redo",
            Self::Open => "Open a mesh or a scene",
            Self::SaveScene => "Save the scene",
            Self::SaveSceneAs => "Save the scene as…",
            Self::ExportDeformedMesh => "Export the deformed mesh",
            Self::ExportHeatmap => "Export the heatmap as vertex colours (PLY/GLB)",
            Self::ExportAnimation => "Export the animation (glTF morph targets)",
            Self::Screenshot => "Save a screenshot (PNG)",
            Self::DeleteSelected => "Delete the selected points",
            Self::SelectAll => "Select all points",
            Self::Deselect => "Clear the selection",
            Self::InvertSelection => "Invert the selection",
            Self::BoxSelect => "Box select (then drag; Shift+drag removes)",
            Self::Grab => "Move the selection (G, then X/Y/Z, a number, Enter)",
            Self::Rotate => "Rotate the selection (R, then X/Y/Z, degrees, Enter)",
            Self::Scale => "Scale the selection (S, then X/Y/Z, a factor, Enter)",
            Self::ResetSelected => "Put the selected points back at rest (A first: all)",
            Self::ResetAll => "Put all points back at rest",
            Self::SetKey => "Set a key of the pose at the current time",
            Self::PlayPause => "Play / pause the animation (loops)",
            Self::FrameAll => "Frame all",
            Self::View(AxisView::Front) => "Front view",
            Self::View(AxisView::Back) => "Back view",
            Self::View(AxisView::Right) => "Right view",
            Self::View(AxisView::Left) => "Left view",
            Self::View(AxisView::Top) => "Top view",
            Self::View(AxisView::Bottom) => "Bottom view",
            Self::ToggleWireframe => "Wireframe on/off",
            Self::TogglePartitions => "Partitions (hull and cells) on/off",
            Self::ToggleHeatmap => "Heatmap of the selected point on/off",
            Self::ToggleLabels => "Point numbers on/off",
            Self::ToggleHandleMode => "Switch handles: paper / interpolating",
            Self::Help => "This help",
        }
    }

    /// Single-key shortcuts would eat typed characters; they wait while a text field has focus.
    fn is_plain_key(shortcut: &KeyboardShortcut) -> bool {
        shortcut.modifiers.is_none() || shortcut.modifiers == Modifiers::SHIFT
    }
}

const fn key(modifiers: Modifiers, key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(modifiers, key)
}

const CTRL: Modifiers = Modifiers::COMMAND;
const CTRL_SHIFT: Modifiers = Modifiers::COMMAND.plus(Modifiers::SHIFT);
const ALT: Modifiers = Modifiers::ALT;
const NONE: Modifiers = Modifiers::NONE;

/// More specific combinations first: egui lets Ctrl+Z match Ctrl+Shift+Z.
pub const SHORTCUTS: &[(Command, KeyboardShortcut)] = &[
    (Command::Redo, key(CTRL_SHIFT, Key::Z)),
    (Command::Redo, key(CTRL, Key::Y)),
    (Command::Undo, key(CTRL, Key::Z)),
    (Command::SaveSceneAs, key(CTRL_SHIFT, Key::S)),
    (Command::SaveScene, key(CTRL, Key::S)),
    (Command::Open, key(CTRL, Key::O)),
    (Command::InvertSelection, key(CTRL, Key::I)),
    (Command::SetKey, key(NONE, Key::I)),
    (Command::PlayPause, key(NONE, Key::Space)),
    (Command::ExportHeatmap, key(CTRL_SHIFT, Key::E)),
    (Command::ExportDeformedMesh, key(CTRL, Key::E)),
    (Command::Screenshot, key(NONE, Key::F12)),
    (Command::View(AxisView::Back), key(CTRL, Key::Num1)),
    (Command::View(AxisView::Left), key(CTRL, Key::Num3)),
    (Command::View(AxisView::Bottom), key(CTRL, Key::Num7)),
    (Command::View(AxisView::Front), key(NONE, Key::Num1)),
    (Command::View(AxisView::Right), key(NONE, Key::Num3)),
    (Command::View(AxisView::Top), key(NONE, Key::Num7)),
    (Command::DeleteSelected, key(NONE, Key::Delete)),
    (Command::DeleteSelected, key(NONE, Key::X)),
    (Command::Deselect, key(NONE, Key::Escape)),
    (Command::Deselect, key(ALT, Key::A)),
    (Command::SelectAll, key(NONE, Key::A)),
    (Command::BoxSelect, key(NONE, Key::B)),
    (Command::ResetSelected, key(ALT, Key::G)),
    (Command::Grab, key(NONE, Key::G)),
    (Command::Rotate, key(NONE, Key::R)),
    (Command::Scale, key(NONE, Key::S)),
    (Command::FrameAll, key(NONE, Key::F)),
    (Command::FrameAll, key(NONE, Key::Home)),
    (Command::ToggleWireframe, key(NONE, Key::W)),
    (Command::TogglePartitions, key(NONE, Key::P)),
    (Command::ToggleHeatmap, key(NONE, Key::H)),
    (Command::ToggleLabels, key(NONE, Key::L)),
    (Command::ToggleHandleMode, key(NONE, Key::M)),
    (Command::Help, key(NONE, Key::F1)),
];

/// Mouse and trackpad gestures, for the help window.
pub const GESTURES: &[(&str, &str)] = &[
    ("Click on the mesh", "Insert a control point on the surface"),
    (
        "Shift + click on the mesh",
        "Insert a point in the middle of the model's thickness under the cursor",
    ),
    ("Click on a point", "Select it (alone)"),
    (
        "Shift + click on a point",
        "Add it to the selection, or take it away",
    ),
    (
        "Ctrl + drag on empty space",
        "Box select (Ctrl + Shift: add to the selection)",
    ),
    (
        "Drag a gizmo arrow or ring",
        "Move the selection along that axis, or rotate it about it",
    ),
    (
        "Shift + right click",
        "Place the 3D cursor (on the surface, or at its depth)",
    ),
    (
        "Drag a point",
        "Move it in the view plane; the mesh follows",
    ),
    ("Shift + drag a point", "Move it along the view direction"),
    ("Left or middle drag", "Orbit"),
    ("Right drag, or Shift + middle drag", "Pan"),
    ("Wheel, two-finger scroll, pinch", "Zoom"),
    ("Right click", "Context menu (on a point: reset, delete)"),
    ("Drop a file on the window", "Open it"),
];

/// The commands whose shortcuts were pressed this frame (consumed, so widgets don't see them).
pub fn pressed_commands(ctx: &egui::Context) -> Vec<Command> {
    let typing = ctx.egui_wants_keyboard_input();
    ctx.input_mut(|input| {
        SHORTCUTS
            .iter()
            .filter(|(_, shortcut)| !(typing && Command::is_plain_key(shortcut)))
            .filter(|(_, shortcut)| input.consume_shortcut(shortcut))
            .map(|(command, _)| *command)
            .collect()
    })
}

/// The shortcuts of `command`, as the platform writes them ("Ctrl+Z").
pub fn shortcut_text(ctx: &egui::Context, command: Command) -> String {
    SHORTCUTS
        .iter()
        .filter(|(c, _)| *c == command)
        .map(|(_, shortcut)| ctx.format_shortcut(shortcut))
        .collect::<Vec<_>>()
        .join(", ")
}
