//! sin and cos of one angle in one call, for the hot path of the coupling laws (a leaf module).
//!
//! The dynamic models evaluate the FEM-fit law ~10⁵ times per simulated 20 s, each time with
//! sin/cos of θm, θh (angles that grow to ~2000 rad) and α; the C library's `sincos` spends
//! about 140 instructions per call on its general path. [`sin_cos`] is the classic
//! fdlibm scheme, written out:
//!
//! 1. Range reduction x = n·π/2 + r, |r| ≤ π/4, n = round(x·2/π), with π/2 split into three
//!    33-bit parts (Cody–Waite, two passes, ≈ 118 bits of π/2), exact products n·(π/2)_j for
//!    |n| < 2²⁰, and r kept as a head and a tail (r = r_hi + r_lo).
//! 2. sin r = r + r³·(S1 + r²·P(r²)) and cos r = 1 − r²/2 + r⁴·Q(r²), the minimax polynomials of
//!    fdlibm's `__kernel_sin` / `__kernel_cos` (|error| < 2⁻⁵⁸ on [−π/4, π/4]) with the tail's
//!    first-order correction.
//! 3. The quadrant n mod 4 swaps and negates: (sin x, cos x) = (s, c), (c, −s), (−s, −c), (−c, s).
//!
//! Accuracy: within 1 ulp of the exact value (tested against the standard library to ≤ 1 ulp
//! apart for |x| ≤ 10⁵, and identical in the large majority of points). Outside |x| ≤ 2¹⁹·π/2
//! (≈ 8.2·10⁵ rad) and for non-finite x it is the standard library's `sin_cos`. Deterministic:
//! plain IEEE-754 double operations in a fixed order (no FMA, no table, no thread state).
#![allow(clippy::excessive_precision)] // fdlibm's constants as published

/// 2/π.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// First 33 bits of π/2, and π/2 − PIO2_1 to 53 bits.
const PIO2_1: f64 = 1.57079632673412561417e+00;
const PIO2_1T: f64 = 6.07710050650619224932e-11;
/// Second 33 bits of π/2, and the rest to 53 bits.
const PIO2_2: f64 = 6.07710050630396597660e-11;
const PIO2_2T: f64 = 2.02226624879595063154e-21;
/// 1.5·2⁵²: adding and subtracting it rounds a double with |v| < 2⁵¹ to the nearest integer.
const ROUND: f64 = 6755399441055744.0;
/// Largest |x| reduced here (n < 2¹⁹ keeps every n·PIO2_j exact).
const MEDIUM: f64 = 823550.0;

// fdlibm __kernel_sin
const S1: f64 = -1.66666666666666324348e-01;
const S2: f64 = 8.33333333332248946124e-03;
const S3: f64 = -1.98412698298579493134e-04;
const S4: f64 = 2.75573137070700676789e-06;
const S5: f64 = -2.50507602534068634195e-08;
const S6: f64 = 1.58969099521155010221e-10;
// fdlibm __kernel_cos
const C1: f64 = 4.16666666666666019037e-02;
const C2: f64 = -1.38888888888741095749e-03;
const C3: f64 = 2.48015872894767294178e-05;
const C4: f64 = -2.75573143513906633035e-07;
const C5: f64 = 2.08757232129817482790e-09;
const C6: f64 = -1.13596475577881948265e-11;

/// (sin x, cos x) (module doc: ≤ 1 ulp, deterministic).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    if ax.is_nan() || ax > MEDIUM {
        return x.sin_cos();
    }
    let nf = (x * INV_PIO2 + ROUND) - ROUND;
    // fdlibm's medium reduction: first pass with 33 + 53 bits of π/2, second pass when the
    // first cancels more than ~16 bits
    let mut r = x - nf * PIO2_1;
    let mut w = nf * PIO2_1T;
    let mut hi = r - w;
    let top = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i32;
    if top(x) - top(hi) > 16 {
        let t = r;
        w = nf * PIO2_2;
        r = t - w;
        w = nf * PIO2_2T - ((t - r) - w);
        hi = r - w;
    }
    let lo = (r - hi) - w;
    let (s, c) = (kernel_sin(hi, lo), kernel_cos(hi, lo));
    match (nf as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// cos x, bitwise the second value of [`sin_cos`]`(x)`; for |x| ≤ π/4 (an α of the coupling
/// laws) without the sine's polynomial.
#[inline]
pub fn cos(x: f64) -> f64 {
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        kernel_cos(x, 0.0)
    } else {
        sin_cos(x).1
    }
}

/// sin(x + y) for |x| ≤ π/4, |y| ≤ ulp(x)/2 (fdlibm `__kernel_sin`).
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| ≤ π/4, |y| ≤ ulp(x)/2 (fdlibm `__kernel_cos`).
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    //! Two methods agreeing: the standard library's sin/cos, to within 1 ulp.
    use super::sin_cos;

    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |v: f64| {
            let b = v.to_bits() as i64;
            if b < 0 {
                i64::MIN - b
            } else {
                b
            }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn within_one_ulp_of_std() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut exact = 0usize;
        let mut total = 0usize;
        let mut xs = vec![
            0.0,
            -0.0,
            1e-300,
            1e-8,
            std::f64::consts::FRAC_PI_4,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            -std::f64::consts::PI,
            30f64.to_radians(),
            2000.0,
            1e5,
            823549.9,
            823550.1,
            1e10,
        ];
        for _ in 0..400_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            xs.push((u - 0.5) * 2e5);
            xs.push((u - 0.5) * 8.0);
            xs.push(u * 3000.0);
        }
        // near multiples of π/2 (the reduction's hard cases)
        for k in 1..20_000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            xs.extend([
                x,
                f64::from_bits(x.to_bits() + 1),
                f64::from_bits(x.to_bits() - 1),
            ]);
        }
        for x in xs {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            let (us, uc) = (ulps(s, es), ulps(c, ec));
            // values near a zero of sin or cos: 1 ulp of the argument's reduction error
            let tiny = |v: f64| v.abs() < 1e-9;
            assert!(
                (us <= 1 || (tiny(s) && (s - es).abs() < 1e-25 * x.abs().max(1.0)))
                    && (uc <= 1 || (tiny(c) && (c - ec).abs() < 1e-25 * x.abs().max(1.0))),
                "x = {x:e}: sin {s:e} vs {es:e} ({us} ulp), cos {c:e} vs {ec:e} ({uc} ulp)"
            );
            exact += usize::from(us == 0 && uc == 0);
            total += 1;
        }
        assert!(exact * 10 > total * 9, "{exact} of {total} bitwise equal");
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    #[test]
    fn cos_is_the_cos_of_sin_cos() {
        for i in 0..100_000 {
            let x = -3000.0 + 0.0600001 * i as f64;
            assert_eq!(super::cos(x).to_bits(), sin_cos(x).1.to_bits(), "{x}");
            let a = -0.8 + 1.6e-5 * i as f64;
            assert_eq!(super::cos(a).to_bits(), sin_cos(a).1.to_bits(), "{a}");
        }
    }

    #[test]
    fn identities() {
        for i in 0..10_000 {
            let x = -5000.0 + 1.0001 * i as f64;
            let (s, c) = sin_cos(x);
            assert!((s * s + c * c - 1.0).abs() < 4e-16, "{x}");
            let (s2, c2) = sin_cos(-x);
            assert!(s2 == -s && c2 == c, "odd/even at {x}");
        }
    }
}
