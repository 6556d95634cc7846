//! Scene → `World`: elements from the geometry source, beams by the neighbour rule, masses
//! scaled to the material density, groups and initial velocities.

use super::load::{LoadedScene, SceneError};
use super::schema::{CrackPathSpec, CrackSpec, FrontsSpec, RayleighVariant, Speed, Stage};
use super::schema::{
    DomainSpec, ElementSize, Geometry, GroupMotion, InitialField, LatticeRule, Material, Region, RunLength, Scene,
    Shell,
};
use crate::dem::{
    Action, BeamMaterial, BeamSet, Crack, CrackPath, ElementSet, Fronts, Motion, Platen, Program, ViscousDamping, World,
};
use crate::geometry::{
    Arrangement, BeamRule, Domain, PackingParams, beam_pairs, neighbour_pairs, pack, regular_lattice, shell_thickness,
};
use crate::material::calibration::{Calibrated, Recipe, cache_dir, cached_table, invert};
use crate::material::{WaveSpeeds, wave_speeds};
use crate::math::sphere_volume;
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Gap of the neighbour rule for regular lattices (touching spheres) [-].
const LATTICE_GAP: f64 = 0.05;

/// A scene made ready to run.
#[derive(Clone, Debug)]
pub struct Built {
    /// the simulated system
    pub world: World,
    /// steps the scene asks for
    pub steps: u64,
    /// record energies every this many steps
    pub record_every: u64,
    /// write a VTK state every this many steps
    pub vtk_every: Option<u64>,
    /// how often a headless run writes its checkpoint
    pub checkpoint: super::schema::CheckpointEvery,
    /// scene name
    pub name: String,
    /// the calibration, for a `Calibrated` material (or the measured lattice moduli of a
    /// `Beam` material in a crack scene)
    pub calibration: Option<MaterialReport>,
    /// the loading programme
    pub program: Program,
    /// what the scene does that runs but may not mean what was meant (see `load::warnings`)
    pub warnings: Vec<String>,
    /// the crack's reference speeds and analysis settings
    pub fracture: Option<FractureSetup>,
}

/// The most time steps a run may ask for (1e12: years at the step rates of this project).
pub const MAX_STEPS: u64 = 1_000_000_000_000;

/// What the fracture analysis of a crack scene needs besides the run.
#[derive(Clone, Debug, PartialEq)]
pub struct FractureSetup {
    /// the Rayleigh speed the crack speed refers to [m/s] (None: not known, the speed was given in m/s)
    pub c_r: Option<f64>,
    /// "plane_stress" or "3d"
    pub c_r_variant: &'static str,
    /// the plane-strain Poisson ratio of Freund's g(v) for that variant (the lattice's ν in
    /// 3d, ν/(1 + ν) in plane stress), if the material is known [-]
    pub freund_nu: Option<f64>,
    /// front speed [m/s]
    pub speed: f64,
    /// averaging window [a1, a2] per front [m], None for the default
    pub window: Option<[f64; 2]>,
    /// increments of the quasi-static growth
    pub static_increments: u32,
    /// static tolerance [-]
    pub static_tolerance: f64,
    /// how the loading is held during the quasi-static growth
    pub loading: crate::fracture::GrowthLoading,
}

impl FractureSetup {
    /// The settings of the fracture analysis of a run of this scene, with `increments`
    /// increments of the quasi-static growth (0: no G_I0).
    pub fn analysis_settings(&self, increments: u32) -> crate::fracture::AnalysisSettings {
        crate::fracture::AnalysisSettings {
            c_r: self.c_r,
            c_r_variant: self.c_r_variant.to_string(),
            freund_nu: self.freund_nu,
            window: self.window,
            increments,
            tolerance: self.static_tolerance,
            loading: self.loading.clone(),
        }
    }
}

/// The calibrated material of a run: beam parameters, the lattice's E and ν, wave speeds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MaterialReport {
    /// the inversion result
    #[serde(flatten)]
    pub calibrated: Calibrated,
    /// wave speeds from the lattice's E, ν and ρ [m/s]
    pub wave_speeds: WaveSpeeds,
}

