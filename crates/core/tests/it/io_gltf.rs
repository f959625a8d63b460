//! glTF documents built here: scenes, node transforms, primitive modes, buffer sources.

use base64::Engine as _;
use cagefree_core::io::{
    MeshFormat, MeshIoError, read_mesh, read_mesh_and_inputs, read_mesh_bytes,
};
use glam::DVec3;

/// Binary data of the test document: accessor byte ranges, in this order.
struct Data {
    bytes: Vec<u8>,
    views: Vec<(usize, usize)>,
}

impl Data {
    fn push(&mut self, bytes: impl IntoIterator<Item = u8>) {
        let start = self.bytes.len();
        self.bytes.extend(bytes);
        self.views.push((start, self.bytes.len() - start));
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
    }
}

fn floats(values: &[[f32; 3]]) -> Vec<u8> {
    values
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect()
}

const TRIANGLE: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
const QUAD: [[f32; 3]; 4] = [
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 1.0],
    [1.0, 1.0, 1.0],
    [0.0, 1.0, 1.0],
];
const STRIP: [[f32; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
];

/// Scene 1 (the default) holds node 0 (translate x+10) with child 1 (scale 2; mesh 0: a
/// non-indexed triangle, a quad indexed by u16, a point list) and node 3 (mirror x; mesh 1: a
/// strip). Node 2 (mesh 1) is only in scene 0 and must not appear.
fn document(buffer_uri: &str) -> (String, Vec<u8>) {
    let mut data = Data {
        bytes: Vec::new(),
        views: Vec::new(),
    };
    data.push(floats(&TRIANGLE));
    data.push(floats(&QUAD));
    data.push([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    data.push(floats(&STRIP));
    let views: Vec<String> = data
        .views
        .iter()
        .map(|(offset, length)| {
            format!(r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{length}}}"#)
        })
        .collect();
    let uri = buffer_uri.replace(
        "{base64}",
        &base64::engine::general_purpose::STANDARD.encode(&data.bytes),
    );
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 1,
  "scenes": [{{"nodes": [2]}}, {{"nodes": [0, 3]}}],
  "nodes": [
    {{"translation": [10, 0, 0], "children": [1]}},
    {{"scale": [2, 2, 2], "mesh": 0}},
    {{"mesh": 1}},
    {{"matrix": [-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], "mesh": 1}}
  ],
  "meshes": [
    {{"primitives": [
      {{"attributes": {{"POSITION": 0}}}},
      {{"attributes": {{"POSITION": 1}}, "indices": 2}},
      {{"attributes": {{"POSITION": 0}}, "mode": 0}}
    ]}},
    {{"primitives": [{{"attributes": {{"POSITION": 3}}, "mode": 5}}]}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}},
    {{"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC3"}}
  ],
  "bufferViews": [{views}],
  "buffers": [{{"byteLength": {length}, "uri": "{uri}"}}]
}}"#,
        views = views.join(","),
        length = data.bytes.len(),
    );
    (json, data.bytes)
}

fn to_dvec3(points: &[[f32; 3]], map: impl Fn(DVec3) -> DVec3) -> Vec<DVec3> {
    points
        .iter()
        .map(|p| map(glam::Vec3::from_array(*p).as_dvec3()))
        .collect()
}

fn expected_positions() -> Vec<DVec3> {
    let node_1 = |p: DVec3| p * 2.0 + DVec3::new(10.0, 0.0, 0.0);
    let node_3 = |p: DVec3| p * DVec3::new(-1.0, 1.0, 1.0);
    [
        to_dvec3(&TRIANGLE, node_1),
        to_dvec3(&QUAD, node_1),
        to_dvec3(&STRIP, node_3),
    ]
    .concat()
}

/// Triangle 0 1 2; quad 3 4 5, 3 5 6; strip 7 8 9 and 8 10 9 (the spec's order for odd strip
/// triangles), both then mirrored by node 3, which flips them to 7 9 8 and 8 9 10.
const EXPECTED_TRIANGLES: [[u32; 3]; 5] = [[0, 1, 2], [3, 4, 5], [3, 5, 6], [7, 9, 8], [8, 9, 10]];

