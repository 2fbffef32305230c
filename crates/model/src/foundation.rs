//! Layered track foundations (issue 11, part 1): the rail on pads, the sleepers as a smeared
//! mass layer on the ballast, and optionally a ballast mass layer on the subgrade.
//!
//! Per metre of track, both rails together (like the paper's s and k), with p the Laplace
//! variable of the time factor e^{p t}:
//!
//! ```text
//! rail pad   P(p) = sp + kp p        sleeper    ms p^2        ballast  B(p) = sb + kb p
//! ballast mass mb p^2                subgrade   G(p) = sg + kg p
//! ```
//!
//! The rail sees the foundation's dynamic stiffness K(p) = F(p) / Q(p):
//!
//! ```text
//! two_layer:    K = P (ms p^2 + B) / (P + ms p^2 + B)
//! three_layer:  K = P (ms p^2 + Be) / (P + ms p^2 + Be),  Be = B (mb p^2 + G) / (B + mb p^2 + G)
//! ```
//!
//! (the paper's Winkler layer is K = s + k p). In the moving frame xi = x - v t a rail field
//! e^{lambda xi} e^{w t} is seen by the foundation at p = w - v lambda, so the rail equation
//! I E lambda^4 + rho A p^2 + K(p) = load becomes, with the denominator cleared,
//!
//! ```text
//! N(lambda; w) = (I E lambda^4 + rho A p^2) Q(p) + F(p),  p = w - v lambda,
//! ```
//!
//! a polynomial of degree 6 (two layers) or 8 (three) in lambda for v > 0, and of degree 4 at
//! v = 0. The rail's Green's function is the inverse Fourier transform of Q / N:
//! B(eta, w) = sum over the roots lambda_j left of the imaginary axis of
//! Q(lambda_j) e^{lambda_j eta} / N'(lambda_j) for eta >= 0, minus the sum over the right ones
//! for eta < 0. Q / N falls like 1 / (I E lambda^4), so B, B' and B'' are continuous at eta = 0
//! and B''' jumps by 1 / (I E), as for the Winkler beam.
//!
//! **The split of the roots.** Two roots lie left and 2 + 2n right (n = 1 or 2 mass layers): the
//! beam's two pairs as for the Winkler beam, plus the foundation's waves, which for large |w|
//! sit near (w - p_Q) / v with p_Q a free frequency of the foundation on a clamped rail (a zero
//! of Q, Re p_Q < 0): sleepers struck by the passing load ring on behind it (eta < 0). As v -> 0
//! they leave to +infinity and the split becomes the Winkler beam's two and two.
//!
//! **Accuracy.** The roots come from the Aberth-Ehrlich iteration ([`crate::roots`]; the
//! eigenvalues of the companion matrix where it does not settle), each polished by Newton's
//! method on N. Residues are taken root by root, except for roots of one side closer
//! than 5 % of their size, whose two terms (which nearly cancel) are taken together as the
//! divided difference of e^{lambda eta} Q / prod(other factors), cancellation-free as in
//! [`crate::beam`]: B stays continuous where two roots coincide.

use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use serde::{Deserialize, Serialize};

use crate::beam::{divided_differences, Cut, Green};
use crate::error::ModelError;
pub use crate::roots::{polish_roots, polynomial_roots};

/// The foundation under the rail, as the configuration's `"foundation"` object (SI, per metre
/// of track, both rails together).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Foundation {
    /// The paper's damped Winkler layer: stiffness s [N/m^2] and damping k [N s/m^2].
    Winkler { s: f64, k: f64 },
    /// Rail pads (sp, kp) on smeared sleepers (ms) on ballast (sb, kb).
    TwoLayer {
        sp: f64,
        kp: f64,
        ms: f64,
        sb: f64,
        kb: f64,
    },
    /// As `two_layer`, the ballast carrying a ballast mass layer (mb) on the subgrade (sg, kg).
    ThreeLayer {
        sp: f64,
        kp: f64,
        ms: f64,
        sb: f64,
        kb: f64,
        mb: f64,
        sg: f64,
        kg: f64,
    },
}

/// A layered foundation (two or three layers): the part of [`Foundation`] beyond the Winkler
/// layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layers {
    /// Rail pad stiffness sp [N/m^2].
    pub sp: f64,
    /// Rail pad damping kp [N s/m^2].
    pub kp: f64,
    /// Sleeper mass ms [kg/m].
    pub ms: f64,
    /// Ballast stiffness sb [N/m^2].
    pub sb: f64,
    /// Ballast damping kb [N s/m^2].
    pub kb: f64,
    /// The ballast mass layer and subgrade of a three-layer foundation.
    pub subgrade: Option<Subgrade>,
}

/// The third layer: a ballast mass on the subgrade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Subgrade {
    /// Ballast mass mb [kg/m].
    pub mb: f64,
    /// Subgrade stiffness sg [N/m^2].
    pub sg: f64,
    /// Subgrade damping kg [N s/m^2].
    pub kg: f64,
}

/// One parameter of a layered foundation: its key, unit and documented range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerParameter {
    pub key: &'static str,
    /// The full name: in errors and as the FMUs' parameter (`track.foundation.sp`).
    pub name: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub range: (f64, f64),
    pub description: &'static str,
}