/// The packing recipe a calibration is keyed by, for a scene with a `Packing` geometry.
pub fn packing_recipe(s: &Scene, beam_poisson: f64) -> Option<Recipe> {
    let Geometry::Packing {
        dispersion,
        solid_fraction,
        lattice,
        ..
    } = &s.geometry
    else {
        return None;
    };
    let (delaunay, gap) = match lattice {
        LatticeRule::Delaunay { gap } => (true, *gap),
        LatticeRule::Neighbour { gap } => (false, *gap),
    };
    Some(Recipe {
        dispersion: *dispersion,
        solid_fraction: *solid_fraction,
        delaunay,
        gap,
        beam_poisson,
    })
}

/// The beam material a scene asks for: given, or calibrated (cached per packing recipe).
pub fn beam_material(loaded: &LoadedScene) -> Result<(BeamMaterial, Option<MaterialReport>), SceneError> {
    let s = &loaded.scene;
    match &s.material {
        Material::Beam {
            young,
            poisson,
            radius_ratio,
            density,
        } => {
            let m = BeamMaterial {
                young: *young,
                poisson: *poisson,
                radius_ratio: *radius_ratio,
            };
            // A crack scene needs the lattice's wave speeds: measure E and ν by tension tests.
            let report = match (s.crack.is_some(), packing_recipe(s, *poisson)) {
                (true, Some(recipe)) => Some(measured_material(&recipe, &m, *density)),
                _ => None,
            };
            Ok((m, report))
        }
        Material::Calibrated {
            young,
            poisson,
            density,
            beam_poisson,
        } => {
            let recipe = packing_recipe(s, *beam_poisson).expect("validated: Calibrated needs a Packing");
            let (table, _) = cached_table(&recipe, &|done, all| {
                if done == 1 {
                    tracing::info!(
                        target: "shellcrack::progress",
                        "calibrating the packing recipe {} ({all} tension tests; cached in {})",
                        recipe.key(),
                        cache_dir().display()
                    );
                }
            })
            .map_err(|source| SceneError::Io {
                file: cache_dir(),
                source,
            })?;
            let c = invert(&table, *young, *poisson);
            let wave_speeds = wave_speeds(c.young, c.poisson, *density);
            Ok((
                BeamMaterial {
                    young: c.beam_young,
                    poisson: *beam_poisson,
                    radius_ratio: c.radius_ratio,
                },
                Some(MaterialReport {
                    calibrated: c,
                    wave_speeds,
                }),
            ))
        }
    }
}

/// Seeds of the tension tests that measure a `Beam` material's lattice moduli.
const MEASURE_SEEDS: u64 = 2;

