//! Elementary functions built from IEEE 754 basic operations only.
//!
//! `f64::cos`, `f64::powf` and friends call the platform's math library, whose last bit
//! differs between C libraries and versions. The road generators use the functions below
//! instead: they use only `+ − × ÷`, `sqrt`, `floor` and `round`, all of which IEEE 754
//! defines exactly (and Rust never fuses them implicitly), so a road is bit-identical on
//! every platform and toolchain. Accuracy is a few units in the last place, far below any
//! physical relevance.

use core::f64::consts::TAU;

/// cos(2π·t) for `t` in turns (cycles), |t| < 2^51; NaN for a NaN or infinite `t`.
///
/// The argument is reduced in turns (exact: `t − round(t)` carries no rounding error), folded
/// to `cos(2πa) = sin(2π(1/4 − a))` with `a = |t − round(t)|` in [0, 1/2], and evaluated by a
/// Taylor polynomial of sin on [−π/2, π/2] whose truncation error there is below 1e−19.
/// Branch-free apart from the rounding, so loops over it vectorise.
pub(crate) fn cos_turns(t: f64) -> f64 {
    let a = (t - round_half_even(t)).abs();
    sin_poly(TAU * (0.25 - a))
}

/// `t` rounded to an integer (ties to even), exactly, for |t| < 2^51: adding and removing
/// 1.5·2^52 drops the fraction under round-to-nearest. Beyond 2^51 turns (far outside any
/// road: 2^51 turns at 1000 cycles/m are 2·10^12 m) `t` is returned as it is, which keeps the
/// function a select rather than a call, so loops over it vectorise.
fn round_half_even(t: f64) -> f64 {
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    const LIMIT: f64 = 2_251_799_813_685_248.0; // 2^51
    let r = (t + MAGIC) - MAGIC;
    if t.abs() < LIMIT { r } else { t }
}

/// Taylor polynomial of sin(z) to z²³, for |z| <= π/2.
fn sin_poly(z: f64) -> f64 {
    let s = z * z;
    let mut p = 1.0 / 25_852_016_738_884_976_640_000.0; // 1/23!
    p = p * s - 1.0 / 51_090_942_171_709_440_000.0; // 1/21!
    p = p * s + 1.0 / 121_645_100_408_832_000.0; // 1/19!
    p = p * s - 1.0 / 355_687_428_096_000.0; // 1/17!
    p = p * s + 1.0 / 1_307_674_368_000.0; // 1/15!
    p = p * s - 1.0 / 6_227_020_800.0; // 1/13!
    p = p * s + 1.0 / 39_916_800.0; // 1/11!
    p = p * s - 1.0 / 362_880.0; // 1/9!
    p = p * s + 1.0 / 5_040.0; // 1/7!
    p = p * s - 1.0 / 120.0; // 1/5!
    p = p * s + 1.0 / 6.0; // 1/3!
    z - z * s * p
}

/// `x^n` by binary exponentiation (a fixed sequence of multiplications).
fn powi(x: f64, mut n: u32) -> f64 {
    let mut base = x;
    let mut acc = 1.0;
    while n > 0 {
        if n & 1 == 1 {
            acc *= base;
        }
        base *= base;
        n >>= 1;
    }
    acc
}

/// The real `n`-th root of `q >= 1` (for `n >= 1`), by bisection on `r^n = q`.
///
/// Bisection halves the bracket [1, q] until it cannot shrink any more (at most ~1100 steps
/// for the widest f64 bracket, ~60 in practice), so the result is the same on every machine.
pub(crate) fn nth_root_at_least_one(q: f64, n: u32) -> f64 {
    if n <= 1 || q <= 1.0 {
        return q.max(1.0);
    }
    let (mut lo, mut hi) = (1.0_f64, q);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return if q - powi(lo, n) <= powi(hi, n) - q {
                lo
            } else {
                hi
            };
        }
        if powi(mid, n) < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cos_turns_matches_the_platform_cosine() {
        let mut worst = 0.0_f64;
        for k in 0..200_001 {
            let t = -3.0 + 6.0 * f64::from(k) / 200_000.0;
            let err = (cos_turns(t) - (TAU * t).cos()).abs();
            worst = worst.max(err);
        }
        // The platform cosine of the rounded argument TAU·t carries its own error of
        // |t|·ulp(TAU) ~ 3e−15 at |t| = 3; both agree to that.
        assert!(worst < 5e-15, "worst deviation {worst:e}");
    }

    #[test]
    fn cos_turns_exact_points() {
        assert_eq!(cos_turns(0.0), 1.0);
        assert_eq!(cos_turns(0.5), -1.0);
        assert_eq!(cos_turns(1.0e6), 1.0);
        assert_eq!(cos_turns(-2.5), -1.0);
        assert!(cos_turns(f64::INFINITY).is_nan());
        assert!(cos_turns(0.25).abs() < 1e-16);
        assert!((cos_turns(1.0 / 6.0) - 0.5).abs() < 1e-16);
        assert!(cos_turns(f64::NAN).is_nan());
    }

    #[test]
    fn nth_root_is_accurate() {
        let r = nth_root_at_least_one(200.0, 256);
        assert!((r - 200.0_f64.powf(1.0 / 256.0)).abs() < 4e-16, "{r}");
        assert_eq!(nth_root_at_least_one(8.0, 3), 2.0);
        assert_eq!(nth_root_at_least_one(5.0, 1), 5.0);
    }
}
