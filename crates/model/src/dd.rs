//! Double-double arithmetic (a value as an unevaluated sum hi + lo of two f64, about 106 bits),
//! just enough for exp(w h) to better than 1e-30 relative.
//!
//! Why: the modal state advances by q <- q e^{w h}. A step factor rounded to f64 carries a fixed
//! relative error of up to 1.1e-16 that N steps multiply N times: 1e-10 after 1e6 steps. Rounding
//! the product back to f64 does the same: with h small the factor is close to 1, q changes
//! little from step to step, and the rounding errors of consecutive steps are correlated (5e-11
//! after 1e6 steps of 1 us, measured). Both the factor and the state are therefore kept as
//! double-doubles; the state is rounded to f64 only where outputs are formed.

use num_complex::Complex64 as C64;

/// hi + lo with |lo| <= ulp(hi)/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

/// Error-free sum: a + b = s + e exactly.
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Error-free sum for |a| >= |b|.
#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// Error-free product: a b = p + e exactly (fused multiply-add).
#[inline]
pub fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd {
        hi: p,
        lo: a.mul_add(b, -p),
    }
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    pub const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };
    /// ln 2 to 106 bits.
    const LN2: Dd = Dd {
        hi: std::f64::consts::LN_2,
        lo: 2.319_046_813_846_299_6e-17,
    };
    /// pi/2 to 106 bits.
    const FRAC_PI_2: Dd = Dd {
        hi: std::f64::consts::FRAC_PI_2,
        lo: 6.123_233_995_736_766e-17,
    };

    pub fn new(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    fn add_dd(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }

    #[inline]
    fn mul_dd(self, b: Dd) -> Dd {
        let p = two_prod(self.hi, b.hi);
        let e = p.lo + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = quick_two_sum(p.hi, e);
        Dd { hi, lo }
    }

    pub fn mul_f64(self, b: f64) -> Dd {
        let p = two_prod(self.hi, b);
        let (hi, lo) = quick_two_sum(p.hi, p.lo + self.lo * b);
        Dd { hi, lo }
    }

    /// Division by an f64 (correctly rounded to double-double).
    pub fn div_f64(self, b: f64) -> Dd {
        let q1 = self.hi / b;
        let p = two_prod(q1, b);
        let (s, e) = two_sum(self.hi, -p.hi);
        let q2 = (s + (e - p.lo + self.lo)) / b;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo }
    }

    /// Multiplication by a power of two (exact).
    fn scale(self, s: f64) -> Dd {
        Dd {
            hi: self.hi * s,
            lo: self.lo * s,
        }
    }

    /// exp(x) - 1 for |x| <= 1e-3 by its Taylor series (terms below 1e-33 relative).
    fn expm1_small(self) -> Dd {
        let mut term = self;
        let mut sum = self;
        for n in 2..=12 {
            term = (term * self).div_f64(n as f64);
            sum = sum + term;
            if term.hi.abs() < 1e-34 * sum.hi.abs() {
                break;
            }
        }
        sum
    }

    /// exp(x): x = k ln 2 + r, exp(r) by 2^-10 scaling, the series and ten squarings of 1 + s
    /// kept as s (2 s + s^2), so no digits are lost to the leading 1.
    pub fn exp(self) -> Dd {
        if self.hi < -745.0 {
            return Dd::ZERO;
        }
        let k = (self.hi / std::f64::consts::LN_2).round();
        let r = (self - Dd::LN2.mul_f64(k)).scale(1.0 / 1024.0);
        let mut s = r.expm1_small();
        for _ in 0..10 {
            s = s.scale(2.0) + s * s;
        }
        (Dd::ONE + s).scale(2f64.powi(k as i32))
    }

    /// (sin x, cos x): x = k pi/2 + r with |r| <= pi/4, Taylor series of r, then the quadrant.
    pub fn sin_cos(self) -> (Dd, Dd) {
        let k = (self.hi / std::f64::consts::FRAC_PI_2).round();
        let r = self - Dd::FRAC_PI_2.mul_f64(k);
        let r2 = r * r;
        // sin r = r - r^3/3! + ..., cos r = 1 - r^2/2! + ...
        let (mut s, mut c) = (r, Dd::ONE);
        let (mut ts, mut tc) = (r, Dd::ONE);
        for n in 1..=16 {
            let m = 2 * n;
            tc = (tc * r2).div_f64(-(((m - 1) * m) as f64));
            ts = (ts * r2).div_f64(-((m * (m + 1)) as f64));
            c = c + tc;
            s = s + ts;
            if tc.hi.abs() < 1e-34 && ts.hi.abs() < 1e-34 * s.hi.abs().max(1e-300) {
                break;
            }
        }
        match (k as i64).rem_euclid(4) {
            0 => (s, c),
            1 => (c, -s),
            2 => (-s, -c),
            _ => (-c, s),
        }
    }
}

impl std::ops::Add for Dd {
    type Output = Dd;
    #[inline]
    fn add(self, b: Dd) -> Dd {
        self.add_dd(b)
    }
}

impl std::ops::Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl std::ops::Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, b: Dd) -> Dd {
        self.add_dd(-b)
    }
}

impl std::ops::Mul for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, b: Dd) -> Dd {
        self.mul_dd(b)
    }
}

/// A complex number with double-double parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DdComplex {
    pub re: Dd,
    pub im: Dd,
}

