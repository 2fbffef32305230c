//! The vertical rail-surface irregularity r(x) along the track and its first three derivatives
//! with respect to x. r is positive DOWNWARD: r > 0 is a dip (the rail surface lies below its
//! nominal level), as z in TrackVehicle.
//!
//! - **cosine dip** over [x0, x0 + L]: r = d/2 (1 - cos(2 pi (x - x0) / L)), zero elsewhere;
//!   depth d at the centre, r and r' continuous everywhere, r'' jumps at the ends;
//! - **dipped joint** over [x0, x0 + L], joint at x_j = x0 + L/2, half length a = L/2:
//!   r = d (1 - |x - x_j| / a)^2. Each half is a parabola tangent to the level rail at its outer
//!   end, so a wheel enters smoothly, and the two meet at the joint in a cusp with the slopes
//!   +-2 d / a: the dip angle that rail-joint studies characterise a dipped joint by (e.g.
//!   Jenkins et al., "The effect of track and vehicle parameters on wheel/rail vertical dynamic
//!   forces", Railway Engineering Journal 3 (1974)), here 2 alpha = 4 d / a in total. At the
//!   joint itself the slope is that of the side the wheel moves into ([`Profile::jet_toward`]),
//!   the one that holds over the next step (0 for a wheel at rest, the mean of the sides);
//! - **sinusoid**: r = A sin(2 pi (x - x0) / lambda) everywhere;
//! - **random**: a sum of harmonics sampling a spectrum ([`super::spectra`]).

use super::spectra::Harmonic;

/// r and its derivatives d/dx, d^2/dx^2, d^3/dx^3 at one x [m, 1, 1/m, 1/m^2].
pub type Jet = [f64; 4];

/// A profile ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    None,
    CosineDip {
        x0: f64,
        length: f64,
        depth: f64,
    },
    DippedJoint {
        x0: f64,
        length: f64,
        depth: f64,
    },
    Sinusoid {
        x0: f64,
        amplitude: f64,
        wavelength: f64,
    },
    Random(Vec<Harmonic>),
}

impl Profile {
    /// r(x) and its first three derivatives, for a wheel moving in the direction of the sign
    /// of `direction` (its velocity): at a point where the slope jumps (a dipped joint's cusp),
    /// the derivatives of the side it moves into; elsewhere [`Profile::jet`].
    pub fn jet_toward(&self, x: f64, direction: f64) -> Jet {
        if let Profile::DippedJoint { x0, length, depth } = *self {
            let a = 0.5 * length;
            if x - (x0 + a) == 0.0 && direction != 0.0 {
                let side = direction.signum();
                return [depth, -2.0 * depth / a * side, 2.0 * depth / (a * a), 0.0];
            }
        }
        self.jet(x)
    }

    /// r(x) and its first three derivatives.
    pub fn jet(&self, x: f64) -> Jet {
        let tau = std::f64::consts::TAU;
        match *self {
            Profile::None => [0.0; 4],
            Profile::CosineDip { x0, length, depth } => {
                let u = x - x0;
                if !(0.0..=length).contains(&u) {
                    return [0.0; 4];
                }
                let k = tau / length;
                let (s, c) = (k * u).sin_cos();
                let h = 0.5 * depth;
                [h * (1.0 - c), h * k * s, h * k * k * c, -h * k * k * k * s]
            }
            Profile::DippedJoint { x0, length, depth } => {
                let a = 0.5 * length;
                let u = x - (x0 + a);
                if u.abs() >= a {
                    return [0.0; 4];
                }
                let side = if u > 0.0 {
                    1.0
                } else if u < 0.0 {
                    -1.0
                } else {
                    0.0
                };
                let q = 1.0 - u.abs() / a;
                [
                    depth * q * q,
                    -2.0 * depth * q / a * side,
                    2.0 * depth / (a * a),
                    0.0,
                ]
            }
            Profile::Sinusoid {
                x0,
                amplitude,
                wavelength,
            } => {
                let k = tau / wavelength;
                let (s, c) = (k * (x - x0)).sin_cos();
                let a = amplitude;
                [a * s, a * k * c, -a * k * k * s, -a * k * k * k * c]
            }
            Profile::Random(ref harmonics) => {
                let mut j = [0.0; 4];
                for h in harmonics {
                    let (s, c) = (h.omega * x + h.phase).sin_cos();
                    let (a, w) = (h.amplitude, h.omega);
                    j[0] += a * c;
                    j[1] -= a * w * s;
                    j[2] -= a * w * w * c;
                    j[3] += a * w * w * w * s;
                }
                j
            }
        }
    }

