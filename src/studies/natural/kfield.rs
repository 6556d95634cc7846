//! When does a crack start? The K-field plate with a rupture law, loaded quasi-statically
//! (issue 29, item 2; physics.md §9): K_I raised in steps, the outer frame held at Williams'
//! field of the present tip, each step brought to a static equilibrium in which the damage
//! the stresses call for is taken and the body solved again until no beam softens further.
//! The crack starts at the K where no such equilibrium exists: the damage runs on until the
//! tip has left the notch by the run-out length (or the rounds run out). Against
//! K_Ic = √(E′ G_c).

use crate::dem::{CrackPath, Motion, World};
use crate::fracture::KFieldLoad;
use glam::DVec3;

/// How the K ramp goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitiationSettings {
    /// the first K [Pa·√m]
    pub k_first: f64,
    /// each next K is this times the last [-] (> 1): the answer's resolution
    pub k_ratio: f64,
    /// the last K tried [Pa·√m]
    pub k_last: f64,
    /// the static solves' residual [-]
    pub tolerance: f64,
    /// a round changes no factor by more than this: the damage is in equilibrium [-]
    pub settled: f64,
    /// the tip's advance from the notch that counts as a running crack [m]
    pub run_out: f64,
    /// rounds of solve-and-damage at one K before it counts as running [-]
    pub max_rounds: usize,
}

/// One K of the ramp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitiationStep {
    /// K_I [Pa·√m]
    pub k: f64,
    /// beams broken through by then [-]
    pub broken: usize,
    /// the tip's advance from the notch [m]
    pub advance: f64,
    /// rounds of solve-and-damage it took [-]
    pub rounds: usize,
    /// whether the damage settled (false: the crack ran)
    pub settled: bool,
    /// the rupture energy by then [J]
    pub rupture_energy: f64,
}

/// The answer: the ramp, and the K at which the crack ran.
#[derive(Clone, Debug, PartialEq)]
pub struct Initiation {
    /// every K tried, in order
    pub steps: Vec<InitiationStep>,
    /// the first K at which the damage did not settle [Pa·√m] (None: it settled up to `k_last`)
    pub k_init: Option<f64>,
    /// where the beams broke through by the end, each from the notch's tip: along the crack's
    /// direction, then off its plane [m]
    pub breaks: Vec<(f64, f64)>,
}

/// The tip's advance from the notch of length `a0` [m] along the crack path of `world`: the
/// farthest break of the crack grown from the notch's tip (the breaks joined to the tip by a
/// chain of breaks each within three mean element diameters of the next,
/// [`connected_advance`]), measured along the path's direction (0 before any). A beam that
/// breaks ahead of the crack, apart from it, is damage, not the tip; a crack that kinks off
/// the notch's plane is still the crack (on the 20 mm plate it climbs 2 mm off it).
pub fn tip_advance(world: &World, a0: f64) -> f64 {
    let Some((notch, breaks)) = notch_and_breaks(world, a0) else {
        return 0.0;
    };
    let e = &world.elements;
    let link = LINK_DIAMETERS * 2.0 * e.radius.iter().sum::<f64>() / e.len().max(1) as f64;
    let at: Vec<DVec3> = breaks.iter().map(|b| b.at).collect();
    connected_advance(&at, notch.tip, notch.direction, link)
}

/// The notch's tip [m] and its plane's direction and normal (unit) in `world`, whose notch
/// is `a0` [m] long.
struct Notch {
    tip: DVec3,
    direction: DVec3,
    normal: DVec3,
}

/// The notch of `world` (its crack's plane path, `a0` [m] released) and the breaks of its
/// rupture law; None without a plane crack path or a rupture law.
fn notch_and_breaks(world: &World, a0: f64) -> Option<(Notch, &[crate::dem::Break])> {
    let (Some(c), Some(r)) = (&world.crack, &world.rupture) else {
        return None;
    };
    let CrackPath::Plane {
        start,
        normal,
        direction,
    } = c.path
    else {
        return None;
    };
    Some((
        Notch {
            tip: start + a0 * direction,
            direction,
            normal,
        },
        &r.breaks,
    ))
}

/// The link length of [`tip_advance`]'s crack, in mean element diameters [-].
const LINK_DIAMETERS: f64 = 3.0;

