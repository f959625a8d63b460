//! The coordinate mode (the paper's or smooth), beside the handle mode in the side panel and in
//! the Handles menu, and the smooth mode's locality γ. Each change is one undo step and rebuilds
//! the engine in the background, so the slider applies its value when it is released rather
//! than on every frame of the drag.

use cagefree_core::CoordinateMode;
use cagefree_core::coordinates::{Locality, MAX_LOCALITY};

use crate::app::model::editor::Editor;

/// The smallest γ the slider offers: below it a point's influence spreads over the whole hull.
const MIN_SLIDER_LOCALITY: f64 = 0.25;

const HOVER_TEXT: &str = "paper: eq. 6 of the paper, piecewise linear inside partition 1's cells \
    (creases along their faces). smooth: local maximum-entropy coordinates over all points, \
    smooth everywhere inside the hull; γ sets how local each point's influence is.";

/// Both modes as the switch offers them: the smooth one at the document's locality, or the
/// default one from the paper's mode.
fn choices(current: CoordinateMode) -> [CoordinateMode; 2] {
    let locality = current.locality().unwrap_or_default();
    [CoordinateMode::Paper, CoordinateMode::Smooth { locality }]
}

/// The switch and, in the smooth mode, the locality slider (side panel).
pub fn coordinates_ui(ui: &mut egui::Ui, editor: &mut Editor) {
    let current = editor.document().coordinates;
    ui.horizontal(|ui| {
        ui.label("Coordinates:");
        for mode in choices(current) {
            let selected = mode.name() == current.name();
            if ui.selectable_label(selected, mode.name()).clicked() && !selected {
                editor.set_coordinates(mode);
            }
        }
    })
    .response
    .on_hover_text(HOVER_TEXT);
    if let Some(locality) = current.locality() {
        locality_ui(ui, editor, locality);
    }
}

/// The switch as radio buttons (the Handles menu).
pub fn coordinates_menu_ui(ui: &mut egui::Ui, editor: &mut Editor) {
    let current = editor.document().coordinates;
    for mode in choices(current) {
        let selected = mode.name() == current.name();
        let label = format!("{} coordinates", mode.name());
        if ui.radio(selected, label).clicked() && !selected {
            editor.set_coordinates(mode);
        }
    }
}

/// The γ slider: its value is kept aside while it is dragged and applied on release (or at
/// once for a click or a key).
fn locality_ui(ui: &mut egui::Ui, editor: &mut Editor, locality: Locality) {
    let id = ui.make_persistent_id("locality being dragged");
    let mut value = ui
        .data(|data| data.get_temp::<f64>(id))
        .unwrap_or(locality.get());
    let slider = egui::Slider::new(&mut value, MIN_SLIDER_LOCALITY..=MAX_LOCALITY)
        .logarithmic(true)
        .text("locality γ");
    let response = ui
        .add(slider)
        .on_hover_text("Larger is more local (closer to the paper's cells); 2 is the default.");
    if response.dragged() {
        ui.data_mut(|data| data.insert_temp(id, value));
        return;
    }
    ui.data_mut(|data| data.remove::<f64>(id));
    if (response.drag_stopped() || response.changed())
        && value != locality.get()
        && let Ok(locality) = Locality::new(value)
    {
        editor.set_coordinates(CoordinateMode::Smooth { locality });
    }
}