/// The layered foundation's parameters in the order of [`Layers::values`] (docs/track.md,
/// "Layered foundations", for typical values and their sources).
pub const LAYER_PARAMETERS: [LayerParameter; 8] = [
    LayerParameter {
        key: "sp",
        name: "track.foundation.sp",
        unit: "N/m2",
        display_unit: Some("MN/m2"),
        range: (1e6, 1e11),
        description: "rail pad stiffness per metre, both rails",
    },
    LayerParameter {
        key: "kp",
        name: "track.foundation.kp",
        unit: "N.s/m2",
        display_unit: Some("kN.s/m2"),
        range: (1e3, 1e7),
        description: "rail pad damping per metre, both rails",
    },
    LayerParameter {
        key: "ms",
        name: "track.foundation.ms",
        unit: "kg/m",
        display_unit: None,
        range: (1.0, 1e4),
        description: "sleeper mass per metre",
    },
    LayerParameter {
        key: "sb",
        name: "track.foundation.sb",
        unit: "N/m2",
        display_unit: Some("MN/m2"),
        range: (1e5, 1e10),
        description: "ballast stiffness per metre",
    },
    LayerParameter {
        key: "kb",
        name: "track.foundation.kb",
        unit: "N.s/m2",
        display_unit: Some("kN.s/m2"),
        range: (1e3, 1e7),
        description: "ballast damping per metre",
    },
    LayerParameter {
        key: "mb",
        name: "track.foundation.mb",
        unit: "kg/m",
        display_unit: None,
        range: (1.0, 1e5),
        description: "ballast mass per metre (three layers)",
    },
    LayerParameter {
        key: "sg",
        name: "track.foundation.sg",
        unit: "N/m2",
        display_unit: Some("MN/m2"),
        range: (1e5, 1e10),
        description: "subgrade stiffness per metre (three layers)",
    },
    LayerParameter {
        key: "kg",
        name: "track.foundation.kg",
        unit: "N.s/m2",
        display_unit: Some("kN.s/m2"),
        range: (0.0, 1e7),
        description: "subgrade damping per metre (three layers)",
    },
];

/// The foundation as the FMUs set it: a type number (`track.foundation`: 0 the Winkler layer
/// of track.s and track.k, 1 two layers, 2 three layers) and the eight layer values in the
/// order of [`LAYER_PARAMETERS`] (`track.foundation.sp` ... `track.foundation.kg`), kept
/// whatever the type, so that switching the type back and forth loses nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoundationChoice {
    pub kind: i32,
    pub values: [f64; 8],
}

impl Default for FoundationChoice {
    /// The Winkler layer; the layer values those of [`Layers::typical_three_layer`] (with
    /// type 1 its pads, sleepers and ballast on a rigid base: solved at 0, 30 and 80 m/s,
    /// where [`Layers::typical_two_layer`]'s five with the subgrade's three put vehicle modes
    /// behind the continuous spectrum at speed).
    fn default() -> Self {
        let t = Layers::typical_three_layer();
        let g = t.subgrade.expect("three layers have a subgrade");
        FoundationChoice {
            kind: 0,
            values: [t.sp, t.kp, t.ms, t.sb, t.kb, g.mb, g.sg, g.kg],
        }
    }
}

impl FoundationChoice {
    /// The choice that selects `layers` (the Winkler layer for None), the values a type does
    /// not use those of the default.
    pub fn of(layers: Option<Layers>) -> FoundationChoice {
        let mut c = FoundationChoice::default();
        if let Some(l) = layers {
            c.kind = 1;
            c.values[..5].copy_from_slice(&[l.sp, l.kp, l.ms, l.sb, l.kb]);
            if let Some(g) = l.subgrade {
                c.kind = 2;
                c.values[5..].copy_from_slice(&[g.mb, g.sg, g.kg]);
            }
        }
        c
    }

    /// The layers the type selects (None for the Winkler layer and for a type out of range,
    /// which [`FoundationChoice::validate`] refuses).
    pub fn layers(&self) -> Option<Layers> {
        let [sp, kp, ms, sb, kb, mb, sg, kg] = self.values;
        let two = Layers {
            sp,
            kp,
            ms,
            sb,
            kb,
            subgrade: None,
        };
        match self.kind {
            1 => Some(two),
            2 => Some(Layers {
                subgrade: Some(Subgrade { mb, sg, kg }),
                ..two
            }),
            _ => None,
        }
    }

    /// Sets the type from an FMU's value (out of range kept as given, up to i32::MAX, and
    /// refused by [`FoundationChoice::validate`]).
    pub fn set_kind(&mut self, x: f64) {
        self.kind = if x.is_finite() && x.abs() < 1e9 {
            x as i32
        } else {
            i32::MAX
        };
    }

    /// The type is 0, 1 or 2 (the values are checked with the parameters, by name, where the
    /// type uses them).
    pub fn validate(&self) -> Result<(), ModelError> {
        if (0..=2).contains(&self.kind) {
            return Ok(());
        }
        Err(ModelError::InvalidParameter {
            name: "track.foundation",
            value: f64::from(self.kind),
            allowed: "0 (winkler: track.s, track.k), 1 (two_layer: track.foundation.sp to .kb) or 2 (three_layer: .sp to .kg)".into(),
        })
    }
}

impl Foundation {
    /// The layered part, `None` for the Winkler layer.
    pub fn layers(&self) -> Option<Layers> {
        match *self {
            Foundation::Winkler { .. } => None,
            Foundation::TwoLayer { sp, kp, ms, sb, kb } => Some(Layers {
                sp,
                kp,
                ms,
                sb,
                kb,
                subgrade: None,
            }),
            Foundation::ThreeLayer {
                sp,
                kp,
                ms,
                sb,
                kb,
                mb,
                sg,
                kg,
            } => Some(Layers {
                sp,
                kp,
                ms,
                sb,
                kb,
                subgrade: Some(Subgrade { mb, sg, kg }),
            }),
        }
    }
}

