//! The world's own tests: face contact across released faces, damping and the work of
//! grips, platens and prescribed motions booked in the ledger, relaxation to equilibrium.

use super::*;
use crate::dem::beams::BeamMaterial;
use crate::dem::crack::{CrackPath, Fronts};
use crate::dem::params::ViscousDamping;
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
        w.params.dt = 0.05 * w.params.dt_critical;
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
        let (d, stored) = (w.ledger.crack(), w.strain_energy().total());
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
    w.params.damping = Some(ViscousDamping { rate: 1e5 });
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
    w.params.dt = f64::INFINITY;
    w.params.dt_critical = f64::INFINITY;
    w.set_platens(vec![Platen {
        origin: DVec3::ZERO,
        normal: DVec3::Z,
        velocity: DVec3::ZERO,
        stiffness: 1e4,
        start: DVec3::ZERO,
    }]);
    // Only the contact sets the step: 2√(m/k) · 0.05.
    assert!((w.params.dt - 0.05 * 2.0 * (1e-6f64 / 1e4).sqrt()).abs() < 1e-15);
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
    w.params.damping = None;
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
