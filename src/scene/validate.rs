//! Validation of a parsed scene: every value against its physical range, one validator per
//! section of the scene in the order the file reads, each returning the first problem as
//! (field, message); and the warnings of a valid scene that runs but may not mean what was
//! meant.

use super::schema::{
    CalibrationSpecimen, CrackPathSpec, CrackSpec, Damping, DomainSpec, ElementSize, Geometry, GradingSpec,
    InitialField, Material, Region, RunLength, Scene, Stage,
};
use crate::dem::CrackSpeed;

/// The most increments of a static squeeze: each is a static solve of seconds to minutes.
pub const MAX_STATIC_INCREMENTS: u32 = 10_000;

pub(crate) type Check = Result<(), (String, String)>;

fn positive(field: &str, v: f64) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((field.into(), format!("must be positive and finite, got {v}")))
    }
}

fn check_poisson(field: &str, nu: f64) -> Check {
    if nu > -1.0 && nu < 0.5 {
        Ok(())
    } else {
        Err((field.into(), format!("must lie in (−1, 0.5), got {nu}")))
    }
}

/// A direction: finite and not zero; made unit.
fn unit(field: &str, v: &[f64; 3]) -> Result<glam::DVec3, (String, String)> {
    finite3(field, v)?;
    let d = glam::DVec3::from_array(*v);
    if d.length() == 0.0 {
        return Err((field.into(), "must not be zero".into()));
    }
    Ok(d.normalize())
}

fn finite3(field: &str, v: &[f64; 3]) -> Check {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err((field.into(), format!("must be finite, got {v:?}")))
    }
}

fn check_region(field: &str, r: &Region) -> Check {
    match r {
        Region::All => Ok(()),
        Region::Box { min, max } => {
            finite3(&format!("{field}.min"), min)?;
            finite3(&format!("{field}.max"), max)?;
            if (0..3).all(|k| min[k] <= max[k]) {
                Ok(())
            } else {
                Err((
                    format!("{field}.max"),
                    format!("must be ≥ min in every component, got min {min:?}, max {max:?}"),
                ))
            }
        }
        Region::Sphere { center, radius } => {
            finite3(&format!("{field}.center"), center)?;
            positive(&format!("{field}.radius"), *radius)
        }
        Region::Cylinder { center, radius, .. } => {
            finite3(&format!("{field}.center"), center)?;
            positive(&format!("{field}.radius"), *radius)
        }
        Region::Not(inner) => check_region(field, inner),
        Region::Slab { min, max, .. } => {
            if min.is_finite() && max.is_finite() && min <= max {
                Ok(())
            } else {
                Err((
                    format!("{field}.max"),
                    format!("must be finite and ≥ min, got min {min}, max {max}"),
                ))
            }
        }
    }
}

/// Checks every value against its physical range; returns the first problem as (field, message).
/// One validator per section of the scene, in the order the file reads.
pub fn validate(s: &Scene) -> Check {
    validate_material(s)?;
    validate_geometry(s)?;
    validate_time_step(s)?;
    validate_initial(s)?;
    validate_supports(s)?;
    let crack_stages = validate_loading(s)?;
    if let Some(c) = &s.crack {
        validate_crack(s, c)?;
        // With a rupture law, a crack that no stage runs is a notch: its initial length.
        if crack_stages == 0 && s.rupture.is_none() {
            return Err((
                "crack".into(),
                "no stage runs the crack: add a Crack(Duration(seconds)) stage (or a rupture law, for a notch of the initial length that a free crack runs from)".into(),
            ));
        }
        if crack_stages > 0 {
            validate_crack_after_loading(s)?;
        }
    }
    if let Some(r) = &s.rupture {
        positive("rupture.strength", r.strength)?;
        positive("rupture.fracture_energy", r.fracture_energy)?;
        check_region("rupture.region", &r.region)?;
    }
    validate_record(s)
}

/// Above this time-step safety factor the balance error is no longer small (below).
const SAFETY_WARNING: f64 = 0.5;

