//! Power spectral densities of the vertical track irregularity (longitudinal level) and their
//! synthesis as a sum of cosines: one implementation for the model's built-in random profile
//! (`trackvehicle-model`, geometry.rs) and the TrackIrregularity companion, so that the same
//! seed gives the same harmonics in both.
//!
//! **Convention.** Omega is the spatial angular frequency [rad/m] (Omega = 2 pi / wavelength);
//! every spectrum is **one-sided**, S(Omega) in m^2/(rad/m) on 0 < Omega < infinity, so that the
//! variance of the profile is the integral of S over the band: sigma^2 = int S dOmega. A source
//! that treats the same formula as two-sided (int over -inf..inf) has twice this variance: set
//! the model's `random.scale` to 2 for it.
//!
//! **German spectra** (Deutsche Bahn; ERRI B176/DT 290, 1993, "B 176/3 Benchmark problem:
//! results and assessment"; e.g. Claus & Schiehlen, Vehicle System Dynamics 28 (1998) suppl.;
//! Zhai, "Vehicle-Track Coupled Dynamics", Springer 2020), vertical profile:
//!
//! ```text
//! S_v(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_r^2) (Omega^2 + Omega_c^2))
//! Omega_c = 0.8246 rad/m, Omega_r = 0.0206 rad/m,
//! A_v = 4.032e-7 m^2 rad/m (low disturbance), 1.080e-6 m^2 rad/m (high disturbance)
//! ```
//!
//! **FRA spectra** (US Federal Railroad Administration track classes; Hamid & Yang,
//! Transportation Research Record 838 (1981) 19-26; Garg & Dukkipati, "Dynamics of Railway
//! Vehicle Systems", Academic Press 1984), vertical profile:
//!
//! ```text
//! S_v(Omega) = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)),  k = 0.25
//! Omega_c = 0.8245 rad/m, A_v [cm^2 rad/m] = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339
//! for classes 1 (worst) to 6 (best); here A_v is converted to m^2 rad/m (x 1e-4)
//! ```
//!
//! The constants were checked against several independent public implementations.
//!
//! **Synthesis.** N harmonics on equal bins of width dOmega over [2 pi / lambda_max,
//! 2 pi / lambda_min]; harmonic n has a frequency drawn uniformly in its bin, a phase drawn
//! uniformly in [0, 2 pi) and the amplitude A_n = sqrt(2 S(Omega_n) dOmega), so that its variance
//! A_n^2 / 2 is S(Omega_n) dOmega, an unbiased sample of the band integral of the bin. Random
//! frequencies (rather than bin centres) keep the profile from repeating with the period
//! 2 pi / dOmega.

#![forbid(unsafe_code)]

/// A vertical-profile spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// German spectrum, low (`high == false`) or high disturbance.
    German { high: bool },
    /// FRA track class 1 to 6.
    Fra { class: u8 },
}

/// German spectrum: Omega_c [rad/m].
pub const GERMAN_OMEGA_C: f64 = 0.8246;
/// German spectrum: Omega_r [rad/m].
pub const GERMAN_OMEGA_R: f64 = 0.0206;
/// German spectrum: A_v for low and high disturbance [m^2 rad/m].
pub const GERMAN_A_V: [f64; 2] = [4.032e-7, 1.080e-6];
/// FRA spectrum: Omega_c [rad/m].
pub const FRA_OMEGA_C: f64 = 0.8245;
/// FRA spectrum: the factor k.
pub const FRA_K: f64 = 0.25;
/// FRA spectrum: A_v of classes 1 to 6 [cm^2 rad/m].
pub const FRA_A_V_CM2: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];

impl Spectrum {
    /// The spectrum of the model's `random.spectrum` code: 1 to 6 FRA class 1 to 6, 7 German low
    /// disturbance, 8 German high disturbance.
    pub fn from_code(code: i32) -> Option<Spectrum> {
        match code {
            1..=6 => Some(Spectrum::Fra { class: code as u8 }),
            7 => Some(Spectrum::German { high: false }),
            8 => Some(Spectrum::German { high: true }),
            _ => None,
        }
    }

