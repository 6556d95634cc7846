//! Scenes: the versioned RON schema, loading with clear errors, and scene → `World`.

pub mod build;
pub mod load;
pub mod schema;
pub mod size;
pub mod value;

pub use build::{Built, GeometryBuilt, LatticeReport, build_geometry, build_scene, build_scene_with, lattice_report};
pub use load::{LoadedScene, SceneError, load_scene, parse_scene};
pub use schema::Scene;