/// The lattice's E and ν for beam parameters `m` on `recipe` (tension tests on two seeds,
/// about a second), and the wave speeds at density `rho` [kg/m³].
pub fn measured_material(recipe: &Recipe, m: &BeamMaterial, rho: f64) -> MaterialReport {
    let tests: Vec<_> = (1..=MEASURE_SEEDS)
        .map(|seed| {
            crate::material::calibration::tension_test(
                recipe,
                m.radius_ratio,
                crate::material::calibration::DEFAULT_CELLS,
                seed,
            )
        })
        .collect();
    let n = tests.len() as f64;
    let young = m.young * tests.iter().map(|t| t.young_ratio).sum::<f64>() / n;
    let poisson = tests.iter().map(|t| t.poisson).sum::<f64>() / n;
    let calibrated = Calibrated {
        beam_young: m.young,
        radius_ratio: m.radius_ratio,
        young,
        poisson,
        poisson_reached: true,
    };
    MaterialReport {
        calibrated,
        wave_speeds: wave_speeds(young, poisson, rho),
    }
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

/// True when the point `x` [m] lies in the region.
pub fn region_contains(r: &Region, x: DVec3) -> bool {
    match r {
        Region::All => true,
        Region::Box { min, max } => x.cmpge(v3(*min)).all() && x.cmple(v3(*max)).all(),
        Region::Sphere { center, radius } => (x - v3(*center)).length() <= *radius,
        Region::Slab { axis, min, max } => (*min..=*max).contains(&x[axis.index()]),
        Region::Cylinder { axis, center, radius } => {
            let mut d = x - v3(*center);
            d[axis.index()] = 0.0;
            d.length() <= *radius
        }
        Region::Not(inner) => !region_contains(inner, x),
    }
}

/// Reads an element list: one `x y z radius` line each [m]; blank lines and `#` comments skipped.
pub fn read_element_file(path: &std::path::Path) -> Result<Arrangement, SceneError> {
    let io = |source| SceneError::Io {
        file: path.to_path_buf(),
        source,
    };
    let data = |message: String| SceneError::Data {
        file: path.to_path_buf(),
        line: None,
        message,
    };
    // A device or a pipe (/dev/zero) would be read forever; a file's size bounds its elements.
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(data("not a regular file: an element list is a text file".into()));
    }
    crate::memory::check(&format!("reading its {} bytes", meta.len()), meta.len() as f64)
        .map_err(|e| data(e.to_string()))?;
    let text = std::fs::read_to_string(path).map_err(io)?;
    let lines = text
        .lines()
        .filter(|l| !l.split('#').next().unwrap_or("").trim().is_empty())
        .count();
    crate::memory::check_elements(lines as f64).map_err(|e| data(format!("its {e}")))?;
    let mut a = Arrangement::default();
    for (n, line) in text.lines().enumerate() {
        let data = line.split('#').next().unwrap_or("").trim();
        if data.is_empty() {
            continue;
        }
        let err = |m: String| SceneError::Data {
            file: path.to_path_buf(),
            line: Some(n + 1),
            message: m,
        };
        let nums: Result<Vec<f64>, _> = data
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .map(str::parse::<f64>)
            .collect();
        let nums = nums.map_err(|e| err(format!("not a number: {e}")))?;
        if nums.len() != 4 {
            return Err(err(format!(
                "expected 4 numbers (x y z radius, in m), got {}",
                nums.len()
            )));
        }
        if nums.iter().any(|v| !v.is_finite()) {
            return Err(err("values must be finite".into()));
        }
        if nums[3] <= 0.0 {
            return Err(err(format!("radius must be positive, got {}", nums[3])));
        }
        a.centres.push(DVec3::new(nums[0], nums[1], nums[2]));
        a.radii.push(nums[3]);
    }
    if a.centres.is_empty() {
        return Err(SceneError::Data {
            file: path.to_path_buf(),
            line: None,
            message: "no elements".into(),
        });
    }
    Ok(a)
}

/// The geometry of a scene: elements, beam pairs, and how they were made.
#[derive(Clone, Debug)]
pub struct GeometryBuilt {
    /// element centres and radii, and the domain volume
    pub arrangement: Arrangement,
    /// beam pairs `(i, j)`, `i < j`
    pub pairs: Vec<(usize, usize)>,
    /// the packed domain (packings only)
    pub domain: Option<Domain>,
    /// whether masses are scaled to ρ·V_domain
    pub scale_mass: bool,
    /// wall time of the packing [s]
    pub packing_s: f64,
    /// wall time of the beam lattice [s]
    pub lattice_s: f64,
    /// packing iterations
    pub packing_iterations: usize,
    /// largest mutual overlap over the mean radius [-]
    pub max_overlap: f64,
}

/// The domain a packing spec describes.
pub fn domain_of(spec: &DomainSpec) -> Domain {
    match spec {
        DomainSpec::Box { size, origin } => Domain::Box {
            lo: v3(*origin),
            hi: v3(*origin) + v3(*size),
        },
        DomainSpec::Cylinder { radius, length } => Domain::Cylinder {
            radius: *radius,
            length: *length,
        },
        DomainSpec::Disc { radius, thickness } => Domain::Cylinder {
            radius: *radius,
            length: *thickness,
        },
        DomainSpec::Plate { size, thickness } => Domain::Box {
            lo: DVec3::ZERO,
            hi: DVec3::new(size[0], size[1], *thickness),
        },
        DomainSpec::HollowSphere { outer_radius, shell } => {
            let e = match shell {
                Shell::Thickness(e) => *e,
                Shell::Ratio(rt) => shell_thickness(*outer_radius, *rt),
            };
            Domain::HollowSphere {
                inner: outer_radius - e,
                outer: *outer_radius,
            }
        }
    }
}

