//! `report elastic`: the elastic validations (physics.md §8) — the circular plate, the bar's
//! pulse, the hollow sphere and the graded bar — at several resolutions, error against wall
//! time: the cases ([`cases`], [`graded`]), their analytic references ([`references`]) and the
//! report ([`run`]).

pub mod cases;
pub mod graded;
pub mod references;
pub mod run;

pub use cases::{CaseResult, Method, axial_modulus, bar_case, plate_case, sphere_case, sphere_platens_case};
pub use graded::graded_bar_case;
pub use references::{
    Support, crossing_time, kirchhoff_plate_stiffness, mindlin_plate_stiffness, reissner_pole_stiffness,
    shell_dimensions, shell_shear_ratio,
};
pub use run::{Failed, report_elastic};
