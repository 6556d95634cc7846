//! The RON scene schema, version 1. Every field is in SI units. See `scenes/` for examples.

pub use super::domain_spec::{DomainSpec, ElementSize, GradingSpec, MirrorSpec, Shell};
pub use crate::dem::CrackSpeed;
use crate::geometry::LatticeKind;
pub use crate::material::calibration::CalibrationSpecimen;
use serde::{Deserialize, Serialize};

/// The scene format version this build reads.
pub const SCENE_VERSION: u32 = 1;

/// A complete description of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// must be 1
    pub version: u32,
    /// short name, shown in outputs
    #[serde(default)]
    pub name: String,
    /// what the scene is for
    #[serde(default)]
    pub description: String,
    /// beam material (micro-parameters) and density
    pub material: Material,
    /// where the elements come from
    pub geometry: Geometry,
    /// time step control
    #[serde(default)]
    pub time_step: TimeStep,
    /// initial velocity fields, applied in order (velocities add)
    #[serde(default)]
    pub initial: Vec<InitialField>,
    /// fixed or driven element groups, applied in order (a later group wins)
    #[serde(default)]
    pub groups: Vec<Group>,
    /// rigid platens with penalty contact
    #[serde(default)]
    pub platens: Vec<PlatenSpec>,
    /// optional damping (quasi-static stages only; its dissipation is recorded)
    #[serde(default)]
    pub damping: Option<Damping>,
    /// how long to run (scenes without stages)
    #[serde(default)]
    pub run: Option<RunLength>,
    /// the loading programme, in order (instead of `run`): stretch, squeeze, equilibrium,
    /// run, crack
    #[serde(default)]
    pub stages: Vec<Stage>,
    /// the imposed crack (needs a `Crack` stage to run)
    #[serde(default)]
    pub crack: Option<CrackSpec>,
    /// a rupture law for the beams (physics.md §9): a free crack, acting in the dynamic stages
    #[serde(default)]
    pub rupture: Option<RuptureSpec>,
    /// what to record
    #[serde(default)]
    pub record: Record,
    /// how static equilibria solve each Newton step: `Direct` (assembled tangent, sparse
    /// Cholesky; the default) or `NewtonCg` (matrix-free conjugate gradients, the earlier solver)
    #[serde(default)]
    pub static_solver: crate::dem::StaticSolver,
}

/// The material: beam micro-parameters given directly, or macroscopic targets that a
/// calibration turns into beam parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Material {
    /// beam parameters as given
    Beam {
        /// beam Young's modulus `E_μ` [Pa]
        young: f64,
        /// beam Poisson ratio `ν_μ` [-], in (−1, 0.5)
        poisson: f64,
        /// beam radius over the mean element radius `r_μ` [-]
        radius_ratio: f64,
        /// material density ρ [kg/m³]; element masses are scaled so that the total is ρ·V_domain
        density: f64,
    },
    /// macroscopic targets: E_μ and r_μ come from the calibration of the packing recipe
    /// (cached; `shellcrack calibrate` shows the table). Needs a `Packing` geometry.
    Calibrated {
        /// target macroscopic Young's modulus E [Pa]
        young: f64,
        /// target macroscopic Poisson ratio ν [-] (the nearest reachable one is used, and said)
        poisson: f64,
        /// material density ρ [kg/m³]
        density: f64,
        /// beam Poisson ratio ν_μ [-] (sets the beams' shear modulus)
        #[serde(default = "default_beam_poisson")]
        beam_poisson: f64,
        /// what the calibration tests: cubes (`Bulk`, default) or also wall-thick plates (`Wall`)
        #[serde(default)]
        specimen: CalibrationSpecimen,
    },
}

fn default_beam_poisson() -> f64 {
    0.3
}

impl Material {
    /// Density ρ [kg/m³].
    pub fn density(&self) -> f64 {
        match self {
            Material::Beam { density, .. } | Material::Calibrated { density, .. } => *density,
        }
    }
}

