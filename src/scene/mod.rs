//! Scenes: the versioned RON schema ([`schema`]), parsing with command-line overrides
//! ([`parse`], [`value`]), validation with errors that name the field ([`validate`], and the
//! size check before anything is allocated, [`size`]), and scene → `World` in steps
//! ([`build`]).

pub mod build;
pub mod domain_spec;
pub mod parse;
pub mod schema;
pub mod size;
pub mod validate;
pub mod value;

pub use build::{Built, GeometryBuilt, LatticeReport, build_geometry, build_scene, build_scene_with, lattice_report};
pub use parse::{LoadedScene, SceneError, load_scene, parse_scene};
pub use schema::Scene;
