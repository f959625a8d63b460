//! Stanford PLY: ascii and binary of either byte order in, binary little endian out.
//!
//! Binary bodies are read with ply-rs-bw, the maintained fork of ply-rs: it is fuzzed upstream,
//! has no `unsafe`, caps its preallocation, and parses straight into our own element types (no
//! per-vertex property map), which keeps the 557k-vertex models well under a second. Its header
//! grammar checks each header line; the header is read here line by line so that every error
//! names its line and what the line should say, and ascii bodies are parsed here for the same
//! reason (the crate reports both as debug dumps, and its ascii grammar has no `nan`, which is
//! then refused as a non-finite coordinate like in the other formats).
//!
//! Before the body is read, the header's element counts are checked against the bytes that
//! follow it, so a header that claims 10^12 faces fails at once instead of looping. Reading stops
//! after the elements the header declares: anything after them is ignored. Written by hand: the
//! binary layout is a few lines, and ply-rs-bw's writer would need a copy of the whole mesh in
//! its element type.

use std::io::{BufRead, Read, Write};
use std::path::Path;

use glam::DVec3;
use ply_rs_bw::parser::{ParseError, Parser, Reader};
use ply_rs_bw::ply::{
    ElementDef, Encoding, Header, PropertyAccess, PropertyAccessResult, PropertyType, ScalarType,
};

use super::lines::Lines;
use super::{MeshFormat, MeshIoError, Place, write_failed};
use crate::Mesh;

const VERTEX_ELEMENT: &str = "vertex";
const FACE_ELEMENT: &str = "face";
const COORDINATE_PROPERTIES: [&str; 3] = ["x", "y", "z"];
/// `vertex_indices` is the common name; some exporters (and the PLY paper's example) write
/// `vertex_index`.
const INDEX_PROPERTIES: [&str; 2] = ["vertex_indices", "vertex_index"];
/// Header lines are short keyword lines; a longer one means this is not a PLY header, and the
/// limit keeps a huge file without line breaks from being read into one line.
const MAX_HEADER_LINE_BYTES: u64 = 64 * 1024;

pub(super) fn read(
    input: &mut dyn BufRead,
    input_bytes: u64,
    file: &Path,
) -> Result<Mesh, MeshIoError> {
    let (header, header_lines, header_bytes) = read_header(input, file)?;
    check_header(&header, input_bytes.saturating_sub(header_bytes), file)?;
    let vertex_count = header
        .elements
        .get(VERTEX_ELEMENT)
        .map(|vertex| vertex.count);
    let mut mesh = Mesh::default();
    let mut faces = FaceSink {
        triangles: &mut mesh.triangles,
        vertex_count,
        face: 0,
        file,
    };
    if header.encoding == Encoding::Ascii {
        read_ascii_body(
            input,
            &header,
            header_lines + 1,
            &mut mesh.positions,
            &mut faces,
            file,
        )?;
    } else {
        read_binary_body(input, &header, &mut mesh.positions, &mut faces, file)?;
    }
    Ok(mesh)
}

fn malformed(file: &Path, detail: String) -> MeshIoError {
    MeshIoError::Malformed {
        file: file.to_owned(),
        format: MeshFormat::Ply,
        detail,
    }
}

/// Reads the header through `end_header`: the header, its line count and its length in bytes.
/// Each line is checked on its own first (the crate's grammar, then the order of the keywords),
/// so that an error names the line and says what it should be; the crate then builds the header
/// from the lines.
fn read_header(input: &mut dyn BufRead, file: &Path) -> Result<(Header, usize, u64), MeshIoError> {
    let grammar = Parser::<Skipped>::new();
    let mut header_text = Vec::new();
    let mut raw = Vec::new();
    let (mut has_format, mut has_element) = (false, false);
    for line_number in 1.. {
        raw.clear();
        (&mut *input)
            .take(MAX_HEADER_LINE_BYTES)
            .read_until(b'\n', &mut raw)
            .map_err(|source| MeshIoError::Read {
                file: file.to_owned(),
                source,
            })?;
        header_text.extend_from_slice(&raw);
        let complete = raw.ends_with(b"\n");
        if !complete && raw.len() as u64 == MAX_HEADER_LINE_BYTES {
            return Err(malformed(
                file,
                format!(
                    "header line {line_number} is longer than {MAX_HEADER_LINE_BYTES} bytes, so this is not a PLY header"
                ),
            ));
        }
        let text = String::from_utf8_lossy(&raw);
        let text = text.trim_end_matches(['\n', '\r']);
        if line_number == 1 && !(text == "ply" || !complete && "ply".starts_with(text)) {
            return Err(malformed(
                file,
                format!(
                    "header line 1 {:?}: expected `ply`, the first line of every PLY file",
                    text.chars().take(40).collect::<String>()
                ),
            ));
        }
        if !complete {
            return Err(MeshIoError::Truncated {
                file: file.to_owned(),
                format: MeshFormat::Ply,
                detail: format!(
                    "the header stops at line {line_number} ({text:?}) before `end_header`"
                ),
            });
        }
        let keyword = text.split_ascii_whitespace().next().unwrap_or_default();
        let expected = match keyword {
            _ if grammar.read_header_line(text).is_err() => {
                Some(expected_header_line(keyword))
            }
            _ if line_number == 1 => None,
            "ply" => Some("one `ply` line, at the start".to_owned()),
            "format" if has_format => Some("one `format` line, not two".to_owned()),
            "property" if !has_element => {
                Some("an `element` line before the first `property`".to_owned())
            }
            "end_header" if !has_format => Some(
                "a `format ascii 1.0` or `format binary_little_endian 1.0` line before `end_header`"
                    .to_owned(),
            ),
            _ => None,
        };
        if let Some(expected) = expected {
            return Err(malformed(
                file,
                format!("header line {line_number} {text:?}: expected {expected}"),
            ));
        }
        has_format |= keyword == "format";
        has_element |= keyword == "element";
        if keyword == "end_header" {
            let header = grammar
                .read_header(&mut Reader::new(header_text.as_slice()))
                .map_err(|error| malformed(file, one_line(&error)))?;
            return Ok((header, line_number, header_text.len() as u64));
        }
    }
    unreachable!("the header loop returns at `end_header`, an error or the end of the file")
}

