//! The animation export: a GLB that follows the glTF 2.0 rules a validator checks (accessor
//! bounds, min/max, buffer views, morph targets, the animation sampler), and whose morph
//! targets and sampler give back the keyed shapes and times.

use std::path::Path;
use std::sync::Arc;

use crate::animation::{Animation, PoseKey};
use crate::control_point_layouts::surrounding_points;
use crate::io::{MeshIoError, read_mesh, write_shape_animation};
use crate::posing::{AnimationShapes, BuildOptions, PosedMesh};
use crate::{HandleMode, Mesh, Scene};
use glam::{DVec3, Vec3};
use gltf::json;
use json::validation::Checked::Valid;

fn teapot() -> Mesh {
    read_mesh(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/teapot.obj"))
        .expect("the repository's teapot reads")
}

/// The teapot's 8 surrounding points plus one interior point, and three keys that bend it.
fn teapot_keys(mesh: &Mesh, mode: HandleMode) -> AnimationShapes {
    let (lo, hi) = mesh.bounds().expect("the teapot has vertices");
    let mut points = surrounding_points(lo, hi);
    points.push((lo + hi) * 0.5);
    let size = hi - lo;
    let keys = [0.0, 0.4, 1.5]
        .iter()
        .enumerate()
        .map(|(k, &time_s)| PoseKey {
            time_s,
            targets: points
                .iter()
                .enumerate()
                .map(|(i, &p)| p + DVec3::new(0.0, 0.1 * size.y * (k * (i % 3)) as f64, 0.0))
                .collect(),
        })
        .collect();
    let animation = Animation::new(keys, points.len()).expect("keys in ascending time");
    let scene = Scene::new(Arc::new(mesh.clone()), &points);
    let engine =
        PosedMesh::for_scene(&scene, &BuildOptions::default()).expect("points enclosing a volume");
    engine
        .animation_shapes(&animation, mode)
        .expect("one target per point")
}

/// Size in bytes of one component.
fn component_bytes(component: json::accessor::ComponentType) -> usize {
    use json::accessor::ComponentType::*;
    match component {
        I8 | U8 => 1,
        I16 | U16 => 2,
        U32 | F32 => 4,
    }
}

/// The bytes of a GLB split into its JSON document and binary chunk, checking the container:
/// header, lengths, 4-byte alignment of both chunks.
fn split_glb(bytes: &[u8]) -> (json::Root, &[u8]) {
    let word =
        |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes")) as usize;
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(word(4), 2, "GLB version");
    assert_eq!(word(8), bytes.len(), "header length");
    let json_length = word(12);
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json_length % 4, 0);
    let bin_at = 20 + json_length;
    let bin_length = word(bin_at);
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_length % 4, 0);
    assert_eq!(bin_at + 8 + bin_length, bytes.len());
    let root = json::Root::from_slice(&bytes[20..bin_at]).expect("the JSON chunk parses");
    (root, &bytes[bin_at + 8..])
}

/// The elements of accessor `index` as byte slices, after checking that it lies within its
/// view and its view within the buffer, that it is aligned to its component size, and that its
/// `min`/`max`, where given, are those of its data.
fn elements<'b>(root: &json::Root, bin: &'b [u8], index: usize) -> Vec<&'b [u8]> {
    let accessor = &root.accessors[index];
    let (Valid(component), Valid(type_)) = (accessor.component_type, accessor.type_) else {
        panic!("accessor {index}: invalid component type or type")
    };
    let component_size = component_bytes(component.0);
    let element = component_size * type_.multiplicity();
    let view = &root.buffer_views[accessor
        .buffer_view
        .expect("every accessor has a view")
        .value()];
    let stride = view.byte_stride.map_or(element, |s| s.0);
    assert!(
        stride >= element && stride.is_multiple_of(4),
        "accessor {index}: stride {stride}"
    );
    let view_start = view.byte_offset.map_or(0, |o| o.0 as usize);
    let view_end = view_start + view.byte_length.0 as usize;
    let buffer_length = root.buffers[view.buffer.value()].byte_length.0 as usize;
    assert!(
        view_end <= buffer_length && buffer_length <= bin.len(),
        "view past the buffer"
    );
    let offset = accessor.byte_offset.map_or(0, |o| o.0 as usize);
    assert_eq!(
        (view_start + offset) % component_size.max(4),
        0,
        "accessor {index}: alignment"
    );
    let count = accessor.count.0 as usize;
    assert!(count > 0, "accessor {index} is empty");
    assert!(
        offset + (count - 1) * stride + element <= view.byte_length.0 as usize,
        "accessor {index} reaches past its view"
    );
    let data = &bin[view_start + offset..];
    let elements: Vec<&[u8]> = (0..count)
        .map(|i| &data[i * stride..i * stride + element])
        .collect();
    if let (Some(min), Some(max)) = (&accessor.min, &accessor.max) {
        assert_eq!(component.0, json::accessor::ComponentType::F32);
        let bound = |value: &json::Value| -> Vec<f32> {
            let values = value.as_array().expect("bounds are arrays");
            values
                .iter()
                .map(|v| v.as_f64().expect("bounds are numbers") as f32)
                .collect()
        };
        let values: Vec<Vec<f32>> = elements.iter().map(|e| decode_f32(e)).collect();
        let per_component = |pick: fn(f32, f32) -> f32, start: f32| -> Vec<f32> {
            (0..type_.multiplicity())
                .map(|c| values.iter().map(|v| v[c]).fold(start, pick))
                .collect()
        };
        assert_eq!(
            bound(min),
            per_component(f32::min, f32::INFINITY),
            "accessor {index} min"
        );
        assert_eq!(
            bound(max),
            per_component(f32::max, f32::NEG_INFINITY),
            "accessor {index} max"
        );
    }
    elements
}

