//! Keys stay consistent when control points are inserted: the new point's keyed targets keep
//! every key's shape (exactly where the rule says it can), on seeded random scenes.

use super::common::{jitter, random_points, random_vertices};
use crate::animation::{Animation, PoseKey};
use crate::point_insertion::PointInsertion;
use crate::{Deformer, HandleMode};
use glam::DVec3;

/// Three keys of random poses of `points`.
fn random_animation(rng: &mut fastrand::Rng, points: &[DVec3]) -> Animation {
    let keys = (0..3)
        .map(|k| PoseKey {
            time_s: f64::from(k) * 0.75,
            targets: points.iter().map(|&p| p + jitter(rng, 0.3)).collect(),
        })
        .collect();
    Animation::new(keys, points.len()).expect("finite keys in ascending time")
}

/// The largest distance between the shapes of every key before and after the insertion.
fn shape_change(
    before: &Deformer,
    after: &Deformer,
    old: &Animation,
    new: &Animation,
    mode: HandleMode,
) -> f64 {
    old.keys()
        .iter()
        .zip(new.keys())
        .map(|(old_key, new_key)| {
            let was = before
                .deform(&old_key.targets, mode)
                .expect("one target per point");
            let is = after
                .deform(&new_key.targets, mode)
                .expect("one target per point");
            was.iter()
                .zip(&is)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn an_interior_point_keeps_every_keys_shape_under_both_handle_modes() {
    let mut rng = fastrand::Rng::with_seed(18);
    let mut exact = 0;
    for scene in 0..8 {
        let mode = HandleMode::ALL[scene % 2];
        let points = random_points(&mut rng, 3);
        let vertices = random_vertices(&mut rng, &points, 400);
        let before = Deformer::new(&vertices, &points).unwrap();
        let animation = random_animation(&mut rng, &points);
        let rest = jitter(&mut rng, 0.6);
        let insertion = PointInsertion::new(&points, mode, rest).unwrap();
        let mut keyed = animation.clone();
        keyed.insert_point(&insertion).unwrap();
        assert_eq!(keyed.point_count(), points.len() + 1);
        let mut after = before.clone();
        let change_set = after.insert_point(rest).unwrap();
        let change = shape_change(&before, &after, &animation, &keyed, mode);
        if !insertion.keeps_shapes() {
            // Near a face or an edge of its cell: the neighbours are split too, and the shapes
            // move by about the point's distance to that face times the poses' bend.
            assert!(change_set.cells.removed.len() > 1, "scene {scene}");
            assert!(
                change < 1e-2,
                "scene {scene} ({mode:?}): shapes moved by {change}"
            );
            continue;
        }
        exact += 1;
        assert!(
            change < 1e-12,
            "scene {scene} ({mode:?}): shapes moved by {change}"
        );

        // The rule matters: in paper mode, keying the new point where eq. 2 carries its rest
        // position (what looks natural) moves the mesh near it.
        if mode == HandleMode::Paper {
            let carried = Deformer::new(&[rest], &points).unwrap();
            let mut naive = animation.clone();
            let naive_keys: Vec<PoseKey> = naive
                .keys()
                .iter()
                .map(|key| {
                    let mut targets = key.targets.clone();
                    targets.push(carried.deform(&key.targets, mode).unwrap()[0]);
                    PoseKey {
                        time_s: key.time_s,
                        targets,
                    }
                })
                .collect();
            naive = Animation::new(naive_keys, points.len() + 1).unwrap();
            let naive_change = shape_change(&before, &after, &animation, &naive, mode);
            assert!(naive_change > 1e-4, "scene {scene}: {naive_change}");
        }
    }
    assert!(exact >= 6, "only {exact} of 8 insertions split one cell");
}

#[test]
fn a_point_that_changes_the_hull_is_keyed_where_each_pose_carries_it() {
    let mut rng = fastrand::Rng::with_seed(19);
    for scene in 0..4 {
        let mode = HandleMode::ALL[scene % 2];
        let points = random_points(&mut rng, 2);
        let animation = random_animation(&mut rng, &points);
        // Outside the hull, and (with only hull points) the first interior point.
        let hull_only = &points[..8];
        let hull_animation = Animation::new(
            animation
                .keys()
                .iter()
                .map(|key| PoseKey {
                    time_s: key.time_s,
                    targets: key.targets[..8].to_vec(),
                })
                .collect(),
            8,
        )
        .unwrap();
        for (points, animation, rest) in [
            (&points[..], &animation, DVec3::new(2.5, 0.1, -0.2)),
            (hull_only, &hull_animation, jitter(&mut rng, 0.5)),
        ] {
            let insertion = PointInsertion::new(points, mode, rest).unwrap();
            assert!(!insertion.keeps_shapes(), "scene {scene}");
            let mut keyed = animation.clone();
            keyed.insert_point(&insertion).unwrap();
            // Eq. 2 at the rest position: a mesh vertex placed there.
            let carried = Deformer::new(&[rest], points).unwrap();
            for key in keyed.keys() {
                let (old, new) = key.targets.split_at(points.len());
                let expected = carried.deform(old, mode).unwrap()[0];
                assert!(
                    new[0].distance(expected) < 1e-6,
                    "scene {scene}: {} vs {expected}",
                    new[0]
                );
            }
        }
    }
}

#[test]
fn an_insertion_that_cannot_be_made_or_keys_of_other_points_change_nothing() {
    let mut rng = fastrand::Rng::with_seed(20);
    let points = random_points(&mut rng, 1);
    let duplicate = PointInsertion::new(&points, HandleMode::Paper, points[3]);
    assert!(duplicate.is_err());
    let insertion = PointInsertion::new(&points, HandleMode::Paper, DVec3::ZERO).unwrap();
    let mut other = random_animation(&mut rng, &points[..8]);
    let before = other.clone();
    assert!(other.insert_point(&insertion).is_err());
    assert_eq!(other, before);
}
