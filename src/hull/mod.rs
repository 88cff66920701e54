//! Hull geometry built from a checked spec: the offsets grid, its bilinear surface and a closed
//! triangle mesh. No I/O, no physics engine.

pub mod grid;
pub mod mesh;

pub use grid::OffsetGrid;
pub use mesh::HullMesh;