/// Builds the elements and beam pairs of a scene; `progress` gets the packing's progress (0–1).
pub fn build_geometry(loaded: &LoadedScene, progress: &dyn Fn(f64)) -> Result<GeometryBuilt, SceneError> {
    let s: &Scene = &loaded.scene;
    let data_err = |m: String| SceneError::Data {
        file: loaded.file.clone(),
        line: None,
        message: format!("geometry: {m}"),
    };
    let plain = |arr: Arrangement, gap: f64, scale_mass: bool| -> Result<GeometryBuilt, SceneError> {
        let t = std::time::Instant::now();
        let pairs = neighbour_pairs(&arr.centres, &arr.radii, gap).map_err(|e| data_err(e.to_string()))?;
        Ok(GeometryBuilt {
            arrangement: arr,
            pairs,
            domain: None,
            scale_mass,
            packing_s: 0.0,
            lattice_s: t.elapsed().as_secs_f64(),
            packing_iterations: 0,
            max_overlap: 0.0,
        })
    };
    match &s.geometry {
        Geometry::Lattice {
            kind,
            size,
            spacing,
            origin,
        } => plain(
            regular_lattice(*kind, v3(*origin), v3(*size), *spacing),
            LATTICE_GAP,
            true,
        ),
        Geometry::ElementFile {
            path,
            volume,
            neighbour_gap,
        } => {
            let mut arr = read_element_file(&loaded.resolve(path))?;
            arr.domain_volume = volume.unwrap_or(0.0);
            plain(arr, *neighbour_gap, volume.is_some())
        }
        Geometry::Packing {
            domain,
            element,
            dispersion,
            seed,
            solid_fraction,
            lattice,
        } => {
            let domain = domain_of(domain);
            let mean_radius = match element {
                ElementSize::MeanRadius(r) => *r,
                ElementSize::ThroughThickness(n) => domain.thickness() / (2.0 * n),
            };
            let params = PackingParams {
                dispersion: *dispersion,
                seed: *seed,
                target_fraction: *solid_fraction,
                ..PackingParams::new(mean_radius)
            };
            let t = std::time::Instant::now();
            let p = pack(&domain, &params, progress);
            let packing_s = t.elapsed().as_secs_f64();
            let t = std::time::Instant::now();
            let rule = match lattice {
                LatticeRule::Delaunay { gap } => BeamRule::Delaunay { gap: *gap },
                LatticeRule::Neighbour { gap } => BeamRule::Neighbour { gap: *gap },
            };
            let pairs = beam_pairs(&p.centres, &p.radii, rule, Some(&domain)).map_err(|e| data_err(e.to_string()))?;
            let lattice_s = t.elapsed().as_secs_f64();
            let arrangement = Arrangement {
                centres: p.centres,
                radii: p.radii,
                domain_volume: domain.volume(),
            };
            Ok(GeometryBuilt {
                arrangement,
                pairs,
                domain: Some(domain),
                scale_mass: true,
                packing_s,
                lattice_s,
                packing_iterations: p.iterations,
                max_overlap: p.max_overlap,
            })
        }
    }
}

/// Builds the world a scene describes.
pub fn build_scene(loaded: &LoadedScene) -> Result<Built, SceneError> {
    build_scene_with(loaded, &|_| {})
}