/// Element sources.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Geometry {
    /// a regular lattice of touching spheres filling a box
    Lattice {
        /// lattice type
        kind: LatticeKind,
        /// box edge lengths [m]
        size: [f64; 3],
        /// cube edge of the lattice cell [m]
        spacing: f64,
        /// lower corner of the box [m]
        #[serde(default)]
        origin: [f64; 3],
    },
    /// a dense random packing of a domain, with beams by `lattice`
    Packing {
        /// the domain
        domain: DomainSpec,
        /// element size
        element: ElementSize,
        /// radius dispersion: radii uniform in R̄(1 ± dispersion) [-]
        #[serde(default = "default_dispersion")]
        dispersion: f64,
        /// random seed
        #[serde(default)]
        seed: u64,
        /// solid fraction aimed at [-]
        #[serde(default = "default_fraction")]
        solid_fraction: f64,
        /// beam rule
        #[serde(default)]
        lattice: LatticeRule,
        /// pack one side of this plane and reflect it: a lattice symmetric about the plane
        /// (the domain must be symmetric about it)
        #[serde(default)]
        mirror: Option<MirrorSpec>,
        /// a band of finer elements (`element` is then the size outside it)
        #[serde(default)]
        grading: Option<GradingSpec>,
    },
    /// elements listed in a text file, one `x y z radius` line each [m], `#` comments
    ElementFile {
        /// path, relative to the scene file
        path: String,
        /// volume of the domain the elements fill [m³]; without it the spheres get density ρ
        #[serde(default)]
        volume: Option<f64>,
        /// beams join pairs closer than `(R_i + R_j)(1 + gap)` [-]
        #[serde(default = "default_gap")]
        neighbour_gap: f64,
    },
}

fn default_gap() -> f64 {
    0.05
}

/// How beams are placed in a packing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum LatticeRule {
    /// Delaunay edges with `|x_i − x_j| ≤ (R_i + R_j)(1 + gap)`
    Delaunay {
        /// gap [-]
        gap: f64,
    },
    /// every pair with `|x_i − x_j| ≤ (R_i + R_j)(1 + gap)`
    Neighbour {
        /// gap [-]
        gap: f64,
    },
}

impl Default for LatticeRule {
    fn default() -> Self {
        LatticeRule::Delaunay {
            gap: default_delaunay_gap(),
        }
    }
}

fn default_delaunay_gap() -> f64 {
    0.15
}

fn default_dispersion() -> f64 {
    0.2
}

fn default_fraction() -> f64 {
    0.6
}

/// Time step control.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStep {
    /// `dt = safety · Δt_c` [-], in (0, 1); default 0.3
    #[serde(default = "default_safety")]
    pub safety: f64,
}

fn default_safety() -> f64 {
    0.3
}

impl Default for TimeStep {
    fn default() -> Self {
        Self {
            safety: default_safety(),
        }
    }
}

/// An axis of the scene frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// x
    X,
    /// y
    Y,
    /// z
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A region of space that selects elements by their centre.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Region {
    /// every element
    All,
    /// axis-aligned box [m]
    Box {
        /// lower corner [m]
        min: [f64; 3],
        /// upper corner [m]
        max: [f64; 3],
    },
    /// ball [m]
    Sphere {
        /// centre [m]
        center: [f64; 3],
        /// radius [m]
        radius: f64,
    },
    /// infinite circular cylinder around an axis through `center` [m]
    Cylinder {
        /// axis direction
        axis: Axis,
        /// a point on the axis [m]
        center: [f64; 3],
        /// radius [m]
        radius: f64,
    },
    /// every element not in the region
    Not(Box<Region>),
    /// slab `min ≤ x_axis ≤ max` [m]
    Slab {
        /// axis
        axis: Axis,
        /// lower bound [m]
        min: f64,
        /// upper bound [m]
        max: f64,
    },
}

/// An initial velocity field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InitialField {
    /// the same velocity everywhere [m/s]
    Uniform {
        /// where
        region: Region,
        /// velocity [m/s]
        velocity: [f64; 3],
    },
    /// independent random velocities, each component uniform in ±amplitude [m/s]
    Random {
        /// where
        region: Region,
        /// amplitude [m/s]
        amplitude: f64,
        /// random seed
        seed: u64,
    },
    /// `v = amplitude · direction · sin(2π x_axis / wavelength + phase)` [m/s]
    Sine {
        /// where
        region: Region,
        /// unit direction of the velocity
        direction: [f64; 3],
        /// amplitude [m/s]
        amplitude: f64,
        /// coordinate the sine runs along
        axis: Axis,
        /// wavelength [m]
        wavelength: f64,
        /// phase [rad]
        #[serde(default)]
        phase: f64,
    },
    /// a rigid rotation `v = ω × (x − center)`, `ω` given as a rotation-rate vector [rad/s]
    Spin {
        /// where
        region: Region,
        /// rotation centre [m]
        center: [f64; 3],
        /// angular velocity [rad/s]
        omega: [f64; 3],
    },
}

