//! The tables of `report fracture`: the CSV files (the series' points, the waves, the curves
//! over the crack length) and the Markdown tables of `fracture.md`.

use super::series::SpeedSeries;
use super::waves::{WaveRow, rayleigh_from};
use crate::dem::CrackSpeed;
use crate::fracture::FRACTURE_HEADER;
use crate::fracture::reference::freund_g;
use crate::material::lattice_waves::WaveKind;

/// Header of the report's CSV files of series; each column's unit follows its last underscore.
pub const CSV_HEADER: &str = "series,elements,beams,release_length_m,release_exponent_1,c_R_m_s,thickness_ratio_1,platen_speed_m_s,crack_start_force_N,crack_start_work_J,speed_over_c_R_1,ratio_1,reference_1,difference_1,one_minus_v_over_c_R_1,ratio_whole_crack_1,D_over_U0_1,eta_test_1,compressive_share_1,axial_compressive_share_1,G_ID_J_m2,G_I0_J_m2,window_start_m,window_end_m,crack_steps,crack_wall_time_s,energy_balance_error_1,series_wall_time_s";

/// The CSV text of the series' points (header [`CSV_HEADER`]), as `fracture_*.csv` hold them.
pub fn csv_rows(series: &[SpeedSeries]) -> String {
    let opt = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:.6}"));
    let rows = series.iter().flat_map(|s| {
        s.points.iter().map(move |p| {
            vec![
                s.key.clone(),
                s.elements.to_string(),
                s.beams.to_string(),
                format!("{:.6e}", s.release_length),
                s.release_exponent.to_string(),
                format!("{:.3}", s.c_r),
                opt(s.thickness_ratio),
                s.platen_speed.to_string(),
                s.start_force.map_or(String::new(), |f| format!("{f:.6e}")),
                s.start_work().map_or(String::new(), |w| format!("{w:.6e}")),
                p.speed_over_c_r.to_string(),
                format!("{:.6}", p.ratio),
                opt(p.reference),
                opt(p.reference.map(|r| p.ratio - r)),
                format!("{:.6}", p.one_minus),
                format!("{:.6}", p.ratio_whole_crack),
                format!("{:.6}", p.d_over_u0),
                opt(p.eta_test),
                format!("{:.6}", p.compressive_share),
                format!("{:.6}", p.axial_compressive_share),
                format!("{:.6e}", p.g_id),
                format!("{:.6e}", p.g_i0),
                format!("{:.6e}", p.window[0]),
                format!("{:.6e}", p.window[1]),
                p.crack_steps.to_string(),
                format!("{:.3}", p.wall_time_s),
                format!("{:.3e}", p.energy_balance_error),
                format!("{:.1}", s.wall_time_s()),
            ]
        })
    });
    crate::output::csv_text(&CSV_HEADER.split(',').collect::<Vec<_>>(), rows)
}

/// Header of `waves.csv`.
pub const WAVES_HEADER: &str = "body,through,calibration,held_to_plane,wave,pulse_width_m,speed_m_s,calibrated_m_s,speed_over_calibrated_1,arrival_1_s,arrival_2_s,arrival_3_s";

pub(super) fn waves_csv(rows: &[WaveRow]) -> String {
    let lines = rows.iter().map(|r| {
        let a = &r.wave.arrivals;
        vec![
            if r.shell { "shell_rt080" } else { "plate" }.to_string(),
            r.through.to_string(),
            r.calibration.to_string(),
            r.held.to_string(),
            format!("{:?}", r.wave.kind),
            format!("{:.3e}", r.wave.width),
            format!("{:.1}", r.wave.speed),
            format!("{:.1}", r.calibrated),
            format!("{:.4}", r.wave.speed / r.calibrated),
            format!("{:.6e}", a[0]),
            format!("{:.6e}", a[1]),
            format!("{:.6e}", a[2]),
        ]
    });
    crate::output::csv_text(&WAVES_HEADER.split(',').collect::<Vec<_>>(), lines)
}

/// The curves over crack length of every speed of the series: the speed, then the columns of
/// `fracture.csv`.
pub(super) fn curve_rows(s: &SpeedSeries) -> String {
    let header: Vec<String> = std::iter::once("speed_over_c_R_1".to_string())
        .chain(FRACTURE_HEADER.split(',').map(String::from))
        .collect();
    let rows = s.points.iter().zip(&s.curves).flat_map(|(p, rows)| {
        rows.iter().map(move |r| {
            let mut f = vec![p.speed_over_c_r.to_string()];
            f.extend(r.fields());
            f
        })
    });
    crate::output::csv_text(&header, rows)
}

