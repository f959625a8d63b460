//! Stanford PLY: ascii and binary of either byte order in, binary little endian out.
//!
//! Read with ply-rs-bw, the maintained fork of ply-rs: it is fuzzed upstream, has no `unsafe`,
//! caps its preallocation, and can parse straight into our own element types (no per-vertex
//! property map), which keeps the 557k-vertex models well under a second. Before parsing, the
//! header's element counts are checked against the bytes that follow it, so a header that claims
//! 10^12 faces fails at once instead of looping. Written by hand: the binary layout is a few
//! lines, and ply-rs-bw's writer would need a copy of the whole mesh in its element type.

use std::io::Write;

use glam::DVec3;
use ply_rs_bw::parser::{ParseError, Parser, Reader};
use ply_rs_bw::ply::{
    ElementDef, Encoding, Header, PropertyAccess, PropertyAccessResult, PropertyType, ScalarType,
};

use super::{MeshFormat, MeshIoError, write_failed};
use crate::Mesh;

const VERTEX_ELEMENT: &str = "vertex";
const FACE_ELEMENT: &str = "face";
const COORDINATE_PROPERTIES: [&str; 3] = ["x", "y", "z"];
/// `vertex_indices` is the common name; some exporters (and the PLY paper's example) write
/// `vertex_index`.
const INDEX_PROPERTIES: [&str; 2] = ["vertex_indices", "vertex_index"];

pub(super) fn read(bytes: &[u8], file: &str) -> Result<Mesh, MeshIoError> {
    let parse_failed = |error: ParseError| {
        let format = MeshFormat::Ply;
        let file = file.to_owned();
        let detail = error.to_string();
        if error.kind() == std::io::ErrorKind::UnexpectedEof {
            MeshIoError::Truncated {
                file,
                format,
                detail,
            }
        } else {
            MeshIoError::Malformed {
                file,
                format,
                detail,
            }
        }
    };
    let mut reader = Reader::new(bytes);
    let header = Parser::<Skipped>::new()
        .read_header(&mut reader)
        .map_err(parse_failed)?;
    check_header(&header, reader.get_ref().len(), file)?;

    let mut mesh = Mesh::default();
    for element in header.elements.values() {
        match element.name.as_str() {
            VERTEX_ELEMENT => {
                let vertices = Parser::<PlyVertex>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(parse_failed)?;
                mesh.positions = vertices.into_iter().map(|vertex| vertex.0).collect();
            }
            FACE_ELEMENT => {
                let faces = Parser::<PlyFace>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(parse_failed)?;
                mesh.triangles.reserve(faces.len());
                for (face, corners) in faces.iter().enumerate() {
                    push_fan(&mut mesh.triangles, corners.as_slice(), face, file)?;
                }
            }
            _ => {
                Parser::<Skipped>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(parse_failed)?;
            }
        }
    }
    Ok(mesh)
}

/// Checks that the vertex element has scalar `x y z`, that faces index with integers, and that
/// the declared element counts fit in the bytes after the header.
fn check_header(header: &Header, payload_bytes: usize, file: &str) -> Result<(), MeshIoError> {
    let malformed = |detail: String| MeshIoError::Malformed {
        file: file.to_owned(),
        format: MeshFormat::Ply,
        detail,
    };
    if let Some(vertex) = header.elements.get(VERTEX_ELEMENT) {
        for name in COORDINATE_PROPERTIES {
            match vertex.properties.get(name).map(|p| &p.data_type) {
                Some(PropertyType::Scalar(_)) => {}
                Some(PropertyType::List(..)) => {
                    return Err(malformed(format!("vertex property {name} is a list")));
                }
                None => {
                    return Err(malformed(format!(
                        "the vertex element has no property {name}"
                    )));
                }
            }
        }
    }
    if let Some(face) = header.elements.get(FACE_ELEMENT) {
        let index_type = INDEX_PROPERTIES
            .iter()
            .find_map(|&name| face.properties.get(name))
            .map(|p| &p.data_type);
        match index_type {
            Some(PropertyType::List(_, ScalarType::Float | ScalarType::Double)) => {
                return Err(malformed("face indices are stored as floats".to_owned()));
            }
            Some(PropertyType::List(..)) => {}
            _ => {
                return Err(malformed(
                    "the face element has no list property vertex_indices".to_owned(),
                ));
            }
        }
    }

    let mut needed_bytes: u128 = 0;
    for element in header.elements.values() {
        let entry_bytes = min_entry_bytes(element, header.encoding);
        needed_bytes += element.count as u128 * entry_bytes as u128;
    }
    let slack = u128::from(header.encoding == Encoding::Ascii);
    if needed_bytes > payload_bytes as u128 + slack {
        return Err(MeshIoError::Truncated {
            file: file.to_owned(),
            format: MeshFormat::Ply,
            detail: format!(
                "the header declares elements that need at least {needed_bytes} bytes, but only {payload_bytes} bytes follow it"
            ),
        });
    }
    Ok(())
}