/// Builds the world a scene describes, reporting the packing's progress (0–1).
pub fn build_scene_with(loaded: &LoadedScene, progress: &dyn Fn(f64)) -> Result<Built, SceneError> {
    let s: &Scene = &loaded.scene;
    let g = build_geometry(loaded, progress)?;
    let mut warnings = loaded.warnings.clone();
    warnings.extend(packing_warning(&g));
    let density_volume = g.scale_mass.then_some(g.arrangement.domain_volume);
    let (arr, pairs) = (&g.arrangement, &g.pairs);
    let mean_radius = arr.radii.iter().sum::<f64>() / arr.radii.len().max(1) as f64;
    let solid: f64 = arr.radii.iter().map(|r| sphere_volume(*r)).sum();
    let scale = density_volume.map_or(1.0, |v| v / solid);
    let mut elements = ElementSet::from_spheres(&arr.centres, &arr.radii, s.material.density() * scale);
    let (mat, calibration) = beam_material(loaded)?;
    let beams = BeamSet::from_pairs(&elements, pairs, &mat);
    apply_initial(&s.initial, &mut elements);
    for g in &s.groups {
        let motion = match g.motion {
            GroupMotion::Fixed => Motion::Fixed,
            GroupMotion::Velocity(v) => Motion::Prescribed(v3(v)),
            GroupMotion::Planar(axis) => Motion::Slide {
                axis: axis.index() as u8,
                velocity: 0.0,
            },
        };
        for k in 0..elements.len() {
            if region_contains(&g.region, elements.position[k]) {
                elements.motion[k] = motion;
            }
        }
    }
    let mut world = World::new(elements, beams, s.time_step.safety);
    world.statics.solver = s.static_solver;
    if !s.platens.is_empty() {
        world.set_platens(
            s.platens
                .iter()
                .map(|p| {
                    let normal = v3(p.normal).normalize();
                    let mut origin = v3(p.point);
                    if p.touch {
                        // The plane through the element surface point furthest against the normal.
                        let e = &world.elements;
                        let lowest = (0..e.len())
                            .map(|k| (e.position[k] - origin).dot(normal) - e.radius[k])
                            .fold(f64::INFINITY, f64::min);
                        origin += lowest * normal;
                    }
                    Platen {
                        origin,
                        normal,
                        velocity: v3(p.velocity),
                        stiffness: p.stiffness,
                        start: origin,
                    }
                })
                .collect(),
        );
    }
    world.damping = s.damping.as_ref().map(|d| match d {
        super::schema::Damping::Viscous { rate } => ViscousDamping { rate: *rate },
    });
    if !world.dt.is_finite() {
        return Err(loaded.invalid(
            "geometry",
            "the lattice has no beams, so there is no time scale: bring elements closer or raise neighbour_gap".into(),
        ));
    }
    let mut fracture = match &s.crack {
        Some(c) => Some(install_crack(
            loaded,
            c,
            &mut world,
            g.domain.as_ref(),
            mean_radius,
            calibration.as_ref(),
        )?),
        None => None,
    };
    let dt = world.dt;
    let steps_of = |r: &RunLength, field: &str| -> Result<u64, SceneError> {
        let n = match *r {
            RunLength::Steps(n) => n as f64,
            RunLength::Duration(t) => (t / dt).ceil().max(1.0),
        };
        if n > MAX_STEPS as f64 {
            return Err(loaded.invalid(
                field,
                format!("{n:.3e} steps of {dt:.3e} s: more than {MAX_STEPS:.0e}, which would run for years"),
            ));
        }
        Ok(n as u64)
    };
    let actions: Vec<Action> = match &s.run {
        Some(r) => vec![Action::Run {
            steps: steps_of(r, "run")?,
        }],
        None => s
            .stages
            .iter()
            .map(|st| {
                Ok(match st {
                    Stage::Stretch { axis, strain, about } => Action::Stretch {
                        axis: axis.index(),
                        strain: *strain,
                        about: *about,
                    },
                    Stage::Squeeze { advance, speed } => {
                        let steps = (advance / speed / world.dt).ceil().max(1.0) as u64;
                        // The speed that gives the advance in a whole number of steps.
                        Action::Squeeze {
                            steps,
                            speed: advance / (steps as f64 * world.dt),
                        }
                    }
                    Stage::KField { k, follow_tip } => {
                        let (action, field) = k_field(loaded, &world, calibration.as_ref(), *k)?;
                        if let Some(f) = fracture.as_mut()
                            && *follow_tip
                        {
                            f.loading = crate::fracture::GrowthLoading::FollowTip(field);
                        }
                        action
                    }
                    Stage::StaticSqueeze {
                        advance,
                        increments,
                        tolerance,
                    } => Action::StaticSqueeze {
                        advance: *advance,
                        increments: *increments,
                        tolerance: *tolerance,
                    },
                    Stage::Equilibrium { tolerance } => Action::Equilibrium { tolerance: *tolerance },
                    Stage::Run(r) => Action::Run {
                        steps: steps_of(r, "stages")?,
                    },
                    Stage::Crack(r) => Action::Crack {
                        steps: steps_of(r, "stages")?,
                    },
                })
            })
            .collect::<Result<_, SceneError>>()?,
    };
    let program = Program::new(actions, world.damping);
    let steps = program.total_steps();
    if let (Some(f), Some(c), Some(w)) = (&fracture, &world.crack, s.crack.as_ref().and_then(|c| c.window)) {
        // Where the fronts will be when the crack stages end: a window past it would be
        // clamped to nothing and give no G_ID.
        let crack_steps: u64 = program
            .actions
            .iter()
            .map(|a| match a {
                Action::Crack { steps } => *steps,
                _ => 0,
            })
            .sum();
        let end = (c.initial_length + f.speed * world.dt * crack_steps as f64).min(c.path_length());
        if w[0] >= end {
            return Err(loaded.invalid("crack.window", format!(
                    "it starts at {:.4e} m, but the fronts end at {end:.4e} m (a_0 + v t, or the path's end): lengthen the crack stage or move the window",
                    w[0]
                ),
            ));
        }
    }
    Ok(Built {
        world,
        steps,
        record_every: s.record.every,
        vtk_every: s.record.vtk_every,
        checkpoint: s.record.checkpoint,
        name: s.name.clone(),
        calibration,
        program,
        fracture,
        warnings,
    })
}