pub(super) fn md_table(s: &SpeedSeries) -> String {
    let mut md = format!(
        "### {}\n\n{} elements, {} beams, Δ = {:.2} mm, p = {}, c_R = {:.0} m/s. Wall time {:.0} s: building and the stages before the crack {:.0} s, the one quasi-static growth (G_I0, {} equilibria, largest residual {:.1e}) {:.0} s, the crack runs the rest.{} Run by commit {}.\n\n",
        s.label,
        s.elements,
        s.beams,
        s.release_length * 1e3,
        s.release_exponent,
        s.c_r,
        s.wall_time_s(),
        s.preload_wall_time_s,
        s.static_equilibria,
        s.static_max_residual,
        s.static_wall_time_s,
        match (s.factor_bytes, s.peak_memory_bytes) {
            (Some(f), Some(m)) => format!(
                " The static solver's factor {:.2} GiB; {} {:.2} GiB.",
                f as f64 / 1073741824.0,
                if s.peak_memory_own {
                    "the series' peak memory"
                } else {
                    "the process's peak memory by then"
                },
                m as f64 / 1073741824.0
            ),
            _ => String::new(),
        },
        if s.git_commit.is_empty() {
            "unknown"
        } else {
            &s.git_commit
        }
    );
    let sphere = s.thickness_ratio.is_some();
    if sphere {
        md += "| v/c_R | G_ID/G_I0 (window) | ΔD/(−ΔΠ), whole crack | D/U_0 | η_test = D/W | D from compressed beams | of it axial | G_ID [J/m²] | G_I0 [J/m²] | window [mm] | crack steps | wall time [s] | ledger error |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    } else {
        md += "| v/c_R | G_ID/G_I0 | reference | difference | 1 − v/c_R | G_ID [J/m²] | G_I0 [J/m²] | window [mm] | crack steps | wall time [s] | ledger error |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    }
    for p in &s.points {
        let middle = if sphere {
            format!(
                "{:.3} | {:.4} | {} | {:.3} | {:.3} |",
                p.ratio_whole_crack,
                p.d_over_u0,
                p.eta_test.map_or("–".into(), |e| format!("{e:.4}")),
                p.compressive_share,
                p.axial_compressive_share
            )
        } else {
            format!(
                "{} | {} | {:.2} |",
                p.reference.map_or("–".into(), |r| format!("{r:.3}")),
                p.reference.map_or("–".into(), |r| format!("{:+.3}", p.ratio - r)),
                p.one_minus
            )
        };
        md += &format!(
            "| {} | {:.3} | {middle} {:.2} | {:.2} | {:.2}–{:.2} | {} | {:.1} | {:.1e} |\n",
            p.speed_over_c_r,
            p.ratio,
            p.g_id,
            p.g_i0,
            p.window[0] * 1e3,
            p.window[1] * 1e3,
            p.crack_steps,
            p.wall_time_s,
            p.energy_balance_error
        );
    }
    md + "\n"
}

pub(super) fn waves_md(rows: &[WaveRow]) -> String {
    let mut md = String::from(
        "| through | calibration | body | wave | pulse width [mm] | measured [m/s] | calibrated [m/s] | measured / calibrated |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        md += &format!(
            "| {} | {} | {} | {:?} | {:.2} | {:.0} | {:.0} | {:.3} |\n",
            r.through,
            r.calibration,
            if r.shell {
                "Rt = 0.08 sphere's wall, cut along its crack's meridian"
            } else if r.held {
                "plate held to its plane"
            } else {
                "plate free out of plane"
            },
            r.wave.kind,
            r.wave.width * 1e3,
            r.wave.speed,
            r.calibrated,
            r.wave.speed / r.calibrated
        );
    }
    // The Rayleigh speed a crack face inside the lattice would have: from the measured c_d
    // and c_s (the free edge of a packing is a softer layer than a released crack path).
    md += "\nc_R inferred from the measured c_d and c_s (the Rayleigh equation), per case and pulse width:\n\n| through | calibration | plate | pulse width [mm] | c_R from c_d, c_s [m/s] | over the calibrated |\n|---|---|---|---|---|---|\n";
    for r in rows
        .iter()
        .filter(|r| !r.shell && r.wave.kind == WaveKind::Dilatational)
    {
        let same = |k: WaveKind| {
            rows.iter().find(|q| {
                !q.shell
                    && q.through == r.through
                    && q.held == r.held
                    && q.calibration == r.calibration
                    && q.wave.kind == k
                    && q.wave.width == r.wave.width
            })
        };
        if let (Some(s), Some(rl)) = (same(WaveKind::Shear), same(WaveKind::Rayleigh)) {
            let c = rayleigh_from(r.wave.speed, s.wave.speed);
            md += &format!(
                "| {} | {} | {} | {:.2} | {c:.0} | {:.3} |\n",
                r.through,
                r.calibration,
                if r.held { "held" } else { "free" },
                r.wave.width * 1e3,
                c / rl.calibrated
            );
        }
    }
    md + "\n"
}