/// A ply-rs-bw error message on one line (the crate indents details on lines of their own).
fn one_line(error: &ParseError) -> String {
    error
        .to_string()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// What a header line that the PLY grammar refused should have said, by its first word.
fn expected_header_line(keyword: &str) -> String {
    match keyword {
        "format" => "`format ascii 1.0`, `format binary_little_endian 1.0` or `format binary_big_endian 1.0`".to_owned(),
        "element" => "`element <name> <count>`, with a count of 0 or more".to_owned(),
        "property" => "`property <type> <name>` or `property list <count type> <item type> <name>`, with types char, uchar, short, ushort, int, uint, float, double (or int8 ... float64)".to_owned(),
        "" => "a header keyword, not an empty line".to_owned(),
        other => format!(
            "one of the header keywords format, comment, obj_info, element, property, end_header, not {other:?}"
        ),
    }
}

/// Checks that the vertex element has scalar `x y z`, that faces index with integers, and that
/// the declared element counts fit in the bytes after the header.
fn check_header(header: &Header, payload_bytes: u64, file: &Path) -> Result<(), MeshIoError> {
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
    if needed_bytes > u128::from(payload_bytes) + slack {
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

/// Reads a binary body with ply-rs-bw, element by element in the header's order.
fn read_binary_body(
    input: &mut dyn BufRead,
    header: &Header,
    positions: &mut Vec<DVec3>,
    faces: &mut FaceSink<'_>,
    file: &Path,
) -> Result<(), MeshIoError> {
    let mut reader = Reader::new(input);
    for element in header.elements.values() {
        let failed = |error: ParseError| {
            if error.kind() == std::io::ErrorKind::UnexpectedEof {
                MeshIoError::Truncated {
                    file: file.to_owned(),
                    format: MeshFormat::Ply,
                    detail: format!(
                        "the file ends inside the {} `{}` entries the header declares",
                        element.count, element.name
                    ),
                }
            } else {
                malformed(
                    file,
                    format!("in the `{}` element: {}", element.name, one_line(&error)),
                )
            }
        };
        match element.name.as_str() {
            VERTEX_ELEMENT => {
                let vertices = Parser::<PlyVertex>::new()
                    .read_payload_for_element(&mut reader, element, header)
                    .map_err(failed)?;
                positions.extend(vertices.into_iter().map(|vertex| vertex.0));
            }
            FACE_ELEMENT => {
                let read = Parser::<PlyFace>::new()
                    .read_payload_for_element(&mut reader, element, header)
                    .map_err(failed)?;
                faces.triangles.reserve(read.len());
                for face in &read {
                    faces.push(face.as_slice())?;
                }
            }
            _ => {
                Parser::<Skipped>::new()
                    .read_payload_for_element(&mut reader, element, header)
                    .map_err(failed)?;
            }
        }
    }
    Ok(())
}

/// Reads an ascii body: one entry per line (blank lines skipped), the properties' values in the
/// header's order, separated by white space.
fn read_ascii_body(
    input: &mut dyn BufRead,
    header: &Header,
    first_line: usize,
    positions: &mut Vec<DVec3>,
    faces: &mut FaceSink<'_>,
    file: &Path,
) -> Result<(), MeshIoError> {
    let mut lines = Lines::new(input, first_line);
    let mut corners = Vec::new();
    for element in header.elements.values() {
        let name = element.name.as_str();
        for entry in 0..element.count {
            let (line_number, line) = loop {
                let line = lines
                    .next_line()
                    .map_err(|error| error.into_mesh_io_error(file, MeshFormat::Ply))?;
                match line {
                    Some((_, text)) if text.trim_ascii().is_empty() => {}
                    Some(line) => break line,
                    None => {
                        return Err(MeshIoError::Truncated {
                            file: file.to_owned(),
                            format: MeshFormat::Ply,
                            detail: format!(
                                "the header declares {} `{name}` entries, but the file ends after {entry}",
                                element.count
                            ),
                        });
                    }
                }
            };
            let mut tokens = line
                .split(|byte| byte.is_ascii_whitespace())
                .filter(|token| !token.is_empty());
            let mut vertex = PlyVertex::new();
            corners.clear();
            for property in element.properties.values() {
                let mut next = |expected: &'static str| {
                    let token = tokens.next();
                    let found = token.map_or("the end of the line".to_owned(), |token| {
                        format!("{:?}", String::from_utf8_lossy(token))
                    });
                    let error = move || {
                        malformed(
                            file,
                            format!(
                                "line {line_number}: expected {expected} for the property `{}` of {name} {entry} (counting from 0), found {found}",
                                property.name
                            ),
                        )
                    };
                    (token.unwrap_or_default(), error)
                };
                match &property.data_type {
                    PropertyType::Scalar(scalar) => {
                        let (token, error) = next(expected_scalar(scalar));
                        let value = parse_scalar(token, scalar).ok_or_else(error)?;
                        if name == VERTEX_ELEMENT {
                            vertex.set(&property.name, value);
                        }
                    }
                    PropertyType::List(_, item) => {
                        let (token, error) = next("the list's length");
                        let length: usize = parse_token(token).ok_or_else(error)?;
                        let is_corners = name == FACE_ELEMENT
                            && INDEX_PROPERTIES.contains(&property.name.as_str());
                        for _ in 0..length {
                            let (token, error) = next(expected_scalar(item));
                            let value = parse_scalar(token, item).ok_or_else(error)?;
                            if is_corners {
                                // Integer types only (check_header); exact in f64 up to 2^53.
                                corners.push(value as i64);
                            }
                        }
                    }
                }
            }
            match name {
                VERTEX_ELEMENT => positions.push(vertex.0),
                FACE_ELEMENT => faces.push(&corners)?,
                _ => {}
            }
        }
    }
    Ok(())
}

fn expected_scalar(scalar: &ScalarType) -> &'static str {
    match scalar {
        ScalarType::Float | ScalarType::Double => "a number",
        _ => "an integer",
    }
}

/// An ascii value of the given type: floats take `nan` and `inf` (refused later as non-finite
/// coordinates, with the vertex named), integers must be integers.
fn parse_scalar(token: &[u8], scalar: &ScalarType) -> Option<f64> {
    match scalar {
        ScalarType::Float | ScalarType::Double => parse_token(token),
        _ => parse_token::<i64>(token).map(|integer| integer as f64),
    }
}

fn parse_token<T: std::str::FromStr>(token: &[u8]) -> Option<T> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

/// Where faces go: fan-triangulated into the mesh, each corner checked against the vertex
/// count the header declares (faces may come before the vertices in the file).
struct FaceSink<'a> {
    triangles: &'a mut Vec<[u32; 3]>,
    /// `None` without a vertex element, which `validate_mesh` reports.
    vertex_count: Option<usize>,
    /// The number of the next face, counting from 0 as PLY does.
    face: usize,
    file: &'a Path,
}

