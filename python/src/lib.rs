//! `shellcrack._shellcrack`: the Python module over shellcrack's core (no bevy, no renderer).
//! Scenes load and run as the command line runs them ([`scene`]), a world steps by hand
//! ([`world`]), a run's results come back as numpy arrays and dicts ([`run`]), and the
//! studies' rows as the command line prints them ([`studies`]). Errors are Python exceptions
//! of the kind that decides the command line's exit code ([`errors`]). The package
//! `shellcrack` (`shellcrack/__init__.py`) is the face users import.

mod convert;
mod errors;
mod run;
mod scene;
mod studies;
mod world;

use pyo3::prelude::*;

/// The module: its classes, functions and exceptions.
#[pymodule]
fn _shellcrack(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // Python's own SIGINT handling (a KeyboardInterrupt) stops the core's work at its next
    // safe point, as a signal stops the command line's.
    shellcrack::interrupt::also_ask(errors::python_interrupted);
    m.add_class::<scene::Scene>()?;
    m.add_class::<run::Run>()?;
    m.add_class::<world::World>()?;
    m.add_function(wrap_pyfunction!(studies::correct_csv, m)?)?;
    m.add_function(wrap_pyfunction!(studies::report_series_csv, m)?)?;
    m.add_function(wrap_pyfunction!(studies::series_keys, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CORRECT_DEFINITION", shellcrack::studies::correct::DEFINITION_APPLIED)?;
    errors::add(m)
}
