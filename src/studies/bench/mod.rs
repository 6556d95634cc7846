//! `shellcrack bench`: the step's throughput on a random lattice and its profile by stage
//! ([`throughput`]), and the static solvers side by side on crack scenes ([`statics`]).

pub mod statics;
pub mod throughput;