/// What a valid scene does that runs but may not mean what was meant, each with its reason.
pub fn warnings(s: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    let safety = s.time_step.safety;
    if safety > SAFETY_WARNING {
        out.push(format!(
            "time_step.safety = {safety}: stable, but the energy balance error grows as the safety squared (on random_box, every mode excited: 0.8 % at 0.3, 2.2 % at 0.5, 9 % at 0.999); the default is 0.3"
        ));
    }
    if s.rupture.is_some() && s.run.is_none() && !s.stages.iter().any(is_dynamic) {
        out.push(
            "rupture: no dynamic stage (Run, Squeeze, Crack, or `run`): the law acts only in dynamic steps, so nothing will break"
                .into(),
        );
    }
    out
}

/// Whether a stage steps in time (where the rupture law acts).
fn is_dynamic(stage: &Stage) -> bool {
    matches!(stage, Stage::Run(_) | Stage::Squeeze { .. } | Stage::Crack(_))
}

/// The material: its moduli, Poisson ratios and density, and that a calibrated one has a
/// packing to calibrate.
fn validate_material(s: &Scene) -> Check {
    match &s.material {
        Material::Beam {
            young,
            poisson,
            radius_ratio,
            density,
        } => {
            positive("material.young", *young)?;
            check_poisson("material.poisson", *poisson)?;
            positive("material.radius_ratio", *radius_ratio)?;
            positive("material.density", *density)?;
        }
        Material::Calibrated {
            young,
            poisson,
            density,
            beam_poisson,
            specimen,
        } => {
            positive("material.young", *young)?;
            check_poisson("material.poisson", *poisson)?;
            positive("material.density", *density)?;
            check_poisson("material.beam_poisson", *beam_poisson)?;
            if !matches!(s.geometry, Geometry::Packing { .. }) {
                return Err((
                    "material".into(),
                    "Calibrated needs a Packing geometry (the calibration is per packing recipe)".into(),
                ));
            }
            if *specimen == CalibrationSpecimen::Wall {
                match wall_through(s) {
                    None => {
                        return Err((
                            "material.specimen".into(),
                            "Wall calibrates against a plate as thick as the scene's wall: it needs a Plate, Disc or HollowSphere domain".into(),
                        ));
                    }
                    Some(n) if n < 1.0 => {
                        return Err((
                            "material.specimen".into(),
                            format!("Wall needs at least one element through the wall; this one has {n:.3}"),
                        ));
                    }
                    Some(_) => {}
                }
            }
        }
    }
    Ok(())
}

/// Elements through the wall of a scene whose packed domain is a wall (a Plate, Disc or
/// HollowSphere: the thickness over a mean diameter), else None.
pub fn wall_through(s: &Scene) -> Option<f64> {
    let Geometry::Packing { domain, element, .. } = &s.geometry else {
        return None;
    };
    if !matches!(
        domain,
        DomainSpec::Plate { .. } | DomainSpec::Disc { .. } | DomainSpec::HollowSphere { .. }
    ) {
        return None;
    }
    Some(match element {
        ElementSize::ThroughThickness(n) => *n,
        ElementSize::MeanRadius(r) => domain.domain().thickness() / (2.0 * r),
    })
}

/// A regular lattice's box and spacing: positive, and a spacing the box holds whole cells of.
fn validate_lattice(size: &[f64; 3], spacing: f64, origin: &[f64; 3]) -> Check {
    positive("geometry.spacing", spacing)?;
    for (k, c) in size.iter().enumerate() {
        positive(&format!("geometry.size[{k}]"), *c)?;
    }
    finite3("geometry.origin", origin)?;
    // The lattice fills whole cells: a cell wider than the body would make a body of
    // its own size, not the one asked for.
    let cells = size.map(|c| (c / spacing).round());
    if cells.contains(&0.0) {
        return Err((
            "geometry.spacing".into(),
            format!(
                "{spacing} m is larger than the body ({:e} × {:e} × {:e} m): it fits {} × {} × {} cells through x, y and z; give a spacing of at most {:e} m",
                size[0],
                size[1],
                size[2],
                cells[0],
                cells[1],
                cells[2],
                2.0 * size.iter().cloned().fold(f64::INFINITY, f64::min)
            ),
        ));
    }
    Ok(())
}

