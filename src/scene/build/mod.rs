//! Scene → `World`, in steps: the beam material ([`material`]), the elements and beams
//! ([`geometry`]), the crack ([`crack`]), the loading programme ([`programme`]), put
//! together in order by [`assemble`].

pub mod assemble;
pub mod crack;
pub mod geometry;
pub mod material;
pub mod programme;

pub use assemble::{Built, build_scene, build_scene_with};
pub use crack::FractureSetup;
pub use geometry::{
    GeometryBuilt, LatticeReport, apply_initial, build_geometry, lattice_report, read_element_file, region_contains,
};
pub use material::{MaterialReport, beam_material, measured_material, packing_recipe, specimen_of};
pub use programme::MAX_STEPS;