fn decode_f32(element: &[u8]) -> Vec<f32> {
    element
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
        .collect()
}

/// The values of a float accessor, checked as [`elements`] checks it.
fn floats(root: &json::Root, bin: &[u8], index: json::Index<json::Accessor>) -> Vec<f32> {
    let accessor = &root.accessors[index.value()];
    assert!(
        matches!(
            accessor.component_type,
            Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32
            ))
        ),
        "accessor {index}: not FLOAT"
    );
    let values: Vec<f32> = elements(root, bin, index.value())
        .iter()
        .flat_map(|e| decode_f32(e))
        .collect();
    assert!(values.iter().all(|v| v.is_finite()), "accessor {index}");
    values
}

fn target_of(
    root: &json::Root,
    view: Option<json::Index<json::buffer::View>>,
) -> Option<json::buffer::Target> {
    root.buffer_views[view.expect("every accessor has a view").value()]
        .target
        .map(|target| match target {
            Valid(target) => target,
            json::validation::Checked::Invalid => panic!("invalid view target"),
        })
}

fn vec3s(values: &[f32]) -> Vec<Vec3> {
    values.chunks(3).map(Vec3::from_slice).collect()
}

#[test]
fn the_export_follows_the_gltf_rules_and_gives_back_every_key() {
    let mesh = teapot();
    let shapes = teapot_keys(&mesh, HandleMode::Paper);
    let keys = &shapes.keys;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("anim.glb");
    write_shape_animation(&path, &mesh, &shapes).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    // The gltf crate's own validation of the whole document (indices, required fields,
    // POSITION bounds).
    gltf::Gltf::from_slice(&bytes).unwrap();
    let (root, bin) = split_glb(&bytes);
    assert_eq!(root.buffers.len(), 1);
    assert!(root.buffers[0].uri.is_none());

    let primitive = &root.meshes[0].primitives[0];
    let attribute = |semantic| primitive.attributes[&Valid(semantic)];
    let position = attribute(gltf::Semantic::Positions);
    let normal = attribute(gltf::Semantic::Normals);
    let rest = vec3s(&floats(&root, bin, position));
    let rest_normals = vec3s(&floats(&root, bin, normal));
    assert!(root.accessors[position.value()].min.is_some());
    assert_eq!(rest.len(), mesh.positions.len());
    for accessor in [position, normal] {
        let view = root.accessors[accessor.value()].buffer_view;
        assert_eq!(
            target_of(&root, view),
            Some(json::buffer::Target::ArrayBuffer)
        );
    }
    for n in &rest_normals {
        assert!(
            (n.length() - 1.0).abs() < 1e-5,
            "NORMAL {n} is not unit length"
        );
    }
    let indices = &root.accessors[primitive.indices.unwrap().value()];
    assert_eq!(
        target_of(&root, indices.buffer_view),
        Some(json::buffer::Target::ElementArrayBuffer)
    );
    assert_eq!(indices.count.0 as usize, 3 * mesh.triangles.len());
    assert_eq!(indices.type_, Valid(json::accessor::Type::Scalar));
    let corners = elements(&root, bin, primitive.indices.unwrap().value());
    assert!(
        corners
            .iter()
            .all(|c| { (u32::from_le_bytes((*c).try_into().unwrap()) as usize) < rest.len() })
    );
    // Every accessor, used or not, lies within its view and has the bounds of its data.
    for index in 0..root.accessors.len() {
        elements(&root, bin, index);
    }

    // One morph target per key, each with the base's vertex count, holding the key's shape.
    let targets = primitive.targets.as_ref().unwrap();
    assert_eq!(targets.len(), keys.len());
    let diagonal = mesh.bounds().map(|(lo, hi)| lo.distance(hi)).unwrap() as f32;
    for (target, key) in targets.iter().zip(keys) {
        let position = target.positions.unwrap();
        assert!(
            root.accessors[position.value()].min.is_some(),
            "morph POSITION needs bounds"
        );
        let displacement = vec3s(&floats(&root, bin, position));
        let normals = vec3s(&floats(&root, bin, target.normals.unwrap()));
        assert_eq!(displacement.len(), rest.len());
        assert_eq!(normals.len(), rest.len());
        for ((r, d), expected) in rest.iter().zip(&displacement).zip(&key.shape.positions) {
            assert!((r + d).distance(*expected) <= 1e-6 * diagonal);
        }
        for (n, dn) in rest_normals.iter().zip(&normals) {
            assert!(((n + dn).length() - 1.0).abs() < 1e-5);
        }
    }
    assert_eq!(root.meshes[0].weights, Some(vec![0.0; keys.len()]));
    let extras: serde_json::Value =
        serde_json::from_str(root.meshes[0].extras.as_ref().unwrap().get()).unwrap();
    assert_eq!(extras["targetNames"][2], "key 2 (1.5 s)");

    // One animation: LINEAR, the key times in, one-hot weights out.
    let animation = &root.animations[0];
    let sampler = &animation.samplers[0];
    assert_eq!(
        sampler.interpolation,
        Valid(json::animation::Interpolation::Linear)
    );
    let input = &root.accessors[sampler.input.value()];
    assert!(
        input.min.is_some() && input.max.is_some(),
        "sampler input needs bounds"
    );
    assert_eq!(input.type_, Valid(json::accessor::Type::Scalar));
    let times = floats(&root, bin, sampler.input);
    assert_eq!(
        times,
        keys.iter().map(|k| k.time_s as f32).collect::<Vec<_>>()
    );
    assert!(times.windows(2).all(|t| t[0] < t[1]) && times[0] >= 0.0);
    let weights = floats(&root, bin, sampler.output);
    assert_eq!(weights.len(), keys.len() * targets.len());
    for (k, row) in weights.chunks(targets.len()).enumerate() {
        let one_hot: Vec<f32> = (0..targets.len()).map(|t| f32::from(t == k)).collect();
        assert_eq!(row, one_hot);
    }
    for accessor in [sampler.input, sampler.output] {
        let view = root.accessors[accessor.value()].buffer_view;
        assert_eq!(
            target_of(&root, view),
            None,
            "animation data is no GPU buffer"
        );
    }
    let channel = &animation.channels[0];
    assert_eq!(
        channel.target.path,
        Valid(json::animation::Property::MorphTargetWeights)
    );
    assert_eq!(
        root.nodes[channel.target.node.value()]
            .mesh
            .map(|m| m.value()),
        Some(0)
    );

    // Our own reader reads the rest mesh.
    let read = read_mesh(&path).unwrap();
    assert_eq!(read.triangles, mesh.triangles);
    let read_f32: Vec<Vec3> = read.positions.iter().map(|p| p.as_vec3()).collect();
    assert_eq!(read_f32, rest);
}