/// The geometry: sizes, the packing's element against its domain, and the scene's size
/// against the memory it may use.
fn validate_geometry(s: &Scene) -> Check {
    match &s.geometry {
        Geometry::Lattice {
            size, spacing, origin, ..
        } => validate_lattice(size, *spacing, origin)?,
        Geometry::Packing {
            domain,
            element,
            dispersion,
            solid_fraction,
            lattice,
            mirror,
            grading,
            ..
        } => {
            use super::schema::{DomainSpec, LatticeRule, Shell};
            match domain {
                DomainSpec::Box { size, origin } => {
                    for (k, c) in size.iter().enumerate() {
                        positive(&format!("geometry.domain.size[{k}]"), *c)?;
                    }
                    finite3("geometry.domain.origin", origin)?;
                }
                DomainSpec::Cylinder { radius, length } => {
                    positive("geometry.domain.radius", *radius)?;
                    positive("geometry.domain.length", *length)?;
                }
                DomainSpec::Disc { radius, thickness } => {
                    positive("geometry.domain.radius", *radius)?;
                    positive("geometry.domain.thickness", *thickness)?;
                }
                DomainSpec::Plate { size, thickness } => {
                    positive("geometry.domain.size[0]", size[0])?;
                    positive("geometry.domain.size[1]", size[1])?;
                    positive("geometry.domain.thickness", *thickness)?;
                }
                DomainSpec::HollowSphere { outer_radius, shell } => {
                    positive("geometry.domain.outer_radius", *outer_radius)?;
                    match shell {
                        Shell::Thickness(e) => {
                            positive("geometry.domain.shell", *e)?;
                            if *e >= *outer_radius {
                                return Err((
                                    "geometry.domain.shell".into(),
                                    format!("thickness {e} must be below the outer radius {outer_radius}"),
                                ));
                            }
                        }
                        Shell::Ratio(rt) => {
                            if !(*rt > 0.0 && *rt < 2.0) {
                                return Err((
                                    "geometry.domain.shell".into(),
                                    format!("Ratio (e / r_m) must lie in (0, 2), got {rt}"),
                                ));
                            }
                        }
                    }
                }
            }
            if let Some(m) = mirror {
                unit("geometry.mirror.normal", &m.normal)?;
                finite3("geometry.mirror.point", &m.point)?;
                if !domain.domain().symmetric_about(&m.mirror()) {
                    return Err((
                        "geometry.mirror".into(),
                        "the plane is no plane of symmetry of the domain (a hollow sphere's: through its centre; a box's: across an axis at its middle; a cylinder's: across its axis at mid-length, or containing it)".into(),
                    ));
                }
            }
            validate_element("geometry.element", element)?;
            if let Some(g) = grading {
                validate_grading(g, element, &domain.domain())?;
            }
            if !(*dispersion >= 0.0 && *dispersion < 1.0) {
                return Err((
                    "geometry.dispersion".into(),
                    format!("must lie in [0, 1), got {dispersion}"),
                ));
            }
            if !(*solid_fraction > 0.0 && *solid_fraction <= 0.7) {
                return Err((
                    "geometry.solid_fraction".into(),
                    format!("must lie in (0, 0.7] (random close packing is about 0.64), got {solid_fraction}"),
                ));
            }
            let (LatticeRule::Delaunay { gap } | LatticeRule::Neighbour { gap }) = lattice;
            if !(gap.is_finite() && *gap >= 0.0) {
                return Err(("geometry.lattice.gap".into(), format!("must be ≥ 0, got {gap}")));
            }
        }
        Geometry::ElementFile {
            path,
            volume,
            neighbour_gap,
        } => {
            if path.is_empty() {
                return Err(("geometry.path".into(), "must name a file".into()));
            }
            if let Some(v) = volume {
                positive("geometry.volume", *v)?;
            }
            if !(neighbour_gap.is_finite() && *neighbour_gap >= 0.0) {
                return Err((
                    "geometry.neighbour_gap".into(),
                    format!("must be ≥ 0, got {neighbour_gap}"),
                ));
            }
        }
    }
    super::size::check_size(s)
}

