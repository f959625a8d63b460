//! A keyed animation out as glTF 2.0 (GLB): the rest mesh, one morph target per key, and one
//! animation that blends them.
//!
//! Target `k` holds key `k`'s shape as displacements from the rest shape: POSITION (with the
//! `min`/`max` the spec requires) and NORMAL. The animation has one sampler, the key times in,
//! one-hot weights out (target `k` weighs 1 at key `k`), interpolated linearly: between keys `k`
//! and `k + 1` the weights are `(1 − s, s)`, so the shape is `(1 − s) shape_k + s shape_k+1`,
//! which is the scene's own pose there (eq. 2 is linear in the targets). The mesh's default
//! weights are zero, so a viewer that does not play animations shows the rest mesh; the target
//! names go in the mesh's `extras.targetNames`, where Blender and three.js read shape key names.

use std::io::Write;
use std::path::Path;

use ::gltf::{Semantic, json};
use glam::Vec3;
use json::accessor::Type;
use json::animation::{Interpolation, Property};
use json::validation::Checked::Valid;
use rayon::prelude::*;

use super::write::{FloatUse, GlbBuilder, write_container};
use crate::Mesh;
use crate::first_where::first_where;
use crate::io::MeshIoError;
use crate::posing::{AnimationShapes, KeyShape};

/// Writes `rest` with the shapes of `animation` as one GLB (see the module documentation).
/// `rest` has passed the mesh checks, `f32` range included; the keys are checked here.
pub(in crate::io) fn write(
    out: &mut dyn Write,
    rest: &Mesh,
    animation: &AnimationShapes,
    file: &Path,
) -> Result<(), MeshIoError> {
    let keys = &animation.keys[..];
    check_times(keys, file)?;
    let vertices = rest.positions.len();
    let count_error = |key, what, count| MeshIoError::ShapeCount {
        file: file.to_owned(),
        key,
        what,
        count,
        vertices,
    };
    for (what, count) in [
        ("positions", animation.rest.positions.len()),
        ("normals", animation.rest.normals.len()),
    ] {
        if count != vertices {
            return Err(count_error(None, what, count));
        }
    }
    // Written from `rest`, whose positions have passed the `f32` range check; the rest shape's
    // positions are those same positions rounded.
    let rest_f32: Vec<Vec3> = rest.positions.par_iter().map(|p| p.as_vec3()).collect();
    let rest_normals = &animation.rest.normals;

    let mut document = GlbBuilder::default();
    // Positions and normals of the rest mesh and of every key, the indices, the times and the
    // weights.
    let count = keys.len();
    document.reserve(
        (2 + 2 * count) * 12 * rest_f32.len() + 12 * rest.triangles.len() + 4 * (count + 1) * count,
    );
    let attributes = [
        (
            Semantic::Positions,
            document.push_floats(
                components(&rest_f32),
                Type::Vec3,
                FloatUse::BoundedAttribute,
            ),
        ),
        (
            Semantic::Normals,
            document.push_floats(components(rest_normals), Type::Vec3, FloatUse::Attribute),
        ),
    ];
    let indices = document.push_indices(rest.triangles.iter().flatten().copied());
    let mut targets = Vec::with_capacity(keys.len());
    for (index, key) in keys.iter().enumerate() {
        let shape = &key.shape;
        if shape.positions.len() != vertices {
            return Err(MeshIoError::KeyVertexCount {
                file: file.to_owned(),
                key: index,
                positions: shape.positions.len(),
                vertices,
            });
        }
        if shape.normals.len() != vertices {
            return Err(count_error(Some(index), "normals", shape.normals.len()));
        }
        check_f32(&shape.positions, file, index, key)?;
        let displacements: Vec<Vec3> = shape
            .positions
            .par_iter()
            .zip(&rest_f32)
            .map(|(&p, &r)| p - r)
            .collect();
        check_f32(&displacements, file, index, key)?;
        let normal_displacements: Vec<Vec3> = shape
            .normals
            .par_iter()
            .zip(rest_normals)
            .map(|(&n, &r)| n - r)
            .collect();
        targets.push(json::mesh::MorphTarget {
            positions: Some(document.push_floats(
                components(&displacements),
                Type::Vec3,
                FloatUse::BoundedAttribute,
            )),
            normals: Some(document.push_floats(
                components(&normal_displacements),
                Type::Vec3,
                FloatUse::Attribute,
            )),
            tangents: None,
        });
    }
    let times = document.push_floats(
        keys.iter().map(|key| key.time_s as f32),
        Type::Scalar,
        FloatUse::BoundedAnimation,
    );
    let one_hot = (0..count).flat_map(|key| (0..count).map(move |target| f32::from(key == target)));
    let weights = document.push_floats(one_hot, Type::Scalar, FloatUse::Animation);

    let node = json::Index::new(0);
    let (mut root, bin) = document.finish(json::mesh::Primitive {
        attributes: attributes
            .into_iter()
            .map(|(semantic, accessor)| (Valid(semantic), accessor))
            .collect(),
        extensions: None,
        extras: Default::default(),
        indices: Some(indices),
        material: None,
        mode: Valid(json::mesh::Mode::Triangles),
        targets: Some(targets),
    });
    let mesh = &mut root.meshes[0];
    mesh.weights = Some(vec![0.0; count]);
    mesh.extras = target_names(keys);
    root.animations.push(json::Animation {
        extensions: None,
        extras: Default::default(),
        channels: vec![json::animation::Channel {
            sampler: json::Index::new(0),
            target: json::animation::Target {
                extensions: None,
                extras: Default::default(),
                node,
                path: Valid(Property::MorphTargetWeights),
            },
            extensions: None,
            extras: Default::default(),
        }],
        name: Some("keys".to_owned()),
        samplers: vec![json::animation::Sampler {
            extensions: None,
            extras: Default::default(),
            input: times,
            interpolation: Valid(Interpolation::Linear),
            output: weights,
        }],
    });
    write_container(out, &root, bin, file)
}

