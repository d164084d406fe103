//! `sin` and `cos` of one angle, inlined into forward kinematics, and the first-quadrant
//! `atan2` of the orientation residual's log map.
//!
//! Every revolute joint of every FK pass needs the sine and cosine of half its angle. The
//! platform's `sincos` is an opaque call (about a hundred instructions in glibc), so the passes'
//! independent angles cannot overlap with the quaternion products around them. This version is
//! a few dozen instructions the compiler inlines: a reduction by π/2 in three parts (Cody and
//! Waite) and Taylor polynomials on [−π/4, π/4]. The derivation and its error bound are in
//! `docs/design.md` ("Sine and cosine in FK"); the tests hold it to 2 ulps of the platform's
//! values over the joints' range, and beyond `REDUCED_LIMIT` the platform's function is used.

/// Beyond this |x| the three-part reduction is not exact enough: the platform's `sin_cos`.
const REDUCED_LIMIT: f64 = 1e5;

/// π/2 in three parts: `P1` and `P2` have 33 significant bits, so `k·P1` and `k·P2` are exact
/// for |k| < 2¹⁷ (|x| ≤ `REDUCED_LIMIT`); `P3` is the rest rounded to f64.
const P1: f64 = 1.570_796_326_734_125_6;
const P2: f64 = 6.077_100_506_303_966e-11;
const P3: f64 = 2.022_266_248_795_950_6e-21;