/// A packing's element size.
fn validate_element(field: &str, element: &ElementSize) -> Check {
    match element {
        ElementSize::MeanRadius(r) => positive(field, *r),
        ElementSize::ThroughThickness(n) if !(n.is_finite() && *n >= 1.0) => {
            Err((field.into(), format!("ThroughThickness must be at least 1, got {n}")))
        }
        ElementSize::ThroughThickness(_) => Ok(()),
    }
}

/// A graded packing's band: its plane, widths and element (finer than the rest: a band of
/// coarser elements is no refinement, and the packing's tolerance is set by the finer size).
fn validate_grading(g: &GradingSpec, element: &ElementSize, domain: &crate::geometry::Domain) -> Check {
    let GradingSpec::Band {
        normal,
        point,
        half_width,
        transition,
        element: fine,
    } = g;
    unit("geometry.grading.normal", normal)?;
    finite3("geometry.grading.point", point)?;
    positive("geometry.grading.half_width", *half_width)?;
    if !(transition.is_finite() && *transition >= 0.0) {
        return Err((
            "geometry.grading.transition".into(),
            format!("must be ≥ 0, got {transition}"),
        ));
    }
    validate_element("geometry.grading.element", fine)?;
    let (rf, rc) = (
        fine.mean_radius(domain.thickness()),
        element.mean_radius(domain.thickness()),
    );
    if rf >= rc {
        return Err((
            "geometry.grading.element".into(),
            format!("the band's mean radius ({rf:.4e} m) must be below the rest's ({rc:.4e} m): a band refines"),
        ));
    }
    Ok(())
}

/// The time step's safety factor.
fn validate_time_step(s: &Scene) -> Check {
    let safety = s.time_step.safety;
    if !(safety > 0.0 && safety < 1.0) {
        return Err((
            "time_step.safety".into(),
            format!("must lie in (0, 1) (dt = safety · Δt_c; 1 or more is unstable), got {safety}"),
        ));
    }
    Ok(())
}

/// The initial velocity fields.
fn validate_initial(s: &Scene) -> Check {
    for (n, f) in s.initial.iter().enumerate() {
        let field = format!("initial[{n}]");
        match f {
            InitialField::Uniform { region, velocity } => {
                check_region(&format!("{field}.region"), region)?;
                finite3(&format!("{field}.velocity"), velocity)?;
            }
            InitialField::Random { region, amplitude, .. } => {
                check_region(&format!("{field}.region"), region)?;
                if !(amplitude.is_finite() && *amplitude >= 0.0) {
                    return Err((format!("{field}.amplitude"), format!("must be ≥ 0, got {amplitude}")));
                }
            }
            InitialField::Sine {
                region,
                direction,
                amplitude,
                wavelength,
                phase,
                ..
            } => {
                check_region(&format!("{field}.region"), region)?;
                finite3(&format!("{field}.direction"), direction)?;
                if direction.iter().all(|c| *c == 0.0) {
                    return Err((format!("{field}.direction"), "must not be zero".into()));
                }
                if !amplitude.is_finite() || !phase.is_finite() {
                    return Err((format!("{field}.amplitude"), "must be finite".into()));
                }
                positive(&format!("{field}.wavelength"), *wavelength)?;
            }
            InitialField::Spin { region, center, omega } => {
                check_region(&format!("{field}.region"), region)?;
                finite3(&format!("{field}.center"), center)?;
                finite3(&format!("{field}.omega"), omega)?;
            }
        }
    }
    Ok(())
}

