//! Lean `atan`, `sin` and `cos` for the hot path.
//!
//! A tire step needs about fifteen of these functions. The standard-library versions are
//! opaque calls (not inlinable, every live register spilled around each call) and were
//! over half of the instructions of a step. These versions are short polynomial
//! approximations after a one-division (atan) or exact (sin) range reduction:
//!
//! * [`atan`]: |x| ≤ tan(π/8) directly; up to tan(3π/8) through
//!   `atan x = π/4 + atan((x − 1)/(x + 1))`; beyond through `atan x = π/2 − atan(1/x)`.
//!   The reduced argument t has |t| ≤ tan(π/8) and `atan t = t · P(t²)`, P of degree 11
//!   (Chebyshev fit, relative error 4e-18). Error ≤ 2 ulp (absolute ≤ 2.3e-16).
//! * [`sin`]: |w| ≤ π (the Magic Formula's arguments `C atan(·)` lie within ±C π/2),
//!   reflected into [0, π/2] through `sin w = sin(π − w)`, then `sin r = r · Q(r²)`, Q of
//!   degree 8 (relative error 2e-17). [`cos`] is `sin(π/2 − |w|)`. Absolute error
//!   ≤ 4e-16 (3 ulp near ±1), ≤ 1 ulp for small sines; larger arguments fall back to the
//!   standard library.
//!
//! The coefficients were fitted for this crate (Chebyshev approximation of
//! atan(√s)/√s on s ∈ [0, tan²(π/8)] and of sin(√s)/√s on s ∈ [0, π²/4], 50 digits,
//! rounded to double); the tests check the functions against the standard library.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// tan(π/8) and tan(3π/8): bounds of the three atan reduction ranges.
const TAN_PI_8: f64 = 0.41421356237309503;
const TAN_3PI_8: f64 = 2.414213562373095;

/// atan t / t as a polynomial in t², for t² ≤ tan²(π/8).
const ATAN_COEFFICIENTS: [f64; 12] = [
    1.0,
    -0.3333333333333312,
    0.19999999999940893,
    -0.14285714279250245,
    0.11111110744919658,
    -0.09090896809064027,
    0.07692045330902225,
    -0.06662951813629191,
    0.05846878297330872,
    -0.05035102456601552,
    0.03796525745386593,
    -0.017805397205419446,
];

/// sin r / r as a polynomial in r², for r² ≤ π²/4.
const SIN_COEFFICIENTS: [f64; 9] = [
    1.0,
    -0.16666666666666666,
    0.008333333333333186,
    -0.00019841269841208676,
    2.7557319211229606e-06,
    -2.505210689056952e-08,
    1.605894087848656e-10,
    -7.643026557971632e-13,
    2.7215749422983443e-15,
];

/// Arc tangent, ≤ 2 ulp from the correctly rounded value; NaN for NaN.
#[inline]
pub(crate) fn atan(x: f64) -> f64 {
    let a = x.abs();
    let (t, base) = if a <= TAN_PI_8 {
        (a, 0.0)
    } else if a <= TAN_3PI_8 {
        ((a - 1.0) / (a + 1.0), FRAC_PI_4)
    } else {
        // Also NaN, which propagates through t.
        (-1.0 / a, FRAC_PI_2)
    };
    let c = &ATAN_COEFFICIENTS;
    let s = t * t;
    let s2 = s * s;
    let s4 = s2 * s2;
    let s8 = s4 * s4;
    // atan t = t + t³ (c1 + c2 t² + …): adding the small correction last keeps the error
    // near 1 ulp; Estrin's scheme keeps the dependency chains short.
    let tail = (c[1] + c[2] * s)
        + s2 * (c[3] + c[4] * s)
        + s4 * ((c[5] + c[6] * s) + s2 * (c[7] + c[8] * s))
        + s8 * ((c[9] + c[10] * s) + s2 * c[11]);
    (base + (t + t * s * tail)).copysign(x)
}