impl DdComplex {
    pub fn from_c64(z: C64) -> DdComplex {
        DdComplex {
            re: Dd::new(z.re),
            im: Dd::new(z.im),
        }
    }

    /// Rounded to f64 parts.
    #[inline]
    pub fn to_c64(self) -> C64 {
        C64::new(self.re.hi + self.re.lo, self.im.hi + self.im.lo)
    }
}

impl std::ops::Mul for DdComplex {
    type Output = DdComplex;
    #[inline]
    fn mul(self, b: DdComplex) -> DdComplex {
        DdComplex {
            re: self.re * b.re - self.im * b.im,
            im: self.re * b.im + self.im * b.re,
        }
    }
}

/// exp(w h) in double-double, with w h formed exactly.
pub fn exp_complex(w: C64, h: f64) -> DdComplex {
    let x = two_prod(w.re, h);
    let y = two_prod(w.im, h);
    let e = x.exp();
    if e.hi == 0.0 {
        // Decayed below the smallest double: exactly zero, whatever the phase.
        return DdComplex {
            re: Dd::ZERO,
            im: Dd::ZERO,
        };
    }
    let (s, c) = y.sin_cos();
    DdComplex {
        re: e * c,
        im: e * s,
    }
}

/// exp(w delta) for a tiny step difference |w delta| < 1e-9 by its series 1 + z + z^2/2 + z^3/6
/// (the next term is below 1e-37), with z = w delta formed exactly: the factor that takes
/// exp(w h0) to exp(w (h0 + delta)) at a fraction of the cost of [`exp_complex`].
pub fn exp_complex_small(w: C64, delta: f64) -> DdComplex {
    let z = DdComplex {
        re: two_prod(w.re, delta),
        im: two_prod(w.im, delta),
    };
    let z2 = z * z;
    let half = DdComplex {
        re: z2.re.div_f64(2.0),
        im: z2.im.div_f64(2.0),
    };
    let z3 = z2 * z;
    let sixth = DdComplex {
        re: z3.re.div_f64(6.0),
        im: z3.im.div_f64(6.0),
    };
    DdComplex {
        re: Dd::ONE + z.re + half.re + sixth.re,
        im: z.im + half.im + sixth.im,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Dd, hi: f64, lo: f64, tol: f64) -> bool {
        let d = a - Dd { hi, lo };
        (d.hi + d.lo).abs() <= tol * hi.abs()
    }

    #[test]
    fn exp_matches_known_constants_to_30_digits() {
        // e and e^-3.5 to 106 bits (mpmath, 40 digits, split into hi + lo).
        assert!(close(
            Dd::new(1.0).exp(),
            std::f64::consts::E,
            1.4456468917292502e-16,
            1e-30
        ));
        assert!(close(
            Dd::new(-3.5).exp(),
            0.0301973834223185,
            -1.2760102183793106e-19,
            1e-29
        ));
    }

    #[test]
    fn exp_is_a_homomorphism() {
        for (a, b) in [(0.3, -1.7), (12.25, 3.5), (-40.0, 1e-5)] {
            let ab = Dd::new(a).exp() * Dd::new(b).exp();
            let sum = (Dd::new(a) + Dd::new(b)).exp();
            let d = ab - sum;
            assert!((d.hi + d.lo).abs() <= 1e-30 * sum.hi, "{a} {b}");
        }
    }

    #[test]
    fn sin_cos_satisfy_pythagoras_and_known_values() {
        for x in [0.1, 1.0, 2.5, -7.0, 123.456, 3000.0] {
            let (s, c) = Dd::new(x).sin_cos();
            let one = s * s + c * c - Dd::ONE;
            assert!((one.hi + one.lo).abs() < 1e-30, "{x}");
            assert!((s.hi - x.sin()).abs() < 2e-16);
            assert!((c.hi - x.cos()).abs() < 2e-16);
        }
        // sin(1) to 106 bits (mpmath).
        let (s, _) = Dd::new(1.0).sin_cos();
        assert!(close(s, 0.8414709848078965, 1.776845092935536e-18, 1e-30));
    }

    #[test]
    fn small_step_corrections_equal_the_full_exponential() {
        let w = C64::new(-34.46, 292.64);
        let h0: f64 = 1e-3;
        for ulps in [1i64, -1, 7, -300] {
            let h = f64::from_bits((h0.to_bits() as i64 + ulps) as u64);
            let corrected = exp_complex(w, h0) * exp_complex_small(w, h - h0);
            let full = exp_complex(w, h);
            let (dre, dim) = (corrected.re - full.re, corrected.im - full.im);
            assert!(
                (dre.hi + dre.lo).abs() < 1e-30 && (dim.hi + dim.lo).abs() < 1e-30,
                "{ulps}"
            );
        }
    }

    #[test]
    fn complex_step_factor_composes_exactly() {
        // exp(w h)^2 = exp(w 2h) to double-double accuracy.
        let w = C64::new(-34.46, 292.64);
        let f1 = exp_complex(w, 1e-3);
        let f2 = exp_complex(w, 2e-3);
        let d = f1 * f1;
        let (dre, dim) = (d.re - f2.re, d.im - f2.im);
        assert!((dre.hi + dre.lo).abs() < 1e-30 && (dim.hi + dim.lo).abs() < 1e-30);
        assert!((f1.to_c64() - (w * 1e-3).exp()).norm() < 1e-15);
    }
}