/// 1.5 · 2⁵²: adding and subtracting it rounds a float below 2⁵¹ to the nearest integer (ties
/// to even) without a libm call (x86-64's baseline has no rounding instruction).
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > REDUCED_LIMIT {
        return x.sin_cos(); // large, infinite or NaN
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let (s, c) = kernel(r);
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `(sin r, cos r)` for |r| ≤ π/4 (a little beyond is fine): Taylor series to r¹⁷ and r¹⁸,
/// whose remainders are below 1e-19 there, in z = r² by Estrin's scheme (a shorter dependency
/// chain than Horner's).
#[inline]
fn kernel(r: f64) -> (f64, f64) {
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    // sin r = r + r·z·S(z), S = Σ (−1)^(k+1) z^(k−1) / (2k+1)!, k = 1..8.
    let s = (-1.666_666_666_666_666_6e-1 + 8.333_333_333_333_333e-3 * z)
        + (-1.984_126_984_126_984e-4 + 2.755_731_922_398_589_3e-6 * z) * z2
        + ((-2.505_210_838_544_172e-8 + 1.605_904_383_682_161_3e-10 * z)
            + (-7.647_163_731_819_816e-13 + 2.811_457_254_345_520_6e-15 * z) * z2)
            * z4;
    // cos r = 1 − z/2 + z²·C(z), C = Σ (−1)^k z^(k−2) / (2k)!, k = 2..9.
    let c = (4.166_666_666_666_666_4e-2 - 1.388_888_888_888_889e-3 * z)
        + (2.480_158_730_158_73e-5 - 2.755_731_922_398_589e-7 * z) * z2
        + ((2.087_675_698_786_81e-9 - 1.147_074_559_772_972_5e-11 * z)
            + (4.779_477_332_387_385e-14 - 1.561_920_696_858_622_5e-16 * z) * z2)
            * z4;
    (r + r * z * s, (1.0 - 0.5 * z) + z2 * c)
}

/// `atan(j/8)` for j = 0..=8, correctly rounded (computed to 200 bits with mpmath).
const ATAN_EIGHTHS: [f64; 9] = [
    0.0,
    0.124_354_994_546_761_44,
    0.244_978_663_126_864_14,
    0.358_770_670_270_572_25,
    0.463_647_609_000_806_1,
    0.558_599_315_343_562_4,
    0.643_501_108_793_284_4,
    0.718_829_999_621_624_5,
    std::f64::consts::FRAC_PI_4,
];

/// `atan2(y, x)` for `y ≥ 0` and `x ≥ 0` (the first quadrant: all [`log`](crate::so3::log)
/// needs, with `y = |v|` and `x = |w|` of a quaternion). The platform's `atan2` is an opaque
/// call of about 130 instructions; this is a few dozen, inlined. By the half-angle identity
/// `atan2(y, x) = 2·atan(t)` with `t = y / (√(x² + y²) + x) ∈ [0, 1]`, no branch on which of
/// x and y is larger; then `atan t = atan(c) + atan(u)` with `c` the nearest eighth and
/// `u = (t − c) / (1 + t·c)`, |u| ≤ 1/16, where a Taylor series to u¹³ has a remainder below
/// 1e-18 relative. Valid for radii √(x² + y²) from about 1e-154 to 1e154, where x² + y²
/// neither underflows nor overflows (a quaternion's is 1); `(0, 0)` gives NaN (the log map
/// never asks). Derivation and error bound: `docs/design.md` ("The log map's atan2").
#[inline]
pub(crate) fn atan2_first_quadrant(y: f64, x: f64) -> f64 {
    debug_assert!(!(x < 0.0 || y < 0.0), "atan2_first_quadrant({y}, {x}): outside the first quadrant");
    let h = (x * x + y * y).sqrt();
    2.0 * atan_unit(y / (h + x))
}

/// `atan t` for `t ∈ [0, 1]` (a little beyond 1 from rounding is fine).
#[inline]
fn atan_unit(t: f64) -> f64 {
    let j = (t * 8.0 + ROUND) - ROUND; // the nearest integer, 0..=8
    let c = 0.125 * j;
    // t − c is exact (Sterbenz) wherever c ≠ 0; for c = 0, u = t.
    let u = (t - c) / (1.0 + t * c);
    let z = u * u;
    let z2 = z * z;
    // atan u = u + u·z·A(z), A = Σ (−1)^k z^(k−1) / (2k+1), k = 1..6, by Estrin's scheme.
    let a = (-1.0 / 3.0 + z / 5.0) + (-1.0 / 7.0 + z / 9.0) * z2 + (-1.0 / 11.0 + z / 13.0) * (z2 * z2);
    ATAN_EIGHTHS[(j as usize).min(8)] + (u + u * z * a)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The larger of a worst error so far and a new one, where a NaN error wins (`f64::max`
    /// would drop it, and a kernel returning NaN would pass).
    fn worse(worst: f64, e: f64) -> f64 {
        if e <= worst { worst } else { e }
    }

    /// Distance in units in the last place between two finite floats of the same sign (or
    /// both tiny): the reference is the platform's correctly rounded-to-an-ulp `sin_cos`.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let scale = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        (a - b).abs() / (scale * f64::EPSILON)
    }

    /// The kernel agrees with the platform's `sin_cos` to 2 ulps (relative to the larger of the
    /// two) over the half-angles of joints within ±4π, densely, and in both directions past
    /// every quadrant boundary; and equals it exactly beyond the reduction's range.
    #[test]
    fn sin_cos_agrees_with_the_platform_to_two_ulps() {
        let mut worst: f64 = 0.0;
        let n = 400_000;
        for i in 0..=n {
            let x = -2.0 * std::f64::consts::TAU + 4.0 * std::f64::consts::TAU * i as f64 / n as f64;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Near a zero of sin or cos the relative error of the value means nothing: compare
            // absolutely there (an ulp of 1).
            worst = worse(worst, ulps(s, s0).min((s - s0).abs() / f64::EPSILON));
            worst = worse(worst, ulps(c, c0).min((c - c0).abs() / f64::EPSILON));
        }
        assert!(worst <= 2.0, "worst error {worst} ulps");
        for k in -40..=40 {
            let b = k as f64 * std::f64::consts::FRAC_PI_4;
            for x in [b, b.next_up(), b.next_down(), b + 1e-9, b - 1e-9] {
                let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
                assert!((s - s0).abs() <= 2.0 * f64::EPSILON && (c - c0).abs() <= 2.0 * f64::EPSILON, "x = {x}");
            }
        }
        for x in [0.0, -0.0, 1e-300, -1e-30] {
            assert_eq!(sin_cos(x).0, x.sin_cos().0, "sin of the tiny {x}");
            assert_eq!(sin_cos(x).1, 1.0);
        }
        for x in [1e5 + 1.0, -3e7, 1e300] {
            assert_eq!(sin_cos(x), x.sin_cos());
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }

    /// The atan kernel is within 2 ulps of the platform's `atan` densely over [0, 1] (and at
    /// its ends exactly), and the first-quadrant atan2 within 4 ulps of the platform's `atan2`
    /// over angles from 1e-300 to π/2 and radii from 1e-150 to 1e150 (quaternions are unit,
    /// but the identity holds wherever x² + y² is a normal float).
    #[test]
    fn atan2_agrees_with_the_platform() {
        let mut worst: f64 = 0.0;
        let n = 400_000;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            worst = worse(worst, ulps(atan_unit(t), t.atan()));
        }
        assert!(worst <= 2.0, "atan: worst error {worst} ulps");
        assert_eq!(atan_unit(0.0), 0.0);
        assert_eq!(atan_unit(1.0), std::f64::consts::FRAC_PI_4);
        let mut worst: f64 = 0.0;
        for i in 0..=20_000 {
            let a = std::f64::consts::FRAC_PI_2 * i as f64 / 20_000.0;
            for radius in [1e-150, 1e-3, 1.0, 1.0 + 1e-15, 7.5, 1e150] {
                let (y, x) = (radius * a.sin(), radius * a.cos().max(0.0));
                worst = worse(worst, ulps(atan2_first_quadrant(y, x), y.atan2(x)));
            }
        }
        for a in [1e-300f64, 1e-30, 1e-16, 1e-8, 1e-4] {
            let (y, x) = (a.sin(), a.cos());
            worst = worse(worst, ulps(atan2_first_quadrant(y, x), y.atan2(x)));
        }
        assert!(worst <= 4.0, "atan2: worst error {worst} ulps");
        assert_eq!(atan2_first_quadrant(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(atan2_first_quadrant(0.0, 1.0), 0.0);
        assert!(atan2_first_quadrant(f64::NAN, 1.0).is_nan() && atan2_first_quadrant(0.0, 0.0).is_nan());
    }

    /// The reduction holds over its whole range: within 4 ulps (absolute) of the platform's
    /// values up to |x| = 1e5, where an error in r would show as a phase error growing with |x|.
    #[test]
    fn the_reduction_holds_up_to_its_limit() {
        for i in 0..=20_000 {
            let x = REDUCED_LIMIT * (i as f64 / 20_000.0) * if i % 2 == 0 { 1.0 } else { -1.0 };
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            assert!((s - s0).abs() <= 4.0 * f64::EPSILON && (c - c0).abs() <= 4.0 * f64::EPSILON, "x = {x}");
        }
    }
}
