//! The module's exceptions: `ShellcrackError` and one subclass per kind of the library's
//! errors (input, run, other), each with the command line's exit code as `exit_code`; and the
//! bridge from Python's SIGINT handling to the core's stop requests.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use std::sync::Mutex;

create_exception!(
    shellcrack,
    ShellcrackError,
    PyException,
    "A shellcrack error; `kind` says whose fault ('input', 'run', 'other'), `exit_code` what the command line exits with."
);
create_exception!(
    shellcrack,
    InputError,
    ShellcrackError,
    "Bad input: a scene, an override, an option, an input file (the command line's exit code 2)."
);
create_exception!(
    shellcrack,
    RunError,
    ShellcrackError,
    "A computation that could not be carried out, or a run that blew up or failed (exit code 3)."
);
create_exception!(
    shellcrack,
    OtherError,
    ShellcrackError,
    "An output that cannot be written, a folder another run holds, or another failure (exit code 1)."
);

/// Adds the exceptions to the module, with their `kind` and `exit_code`.
pub fn add(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    for (name, ty, kind, code) in [
        ("ShellcrackError", py.get_type::<ShellcrackError>(), "", 1),
        ("InputError", py.get_type::<InputError>(), "input", 2),
        ("RunError", py.get_type::<RunError>(), "run", 3),
        ("OtherError", py.get_type::<OtherError>(), "other", 1),
    ] {
        if !kind.is_empty() {
            ty.setattr("kind", kind)?;
            ty.setattr("exit_code", code)?;
        }
        m.add(name, ty)?;
    }
    Ok(())
}

/// The library's error as the exception of its kind, with the same message the command line
/// prints after `error: `.
pub fn raise(e: shellcrack::Error) -> PyErr {
    use shellcrack::error::Kind;
    let message = e.to_string();
    match e.kind() {
        Kind::Input => InputError::new_err(message),
        Kind::Run => RunError::new_err(message),
        Kind::Other => OtherError::new_err(message),
    }
}

/// A scene's error, raised as [`raise`] does.
pub fn scene(e: shellcrack::scene::SceneError) -> PyErr {
    raise(e.into())
}

/// The KeyboardInterrupt (or another exception of a signal handler) that stopped the core's
/// work, kept to be raised when the work has stopped.
static PENDING: Mutex<Option<PyErr>> = Mutex::new(None);

/// Asked by the core at each of its checks (`shellcrack::interrupt::also_ask`): runs Python's
/// pending signal handlers, and says whether one raised (then its exception is kept).
pub fn python_interrupted() -> bool {
    Python::attach(|py| match py.check_signals() {
        Ok(()) => false,
        Err(e) => {
            *PENDING.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
            true
        }
    })
}

/// Work about to start: requests left from an earlier interrupt are forgotten.
pub fn start_work() {
    shellcrack::interrupt::clear();
    PENDING.lock().unwrap_or_else(|p| p.into_inner()).take();
}

/// The exception of the interrupt that stopped the work, if one did (the requests cleared).
pub fn take_interrupt() -> Option<PyErr> {
    let e = PENDING.lock().unwrap_or_else(|p| p.into_inner()).take();
    if e.is_some() {
        shellcrack::interrupt::clear();
    }
    e
}
