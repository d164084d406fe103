//! SO(3) helpers for orientation residuals: an accurate log map and the inverse left Jacobian.
//!
//! The derivations are in `docs/design.md` ("Orientation residual").

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The skew-symmetric cross-product matrix `[v]×`, with `[v]× w = v × w`.
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The rotation vector φ (axis · angle, angle in [0, π]) of a unit quaternion.
///
/// Uses `2·atan2(|v|, w)` rather than `2·acos(w)`, which loses half the digits for small
/// angles (with w ≥ 0 the first-quadrant kernel of `trig`, within 4 ulps of the platform's
/// `atan2`); a series below `|v| = 1e-8` avoids dividing by `|v|`.
#[inline]
pub fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let c = q.as_ref().coords; // (x, y, z, w)
    let (mut w, mut v) = (c.w, Vector3::new(c.x, c.y, c.z));
    if w < 0.0 {
        w = -w;
        v = -v;
    }
    let n = v.norm();
    if n < 1e-8 {
        // θ/n = 2·atan2(n, w)/n = (2/w)(1 − n²/(3w²) + …); w ≈ 1 here.
        v * (2.0 / w) * (1.0 - n * n / (3.0 * w * w))
    } else {
        v * (2.0 * crate::trig::atan2_first_quadrant(n, w) / n)
    }
}

/// The inverse of the left Jacobian of SO(3) at φ:
/// `J_l⁻¹(φ) = I − ½[φ]× + (1/θ² − cot(θ/2)/(2θ)) [φ]×²`, θ = |φ|.
///
/// It maps a small world-frame rotation δ applied on the left, `exp(δ)·exp(φ)`, to the change of
/// the rotation vector: `log(exp(δ) exp(φ)) ≈ φ + J_l⁻¹(φ) δ`. Written with cot(θ/2) it stays
/// finite up to θ = π (where `(1 + cos θ)/sin θ` would be 0/0), and a Taylor series is used for
/// small θ where the two terms of the coefficient cancel.
#[inline]
pub fn left_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    left_jacobian_inverse_with(phi, |t| (0.5 * t).cos() / (0.5 * t).sin())
}

/// [`left_jacobian_inverse`] at `φ = log(q)`, with cot(θ/2) read off the unit quaternion
/// `q = (w, v)` as `|w| / |v|` instead of computed by `cos` and `sin` (θ/2 = atan2(|v|, |w|)
/// for the rotation [`log`] returns). One trigonometric pair fewer per Jacobian of an orientation
/// goal.
#[inline]
pub fn left_jacobian_inverse_at(phi: &Vector3<f64>, q: &UnitQuaternion<f64>) -> Matrix3<f64> {
    let c = q.as_ref().coords;
    left_jacobian_inverse_with(phi, |_| c.w.abs() / Vector3::new(c.x, c.y, c.z).norm())
}

#[inline]
fn left_jacobian_inverse_with(phi: &Vector3<f64>, cot_half: impl FnOnce(f64) -> f64) -> Matrix3<f64> {
    let t2 = phi.norm_squared();
    let t = t2.sqrt();
    let coef = if t < 1e-2 { 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 } else { 1.0 / t2 - cot_half(t) / (2.0 * t) };
    // [φ]×² = φφᵀ − θ²I: the square without a 3×3 product.
    let (x, y, z) = (phi.x, phi.y, phi.z);
    let d = 1.0 - coef * t2;
    let (hx, hy, hz) = (0.5 * x, 0.5 * y, 0.5 * z);
    let (cxy, cxz, cyz) = (coef * x * y, coef * x * z, coef * y * z);
    Matrix3::new(
        d + coef * x * x,
        cxy + hz,
        cxz - hy,
        cxy - hz,
        d + coef * y * y,
        cyz + hx,
        cxz + hy,
        cyz - hx,
        d + coef * z * z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn log_inverts_from_scaled_axis_including_tiny_and_near_pi() {
        for phi in [
            Vector3::new(1e-12, -2e-12, 3e-12),
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(0.0, 0.0, std::f64::consts::PI - 1e-6),
            Vector3::new(1.0, 1.0, 1.0).normalize() * (std::f64::consts::PI - 1e-9),
        ] {
            let q = UnitQuaternion::from_scaled_axis(phi);
            assert_relative_eq!(log(&q), phi, epsilon = 1e-12, max_relative = 1e-9);
        }
    }

    /// The quaternion form of cot(θ/2) gives the same matrix as the trigonometric one, over
    /// angles from the series' edge up to π (and for q and −q, which are the same rotation).
    #[test]
    fn jl_inverse_from_the_quaternion_equals_the_trigonometric_form() {
        for k in 0..200 {
            let angle = 1e-2 + (std::f64::consts::PI - 1e-2 - 1e-9) * k as f64 / 199.0;
            let axis = Vector3::new(0.3, -0.5 + 0.01 * k as f64, 0.8).normalize();
            let q = UnitQuaternion::from_scaled_axis(axis * angle);
            for q in [q, UnitQuaternion::new_unchecked(-q.into_inner())] {
                let phi = log(&q);
                assert_relative_eq!(left_jacobian_inverse_at(&phi, &q), left_jacobian_inverse(&phi), epsilon = 1e-9);
            }
        }
    }

    #[test]
    fn jl_inverse_matches_finite_difference_of_log() {
        // Reference: central differences of log(exp(δ) exp(φ)) in δ.
        let h = 1e-6;
        for phi in [
            Vector3::new(0.3, -0.2, 0.5),
            Vector3::new(1e-5, 2e-5, 0.0),
            Vector3::new(0.0, 1.0, 0.0) * (std::f64::consts::PI - 1e-2),
        ] {
            let q = UnitQuaternion::from_scaled_axis(phi);
            let m = left_jacobian_inverse(&phi);
            for k in 0..3 {
                let mut d = Vector3::zeros();
                d[k] = h;
                let plus = log(&(UnitQuaternion::from_scaled_axis(d) * q));
                let minus = log(&(UnitQuaternion::from_scaled_axis(-d) * q));
                let col = (plus - minus) / (2.0 * h);
                assert_relative_eq!(col, m.column(k).into_owned(), epsilon = 1e-6);
            }
        }
    }
}