impl Layers {
    /// A ballasted track on concrete sleepers in two layers, per metre for both rails from the
    /// per-support values of Table 1 of "Study on transmission characteristics of vertical rail
    /// vibrations in ballast track", Math. Probl. Eng. 2017, 5872419 (pad 225 kN/mm with loss
    /// factor 0.25, half sleeper 170 kg, ballast 20 kN/mm per half sleeper with loss factor 1,
    /// sleepers 0.55 m apart; the loss factors as viscous damping at 500 Hz for the pad and
    /// 100 Hz for the ballast). Its static stiffness, 6.7e7 N/m^2, is near the paper's s.
    pub fn typical_two_layer() -> Layers {
        Layers {
            sp: 8.2e8,
            kp: 6.5e4,
            ms: 618.0,
            sb: 7.3e7,
            kb: 1.2e5,
            subgrade: None,
        }
    }

    /// A ballasted track in three layers, per metre for both rails from the per-support values
    /// of Zhai, Wang and Lin, J. Sound Vib. 270 (2004) 673-683, as transcribed in the TTB-2D
    /// track model (pad 6.5e7 N/m and 7.5e4 N s/m, half sleeper 125.5 kg, ballast 531.4 kg,
    /// 1.3775e8 N/m and 5.88e4 N s/m, subgrade 7.75e7 N/m and 3.115e4 N s/m, sleepers 0.6 m
    /// apart; docs/track.md says what was and was not checked against the paper).
    pub fn typical_three_layer() -> Layers {
        Layers {
            sp: 2.17e8,
            kp: 2.5e5,
            ms: 418.0,
            sb: 4.59e8,
            kb: 1.96e5,
            subgrade: Some(Subgrade {
                mb: 1771.0,
                sg: 2.58e8,
                kg: 1.04e5,
            }),
        }
    }

    /// The foundation object of the configuration.
    pub fn foundation(&self) -> Foundation {
        let Layers {
            sp,
            kp,
            ms,
            sb,
            kb,
            subgrade,
        } = *self;
        match subgrade {
            None => Foundation::TwoLayer { sp, kp, ms, sb, kb },
            Some(Subgrade { mb, sg, kg }) => Foundation::ThreeLayer {
                sp,
                kp,
                ms,
                sb,
                kb,
                mb,
                sg,
                kg,
            },
        }
    }

