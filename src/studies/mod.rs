//! The studies that drive the runner: the validation reports ([`report`]), parameter sweeps
//! ([`sweep`]), the correction of fracture tests for crack speed ([`correct`]) and the
//! benchmarks' runs ([`bench`]).

pub mod bench;
pub mod correct;
pub mod report;
pub mod sweep;
