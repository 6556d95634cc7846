//! What a world holds now, read without changing it: kinetic, strain and contact energies
//! (summed in fixed-size chunks, so that they do not depend on the thread count), each beam's
//! load and stresses, and the snapshot of every energy that the ledger's balance is taken of.

use super::beam_law::{BeamLoad, BeamStiffness, StrainEnergy};
use super::energy::Energies;
use super::face_contact::face_contact;
use super::forces::beam_load_at;
use super::section::{self, axial_stress, max_normal_stress};
use super::world::{SUM_CHUNK, World};
use glam::DVec3;
use rayon::prelude::*;

/// The loads in one beam's section ([`World::beam_section_loads`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionLoad {
    /// axial force N, tension positive [N]
    pub axial_force: f64,
    /// bending moment at the end where it is larger, magnitude [N·m]
    pub bending_moment: f64,
    /// axial stress N/A, tension positive [Pa]
    pub axial_stress: f64,
}

impl World {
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
    fn per_beam_stress(&self, stress: fn(&BeamLoad, DVec3, &BeamStiffness) -> f64) -> Vec<f64> {
        let (e, b) = (&self.elements, &self.beams);
        (0..b.len())
            .into_par_iter()
            .map(|k| {
                let axis = (e.position[b.j[k] as usize] - e.position[b.i[k] as usize]).normalize_or_zero();
                stress(&beam_load_at(e, b, k), axis, &b.stiffness[k])
            })
            .collect()
    }

    /// Signed axial stress of each beam, tension positive [Pa] (`section::axial_stress`; a
    /// partly released beam carries its share).
    pub fn beam_axial_stresses(&self) -> Vec<f64> {
        self.per_beam_stress(axial_stress)
    }

    /// The section loads of each beam now, release factors applied: axial force, bending
    /// moment and axial stress ([`SectionLoad`]).
    pub fn beam_section_loads(&self) -> Vec<SectionLoad> {
        let (e, b) = (&self.elements, &self.beams);
        (0..b.len())
            .into_par_iter()
            .map(|k| {
                let axis = (e.position[b.j[k] as usize] - e.position[b.i[k] as usize]).normalize_or_zero();
                let load = beam_load_at(e, b, k);
                SectionLoad {
                    axial_force: section::axial_force(&load, axis),
                    bending_moment: section::bending_moment(&load, axis),
                    axial_stress: axial_stress(&load, axis, &b.stiffness[k]),
                }
            })
            .collect()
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
        let mut e = Energies::new(self.kinetic_energy(), self.strain_energy(), &self.ledger);
        e.contact = self.contact_energy();
        e
    }

    /// Kinetic energy, translational and rotational [J].
    pub fn kinetic_total(&self) -> f64 {
        let (t, r) = self.kinetic_energy();
        t + r
    }

    /// Strain plus contact energy [J].
    pub fn elastic_energy(&self) -> f64 {
        self.strain_energy().total() + self.contact_energy()
    }

    /// The potential energy Π = strain + contact − external work [J]: what a quasi-static
    /// growth at fixed loading releases, −ΔΠ.
    pub fn potential(&self) -> f64 {
        self.elastic_energy() - self.ledger.external_work()
    }
}