    /// The configuration's type name.
    pub fn kind(&self) -> &'static str {
        if self.subgrade.is_some() {
            "three_layer"
        } else {
            "two_layer"
        }
    }

    /// The values in the order of [`LAYER_PARAMETERS`] (five for two layers, eight for three).
    pub fn values(&self) -> Vec<f64> {
        let mut out = vec![self.sp, self.kp, self.ms, self.sb, self.kb];
        if let Some(g) = self.subgrade {
            out.extend([g.mb, g.sg, g.kg]);
        }
        out
    }

    /// Every value finite and within its documented range; the error names the parameter
    /// (`track.foundation.sp`), its value and the range. The pads and the ballast must be
    /// damped (kp, kb >= 1e3 N s/m^2): undamped pads leave the rail's short bending waves
    /// undamped (the continuous spectrum reaches the imaginary axis as kappa -> infinity), an
    /// undamped ballast under two layers a free wave of rail and sleepers moving together
    /// (E I kappa^4 / (rho A) = sb / ms), and an undamped sleeper layer struck by a moving
    /// load would ring for ever behind it.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (value, par) in self.values().into_iter().zip(LAYER_PARAMETERS) {
            let (lo, hi) = par.range;
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(ModelError::InvalidParameter {
                    name: par.name,
                    value,
                    allowed: format!("{lo:e} to {hi:e} [{}] ({})", par.unit, par.description),
                });
            }
        }
        Ok(())
    }

    /// The numerator F and denominator Q of the dynamic stiffness K = F / Q as real polynomials
    /// in p (ascending coefficients; module docs).
    pub fn stiffness_polynomials(&self) -> (Poly, Poly) {
        let pad = Poly::new(&[self.sp, self.kp]);
        let sleeper = Poly::new(&[0.0, 0.0, self.ms]);
        let ballast = Poly::new(&[self.sb, self.kb]);
        match self.subgrade {
            None => {
                let below = sleeper.add(&ballast);
                (pad.mul(&below), pad.add(&below))
            }
            Some(g) => {
                let lower = Poly::new(&[g.sg, g.kg, g.mb]);
                let r = ballast.add(&lower);
                let inner = ballast.mul(&lower);
                // K = P (ms p^2 R + B L) / ((P + ms p^2) R + B L), L = mb p^2 + G.
                let below = sleeper.mul(&r).add(&inner);
                let q = pad.add(&sleeper).mul(&r).add(&inner);
                (pad.mul(&below), q)
            }
        }
    }

    /// The dynamic stiffness K(p) the rail sees [N/m^2], p the Laplace variable [1/s].
    pub fn dynamic_stiffness(&self, p: C64) -> C64 {
        let pad = self.sp + self.kp * p;
        let below = self.ms * p * p + self.below_sleeper(p);
        pad * below / (pad + below)
    }

    /// The stiffness under the sleepers: the ballast, in series with the ballast mass on the
    /// subgrade for three layers.
    fn below_sleeper(&self, p: C64) -> C64 {
        let b = self.sb + self.kb * p;
        match self.subgrade {
            None => b,
            Some(g) => {
                let l = g.mb * p * p + g.sg + g.kg * p;
                b * l / (b + l)
            }
        }
    }

    /// The static stiffness K(0), the layers' springs in series [N/m^2].
    pub fn static_stiffness(&self) -> f64 {
        self.dynamic_stiffness(C64::new(0.0, 0.0)).re
    }

    /// Total mass of the foundation's layers per metre [kg/m].
    pub fn mass(&self) -> f64 {
        self.ms + self.subgrade.map_or(0.0, |g| g.mb)
    }

    /// Mass and stiffness matrices of the undamped chain rail - sleepers (- ballast) at the wave
    /// number kappa, for the free waves Omega^2 M x = K x of the layered track.
    fn chain(&self, ei: f64, rho_a: f64, kappa: f64) -> (Vec<f64>, DMatrix<f64>) {
        let masses = match self.subgrade {
            None => vec![rho_a, self.ms],
            Some(g) => vec![rho_a, self.ms, g.mb],
        };
        let k = chain_matrix(
            ei * kappa.powi(4),
            self.sp,
            self.sb,
            self.subgrade.map(|g| g.sg),
        );
        (masses, k)
    }

    /// The damping matrix of the chain rail - sleepers (- ballast), as [`Self::chain`]'s
    /// stiffness.
    fn chain_damping(&self) -> DMatrix<f64> {
        chain_matrix(0.0, self.kp, self.kb, self.subgrade.map(|g| g.kg))
    }

    /// An upper bound on the real part of every free-wave frequency p of the layered track, at
    /// every wave number, and of the same track with its stiffnesses (rail bending, pads,
    /// ballast, subgrade) multiplied by any factor >= 1 [1/s]; `None` where the bound is not
    /// finite.
    ///
    /// A free wave solves (p^2 M + p C + K(kappa)) x = 0 for the chain's mass, damping and
    /// stiffness matrices (symmetric, M and K positive definite, C positive semidefinite), so
    /// p is a root of m p^2 + c p + k = 0 with m = x* M x, c = x* C x, k = x* K x: either
    /// complex, with Re p = -c / (2 m) <= -mu_min(C, M) / 2, or real, below the larger root
    /// (-c + sqrt(c^2 - 4 m k)) / (2 m) <= -k / c <= -1 / nu_max(C, K(0)), the mu and nu the
    /// eigenvalues of the pencils (K(kappa) >= K(0), and a stiffened K larger still). No
    /// stiffness enters the first bound, which on the typical tracks is within 0.01 % (three
    /// layers) and 6 % (two) of the cut's rightmost point.
    pub fn re_max_bound(&self, ei: f64, rho_a: f64) -> Option<f64> {
        let (m, k) = self.chain(ei, rho_a, 0.0);
        let c = self.chain_damping();
        let n = m.len();
        // mu_min(C, M) from M^-1/2 C M^-1/2 (M diagonal).
        let scaled = DMatrix::from_fn(n, n, |i, j| c[(i, j)] / (m[i] * m[j]).sqrt());
        let mu_min = scaled.symmetric_eigenvalues().min();
        // nu_max(C, K) from L^-1 C L^-T with K = L L^T.
        let l = k.cholesky()?.l();
        let li = l.try_inverse()?;
        let nu_max = (&li * c * li.transpose()).symmetric_eigenvalues().max();
        let complex = -0.5 * mu_min;
        let real = if nu_max > 0.0 {
            -1.0 / nu_max
        } else {
            f64::NEG_INFINITY
        };
        let bound = complex.max(real);
        bound.is_finite().then_some(bound)
    }

    /// The free-wave frequencies Omega_j(kappa) of the undamped layered track, ascending
    /// [rad/s]: one branch per layer plus the rail's. (The chain's coupling keeps them apart:
    /// sorted, they are the branches.)
    pub fn free_wave_branches(&self, ei: f64, rho_a: f64, kappa: f64) -> Vec<f64> {
        let (omega, n) = self.branches_at(ei, rho_a, kappa);
        omega[..n].to_vec()
    }

    /// [`Self::free_wave_branches`] without allocating (the critical velocity takes 400
    /// samples and the golden sections of each local minimum): M^-1/2 K M^-1/2 as a 2 x 2 or
    /// 3 x 3 matrix on the stack; the branches, ascending, and how many there are.
    fn branches_at(&self, ei: f64, rho_a: f64, kappa: f64) -> ([f64; 3], usize) {
        let rail = ei * kappa.powi(4) + self.sp;
        let mut values = match self.subgrade {
            None => {
                let a = nalgebra::Matrix2::new(
                    rail / rho_a,
                    -self.sp / (rho_a * self.ms).sqrt(),
                    -self.sp / (rho_a * self.ms).sqrt(),
                    (self.sp + self.sb) / self.ms,
                );
                let e = a.symmetric_eigenvalues();
                ([e[0], e[1], f64::INFINITY], 2)
            }
            Some(g) => {
                let rs = -self.sp / (rho_a * self.ms).sqrt();
                let sb = -self.sb / (self.ms * g.mb).sqrt();
                let a = nalgebra::Matrix3::new(
                    rail / rho_a,
                    rs,
                    0.0,
                    rs,
                    (self.sp + self.sb) / self.ms,
                    sb,
                    0.0,
                    sb,
                    (self.sb + g.sg) / g.mb,
                );
                let e = a.symmetric_eigenvalues();
                ([e[0], e[1], e[2]], 3)
            }
        };
        let n = values.1;
        for x in &mut values.0[..n] {
            *x = x.max(0.0).sqrt();
        }
        values.0[..n].sort_by(f64::total_cmp);
        values
    }

    /// The critical velocity of the undamped layered track [m/s]: the smallest speed at which
    /// the load keeps pace with a free wave whose group velocity equals its phase velocity, the
    /// smallest local minimum over kappa > 0 of the phase velocity Omega_j(kappa) / kappa of any
    /// branch (for the Winkler beam the paper's (4 E I s / (rho A)^2)^(1/4)). `None` if no
    /// branch has one.
    ///
    /// (The lowest branch's phase velocity itself falls to zero at large kappa, where the
    /// sleepers oscillate on a rail that no longer moves: at any speed an undamped sleeper layer
    /// is left ringing behind the load, which is why a layered foundation needs damping at
    /// v > 0; see [`Layers::validate`].)
    pub fn critical_velocity(&self, ei: f64, rho_a: f64) -> Option<f64> {
        let branches = self.chain(ei, rho_a, 1.0).0.len();
        // (Phase velocities are smooth in log kappa, their minima a decade wide: 400 samples,
        // 1.7 % apart, bracket each; 1200 found the same minima to rounding.)
        let (lo, hi, n) = ((1e-3f64).ln(), (1e3f64).ln(), 400);
        let step = (hi - lo) / n as f64;
        // Every branch's phase velocity from one eigenvalue problem per sample.
        let sampled: Vec<[f64; 3]> = (0..=n)
            .map(|i| {
                let kappa = (lo + step * i as f64).exp();
                let (mut b, n) = self.branches_at(ei, rho_a, kappa);
                b[..n].iter_mut().for_each(|o| *o /= kappa);
                b
            })
            .collect();
        let mut best: Option<f64> = None;
        for j in 0..branches {
            let phase = |ln_kappa: f64| {
                let kappa = ln_kappa.exp();
                self.branches_at(ei, rho_a, kappa).0[j] / kappa
            };
            let samples: Vec<f64> = sampled.iter().map(|b| b[j]).collect();
            for i in 1..n {
                if !(samples[i] <= samples[i - 1] && samples[i] <= samples[i + 1]) {
                    continue;
                }
                let x = lo + step * i as f64;
                let found = golden_minimum(&phase, x - step, x + step);
                best = Some(best.map_or(found, |b: f64| b.min(found)));
            }
        }
        best
    }
}

