//! Output files: the energy time series (CSV) and the run summary (JSON); the colour map.

pub mod colormap;
pub mod vtk;

use crate::dem::Energies;
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// One recorded row of the energy time series.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyRow {
    /// step number
    pub step: u64,
    /// simulated time [s]
    pub time: f64,
    /// energies [J]
    pub energies: Energies,
    /// relative balance error at this row [-]
    pub balance_error: f64,
    /// per platen: (advance along its normal [m], normal force on the specimen [N])
    pub platens: Vec<(f64, f64)>,
}

/// Header of `energies.csv`; each column's unit follows its last underscore.
pub const ENERGY_HEADER: &str = "step,time_s,kinetic_translational_J,kinetic_rotational_J,strain_axial_J,strain_bending_J,strain_torsion_J,contact_J,external_work_J,damping_J,crack_J,balance_J,balance_error_rel";

/// Writes the energy time series.
pub fn write_energies(path: &Path, rows: &[EnergyRow]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "{ENERGY_HEADER}")?;
    for r in rows {
        let e = &r.energies;
        writeln!(
            f,
            "{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.3e}",
            r.step,
            r.time,
            e.kinetic_translational,
            e.kinetic_rotational,
            e.strain_axial,
            e.strain_bending,
            e.strain_torsion,
            e.contact,
            e.external_work,
            e.damping,
            e.crack,
            e.balance(),
            r.balance_error
        )?;
    }
    f.flush()
}

/// Writes the platen force–displacement series: per platen its advance along its normal [m]
/// and the normal force it exerts on the specimen [N] (compression positive).
pub fn write_platens(path: &Path, rows: &[EnergyRow]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    let n = rows.first().map_or(0, |r| r.platens.len());
    let mut header = String::from("step,time_s");
    for k in 0..n {
        header += &format!(",platen{k}_advance_m,platen{k}_force_N");
    }
    writeln!(f, "{header}")?;
    for r in rows {
        write!(f, "{},{:.9e}", r.step, r.time)?;
        for (d, force) in &r.platens {
            write!(f, ",{d:.9e},{force:.9e}")?;
        }
        writeln!(f)?;
    }
    f.flush()
}

/// The run summary written to `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// scene name
    pub scene: String,
    /// element count
    pub elements: usize,
    /// beam count
    pub beams: usize,
    /// time step [s]
    pub dt: f64,
    /// critical time step estimate [s]
    pub dt_critical: f64,
    /// dt / dt_critical [-]
    pub safety: f64,
    /// steps run
    pub steps: u64,
    /// simulated time [s]
    pub simulated_time_s: f64,
    /// wall time of the stepping [s]
    pub wall_time_s: f64,
    /// steps per second of wall time
    pub steps_per_s: f64,
    /// beam-steps per second of wall time
    pub beam_steps_per_s: f64,
    /// worker threads of the solver
    pub threads: usize,
    /// final energies [J]
    pub energies: Energies,
    /// largest relative balance error over the recorded rows [-]
    pub energy_balance_error: f64,
    /// "completed" or "blown_up"
    pub status: String,
    /// what went wrong, when it did
    pub message: Option<String>,
    /// what the scene does that runs but may not mean what was meant, with the reason
    pub warnings: Vec<String>,
    /// the calibrated material (beam E_μ [Pa], r_μ, the lattice's E [Pa] and ν, wave speeds
    /// [m/s]); null for scenes that give beam parameters directly
    pub material: Option<serde_json::Value>,
    /// what each stage of the loading programme did
    pub stages: Vec<String>,
    /// crack scenes: G_ID, G_I0 and their ratio over the window, c_R, the speed (see
    /// `fracture::Fracture`); null otherwise
    pub fracture: Option<serde_json::Value>,
}

/// CSV text of `header` and `rows` through the csv crate: a field is quoted where it needs to
/// be (a comma, a quote, a line break), quotes doubled inside.
pub fn csv_text<S: AsRef<str>>(header: &[S], rows: impl IntoIterator<Item = Vec<String>>) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header.iter().map(|h| h.as_ref()))
        .expect("writing to memory");
    for r in rows {
        w.write_record(&r).expect("writing to memory");
    }
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 in, UTF-8 out")
}

/// Writes the summary as pretty JSON.
pub fn write_summary(path: &Path, s: &Summary) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(s).expect("summary serialises");
    std::fs::write(path, text + "\n")
}

/// Prepares an output folder: refuses a non-empty existing one unless `force`.
pub fn prepare_output_dir(dir: &Path, force: bool) -> Result<(), String> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(format!("{} exists and is not a directory", dir.display()));
        }
        let non_empty = std::fs::read_dir(dir)
            .map_err(|e| format!("{}: {e}", dir.display()))?
            .next()
            .is_some();
        if non_empty && !force {
            return Err(format!(
                "output directory {} already exists and is not empty; pass --force to overwrite it",
                dir.display()
            ));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_header_and_one_line_per_row() {
        let dir = std::env::temp_dir().join(format!("shellcrack-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("e.csv");
        let row = EnergyRow {
            step: 3,
            time: 1e-6,
            energies: Energies {
                kinetic_translational: 1.0,
                ..Default::default()
            },
            balance_error: 0.0,
            platens: vec![],
        };
        write_energies(&p, &[row.clone(), row]).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0], ENERGY_HEADER);
        assert_eq!(lines[1].split(',').count(), ENERGY_HEADER.split(',').count());
        assert!(lines[1].starts_with("3,1.000000000e-6,1.000000000e0"));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
