//! Geometry: triangle meshes (import, checks), sphere–triangle contact, analytic walls.

pub mod mesh;
pub mod mesh_contact;
pub mod mesh_io;
pub mod triangle;
pub mod walls;