/// The symmetric tridiagonal matrix of the chain rail - sleepers (- ballast mass) on the
/// ground: `own` on the rail alone (its bending), `pad` between rail and sleepers, `ballast`
/// between the sleepers and the ballast mass (or the ground), `subgrade` between the ballast
/// mass and the ground (three layers).
fn chain_matrix(own: f64, pad: f64, ballast: f64, subgrade: Option<f64>) -> DMatrix<f64> {
    match subgrade {
        None => DMatrix::from_row_slice(2, 2, &[own + pad, -pad, -pad, pad + ballast]),
        Some(g) => DMatrix::from_row_slice(
            3,
            3,
            &[
                own + pad,
                -pad,
                0.0,
                -pad,
                pad + ballast,
                -ballast,
                0.0,
                -ballast,
                ballast + g,
            ],
        ),
    }
}

/// The minimum of f on [a, b] by golden sections (f unimodal there).
fn golden_minimum(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..45 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    f(0.5 * (a + b))
}

/// A real polynomial, ascending coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly(pub Vec<f64>);

impl Poly {
    fn new(c: &[f64]) -> Poly {
        Poly(c.to_vec())
    }

    fn add(&self, o: &Poly) -> Poly {
        let n = self.0.len().max(o.0.len());
        Poly(
            (0..n)
                .map(|i| self.0.get(i).unwrap_or(&0.0) + o.0.get(i).unwrap_or(&0.0))
                .collect(),
        )
    }

    fn mul(&self, o: &Poly) -> Poly {
        let mut out = vec![0.0; self.0.len() + o.0.len() - 1];
        for (i, a) in self.0.iter().enumerate() {
            for (j, b) in o.0.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly(out)
    }

    /// The value at p.
    pub fn eval(&self, p: C64) -> C64 {
        self.0
            .iter()
            .rev()
            .fold(C64::new(0.0, 0.0), |acc, c| acc * p + c)
    }

    /// The coefficients in lambda of this polynomial at p = w - v lambda.
    fn moving(&self, w: C64, v: f64) -> Vec<C64> {
        // Horner in p with p = w - v lambda: acc <- acc * (w - v lambda) + c, in place (the
        // coefficient of lambda^i takes w times its own and -v times that of lambda^(i-1)).
        let mut acc: Vec<C64> = vec![C64::new(0.0, 0.0); self.0.len()];
        for c in self.0.iter().rev() {
            for i in (1..acc.len()).rev() {
                acc[i] = acc[i] * w - acc[i - 1] * v;
            }
            acc[0] = acc[0] * w + c;
        }
        acc
    }
}

/// The moving rail on a layered foundation: N(lambda; w) and its roots.
#[derive(Debug, Clone, PartialEq)]
pub struct LayeredBeam {
    /// I E [N m^2].
    pub ei: f64,
    /// rho A [kg/m].
    pub rho_a: f64,
    /// Speed v [m/s].
    pub v: f64,
    pub layers: Layers,
    /// F of K = F / Q in p.
    f: Poly,
    /// Q in p.
    q: Poly,
}

/// Cuts remembered per thread by [`LayeredBeam::cut`].
const CUT_CACHE_SIZE: usize = 4;

thread_local! {
    /// The last cuts computed on this thread with their beams' parameters. The cut is a pure
    /// function of them, so the cache changes no result, only the cost: a spectrum search, its
    /// count, a train's completion and the forced response's fit each ask for the same cut
    /// (0.3 ms on the three-layer track, docs/performance.md).
    static CUT_CACHE: std::cell::RefCell<Vec<([u64; 11], Cut)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// Most roots right of the imaginary axis: the beam's two and the three-layer foundation's six.
pub const MAX_RIGHT: usize = 8;

/// N(lambda; w) at one w with its roots, ready for the Green's function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayeredFactored {
    pub w: C64,
    /// Coefficients of Q(w - v lambda) in lambda, ascending (degree 2n at most 4).
    q: [C64; 5],
    /// Leading coefficient of N in lambda.
    lead: C64,
    /// The roots left of the imaginary axis.
    pub left: [C64; 2],
    right: [C64; MAX_RIGHT],
    n_right: usize,
}

impl LayeredBeam {
    pub fn new(ei: f64, rho_a: f64, v: f64, layers: Layers) -> LayeredBeam {
        let (f, q) = layers.stiffness_polynomials();
        LayeredBeam {
            ei,
            rho_a,
            v,
            layers,
            f,
            q,
        }
    }