#[test]
fn default_scene_with_transforms_modes_and_data_uri() {
    let (json, _) = document("data:application/octet-stream;base64,{base64}");
    let mesh = read_mesh_bytes(json.as_bytes(), MeshFormat::Gltf, "scene.gltf").unwrap();
    assert_eq!(mesh.positions, expected_positions());
    assert_eq!(mesh.triangles, EXPECTED_TRIANGLES);
}

#[test]
fn external_buffer_next_to_the_file() {
    let folder = tempfile::tempdir().unwrap();
    let (json, bytes) = document("my%20data.bin");
    std::fs::write(folder.path().join("my data.bin"), bytes).unwrap();
    let path = folder.path().join("scene.GLTF");
    std::fs::write(&path, &json).unwrap();
    let mesh = read_mesh(&path).unwrap();
    assert_eq!(mesh.positions, expected_positions());

    let error = read_mesh_bytes(json.as_bytes(), MeshFormat::Gltf, "scene.gltf").unwrap_err();
    assert!(matches!(error, MeshIoError::Unsupported { .. }), "{error}");
    assert!(error.to_string().contains("my%20data.bin"), "{error}");

    std::fs::remove_file(folder.path().join("my data.bin")).unwrap();
    let error = read_mesh(&path).unwrap_err();
    assert!(matches!(error, MeshIoError::Read { .. }), "{error}");
}

/// A GLB made by hand around the same document, with the buffer in the BIN chunk.
#[test]
fn glb_binary_chunk() {
    let (json, bytes) = document("unused");
    let json = json.replace(r#", "uri": "unused""#, "");
    let glb = gltf::binary::Glb {
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            length: 0,
        },
        json: json.into_bytes().into(),
        bin: Some(bytes.into()),
    }
    .to_vec()
    .unwrap();
    let mesh = read_mesh_bytes(&glb, MeshFormat::Glb, "scene.glb").unwrap();
    assert_eq!(mesh.positions, expected_positions());
    assert_eq!(mesh.triangles, EXPECTED_TRIANGLES);
}

#[test]
fn index_past_the_primitive_is_rejected() {
    let (json, _) = document("data:application/octet-stream;base64,{base64}");
    // The quad's accessor now claims 3 vertices, so its index 3 points past the primitive
    // (into the strip's vertices, which must not happen silently).
    let json = json.replace(
        r#"{"bufferView": 1, "componentType": 5126, "count": 4"#,
        r#"{"bufferView": 1, "componentType": 5126, "count": 3"#,
    );
    let error = read_mesh_bytes(json.as_bytes(), MeshFormat::Gltf, "scene.gltf").unwrap_err();
    assert!(
        matches!(
            error,
            MeshIoError::IndexOutOfRange {
                index: 3,
                vertex_count: 3,
                ..
            }
        ),
        "{error}"
    );
}

#[test]
fn accessor_past_its_view_is_rejected() {
    let (json, _) = document("data:application/octet-stream;base64,{base64}");
    let json = json.replace(
        r#"{"bufferView": 3, "componentType": 5126, "count": 4"#,
        r#"{"bufferView": 3, "componentType": 5126, "count": 400000000000"#,
    );
    let error = read_mesh_bytes(json.as_bytes(), MeshFormat::Gltf, "scene.gltf").unwrap_err();
    assert!(matches!(error, MeshIoError::Malformed { .. }), "{error}");
    assert!(error.to_string().contains("accessor 3"), "{error}");
}

#[test]
fn node_cycles_are_rejected() {
    let (json, _) = document("data:application/octet-stream;base64,{base64}");
    let json = json.replace(
        r#""scale": [2, 2, 2], "mesh": 0"#,
        r#""scale": [2, 2, 2], "mesh": 0, "children": [0]"#,
    );
    let error = read_mesh_bytes(json.as_bytes(), MeshFormat::Gltf, "scene.gltf").unwrap_err();
    assert!(error.to_string().contains("tree"), "{error}");
}

#[test]
fn required_extensions_we_cannot_decode() {
    let (json, _) = document("data:application/octet-stream;base64,{base64}");
    let json = json.replacen(
        r#""asset""#,
        r#""extensionsUsed": ["KHR_draco_mesh_compression"],
  "extensionsRequired": ["KHR_draco_mesh_compression"],
  "asset""#,
        1,
    );
    let error = read_mesh_bytes(json.as_bytes(), MeshFormat::Gltf, "scene.gltf").unwrap_err();
    assert!(matches!(error, MeshIoError::Unsupported { .. }), "{error}");
    assert!(
        error.to_string().contains("KHR_draco_mesh_compression"),
        "{error}"
    );
}

