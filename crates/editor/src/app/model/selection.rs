//! Which control points the posing tools act on, as in Blender: a set of points and the active
//! one (the last clicked), which the heatmap and the numeric fields show.

use std::collections::BTreeSet;

use glam::DVec3;

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Selection {
    points: BTreeSet<usize>,
    /// Always one of `points` when set.
    active: Option<usize>,
}

impl Selection {
    /// Just `index`, active.
    pub fn only(index: usize) -> Self {
        Self {
            points: BTreeSet::from([index]),
            active: Some(index),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn contains(&self, index: usize) -> bool {
        self.points.contains(&index)
    }

    /// The selected points, ascending.
    pub fn points(&self) -> Vec<usize> {
        self.points.iter().copied().collect()
    }

    /// The point shown in the heatmap and the numeric fields.
    pub fn active(&self) -> Option<usize> {
        self.active
    }

    /// Shift+click: adds `index` (making it active) or, if it is there, removes it.
    pub fn toggle(&mut self, index: usize) {
        if self.points.remove(&index) {
            if self.active == Some(index) {
                self.active = None;
            }
        } else {
            self.points.insert(index);
            self.active = Some(index);
        }
    }

    /// Adds (or with `remove`, takes away) every point of `indices`, as a box select does.
    pub fn extend(&mut self, indices: impl IntoIterator<Item = usize>, remove: bool) {
        for index in indices {
            if remove {
                self.points.remove(&index);
            } else {
                self.points.insert(index);
            }
        }
        self.active = self.active.filter(|a| self.points.contains(a));
    }

    /// Every one of `count` points (A); the active point stays.
    pub fn all(&mut self, count: usize) {
        self.points = (0..count).collect();
        self.active = self.active.filter(|&a| a < count);
    }

    /// Selected points become unselected and the others selected (Ctrl+I).
    pub fn invert(&mut self, count: usize) {
        self.points = (0..count).filter(|i| !self.points.contains(i)).collect();
        self.active = None;
    }

    /// Drops points past the end after an edit removed some.
    pub fn clamp(&mut self, count: usize) {
        self.points.retain(|&i| i < count);
        self.active = self.active.filter(|&a| a < count);
    }

    /// Blender's "median point" pivot: the mean of the selected positions (`None` if empty).
    pub fn median(&self, positions: &[DVec3]) -> Option<DVec3> {
        let selected: Vec<DVec3> = self
            .points
            .iter()
            .filter_map(|&i| positions.get(i).copied())
            .collect();
        (!selected.is_empty()).then(|| selected.iter().sum::<DVec3>() / selected.len() as f64)
    }
}

/// "point 3" or "4 points", for undo labels.
pub fn describe_points(points: &[usize]) -> String {
    match points {
        [one] => format!("point {one}"),
        many => format!("{} points", many.len()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toggle_invert_and_clamp_keep_the_active_point_selected() {
        let mut selection = Selection::only(2);
        selection.toggle(5);
        assert_eq!(selection.points(), [2, 5]);
        assert_eq!(selection.active(), Some(5));
        selection.toggle(5);
        assert_eq!(selection.points(), [2]);
        assert_eq!(selection.active(), None);
        selection.invert(4);
        assert_eq!(selection.points(), [0, 1, 3]);
        selection.extend([1, 3], true);
        assert_eq!(selection.points(), [0]);
        selection.all(6);
        selection.toggle(5);
        selection.toggle(5);
        assert_eq!(selection.active(), Some(5));
        selection.clamp(5);
        assert_eq!(selection.points(), [0, 1, 2, 3, 4]);
        assert_eq!(selection.active(), None);
        let positions = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE];
        assert_eq!(
            Selection::only(1).median(&positions),
            Some(DVec3::X),
            "one point is its own pivot"
        );
        assert_eq!(selection.median(&positions), Some(DVec3::splat(0.4)));
        assert_eq!(Selection::default().median(&positions), None);
    }
}
