//! Small complex-arithmetic helpers that libm and num-complex do not provide accurately.

use num_complex::Complex64 as C64;

/// exp(z) - 1 without cancellation for small |z| (componentwise: expm1(x) cos y + (cos y - 1)
/// + i e^x sin y, with cos y - 1 evaluated as -sin^2 y / (1 + cos y) where cos y > 0).
#[inline]
pub fn expm1(z: C64) -> C64 {
    let em = z.re.exp_m1();
    let (sy, cy) = z.im.sin_cos();
    let cos_m1 = if cy > 0.0 {
        -sy * sy / (1.0 + cy)
    } else {
        cy - 1.0
    };
    C64::new(em * cy + cos_m1, (em + 1.0) * sy)
}

/// exp(z) with one call to sin_cos.
#[inline]
pub fn exp(z: C64) -> C64 {
    let e = z.re.exp();
    let (s, c) = z.im.sin_cos();
    C64::new(e * c, e * s)
}

/// phi_1(z) = (exp(z) - 1) / z, continuous at z = 0 where it is 1.
#[inline]
pub fn phi1(z: C64) -> C64 {
    if z.norm_sqr() < 1e-300 {
        C64::new(1.0, 0.0)
    } else {
        expm1(z) / z
    }
}

/// Principal square root (branch cut on the negative real axis), with one real square root for
/// the modulus instead of num-complex's polar form (atan2, hypot and sin_cos). The arguments
/// this crate takes are far from overflow, so x^2 + y^2 is formed directly.
#[inline]
pub fn sqrt(z: C64) -> C64 {
    let (x, y) = (z.re, z.im);
    if y == 0.0 {
        return if x >= 0.0 {
            C64::new(x.sqrt(), y)
        } else {
            C64::new(0.0, (-x).sqrt().copysign(y))
        };
    }
    let m = (x * x + y * y).sqrt();
    let t = (0.5 * (x.abs() + m)).sqrt();
    if x >= 0.0 {
        C64::new(t, 0.5 * y / t)
    } else {
        C64::new(0.5 * y.abs() / t, t.copysign(y))
    }
}

/// |z| without hypot (see [`sqrt`]).
#[inline]
pub fn abs(z: C64) -> f64 {
    z.norm_sqr().sqrt()
}

/// The square root of z on the branch closest to `near` (the two roots differ only in sign).
#[inline]
pub fn sqrt_near(z: C64, near: C64) -> C64 {
    let r = sqrt(z);
    if (r - near).norm_sqr() <= (r + near).norm_sqr() {
        r
    } else {
        -r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm1_is_accurate_for_small_and_large_arguments() {
        // exp(z) - 1 = z + z^2/2 + z^3/6 + ... for a tiny z: the series is exact to rounding.
        for z in [
            C64::new(1e-9, 2e-9),
            C64::new(-3e-12, 1e-10),
            C64::new(0.0, 1e-8),
        ] {
            let series = z + z * z / 2.0 + z * z * z / 6.0;
            assert!((expm1(z) - series).norm() <= 1e-15 * z.norm(), "{z}");
        }
        for z in [C64::new(0.7, -2.5), C64::new(-3.0, 4.0), C64::new(2.0, 3.0)] {
            let direct = z.exp() - 1.0;
            assert!(
                (expm1(z) - direct).norm() <= 4e-16 * direct.norm().max(1.0),
                "{z}"
            );
        }
    }

    #[test]
    fn sqrt_matches_the_principal_branch() {
        for z in [
            C64::new(4.0, 0.0),
            C64::new(-4.0, 0.0),
            C64::new(-4.0, -0.0),
            C64::new(3.0, -4.0),
            C64::new(-3.0, 4.0),
            C64::new(-1e-8, -2.0),
            C64::new(1e3, 1e-9),
        ] {
            let want = z.sqrt();
            assert!(
                (sqrt(z) - want).norm() <= 4e-16 * want.norm(),
                "{z}: {} vs {want}",
                sqrt(z)
            );
            assert!((sqrt(z) * sqrt(z) - z).norm() <= 4e-16 * z.norm());
        }
    }

    #[test]
    fn phi1_is_continuous_at_zero() {
        assert_eq!(phi1(C64::new(0.0, 0.0)), C64::new(1.0, 0.0));
        let z = C64::new(1e-7, -1e-7);
        assert!((phi1(z) - (1.0 + z / 2.0)).norm() < 1e-14);
    }
}
