//! One case of `report natural`'s K-field initiation (issue 29, item 2), printed: for trying
//! a resolution, a strength or a calibration without running the whole part.
//!
//! `cargo run --release --no-default-features --example kfield_case -- THROUGH G_C STRENGTH
//! [quick] [FIELD=VALUE]...` with THROUGH elements through the plate's thickness, G_C the law's
//! fracture energy [J/m²], STRENGTH the beams' strength [Pa]; `quick`: the quick report's
//! 20 mm plate and coarse ramp instead of `scenes/plate_kfield_rupture.ron`; further
//! arguments are scene overrides as `--set` takes them (e.g. `material.specimen=Wall`).
use shellcrack::studies::report::natural::{KFIELD_PLATE, KFIELD_QUICK_PLATE, kfield_case, kfield_overrides};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, default: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(default);
    let (through, g_c, strength) = (num(0, 2.0), num(1, 32.0), num(2, 150e6));
    let quick = args.iter().any(|a| a == "quick");
    let extra: Vec<String> = args.iter().skip(3).filter(|a| a.contains('=')).cloned().collect();
    let plate = if quick { KFIELD_QUICK_PLATE } else { KFIELD_PLATE };
    flat_crack_area(plate, through, g_c, strength, &extra);
    let progress = |line: &str| eprintln!("{line}");
    match kfield_case(plate, through, g_c, strength, &extra, quick, &progress) {
        Ok(c) => {
            for s in &c.initiation.steps {
                println!(
                    "K/K_Ic {:.3}: {} broken, tip {:.2} mm on, rupture {:.3e} J, {} rounds{}",
                    s.k / c.k_expected,
                    s.broken,
                    s.advance * 1e3,
                    s.rupture_energy,
                    s.rounds,
                    if s.settled { "" } else { ", runs" }
                );
            }
            let mut breaks = c.initiation.breaks.clone();
            breaks.sort_by(|a, b| a.0.total_cmp(&b.0));
            let at: Vec<String> = breaks
                .iter()
                .map(|(x, y)| format!("({:.2}, {:.2})", x * 1e3, y * 1e3))
                .collect();
            println!(
                "breaks from the notch's tip (along, off the plane) [mm]: {}",
                at.join(" ")
            );
            println!(
                "{} elements, {through} through, G_c {g_c} J/m², strength {strength:e} Pa: K_init/K_Ic = {:.3}, first break at {:.3} K_Ic, {:.0} s",
                c.elements,
                c.k_init() / c.k_expected,
                c.k_first_break() / c.k_expected,
                c.wall_time_s
            )
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

/// The crack-band area per beam the law assumes (`a_b = 2V/ΣL_b`) against the one a flat
/// crack along the notch's plane has: its area over the beams crossing it, away from the frame.
fn flat_crack_area(plate: &str, through: f64, g_c: f64, strength: f64, extra: &[String]) {
    let overrides = kfield_overrides(through, g_c, strength, extra);
    let loaded =
        shellcrack::scene::parse_scene(plate, std::path::Path::new("plate.ron"), &overrides).expect("the plate");
    let built = shellcrack::scene::build_scene(&loaded).expect("the plate");
    let (Some(c), Some(r)) = (&built.world.crack, &built.world.rupture) else {
        return;
    };
    let (from, to) = (
        c.initial_length + 2e-3,
        c.coordinate.last().copied().unwrap_or(0.0) - 2e-3,
    );
    let n = c.coordinate.iter().filter(|&&s| s >= from && s <= to).count();
    let flat = (to - from) * c.thickness / n as f64;
    println!(
        "a_b = {:.4e} m² (2V/ΣL); a flat crack's: {:.4e} m² ({n} beams over {:.1} mm): ratio {:.3}",
        r.area_per_beam,
        flat,
        (to - from) * 1e3,
        r.area_per_beam / flat
    );
}