/// The fewest bytes one entry of `element` can take: empty lists, one-digit ascii numbers. At
/// least 1 even for an element without properties, so its count is bounded by the file size too.
fn min_entry_bytes(element: &ElementDef, encoding: Encoding) -> usize {
    let bytes = match encoding {
        // A digit and a separator (space or newline) per property.
        Encoding::Ascii => 2 * element.properties.len(),
        Encoding::BinaryBigEndian | Encoding::BinaryLittleEndian => element
            .properties
            .values()
            .map(|p| match &p.data_type {
                PropertyType::Scalar(scalar) | PropertyType::List(scalar, _) => {
                    scalar_bytes(scalar)
                }
            })
            .sum(),
    };
    bytes.max(1)
}

fn scalar_bytes(scalar: &ScalarType) -> usize {
    match scalar {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}

/// Appends the fan triangulation of one polygon, rejecting indices that are negative or too
/// large for `u32` (the upper bound against the vertex count is checked by `validate_mesh`).
fn push_fan(
    triangles: &mut Vec<[u32; 3]>,
    corners: &[i64],
    face: usize,
    file: &str,
) -> Result<(), MeshIoError> {
    let malformed = |detail: String| MeshIoError::Malformed {
        file: file.to_owned(),
        format: MeshFormat::Ply,
        detail: format!("face {face} {detail}"),
    };
    let index = |corner: i64| {
        u32::try_from(corner)
            .map_err(|_| malformed(format!("has the invalid vertex index {corner}")))
    };
    let [first, second, rest @ ..] = corners else {
        return Err(malformed(format!(
            "has {} corners; a face needs at least 3",
            corners.len()
        )));
    };
    if rest.is_empty() {
        return Err(malformed(
            "has 2 corners; a face needs at least 3".to_owned(),
        ));
    }
    let first = index(*first)?;
    let mut previous = index(*second)?;
    for &corner in rest {
        let next = index(corner)?;
        triangles.push([first, previous, next]);
        previous = next;
    }
    Ok(())
}

/// Elements other than vertices and faces (edges, materials, ...): parsed to stay in step with
/// the file, then dropped. Zero-sized, so a `Vec` of them never allocates.
struct Skipped;

impl PropertyAccess for Skipped {
    fn new() -> Self {
        Self
    }
}

/// A vertex position; every scalar type converts to `f64` without loss.
struct PlyVertex(DVec3);

impl PlyVertex {
    fn set(&mut self, name: &str, value: f64) -> PropertyAccessResult {
        match name {
            "x" => self.0.x = value,
            "y" => self.0.y = value,
            "z" => self.0.z = value,
            _ => return PropertyAccessResult::Ignored,
        }
        PropertyAccessResult::Set
    }
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self(DVec3::ZERO)
    }
    fn set_char(&mut self, name: &str, value: i8) -> PropertyAccessResult {
        self.set(name, value.into())
    }
    fn set_uchar(&mut self, name: &str, value: u8) -> PropertyAccessResult {
        self.set(name, value.into())
    }
    fn set_short(&mut self, name: &str, value: i16) -> PropertyAccessResult {
        self.set(name, value.into())
    }
    fn set_ushort(&mut self, name: &str, value: u16) -> PropertyAccessResult {
        self.set(name, value.into())
    }
    fn set_int(&mut self, name: &str, value: i32) -> PropertyAccessResult {
        self.set(name, value.into())
    }
    fn set_uint(&mut self, name: &str, value: u32) -> PropertyAccessResult {
        self.set(name, value.into())
    }
    fn set_float(&mut self, name: &str, value: f32) -> PropertyAccessResult {
        self.set(name, value.into())
    }
    fn set_double(&mut self, name: &str, value: f64) -> PropertyAccessResult {
        self.set(name, value)
    }
}