/// Groups, platens and damping.
fn validate_supports(s: &Scene) -> Check {
    for (n, g) in s.groups.iter().enumerate() {
        check_region(&format!("groups[{n}].region"), &g.region)?;
        if let super::schema::GroupMotion::Velocity(v) = &g.motion {
            finite3(&format!("groups[{n}].motion"), v)?;
        }
    }
    for (n, p) in s.platens.iter().enumerate() {
        finite3(&format!("platens[{n}].point"), &p.point)?;
        finite3(&format!("platens[{n}].normal"), &p.normal)?;
        finite3(&format!("platens[{n}].velocity"), &p.velocity)?;
        if p.normal.iter().all(|c| *c == 0.0) {
            return Err((format!("platens[{n}].normal"), "must not be zero".into()));
        }
        positive(&format!("platens[{n}].stiffness"), p.stiffness)?;
    }
    if let Some(Damping::Viscous { rate }) = &s.damping
        && !(rate.is_finite() && *rate >= 0.0)
    {
        return Err(("damping.rate".into(), format!("must be ≥ 0, got {rate}")));
    }
    Ok(())
}

/// The loading programme (`run` or `stages`); returns how many Crack stages it has.
fn validate_loading(s: &Scene) -> Result<usize, (String, String)> {
    let check_length = |field: &str, r: &RunLength| -> Check {
        match *r {
            RunLength::Steps(0) => Err((field.into(), "Steps must be at least 1".into())),
            RunLength::Duration(t) => positive(field, t),
            RunLength::Steps(_) => Ok(()),
        }
    };
    match (&s.run, s.stages.is_empty()) {
        (None, true) => {
            return Err((
                "run".into(),
                "missing: give run: Steps(n) or Duration(seconds), or a list of stages".into(),
            ));
        }
        (Some(_), false) => {
            return Err((
                "run".into(),
                "give either run or stages, not both (a Run(..) stage does what run does)".into(),
            ));
        }
        (Some(r), true) => check_length("run", r)?,
        (None, false) => {}
    }
    let mut crack_stages = 0;
    for (n, st) in s.stages.iter().enumerate() {
        let field = format!("stages[{n}]");
        match st {
            Stage::Stretch { strain, about, .. } => {
                if !(strain.is_finite() && strain.abs() < 0.1) {
                    return Err((
                        format!("{field}.strain"),
                        format!("must be finite and below 0.1 in size (small strain), got {strain}"),
                    ));
                }
                if !about.is_finite() {
                    return Err((format!("{field}.about"), "must be finite".into()));
                }
            }
            Stage::Squeeze { advance, speed } => {
                if s.platens.is_empty() {
                    return Err((field, "Squeeze needs platens".into()));
                }
                positive(&format!("{field}.advance"), *advance)?;
                positive(&format!("{field}.speed"), *speed)?;
            }
            Stage::KField { k, .. } => {
                positive(&format!("{field}.k"), *k)?;
                match &s.crack {
                    Some(CrackSpec {
                        path: CrackPathSpec::Plane { .. },
                        ..
                    }) => {}
                    _ => {
                        return Err((
                            field,
                            "KField needs a crack with a Plane path: the field is placed around its tip".into(),
                        ));
                    }
                }
            }
            Stage::StaticSqueeze {
                advance,
                force,
                work,
                to_strength,
                increments,
                tolerance,
            } => validate_static_squeeze(
                s,
                &field,
                *advance,
                (*force, *work, *to_strength),
                *increments,
                *tolerance,
            )?,
            Stage::Equilibrium { tolerance } => {
                if !(*tolerance > 0.0 && *tolerance < 1.0) {
                    return Err((
                        format!("{field}.tolerance"),
                        format!("must lie in (0, 1), got {tolerance}"),
                    ));
                }
            }
            Stage::Run(r) => check_length(&field, r)?,
            Stage::Crack(r) => {
                crack_stages += 1;
                check_length(&field, r)?;
                if s.crack.is_none() {
                    return Err((
                        field,
                        "a Crack stage needs a crack: add crack: Some((path: .., speed: ..))".into(),
                    ));
                }
            }
        }
    }
    if crack_stages > 1 {
        return Err(("stages".into(), "at most one Crack stage".into()));
    }
    Ok(crack_stages)
}

