//! Keyframes: poses of the control points at times, sampled with linear interpolation.
//!
//! A key holds one target per control point (what the scene calls `deformed`), in the points'
//! insertion order. Between two keys the targets move linearly; before the first key and after
//! the last they hold still (as Blender and glTF players do). Eq. 2 is linear in the targets,
//! under either handle mode, so the mesh moves linearly between the keyed shapes too: a morph
//! target per key with linearly interpolated weights reproduces every frame exactly.

use crate::error::{ContractError, DeformationError};
use crate::point_insertion::PointInsertion;
use glam::DVec3;

/// The control points' targets at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseKey {
    /// Seconds from the start of the animation.
    pub time_s: f64,
    /// One target per control point, in insertion order.
    pub targets: Vec<DVec3>,
}

/// What makes a list of keys unusable. Each message says which key and how to fix it; a scene
/// file adds its name in front.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnimationError {
    #[error(
        "it has no keys; add at least one key, or remove \"animation\" for a scene without one"
    )]
    NoKeys,

    #[error("key {key} has the time {time_s}; give every key a finite time in seconds, 0 or later")]
    NonFiniteTime { key: usize, time_s: f64 },

    #[error(
        "key {key} is at {time_s} s, before the start of the animation; key times count seconds from 0 (as glTF animations do), so shift every key by the same amount"
    )]
    NegativeTime { key: usize, time_s: f64 },

    #[error(
        "key {key} is at {time_s} s, not after key {previous} at {previous_time_s} s; list the keys in strictly ascending time, without two at the same time"
    )]
    NotAscending {
        key: usize,
        time_s: f64,
        previous: usize,
        previous_time_s: f64,
    },

    #[error(
        "key {key} (at {time_s} s) has {targets} deformed positions, but there are {points} control points; give one position per control point, in the order of \"control_points\""
    )]
    WrongPointCount {
        key: usize,
        time_s: f64,
        targets: usize,
        points: usize,
    },

    #[error(
        "key {key} (at {time_s} s) gives control point {point} the non-finite position {position:?}; give it finite coordinates"
    )]
    NonFiniteTarget {
        key: usize,
        time_s: f64,
        point: usize,
        position: [f64; 3],
    },
}

/// Keys in strictly ascending time, at least one, each with the same number of targets: the
/// constructor checks it and every edit keeps it.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    keys: Vec<PoseKey>,
}

impl Animation {
    /// Checks `keys` for a scene of `point_count` control points.
    pub fn new(keys: Vec<PoseKey>, point_count: usize) -> Result<Self, AnimationError> {
        if keys.is_empty() {
            return Err(AnimationError::NoKeys);
        }
        for (index, key) in keys.iter().enumerate() {
            validate_key(index, key, point_count)?;
            if let Some(previous) = index.checked_sub(1)
                && keys[previous].time_s >= key.time_s
            {
                return Err(AnimationError::NotAscending {
                    key: index,
                    time_s: key.time_s,
                    previous,
                    previous_time_s: keys[previous].time_s,
                });
            }
        }
        Ok(Self { keys })
    }

    pub fn keys(&self) -> &[PoseKey] {
        &self.keys
    }

    /// Targets per key (the scene's control-point count).
    pub fn point_count(&self) -> usize {
        self.keys[0].targets.len()
    }

    /// Fails unless every key has `point_count` targets (keys edited apart from their scene).
    pub fn check_point_count(&self, point_count: usize) -> Result<(), AnimationError> {
        let key = &self.keys[0];
        if key.targets.len() == point_count {
            return Ok(());
        }
        Err(AnimationError::WrongPointCount {
            key: 0,
            time_s: key.time_s,
            targets: key.targets.len(),
            points: point_count,
        })
    }

    /// The times of the first and last keys, in seconds.
    pub fn time_range_s(&self) -> (f64, f64) {
        (self.keys[0].time_s, self.keys[self.keys.len() - 1].time_s)
    }

    /// The targets at `time_s`: a key's own targets at its time, linear between keys, the
    /// first or last key's before or after them (a NaN time gives the first key's).
    pub fn sample(&self, time_s: f64) -> Vec<DVec3> {
        // The first key at or after `time_s`.
        let next = self.keys.partition_point(|key| key.time_s < time_s);
        if next == 0 || time_s.is_nan() {
            return self.keys[0].targets.clone();
        }
        let Some(after) = self.keys.get(next) else {
            return self.keys[next - 1].targets.clone();
        };
        if after.time_s == time_s {
            return after.targets.clone();
        }
        let before = &self.keys[next - 1];
        let t = (time_s - before.time_s) / (after.time_s - before.time_s);
        before
            .targets
            .iter()
            .zip(&after.targets)
            .map(|(&a, &b)| a.lerp(b, t))
            .collect()
    }

    /// Appends the point `insertion` describes to every key, where the rule of
    /// the insertion rule (`PointInsertion`) puts it in that key's pose. Fails, changing nothing, when the keys
    /// are not for the points the insertion was planned on.
    pub fn insert_point(&mut self, insertion: &PointInsertion) -> Result<(), DeformationError> {
        let added: Vec<DVec3> = self
            .keys
            .iter()
            .map(|key| insertion.target_in(&key.targets))
            .collect::<Result<_, _>>()?;
        for (key, target) in self.keys.iter_mut().zip(added) {
            key.targets.push(target);
        }
        Ok(())
    }