    /// N(lambda; w) (module docs).
    pub fn n(&self, lambda: C64, w: C64) -> C64 {
        let p = w - self.v * lambda;
        let l2 = lambda * lambda;
        (self.ei * l2 * l2 + self.rho_a * p * p) * self.q.eval(p) + self.f.eval(p)
    }

    /// The coefficients of N in lambda (ascending) and of Q(w - v lambda).
    fn coefficients(&self, w: C64) -> (Vec<C64>, Vec<C64>) {
        let q = self.q.moving(w, self.v);
        let f = self.f.moving(w, self.v);
        let p2 = Poly::new(&[0.0, 0.0, self.rho_a]).moving(w, self.v);
        let mut n = vec![C64::new(0.0, 0.0); q.len() + 4];
        for (i, qi) in q.iter().enumerate() {
            n[i + 4] += self.ei * qi;
            for (j, pj) in p2.iter().enumerate() {
                n[i + j] += pj * qi;
            }
        }
        for (i, fi) in f.iter().enumerate() {
            n[i] += fi;
        }
        // Coefficients that vanish with v (exactly at v = 0) leave the degree at 4 there.
        while n.len() > 5 && n.last().is_some_and(|c| c.norm() == 0.0) {
            n.pop();
        }
        (n, q)
    }

    /// N's roots at w, split by the imaginary axis; an error on the cut (a root on the axis, or
    /// a split other than two left).
    pub fn factor(&self, w: C64) -> Result<LayeredFactored, ModelError> {
        self.factor_from(w, None)
    }

    /// [`Self::factor`] at w with the roots continued by Newton's method from those of `near`,
    /// a factorisation at a nearby frequency (a Newton ratio's second point, 1e-8 away):
    /// [`polish_roots`] returns them only if every one converges to a distinct root, so they
    /// are all of N's; where that fails, the roots afresh.
    pub fn factor_near(
        &self,
        w: C64,
        near: &LayeredFactored,
    ) -> Result<LayeredFactored, ModelError> {
        self.factor_from(w, Some(near))
    }

    fn factor_from(
        &self,
        w: C64,
        near: Option<&LayeredFactored>,
    ) -> Result<LayeredFactored, ModelError> {
        let on_cut = || ModelError::OnCut { w };
        if !(w.re.is_finite() && w.im.is_finite()) {
            return Err(on_cut());
        }
        let (n, q) = self.coefficients(w);
        let roots = near
            .and_then(|f| polish_roots(&n, &f.roots()))
            .or_else(|| polynomial_roots(&n))
            .ok_or_else(on_cut)?;
        let scale2 = roots.iter().map(|r| r.norm_sqr()).fold(0.0, f64::max);
        if roots.iter().any(|r| r.re * r.re <= 1e-18 * scale2) {
            return Err(on_cut());
        }
        let (left, right): (Vec<C64>, Vec<C64>) = roots.iter().partition(|r| r.re < 0.0);
        if left.len() != 2 || right.len() > MAX_RIGHT {
            return Err(on_cut());
        }
        let mut out = LayeredFactored {
            w,
            q: [C64::new(0.0, 0.0); 5],
            lead: n[n.len() - 1],
            left: [left[0], left[1]],
            right: [C64::new(0.0, 0.0); MAX_RIGHT],
            n_right: right.len(),
        };
        out.q[..q.len()].copy_from_slice(&q);
        out.right[..right.len()].copy_from_slice(&right);
        Ok(out)
    }

    /// The free-wave frequencies of the layered track at the real wave number kappa: the
    /// roots p of N(i kappa; p) at v = 0 ([`Self::cut_points`] adds i v kappa).
    pub fn free_waves(&self, kappa: f64) -> Vec<C64> {
        polynomial_roots(&self.free_wave_polynomial(kappa)).unwrap_or_default()
    }

    /// (E I kappa^4 + rho A p^2) Q(p) + F(p), ascending coefficients in p.
    fn free_wave_polynomial(&self, kappa: f64) -> Vec<C64> {
        let t = Poly::new(&[self.ei * kappa.powi(4), 0.0, self.rho_a])
            .mul(&self.q)
            .add(&self.f);
        t.0.iter().map(|x| C64::new(*x, 0.0)).collect()
    }

    /// [`Self::free_waves`] continued from the free waves `near` of a nearby wave number:
    /// Newton's method from each ([`polish_roots`]), the eigenvalues where that fails.
    fn free_waves_near(&self, kappa: f64, near: &[C64]) -> Vec<C64> {
        let c = self.free_wave_polynomial(kappa);
        polish_roots(&c, near)
            .or_else(|| polynomial_roots(&c))
            .unwrap_or_default()
    }

    /// The points of the continuous spectrum at the wave number kappa: w = i v kappa + p for
    /// each free wave p, where N(i kappa; w) = 0.
    pub fn cut_points(&self, kappa: f64) -> Vec<C64> {
        let shift = C64::new(0.0, self.v * kappa);
        self.free_waves(kappa)
            .into_iter()
            .map(|p| p + shift)
            .collect()
    }
}

impl LayeredBeam {
    /// The continuous spectrum's extent: its rightmost real part `re_max` (the search region
    /// lies right of it), and the half-width of its gap around the real axis over the channel
    /// the search region reaches left of `re_max` (real parts down to
    /// 2 re_max - [`crate::spectrum::RE_MAX`]). Sampled at 0 and 300 wave numbers from 1e-3
    /// to 1e3 1/m (and their negatives for the gap; beyond, the wavelengths are below 6 mm and
    /// the real parts of frequencies of 1e8 1/s carry rounding of 1e-8 1/s), each extreme refined by golden sections,
    /// with the branches' limits as kappa -> infinity; a branch crossing the real axis inside
    /// the channel closes the gap.
    pub fn cut(&self) -> Cut {
        let key = self.key();
        if let Some(cut) = CUT_CACHE.with_borrow(|c| c.iter().find(|e| e.0 == key).map(|e| e.1)) {
            return cut;
        }
        let cut = self.compute_cut();
        CUT_CACHE.with_borrow_mut(|c| {
            c.insert(0, (key, cut));
            c.truncate(CUT_CACHE_SIZE);
        });
        cut
    }