    pub fn name(self) -> String {
        match self {
            Spectrum::German { high: false } => "German low disturbance".into(),
            Spectrum::German { high: true } => "German high disturbance".into(),
            Spectrum::Fra { class } => format!("FRA class {class}"),
        }
    }

    /// S(Omega) [m^2/(rad/m)], one-sided, for Omega > 0 [rad/m].
    pub fn density(self, omega: f64) -> f64 {
        let w2 = omega * omega;
        match self {
            Spectrum::German { high } => {
                let a = GERMAN_A_V[high as usize];
                let (c2, r2) = (GERMAN_OMEGA_C.powi(2), GERMAN_OMEGA_R.powi(2));
                a * c2 / ((w2 + r2) * (w2 + c2))
            }
            Spectrum::Fra { class } => {
                let a = FRA_A_V_CM2[(class - 1) as usize] * 1e-4;
                let c2 = FRA_OMEGA_C.powi(2);
                FRA_K * a * c2 / (w2 * (w2 + c2))
            }
        }
    }

    /// The integral of S over [a, b] (0 < a < b) [m^2], in closed form by partial fractions:
    /// German: Omega_c^2 / ((W + r^2)(W + c^2)) = c^2/(c^2 - r^2) (1/(W + r^2) - 1/(W + c^2));
    /// FRA: c^2 / (W (W + c^2)) = 1/W - 1/(W + c^2), with W = Omega^2.
    pub fn band_variance(self, a: f64, b: f64) -> f64 {
        match self {
            Spectrum::German { high } => {
                let av = GERMAN_A_V[high as usize];
                let (c, r) = (GERMAN_OMEGA_C, GERMAN_OMEGA_R);
                let f = |w: f64| (w / r).atan() / r - (w / c).atan() / c;
                av * c * c / (c * c - r * r) * (f(b) - f(a))
            }
            Spectrum::Fra { class } => {
                let av = FRA_A_V_CM2[(class - 1) as usize] * 1e-4;
                let c = FRA_OMEGA_C;
                let f = |w: f64| -1.0 / w - (w / c).atan() / c;
                FRA_K * av * (f(b) - f(a))
            }
        }
    }
}

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a 64-bit state advanced by the golden-ratio increment and mixed; enough for
/// phases and frequencies, and the same sequence on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// One harmonic A cos(Omega x + phi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    pub amplitude: f64,
    pub omega: f64,
    pub phase: f64,
}

