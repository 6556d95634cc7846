//! Geometry: domains, dense random packings, Delaunay and neighbour-distance beam rules,
//! lattice statistics, and regular lattices for tests. No bevy, no file I/O.

pub mod delaunay;
pub mod domain;
pub mod grading;
pub mod lattice;
pub mod mirror;
pub mod neighbours;
pub mod packing;
pub mod stats;

pub use domain::{Domain, shell_thickness};
pub use grading::Band;
pub use lattice::{Arrangement, LatticeKind, jittered_cubic, regular_lattice};
pub use mirror::{Mirror, symmetric_pairs};
pub use neighbours::{NeighbourError, neighbour_pairs};
pub use packing::{Packing, PackingParams, pack};
pub use stats::{BeamRule, LatticeStats, beam_pairs, largest_piece, lattice_stats};
