//! `World`: owns the elements, beams and energy flows, and runs one time step in a fixed order
//! of stages: half kick + drift, beam forces, gather + half kick + health check.
//!
//! Parallel and deterministic: beam loads are computed per beam into their own slots, then
//! each element sums its beams in a fixed order (its adjacency row). No stage depends on the
//! number of threads, so the state after N steps is bit-identical for any thread count.
//! Energy sums use fixed-size chunks for the same reason.

use super::beam_law::{BeamLoad, StrainEnergy, axial_stress, max_normal_stress};
use super::beams::{Adjacency, BeamSet};
use super::crack::Crack;
use super::elements::{ElementSet, Motion};
use super::energy::{Energies, Flows};
use super::face_contact::face_contact;
use super::forces::{Load3, beam_load_at, beam_loads, intact_load_with};
use super::integrator::rotate;
use super::passes::{Bad, Body, Kick, Kicked, Moving, first_half, second_half};
use super::platens::Platen;
use super::statics::StaticSettings;
use super::statics::direct::{Numeric, Symbolic};
use super::timestep::critical_dt;
use glam::{DQuat, DVec3};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

/// Chunk size of the deterministic energy sums.
const SUM_CHUNK: usize = 1024;
/// A good state is kept every this many steps, for recovery after a blow-up.
const SNAPSHOT_EVERY: u64 = 64;

/// Global viscous damping, applied as an exact decay `v ← v e^{−α h/2}` in each half kick;
/// the kinetic energy it removes is recorded.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ViscousDamping {
    /// decay rate α [1/s]
    pub rate: f64,
}

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub struct Blowup {
    /// step at which the problem was detected
    pub step: u64,
    /// simulated time of that step [s]
    pub time: f64,
    /// first offending element
    pub element: usize,
    /// which quantity ("position", "velocity", "angular velocity", "force", "torque")
    pub quantity: &'static str,
    /// its magnitude (NaN or infinite, or too large)
    pub value: f64,
    /// the step of the restored last good state
    pub restored_step: u64,
}

impl std::fmt::Display for Blowup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = if self.value.is_finite() {
            format!("= {:.3e} (explosion: moves more than its radius per step)", self.value)
        } else {
            format!("is {}", self.value)
        };
        write!(
            f,
            "simulation blew up at step {} (t = {:.6e} s): element {} {} {}; state restored to step {}, the last good state",
            self.step, self.time, self.element, self.quantity, what, self.restored_step
        )
    }
}

/// Outcome of a step.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Status {
    /// the state is healthy
    #[default]
    Running,
    /// the run stopped; the world holds the last good state and refuses to step
    BlownUp(Blowup),
    /// a stage could not be carried out (a static equilibrium refused, say why); the world
    /// holds the state before it and refuses to step
    Failed(String),
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Snapshot {
    step: u64,
    time: f64,
    flows: Flows,
    position: Vec<DVec3>,
    velocity: Vec<DVec3>,
    orientation: Vec<DQuat>,
    angular_velocity: Vec<DVec3>,
    force: Vec<DVec3>,
    torque: Vec<DVec3>,
    /// crack length and the path beams' release factors
    crack: Option<(f64, Vec<f64>)>,
}

/// Wall time spent in each stage of `World::step_once` since the counters were last reset
/// [s] (a profile of the step: `shellcrack bench --profile`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// first half kick (with the damping decay) and drift
    pub kick_drift: f64,
    /// crack front advance and release of the path beams
    pub crack: f64,
    /// the beam law: every beam's load from its ends' positions and orientations
    pub beam_law: f64,
    /// the load gather per element, the second half kick and the finiteness check
    pub gather_kick: f64,
    /// external work of driven elements and platens, damping and the step count
    pub bookkeeping: f64,
    /// the rolling snapshot for blow-up recovery (every `SNAPSHOT_EVERY` steps)
    pub snapshot: f64,
    /// steps counted
    pub steps: u64,
}