/// Williams' mode-I field of stress intensity `k` [Pa·√m] around the tip of the world's crack
/// (a plane path at its initial length), with the lattice's E and ν, in plane strain or
/// plane stress as the crack's `rayleigh` variant says, and the displacement of every element
/// by it.
fn k_field(
    loaded: &LoadedScene,
    world: &World,
    material: Option<&MaterialReport>,
    k: f64,
) -> Result<(Action, crate::fracture::KFieldLoad), SceneError> {
    let invalid = |message: &str| loaded.invalid("stages", format!("KField: {message}"));
    let crack = world.crack.as_ref().ok_or_else(|| invalid("needs a crack"))?;
    let CrackPath::Plane {
        start,
        normal,
        direction,
    } = crack.path
    else {
        return Err(invalid("needs a Plane crack path"));
    };
    let m = material.ok_or_else(|| invalid("needs the lattice's moduli (a calibrated or measured material)"))?;
    let (young, nu) = (m.calibrated.young, m.calibrated.poisson);
    let plane_strain = matches!(
        loaded.scene.crack.as_ref().map(|c| c.rayleigh),
        Some(RayleighVariant::ThreeD)
    );
    let field = crate::fracture::KFieldLoad {
        k,
        mu: young / (2.0 * (1.0 + nu)),
        kappa: crate::fracture::reference::kolosov(nu, plane_strain),
        start,
        direction,
        normal,
    };
    let a0 = crack.initial_length;
    let by: Vec<DVec3> = world
        .elements
        .position
        .iter()
        .map(|x| field.displacement(*x, a0))
        .collect();
    let tip = start + a0 * direction;
    let action = Action::Displace {
        label: format!(
            "Williams' mode-I field ({}), K_I = {k:e} Pa·√m (E = {young:.4e} Pa, ν = {nu:.4}) around the tip at ({:.4e}, {:.4e}, {:.4e}) m",
            if plane_strain { "plane strain" } else { "plane stress" },
            tip.x,
            tip.y,
            tip.z
        ),
        by: std::sync::Arc::new(by),
    };
    Ok((action, field))
}

