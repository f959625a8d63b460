//! Writing glTF: a mesh as one document, and the builder of documents with one binary buffer
//! that the animation writer shares.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use ::gltf::Semantic;
use ::gltf::json;
use ::gltf::mesh::Mode;
use base64::Engine as _;
use json::accessor::{ComponentType, Type};
use json::buffer::Target;
use json::validation::Checked::Valid;
use json::validation::USize64;

use super::{GLB_HEADER_BYTES, GLB_MAGIC};
use crate::Mesh;
use crate::io::{MeshFormat, MeshIoError, write_failed};

/// Writes one glTF document: a single mesh, node and scene; `f32` positions (all glTF allows)
/// with the min/max the spec requires, `u32` indices, and the optional colours as `COLOR_0`,
/// converted from sRGB to the linear float RGB glTF specifies so that viewers show the colours
/// given. GLB puts the data in its binary chunk; `.gltf` embeds it as a base64 data URI, so the
/// file stands alone and is replaced in one atomic write like every other format.
pub(in crate::io) fn write(
    out: &mut dyn Write,
    mesh: &Mesh,
    vertex_colors: Option<&[[u8; 3]]>,
    format: MeshFormat,
    file: &Path,
) -> Result<(), MeshIoError> {
    let mut document = GlbBuilder::default();
    let mut attributes = BTreeMap::new();
    let position_floats = mesh.positions.iter().flat_map(|p| p.as_vec3().to_array());
    attributes.insert(
        Valid(Semantic::Positions),
        document.push_floats(position_floats, Type::Vec3, FloatUse::BoundedAttribute),
    );
    if let Some(colors) = vertex_colors {
        let linear = colors
            .iter()
            .flatten()
            .map(|&channel| linear_from_srgb(channel));
        attributes.insert(
            Valid(Semantic::Colors(0)),
            document.push_floats(linear, Type::Vec3, FloatUse::Attribute),
        );
    }
    let indices = document.push_indices(mesh.triangles.iter().flatten().copied());
    let (mut root, bin) = document.finish(json::mesh::Primitive {
        attributes,
        extensions: None,
        extras: Default::default(),
        indices: Some(indices),
        material: None,
        mode: Valid(Mode::Triangles),
        targets: None,
    });
    if format == MeshFormat::Gltf {
        let encoded = base64::engine::general_purpose::STANDARD.encode(&bin);
        root.buffers[0].uri = Some(format!("data:application/octet-stream;base64,{encoded}"));
        return root
            .to_writer_pretty(out)
            .map_err(|error| write_failed(file)(std::io::Error::other(error)));
    }
    write_container(out, &root, bin, file)
}

/// Writes `root` and its binary buffer `bin` as a GLB container.
pub(super) fn write_container(
    out: &mut dyn Write,
    root: &json::Root,
    bin: Vec<u8>,
    file: &Path,
) -> Result<(), MeshIoError> {
    let json_bytes = root
        .to_vec()
        .map_err(|error| write_failed(file)(std::io::Error::other(error)))?;
    // The header, two chunk headers and the two chunks, each padded to 4 bytes.
    let total_bytes = (GLB_HEADER_BYTES + 16) as u64
        + json_bytes.len().next_multiple_of(4) as u64
        + bin.len() as u64;
    let length = u32::try_from(total_bytes).map_err(|_| MeshIoError::TooLargeToWrite {
        file: file.to_owned(),
        format: MeshFormat::Glb,
        detail: format!("{total_bytes} bytes, GLB holds at most {} bytes", u32::MAX),
    })?;
    let glb = ::gltf::binary::Glb {
        header: ::gltf::binary::Header {
            magic: *GLB_MAGIC,
            version: 2,
            length,
        },
        json: Cow::Owned(json_bytes),
        bin: Some(Cow::Owned(bin)),
    };
    glb.to_writer(out).map_err(|error| {
        write_failed(file)(match error {
            ::gltf::Error::Io(error) => error,
            other => std::io::Error::other(other.to_string()),
        })
    })
}