#[test]
fn missing_position_bounds_are_accepted_but_not_other_problems() {
    // The test document has no min/max on any POSITION accessor and reads (see above); an
    // out-of-range material index is still an error.
    let (json, _) = document("data:application/octet-stream;base64,{base64}");
    let json = json.replacen(r#""mode": 5"#, r#""mode": 5, "material": 3"#, 1);
    let error = read_mesh_bytes(json.as_bytes(), MeshFormat::Gltf, "scene.gltf").unwrap_err();
    assert!(matches!(error, MeshIoError::Malformed { .. }), "{error}");
    assert!(error.to_string().contains("material"), "{error}");
}

/// Adds an image with the given URI to a document from [`document`].
fn with_image(json: &str, uri: &str) -> String {
    json.replacen(
        r#""buffers""#,
        &format!(r#""images": [{{"uri": "{uri}"}}], "buffers""#),
        1,
    )
}

#[test]
fn uris_that_leave_the_folder_are_refused() {
    let outer = tempfile::tempdir().unwrap();
    let folder = outer.path().join("model");
    std::fs::create_dir(&folder).unwrap();
    let (json, bytes) = document("data.bin");
    // A real file outside the glTF's folder, which must not be read.
    std::fs::write(outer.path().join("data.bin"), &bytes).unwrap();
    std::fs::write(folder.join("data.bin"), &bytes).unwrap();
    let path = folder.join("scene.gltf");
    let escapes = [
        "../data.bin",
        "../../../../etc/passwd",
        "%2e%2e/data.bin",
        "%2E%2E%2Fdata.bin",
        "sub/../../data.bin",
        "..\\\\data.bin",
        "/etc/passwd",
        "%2Fetc%2Fpasswd",
        "file:///etc/passwd",
        "C:/Windows/win.ini",
    ];
    for uri in escapes {
        let buffer = json.replace(r#""uri": "data.bin""#, &format!(r#""uri": "{uri}""#));
        let image = with_image(&json, uri);
        for (what, text) in [("buffer", buffer), ("image", image)] {
            std::fs::write(&path, &text).unwrap();
            let error = read_mesh(&path).unwrap_err();
            assert!(
                matches!(error, MeshIoError::UriOutsideFolder { .. }),
                "{what} {uri}: {error}"
            );
            assert!(
                error.to_string().contains("outside the glTF's folder"),
                "{error}"
            );
        }
    }
}

#[test]
fn the_files_of_a_gltf_are_listed_with_it() {
    let folder = tempfile::tempdir().unwrap();
    let (json, bytes) = document("bin/data%20one.bin");
    std::fs::create_dir(folder.path().join("bin")).unwrap();
    std::fs::write(folder.path().join("bin/data one.bin"), bytes).unwrap();
    let json = with_image(&json, "textures/wood.png");
    let path = folder.path().join("scene.gltf");
    std::fs::write(&path, json).unwrap();
    let (mesh, inputs) = read_mesh_and_inputs(&path).unwrap();
    assert_eq!(mesh.positions, expected_positions());
    assert_eq!(
        inputs,
        [
            path.clone(),
            folder.path().join("bin/data one.bin"),
            folder.path().join("textures/wood.png"),
        ]
    );
}

#[test]
fn a_buffer_file_is_read_only_as_far_as_its_byte_length() {
    let folder = tempfile::tempdir().unwrap();
    let (json, mut bytes) = document("data.bin");
    let length = bytes.len();
    bytes.extend([0xAB; 1000]);
    std::fs::write(folder.path().join("data.bin"), &bytes).unwrap();
    let path = folder.path().join("scene.gltf");
    std::fs::write(&path, &json).unwrap();
    assert_eq!(read_mesh(&path).unwrap().positions, expected_positions());

    std::fs::write(folder.path().join("data.bin"), &bytes[..length - 1]).unwrap();
    let error = read_mesh(&path).unwrap_err();
    assert!(matches!(error, MeshIoError::Truncated { .. }), "{error}");
    assert!(error.to_string().contains("data.bin"), "{error}");
}