impl StageTimes {
    /// The stages' names and times, in the order of the step.
    pub fn stages(&self) -> [(&'static str, f64); 6] {
        [
            ("kick and drift", self.kick_drift),
            ("crack advance", self.crack),
            ("beam law", self.beam_law),
            ("load gather, kick, check", self.gather_kick),
            ("bookkeeping (work, damping)", self.bookkeeping),
            ("snapshot", self.snapshot),
        ]
    }

    /// The whole step's time [s].
    pub fn total(&self) -> f64 {
        self.stages().iter().map(|s| s.1).sum()
    }
}

/// The simulated system and its time stepping.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct World {
    /// the elements
    pub elements: ElementSet,
    /// the beams
    pub beams: BeamSet,
    adjacency: Adjacency,
    /// scratch: each beam's load of the current step (not saved; sized on use)
    #[serde(skip)]
    loads: Vec<Load3>,
    /// time step [s]
    pub dt: f64,
    /// critical time step estimate [s]
    pub dt_critical: f64,
    /// steps done
    pub step: u64,
    /// simulated time [s]
    pub time: f64,
    /// optional viscous damping
    pub damping: Option<ViscousDamping>,
    /// cumulative energy flows
    pub flows: Flows,
    /// elements that move at a prescribed non-zero velocity
    driven: Vec<u32>,
    /// rigid platens
    pub platens: Vec<Platen>,
    /// force of each platen on the specimen in the current step [N]
    pub platen_force: Vec<DVec3>,
    /// the time-step safety factor [-]
    pub safety: f64,
    /// the imposed crack, if any
    pub crack: Option<Crack>,
    /// not saved: a checkpoint is taken of a running world only
    #[serde(skip)]
    status: Status,
    snapshot: Option<Snapshot>,
    /// how static solves are made
    pub statics: StaticSettings,
    /// the direct solver's symbolic analysis, shared by copies of this world (not saved: it
    /// is made again from the same pattern, the same)
    #[serde(skip)]
    pub(crate) static_symbolic: Option<Arc<Symbolic>>,
    /// the direct solver's last factorisation, reused while it still converges fast (not
    /// saved; see [`World::forget_factorisation`])
    #[serde(skip)]
    pub(crate) static_numeric: Option<Arc<Numeric>>,
    /// time per stage of the step (not saved)
    #[serde(skip)]
    pub stage_times: StageTimes,
}

impl World {
    /// Assembles a world and sets `dt = safety · Δt_c` (safety in (0, 1)).
    pub fn new(elements: ElementSet, beams: BeamSet, safety: f64) -> Self {
        let dt_critical = critical_dt(&elements, &beams);
        let adjacency = beams.adjacency(elements.len());
        let loads = vec![Load3::default(); beams.len()];
        let mut w = Self {
            elements,
            beams,
            adjacency,
            loads,
            dt: safety * dt_critical,
            dt_critical,
            step: 0,
            time: 0.0,
            damping: None,
            flows: Flows::default(),
            driven: Vec::new(),
            platens: Vec::new(),
            platen_force: Vec::new(),
            safety,
            crack: None,
            status: Status::Running,
            snapshot: None,
            statics: StaticSettings::default(),
            static_symbolic: None,
            static_numeric: None,
            stage_times: StageTimes::default(),
        };
        w.refresh_motions();
        w.compute_forces();
        w.take_snapshot();
        w
    }

    /// Call after changing `elements.motion`: applies prescribed velocities and rebuilds the
    /// list of driven elements.
    pub fn refresh_motions(&mut self) {
        self.driven.clear();
        let e = &mut self.elements;
        for k in 0..e.len() {
            match e.motion[k] {
                Motion::Free => {}
                Motion::Fixed => {
                    e.velocity[k] = DVec3::ZERO;
                    e.angular_velocity[k] = DVec3::ZERO;
                }
                Motion::Prescribed(v) => {
                    e.velocity[k] = v;
                    e.angular_velocity[k] = DVec3::ZERO;
                    if v != DVec3::ZERO {
                        self.driven.push(k as u32);
                    }
                }
                Motion::Slide { axis, velocity } => {
                    e.velocity[k][axis as usize] = velocity;
                    if velocity != 0.0 {
                        self.driven.push(k as u32);
                    }
                }
            }
        }
    }

    /// Adds rigid platens and shortens the time step for their contact stiffness: a wall
    /// spring adds `k/m` to an element's translational row, so `ω_max² ≤ ω_beams² + k_max/m_min`.
    pub fn set_platens(&mut self, platens: Vec<Platen>) {
        let kmax = platens.iter().map(|p| p.stiffness).fold(0.0, f64::max);
        let mmin = self.elements.mass.iter().cloned().fold(f64::INFINITY, f64::min);
        let wb = if self.dt_critical.is_finite() {
            2.0 / self.dt_critical
        } else {
            0.0
        };
        let w = (wb * wb + if mmin.is_finite() { kmax / mmin } else { 0.0 }).sqrt();
        if w > 0.0 {
            self.dt_critical = 2.0 / w;
            self.dt = self.safety * self.dt_critical;
        }
        self.platen_force = vec![DVec3::ZERO; platens.len()];
        self.platens = platens;
        self.compute_forces();
        self.take_snapshot();
    }

    /// Platen contact energy now [J].
    pub fn contact_energy(&self) -> f64 {
        let e = &self.elements;
        let mut u = 0.0;
        for p in &self.platens {
            let pt = p.point(self.time);
            for k in 0..e.len() {
                u += super::platens::contact(e.position[k], e.radius[k], pt, p).1;
            }
        }
        u
    }

    /// Health of the run.
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// Stops the run: a stage could not be carried out, for the reason `why`.
    pub fn fail(&mut self, why: String) {
        self.status = Status::Failed(why);
    }

