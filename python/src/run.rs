//! `Run`: what a finished run gives back: its energy rows as numpy arrays, its summary (the
//! fields of `summary.json`) and its fracture analysis (the fields of the summary's
//! `fracture` and the curve of `fracture.csv`).

use crate::convert::{energy_columns, json_value, platen_columns};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shellcrack::fracture::{FRACTURE_HEADER, Fracture};
use shellcrack::output::{EnergyRow, Summary};
use shellcrack::runner::RunOutcome;
use std::path::PathBuf;

/// A run's results (the rows are the runner's own, copied into arrays when asked for).
#[pyclass(module = "shellcrack", frozen)]
pub struct Run {
    pub rows: Vec<EnergyRow>,
    pub summary: Summary,
    pub fracture: Option<Fracture>,
    pub out: Option<PathBuf>,
}

impl Run {
    /// The results of `outcome`, written to `out` when it was run into a folder.
    pub fn of(outcome: RunOutcome, out: Option<PathBuf>) -> Self {
        Self {
            rows: outcome.sim.rows,
            summary: outcome.summary,
            fracture: outcome.fracture,
            out,
        }
    }
}

#[pymethods]
impl Run {
    /// The energy rows as `energies.csv` holds them: a dict of numpy arrays named by its
    /// header (`step`, `time_s` [s], `kinetic_translational_J` … `balance_J` [J],
    /// `balance_error_rel` [-]), the values to the bit, not rounded as the file prints them.
    #[getter]
    fn energies<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        energy_columns(py, &self.rows)
    }

    /// The energies as a pandas DataFrame indexed by `step` (pandas must be installed).
    fn energies_df<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::data_frame(py, self.energies(py)?)
    }

    /// The platens' advance [m] and force on the specimen [N] per row, as `platens.csv`
    /// (empty without platens).
    #[getter]
    fn platens<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        platen_columns(py, &self.rows)
    }

    /// The summary: a dict of the fields of `summary.json` (`status`, `steps`, `energies`, …;
    /// `provenance` when run into a folder).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_value(py, &self.summary)
    }

    /// The fracture analysis of a crack scene (None otherwise): the summary's `fracture`
    /// fields (`G_ID`, `G_I0` [J/m²], `ratio`, `ratio_whole_crack`, `D_over_U0` [-], …) and
    /// `curves`, the columns of `fracture.csv` over the crack length as numpy arrays (`a_m`,
    /// `t_s`, `D_J`, `A_m2`, `G_ID_J_m2`, `G_I0_J_m2`, `ratio_1`, `kinetic_J`, `elastic_J`,
    /// `static_potential_J`).
    #[getter]
    fn fracture<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(f) = &self.fracture else { return Ok(None) };
        let d = json_value(py, f)?;
        let curves = PyDict::new(py);
        let values: Vec<[f64; 12]> = f.rows.iter().map(|r| r.values()).collect();
        for (k, name) in FRACTURE_HEADER.split(',').enumerate() {
            curves.set_item(name, PyArray1::from_vec(py, values.iter().map(|v| v[k]).collect()))?;
        }
        d.set_item("curves", curves)?;
        Ok(Some(d))
    }

    /// The folder the results were written to (None: kept in memory only).
    #[getter]
    fn out(&self) -> Option<PathBuf> {
        self.out.clone()
    }

    /// The run's status: `completed`, `interrupted`, `blown_up` or `failed`.
    #[getter]
    fn status(&self) -> String {
        self.summary.status.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Run({:?}: {}, {} steps, {} rows)",
            self.summary.scene,
            self.summary.status,
            self.summary.steps,
            self.rows.len()
        )
    }
}