impl FaceSink<'_> {
    fn push(&mut self, corners: &[i64]) -> Result<(), MeshIoError> {
        let face = self.face;
        self.face += 1;
        let file = self.file;
        let face_error = |detail: String| malformed(file, format!("face {face} {detail}"));
        let vertex_count = self.vertex_count.filter(|&count| count > 0);
        let index = |corner: i64| {
            let index = u32::try_from(corner)
                .map_err(|_| face_error(format!("has the invalid vertex index {corner}")))?;
            match vertex_count {
                Some(vertex_count) if index as usize >= vertex_count => {
                    Err(MeshIoError::IndexOutOfRange {
                        file: file.to_owned(),
                        place: Place::Face(face),
                        index: corner,
                        vertex_count,
                        first_index: 0,
                    })
                }
                _ => Ok(index),
            }
        };
        let [first, second, rest @ ..] = corners else {
            return Err(face_error(format!(
                "has {} corners; a face needs at least 3",
                corners.len()
            )));
        };
        if rest.is_empty() {
            return Err(face_error(
                "has 2 corners; a face needs at least 3".to_owned(),
            ));
        }
        let first = index(*first)?;
        let mut previous = index(*second)?;
        for &corner in rest {
            let next = index(corner)?;
            self.triangles.push([first, previous, next]);
            previous = next;
        }
        Ok(())
    }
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
    file: &Path,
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