/// What `f32` data is for, which decides its view's target and whether its accessor carries
/// the `min`/`max` bounds the spec requires for some uses (positions, morph target positions,
/// animation times).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum FloatUse {
    Attribute,
    BoundedAttribute,
    /// Animation sampler data, which no GPU buffer binds: its view has no target.
    Animation,
    BoundedAnimation,
}

/// A glTF document under construction with one binary buffer, which every view points into.
#[derive(Default)]
pub(super) struct GlbBuilder {
    pub(super) root: json::Root,
    bin: Vec<u8>,
}

impl GlbBuilder {
    /// Appends tightly packed `f32` data and returns its accessor; bounds, where `use_` has
    /// them, are those of the values as stored.
    pub(super) fn push_floats(
        &mut self,
        floats: impl Iterator<Item = f32>,
        type_: Type,
        use_: FloatUse,
    ) -> json::Index<json::Accessor> {
        let start = self.bin.len();
        let components = type_.multiplicity();
        let bounded = matches!(
            use_,
            FloatUse::BoundedAttribute | FloatUse::BoundedAnimation
        );
        let mut min = vec![f32::INFINITY; components];
        let mut max = vec![f32::NEG_INFINITY; components];
        let mut component = 0;
        for value in floats {
            if bounded {
                min[component] = min[component].min(value);
                max[component] = max[component].max(value);
            }
            component = if component + 1 == components {
                0
            } else {
                component + 1
            };
            self.bin.extend_from_slice(&value.to_le_bytes());
        }
        let count = (self.bin.len() - start) / (4 * components);
        let target = match use_ {
            FloatUse::Attribute | FloatUse::BoundedAttribute => Some(Target::ArrayBuffer),
            FloatUse::Animation | FloatUse::BoundedAnimation => None,
        };
        let view = self.push_view(start, target);
        let [min, max] = if bounded && count > 0 {
            [Some(min), Some(max)].map(|bound| bound.map(json::Value::from))
        } else {
            [None, None]
        };
        self.push_accessor(view, count, ComponentType::F32, type_, min, max)
    }

    /// Makes room for `bytes` more bytes of data at once (a large document otherwise grows its
    /// buffer by copies).
    pub(super) fn reserve(&mut self, bytes: usize) {
        self.bin.reserve_exact(bytes);
    }

    pub(super) fn push_indices(
        &mut self,
        indices: impl Iterator<Item = u32>,
    ) -> json::Index<json::Accessor> {
        let start = self.bin.len();
        self.bin.extend(indices.flat_map(u32::to_le_bytes));
        let count = (self.bin.len() - start) / 4;
        let view = self.push_view(start, Some(Target::ElementArrayBuffer));
        self.push_accessor(view, count, ComponentType::U32, Type::Scalar, None, None)
    }

    /// A view of the bytes appended since `start` (always a multiple of 4, as glTF requires).
    fn push_view(
        &mut self,
        start: usize,
        target: Option<Target>,
    ) -> json::Index<json::buffer::View> {
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(self.bin.len() - start),
            byte_offset: Some(USize64::from(start)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: target.map(Valid),
        })
    }

    fn push_accessor(
        &mut self,
        view: json::Index<json::buffer::View>,
        count: usize,
        component: ComponentType,
        type_: Type,
        min: Option<json::Value>,
        max: Option<json::Value>,
    ) -> json::Index<json::Accessor> {
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// Adds the buffer, one mesh of `primitive`, its node and the default scene.
    pub(super) fn finish(mut self, primitive: json::mesh::Primitive) -> (json::Root, Vec<u8>) {
        self.root.asset.generator = Some("cagefree".to_owned());
        self.root.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            extensions: None,
            extras: Default::default(),
            name: None,
            uri: None,
        });
        let mesh = self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: None,
            primitives: vec![primitive],
            weights: None,
        });
        let node = self.root.push(json::Node {
            mesh: Some(mesh),
            ..Default::default()
        });
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: None,
            nodes: vec![node],
        });
        self.root.scene = Some(scene);
        (self.root, self.bin)
    }
}

/// The sRGB transfer function, inverted: glTF vertex colours are linear.
fn linear_from_srgb(channel: u8) -> f32 {
    let encoded = f32::from(channel) / 255.0;
    if encoded <= 0.04045 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}