/// A group of elements with a prescribed motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Group {
    /// which elements
    pub region: Region,
    /// how they move
    pub motion: GroupMotion,
}

/// Prescribed motions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum GroupMotion {
    /// held in place (clamped: position and orientation)
    Fixed,
    /// translating at a constant velocity [m/s], orientation held
    Velocity([f64; 3]),
    /// free but held along `axis` (its coordinate stays): a plate in plane stress, whose
    /// elements move only in its plane
    Planar(Axis),
}

/// A rigid platen: a plane through `point` with unit `normal` towards the specimen, moving
/// at `velocity`, pushing elements with a linear frictionless penalty spring.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatenSpec {
    /// a point of the plane at t = 0 [m]
    pub point: [f64; 3],
    /// normal towards the specimen (normalised on reading)
    pub normal: [f64; 3],
    /// velocity [m/s]
    #[serde(default)]
    pub velocity: [f64; 3],
    /// penalty stiffness [N/m]
    pub stiffness: f64,
    /// move the plane along its normal, at t = 0, until it just touches the specimen
    #[serde(default)]
    pub touch: bool,
}

/// Damping models.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Damping {
    /// global viscous damping `dv/dt = … − rate·v` [1/s]
    Viscous {
        /// decay rate [1/s]
        rate: f64,
    },
}

/// Run length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RunLength {
    /// a number of steps
    Steps(u64),
    /// simulated time [s]
    Duration(f64),
}

/// Recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// record energies every this many steps
    #[serde(default = "default_every")]
    pub every: u64,
    /// write the state as a VTK series (`states.pvd` + `states/state_NNNNNNNN.vtu`) every this
    /// many steps (headless runs)
    #[serde(default)]
    pub vtk_every: Option<u64>,
    /// how the VTK files hold their arrays: `Binary` (appended raw, the default),
    /// `Compressed` (the same in zlib blocks) or `Ascii`
    #[serde(default)]
    pub vtk_format: crate::output::vtk::VtkFormat,
    /// how often a headless `run` writes `checkpoint.bin`, the whole state, from which `run
    /// --resume` continues (an interrupted run writes one as it stops)
    #[serde(default)]
    pub checkpoint: CheckpointEvery,
}

fn default_every() -> u64 {
    100
}

impl Default for Record {
    fn default() -> Self {
        Self {
            every: default_every(),
            vtk_every: None,
            vtk_format: Default::default(),
            checkpoint: CheckpointEvery::default(),
        }
    }
}

/// How often a run writes its checkpoint; it is written between two steps of a dynamic stage
/// (not inside a static solve), at the first such point once due.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum CheckpointEvery {
    /// every this many steps
    Steps(u64),
    /// every this many minutes of wall time
    Minutes(f64),
    /// only when the run is interrupted
    Never,
}

impl Default for CheckpointEvery {
    /// Ten minutes: a long run loses at most that much, a short one writes none.
    fn default() -> Self {
        CheckpointEvery::Minutes(10.0)
    }
}