/// The coordinates of `vectors`, one after another.
fn components(vectors: &[Vec3]) -> impl Iterator<Item = f32> + '_ {
    vectors.iter().flat_map(|v| v.to_array())
}

/// Key times must stay strictly ascending, finite and not negative once narrowed to the `f32`
/// glTF stores them in.
fn check_times(keys: &[KeyShape], file: &Path) -> Result<(), MeshIoError> {
    if keys.is_empty() {
        return Err(MeshIoError::NoKeys {
            file: file.to_owned(),
        });
    }
    for (index, key) in keys.iter().enumerate() {
        let stored = key.time_s as f32;
        let previous = index.checked_sub(1);
        let after_previous = previous.is_none_or(|p| (keys[p].time_s as f32) < stored);
        if !(stored.is_finite() && stored >= 0.0 && after_previous) {
            return Err(MeshIoError::KeyTime {
                file: file.to_owned(),
                key: index,
                time_s: key.time_s,
                previous: previous.map(|p| (p, keys[p].time_s)),
            });
        }
    }
    Ok(())
}

/// Fails on the first of `positions` (of key `index`) that is not finite in `f32`.
fn check_f32(
    positions: &[Vec3],
    file: &Path,
    index: usize,
    key: &KeyShape,
) -> Result<(), MeshIoError> {
    match first_where(positions, |p| !p.is_finite()) {
        None => Ok(()),
        Some(vertex) => Err(MeshIoError::KeyOutsideF32 {
            file: file.to_owned(),
            key: index,
            time_s: key.time_s,
            vertex,
        }),
    }
}

/// `{"targetNames": ["key 0 (0 s)", ...]}`.
fn target_names(keys: &[KeyShape]) -> json::Extras {
    let names: Vec<String> = keys
        .iter()
        .enumerate()
        .map(|(index, key)| format!("key {index} ({} s)", key.time_s))
        .collect();
    let extras = serde_json::json!({ "targetNames": names });
    serde_json::value::to_raw_value(&extras).ok()
}
