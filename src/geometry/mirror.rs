//! A mirror plane for packings: one side of a symmetric domain is packed, then reflected, so
//! that the lattice is symmetric about the plane (issue 30, lever 2). A crack on that plane
//! then runs exactly on it, and a model of one side with symmetry conditions can be checked
//! against the whole.
//!
//! An element may not come nearer the plane than its radius (it would overlap its own image);
//! two elements of one side that do not overlap cannot overlap each other's images either
//! (the image lies at least as far away), so the plane acts on the packing as a wall. That
//! leaves a layer a radius deep on each side without centres, and fewer beams cross the plane
//! than cross a plane through a random packing (a third of them on the Rt = 0.08 sphere at 2
//! through: a weak plane, measured in the README).

use glam::DVec3;

/// A plane through `point` with unit `normal`; the packed side is the one the normal points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    /// a point of the plane [m]
    pub point: DVec3,
    /// unit normal, towards the packed side
    pub normal: DVec3,
}

impl Mirror {
    /// Signed distance of `x` from the plane, positive on the packed side [m].
    pub fn side(&self, x: DVec3) -> f64 {
        (x - self.point).dot(self.normal)
    }

    /// The image of `x` [m].
    pub fn reflect(&self, x: DVec3) -> DVec3 {
        x - 2.0 * self.side(x) * self.normal
    }

    /// The nearest point to `x` at least `margin` on the packed side [m].
    pub fn keep_off(&self, x: DVec3, margin: f64) -> DVec3 {
        let s = self.side(x);
        if s < margin { x + (margin - s) * self.normal } else { x }
    }
}

/// The elements `centres`, `radii` (one side) followed by their images; element `k < n` has
/// image `k + n`.
pub fn reflected(centres: &[DVec3], radii: &[f64], m: &Mirror) -> (Vec<DVec3>, Vec<f64>) {
    let c = centres
        .iter()
        .copied()
        .chain(centres.iter().map(|x| m.reflect(*x)))
        .collect();
    let r = radii.iter().chain(radii).copied().collect();
    (c, r)
}

/// The pairs and their images (`image[k]`: the element that is `k`'s image), each once,
/// sorted with `i < j`: a beam rule applied to a symmetric set of points may break a tie
/// (points on a common sphere) differently on the two sides, and this restores the symmetry.
pub fn symmetric_pairs(pairs: &[(usize, usize)], image: &[usize]) -> Vec<(usize, usize)> {
    let order = |(i, j): (usize, usize)| if i < j { (i, j) } else { (j, i) };
    let mut all: Vec<(usize, usize)> = pairs
        .iter()
        .flat_map(|&(i, j)| [order((i, j)), order((image[i], image[j]))])
        .collect();
    all.sort_unstable();
    all.dedup();
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_and_margin_by_hand() {
        let m = Mirror {
            point: DVec3::new(1.0, 0.0, 0.0),
            normal: DVec3::X,
        };
        assert_eq!(m.side(DVec3::new(3.0, 5.0, 0.0)), 2.0);
        assert_eq!(m.reflect(DVec3::new(3.0, 5.0, -1.0)), DVec3::new(-1.0, 5.0, -1.0));
        assert_eq!(m.keep_off(DVec3::new(1.2, 2.0, 0.0), 0.5), DVec3::new(1.5, 2.0, 0.0));
        assert_eq!(m.keep_off(DVec3::new(4.0, 2.0, 0.0), 0.5), DVec3::new(4.0, 2.0, 0.0));
        let (c, r) = reflected(&[DVec3::new(2.0, 0.0, 0.0)], &[0.5], &m);
        assert_eq!(c, vec![DVec3::new(2.0, 0.0, 0.0), DVec3::ZERO]);
        assert_eq!(r, vec![0.5, 0.5]);
    }

    #[test]
    fn a_pair_brings_its_image() {
        // Elements 0, 1 and their images 2, 3: a beam 0–3 (across the plane) brings 1–2.
        let image = [2, 3, 0, 1];
        assert_eq!(
            symmetric_pairs(&[(3, 0), (0, 1)], &image),
            vec![(0, 1), (0, 3), (1, 2), (2, 3)]
        );
        assert_eq!(
            symmetric_pairs(&[(0, 2)], &image),
            vec![(0, 2)],
            "an element to its own image"
        );
    }
}
