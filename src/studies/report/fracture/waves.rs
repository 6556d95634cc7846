//! The lattice's own wave speeds for `report fracture`: P, S and Rayleigh pulses in the crack
//! plates and along the free edge of a shell cut, against the calibrated speeds the crack-speed
//! unit comes from (`material::lattice_waves`).

use super::plans::{KFIELD_FILE, KFIELD_SCENE, SPHERE_080};
use crate::error::{Error, Result};
use crate::material::lattice_waves::{MeasuredWave, PLATE, ShellCut, WaveKind, measure, measure_shell_edge};
use crate::scene::schema::CalibrationSpecimen;
use crate::scene::{build_scene, parse_scene};
use std::path::Path;
use std::time::Instant;

/// One measured wave of the lattice, with the calibrated speed it is compared with.
#[derive(Clone, Debug, serde::Serialize)]
pub struct WaveRow {
    /// elements through the thickness
    pub through: u32,
    /// held to its plane (plane strain) or free out of plane (plane stress)
    pub held: bool,
    /// measured along the cut wall of the Rt = 0.08 crack sphere, not in the plate
    pub shell: bool,
    /// the calibration's specimen (`bulk` or `wall`)
    pub calibration: &'static str,
    /// the measurement
    pub wave: MeasuredWave,
    /// the calibrated speed of the same wave in the same plane state [m/s]
    pub calibrated: f64,
}

/// The lattice's wave speeds: the K-field plate's recipe held to its plane at 2, 3 and 4
/// through and free out of plane at 2 through, and c_R along the cut wall of the Rt = 0.08
/// crack sphere at 2 through, pulses of width Δ = 0.75 mm and 4Δ; the 2-through plate (held
/// and free) and the shell also with the wall calibration (quick: 2 through held and the
/// shell, width Δ, bulk calibration).
pub fn wave_rows(quick: bool, progress: &dyn Fn(&str)) -> Result<Vec<WaveRow>> {
    use CalibrationSpecimen::{Bulk, Wall};
    let cases: Vec<(u32, bool, CalibrationSpecimen)> = if quick {
        vec![(2, true, Bulk)]
    } else {
        vec![
            (2, true, Bulk),
            (3, true, Bulk),
            (4, true, Bulk),
            (2, false, Bulk),
            (2, true, Wall),
            (2, false, Wall),
        ]
    };
    let widths: &[f64] = if quick { &[0.75e-3] } else { &[0.75e-3, 3e-3] };
    let mut rows = Vec::new();
    for (through, held, calibration) in cases {
        let mut set = vec![
            format!("geometry.element=ThroughThickness({through}.0)"),
            format!(
                "geometry.domain=Plate(size: ({}, {}), thickness: 1e-3)",
                PLATE[0], PLATE[1]
            ),
            if held {
                "groups=[(region: All, motion: Planar(Z))]".into()
            } else {
                "groups=[]".into()
            },
            "crack=None".into(),
            "stages=[Run(Steps(1))]".into(),
        ];
        set.extend(specimen_override(calibration));
        let built = build_scene(&parse_scene(KFIELD_SCENE, Path::new(KFIELD_FILE), &set)?)?;
        let ws = built
            .calibration
            .as_ref()
            .ok_or_else(|| Error::Other("the K-field scene has no packing recipe to calibrate".into()))?
            .wave_speeds;
        for kind in [WaveKind::Dilatational, WaveKind::Shear, WaveKind::Rayleigh] {
            let calibrated = match (kind, held) {
                (WaveKind::Dilatational, true) => ws.c_d,
                (WaveKind::Dilatational, false) => ws.c_d_plane_stress,
                (WaveKind::Shear, _) => ws.c_s,
                (WaveKind::Rayleigh, true) => ws.c_r,
                (WaveKind::Rayleigh, false) => ws.c_r_plane_stress,
            };
            for &width in widths {
                let t = Instant::now();
                let wave = measure(built.world.clone(), kind, width, calibrated);
                progress(&format!(
                    "waves: {through} through, {}, {} calibration, {kind:?}, width {:.2} mm: {:.0} m/s ({:.3} of the calibrated {calibrated:.0}), {:.1} s",
                    if held { "held to its plane" } else { "free" },
                    specimen_name(calibration),
                    width * 1e3,
                    wave.speed,
                    wave.speed / calibrated,
                    t.elapsed().as_secs_f64()
                ));
                rows.push(WaveRow {
                    through,
                    held,
                    shell: false,
                    calibration: specimen_name(calibration),
                    wave,
                    calibrated,
                });
            }
        }
    }
    rows.extend(shell_wave_rows(widths, Bulk, progress)?);
    if !quick {
        rows.extend(shell_wave_rows(widths, Wall, progress)?);
    }
    Ok(rows)
}

