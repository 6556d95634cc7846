//! `Scene`: a scene file (or text) read, overridden and validated as the command line reads
//! it, run to its end (`run`) or handed out as a world to step by hand (`world`).

use crate::errors::{self, raise, start_work, take_interrupt};
use crate::run::Run;
use crate::world::World;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use shellcrack::runner::{HeadlessOptions, RunFolder, run_headless_from};
use shellcrack::scene::{LoadedScene, build_scene, load_scene, parse_scene};
use std::io::IsTerminal;
use std::path::PathBuf;

/// A scene, its overrides applied and validated.
#[pyclass(module = "shellcrack", frozen)]
pub struct Scene {
    pub loaded: LoadedScene,
}

/// A Python value as the RON text of a `--set` override: bools, numbers, None, strings as
/// written (RON: `"Fcc"` is a string, `Fcc` an enum variant), tuples and lists as RON tuples.
fn ron_text(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_none() {
        Ok("None".into())
    } else if let Ok(b) = v.cast::<PyBool>() {
        Ok(if b.is_true() { "true" } else { "false" }.into())
    } else if v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() {
        Ok(v.repr()?.to_string())
    } else if let Ok(s) = v.cast::<PyString>() {
        Ok(s.to_string())
    } else if v.is_instance_of::<PyTuple>() || v.is_instance_of::<PyList>() {
        let items: PyResult<Vec<String>> = v.try_iter()?.map(|x| ron_text(&x?)).collect();
        Ok(format!("({})", items?.join(", ")))
    } else {
        Err(PyTypeError::new_err(format!(
            "cannot write {} as a scene value: give a number, a bool, None, a tuple or the RON text as a str",
            v.repr()?
        )))
    }
}

/// `{"crack.speed": 0.3}` as `["crack.speed=0.3"]`, in the dict's order.
fn overrides(set: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<String>> {
    let Some(set) = set else { return Ok(Vec::new()) };
    set.iter()
        .map(|(k, v)| Ok(format!("{}={}", k.str()?, ron_text(&v)?)))
        .collect()
}

#[pymethods]
impl Scene {
    /// Reads the scene file `path` and applies the overrides `set` (field path → value, as
    /// `--set path=value`: numbers, bools, tuples, or RON text as a str). Raises InputError
    /// with the command line's message when the scene cannot be used.
    #[staticmethod]
    #[pyo3(signature = (path, set = None))]
    fn load(path: PathBuf, set: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let loaded = load_scene(&path, &overrides(set)?).map_err(errors::scene)?;
        Ok(Self { loaded })
    }

    /// A scene from its RON `text`; relative paths in it are relative to the folder of `path`
    /// (default: a file `<text>` in the working folder), which messages name.
    #[staticmethod]
    #[pyo3(signature = (text, path = None, set = None))]
    fn from_text(text: &str, path: Option<PathBuf>, set: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let file = path.unwrap_or_else(|| PathBuf::from("<text>"));
        let loaded = parse_scene(text, &file, &overrides(set)?).map_err(errors::scene)?;
        Ok(Self { loaded })
    }

    /// The scene's name.
    #[getter]
    fn name(&self) -> String {
        self.loaded.scene.name.clone()
    }

    /// The file it was read from (or the name given to its text).
    #[getter]
    fn path(&self) -> PathBuf {
        self.loaded.file.clone()
    }

    /// What runs but may not mean what was meant (the command line prints them as warnings).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.loaded.warnings.clone()
    }

    /// The scene with its overrides applied, as RON (what a run writes as `scene.ron`).
    #[getter]
    fn text(&self) -> PyResult<String> {
        ron::ser::to_string_pretty(&self.loaded.scene, ron::ser::PrettyConfig::default())
            .map_err(|e| raise(shellcrack::Error::Other(format!("cannot write the scene: {e}"))))
    }

    /// Runs the scene to its end, as `shellcrack run` does; with `out`, into that folder
    /// (the same files; `force` as `--force`). `progress` draws the bar on a terminal. The
    /// GIL is released while it runs; Ctrl-C stops it at its next safe point (the results up
    /// to then written to `out`) and raises KeyboardInterrupt. With `check`, a run that did
    /// not complete raises RunError with the command line's message (its `run` attribute is
    /// the Run).
    #[pyo3(signature = (out = None, progress = true, force = false, check = true))]
    fn run(&self, py: Python<'_>, out: Option<PathBuf>, progress: bool, force: bool, check: bool) -> PyResult<Run> {
        let progress = progress && std::io::stderr().is_terminal();
        let loaded = &self.loaded;
        start_work();
        let outcome = py.detach(|| -> shellcrack::error::Result<_> {
            let built = build_scene(loaded)?;
            match &out {
                Some(dir) => RunFolder::create(dir, force, &loaded.file, loaded)?.run(built, None, progress),
                None => Ok(run_headless_from(
                    built,
                    None,
                    &HeadlessOptions {
                        progress,
                        ..Default::default()
                    },
                )),
            }
        });
        if let Some(e) = take_interrupt() {
            return Err(e);
        }
        let run = Run::of(outcome.map_err(raise)?, out);
        match (&run.summary.message, check) {
            (Some(msg), true) => {
                let message = match &run.out {
                    Some(dir) => format!("{msg}\n(results up to that state written to {})", dir.display()),
                    None => msg.clone(),
                };
                let e = errors::RunError::new_err(message);
                e.value(py).setattr("run", Py::new(py, run)?)?;
                Err(e)
            }
            _ => Ok(run),
        }
    }

    /// The scene built (lattice, calibration, programme) as a World to step by hand.
    fn world(&self, py: Python<'_>) -> PyResult<World> {
        let loaded = &self.loaded;
        let built = py.detach(|| build_scene(loaded)).map_err(errors::scene)?;
        Ok(World::of(built))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?} from {})",
            self.loaded.scene.name,
            self.loaded.file.display()
        )
    }
}
