//! Geometry: element arrangements (regular test lattices, random bench lattices) and the
//! neighbour search that turns them into beam pairs. No bevy, no file I/O.

pub mod lattice;
pub mod neighbours;

pub use lattice::{Arrangement, LatticeKind, jittered_cubic, regular_lattice};
pub use neighbours::{NeighbourError, neighbour_pairs};