/// A `StaticSqueeze` stage at `field`: platens to move, one target (an advance, a force, a
/// work, or the strength, which needs a rupture law), a bounded number of steps and a
/// tolerance in (0, 1).
fn validate_static_squeeze(
    s: &Scene,
    field: &str,
    advance: f64,
    (force, work, to_strength): (Option<f64>, Option<f64>, bool),
    increments: u32,
    tolerance: f64,
) -> Check {
    if s.platens.is_empty() {
        return Err((field.into(), "StaticSqueeze needs platens".into()));
    }
    let targets: Vec<&str> = [
        (force.is_some(), "force"),
        (work.is_some(), "work"),
        (to_strength, "to_strength"),
    ]
    .into_iter()
    .filter_map(|(given, name)| given.then_some(name))
    .collect();
    match targets[..] {
        [] => positive(&format!("{field}.advance"), advance)?,
        [what] => {
            if let Some(target) = force.or(work) {
                positive(&format!("{field}.{what}"), target)?;
            }
            if to_strength && s.rupture.is_none() {
                return Err((
                    format!("{field}.to_strength"),
                    "a squeeze to the strength needs a rupture law: add rupture: Some((strength: .., fracture_energy: ..))".into(),
                ));
            }
            if advance != 0.0 {
                return Err((
                    format!("{field}.advance"),
                    format!("give either advance or {what}, not both: with {what} the advance is what reaches it"),
                ));
            }
        }
        [.., last] => {
            return Err((
                format!("{field}.{last}"),
                format!("give one of force, work and to_strength, not {}", targets.join(" and ")),
            ));
        }
    }
    if !(1..=MAX_STATIC_INCREMENTS).contains(&increments) {
        return Err((
            format!("{field}.increments"),
            format!("must lie in 1..={MAX_STATIC_INCREMENTS} (each is a static solve), got {increments}"),
        ));
    }
    if !(tolerance > 0.0 && tolerance < 1.0) {
        return Err((
            format!("{field}.tolerance"),
            format!("must lie in (0, 1), got {tolerance}"),
        ));
    }
    Ok(())
}

/// A Crack stage needs something before it that strains the body.
fn validate_crack_after_loading(s: &Scene) -> Check {
    if let Some(n) = s.stages.iter().position(|st| matches!(st, Stage::Crack(_))) {
        let loaded_before = s.stages[..n].iter().any(|st| {
            matches!(
                st,
                Stage::Stretch { .. } | Stage::Squeeze { .. } | Stage::StaticSqueeze { .. } | Stage::KField { .. }
            )
        });
        let driven = s
            .groups
            .iter()
            .any(|g| matches!(g.motion, super::schema::GroupMotion::Velocity(_)))
            || s.platens.iter().any(|p| p.velocity.iter().any(|v| *v != 0.0));
        if !loaded_before && !driven && s.initial.is_empty() {
            return Err((
                format!("stages[{n}]"),
                "the Crack stage comes before any loading: nothing strains the body (no Stretch, Squeeze, StaticSqueeze or KField stage before it, no initial velocities, no driven group or moving platen), so the crack would release nothing (G_ID = G_I0 = 0)".into(),
            ));
        }
    }
    Ok(())
}

/// What is recorded.
fn validate_record(s: &Scene) -> Check {
    if s.record.every == 0 {
        return Err(("record.every".into(), "must be at least 1".into()));
    }
    if s.record.vtk_every == Some(0) {
        return Err(("record.vtk_every".into(), "must be at least 1".into()));
    }
    match s.record.checkpoint {
        super::schema::CheckpointEvery::Steps(0) => {
            return Err(("record.checkpoint".into(), "Steps(n) needs n ≥ 1".into()));
        }
        super::schema::CheckpointEvery::Minutes(m) if !(m > 0.0 && m.is_finite()) => {
            return Err((
                "record.checkpoint".into(),
                format!("Minutes(m) needs a positive, finite m, got {m}"),
            ));
        }
        _ => {}
    }
    Ok(())
}

