//! `World`: a scene's world and loading programme to step by hand (the runner the command line
//! runs, so the rows it records are the run's rows), and its state as numpy arrays (copies).

use crate::convert::{energy_columns, vectors};
use crate::errors::{start_work, take_interrupt};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shellcrack::dem::Status;
use shellcrack::output::{ENERGY_HEADER, EnergyRow, energy_values};
use shellcrack::runner::Runner;

/// A world stepped by hand through its scene's programme.
#[pyclass(module = "shellcrack")]
pub struct World {
    runner: Runner,
}

impl World {
    /// The world of a built scene, at its start (the initial row recorded).
    pub fn of(built: shellcrack::scene::Built) -> Self {
        Self {
            runner: Runner::new(built.world, built.record_every, Some(built.program)),
        }
    }
}

#[pymethods]
impl World {
    /// Advances `n` steps through the scene's programme (its stages start and end as in a
    /// run; energies recorded every `record.every` steps), fewer if the programme ends or the
    /// run blows up. Returns the steps taken. The GIL is released while it steps; Ctrl-C
    /// stops it between two chunks of steps, the world consistent at the last, and raises
    /// KeyboardInterrupt.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<u64> {
        let start = self.runner.world.step;
        // Between two looks at Ctrl-C, a batch run's chunk.
        let chunk = shellcrack::runner::chunk_steps(self.runner.world.beams.len() as u64);
        start_work();
        let runner = &mut self.runner;
        py.detach(|| {
            let mut left = n;
            while left > 0 && !runner.finished() && !shellcrack::interrupt::requested() {
                let before = runner.world.step;
                runner.advance(left.min(chunk));
                let done = runner.world.step - before;
                if done == 0 {
                    break; // instantaneous stages only, or the end
                }
                left = left.saturating_sub(done);
            }
        });
        if let Some(e) = take_interrupt() {
            return Err(e);
        }
        Ok(self.runner.world.step - start)
    }

    /// Steps taken so far.
    #[getter]
    fn steps(&self) -> u64 {
        self.runner.world.step
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self) -> f64 {
        self.runner.world.time
    }

    /// The time step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.runner.world.params.dt
    }

    /// Whether the programme has ended (or the run blew up or failed).
    #[getter]
    fn finished(&self) -> bool {
        self.runner.finished()
    }

    /// `running`, `blown_up: …` or `failed: …`.
    #[getter]
    fn status(&self) -> String {
        match self.runner.world.status() {
            Status::Running => "running".into(),
            Status::BlownUp(b) => format!("blown_up: {b}"),
            Status::Failed(why) => format!("failed: {why}"),
        }
    }

    /// Element centres, N×3 [m].
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vectors(py, self.runner.world.elements.position.iter().copied())
    }

    /// Element displacements from their reference positions, N×3 [m].
    #[getter]
    fn displacements<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let e = &self.runner.world.elements;
        vectors(py, (0..e.len()).map(|k| e.displacement(k)))
    }

    /// Element velocities, N×3 [m/s].
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vectors(py, self.runner.world.elements.velocity.iter().copied())
    }

    /// Element rotation vectors (axis × angle of the orientation), N×3 [rad].
    #[getter]
    fn rotations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vectors(
            py,
            self.runner
                .world
                .elements
                .orientation
                .iter()
                .map(|q| q.to_scaled_axis()),
        )
    }

    /// Element angular velocities, N×3 [rad/s].
    #[getter]
    fn angular_velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vectors(py, self.runner.world.elements.angular_velocity.iter().copied())
    }

    /// Element radii, N [m].
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.runner.world.elements.radius)
    }

    /// The beams' element pairs, M×2 (uint32 indices into the element arrays).
    #[getter]
    fn beams<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let b = &self.runner.world.beams;
        let flat: Vec<u32> = b.i.iter().zip(&b.j).flat_map(|(&i, &j)| [i, j]).collect();
        Ok(PyArray1::from_vec(py, flat).reshape([b.len(), 2])?.into_any())
    }

    /// The beams' release factors λ, M [-] (1 intact, 0 released).
    #[getter]
    fn release_factor<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.runner.world.beams.factor)
    }

    /// The beams' signed axial stress N/A, tension positive, M [Pa] (what the viewer's
    /// `axial` colouring draws).
    #[getter]
    fn axial_stress<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.runner.world.beam_axial_stresses())
    }

    /// The imposed crack's front speed [m/s] (None without a crack).
    #[getter]
    fn crack_speed(&self) -> Option<f64> {
        self.runner.world.crack.as_ref().map(|c| c.speed)
    }

    /// The beams on the imposed crack's path (indices into `beams`; empty without a crack).
    #[getter]
    fn crack_beams<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        let beams = self.runner.world.crack.as_ref().map_or(Vec::new(), |c| c.beams.clone());
        PyArray1::from_vec(py, beams)
    }

    /// Writes the state now as a `.vtu` file, as a run's VTK series writes its frames:
    /// `format` `binary` (appended raw), `compressed` (zlib blocks) or `ascii`.
    #[pyo3(signature = (path, format = "binary"))]
    fn write_vtu(&self, path: std::path::PathBuf, format: &str) -> PyResult<()> {
        use shellcrack::output::vtk::{VtkFormat, write_state_vtu};
        let format = match format {
            "binary" => VtkFormat::Binary,
            "compressed" => VtkFormat::Compressed,
            "ascii" => VtkFormat::Ascii,
            other => {
                return Err(crate::errors::raise(shellcrack::Error::Input(format!(
                    "format {other:?}: expected \"binary\", \"compressed\" or \"ascii\""
                ))));
            }
        };
        write_state_vtu(&path, &self.runner.world, format)
            .map_err(|e| crate::errors::raise(shellcrack::Error::write(&path)(e)))
    }

    /// The energies now, keyed as the columns of `energies.csv` (without `step`): floats [J],
    /// `time_s` [s] and `balance_error_rel` [-]. At a recorded step they are that row's, to
    /// the bit.
    fn energies<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = &self.runner.world;
        let row = EnergyRow {
            step: w.step,
            time: w.time,
            energies: w.energies(),
            balance_error: self.runner.balance.current_relative_error(),
            platens: Vec::new(),
        };
        let d = PyDict::new(py);
        for (name, v) in ENERGY_HEADER.split(',').skip(1).zip(energy_values(&row)) {
            d.set_item(name, v)?;
        }
        Ok(d)
    }

    /// The rows recorded so far, as `Run.energies` (a dict of numpy arrays).
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        energy_columns(py, &self.runner.rows)
    }

    /// The rows recorded so far as a pandas DataFrame indexed by `step`.
    fn energies_df<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::data_frame(py, self.rows(py)?)
    }

    fn __repr__(&self) -> String {
        let w = &self.runner.world;
        format!(
            "World({} elements, {} beams, step {}, t = {:.4e} s)",
            w.elements.len(),
            w.beams.len(),
            w.step,
            w.time
        )
    }
}