/// The override that asks a `Calibrated` scene for `specimen`'s calibration (none for the bulk).
fn specimen_override(specimen: CalibrationSpecimen) -> Option<String> {
    (specimen == CalibrationSpecimen::Wall).then(|| "material.specimen=Wall".to_string())
}

/// `bulk` or `wall`.
pub fn specimen_name(specimen: CalibrationSpecimen) -> &'static str {
    match specimen {
        CalibrationSpecimen::Bulk => "bulk",
        CalibrationSpecimen::Wall => "wall",
    }
}

/// c_R along the wall of the Rt = 0.08 crack sphere at 2 through: the shell cut in two along
/// its crack's meridian plane, a pulse at the equator on the cut (`measure_shell_edge`).
fn shell_wave_rows(widths: &[f64], calibration: CalibrationSpecimen, progress: &dyn Fn(&str)) -> Result<Vec<WaveRow>> {
    let mut set: Vec<String> = vec![
        "platens=[]".into(),
        // Never run: the built world is only the lattice, cut along the crack's plane below
        // (a crack needs a stage that loads before it, here one that loads nothing).
        "stages=[Stretch(axis: Z, strain: 0.0), Crack(Steps(1))]".into(),
        "crack.initial_length=0.0".into(),
    ];
    set.extend(specimen_override(calibration));
    let file = "scenes/sphere_rt080_crack.ron";
    let built = build_scene(&parse_scene(SPHERE_080, Path::new(file), &set)?)?;
    let calibrated = built
        .calibration
        .as_ref()
        .ok_or_else(|| Error::Other("the sphere scene has no packing recipe to calibrate".into()))?
        .wave_speeds
        .c_r_plane_stress;
    let mut world = built.world;
    let crack = world
        .crack
        .as_ref()
        .ok_or_else(|| Error::Other("the sphere scene has no crack".into()))?;
    let all = crack.path_length() + crack.release_length;
    let crate::dem::CrackPath::Meridian {
        center,
        axis,
        normal,
        radius,
    } = crack.path
    else {
        return Err(Error::Other("the sphere's crack does not run along a meridian".into()));
    };
    world.set_crack_length(all);
    // The equator point on the cut, 90° from the pole the crack starts at; stations towards it.
    let cut = ShellCut {
        centre: center,
        normal,
        source: normal.cross(axis).normalize(),
        towards: axis,
        radius,
    };
    let mut rows = Vec::new();
    for &width in widths {
        let t = Instant::now();
        let wave = measure_shell_edge(world.clone(), &cut, width, calibrated);
        progress(&format!(
            "waves: Rt = 0.08 shell wall, 2 through, {} calibration, Rayleigh along the cut, width {:.2} mm: {:.0} m/s ({:.3} of the calibrated {calibrated:.0}), {:.1} s",
            specimen_name(calibration),
            width * 1e3,
            wave.speed,
            wave.speed / calibrated,
            t.elapsed().as_secs_f64()
        ));
        rows.push(WaveRow {
            through: 2,
            held: false,
            shell: true,
            calibration: specimen_name(calibration),
            wave,
            calibrated,
        });
    }
    Ok(rows)
}

/// The Rayleigh speed of a medium with the measured c_d and c_s [m/s].
pub(super) fn rayleigh_from(c_d: f64, c_s: f64) -> f64 {
    c_s * crate::material::rayleigh_ratio(c_s / c_d)
}