/// One stage of a loading programme.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Stage {
    /// affine stretch of every element at once: `x_axis += strain · (x_axis − about)` (held
    /// elements move with it and stay held: fixed grips)
    Stretch {
        /// axis
        axis: Axis,
        /// strain [-]
        strain: f64,
        /// coordinate that stays in place [m]
        #[serde(default)]
        about: f64,
    },
    /// every platen advances along its normal by `advance` [m] at `speed` [m/s] (dynamic, with
    /// the scene's damping), then stops
    Squeeze {
        /// advance of each platen [m]
        advance: f64,
        /// speed [m/s]
        speed: f64,
    },
    /// every element displaced by Williams' mode-I field (plane stress) around the tip of the
    /// crack (a `Plane` path, at its initial length; the field lies in the plane spanned by
    /// the path's direction and normal), for the stress intensity `k` [Pa·√m] with the
    /// lattice's E and ν; held elements move with it and stay held (an outer frame held at the
    /// K-field: the boundary-layer test of physics.md §8). The strain energy it adds is booked
    /// as external work
    KField {
        /// mode-I stress intensity factor K_I [Pa·√m]
        k: f64,
        /// the quasi-static growth that gives G_I0 puts the held elements at the field around
        /// the present tip before each increment (true, the default: the reference of an
        /// unbounded body, which the dynamic crack sees until reflections return), or leaves
        /// them at the initial field (false)
        #[serde(default = "default_true")]
        follow_tip: bool,
    },
    /// every platen advances along its normal by `advance` [m] in `increments` equal steps,
    /// each followed by a static equilibrium (quasi-static loading, physics.md §5; no time
    /// passes); the platens' work is booked as the elastic energy the body stores (∫F·dδ
    /// along the path of equilibria: nothing is dissipated). Each step records a row
    /// (energies.csv, platens.csv). With `force` instead of `advance`, the platens advance
    /// until their mean force along the normals reaches it, each step to its share of it
    /// (the loading of a test to its measured force); with `work`, until the platens' work
    /// since the run's start reaches it (a test's ∫F·dδ, G_I0 times its crack area); with
    /// `to_strength`, until the most stressed beam under the rupture law reaches its strength
    /// (the first failure: the static part of a test that breaks, each step to its share of
    /// the strength; the dynamic stages after it break the body)
    StaticSqueeze {
        /// advance of each platen [m] (0 with `force` or `work`)
        #[serde(default)]
        advance: f64,
        /// the platens' mean force to reach [N] (instead of `advance`)
        #[serde(default)]
        force: Option<f64>,
        /// the platens' work to reach [J], all platens together (instead of `advance`)
        #[serde(default)]
        work: Option<f64>,
        /// advance until the first beam under the rupture law reaches its strength (instead
        /// of `advance`; needs `rupture`)
        #[serde(default)]
        to_strength: bool,
        /// equal steps
        #[serde(default = "default_squeeze_increments")]
        increments: u32,
        /// ‖unbalanced load‖ over ‖beam forces‖ each equilibrium reaches [-]
        #[serde(default = "default_static_tolerance")]
        tolerance: f64,
    },
    /// static equilibrium with the supports where they are (see `static_solver`); the elastic
    /// energy it releases is booked as damping
    Equilibrium {
        /// ‖unbalanced load‖ over ‖beam forces‖ to reach [-]
        #[serde(default = "default_static_tolerance")]
        tolerance: f64,
    },
    /// a dynamic run, with the scene's damping
    Run(RunLength),
    /// the crack runs from its initial length at its speed, undamped, for this long
    Crack(RunLength),
}

fn default_static_tolerance() -> f64 {
    1e-6
}

fn default_true() -> bool {
    true
}

fn default_squeeze_increments() -> u32 {
    10
}

/// An imposed crack (physics.md §7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrackSpec {
    /// the path surface
    pub path: CrackPathSpec,
    /// one front, or two running both ways
    #[serde(default = "default_fronts")]
    pub fronts: FrontsSpec,
    /// front speed
    pub speed: CrackSpeed,
    /// initial crack length a_0 per front, released before the first stage [m]
    #[serde(default)]
    pub initial_length: f64,
    /// release length Δ [m] (default: the mean element diameter; 0: abrupt release)
    #[serde(default)]
    pub release_length: Option<f64>,
    /// release exponent p in λ = (1 − ξ)^p [-]
    #[serde(default = "default_exponent")]
    pub exponent: f64,
    /// which Rayleigh speed the fraction refers to
    #[serde(default)]
    pub rayleigh: RayleighVariant,
    /// wall thickness e for the crack area A = e·Δa [m] (default: the packed domain's thickness)
    #[serde(default)]
    pub thickness: Option<f64>,
    /// crack lengths [a_1, a_2] per front over which G_ID and G_I0 are averaged [m]
    /// (default: from a_0 + 2Δ to the length reached at the end of the run)
    #[serde(default)]
    pub window: Option<[f64; 2]>,
    /// crack-length increments of the quasi-static growth that gives G_I0 (0: no G_I0)
    #[serde(default = "default_increments")]
    pub static_increments: u32,
    /// residual each equilibrium of that growth must reach: ‖unbalanced load‖ over ‖beam
    /// forces‖ [-]
    #[serde(default = "default_static_tolerance")]
    pub static_tolerance: f64,
    /// released faces pressed together keep a frictionless contact (the path beam's axial
    /// force while its elements are closer than its rest length); false lets them pass
    /// through each other
    #[serde(default = "default_true")]
    pub face_contact: bool,
    /// speed at which every platen advances along its normal while the crack runs [m/s]: a
    /// dynamic test's, whose platens keep moving through the fracture (their work during it
    /// is part of the W of η_test = D/W); 0, the default, holds them where the loading left
    /// them (a static test: its platens move by microns while the crack runs)
    #[serde(default)]
    pub platen_speed: f64,
}