fn validate_crack(s: &Scene, c: &CrackSpec) -> Check {
    let sphere = matches!(
        &s.geometry,
        Geometry::Packing {
            domain: super::schema::DomainSpec::HollowSphere { .. },
            ..
        }
    );
    match &c.path {
        CrackPathSpec::Plane {
            start,
            normal,
            direction,
        } => {
            finite3("crack.path.start", start)?;
            let n = unit("crack.path.normal", normal)?;
            let d = unit("crack.path.direction", direction)?;
            if n.dot(d).abs() > 0.99 {
                return Err((
                    "crack.path.direction".into(),
                    "must lie in the crack plane, not along its normal".into(),
                ));
            }
        }
        CrackPathSpec::Meridian { axis, normal } => {
            if !sphere {
                return Err(("crack.path".into(), "Meridian needs a HollowSphere packing".into()));
            }
            let a = unit("crack.path.axis", axis)?;
            let n = unit("crack.path.normal", normal)?;
            if a.dot(n).abs() > 1e-6 {
                return Err((
                    "crack.path.normal".into(),
                    "must be perpendicular to the axis (the meridian plane contains the axis)".into(),
                ));
            }
        }
    }
    c.speed.check().map_err(|m| ("crack.speed".to_string(), m))?;
    if matches!(c.speed, CrackSpeed::Fraction(_)) && !matches!(s.geometry, Geometry::Packing { .. }) {
        return Err((
            "crack.speed".into(),
            "Fraction of c_R needs the lattice's wave speeds, known for Packing geometries only; give MetresPerSecond(v) instead".into(),
        ));
    }
    if !(c.initial_length.is_finite() && c.initial_length >= 0.0) {
        return Err((
            "crack.initial_length".into(),
            format!("must be ≥ 0, got {}", c.initial_length),
        ));
    }
    if let Some(d) = c.release_length
        && !(d.is_finite() && d >= 0.0)
    {
        return Err(("crack.release_length".into(), format!("must be ≥ 0, got {d}")));
    }
    positive("crack.exponent", c.exponent)?;
    if let Some(e) = c.thickness {
        positive("crack.thickness", e)?;
    } else if !matches!(s.geometry, Geometry::Packing { .. }) {
        return Err((
            "crack.thickness".into(),
            "needed: the crack area is thickness × length, and only packed domains have a known thickness".into(),
        ));
    }
    if let Some([a1, a2]) = c.window
        && !(a1.is_finite() && a2.is_finite() && a1 >= 0.0 && a2 > a1)
    {
        return Err((
            "crack.window".into(),
            format!("must be two crack lengths a1 < a2, both ≥ 0 [m], got ({a1}, {a2})"),
        ));
    }
    if !(c.static_tolerance > 0.0 && c.static_tolerance < 1.0) {
        return Err((
            "crack.static_tolerance".into(),
            format!("must lie in (0, 1), got {}", c.static_tolerance),
        ));
    }
    if c.static_increments > 1000 {
        return Err((
            "crack.static_increments".into(),
            format!("at most 1000, got {}", c.static_increments),
        ));
    }
    if !(c.platen_speed.is_finite() && (0.0..=MAX_PLATEN_SPEED).contains(&c.platen_speed)) {
        return Err((
            "crack.platen_speed".into(),
            format!(
                "must lie in [0, {MAX_PLATEN_SPEED}] m/s (platens that advance at a compression test's speed; faster is an impact), got {}",
                c.platen_speed
            ),
        ));
    }
    if c.platen_speed > 0.0 && s.platens.is_empty() {
        return Err(("crack.platen_speed".into(), "needs platens to move".into()));
    }
    Ok(())
}

/// The fastest platens a crack stage may drive [m/s]: the dynamic tests ran at 1.3–1.5 m/s.
const MAX_PLATEN_SPEED: f64 = 100.0;