    /// Advances `n` steps (fewer if the run blows up). Returns the status.
    pub fn run(&mut self, n: u64) -> &Status {
        for _ in 0..n {
            if !self.step_once() {
                break;
            }
        }
        &self.status
    }

    /// One velocity-Verlet step. Returns false (and does nothing) once the run has blown up.
    pub fn step_once(&mut self) -> bool {
        if self.status != Status::Running {
            return false;
        }
        let dt = self.dt;
        let decay = self.damping.map(|d| (-0.5 * d.rate * dt).exp());
        let t0 = Instant::now();
        let mut damped = self.kick_drift(dt, decay);
        let t1 = Instant::now();
        self.advance_crack(dt);
        let t2 = Instant::now();
        let old_driven: Vec<DVec3> = self.driven.iter().map(|&k| self.elements.force[k as usize]).collect();
        let old_platen = self.platen_force.clone();
        let t3 = Instant::now();
        self.compute_beam_loads();
        let t4 = Instant::now();
        let (d2, bad) = self.gather_kick_check(Some((dt, decay)));
        let t5 = Instant::now();
        // External work of prescribed motions: the agent supplies the force that cancels the
        // internal one along the prescribed directions (trapezoid rule).
        for (n, &k) in self.driven.iter().enumerate() {
            let k = k as usize;
            let f_avg = 0.5 * (old_driven[n] + self.elements.force[k]);
            let power = match self.elements.motion[k] {
                Motion::Slide { axis, velocity } => f_avg[axis as usize] * velocity,
                _ => f_avg.dot(self.elements.velocity[k]),
            };
            self.flows.external_work -= power * dt;
        }
        damped += d2;
        self.flows.damping += damped;
        for (n, p) in self.platens.iter().enumerate() {
            self.flows.external_work += 0.5 * (old_platen[n] + self.platen_force[n]).dot(p.velocity) * dt;
        }
        self.step += 1;
        self.time += dt;
        let t6 = Instant::now();
        let st = &mut self.stage_times;
        st.kick_drift += (t1 - t0).as_secs_f64();
        st.crack += (t2 - t1).as_secs_f64();
        st.beam_law += (t4 - t3).as_secs_f64();
        st.gather_kick += (t5 - t4).as_secs_f64();
        st.bookkeeping += (t3 - t2).as_secs_f64() + (t6 - t5).as_secs_f64();
        st.steps += 1;
        if let Some((element, quantity, value)) = bad {
            let snap = self.snapshot.clone().expect("snapshot taken at creation");
            let blow = Blowup {
                step: self.step,
                time: self.time,
                element,
                quantity,
                value,
                restored_step: snap.step,
            };
            self.restore(snap);
            self.status = Status::BlownUp(blow);
            return false;
        }
        if self.step.is_multiple_of(SNAPSHOT_EVERY) {
            let t = Instant::now();
            self.take_snapshot();
            self.stage_times.snapshot += t.elapsed().as_secs_f64();
        }
        true
    }

    /// Stage 1 of a step (public for benchmarks): first half kick (damping decay first) and
    /// drift. Returns the damping dissipation [J].
    pub fn kick_drift(&mut self, dt: f64, decay: Option<f64>) -> f64 {
        let e = &mut self.elements;
        let kick = Kick { dt, decay };
        let dissipated: Vec<f64> = e
            .position
            .par_chunks_mut(SUM_CHUNK)
            .zip(e.velocity.par_chunks_mut(SUM_CHUNK))
            .zip(e.orientation.par_chunks_mut(SUM_CHUNK))
            .zip(e.angular_velocity.par_chunks_mut(SUM_CHUNK))
            .enumerate()
            .map(|(c, (((xs, vs), qs), ws))| {
                let run = c * SUM_CHUNK..c * SUM_CHUNK + xs.len();
                let body = Body {
                    motion: &e.motion[run.clone()],
                    mass: &e.mass[run.clone()],
                    inertia: &e.inertia[run.clone()],
                    force: &e.force[run.clone()],
                    torque: &e.torque[run],
                };
                first_half(
                    Moving {
                        x: xs,
                        v: vs,
                        q: qs,
                        w: ws,
                    },
                    body,
                    kick,
                )
            })
            .collect();
        dissipated.iter().sum()
    }

    /// Computes every beam's load and gathers the element forces and torques.
    pub fn compute_forces(&mut self) {
        self.compute_beam_loads();
        self.gather_kick_check(None);
    }

    /// Stage 2 of a step: every beam's load into its own slot.
    pub fn compute_beam_loads(&mut self) {
        self.loads.resize(self.beams.len(), Load3::default());
        beam_loads(&self.elements, &self.beams, &mut self.loads);
    }

