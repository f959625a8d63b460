//! Editing a document's keyframes: a key set at a time (replacing one there), moved, deleted.
//! Each returns the next document, which the editor commits as one undo step; the animation's
//! own checks keep the keys in ascending time with one target per point.

use cagefree_core::scene::{Animation, AnimationError, PoseKey};

use super::document::Document;

/// Keys closer in time than this are at the same time: setting one there replaces it.
pub const SAME_TIME_S: f64 = 1e-6;

/// The document with a key of its current pose at `time_s` (replacing a key at that time).
pub fn with_key_set(document: &Document, time_s: f64) -> Result<Document, AnimationError> {
    let mut keys = keys_of(document);
    keys.retain(|key| (key.time_s - time_s).abs() >= SAME_TIME_S);
    keys.push(PoseKey {
        time_s,
        targets: document.deformed_points(),
    });
    with_keys(document, keys)
}

/// The document without key `key`; without any key once the last one goes.
pub fn with_key_deleted(document: &Document, key: usize) -> Result<Document, AnimationError> {
    let mut keys = keys_of(document);
    if key < keys.len() {
        keys.remove(key);
    }
    with_keys(document, keys)
}

/// The document with key `key` moved to `time_s`; refused onto another key's time.
pub fn with_key_moved(
    document: &Document,
    key: usize,
    time_s: f64,
) -> Result<Document, AnimationError> {
    let mut keys = keys_of(document);
    if let Some(moved) = keys.get_mut(key) {
        moved.time_s = time_s;
    }
    with_keys(document, keys)
}

fn keys_of(document: &Document) -> Vec<PoseKey> {
    document
        .animation
        .as_ref()
        .map_or_else(Vec::new, |animation| animation.keys().to_vec())
}

fn with_keys(document: &Document, mut keys: Vec<PoseKey>) -> Result<Document, AnimationError> {
    keys.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let mut next = document.clone();
    next.animation = if keys.is_empty() {
        None
    } else {
        Some(Animation::new(keys, document.control_points.len())?)
    };
    Ok(next)
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use cagefree_core::Mesh;
    use glam::DVec3;

    use super::*;
    use crate::app::model::document::MeshOrigin;

    fn document() -> Document {
        let mesh = Arc::new(Mesh {
            positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            triangles: vec![[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]],
        });
        Document::with_surrounding_points(
            mesh,
            MeshOrigin::Unsaved {
                name: "tetrahedron".to_owned(),
            },
        )
    }

    #[test]
    fn keys_are_set_replaced_moved_and_deleted_in_time_order() {
        let mut document = document();
        document = with_key_set(&document, 1.0).unwrap();
        document.control_points[0].deformed += DVec3::X;
        document = with_key_set(&document, 0.5).unwrap();
        let times = |d: &Document| -> Vec<f64> {
            d.animation
                .as_ref()
                .map_or_else(Vec::new, |a| a.keys().iter().map(|k| k.time_s).collect())
        };
        assert_eq!(times(&document), [0.5, 1.0]);
        // Setting a key at 1.0 again replaces that key.
        document = with_key_set(&document, 1.0).unwrap();
        assert_eq!(times(&document), [0.5, 1.0]);
        let animation = document.animation.clone().unwrap();
        assert_eq!(animation.keys()[1].targets, document.deformed_points());
        document = with_key_moved(&document, 0, 2.0).unwrap();
        assert_eq!(times(&document), [1.0, 2.0]);
        assert!(matches!(
            with_key_moved(&document, 0, 2.0),
            Err(AnimationError::NotAscending { .. })
        ));
        assert!(matches!(
            with_key_moved(&document, 0, -1.0),
            Err(AnimationError::NegativeTime { .. })
        ));
        document = with_key_deleted(&document, 1).unwrap();
        assert_eq!(times(&document), [1.0]);
        document = with_key_deleted(&document, 0).unwrap();
        assert_eq!(document.animation, None);
    }
}
