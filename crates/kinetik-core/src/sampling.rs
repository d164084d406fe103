//! Seeded, deterministic sampling of configurations: for solver restarts, benchmark targets and
//! tests, so that every run with the same seed sees the same numbers on every machine.

use nalgebra::Isometry3;

use crate::kinematics::Kinematics;
use crate::problem::Bounds;
use crate::rig::{LinkId, Rig};

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, fast, well-mixed 64-bit generator. Not for
/// cryptography; plenty for sampling joint configurations.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from a seed (any value, 0 included).
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi), overflow-free for any finite ends (see [`lerp`]).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lerp(lo, hi, self.next_f64())
    }
}

/// `lo + t·(hi − lo)` for t in [0, 1], and where `hi − lo` overflows (ends near ±1e308) the
/// convex combination `(1 − t)·lo + t·hi`, whose terms cannot overflow: always finite for finite
/// ends, and the plain formula's value wherever that is finite.
pub fn lerp(lo: f64, hi: f64, t: f64) -> f64 {
    let range = hi - lo;
    if range.is_finite() { lo + range * t } else { (1.0 - t) * lo + t * hi }
}

/// Bound ends beyond this magnitude are sampled as if unbounded: a sample near 1e308 (a URDF's
/// way of writing "no limit") would put θ where every solver step is lost to rounding (the ulp
/// of 1e307 is 1e291), so no restart could move.
pub const SAMPLING_LIMIT: f64 = 1e6;

/// The range a sample of parameter `i` is drawn from: the bounds, with an infinite end, or one
/// beyond ±[`SAMPLING_LIMIT`], replaced by ±π (unbounded joints are taken to be angles; bound
/// prismatic joints to sample them).
pub fn sampling_range(bounds: &Bounds, i: usize) -> (f64, f64) {
    let (l, u) = (bounds.lower()[i], bounds.upper()[i]);
    let lo = if l.abs() <= SAMPLING_LIMIT { l } else { (-std::f64::consts::PI).min(u) };
    let hi = if u.abs() <= SAMPLING_LIMIT { u } else { std::f64::consts::PI.max(lo) };
    // Still within the bounds (an interval wholly beyond the limit, e.g. [1e308, 2e308], is
    // sampled at its near end).
    (lo.clamp(l, u), hi.clamp(l, u))
}

/// Fills `q` with a configuration drawn uniformly within `bounds` (see [`sampling_range`]).
pub fn sample_within(bounds: &Bounds, rng: &mut SplitMix64, q: &mut [f64]) {
    for (i, x) in q.iter_mut().enumerate() {
        let (lo, hi) = sampling_range(bounds, i);
        *x = rng.uniform(lo, hi);
    }
}

/// `count` reachable targets for `link`: FK of configurations drawn uniformly within `bounds`
/// from `seed`. Reachable by construction, so an exact solution exists for each: the standard
/// target set of kinetik's tests, benchmarks and `kinetik compare`.
pub fn reachable_targets(rig: &Rig, bounds: &Bounds, link: LinkId, count: usize, seed: u64) -> Vec<Isometry3<f64>> {
    let mut rng = SplitMix64::new(seed);
    let mut q = vec![0.0; rig.dof()];
    let mut k = Kinematics::new(rig);
    (0..count)
        .map(|_| {
            sample_within(bounds, &mut rng, &mut q);
            k.update_unchecked(rig, &q);
            *k.frame(link)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the first outputs of SplitMix64 for seed 1234567, from the published C code
    /// (Vigna, prng.di.unimi.it/splitmix64.c).
    #[test]
    fn matches_the_reference_sequence() {
        let mut r = SplitMix64::new(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
        assert_eq!(r.next_u64(), 9817491932198370423);
    }

    #[test]
    fn uniform_stays_in_range_and_covers_it() {
        let mut r = SplitMix64::new(1);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..10_000 {
            let x = r.uniform(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&x));
            lo = lo.min(x);
            hi = hi.max(x);
        }
        assert!(lo < -1.99 && hi > 2.99);
    }

    /// Ends beyond ±SAMPLING_LIMIT are sampled as unbounded (issue 12: ±1e308 limits put every
    /// restart where no step could move θ); the range stays within the bounds.
    #[test]
    fn huge_bound_ends_are_sampled_as_unbounded() {
        use crate::rig::{JointKind, JointSpec, Rig};
        use std::f64::consts::PI;
        let cases = [
            ((-1e308, 1e308), (-PI, PI)),
            ((0.0, 1e308), (0.0, PI)),
            ((1e308, f64::MAX), (1e308, 1e308)),
            ((f64::NEG_INFINITY, -5.0), (-5.0, -5.0)),
            ((-2.0, 3.0), (-2.0, 3.0)),
            ((-1e6, 1e6), (-1e6, 1e6)),
        ];
        for ((l, u), want) in cases {
            let rig = Rig::builder("b")
                .joint(JointSpec::new("j", "b", "l", JointKind::revolute(nalgebra::Vector3::z())).limits(l, u))
                .build()
                .unwrap();
            assert_eq!(sampling_range(&Bounds::from_rig(&rig), 0), want, "[{l}, {u}]");
        }
    }
}