    /// Stage 3 of a step (public for benchmarks): each element sums its beams' loads in
    /// adjacency order; then, when `kick` is given as `(dt, decay)`, the second half kick
    /// (damping decay after it) and the health check. Returns the damping dissipation [J]
    /// and the first bad element.
    pub fn gather_kick_check(&mut self, kick: Option<(f64, Option<f64>)>) -> (f64, Option<(usize, &'static str, f64)>) {
        let loads = &self.loads;
        let adj = &self.adjacency;
        let platens = &self.platens;
        // Forces belong to the end of the step: time + dt while kicking, now otherwise.
        let at = self.time + kick.map_or(0.0, |(dt, _)| dt);
        let points: Vec<DVec3> = platens.iter().map(|p| p.point(at)).collect();
        let e = &mut self.elements;
        let results: Vec<(f64, Bad, Vec<DVec3>)> = e
            .force
            .par_chunks_mut(SUM_CHUNK)
            .zip(e.torque.par_chunks_mut(SUM_CHUNK))
            .zip(e.velocity.par_chunks_mut(SUM_CHUNK))
            .zip(e.angular_velocity.par_chunks_mut(SUM_CHUNK))
            .enumerate()
            .map(|(c, (((fs, ts), vs), ws))| {
                let base = c * SUM_CHUNK;
                let run = base..base + fs.len();
                let mut on_platens = vec![DVec3::ZERO; platens.len()];
                for k in 0..fs.len() {
                    let g = base + k;
                    let (mut f, mut t) = (DVec3::ZERO, DVec3::ZERO);
                    for (n, p) in platens.iter().enumerate() {
                        let (fc, _) = super::platens::contact(e.position[g], e.radius[g], points[n], p);
                        f += fc;
                        on_platens[n] += fc;
                    }
                    for inc in adj.of(g) {
                        // Without a branch on the end (half the beams are either): −1·F is
                        // −F exactly, so this is `f += F` or `f -= F` to the bit.
                        let l = &loads[inc.beam as usize];
                        let (sign, torque) = if inc.is_i { (1.0, l.ti) } else { (-1.0, l.tj) };
                        f += sign * l.f;
                        t += torque;
                    }
                    fs[k] = f;
                    ts[k] = t;
                }
                let Some((dt, decay)) = kick else {
                    return (0.0, None, on_platens);
                };
                let body = Body {
                    motion: &e.motion[run.clone()],
                    mass: &e.mass[run.clone()],
                    inertia: &e.inertia[run.clone()],
                    force: fs,
                    torque: ts,
                };
                let kicked = Kicked {
                    v: vs,
                    w: ws,
                    x: &e.position[run.clone()],
                    r: &e.radius[run],
                };
                let (lost, bad) = second_half(kicked, body, Kick { dt, decay });
                (lost, bad.map(|(rank, k, q, v)| (rank, base + k, q, v)), on_platens)
            })
            .collect();
        for (n, pf) in self.platen_force.iter_mut().enumerate() {
            *pf = results.iter().map(|r| r.2[n]).fold(DVec3::ZERO, |a, b| a + b);
        }
        let lost = results.iter().map(|r| r.0).sum();
        // The most basic quantity first (a NaN position is where a NaN started), then the
        // lowest index.
        let worst = results
            .iter()
            .filter_map(|r| r.1)
            .min_by_key(|&(rank, g, ..)| (rank, g));
        (lost, worst.map(|(_, g, q, val)| (g, q, val)))
    }

    fn take_snapshot(&mut self) {
        let e = &self.elements;
        self.snapshot = Some(Snapshot {
            step: self.step,
            time: self.time,
            flows: self.flows,
            position: e.position.clone(),
            velocity: e.velocity.clone(),
            orientation: e.orientation.clone(),
            angular_velocity: e.angular_velocity.clone(),
            force: e.force.clone(),
            torque: e.torque.clone(),
            crack: self.crack.as_ref().map(|c| {
                (
                    c.length,
                    c.beams.iter().map(|&b| self.beams.factor[b as usize]).collect(),
                )
            }),
        });
    }

    fn restore(&mut self, s: Snapshot) {
        self.step = s.step;
        self.time = s.time;
        self.flows = s.flows;
        let e = &mut self.elements;
        e.position = s.position;
        e.velocity = s.velocity;
        e.orientation = s.orientation;
        e.angular_velocity = s.angular_velocity;
        e.force = s.force;
        e.torque = s.torque;
        if let (Some(c), Some((length, factors))) = (self.crack.as_mut(), s.crack) {
            c.length = length;
            for (&b, f) in c.beams.iter().zip(factors) {
                self.beams.factor[b as usize] = f;
            }
            c.history.retain(|h| h.0 <= s.time);
        }
    }

    /// Translational and rotational kinetic energy [J].
    pub fn kinetic_energy(&self) -> (f64, f64) {
        let e = &self.elements;
        let parts: Vec<(f64, f64)> = (
            e.velocity.par_iter(),
            e.angular_velocity.par_iter(),
            e.mass.par_iter(),
            e.inertia.par_iter(),
        )
            .into_par_iter()
            .with_min_len(SUM_CHUNK)
            .chunks(SUM_CHUNK)
            .map(|c| {
                c.iter().fold((0.0, 0.0), |(a, b), (v, w, m, i)| {
                    (a + 0.5 * *m * v.length_squared(), b + 0.5 * *i * w.length_squared())
                })
            })
            .collect();
        parts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1))
    }

    /// Strain energy of all beams, by mode [J].
    pub fn strain_energy(&self) -> StrainEnergy {
        let parts: Vec<StrainEnergy> = (0..self.beams.len())
            .into_par_iter()
            .with_min_len(SUM_CHUNK)
            .chunks(SUM_CHUNK)
            .map(|c| {
                let mut s = StrainEnergy::default();
                for k in c {
                    s += self.beam_load(k).energy;
                }
                s
            })
            .collect();
        let mut total = StrainEnergy::default();
        for p in parts {
            total += p;
        }
        total
    }

    /// The current load of beam `k`.
    pub fn beam_load(&self, k: usize) -> BeamLoad {
        beam_load_at(&self.elements, &self.beams, k)
    }

    /// The largest normal stress in each beam now, release factors applied [Pa].
    pub fn beam_stresses(&self) -> Vec<f64> {
        self.per_beam_stress(max_normal_stress)
    }

    /// `stress(load, unit chord i → j, stiffness)` of each beam under its present load [Pa].
    fn per_beam_stress(&self, stress: fn(&BeamLoad, DVec3, &super::BeamStiffness) -> f64) -> Vec<f64> {
        let (e, b) = (&self.elements, &self.beams);
        (0..b.len())
            .into_par_iter()
            .map(|k| {
                let axis = (e.position[b.j[k] as usize] - e.position[b.i[k] as usize]).normalize_or_zero();
                stress(&beam_load_at(e, b, k), axis, &b.stiffness[k])
            })
            .collect()
    }

    /// Signed axial stress of each beam, tension positive [Pa] (`beam_law::axial_stress`; a
    /// partly released beam carries its share).
    pub fn beam_axial_stresses(&self) -> Vec<f64> {
        self.per_beam_stress(axial_stress)
    }

    /// Energy held by the face contacts of the released path beams, `Σ (1 − λ) U_c` [J]
    /// (part of the axial strain energy).
    pub fn face_contact_energy(&self) -> f64 {
        let (e, b) = (&self.elements, &self.beams);
        let Some(c) = &self.crack else { return 0.0 };
        c.beams
            .iter()
            .map(|&k| k as usize)
            .filter(|&k| b.contact[k])
            .map(|k| {
                let u = face_contact(
                    e.position[b.i[k] as usize],
                    e.position[b.j[k] as usize],
                    &b.stiffness[k],
                );
                (1.0 - b.factor[k]) * u.energy.axial
            })
            .fold(0.0, |a, u| a + u)
    }

    /// All energies now [J].
    pub fn energies(&self) -> Energies {
        let mut e = Energies::new(self.kinetic_energy(), self.strain_energy(), self.flows);
        e.contact = self.contact_energy();
        e
    }
}

