//! Contract (issue 29): a scene with a rupture law breaks by itself. In the shipped free-crack
//! scene (`plate_rupture.ron`: a stretched plate with an edge notch, no imposed front) the
//! beams at the notch's tip break first and the crack runs on along the notch's line; the
//! energy ledger closes with its rupture line; `energies.csv`, `breaks.csv` and
//! `summary.json` say the same. Under a K-field raised quasi-statically a notched plate
//! holds below the toughness the law is given and cracks above it. The law on one beam is
//! checked by hand in `src/dem/rupture/tests.rs`, bad rupture input in
//! `tests/bad_scenes/rupture_*`.

mod common;
use common::{bin, read, scene, text, tmp};

/// The header of `csv`, asserted to hold each of `cols`.
fn columns<'a>(csv: &'a str, cols: &[&str]) -> Vec<&'a str> {
    let header: Vec<&str> = csv.lines().next().unwrap_or_default().split(',').collect();
    for col in cols {
        assert!(header.contains(col), "{col} in {header:?}");
    }
    header
}

#[test]
fn a_notched_plate_breaks_by_itself_from_the_notch_and_books_the_rupture_energy() {
    let out = tmp("rupture", "plate");
    let o = bin()
        .args(["run", scene("plate_rupture.ron").to_str().unwrap(), "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let summary: serde_json::Value = serde_json::from_str(&read(&out, "summary.json")).unwrap();
    let r = &summary["rupture"];
    let broken = r["broken"].as_u64().unwrap() as usize;
    // breaks.csv: one row per beam broken through, in time order.
    let breaks: Vec<Vec<f64>> = read(&out, "breaks.csv")
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(breaks.len(), broken);
    assert!(broken >= 20, "{broken} beams broke");
    assert!(breaks.windows(2).all(|w| w[0][0] <= w[1][0]));
    // The first break is at the notch's tip (8 mm from the edge, on y = 20 mm); nearly all
    // are near the notch's line, and the crack runs on from the tip.
    let (x, y) = (breaks[0][2], breaks[0][3]);
    assert!(
        (x - 8e-3).abs() < 1.5e-3 && (y - 20e-3).abs() < 1.5e-3,
        "first break at ({x}, {y})"
    );
    let near = breaks.iter().filter(|b| (b[3] - 20e-3).abs() < 3e-3).count();
    assert!(
        near * 10 >= broken * 9,
        "{near} of {broken} within 3 mm of the notch's line"
    );
    let reach = breaks.iter().map(|b| b[2]).fold(0.0, f64::max);
    assert!(reach > 12e-3, "the crack reached x = {reach} m");
    // summary.json's front: it starts at the first break, holds at most every break, and
    // reaches no farther from the first than the farthest break (straight lines: a plate).
    let f = &r["crack_front"];
    // (breaks.csv has ten significant digits)
    let t0 = f["start_time_s"].as_f64().unwrap();
    assert!((t0 - breaks[0][0]).abs() <= 1e-9 * t0, "{f}");
    assert!((f["start_m"][0].as_f64().unwrap() - x).abs() <= 1e-9 * x, "{f}");
    let members = f["members"].as_u64().unwrap() as usize;
    assert!(members > 1 && members <= broken, "{f}");
    let farthest = breaks
        .iter()
        .map(|b| ((b[2] - x).powi(2) + (b[3] - y).powi(2) + (b[4] - breaks[0][4]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let extent = f["extent_m"].as_f64().unwrap();
    assert!(
        extent > 2e-3 && extent <= farthest * (1.0 + 1e-12),
        "{f}, farthest {farthest}"
    );
    assert!(f["speed_m_s"].as_f64().unwrap() > 0.0, "{f}");
    // The ledger closes with the rupture line, which is what the beams dissipated: at least
    // w for each broken one (the softening ones add their part).
    assert!(summary["energy_balance_error"].as_f64().unwrap() < 1e-3, "{summary}");
    let rupture = summary["energies"]["rupture"].as_f64().unwrap();
    assert_eq!(r["rupture_energy_j"].as_f64().unwrap(), rupture);
    let w = r["energy_per_beam_j"].as_f64().unwrap();
    assert!(rupture >= broken as f64 * w, "{rupture} J for {broken} beams of {w} J");
    assert!(r["softening"].as_u64().unwrap() > 0);
    // energies.csv's last row has the same rupture energy, under its own column.
    let csv = read(&out, "energies.csv");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "rupture_J")
        .expect("a rupture_J column");
    let last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(col)
        .unwrap()
        .parse()
        .unwrap();
    assert!((last - rupture).abs() <= 1e-8 * rupture, "{last} vs {rupture}");
    // No crack was imposed: the crack energy stays at what the notch released (nothing
    // strained it then).
    assert!(summary["energies"]["crack"].as_f64().unwrap() < 1e-12);
}

#[test]
fn beams_outside_the_rupture_region_never_break() {
    // The notched plate with the law only in a band 2 mm wide about the notch's line.
    let out = tmp("rupture", "band");
    let o = bin()
        .args(["run", scene("plate_rupture.ron").to_str().unwrap(), "--out"])
        .arg(&out)
        .args(["--set", "rupture.region=Slab(axis: Y, min: 19e-3, max: 21e-3)"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let summary: serde_json::Value = serde_json::from_str(&read(&out, "summary.json")).unwrap();
    let (under, all) = (
        summary["rupture"]["beams"].as_u64().unwrap(),
        summary["beams"].as_u64().unwrap(),
    );
    assert!(under > 0 && under * 10 < all, "{under} of {all} beams under the law");
    let breaks = read(&out, "breaks.csv");
    let ys: Vec<f64> = breaks
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect();
    assert!(!ys.is_empty());
    // A beam's midpoint was in the band when the law was set up; it moved by microns since.
    assert!(ys.iter().all(|y| (y - 20e-3).abs() < 1.05e-3), "{ys:?}");
}

#[test]
fn a_notched_plate_under_a_rising_k_field_holds_below_the_toughness_and_cracks_above_it() {
    // `report natural --quick`: a 20 × 20 × 1 mm K-field plate (2 through, a 10 mm notch,
    // G_c = 32 J/m², beam strength 100 MPa), K raised from 0.9 K_Ic by factors of 1.25.
    let out = tmp("rupture", "natural");
    let report = shellcrack::studies::report::natural::report_natural(
        &out,
        true,
        &shellcrack::studies::report::natural::Selection::all(),
        &|_| {},
    )
    .unwrap();
    let cases = report.kfield;
    let c = &cases[0];
    let k_ic = c.k_expected;
    let steps = &c.initiation.steps;
    let k_init = c.initiation.k_init.expect("the crack starts by 3 K_Ic");
    // Energy: the crack cannot grow on less than the G_c it dissipates, so not below K_Ic
    // (a discrete lattice may hold it above: lattice trapping; this one, at 2 through, holds
    // it to about 2 K_Ic, README).
    assert!(steps[0].k < k_ic && steps[0].settled);
    assert!(
        k_init >= 0.95 * k_ic,
        "K_init = {k_init:e}, K_Ic = {k_ic:e}: {steps:#?}"
    );
    let (last, before) = steps.split_last().unwrap();
    assert!(!last.settled || last.advance > 2e-3, "{last:?}");
    assert!(before.iter().all(|st| st.settled), "{steps:#?}");
    assert!(steps.windows(2).all(|w| w[1].rupture_energy >= w[0].rupture_energy));
    // The lattice's own energy release rate at a K: the 2-through plate, bulk-calibrated, is
    // softer in its plane than the field assumes (0.73 of K²/E′ on the 40 mm plate, README);
    // where the crack started it released more than the G_c the law dissipates.
    assert!((0.5..1.0).contains(&c.release_share), "share {}", c.release_share);
    assert!(c.g_init_over_g_c() > 1.0 && c.g_init_over_g_c() > c.g_held_over_g_c());
    assert!(last.rupture_energy > 0.0 && last.broken > 0);
    // The report's files: the table, the numbers (one row per case), the plot.
    let csv = read(&out, "natural_kfield.csv");
    let header = columns(
        &csv,
        &[
            "elements",
            "G_c_J_m2",
            "strength_Pa",
            "K_init_Pa_sqrt_m",
            "K_expected_Pa_sqrt_m",
            "release_share_1",
            "G_init_over_G_c_1",
            "beams_broken_1",
        ],
    );
    assert_eq!(csv.lines().count(), 2);
    let k_col = header.iter().position(|h| *h == "K_init_Pa_sqrt_m").unwrap();
    let k_csv: f64 = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(k_col)
        .unwrap()
        .parse()
        .unwrap();
    assert!((k_csv - k_init).abs() < 1e-5 * k_init);
    assert!(read(&out, "natural.md").contains("K_init / K_Ic"));
    assert!(out.join("natural_kfield.png").is_file());
    // The quick report's other parts: a strip of the wall pulled until it breaks peaks
    // above its first failure (the damage spreads before it gives way), at tens of MPa with
    // beams of 3.5 GPa; a small sphere crushed until it breaks, from a first break below
    // the peak force, its crack run on from there.
    let strip = &report.strength[0];
    assert!(strip.pulled.peak >= strip.first_failure() && strip.first_failure() > 0.0);
    assert!((10e6..200e6).contains(&strip.pulled.peak), "{} Pa", strip.pulled.peak);
    let csv = read(&out, "natural_strength.csv");
    assert!(csv.starts_with("through_1,seed,elements,beam_strength_Pa"), "{csv}");
    assert_eq!(csv.lines().count(), 2);
    let sphere = &report.sphere[0];
    let (_, peak) = sphere.peak();
    assert!(sphere.broken.0 > 0 && sphere.first_break_force < peak, "{sphere:?}");
    let front = sphere.front.as_ref().expect("a crack");
    assert!(front.extent() > 1e-3 && sphere.speed_over_c_r() > 0.0, "{front:?}");
    assert!(sphere.fracture_energy > 0.0 && sphere.balance_error < 5e-3);
    let csv = read(&out, "natural_sphere.csv");
    columns(
        &csv,
        &[
            "series",
            "thickness_ratio_1",
            "platen_speed_m_s",
            "peak_force_N",
            "crack_speed_over_c_R_1",
            "fracture_energy_J",
        ],
    );
    // The stretched strip: its G_0 is the strain energy of a slice far from the notch, near
    // the continuum's ½ M ε² H (M the plane-strain modulus E(1−ν)/((1+ν)(1−2ν)), ε = 1e-3,
    // H = 15 mm between the grips; the 2-through lattice is softer by about 15 %). The beams
    // hold 1.25 times what the stretch asks of them far from the notch, so the band does
    // not break there; at G_0/G_c = 3 Freund's equation of motion puts a continuum's crack
    // at 0.72 c_R. Whatever the lattice makes of it (at 2 through it traps the crack: README),
    // the run's ledger closes.
    let strip = &report.speed[0];
    let (e, nu) = (4.5e9, 0.25);
    let m = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let continuum = 0.5 * m * 1e-6 * 15e-3;
    assert!(
        (0.7 * continuum..1.1 * continuum).contains(&strip.g0),
        "G_0 = {} against {continuum}",
        strip.g0
    );
    assert!((strip.g0 / strip.g_c - 3.0).abs() < 1e-9);
    assert!((strip.far_stress * 1.25 - strip.strength).abs() < 1e-6 * strip.strength);
    assert!(
        (strip.freund_over_c_r() - 0.72).abs() < 0.01,
        "{}",
        strip.freund_over_c_r()
    );
    assert!(strip.run.balance_error < 1e-3, "{:?}", strip.run);
    let csv = read(&out, "natural_speed.csv");
    columns(
        &csv,
        &[
            "elements",
            "G0_over_Gc_1",
            "speed_over_c_R_1",
            "freund_speed_over_c_R_1",
        ],
    );
    assert_eq!(csv.lines().count(), 2);
    assert!(read(&out, "natural.md").contains("Freund's equation of motion"));
    for f in [
        "natural_strength.png",
        "natural_speed.png",
        "natural_sphere.png",
        "natural_sphere_speed.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    assert!(out.join("sphere/quick/breaks.csv").is_file());
}

#[test]
fn a_static_squeeze_to_the_strength_stops_where_the_first_beam_reaches_it() {
    // A hollow sphere 12 mm across between two platens, a rupture law on its beams: the
    // static squeeze stops at the first failure (the most stressed beam at its strength,
    // within the squeeze's 1e-3), breaking nothing; it fails first under a platen, on the
    // inner surface (where a point-loaded shell's bending puts its largest tension).
    let dir = tmp("rupture", "to_strength");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sphere.ron");
    std::fs::write(
        &file,
        r#"(version: 1, name: "to_strength",
    material: Calibrated(young: 4.5e9, poisson: 0.25, density: 2150.0),
    geometry: Packing(domain: HollowSphere(outer_radius: 6e-3, shell: Ratio(0.15)), element: ThroughThickness(2.0), seed: 1, lattice: Delaunay(gap: 0.2)),
    platens: [(point: (0.0, 0.0, 6e-3), normal: (0.0, 0.0, -1.0), stiffness: 2e6, touch: true),
              (point: (0.0, 0.0, -6e-3), normal: (0.0, 0.0, 1.0), stiffness: 2e6, touch: true)],
    rupture: Some((strength: 3.5e9, fracture_energy: 2260.0, snap_back: Brittle)),
    stages: [StaticSqueeze(to_strength: true, increments: 2)])"#,
    )
    .unwrap();
    let out = dir.join("out");
    let o = bin()
        .args(["run", file.to_str().unwrap(), "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let log = read(&out, "run.log");
    let line = log
        .lines()
        .find(|l| l.contains("first failure"))
        .unwrap_or_else(|| panic!("{log}"));
    // "first failure: a beam at (x, y, z) m stands at 0.9999 of the strength"
    let ratio: f64 = line
        .split("stands at ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((ratio - 1.0).abs() <= 1.1e-3, "{line}");
    let at: Vec<f64> = line
        .split('(')
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap()
        .split(", ")
        .map(|c| c.parse().unwrap())
        .collect();
    let r = (at[0] * at[0] + at[1] * at[1] + at[2] * at[2]).sqrt();
    let r_m = 6e-3 * (1.0 - 0.15 / 2.15);
    assert!(
        at[2].abs() > 0.9 * r && r < r_m,
        "first failure at {at:?} (r = {r}, r_m = {r_m})"
    );
    let summary: serde_json::Value = serde_json::from_str(&read(&out, "summary.json")).unwrap();
    assert_eq!(summary["rupture"]["broken"].as_u64(), Some(0), "{summary}");
    assert_eq!(read(&out, "breaks.csv").lines().count(), 1);
}