/// Finds the crack's path beams, sets its speed and releases its initial length.
fn install_crack(
    loaded: &LoadedScene,
    c: &CrackSpec,
    world: &mut World,
    domain: Option<&Domain>,
    mean_radius: f64,
    material: Option<&MaterialReport>,
) -> Result<FractureSetup, SceneError> {
    let invalid = |field: &str, message: String| loaded.invalid(field, message);
    let path = match &c.path {
        CrackPathSpec::Plane {
            start,
            normal,
            direction,
        } => {
            let n = v3(*normal).normalize();
            let d = v3(*direction);
            let d = (d - d.dot(n) * n).normalize();
            CrackPath::Plane {
                start: v3(*start),
                normal: n,
                direction: d,
            }
        }
        CrackPathSpec::Meridian { axis, normal } => {
            let Some(Domain::HollowSphere { inner, outer }) = domain else {
                return Err(invalid("crack.path", "Meridian needs a HollowSphere packing".into()));
            };
            CrackPath::Meridian {
                center: DVec3::ZERO,
                axis: v3(*axis).normalize(),
                normal: v3(*normal).normalize(),
                radius: 0.5 * (inner + outer),
            }
        }
    };
    let fronts = match c.fronts {
        FrontsSpec::One => Fronts::One,
        FrontsSpec::Both => Fronts::Both,
    };
    let thickness = c
        .thickness
        .or(domain.map(|d| d.thickness()))
        .ok_or_else(|| invalid("crack.thickness", "needed for this geometry".into()))?;
    let delta = c.release_length.unwrap_or(2.0 * mean_radius);
    let mut crack = Crack::new(
        path,
        fronts,
        &world.beams,
        &world.elements.position,
        delta,
        c.exponent,
        thickness,
    );
    if crack.beams.is_empty() {
        return Err(invalid(
            "crack.path",
            "no beam crosses the crack path: check its start point and normal".into(),
        ));
    }
    if c.initial_length >= crack.path_length() {
        return Err(invalid(
            "crack.initial_length",
            format!(
                "a_0 = {} m reaches the end of the crack path (its last path beam is released at {:.4e} m): nothing is left to crack",
                c.initial_length,
                crack.path_length()
            ),
        ));
    }
    let variant = match c.rayleigh {
        RayleighVariant::PlaneStress => "plane_stress",
        RayleighVariant::ThreeD => "3d",
    };
    let c_r = material.map(|m| match c.rayleigh {
        RayleighVariant::PlaneStress => m.wave_speeds.c_r_plane_stress,
        RayleighVariant::ThreeD => m.wave_speeds.c_r,
    });
    let speed = match (c.speed, c_r) {
        (Speed::MetresPerSecond(v), _) => v,
        (Speed::Fraction(f), Some(cr)) => f * cr,
        (Speed::Fraction(_), None) => {
            return Err(invalid(
                "crack.speed",
                "Fraction of c_R needs the lattice's wave speeds (a Packing geometry)".into(),
            ));
        }
    };
    if let (Speed::MetresPerSecond(v), Some(cr)) = (c.speed, c_r)
        && v > cr
    {
        // The lattice's c_R is known only now: the same bound as Fraction(f ≤ 1).
        return Err(invalid(
            "crack.speed",
            format!(
                "{v} m/s is {:.3} c_R (c_R = {cr:.1} m/s here): a crack runs below the Rayleigh speed",
                v / cr
            ),
        ));
    }
    crack.speed = speed;
    crack.initial_length = c.initial_length;
    crack.face_contact = c.face_contact;
    world.set_crack(crack);
    // Also at a_0 = 0: beams within Δ/2 of the start are partly released already.
    world.set_crack_length(c.initial_length);
    let freund_nu = material.map(|m| match c.rayleigh {
        RayleighVariant::PlaneStress => crate::fracture::reference::plane_strain_equivalent(m.calibrated.poisson),
        RayleighVariant::ThreeD => m.calibrated.poisson,
    });
    Ok(FractureSetup {
        c_r,
        c_r_variant: variant,
        freund_nu,
        speed,
        window: c.window,
        static_increments: c.static_increments,
        static_tolerance: c.static_tolerance,
        loading: crate::fracture::GrowthLoading::Fixed,
    })
}

