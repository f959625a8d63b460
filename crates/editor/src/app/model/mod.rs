//! The editor's state and logic without a window: the document and its history, the selection,
//! the keys and the timeline, the mirror, the point edits, the transforms' math, the pose
//! library, the posing tools, the solver and its background work, the recent files, the 3D
//! view's state and what it shows. Nothing here draws or reads input devices, so all of it can
//! be tested without a window; `ui` draws it and turns input into calls of it.

pub mod background;
pub mod box_select;
pub mod camera_control;
pub mod document;
pub mod editor;
pub mod history;
pub mod keyframes;
pub mod mirror;
pub mod picking;
pub mod point_transform;
pub mod pose_library;
pub mod pose_tools;
pub mod recent_files;
pub mod screen_rect;
pub mod selection;
pub mod solver;
pub mod timeline;
pub mod transform_modal;
pub mod view_settings;
pub mod viewport;