    /// The parameters that determine [`Self::cut`], bit for bit.
    fn key(&self) -> [u64; 11] {
        let l = &self.layers;
        let g = l.subgrade.map_or([f64::NAN; 3], |g| [g.mb, g.sg, g.kg]);
        [
            self.ei, self.rho_a, self.v, l.sp, l.kp, l.ms, l.sb, l.kb, g[0], g[1], g[2],
        ]
        .map(f64::to_bits)
    }

    /// [`Self::cut`] computed, whatever this thread remembers (what a first solve pays).
    pub fn compute_cut(&self) -> Cut {
        const SAMPLES: usize = 300;
        let kappas: Vec<f64> = std::iter::once(0.0)
            .chain((0..=SAMPLES).map(|i| 1e-3 * 1e6f64.powf(i as f64 / SAMPLES as f64)))
            .collect();
        // Each sample continued from the previous ones: Newton's method from the line through
        // the last two in log kappa (their roots in the same order, the spacing uniform from
        // the third sample), else from the last, else the roots afresh.
        let mut waves: Vec<Vec<C64>> = Vec::with_capacity(kappas.len());
        let mut ordered = false;
        for (i, k) in kappas.iter().enumerate() {
            let next = if i == 0 {
                self.free_waves(*k)
            } else {
                let c = self.free_wave_polynomial(*k);
                let prev = &waves[i - 1];
                let line = (i >= 3 && ordered).then(|| {
                    let before = &waves[i - 2];
                    prev.iter()
                        .zip(before)
                        .map(|(a, b)| 2.0 * a - b)
                        .collect::<Vec<_>>()
                });
                let continued = line
                    .and_then(|g| polish_roots(&c, &g))
                    .or_else(|| polish_roots(&c, prev));
                ordered = continued.is_some();
                continued
                    .or_else(|| polynomial_roots(&c))
                    .unwrap_or_default()
            };
            waves.push(next);
        }
        let rightmost = |ws: &[C64]| ws.iter().map(|w| w.re).fold(f64::MIN, f64::max);
        let right: Vec<f64> = waves.iter().map(|ws| rightmost(ws)).collect();
        let mut re_max = right.iter().copied().fold(f64::MIN, f64::max);
        // The three highest local maxima refined (avoided crossings of lightly damped branches
        // make peaks narrower than the samples' spacing, far from the largest sample).
        let mut peaks: Vec<usize> = (1..kappas.len() - 1)
            .filter(|&i| right[i] >= right[i - 1] && right[i] >= right[i + 1])
            .collect();
        peaks.sort_by(|a, b| right[*b].total_cmp(&right[*a]));
        for &i in peaks.iter().take(3) {
            let f = |k: f64| -rightmost(&self.free_waves_near(k, &waves[i]));
            re_max = re_max.max(-golden_minimum(&f, kappas[i - 1], kappas[i + 1]));
        }
        // As kappa -> infinity the rail's branch tends to Re p = -kp / (2 rho A) (the rail on
        // its pads over sleepers that no longer move) and the foundation's to the zeros of Q
        // (the layers on a clamped rail), approached from either side: the supremum may be
        // there, beyond any sample.
        let q: Vec<C64> = self.q.0.iter().map(|c| C64::new(*c, 0.0)).collect();
        let clamped = polynomial_roots(&q).unwrap_or_default();
        re_max = re_max
            .max(-self.layers.kp / (2.0 * self.rho_a))
            .max(rightmost(&clamped));
        let limit = 2.0 * re_max - crate::spectrum::RE_MAX - 1.0;
        // |Im w| of the points w = i v kappa + p right of the channel's left edge.
        let lowest = |kappa: f64, ws: &[C64]| {
            ws.iter()
                .filter(|p| p.re >= limit)
                .map(|p| (self.v * kappa + p.im).abs())
                .fold(f64::MAX, f64::min)
        };
        let mut gap = f64::MAX;
        let mut at = (0.0, 0.0, 0.0);
        let mut closed = false;
        for sign in [1.0, -1.0] {
            for i in 0..kappas.len() {
                let kappa = sign * kappas[i];
                let g = lowest(kappa, &waves[i]);
                if g < gap {
                    gap = g;
                    let lo = if i > 0 { kappas[i - 1] } else { 0.0 };
                    let hi = kappas[(i + 1).min(kappas.len() - 1)];
                    at = (sign, lo, hi);
                }
                // A branch whose Im w changes sign between neighbouring samples crosses the
                // real axis (roots matched to their nearest neighbours).
                if i + 1 < kappas.len() {
                    let next = sign * kappas[i + 1];
                    for p in waves[i].iter().filter(|p| p.re >= limit) {
                        let q = waves[i + 1]
                            .iter()
                            .min_by(|a, b| (**a - p).norm_sqr().total_cmp(&(**b - p).norm_sqr()));
                        if let Some(q) = q {
                            let (a, b) = (self.v * kappa + p.im, self.v * next + q.im);
                            if a * b < 0.0 && q.re >= limit {
                                closed = true;
                            }
                        }
                    }
                }
            }
        }
        // At v > 0 each clamped-rail foundation wave p_Q crosses the real axis at
        // kappa = -Im p_Q / v, however large.
        if self.v > 0.0 && clamped.iter().any(|p| p.re >= limit) {
            closed = true;
        }
        if !closed && at.2 > at.1 {
            let (sign, lo, hi) = at;
            let near = &waves[kappas.partition_point(|k| *k < lo).min(kappas.len() - 1)];
            let f = |k: f64| lowest(sign * k, &self.free_waves_near(k, near));
            gap = gap.min(golden_minimum(&f, lo, hi));
        }
        Cut {
            re_max,
            gap: (!closed && gap > 0.0 && gap < f64::MAX).then_some(gap),
        }
    }
}

impl LayeredFactored {
    /// The roots right of the imaginary axis.
    pub fn right(&self) -> &[C64] {
        &self.right[..self.n_right]
    }