impl World {
    /// Installs a crack (its path beams found in the current configuration).
    pub fn set_crack(&mut self, crack: Crack) {
        self.beams.contact.iter_mut().for_each(|c| *c = false);
        for &b in &crack.beams {
            self.beams.contact[b as usize] = crack.face_contact;
        }
        self.crack = Some(crack);
        self.take_snapshot();
    }

    /// Drops the direct solver's last factorisation (a dynamic stage moves the configuration
    /// away from it, and a checkpoint does not keep it: a static solve after either starts
    /// from a new one, the same in a resumed run as in one never stopped).
    pub fn forget_factorisation(&mut self) {
        self.static_numeric = None;
    }

    /// Moves the crack front to length `a` [m] at once, releasing the path beams by the
    /// release law in the current configuration, and records the energy removed in the crack
    /// energy D. Forces are recomputed.
    pub fn set_crack_length(&mut self, a: f64) {
        let Some(c) = self.crack.as_mut() else { return };
        let (lo, hi) = (c.length.min(a), c.length.max(a));
        c.length = a;
        let range = c.affected(lo, hi);
        let (released, compressive, axial) = release_to(c, &mut self.beams, &self.elements, range, 0.0);
        self.flows.crack += released;
        self.flows.crack_compressive += compressive;
        self.flows.crack_axial_compressive += axial;
        if released != 0.0 {
            // The stiffness changed where the beams were released: a factorisation of the
            // tangent before it would only slow the next static solve down.
            self.static_numeric = None;
        }
        self.compute_forces();
    }

