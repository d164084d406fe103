//! Overflow-free norms and normalisation, and the ranges kinetik's numbers are kept in.
//!
//! Squaring is where f64 overflows first: `‖(1e160, 0, 0)‖` is `inf` when computed as
//! `√(x² + y² + z²)`, though its value is finite. These helpers scale by the largest magnitude
//! first where the plain formula overflows (LAPACK's `dnrm2` idea), so a finite input gives a
//! finite, correctly rounded-to-a-few-ulps result.
//!
//! The ranges: kinetik refuses lengths (joint origins, prismatic limits and values, target
//! coordinates) beyond [`LENGTH_LIMIT`] and rigs with more than [`MAX_DOF`] parameters, so that
//! forward kinematics (a sum of at most `MAX_DOF` + 1 translations) and every squared residual
//! stay finite; see `docs/reliability.md`.

use nalgebra::{Quaternion, Unit, UnitQuaternion, Vector3};

/// The largest magnitude a length may have, in metres (or rig units): 1e100. A chain of
/// [`MAX_DOF`] joints then reaches at most about 1e104, whose square (1e208) is finite with room
/// for goal weights.
pub const LENGTH_LIMIT: f64 = 1e100;

/// The most parameters a rig may have: 2000, far above any robot or character (a humanoid with
/// hands has about 60). The dense solvers hold n × n matrices (JᵀJ and its factor, 32 MB each
/// at this size); a larger rig is refused when it is built, before anything that size exists.
pub const MAX_DOF: usize = 2000;

/// `‖v‖` without overflow or underflow: the plain formula where it is safe, else scaled by
/// `max |vᵢ|`. NaN in, NaN out.
#[inline]
pub fn norm(v: &[f64]) -> f64 {
    let plain = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    // Below 1e-140 the squares may have lost digits to underflow.
    if plain_is_safe(plain) || v.iter().all(|x| *x == 0.0) {
        return plain;
    }
    let m = v.iter().fold(0.0f64, |m, x| if x.is_nan() || m.is_nan() { f64::NAN } else { m.max(x.abs()) });
    if !m.is_finite() {
        return m; // NaN, or an infinite entry
    }
    m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

/// `‖v‖` of a 3-vector without overflow (see [`norm`]).
#[inline]
pub fn norm3(v: &Vector3<f64>) -> f64 {
    norm(v.as_slice())
}

/// Whether `‖v‖` computed plainly is exact to rounding: finite and not near underflow.
fn plain_is_safe(n: f64) -> bool {
    n.is_finite() && n >= 1e-140
}

/// `v / ‖v‖`, computed without overflow; `None` for a zero, NaN or infinite vector. Where the
/// plain formula is safe its result is returned bit for bit (as nalgebra's `Unit::new_normalize`).
pub fn normalize3(v: &Vector3<f64>) -> Option<Unit<Vector3<f64>>> {
    let m = v.amax();
    if !(m.is_finite() && m > 0.0) || v.iter().any(|x| x.is_nan()) {
        return None;
    }
    if plain_is_safe(v.norm()) {
        return Some(Unit::new_normalize(*v));
    }
    let s = v / m; // largest entry ±1: its norm is in [1, √3]
    Some(Unit::new_normalize(s))
}

/// The unit quaternion of `q`, normalised without overflow (`(1e160, 0, 0, 0)` is the
/// identity); `None` for a zero, NaN or infinite quaternion. Where the plain formula is safe its
/// result is nalgebra's `UnitQuaternion::from_quaternion`, bit for bit.
pub fn normalize_quaternion(q: &Quaternion<f64>) -> Option<UnitQuaternion<f64>> {
    let c = q.coords;
    let m = c.amax();
    if !(m.is_finite() && m > 0.0) || c.iter().any(|x| x.is_nan()) {
        return None;
    }
    if plain_is_safe(c.norm()) {
        return Some(UnitQuaternion::from_quaternion(*q));
    }
    Some(UnitQuaternion::from_quaternion(Quaternion::from(c / m)))
}

/// The largest of `values`, NaN if any is NaN (unlike `fold(0.0, f64::max)`, which drops NaN),
/// and 0 for none: for summaries such as "the largest goal error".
pub fn max_or_nan(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |m, x| if m.is_nan() || x.is_nan() { f64::NAN } else { m.max(x) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norms_of_huge_and_tiny_vectors_are_finite_and_exact_to_ulps() {
        // Reference: ‖(3, 4)·s‖ = 5s exactly, for any scale s.
        for s in [1e-300, 1e-160, 1.0, 1e154, 1e160, 1e300] {
            let n = norm(&[3.0 * s, 4.0 * s]);
            assert!(((n - 5.0 * s) / (5.0 * s)).abs() < 4.0 * f64::EPSILON, "scale {s}: {n}");
        }
        assert!(!norm(&[f64::MAX, f64::MAX]).is_finite(), "√2·MAX is not representable");
        assert!(norm(&[1e308, 1e308, 0.0]).is_finite());
        assert!(norm(&[f64::NAN, 1e300, 1e300]).is_nan());
        assert_eq!(norm(&[f64::INFINITY, 1e300]), f64::INFINITY);
        assert_eq!(norm(&[]), 0.0);
    }

    #[test]
    fn normalisation_survives_huge_components() {
        let a = normalize3(&Vector3::new(0.0, 1e200, 1e200)).expect("a direction");
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((a.into_inner() - Vector3::new(0.0, h, h)).amax() < 1e-15);
        assert!(normalize3(&Vector3::zeros()).is_none());
        assert!(normalize3(&Vector3::new(f64::NAN, 1.0, 0.0)).is_none());
        let q = normalize_quaternion(&Quaternion::new(1e160, 0.0, 0.0, 0.0)).expect("the identity");
        assert!((q.coords - UnitQuaternion::identity().coords).amax() < 1e-15);
        assert!(normalize_quaternion(&Quaternion::new(0.0, 0.0, 0.0, 0.0)).is_none());
        // Ordinary input: nalgebra's own result, bit for bit (results must not move by an ulp).
        let q = Quaternion::new(0.3, -0.1, 0.7, 0.2);
        assert_eq!(normalize_quaternion(&q).unwrap(), UnitQuaternion::from_quaternion(q));
        let v = Vector3::new(0.3, -0.1, 0.7);
        assert_eq!(normalize3(&v).unwrap(), Unit::new_normalize(v));
        // Tiny input, below the plain formula's safe range, is scaled too.
        let tiny = normalize3(&Vector3::new(3e-200, 4e-200, 0.0)).unwrap();
        assert!((tiny.into_inner() - Vector3::new(0.6, 0.8, 0.0)).amax() < 1e-15);
    }

    #[test]
    fn max_keeps_nan() {
        assert!(max_or_nan([1.0, f64::NAN, 2.0]).is_nan());
        assert_eq!(max_or_nan([1.0, 3.0, 2.0]), 3.0);
        assert_eq!(max_or_nan(std::iter::empty()), 0.0);
    }
}
