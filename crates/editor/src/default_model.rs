//! The model the editor opens with no argument: Newell's teapot (public domain), embedded so the
//! program needs no file to start.

use cagefree_core::Mesh;
use cagefree_core::io::{MeshFormat, read_mesh_bytes};

const TEAPOT_OBJ: &[u8] = include_bytes!("../../../assets/teapot.obj");

/// Name the embedded teapot goes by in messages and tables.
pub const TEAPOT_NAME: &str = "teapot (embedded)";

pub fn teapot() -> Mesh {
    read_mesh_bytes(TEAPOT_OBJ, MeshFormat::Obj, TEAPOT_NAME)
        .expect("the embedded teapot is a valid OBJ (checked by a test)")
}

#[cfg(test)]
mod tests {
    #[test]
    fn embedded_teapot_reads() {
        let mesh = super::teapot();
        assert_eq!((mesh.positions.len(), mesh.triangles.len()), (529, 992));
    }
}