/// The corners of one face, widened to `i64` so that every PLY integer type fits. Triangles,
/// nearly all faces in practice, are stored inline to spare an allocation each.
#[derive(Default)]
enum PlyFace {
    #[default]
    Empty,
    Triangle([i64; 3]),
    Polygon(Vec<i64>),
}

impl PlyFace {
    fn set<T: Copy + Into<i64>>(&mut self, name: &str, corners: &[T]) -> PropertyAccessResult {
        if !INDEX_PROPERTIES.contains(&name) {
            return PropertyAccessResult::Ignored;
        }
        *self = match *corners {
            [a, b, c] => Self::Triangle([a.into(), b.into(), c.into()]),
            _ => Self::Polygon(corners.iter().map(|&corner| corner.into()).collect()),
        };
        PropertyAccessResult::Set
    }

    fn as_slice(&self) -> &[i64] {
        match self {
            Self::Empty => &[],
            Self::Triangle(corners) => corners,
            Self::Polygon(corners) => corners,
        }
    }
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        Self::default()
    }
    fn set_list_char(&mut self, name: &str, value: Vec<i8>) -> PropertyAccessResult {
        self.set(name, &value)
    }
    fn set_list_uchar(&mut self, name: &str, value: Vec<u8>) -> PropertyAccessResult {
        self.set(name, &value)
    }
    fn set_list_short(&mut self, name: &str, value: Vec<i16>) -> PropertyAccessResult {
        self.set(name, &value)
    }
    fn set_list_ushort(&mut self, name: &str, value: Vec<u16>) -> PropertyAccessResult {
        self.set(name, &value)
    }
    fn set_list_int(&mut self, name: &str, value: Vec<i32>) -> PropertyAccessResult {
        self.set(name, &value)
    }
    fn set_list_uint(&mut self, name: &str, value: Vec<u32>) -> PropertyAccessResult {
        self.set(name, &value)
    }
}

/// Writes binary little endian PLY with `double` coordinates (no precision lost), optional
/// `uchar red green blue` per vertex (what MeshLab shows as vertex colour), and
/// `list uchar int vertex_indices` faces (`uint` when the indices need it).
pub(super) fn write(
    out: &mut dyn Write,
    mesh: &Mesh,
    vertex_colors: Option<&[[u8; 3]]>,
    file: &str,
) -> Result<(), MeshIoError> {
    let index_type = if mesh.vertex_count() <= i32::MAX as usize {
        "int"
    } else {
        "uint"
    };
    let color_properties = if vertex_colors.is_some() {
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    } else {
        ""
    };
    let header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by cagefree\n\
         element vertex {}\nproperty double x\nproperty double y\nproperty double z\n\
         {color_properties}element face {}\nproperty list uchar {index_type} vertex_indices\n\
         end_header\n",
        mesh.vertex_count(),
        mesh.triangles.len(),
    );
    let write_all = |out: &mut dyn Write| -> std::io::Result<()> {
        out.write_all(header.as_bytes())?;
        for (vertex, position) in mesh.positions.iter().enumerate() {
            for coordinate in position.to_array() {
                out.write_all(&coordinate.to_le_bytes())?;
            }
            if let Some(colors) = vertex_colors {
                out.write_all(&colors[vertex])?;
            }
        }
        for triangle in &mesh.triangles {
            out.write_all(&[3])?;
            for corner in triangle {
                out.write_all(&corner.to_le_bytes())?;
            }
        }
        Ok(())
    };
    write_all(out).map_err(write_failed(file))
}