#[test]
fn keys_glb_cannot_hold_are_refused_and_leave_no_file() {
    let mesh = teapot();
    let shapes = teapot_keys(&mesh, HandleMode::Interpolating);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("anim.glb");
    let refused = |shapes: &AnimationShapes| {
        let error = write_shape_animation(&path, &mesh, shapes).unwrap_err();
        assert!(!path.exists());
        error
    };
    // Two times that round to the same 32-bit float.
    let mut close = shapes.clone();
    close.keys[2].time_s = close.keys[1].time_s + 1e-12;
    let message = refused(&close).to_string();
    assert!(
        message.contains("key 2 is at")
            && message.contains("after key 1")
            && message.contains("further apart"),
        "{message}"
    );
    let mut huge = shapes.clone();
    huge.keys[1].shape.positions[7] = Vec3::new(0.0, f32::INFINITY, 0.0);
    assert!(matches!(
        refused(&huge),
        MeshIoError::KeyOutsideF32 { vertex: 7, .. }
    ));
    let mut short = shapes.clone();
    short.keys[0].shape.positions.pop();
    assert!(matches!(
        refused(&short),
        MeshIoError::KeyVertexCount { key: 0, .. }
    ));
    let mut no_normals = shapes.clone();
    no_normals.keys[1].shape.normals.pop();
    assert!(matches!(
        refused(&no_normals),
        MeshIoError::ShapeCount {
            key: Some(1),
            what: "normals",
            ..
        }
    ));
    let mut short_rest = shapes.clone();
    short_rest.rest.positions.pop();
    let error = refused(&short_rest);
    assert!(
        matches!(
            error,
            MeshIoError::ShapeCount {
                key: None,
                what: "positions",
                ..
            }
        ),
        "{error}"
    );
    assert!(error.to_string().contains("the rest shape"), "{error}");
    let none = AnimationShapes {
        keys: Vec::new(),
        ..shapes
    };
    assert!(matches!(refused(&none), MeshIoError::NoKeys { .. }));
}
