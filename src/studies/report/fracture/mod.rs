//! `report fracture`: the dynamic correction ratio G_ID/G_I0 against the crack speed, as
//! speed series of one scene each ([`series`]).
//!
//! - The K-field plate (`scenes/plate_kfield.ron`), the primary check of the crack method,
//!   against Freund's exact g(v) at 2, 3 and 4 elements through; a study of the release law
//!   (exponent p, release length Δ) and of the frame held at the initial field.
//! - The lattice's own wave speeds ([`waves`]), against the calibrated ones the crack-speed
//!   unit comes from.
//! - The strip plate (`scenes/plate_crack.ron`) against its continuum answer (physics.md §8),
//!   not against g(v): in fixed grips it tends to the strip's steady state.
//! - The hollow spheres Rt = 0.08 and 0.043 at two resolutions, with three definitions of the
//!   ratio and the share of D from path beams in compression.
//! - Speed against error: the ratio's error against wall time per resolution.
//!
//! Which series run is [`plans`]'s; the report as a whole [`run`]'s, its tables [`tables`]' and
//! its plots [`plots`]'.

pub mod kept;
pub mod plans;
pub mod plots;
pub mod run;
pub mod series;
pub mod tables;
pub mod waves;

pub use kept::Keep;
pub use run::{FractureReport, check_only, report_fracture, series_keys, series_plan};
pub use series::{CrackRun, Reference, SeriesPlan, SpeedPoint, SpeedSeries, speed_series};
pub use tables::{CSV_HEADER, WAVES_HEADER, csv_rows};
pub use waves::{WaveRow, wave_rows};