    /// The crack's part of a step (after the drift, before the forces): a running front
    /// advances by `v dt`; the path beams it passes lose factor, and their energy at the
    /// drift's midpoint, `−Σ U_b(x_{n+½}) Δλ_b`, goes to the crack energy D. Taking the energy
    /// at the midpoint keeps the scheme time-symmetric, so the ledger error stays of second
    /// order in dt (at the end of the drift it would be of first order).
    fn advance_crack(&mut self, dt: f64) {
        let Some(c) = self.crack.as_mut() else { return };
        if !c.running {
            return;
        }
        let a0 = c.length;
        c.length += c.speed * dt;
        let range = c.affected(a0.min(c.length), a0.max(c.length));
        let (released, compressive, axial) = release_to(c, &mut self.beams, &self.elements, range, 0.5 * dt);
        self.flows.crack += released;
        self.flows.crack_compressive += compressive;
        self.flows.crack_axial_compressive += axial;
        c.history.push((self.time + dt, c.length, self.flows.crack));
    }
}

/// Sets the factor of the path beams at positions `range` to the release law at the crack's
/// length; returns the energy removed, `Σ (U_b − U_c,b) (λ_old − λ_new)` [J] (`U_c,b` the
/// face contact's energy of a beam that keeps one, else 0), `U_b` and `U_c,b` taken `back` [s]
/// before the current state along the current velocities (0: the current state), the part
/// of it from beams shorter than their rest length, and of that the axial part [J].
fn release_to(
    c: &Crack,
    beams: &mut BeamSet,
    e: &ElementSet,
    range: std::ops::Range<usize>,
    back: f64,
) -> (f64, f64, f64) {
    let (mut removed, mut compressive, mut axial) = (0.0, 0.0, 0.0);
    for n in range {
        let b = c.beams[n] as usize;
        let new = c.factor(n, c.length);
        let old = beams.factor[b];
        if new != old {
            let at = |k: usize| {
                (
                    e.position[k] - back * e.velocity[k],
                    rotate(e.orientation[k], e.angular_velocity[k], -back),
                )
            };
            let energy = intact_load_with(beams, b, at).energy;
            let (xi, xj) = (at(beams.i[b] as usize).0, at(beams.j[b] as usize).0);
            let kept = if beams.contact[b] {
                face_contact(xi, xj, &beams.stiffness[b]).energy.axial
            } else {
                0.0
            };
            let u = energy.total() - kept;
            removed += u * (old - new);
            if (xj - xi).length() < beams.stiffness[b].l0 {
                compressive += u * (old - new);
                axial += (energy.axial - kept) * (old - new);
            }
            beams.factor[b] = new;
        }
    }
    (removed, compressive, axial)
}

/// How a static relaxation ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relaxation {
    /// steps taken
    pub steps: u64,
    /// largest unbalanced force on a free element over the largest reaction on a held one [-]
    pub residual: f64,
    /// residual below the tolerance
    pub converged: bool,
}

impl World {
    /// The unbalanced-force ratio: the largest |F| on a free element (the free components of
    /// a sliding one) over the largest |F| on a held element [-].
    pub fn residual(&self) -> f64 {
        let e = &self.elements;
        let (mut free, mut held) = (0.0f64, 0.0f64);
        for k in 0..e.len() {
            let f = e.force[k];
            match e.motion[k] {
                Motion::Free => free = free.max(f.length()),
                Motion::Slide { axis, .. } => {
                    let mut g = f;
                    g[axis as usize] = 0.0;
                    free = free.max(g.length());
                    held = held.max(f[axis as usize].abs());
                }
                _ => held = held.max(f.length()),
            }
        }
        if held > 0.0 { free / held } else { free }
    }