fn default_fronts() -> FrontsSpec {
    FrontsSpec::One
}

fn default_exponent() -> f64 {
    1.0
}

fn default_increments() -> u32 {
    8
}

/// A rupture law for every beam (in `region`) but an imposed crack's path beams (physics.md §9; the law in
/// `dem::rupture::law`): a beam softens once the largest tensile stress in its section
/// reaches `strength`, and dissipates its share of `fracture_energy` as it breaks. It acts in
/// the dynamic stages (`Run`, `Squeeze`, `Crack`); static stages hold the damage where it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuptureSpec {
    /// tensile strength σ_t [Pa]
    pub strength: f64,
    /// fracture energy G_c [J/m²]
    pub fracture_energy: f64,
    /// the softening curve: `Linear` (the default) or `Exponential`
    #[serde(default)]
    pub law: crate::dem::Softening,
    /// where beams may break: those whose midpoint lies in it (default: everywhere); the
    /// others stay intact, as a groove guides a crack in a test
    #[serde(default = "default_region")]
    pub region: Region,
    /// what a lattice whose beams would snap back at the strength gets (their elastic
    /// energy at the strength above their share of `fracture_energy`, most of them in pure
    /// tension): `Refuse` (the default: the law cannot hold), or `Brittle`: each such beam
    /// breaks through at once as it reaches the strength, dissipating what it holds, more
    /// than its share (counted in summary.json, `rupture.brittle`)
    #[serde(default)]
    pub snap_back: crate::dem::SnapBack,
}

fn default_region() -> Region {
    Region::All
}

/// The crack path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum CrackPathSpec {
    /// a plane through `start` with `normal`; the crack runs along `direction` (in the plane)
    Plane {
        /// start point [m]
        start: [f64; 3],
        /// plane normal
        normal: [f64; 3],
        /// direction of propagation
        direction: [f64; 3],
    },
    /// the meridian plane of the hollow sphere (centred at the origin) containing `axis`, of
    /// normal `normal` (⊥ axis); the crack starts at the pole on +axis
    Meridian {
        /// loading axis
        axis: [f64; 3],
        /// normal of the meridian plane
        normal: [f64; 3],
    },
}

/// One front or two.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrontsSpec {
    /// one front along the direction (plane) or towards axis × normal (meridian)
    One,
    /// two fronts, both ways from the start
    Both,
}

/// Which Rayleigh speed: plane stress (thin plates and shells) or 3D.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum RayleighVariant {
    /// plane stress
    #[default]
    PlaneStress,
    /// 3D (half-space)
    ThreeD,
}
/// The first field in which two scenes differ, as a path (`crack.speed`, `stages[2]`) with the
/// two values (RON-like, as serde writes them); None when they are the same.
pub fn first_difference(a: &Scene, b: &Scene) -> Option<(String, String, String)> {
    fn walk(path: &str, a: &serde_json::Value, b: &serde_json::Value) -> Option<(String, String, String)> {
        use serde_json::Value::{Array, Object};
        match (a, b) {
            (Object(x), Object(y)) => {
                let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
                keys.sort();
                keys.dedup();
                keys.into_iter().find_map(|k| {
                    let here = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    let null = serde_json::Value::Null;
                    walk(&here, x.get(k).unwrap_or(&null), y.get(k).unwrap_or(&null))
                })
            }
            (Array(x), Array(y)) if x.len() == y.len() => x
                .iter()
                .zip(y)
                .enumerate()
                .find_map(|(n, (p, q))| walk(&format!("{path}[{n}]"), p, q)),
            _ if a == b => None,
            _ => Some((path.to_string(), a.to_string(), b.to_string())),
        }
    }
    let to = |s: &Scene| serde_json::to_value(s).expect("scenes serialise");
    walk("", &to(a), &to(b))
}