    /// Drops control point `index` from every key; later points move down by one.
    pub fn remove_point(&mut self, index: usize) -> Result<(), ContractError> {
        self.check_point(index)?;
        for key in &mut self.keys {
            key.targets.remove(index);
        }
        Ok(())
    }

    /// Moves control point `from` to place `to` of the insertion order in every key, as a
    /// reordering of the scene's points does.
    pub fn move_point(&mut self, from: usize, to: usize) -> Result<(), ContractError> {
        self.check_point(from)?;
        self.check_point(to)?;
        for key in &mut self.keys {
            let target = key.targets.remove(from);
            key.targets.insert(to, target);
        }
        Ok(())
    }

    fn check_point(&self, index: usize) -> Result<(), ContractError> {
        ContractError::check_point(index, self.point_count())
    }
}

fn validate_key(index: usize, key: &PoseKey, point_count: usize) -> Result<(), AnimationError> {
    let time_s = key.time_s;
    if !time_s.is_finite() {
        return Err(AnimationError::NonFiniteTime { key: index, time_s });
    }
    if time_s < 0.0 {
        return Err(AnimationError::NegativeTime { key: index, time_s });
    }
    if key.targets.len() != point_count {
        return Err(AnimationError::WrongPointCount {
            key: index,
            time_s,
            targets: key.targets.len(),
            points: point_count,
        });
    }
    if let Some(point) = key.targets.iter().position(|p| !p.is_finite()) {
        return Err(AnimationError::NonFiniteTarget {
            key: index,
            time_s,
            point,
            position: key.targets[point].to_array(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(time_s: f64, targets: &[[f64; 3]]) -> PoseKey {
        PoseKey {
            time_s,
            targets: targets.iter().copied().map(DVec3::from_array).collect(),
        }
    }

    fn two_keys() -> Animation {
        Animation::new(
            vec![
                key(0.5, &[[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]),
                key(2.5, &[[2.0, 0.0, -4.0], [1.0, 2.0, 3.0]]),
            ],
            2,
        )
        .unwrap()
    }

    #[test]
    fn sampling_is_exact_at_keys_linear_between_and_held_outside() {
        let animation = two_keys();
        let keys = animation.keys();
        assert_eq!(animation.sample(0.5), keys[0].targets);
        assert_eq!(animation.sample(2.5), keys[1].targets);
        assert_eq!(animation.sample(-3.0), keys[0].targets);
        assert_eq!(animation.sample(f64::NAN), keys[0].targets);
        assert_eq!(animation.sample(1e9), keys[1].targets);
        let middle = animation.sample(1.0);
        assert_eq!(middle[0], DVec3::new(0.5, 0.0, -1.0));
        assert_eq!(middle[1], DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(animation.time_range_s(), (0.5, 2.5));
    }

    #[test]
    fn bad_keys_are_refused_with_the_key_and_the_fix() {
        let check = |keys: Vec<PoseKey>| Animation::new(keys, 1).unwrap_err();
        assert_eq!(check(vec![]), AnimationError::NoKeys);
        let one = [[0.0; 3]];
        assert!(matches!(
            check(vec![key(0.0, &one), key(1.0, &one), key(1.0, &one)]),
            AnimationError::NotAscending {
                key: 2,
                previous: 1,
                ..
            }
        ));
        let reversed = check(vec![key(2.0, &one), key(1.0, &one)]).to_string();
        assert!(
            reversed.contains("key 1 is at 1 s, not after key 0 at 2 s")
                && reversed.contains("strictly ascending"),
            "{reversed}"
        );
        assert!(matches!(
            check(vec![key(-0.5, &one)]),
            AnimationError::NegativeTime { key: 0, .. }
        ));
        assert!(matches!(
            check(vec![key(0.0, &one), key(f64::INFINITY, &one)]),
            AnimationError::NonFiniteTime { key: 1, .. }
        ));
        let short = check(vec![key(0.0, &one), key(1.0, &[])]).to_string();
        assert!(
            short.contains(
                "key 1 (at 1 s) has 0 deformed positions, but there are 1 control points"
            ),
            "{short}"
        );
        assert!(matches!(
            check(vec![key(0.0, &[[0.0, f64::NAN, 0.0]])]),
            AnimationError::NonFiniteTarget {
                key: 0,
                point: 0,
                ..
            }
        ));
    }

    #[test]
    fn deleting_and_moving_points_edit_every_key_alike() {
        let mut animation = two_keys();
        animation.move_point(1, 0).unwrap();
        assert_eq!(animation.keys()[1].targets[0], DVec3::new(1.0, 2.0, 3.0));
        animation.remove_point(0).unwrap();
        assert_eq!(animation.point_count(), 1);
        assert_eq!(
            animation.keys()[1].targets,
            vec![DVec3::new(2.0, 0.0, -4.0)]
        );
        assert_eq!(
            animation.remove_point(1),
            Err(ContractError::NoSuchPoint { index: 1, count: 1 })
        );
        assert!(animation.check_point_count(1).is_ok());
        assert!(matches!(
            animation.check_point_count(2),
            Err(AnimationError::WrongPointCount {
                targets: 1,
                points: 2,
                ..
            })
        ));
    }
}