    /// Static equilibrium by damped dynamics: runs with viscous damping `rate` [1/s] until the
    /// residual is below `tol`, checking every 50 steps, at most `max_steps` steps. The
    /// damping's dissipation is recorded; the damping setting is restored afterwards.
    pub fn relax(&mut self, rate: f64, tol: f64, max_steps: u64) -> Relaxation {
        let saved = self.damping;
        self.damping = Some(ViscousDamping { rate });
        let start = self.step;
        let mut residual = self.residual();
        while residual >= tol && self.step - start < max_steps && self.status == Status::Running {
            self.run(50);
            residual = self.residual();
        }
        self.damping = saved;
        Relaxation {
            steps: self.step - start,
            residual,
            converged: residual < tol,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::beams::BeamMaterial;
    use crate::dem::crack::{CrackPath, Fronts};
    use crate::dem::platens::Platen;

    fn two_elements() -> World {
        let mut e = ElementSet::default();
        e.push(DVec3::ZERO, 0.5e-3, 1e-6);
        e.push(DVec3::new(1e-3, 0.0, 0.0), 0.5e-3, 1e-6);
        let mut b = BeamSet::default();
        b.connect(
            &e,
            0,
            1,
            &BeamMaterial {
                young: 1e9,
                poisson: 0.3,
                radius_ratio: 0.5,
            },
        );
        World::new(e, b, 0.3)
    }

    /// Two elements whose beam crosses the plane x = 0.5 mm, that beam fully released by a
    /// crack with or without face contact.
    fn released_pair(face_contact: bool) -> World {
        let mut w = two_elements();
        let path = CrackPath::Plane {
            start: DVec3::new(0.5e-3, 0.0, 0.0),
            normal: DVec3::X,
            direction: DVec3::Y,
        };
        let mut c = Crack::new(path, Fronts::One, &w.beams, &w.elements.position, 0.0, 1.0, 1e-3);
        c.face_contact = face_contact;
        w.set_crack(c);
        w.set_crack_length(1.0);
        assert_eq!(w.beams.factor[0], 0.0);
        w
    }

    #[test]
    fn released_faces_with_contact_bounce_apart_and_without_close_in() {
        let approach = |face_contact: bool| {
            let mut w = released_pair(face_contact);
            // A contact lasts π/ω; at a twentieth of the critical step that is about 30
            // steps, so that entering and leaving it costs little energy.
            w.dt = 0.05 * w.dt_critical;
            w.elements.velocity[0].x = 0.01;
            w.elements.velocity[1].x = -0.01;
            let e0 = w.energies().balance();
            let mut closest = f64::INFINITY;
            for _ in 0..20_000 {
                w.run(1);
                closest = closest.min(w.elements.position[1].x - w.elements.position[0].x);
            }
            (w, e0, closest)
        };
        let (w, e0, closest) = approach(true);
        // Elastic rebound: the velocities reversed, the energy kept (the contact's onset and
        // end are where Verlet loses order), and the pair never closer than L0 by more than
        // the contact's static overlap for this kinetic energy, v √(2m/k) · (1 + 5 %).
        let k = w.beams.stiffness[0].k_axial;
        let overlap = 0.02 * (0.5 * 1e-6 / k).sqrt();
        assert!(
            (w.elements.velocity[0].x + 0.01).abs() < 3e-5 && (w.elements.velocity[1].x - 0.01).abs() < 3e-5,
            "{:?}",
            w.elements.velocity
        );
        assert!((w.energies().balance() - e0).abs() < 6e-3 * e0);
        assert!(
            1e-3 - closest < 1.05 * overlap && 1e-3 - closest > 0.9 * overlap,
            "{closest} {overlap}"
        );
        assert_eq!(w.energies().crack, 0.0);
        // Without: nothing stops the two elements; they keep closing at 0.02 m/s.
        let (w, _, closest) = approach(false);
        assert!(1e-3 - closest > 100.0 * overlap, "{closest}");
        assert_eq!(w.elements.velocity[1].x - w.elements.velocity[0].x, -0.02);
    }

    #[test]
    fn releasing_a_pressed_beam_with_face_contact_keeps_its_axial_energy_by_hand() {
        // Pressed by 1 µm and bent: releasing it in steps removes only the bending part, U_b −
        // ½ k_a δ², into D, and the energy stored plus D stays U_b.
        for face_contact in [true, false] {
            let mut w = released_pair(face_contact);
            w.set_crack_length(-1.0);
            assert_eq!(w.beams.factor[0], 1.0);
            w.elements.position[1] = DVec3::new(0.999e-3, 0.0, 0.0);
            w.elements.orientation[1] = DQuat::from_rotation_z(1e-2);
            w.compute_forces();
            let load = w.beam_load(0);
            let (u_b, axial) = (load.energy.total(), load.energy.axial);
            assert!((axial - 0.5 * w.beams.stiffness[0].k_axial * 1e-12).abs() < 1e-9 * axial);
            assert!(load.energy.bending > 0.1 * axial);
            {
                let c = w.crack.as_mut().unwrap();
                c.release_length = 1e-3;
            }
            for a in [-0.25e-3, 0.0, 0.25e-3, 1.0] {
                w.set_crack_length(a);
            }
            assert_eq!(w.beams.factor[0], 0.0);
            let (d, stored) = (w.flows.crack, w.strain_energy().total());
            let kept = if face_contact { axial } else { 0.0 };
            assert!((d - (u_b - kept)).abs() < 1e-12 * u_b, "D {d} against {}", u_b - kept);
            assert!((stored - kept).abs() < 1e-12 * u_b, "stored {stored}");
            assert!((w.face_contact_energy() - kept).abs() < 1e-12 * u_b);
            // The contact pushes the pair apart along the chord and turns nothing.
            let f = w.elements.force[1];
            assert!(
                if face_contact { f.x > 0.0 } else { f.x == 0.0 } && w.elements.torque[1] == DVec3::ZERO,
                "{f} {}",
                w.elements.torque[1]
            );
        }
    }

    #[test]
    fn damping_removes_recorded_energy() {
        let mut w = two_elements();
        w.elements.velocity[1] = DVec3::new(0.01, 0.0, 0.0);
        w.damping = Some(ViscousDamping { rate: 1e5 });
        let e0 = w.energies().balance();
        w.run(500);
        let e = w.energies();
        assert!(e.damping > 0.5 * e0, "damping took {} of {}", e.damping, e0);
        assert!((e.balance() - e0).abs() < 1e-3 * e0);
    }

    #[test]
    fn sliding_grip_work_is_recorded_and_lateral_motion_free() {
        let mut w = two_elements();
        w.elements.motion[0] = Motion::Fixed;
        w.elements.motion[1] = Motion::Slide {
            axis: 0,
            velocity: 1e-3,
        };
        // A sideways push: the grip leaves y free.
        w.elements.velocity[1].y = 1e-3;
        w.refresh_motions();
        w.run(1000);
        let e = w.energies();
        assert!(w.elements.velocity[1].x == 1e-3);
        assert!(w.elements.position[1].y != 0.0, "y is free");
        assert!(e.external_work > 0.0);
        let b0 = 0.5 * w.elements.mass[1] * (1e-6 + 1e-6);
        assert!(
            (e.balance() - b0).abs() < 1e-4 * e.external_work,
            "{} vs {}",
            e.balance(),
            b0
        );
    }

    #[test]
    fn relaxation_reaches_static_equilibrium() {
        let mut w = two_elements();
        w.elements.motion[0] = Motion::Fixed;
        w.elements.position[1].x += 1e-7;
        w.elements.motion[1] = Motion::Slide { axis: 0, velocity: 0.0 };
        w.elements.position[1].y += 1e-8;
        w.refresh_motions();
        w.compute_forces();
        let r = w.relax(1e6, 1e-9, 200_000);
        assert!(r.converged, "{r:?}");
        assert!(
            w.elements.position[1].y.abs() < 1e-11,
            "the bent beam straightened: y = {}",
            w.elements.position[1].y
        );
        assert!(w.energies().damping > 0.0);
    }

    #[test]
    fn element_bounces_off_a_platen_elastically() {
        // A lone element flying at a wall. A contact lasts π/ω; at safety 0.05 that is about
        // 30 steps, so that entering and leaving it costs little energy.
        let mut e = ElementSet::default();
        e.push(DVec3::new(0.0, 0.0, 0.6e-3), 0.5e-3, 1e-6);
        e.velocity[0] = DVec3::new(0.0, 0.0, -0.1);
        let mut w = World::new(e, BeamSet::default(), 0.05);
        w.dt = f64::INFINITY;
        w.dt_critical = f64::INFINITY;
        w.set_platens(vec![Platen {
            origin: DVec3::ZERO,
            normal: DVec3::Z,
            velocity: DVec3::ZERO,
            stiffness: 1e4,
            start: DVec3::ZERO,
        }]);
        // Only the contact sets the step: 2√(m/k) · 0.05.
        assert!((w.dt - 0.05 * 2.0 * (1e-6f64 / 1e4).sqrt()).abs() < 1e-15);
        let e0 = w.energies().balance();
        w.run(3000);
        let v = w.elements.velocity[0].z;
        // Within 0.3 %: the non-smooth onset and end of a contact is where Verlet loses order.
        assert!((v - 0.1).abs() < 3e-3 * 0.1, "rebound {v}");
        assert!((w.energies().balance() - e0).abs() < 6e-3 * e0);
    }

    #[test]
    fn moving_platen_work_is_recorded() {
        let mut w = two_elements();
        w.elements.motion[0] = Motion::Fixed;
        w.refresh_motions();
        // A platen approaching element 1 (at x = 1 mm, radius 0.5 mm) from +x at 1 mm/s.
        w.set_platens(vec![Platen {
            origin: DVec3::new(1.5e-3, 0.0, 0.0),
            normal: DVec3::NEG_X,
            velocity: DVec3::new(-1e-3, 0.0, 0.0),
            stiffness: 1e5,
            start: DVec3::new(1.5e-3, 0.0, 0.0),
        }]);
        w.damping = None;
        w.run(20_000);
        let e = w.energies();
        assert!(e.external_work > 0.0 && e.contact > 0.0 && e.strain() > 0.0);
        // Started at rest with nothing stored: the balance stays at zero.
        assert!(
            e.balance().abs() < 1e-4 * e.external_work,
            "balance {} of work {}",
            e.balance(),
            e.external_work
        );
        // The platen pushes: its force on the specimen points along its normal.
        assert!(w.platen_force[0].x < 0.0);
    }

    #[test]
    fn prescribed_motion_work_is_recorded() {
        let mut w = two_elements();
        w.elements.motion[1] = Motion::Prescribed(DVec3::new(1e-3, 0.0, 0.0));
        w.elements.motion[0] = Motion::Fixed;
        w.refresh_motions();
        w.run(1000);
        let e = w.energies();
        // Pulling a spring from rest: the work done equals the strain energy stored
        // (plus the constant kinetic energy of the driven element).
        assert!(e.external_work > 0.0);
        assert!(
            (e.strain() - e.external_work).abs() < 1e-6 * e.external_work,
            "{} vs {}",
            e.strain(),
            e.external_work
        );
    }
}