/// How far the crack grown from `tip` [m] reaches beyond it along `direction` (unit) [m]:
/// the breaks at `at` [m] within `link` [m] of the tip or of a break already joined, joined
/// in any order; 0 where none is.
pub fn connected_advance(at: &[DVec3], tip: DVec3, direction: DVec3, link: f64) -> f64 {
    let mut joined = vec![false; at.len()];
    let mut frontier = vec![tip];
    let mut far = 0.0f64;
    while let Some(p) = frontier.pop() {
        for (k, &x) in at.iter().enumerate() {
            if !joined[k] && (x - p).length() <= link {
                joined[k] = true;
                far = far.max((x - tip).dot(direction));
                frontier.push(x);
            }
        }
    }
    far
}

/// Puts the held elements of `world` at `field` (its K) around the tip at crack length `a`
/// [m]; with `from`, the field the body is at now, moves the free ones by the change of the
/// field too (a first guess for the solve). The strain energy it adds is booked as work.
fn place(world: &mut World, field: &KFieldLoad, a: f64, from: Option<&KFieldLoad>) {
    world.impose(|e| {
        for k in 0..e.len() {
            let x0 = e.reference[k];
            let to = x0 + field.displacement(x0, a);
            if e.motion[k] == Motion::Fixed {
                e.position[k] = to;
            } else if let Some(from) = from {
                e.position[k] += to - (x0 + from.displacement(x0, a));
            }
        }
    });
}

/// Loads the K-field plate `start` (at rest, its notch of length `a0` [m] released, its frame
/// held, a rupture law on) through the ramp of `s`, `field` giving the field's shape (its K
/// is replaced). `progress` hears each step as it is done. Fails where a static solve is
/// refused.
pub fn kfield_initiation(
    start: &World,
    field: &KFieldLoad,
    a0: f64,
    s: &InitiationSettings,
    progress: &mut dyn FnMut(&InitiationStep),
) -> Result<Initiation, String> {
    assert!(s.k_ratio > 1.0 && s.k_first > 0.0, "a rising ramp");
    let mut w = start.clone();
    let mut at = KFieldLoad { k: 0.0, ..*field };
    let mut a = a0;
    let mut steps = Vec::new();
    let mut k = s.k_first;
    while k <= s.k_last * (1.0 + 1e-12) {
        let to = KFieldLoad { k, ..*field };
        place(&mut w, &to, a, Some(&at));
        at = to;
        let (mut rounds, mut settled) = (0, false);
        while rounds < s.max_rounds {
            rounds += 1;
            let solve = w.solve_static(s.tolerance, 1_000_000);
            if let Some(why) = solve.refused {
                return Err(format!("K = {k:e} Pa·√m, round {rounds}: {why}"));
            }
            if w.rupture_at_rest().1 <= s.settled {
                settled = true;
                break;
            }
            let advance = tip_advance(&w, a0);
            if advance > s.run_out {
                break;
            }
            // The frame follows the tip: the field of an unbounded body, whose energy release
            // rate does not change with the crack's length.
            let a_new = a0 + advance;
            if a_new != a {
                place(&mut w, &at, a_new, None);
                a = a_new;
            }
        }
        let step = InitiationStep {
            k,
            broken: w.rupture.as_ref().map_or(0, |r| r.broken()),
            advance: tip_advance(&w, a0),
            rounds,
            settled,
            rupture_energy: w.ledger.rupture(),
        };
        progress(&step);
        steps.push(step);
        if !settled {
            return Ok(Initiation {
                steps,
                k_init: Some(k),
                breaks: breaks_from_tip(&w, a0),
            });
        }
        k *= s.k_ratio;
    }
    Ok(Initiation {
        steps,
        k_init: None,
        breaks: breaks_from_tip(&w, a0),
    })
}

/// Where the beams of `world` broke through, from the tip of its notch of length `a0` [m]:
/// (along the crack's direction, off its plane) [m]; none without a plane crack path and a
/// rupture law.
fn breaks_from_tip(world: &World, a0: f64) -> Vec<(f64, f64)> {
    let Some((n, breaks)) = notch_and_breaks(world, a0) else {
        return Vec::new();
    };
    breaks
        .iter()
        .map(|b| ((b.at - n.tip).dot(n.direction), (b.at - n.tip).dot(n.normal)))
        .collect()
}