/// sin r for |r| ≤ π/2.
#[inline]
fn sin_core(r: f64) -> f64 {
    let c = &SIN_COEFFICIENTS;
    let s = r * r;
    let s2 = s * s;
    let s4 = s2 * s2;
    let tail = (c[1] + c[2] * s)
        + s2 * (c[3] + c[4] * s)
        + s4 * ((c[5] + c[6] * s) + s2 * (c[7] + c[8] * s));
    // sin r = r + r³ (c1 + c2 r² + …), correction added last.
    r + r * s * tail
}

/// Sine; absolute error ≤ 4e-16 for |w| ≤ π, the standard library beyond.
#[inline]
pub(crate) fn sin(w: f64) -> f64 {
    let a = w.abs();
    if a.is_nan() || a > PI {
        return w.sin();
    }
    let r = if a > FRAC_PI_2 { PI - a } else { a };
    sin_core(r).copysign(w)
}

/// Cosine; absolute error ≤ 4e-16 for |w| ≤ π, the standard library beyond.
#[inline]
pub(crate) fn cos(w: f64) -> f64 {
    let a = w.abs();
    if a.is_nan() || a > PI {
        return w.cos();
    }
    sin_core(FRAC_PI_2 - a)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place of the reference.
    fn ulps(actual: f64, reference: f64) -> f64 {
        if actual == reference {
            return 0.0;
        }
        let magnitude = reference.abs().max(f64::MIN_POSITIVE);
        let ulp = f64::from_bits(magnitude.to_bits() + 1) - magnitude;
        (actual - reference).abs() / ulp
    }

    #[test]
    fn atan_is_within_two_ulp() {
        let linear = (-400_000..=400_000).map(|i| f64::from(i) * 1e-4);
        let logarithmic = (-3000..=3000).map(|i| 10f64.powf(f64::from(i) * 0.1));
        let boundaries = [TAN_PI_8, TAN_3PI_8, 1.0]
            .into_iter()
            .flat_map(|b| (-50..=50).map(move |i| b * (1.0 + f64::from(i) * f64::EPSILON)));
        let mut worst: f64 = 0.0;
        for x in linear.chain(logarithmic).chain(boundaries) {
            for x in [x, -x] {
                let error = ulps(atan(x), x.atan());
                assert!(error <= 2.0, "atan({x}): {error} ulp");
                worst = worst.max(error);
            }
        }
        assert!(worst > 0.0);
        assert_eq!(atan(f64::INFINITY), FRAC_PI_2);
        assert_eq!(atan(f64::NEG_INFINITY), -FRAC_PI_2);
        assert_eq!(atan(f64::MAX), FRAC_PI_2);
        assert!(atan(f64::NAN).is_nan());
        assert!(atan(-0.0).is_sign_negative() && atan(-0.0) == 0.0);
        assert_eq!(atan(1e-300), 1e-300);
    }

    #[test]
    fn sin_and_cos_match_the_library() {
        for i in -400_000..=400_000 {
            let w = f64::from(i) * (PI / 400_000.0);
            assert!((sin(w) - w.sin()).abs() <= 4e-16, "sin {w}");
            assert!((cos(w) - w.cos()).abs() <= 4e-16, "cos {w}");
        }
        // Relative accuracy for small arguments.
        for i in 1..=3000 {
            let w = 10f64.powf(-f64::from(i) * 0.01);
            assert!(ulps(sin(w), w.sin()) <= 1.0, "sin {w}");
            assert!(ulps(sin(-w), (-w).sin()) <= 1.0, "sin {}", -w);
            assert!(ulps(cos(w), w.cos()) <= 2.0, "cos {w}");
        }
        // Beyond π: the standard library.
        assert_eq!(sin(100.0), 100f64.sin());
        assert_eq!(cos(-100.0), (-100f64).cos());
        assert!(sin(f64::NAN).is_nan() && cos(f64::INFINITY).is_nan());
    }
}