    /// The standard deviation of a random profile over the track (sqrt of the sum of A^2 / 2),
    /// 0 for the others.
    pub fn rms(&self) -> f64 {
        match self {
            Profile::Random(h) => h
                .iter()
                .map(|h| 0.5 * h.amplitude * h.amplitude)
                .sum::<f64>()
                .sqrt(),
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::spectra::{synthesize, Spectrum};
    use super::*;

    /// Central differences of r, r', r'' against r', r'', r''' away from the kinks.
    /// Tolerance: the truncation error of the central difference, h^2 / 6 |r''''| relative to the
    /// derivative's scale, is 1e-7 for h = 1e-4 and these wavelengths; rounding adds
    /// eps |r| / h = 1e-12 relative: 1e-6 bounds both.
    fn check_derivatives(p: &Profile, xs: &[f64], scale: [f64; 3]) {
        let h = 1e-4;
        for &x in xs {
            let (lo, hi, j) = (p.jet(x - h), p.jet(x + h), p.jet(x));
            for k in 0..3 {
                let fd = (hi[k] - lo[k]) / (2.0 * h);
                assert!(
                    (fd - j[k + 1]).abs() <= 1e-6 * scale[k],
                    "{p:?} at x = {x}: derivative {} is {} but differences give {fd}",
                    k + 1,
                    j[k + 1]
                );
            }
        }
    }

    #[test]
    fn cosine_dip_has_its_depth_at_the_centre_and_is_level_outside() {
        let p = Profile::CosineDip {
            x0: 10.0,
            length: 4.0,
            depth: 2e-3,
        };
        assert_eq!(p.jet(12.0)[0], 2e-3); // the centre: d/2 (1 - cos pi) = d exactly
        assert!(p.jet(12.0)[1].abs() < 1e-18);
        for x in [0.0, 9.999, 14.001, 100.0] {
            assert_eq!(p.jet(x), [0.0; 4], "x = {x}");
        }
        // Continuity of r and r' at both ends (r' is zero there from both sides); the dip
        // is a dip: r >= 0 inside.
        for end in [10.0, 14.0] {
            let (inside, outside) = if end == 10.0 {
                (p.jet(end + 1e-9), p.jet(end - 1e-9))
            } else {
                (p.jet(end - 1e-9), p.jet(end + 1e-9))
            };
            assert!((inside[0] - outside[0]).abs() < 1e-20);
            assert!((inside[1] - outside[1]).abs() < 1e-11);
        }
        assert!((0..=400).all(|i| p.jet(10.0 + 0.01 * i as f64)[0] >= 0.0));
        // Its length: non-zero exactly on (x0, x0 + L).
        assert!(p.jet(10.0 + 1e-6)[0] > 0.0 && p.jet(14.0 - 1e-6)[0] > 0.0);
        // Scales: the largest |r^(k)| is d/2 k^k.
        let (h, k) = (1e-3, std::f64::consts::TAU / 4.0);
        check_derivatives(
            &p,
            &[10.3, 11.0, 12.0, 13.7],
            [h * k, h * k * k, h * k.powi(3)],
        );
    }

    #[test]
    fn dipped_joint_is_deepest_at_the_joint_with_the_dip_angle() {
        let p = Profile::DippedJoint {
            x0: 0.0,
            length: 6.0,
            depth: 3e-3,
        };
        assert_eq!(p.jet(3.0)[0], 3e-3);
        // Slopes +-2 d / a on the two sides of the joint, level at the ends.
        assert!((p.jet(3.0 - 1e-9)[1] - 2.0 * 3e-3 / 3.0).abs() < 1e-11);
        assert!((p.jet(3.0 + 1e-9)[1] + 2.0 * 3e-3 / 3.0).abs() < 1e-11);
        assert!(p.jet(1e-9)[0] < 1e-20 && p.jet(1e-9)[1].abs() < 1e-11);
        assert_eq!(p.jet(-0.1), [0.0; 4]);
        assert_eq!(p.jet(6.1), [0.0; 4]);
        // On the cusp: the mean of the sides at rest, the side ahead when moving (the limit
        // of the slope from that side).
        assert_eq!(p.jet_toward(3.0, 0.0)[1], 0.0);
        for dir in [30.0_f64, -30.0] {
            let ahead = p.jet(3.0 + 1e-9 * dir.signum());
            let on = p.jet_toward(3.0, dir);
            assert_eq!(on[0], 3e-3);
            assert!(
                (on[1] - ahead[1]).abs() < 1e-11,
                "{dir}: {} vs {}",
                on[1],
                ahead[1]
            );
            assert_eq!(on[2], ahead[2]);
        }
        assert_eq!(p.jet_toward(2.0, 30.0), p.jet(2.0));
        check_derivatives(&p, &[0.5, 2.0, 4.0, 5.5], [1e-3, 1e-3, 1e-3]);
    }

    #[test]
    fn sinusoid_and_random_derivatives_match_differences() {
        let s = Profile::Sinusoid {
            x0: 1.0,
            amplitude: 1e-3,
            wavelength: 8.0,
        };
        let k = std::f64::consts::TAU / 8.0;
        check_derivatives(
            &s,
            &[0.0, 1.3, 7.7],
            [1e-3 * k, 1e-3 * k * k, 1e-3 * k.powi(3)],
        );
        let r = Profile::Random(synthesize(
            Spectrum::German { high: true },
            1.0,
            120.0,
            200,
            1.0,
            7,
        ));
        // Scales: the largest possible |r^(k)| is the sum of A Omega^k.
        let Profile::Random(h) = &r else {
            unreachable!()
        };
        let bound = |k: i32| h.iter().map(|h| h.amplitude * h.omega.powi(k)).sum::<f64>();
        check_derivatives(&r, &[0.0, 3.3, 123.4], [bound(1), bound(2), bound(3)]);
    }

    #[test]
    fn the_same_seed_gives_the_same_profile_and_another_seed_another() {
        let make = |seed| {
            Profile::Random(synthesize(
                Spectrum::Fra { class: 4 },
                1.0,
                120.0,
                300,
                1.0,
                seed,
            ))
        };
        let (a, b, c) = (make(5), make(5), make(6));
        assert_eq!(a, b);
        let xs: Vec<f64> = (0..100).map(|i| i as f64 * 0.37).collect();
        assert!(xs.iter().all(|&x| a.jet(x) == b.jet(x)));
        // Different seeds: uncorrelated profiles; their difference is as large as the profiles.
        let diff: f64 = xs.iter().map(|&x| (a.jet(x)[0] - c.jet(x)[0]).abs()).sum();
        let size: f64 = xs.iter().map(|&x| a.jet(x)[0].abs()).sum();
        assert!(diff > 0.3 * size, "{diff} vs {size}");
    }
}
