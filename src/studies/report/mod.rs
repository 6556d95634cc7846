//! Reports: `report fracture` (the correction ratio against crack speed, plates and spheres,
//! [`fracture`]) and `report elastic` (the elastic validations, [`elastic`]), each a table
//! (Markdown), the raw numbers (CSV) and plots (PNG, drawn by [`plot`]).

pub mod elastic;
pub mod fracture;
pub mod plot;

pub use fracture::report_fracture;