/// Adds the initial velocity fields to the elements.
pub fn apply_initial(fields: &[InitialField], e: &mut ElementSet) {
    for f in fields {
        match f {
            InitialField::Uniform { region, velocity } => {
                for k in 0..e.len() {
                    if region_contains(region, e.position[k]) {
                        e.velocity[k] += v3(*velocity);
                    }
                }
            }
            InitialField::Random {
                region,
                amplitude,
                seed,
            } => {
                let mut rng = ChaCha8Rng::seed_from_u64(*seed);
                for k in 0..e.len() {
                    let v = DVec3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    );
                    if region_contains(region, e.position[k]) {
                        e.velocity[k] += *amplitude * v;
                    }
                }
            }
            InitialField::Sine {
                region,
                direction,
                amplitude,
                axis,
                wavelength,
                phase,
            } => {
                let d = v3(*direction).normalize();
                for k in 0..e.len() {
                    let x = e.position[k];
                    if region_contains(region, x) {
                        let arg = 2.0 * std::f64::consts::PI * x[axis.index()] / wavelength + phase;
                        e.velocity[k] += *amplitude * arg.sin() * d;
                    }
                }
            }
            InitialField::Spin { region, center, omega } => {
                let w = v3(*omega);
                for k in 0..e.len() {
                    let x = e.position[k];
                    if region_contains(region, x) {
                        e.velocity[k] += w.cross(x - v3(*center));
                        e.angular_velocity[k] += w;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_by_hand() {
        let b = Region::Box {
            min: [0.0; 3],
            max: [1.0; 3],
        };
        assert!(region_contains(&b, DVec3::splat(0.5)) && !region_contains(&b, DVec3::new(1.5, 0.5, 0.5)));
        let s = Region::Sphere {
            center: [0.0; 3],
            radius: 1.0,
        };
        assert!(region_contains(&s, DVec3::new(0.0, 0.99, 0.0)) && !region_contains(&s, DVec3::splat(0.7)));
        let slab = Region::Slab {
            axis: super::super::schema::Axis::Z,
            min: -0.1,
            max: 0.1,
        };
        assert!(region_contains(&slab, DVec3::new(9.0, 9.0, 0.05)) && !region_contains(&slab, DVec3::Z));
    }

    #[test]
    fn spin_field_is_a_rigid_rotation() {
        let mut e = ElementSet::default();
        e.push(DVec3::new(1.0, 0.0, 0.0), 0.1, 1.0);
        apply_initial(
            &[InitialField::Spin {
                region: Region::All,
                center: [0.0; 3],
                omega: [0.0, 0.0, 2.0],
            }],
            &mut e,
        );
        assert_eq!(e.velocity[0], DVec3::new(0.0, 2.0, 0.0));
        assert_eq!(e.angular_velocity[0], DVec3::new(0.0, 0.0, 2.0));
    }
}

/// What `shellcrack build` reports: the geometry, its statistics as JSON, and a summary line.
#[derive(Clone, Debug)]
pub struct LatticeReport {
    /// the built geometry
    pub geometry: GeometryBuilt,
    /// the lattice.json content
    pub json: serde_json::Value,
    /// a human summary
    pub text: String,
}

/// Builds a scene's geometry and its statistics (`lattice.json`).
pub fn lattice_report(loaded: &LoadedScene, progress: &dyn Fn(f64)) -> Result<LatticeReport, SceneError> {
    let t = std::time::Instant::now();
    let g = build_geometry(loaded, progress)?;
    let build_time_s = t.elapsed().as_secs_f64();
    let a = &g.arrangement;
    let volume = if a.domain_volume > 0.0 {
        a.domain_volume
    } else {
        f64::NAN
    };
    let stats = crate::geometry::lattice_stats(&a.centres, &a.radii, &g.pairs, volume, g.max_overlap);
    let mut json = serde_json::to_value(&stats).expect("stats serialise");
    let m = json.as_object_mut().expect("object");
    m.insert("build_time_s".into(), build_time_s.into());
    m.insert("packing_time_s".into(), g.packing_s.into());
    m.insert("lattice_time_s".into(), g.lattice_s.into());
    m.insert("packing_iterations".into(), g.packing_iterations.into());
    let mut extra = String::new();
    if let Some(d) = &g.domain {
        let e = d.thickness();
        let nominal = e / (2.0 * stats.mean_radius);
        let crossed = crate::geometry::stats::elements_crossed(d, &a.centres, &a.radii, 200, 7);
        m.insert("thickness_m".into(), e.into());
        m.insert("elements_through_thickness".into(), nominal.into());
        m.insert("elements_crossed_through_thickness".into(), crossed.into());
        extra = format!(", {nominal:.2} elements through the thickness ({crossed:.2} crossed by a line on average)");
    }
    let text = format!(
        "{}: {} elements, {} beams, coordination {:.2} ({} elements below 3 beams), solid fraction {:.3}, max overlap {:.2e} R̄{extra}; built in {:.2} s (packing {:.2} s, lattice {:.2} s)",
        loaded.file.display(),
        stats.elements,
        stats.beams,
        stats.coordination_mean,
        stats.elements_below_3_beams,
        stats.solid_fraction,
        stats.max_overlap_over_mean_radius,
        build_time_s,
        g.packing_s,
        g.lattice_s
    );
    let text = match packing_warning(&g) {
        Some(w) => format!("{text}\nwarning: {w}"),
        None => text,
    };
    Ok(LatticeReport {
        geometry: g,
        json,
        text,
    })
}

/// The warning of a packing that stopped at its iteration bound above its overlap tolerance.
fn packing_warning(g: &GeometryBuilt) -> Option<String> {
    let p = PackingParams::new(1.0);
    (g.domain.is_some() && g.max_overlap > p.tolerance).then(|| {
        format!(
            "the packing stopped at its bound of {} iterations with overlaps up to {:.1} % of the mean radius (it aims at {:.0} %): the lattice is built on it as it is",
            p.max_iterations,
            100.0 * g.max_overlap,
            100.0 * p.tolerance
        )
    })
}