    /// Every root, left then right.
    pub fn roots(&self) -> Vec<C64> {
        self.left.iter().chain(self.right()).copied().collect()
    }

    /// Q(w - v lambda).
    pub(crate) fn q_at(&self, l: C64) -> C64 {
        self.q
            .iter()
            .rev()
            .fold(C64::new(0.0, 0.0), |acc, c| acc * l + c)
    }

    /// Q(w - v lambda) and its divided difference Q[x, y].
    fn q_dd(&self, x: C64, y: C64) -> (C64, C64, C64) {
        let zero = C64::new(0.0, 0.0);
        let (mut qx, mut qy, mut qxy) = (zero, zero, zero);
        for c in self.q.iter().rev() {
            qxy = qxy * y + qx;
            qx = qx * x + c;
            qy = qy * y + c;
        }
        (qx, qy, qxy)
    }

    /// B(eta, w) and its first three eta-derivatives (the limit from eta > 0 at eta = 0).
    pub fn green(&self, eta: f64) -> Green {
        let (group, others, sign) = if eta >= 0.0 {
            (&self.left[..], self.right(), 1.0)
        } else {
            (self.right(), &self.left[..], -1.0)
        };
        let zero = C64::new(0.0, 0.0);
        let mut out = [zero; 4];
        let mut used = [false; MAX_RIGHT + 2];
        for i in 0..group.len() {
            if used[i] {
                continue;
            }
            used[i] = true;
            let x = group[i];
            // A partner closer than 5 % of their size is taken with x as one divided difference.
            let partner = (i + 1..group.len()).find(|&j| {
                !used[j]
                    && (group[j] - x).norm_sqr() < 0.0025 * group[j].norm_sqr().max(x.norm_sqr())
            });
            // 1 / (lead prod (lambda - r)) over the roots outside the cluster, at x and y, and
            // its divided difference, by the Leibniz rule factor by factor.
            let rest = group
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != i && Some(*k) != partner)
                .map(|(_, r)| *r)
                .chain(others.iter().copied());
            match partner {
                None => {
                    let d = rest.fold(self.lead, |acc, r| acc * (x - r));
                    let h = self.q_at(x) / d;
                    let e = crate::cmath::exp(x * eta);
                    let mut pw = C64::new(1.0, 0.0);
                    for o in out.iter_mut() {
                        *o += pw * e * h;
                        pw *= x;
                    }
                }
                Some(j) => {
                    used[j] = true;
                    let (mut x, mut y) = (x, group[j]);
                    if ((x - y) * eta).re > 0.0 {
                        std::mem::swap(&mut x, &mut y);
                    }
                    let (mut dx, mut dy, mut dxy) = (self.lead, self.lead, zero);
                    for r in rest {
                        dxy = dxy * (y - r) + dx;
                        dx *= x - r;
                        dy *= y - r;
                    }
                    let (qx, qy, qxy) = self.q_dd(x, y);
                    // h = Q / D: h(y) and h[x, y] = Q[x, y] / D(y) - Q(x) D[x, y] / (D(x) D(y)).
                    let hy = qy / dy;
                    let hxy = qxy / dy - qx * dxy / (dx * dy);
                    let dd = divided_differences(x, y, eta, hy, hxy);
                    for (o, t) in out.iter_mut().zip(dd) {
                        *o += t;
                    }
                }
            }
        }
        out.map(|x| sign * x)
    }

    /// B(eta, w).
    pub fn green_value(&self, eta: f64) -> C64 {
        self.green(eta)[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_configuration_objects_parse_and_refuse_unknown_keys() {
        let two: Foundation = serde_json::from_str(
            r#"{"type": "two_layer", "sp": 8.2e8, "kp": 6.5e4, "ms": 618, "sb": 7.3e7, "kb": 1.2e5}"#,
        )
        .unwrap();
        assert_eq!(two.layers(), Some(Layers::typical_two_layer()));
        let w: Foundation =
            serde_json::from_str(r#"{"type": "winkler", "s": 7e7, "k": 6e4}"#).unwrap();
        assert_eq!(w, Foundation::Winkler { s: 7e7, k: 6e4 });
        assert!(serde_json::from_str::<Foundation>(
            r#"{"type": "two_layer", "sp": 1e9, "kp": 1e5, "ms": 490, "sb": 1.6e8, "kb": 1e5, "mb": 1}"#
        )
        .is_err());
        assert!(serde_json::from_str::<Foundation>(r#"{"type": "slab", "s": 1}"#).is_err());
        let three = Layers::typical_three_layer();
        let text = serde_json::to_string(&three.foundation()).unwrap();
        let back: Foundation = serde_json::from_str(&text).unwrap();
        assert_eq!(back.layers(), Some(three));
    }

    #[test]
    fn the_polynomials_are_the_dynamic_stiffness() {
        for layers in [Layers::typical_two_layer(), Layers::typical_three_layer()] {
            let (f, q) = layers.stiffness_polynomials();
            for p in [
                C64::new(0.0, 0.0),
                C64::new(-30.0, 600.0),
                C64::new(5.0, -4000.0),
            ] {
                let k = layers.dynamic_stiffness(p);
                assert!((f.eval(p) / q.eval(p) - k).norm() < 1e-13 * k.norm(), "{p}");
            }
        }
    }
}
