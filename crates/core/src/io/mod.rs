//! Mesh file formats. Kept apart from the math modules: nothing in the geometry depends on them.