/// A sum of harmonics sampling `spectrum` (module docs): `count` harmonics over the wavelengths
/// [lambda_min, lambda_max] [m], the density scaled by `scale`, from the seed.
pub fn synthesize(
    spectrum: Spectrum,
    lambda_min: f64,
    lambda_max: f64,
    count: usize,
    scale: f64,
    seed: u64,
) -> Vec<Harmonic> {
    let tau = std::f64::consts::TAU;
    let (w_min, w_max) = (tau / lambda_max, tau / lambda_min);
    let dw = (w_max - w_min) / count as f64;
    let mut rng = SplitMix64::new(seed);
    (0..count)
        .map(|n| {
            let omega = w_min + (n as f64 + rng.next_f64()) * dw;
            let phase = tau * rng.next_f64();
            Harmonic {
                amplitude: (2.0 * scale * spectrum.density(omega) * dw).sqrt(),
                omega,
                phase,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Composite Simpson on a logarithmic grid (the densities fall like 1/Omega^4).
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let (la, lb) = (a.ln(), b.ln());
        let h = (lb - la) / n as f64;
        let g = |u: f64| f(u.exp()) * u.exp();
        let mut s = g(la) + g(lb);
        for i in 1..n {
            s += g(la + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    #[test]
    fn band_variances_in_closed_form_equal_the_quadrature_of_the_densities() {
        // Simpson with 20 000 panels on a log grid: error far below 1e-10 relative here.
        for code in 1..=8 {
            let s = Spectrum::from_code(code).unwrap();
            let (a, b) = (std::f64::consts::TAU / 120.0, std::f64::consts::TAU);
            let exact = s.band_variance(a, b);
            let quad = simpson(|w| s.density(w), a, b, 20_000);
            assert!(
                ((exact - quad) / exact).abs() < 1e-10,
                "{}: {exact} vs {quad}",
                s.name()
            );
        }
    }

    #[test]
    fn the_constants_give_the_published_shape() {
        // German: S ~ A_v / Omega^2 well between Omega_r and Omega_c; FRA ~ k A_v / Omega^2
        // below Omega_c: both within 1 % at Omega = 0.2 rad/m (the corner terms are (Omega_r /
        // Omega)^2 = 1 % and (Omega / Omega_c)^2 = 6 %, so compare with those included).
        let w: f64 = 0.2;
        let g = Spectrum::German { high: false }.density(w);
        let approx = 4.032e-7 / (w * w + 0.0206f64.powi(2)) / (1.0 + (w / 0.8246).powi(2));
        assert!((g / approx - 1.0).abs() < 1e-12);
        let f = Spectrum::Fra { class: 6 }.density(w);
        assert!(
            (f * w * w * (1.0 + (w / 0.8245).powi(2)) / (0.25 * 0.0339e-4) - 1.0).abs() < 1e-12
        );
        // Class 1 is the roughest, class 6 the smoothest; high disturbance above low.
        for c in 1..6 {
            assert!(
                Spectrum::Fra { class: c }.density(w) > Spectrum::Fra { class: c + 1 }.density(w)
            );
        }
        assert!(Spectrum::German { high: true }.density(w) > g);
        assert_eq!(Spectrum::from_code(0), None);
        assert_eq!(Spectrum::from_code(9), None);
    }

    #[test]
    fn splitmix64_gives_the_reference_sequence() {
        // The first outputs for seed 1234567, as listed with the reference implementation
        // (Vigna, prng.di.unimi.it, splitmix64.c).
        let mut r = SplitMix64::new(1234567);
        let first = [
            6457827717110365317u64,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for x in first {
            assert_eq!(r.next_u64(), x);
        }
    }

    /// The standard deviation of sum_n S(Omega_n) dOmega, Omega_n uniform in bin n: the square
    /// root of the sum over the bins of dOmega^2 Var S(U) = dOmega int S^2 - (int S)^2.
    pub fn synthesis_spread(s: Spectrum, lambda_min: f64, lambda_max: f64, n: usize) -> f64 {
        let tau = std::f64::consts::TAU;
        let (a, b) = (tau / lambda_max, tau / lambda_min);
        let dw = (b - a) / n as f64;
        (0..n)
            .map(|k| {
                let (lo, hi) = (a + k as f64 * dw, a + (k + 1) as f64 * dw);
                let mean = s.band_variance(lo, hi);
                let square = simpson(|w| s.density(w).powi(2), lo, hi, 64);
                (dw * square - mean * mean).max(0.0)
            })
            .sum::<f64>()
            .sqrt()
    }

    #[test]
    fn the_harmonics_carry_the_band_variance() {
        // Sum of A_n^2 / 2 against the closed-form band integral. Each term S(Omega_n) dOmega is
        // an unbiased sample of its bin's integral, so the sum deviates from the integral by a
        // random error whose standard deviation follows from the spectrum (synthesis_spread):
        // 1.0 % of the variance for the German spectra, 1.2 % for the FRA ones (measured), as
        // both fall like 1 / Omega^2 below Omega_c and the first bins carry most of the
        // variance. The bound is 4 of those standard deviations, for every seed.
        for code in [1, 6, 7, 8] {
            let s = Spectrum::from_code(code).unwrap();
            let exact = s.band_variance(std::f64::consts::TAU / 120.0, std::f64::consts::TAU);
            let sigma = synthesis_spread(s, 1.0, 120.0, 1000);
            for seed in [1, 42, 1234] {
                let h = synthesize(s, 1.0, 120.0, 1000, 1.0, seed);
                let var: f64 = h.iter().map(|h| h.amplitude * h.amplitude / 2.0).sum();
                assert!(
                    (var - exact).abs() < 4.0 * sigma,
                    "{} seed {seed}: {var} vs {exact} (sigma {sigma})",
                    s.name()
                );
            }
        }
    }
}