/// For each K-field resolution, the ratio against g(v) at the speed in units of the
/// lattice's own c_R (inferred from its measured c_d and c_s, long pulse, held to its plane),
/// beside the difference against g at the calibrated unit.
pub(super) fn kfield_measured_md(kfield: &[SpeedSeries], waves: &[WaveRow]) -> String {
    let mut md = String::new();
    for s in kfield.iter().filter(|s| !s.key.ends_with("_slow")) {
        let Some(n) = s
            .key
            .trim_start_matches("kfield_")
            .split('_')
            .next()
            .and_then(|x| x.parse::<u32>().ok())
        else {
            continue;
        };
        let long = |k: WaveKind| {
            waves
                .iter()
                .filter(|r| !r.shell && r.through == n && r.held && r.wave.kind == k)
                .max_by(|a, b| a.wave.width.total_cmp(&b.wave.width))
        };
        let (Some(d), Some(sh), Some(r)) = (
            long(WaveKind::Dilatational),
            long(WaveKind::Shear),
            long(WaveKind::Rayleigh),
        ) else {
            continue;
        };
        let c_own = rayleigh_from(d.wave.speed, sh.wave.speed);
        if md.is_empty() {
            md += "The K-field ratios against g at the speed in the lattice's own c_R (from its measured c_d and c_s, pulse 4Δ): v/c_R,own = (v/c_R) · c_R/c_R,own.\n\n| resolution | c_R,own / c_R | v/c_R | v/c_R,own | difference against g(v/c_R) | against g(v/c_R,own) |\n|---|---|---|---|---|---|\n";
        }
        for p in &s.points {
            // The speed of the point, told against the lattice's own c_R.
            let v = CrackSpeed::Fraction(p.speed_over_c_r)
                .resolve(Some(r.calibrated))
                .unwrap_or(f64::NAN);
            let own = CrackSpeed::fraction_of(v, c_own);
            let g_own = if own < 1.0 { freund_g(own, s.poisson) } else { 0.0 };
            md += &format!(
                "| {} | {:.3} | {} | {:.3} | {} | {:+.3} |\n",
                s.label,
                c_own / r.calibrated,
                p.speed_over_c_r,
                own,
                p.reference.map_or("–".into(), |g| format!("{:+.3}", p.ratio - g)),
                p.ratio - g_own
            );
        }
    }
    if md.is_empty() { md } else { md + "\n" }
}

/// The spheres' speeds in the wall's own c_R, measured along the cut wall of the 2-through
/// Rt = 0.08 shell (both pulse widths).
pub(super) fn shell_speed_md(waves: &[WaveRow]) -> String {
    let own: Vec<&WaveRow> = waves.iter().filter(|r| r.shell).collect();
    if own.is_empty() {
        return String::new();
    }
    let each: Vec<String> = own
        .iter()
        .map(|r| {
            format!(
                "{:.0} m/s with a {:.2} mm pulse ({:.3} of the calibrated {:.0} m/s: v/c_R,own = {:.2} v/c_R)",
                r.wave.speed,
                r.wave.width * 1e3,
                r.wave.speed / r.calibrated,
                r.calibrated,
                r.calibrated / r.wave.speed
            )
        })
        .collect();
    format!(
        "The crack-speed unit is the calibrated plane-stress c_R. Along the cut wall of the 2-through Rt = 0.08 shell, the lattice's own c_R is {} (waves above).\n\n",
        each.join(", and ")
    )
}

/// The thickness factor, Rt = 0.08 over Rt = 0.043, of each ratio definition at each speed
/// and resolution both spheres share.
pub(super) fn thickness_factor_md(spheres: &[SpeedSeries]) -> String {
    let mut md = String::from(
        "Thickness factor (the Rt = 0.08 ratio over the Rt = 0.043 one):\n\n| series | v/c_R | window | whole crack | D/U_0 | η_test |\n|---|---|---|---|---|---|\n",
    );
    let mut any = false;
    for thick in spheres.iter().filter(|s| s.key.starts_with("sphere_rt080_")) {
        let res = thick.key.trim_start_matches("sphere_rt080_");
        let Some(thin) = spheres.iter().find(|s| s.key == format!("sphere_rt043_{res}")) else {
            continue;
        };
        for (a, b) in thick.points.iter().zip(&thin.points) {
            any = true;
            md += &format!(
                "| {res} | {} | {:.2} | {:.2} | {:.2} | {} |\n",
                a.speed_over_c_r,
                a.ratio / b.ratio,
                a.ratio_whole_crack / b.ratio_whole_crack,
                a.d_over_u0 / b.d_over_u0,
                a.eta_test
                    .zip(b.eta_test)
                    .map_or("–".into(), |(x, y)| format!("{:.2}", x / y))
            );
        }
    }
    if any { md + "\n" } else { String::new() }
}