/// The lattice's own static energy release rate under the field `field` (its K) with the
/// tip at `a0` [m], as a share of the continuum's `K²/E′` (`e_prime` [Pa]) [-]: the
/// notched plate `start` (at rest, a rupture law on, which static solves hold) put at the
/// field, and its crack grown quasi-statically by `growth` [m] in `increments` steps, the
/// frame following the tip; −ΔΠ over the area grown. A lattice stiffer than the continuum
/// the field was computed for releases more at the same K (about its stiffness over the
/// continuum's), so the crack starts where this share times (K/K_Ic)² is 1, if the lattice
/// dissipates G_c. Fails where a static solve is refused.
pub fn release_share(
    start: &World,
    field: &KFieldLoad,
    a0: f64,
    growth: f64,
    increments: u32,
    tolerance: f64,
    e_prime: f64,
) -> Result<f64, String> {
    let mut w = start.clone();
    let rest = KFieldLoad { k: 0.0, ..*field };
    place(&mut w, field, a0, Some(&rest));
    if let Some(why) = w.solve_static(tolerance, 1_000_000).refused {
        return Err(format!("the plate at K = {:e} Pa·√m: {why}", field.k));
    }
    let lengths = crate::fracture::growth_lengths(a0, a0 + growth, increments, &[]);
    let points = crate::fracture::quasi_static_growth(
        &w,
        &lengths,
        tolerance,
        &crate::fracture::GrowthLoading::FollowTip(*field),
        &|_, _| {},
    )
    .map_err(|i| i.to_string())?;
    let (first, last) = (points.first().ok_or("no growth")?, points.last().ok_or("no growth")?);
    let released: f64 = points[1..].iter().map(|p| p.release).sum();
    Ok(released / (last.area - first.area) / (field.k * field.k / e_prime))
}

/// The toughness the lattice is given, `K_Ic = √(E′ G_c)` [Pa·√m], with `E′ = E` in plane
/// stress and `E/(1 − ν²)` in plane strain (`young` [Pa], `poisson` [-], `fracture_energy`
/// [J/m²]).
pub fn expected_toughness(young: f64, poisson: f64, fracture_energy: f64, plane_strain: bool) -> f64 {
    let e_prime = if plane_strain {
        young / (1.0 - poisson * poisson)
    } else {
        young
    };
    (e_prime * fracture_energy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tip_is_the_farthest_break_joined_to_the_notch() {
        // Breaks every 0.2 mm from the notch's tip to 1 mm on, and two beyond a gap: one 3 mm
        // on (damage ahead, not joined at a 0.5 mm link) and one 0.4 mm behind the last of the
        // chain's (joined). The crack reaches 1 mm; with a 3 mm link it reaches the far one.
        let tip = DVec3::new(20e-3, 20e-3, 0.0);
        let x = DVec3::X;
        let mut at: Vec<DVec3> = (1..=5).map(|k| tip + x * (k as f64 * 0.2e-3)).collect();
        at.push(tip + x * 4e-3);
        at.push(tip + x * 0.6e-3 + DVec3::Y * 0.4e-3);
        assert!((connected_advance(&at, tip, x, 0.5e-3) - 1e-3).abs() < 1e-12);
        assert!((connected_advance(&at, tip, x, 3e-3) - 4e-3).abs() < 1e-12);
        assert_eq!(connected_advance(&at[5..6], tip, x, 0.5e-3), 0.0);
        assert_eq!(connected_advance(&[], tip, x, 0.5e-3), 0.0);
    }

    #[test]
    fn toughness_by_hand() {
        // E = 4.5 GPa, G_c = 32 J/m²: plane stress √(1.44e11) = 3.795e5; plane strain with
        // ν = 0.25: E′ = 4.8 GPa, √(1.536e11) = 3.919e5 Pa·√m.
        assert!((expected_toughness(4.5e9, 0.25, 32.0, false) - 1.44e11f64.sqrt()).abs() < 1e-6);
        assert!((expected_toughness(4.5e9, 0.25, 32.0, true) - 1.536e11f64.sqrt()).abs() < 1e-6);
    }
}
