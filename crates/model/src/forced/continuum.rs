//! The beam's continuum as a rational function: the receptances the vehicle needs (under and
//! between the wheels, and at the probe) sampled on the imaginary axis and fitted by vector
//! fitting ([`super::fit`]) with common poles, the order raised until the fit meets its bound
//! on a grid that resolves what the functions do.
//!
//! **Why the fit needs care.** B(eta, w) is analytic except on the cut (NOTES.md), the line
//! Re w = -k / (2 rho A) beyond the gap's edge G; on the imaginary axis it varies on the scale
//! of the distance to that edge (a branch point) and, for eta != 0, oscillates like
//! e^{i kappa(omega) eta} with the rail's wave number kappa (a wave between the wheels). A light
//! foundation damping puts the cut close to the axis, a long wheelbase or a far probe makes the
//! oscillation fast: both need more samples and more poles. The first version's sixty
//! log-spaced samples and twelve pole pairs missed such functions between the samples. So the
//! fit is validated on a grid spaced by what the functions do (a fraction of the frequency, of
//! the distance to the branch point and of the wave's period in omega at the largest eta), on
//! the midpoints of that grid and around the branch point, each function against its own size.
//! The first attempt (twelve pairs on every other point of the grid) suffices for the defaults;
//! where it fails, the fit is redone on the whole grid with more poles until the bound holds
//! and the caller accepts it (`ForcedResponse::new` realises each candidate and checks it).

use num_complex::Complex64 as C64;

use super::fit::{vector_fit, FitProblem, Pole, RationalFit};
use crate::beam::{Factored, MovingBeam};
use crate::error::ModelError;
use crate::params::Params;

/// The wagon's fitted functions: B(0), B(L_1 - L_2), B(L_2 - L_1), B(xi_p - L_1),
/// B(xi_p - L_2).
pub const FUNCTIONS: usize = 5;

/// Below this fraction of its largest value over the band a function is held to an absolute
/// accuracy (bound x FLOOR x its largest value) instead of a relative one: the transfers
/// through it are measured against 0.1 % of their own largest value there.
const FLOOR: f64 = 1e-3;

/// The first attempt fits every FIRST_STRIDE-th point of the validation grid.
const FIRST_STRIDE: usize = 2;

/// Samples per pole pair in an attempt's pole relocation (the grid thinned to about this).
const RELOCATION_SAMPLES_PER_PAIR: usize = 6;

/// On a layered foundation, a wave whose size at the largest separation,
/// abs(residue) e^{-abs(Re lambda) eta_max}, is below WAVE_FLOOR times the largest residue at
/// that frequency is not resolved by the validation grid: far below the smallest error the fit
/// is held to (`bound` x [`FLOOR`] of a function's largest value, 2e-6).
const WAVE_FLOOR: f64 = 1e-9;

/// Settings of the continuum fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSettings {
    /// Pole pairs of the first attempt.
    pub pairs: usize,
    /// Whether the first attempt is made on every other point of the validation grid (cheap,
    /// enough for the defaults and for half the random sets).
    pub first_attempt: bool,
    /// Relocations of the first attempt.
    pub first_iterations: usize,
    /// Pairs added per further attempt (on the validation grid).
    pub pairs_step: usize,
    /// Largest number of pairs tried.
    pub max_pairs: usize,
    /// Relocations of a further attempt.
    pub iterations: usize,
    /// Upper end of the validation grid and of the further attempts' band [Hz].
    pub f_max: f64,
    /// Where the accuracy is checked up to [Hz].
    pub f_check: f64,
    /// The band the transfer functions are held to [Hz] (the specification's 500 Hz; a fit from
    /// the grid attempts is checked against the exact model up to here).
    pub f_spec: f64,
    /// Largest step of the validation grid as a fraction of the frequency:
    /// 10^(1/per_decade) - 1.
    pub per_decade: usize,
    /// Largest error accepted, relative to each function's value (see [`FLOOR`]).
    pub bound: f64,
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings {
            pairs: 12,
            first_attempt: true,
            first_iterations: 3,
            pairs_step: 4,
            max_pairs: 64,
            iterations: 4,
            f_max: 800.0,
            f_check: 600.0,
            f_spec: 500.0,
            per_decade: 12,
            bound: 2e-3,
        }
    }
}

impl FitSettings {
    /// The settings that hold the transfers to `f_spec` [Hz]: the defaults up to 500 Hz; above,
    /// the fit validated to 1.1 f_spec, its grid to 1.3 f_spec, up to 80 pole pairs (the 2 kHz
    /// band of docs/forced.md).
    pub fn for_band(f_spec: f64) -> FitSettings {
        let d = FitSettings::default();
        if f_spec <= d.f_spec {
            return d;
        }
        FitSettings {
            f_spec,
            f_check: 1.1 * f_spec,
            f_max: 1.3 * f_spec,
            max_pairs: 80,
            ..d
        }
    }
}

/// The beam receptances under the wheels and at the probe, fitted.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamFit {
    pub fit: RationalFit,
    /// Largest weighted error over the validation grid and its midpoints.
    pub max_error: f64,
    /// Frequency of that error [Hz].
    pub worst_f: f64,
    /// Number of samples fitted (s = 0 included).
    pub samples: usize,
    /// Attempts made (1: the first, log-spaced one sufficed).
    pub attempts: usize,
}

/// The functions B(eta_c, i omega) at frequencies omega.
struct Sampled {
    omega: Vec<f64>,
    values: Vec<Vec<C64>>,
}

/// How the functions are sampled at one frequency: `values(factored beam, out)`.
type Sampler<'a> = &'a dyn Fn(&Factored, &mut [C64]);

impl Sampled {
    fn new(
        beam: &MovingBeam,
        functions: usize,
        sample: Sampler<'_>,
        omega: Vec<f64>,
    ) -> Result<Sampled, ModelError> {
        let mut values: Vec<Vec<C64>> = (0..functions)
            .map(|_| Vec::with_capacity(omega.len()))
            .collect();
        let mut row = vec![C64::new(0.0, 0.0); functions];
        for &om in &omega {
            sample(&beam.factor(C64::new(0.0, om))?, &mut row);
            for (v, x) in values.iter_mut().zip(&row) {
                v.push(*x);
            }
        }
        Ok(Sampled { omega, values })
    }

    /// weight[c][j] = 1 / max(abs f_c(i omega_j), FLOOR scale_c).
    fn weights(&self, scale: &[f64]) -> Vec<Vec<f64>> {
        self.values
            .iter()
            .zip(scale)
            .map(|(v, m)| v.iter().map(|x| 1.0 / x.norm().max(FLOOR * m)).collect())
            .collect()
    }

    /// Largest weighted error of `fit` and its frequency [rad/s], over omega <= `up_to`.
    fn error(&self, fit: &RationalFit, weight: &[Vec<f64>], up_to: f64) -> (f64, f64) {
        let mut worst = (0.0, 0.0);
        let (mut phi, mut at) = (Vec::new(), vec![C64::new(0.0, 0.0); self.values.len()]);
        for (j, &om) in self
            .omega
            .iter()
            .enumerate()
            .filter(|(_, om)| **om <= up_to)
        {
            fit.eval_all(C64::new(0.0, om), &mut phi, &mut at);
            for (c, v) in self.values.iter().enumerate() {
                let e = (at[c] - v[j]).norm() * weight[c][j];
                // (NaN is the worst of all.)
                if e.is_nan() || e > worst.0 {
                    worst = (e, om);
                }
            }
        }
        worst
    }
}

/// The validation grid: s = 0, then from `lo` to `hi` [rad/s], each step the smallest of a
/// fraction `ratio` of the frequency, the distance to the cut's branch point, and the
/// frequency change that turns the phase kappa eta_max of the fastest wave by 1 rad
/// (d kappa / d omega <= kappa / (2 omega) for the bending wave, kappa the largest
/// abs(Im lambda) of the roots at omega, on a layered track those whose wave still counts at
/// eta_max, see [`WAVE_FLOOR`]). On a layered track at speed the foundation's roots lambda = (w - p_Q) / v
/// ring behind the load with kappa about omega / v, but they carry little (their residues are
/// of order F / (E I lambda^4) of the rail's) and decay like e^{Re p_Q eta / v} (e^-45 over
/// the wagon's 9 m at 30 m/s on the two-layer track): resolving their phase took 5000 samples
/// where 150 do.
pub fn validation_grid(
    beam: &MovingBeam,
    eta_max: f64,
    lo: f64,
    hi: f64,
    ratio: f64,
) -> Result<Vec<f64>, ModelError> {
    let cut = beam.cut();
    let d = (-cut.re_max).max(1e-9 * hi);
    let edge = cut.gap.unwrap_or(0.0);
    let mut out = vec![0.0, lo];
    let mut w = lo;
    while w < hi {
        let f = beam.factor(C64::new(0.0, w))?;
        let waves = f.waves();
        let top = waves.iter().map(|w| w.1).fold(0.0, f64::max);
        // (On the Winkler layer every wave is resolved: the rail's four are all there are, and
        // with a very flexible rail, track.I = 1e-7 m^4, one the criterion drops matters.)
        let counts = |r: &C64, size: f64| {
            beam.layers.is_none() || size * (-r.re.abs() * eta_max).exp() >= WAVE_FLOOR * top
        };
        let kappa = waves
            .iter()
            .filter(|(r, size)| counts(r, *size))
            .map(|(r, _)| r.im.abs())
            .fold(0.0, f64::max);
        let dist = (d * d + (w - edge) * (w - edge)).sqrt();
        let mut step = (ratio * w).min(dist);
        if kappa * eta_max > 0.0 {
            step = step.min(w / (kappa * eta_max));
        }
        // (The steps are bounded below by 1e-3 of the frequency: at most a few thousand.)
        w += step.max(1e-3 * w);
        out.push(w.min(hi));
    }
    Ok(out)
}

/// 2 `half` + 1 angular frequencies [rad/s] around the cut's branch point -k/(2 rho A) + i G,
/// a quarter of the cut's distance from the axis apart, those within (lo, hi]; none if the gap
/// is closed.
pub fn around_branch_point(beam: &MovingBeam, half: i32, lo: f64, hi: f64) -> Vec<f64> {
    let cut = beam.cut();
    let Some(edge) = cut.gap else {
        return Vec::new();
    };
    let d = -cut.re_max;
    (-half..=half)
        .map(|k| edge + 0.25 * d * k as f64)
        .filter(|w| *w > lo && *w <= hi)
        .collect()
}

/// Start poles: pairs spread over the band (log-spaced from 1 Hz to `f_hi`), damped by a
/// tenth of their frequency, left of the cut.
fn start_poles(pairs: usize, f_hi: f64, cut: f64) -> Vec<Pole> {
    let two_pi = 2.0 * std::f64::consts::PI;
    (0..pairs)
        .map(|k| {
            let t = (k as f64 + 0.5) / pairs as f64;
            let im = two_pi * f_hi.powf(t);
            Pole::Pair(C64::new(cut.min(0.0) - 0.1 * im, im))
        })
        .collect()
}

/// Fits B at the wheel separations and at the probe (moving-frame position `probe_xi`): the
/// first attempt that meets `set.bound` on the validation grid.
pub fn fit_beam(p: &Params, probe_xi: f64, set: &FitSettings) -> Result<BeamFit, ModelError> {
    fit_beam_with(p, probe_xi, set, Ok::<BeamFit, Refusal>)
}

/// Why a fit offered to [`fit_beam_with`]'s `accept` was refused, and whether to go on.
#[derive(Debug)]
pub enum Refusal {
    /// Try the next order.
    Retry(ModelError),
    /// No order will do: end the search with this error.
    Stop(ModelError),
}

/// [`fit_beam`], each fit that meets the bound offered to `accept`; one it refuses (its error
/// is kept) lets the order grow on, unless it says stop. The result is the first accepted, or
/// the last refusal, or [`ModelError::FitInaccurate`] with the best fit's error if none met the
/// bound.
pub fn fit_beam_with<T>(
    p: &Params,
    probe_xi: f64,
    set: &FitSettings,
    accept: impl FnMut(BeamFit) -> Result<T, Refusal>,
) -> Result<T, ModelError> {
    let beam = MovingBeam::new(p);
    let l = p.oriented_lengths();
    let etas = [
        0.0,
        l[0] - l[1],
        l[1] - l[0],
        probe_xi - l[0],
        probe_xi - l[1],
    ];
    // B(L_2 - L_1) and B(0), and the probe's two, are pairs L = L_1 - L_2 apart: their
    // exponentials are shared (beam.rs, PairGreen).
    let sample = |f: &Factored, out: &mut [C64]| {
        let span = etas[1];
        let pair = f.pair(span);
        let [behind, _] = pair.values(f, etas[2]);
        let [probe1, probe2] = pair.values(f, etas[3]);
        out.copy_from_slice(&[
            f.green_value(0.0),
            f.green_value(span),
            behind,
            probe1,
            probe2,
        ]);
    };
    fit_receptances(&beam, &etas, &sample, 3, set, accept)
}

/// Fits B(eta_c, s) for each separation in `etas` (sampled by `sample`, which writes them in
/// that order) with common poles: the order raised until the fit meets `set.bound` on the
/// validation grid, each fit that does offered to `accept` as in [`fit_beam_with`]. The first
/// attempt places the poles by the first `first_relocation` functions (the further ones by all).
pub fn fit_receptances<T>(
    beam: &MovingBeam,
    etas: &[f64],
    sample: Sampler<'_>,
    first_relocation: usize,
    set: &FitSettings,
    mut accept: impl FnMut(BeamFit) -> Result<T, Refusal>,
) -> Result<T, ModelError> {
    let beam = *beam;
    let eta_max = etas.iter().map(|e| e.abs()).fold(0.0, f64::max);
    let two_pi = 2.0 * std::f64::consts::PI;
    let lo = two_pi * 0.02;
    let ratio = 10f64.powf(1.0 / set.per_decade as f64) - 1.0;
    let grid = validation_grid(&beam, eta_max, lo, two_pi * set.f_max, ratio)?;
    let mut mid: Vec<f64> = grid.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    // Around the branch point the functions turn fastest (and B(L) can have a zero next to
    // it): checked there as well.
    mid.extend(around_branch_point(&beam, 24, lo, two_pi * set.f_check));
    let cut = beam.cut();
    let functions = etas.len();
    let dense = Sampled::new(&beam, functions, sample, grid)?;
    let between = Sampled::new(&beam, functions, sample, mid)?;
    let scale: Vec<f64> = dense
        .values
        .iter()
        .map(|v| v.iter().map(|x| x.norm()).fold(0.0, f64::max))
        .collect();
    let (dense_w, between_w) = (dense.weights(&scale), between.weights(&scale));
    let check = |fit: &RationalFit, up_to: f64| {
        let a = dense.error(fit, &dense_w, up_to);
        let b = between.error(fit, &between_w, up_to);
        if b.0.is_nan() || b.0 > a.0 {
            b
        } else {
            a
        }
    };
    // The best fit's error, frequency [Hz] and pairs; the last refusal; the accepted result.
    let mut best = (f64::INFINITY, 0.0, 0);
    let mut refused: Option<ModelError> = None;
    let mut stop = false;
    let mut accepted: Option<T> = None;
    let mut keep = |fit: RationalFit, (err, om): (f64, f64), samples, attempts| {
        // (A NaN error is the worst of all.)
        if err < best.0 || best.0.is_infinite() || best.0.is_nan() {
            best = (err, om / two_pi, fit.order() / 2);
        }
        if err <= set.bound {
            let found = BeamFit {
                fit,
                max_error: err,
                worst_f: om / two_pi,
                samples,
                attempts,
            };
            match accept(found) {
                Ok(t) => accepted = Some(t),
                Err(Refusal::Retry(e)) => refused = Some(e),
                Err(Refusal::Stop(e)) => {
                    refused = Some(e);
                    stop = true;
                }
            }
        }
        accepted.is_some() || stop
    };
    // B(eta, 0), imposed exactly (both grids start at s = 0).
    let at_zero: Vec<f64> = dense.values.iter().map(|v| v[0].re).collect();
    let mut done = false;
    if set.first_attempt {
        // The first attempt: every other point of the validation grid (the residues checked on
        // all of them and the midpoints), poles placed relative to B(0).
        let keep_every = |v: &[f64]| {
            v.iter()
                .step_by(FIRST_STRIDE)
                .copied()
                .collect::<Vec<f64>>()
        };
        let first = Sampled {
            omega: keep_every(&dense.omega),
            values: dense
                .values
                .iter()
                .map(|v| v.iter().step_by(FIRST_STRIDE).copied().collect())
                .collect(),
        };
        let first_w: Vec<Vec<f64>> = dense_w.iter().map(|w| keep_every(w)).collect();
        let relocation_w: Vec<f64> = first.values[0].iter().map(|b| 1.0 / b.norm()).collect();
        let problem = FitProblem {
            omega: &first.omega,
            values: &first.values,
            weight: &first_w,
            relocation_weight: &relocation_w,
            at_zero: &at_zero,
            relocate_with: first_relocation,
            relocation_stride: 1,
        };
        let start = start_poles(set.pairs, set.f_max, cut.re_max);
        if let Ok(fit) = vector_fit(&problem, &start, set.first_iterations) {
            let err = check(&fit, two_pi * set.f_check);
            done = keep(fit, err, first.omega.len(), 1);
        }
    }
    // Further attempts on the validation grid, with more poles each time.
    let relocation_w: Vec<f64> = dense.values[0].iter().map(|b| 1.0 / b.norm()).collect();
    let mut pairs = set.pairs;
    let mut attempts = 1;
    let mut last: Option<Vec<Pole>> = None;
    while !done && pairs <= set.max_pairs {
        attempts += 1;
        let problem = FitProblem {
            omega: &dense.omega,
            values: &dense.values,
            weight: &dense_w,
            relocation_weight: &relocation_w,
            at_zero: &at_zero,
            relocate_with: functions,
            relocation_stride: dense.omega.len() / (RELOCATION_SAMPLES_PER_PAIR * pairs),
        };
        // Warm start: the last attempt's poles and the new pairs spread over the band.
        let (start, iterations) = match last.take() {
            Some(mut poles) => {
                let added = pairs.saturating_sub(poles.len());
                poles.extend(start_poles(added, set.f_max, cut.re_max));
                (poles, set.iterations.saturating_sub(1).max(1))
            }
            _ => (start_poles(pairs, set.f_max, cut.re_max), set.iterations),
        };
        if let Ok(fit) = vector_fit(&problem, &start, iterations) {
            let err = check(&fit, two_pi * set.f_check);
            last = fit
                .poles
                .iter()
                .all(|p| matches!(p, Pole::Pair(_)))
                .then(|| fit.poles.clone());
            done = keep(fit, err, dense.omega.len(), attempts);
        }
        pairs += set.pairs_step.max(1);
    }
    if let Some(t) = accepted {
        return Ok(t);
    }
    Err(refused.unwrap_or(ModelError::FitInaccurate {
        error: best.0,
        bound: set.bound,
        f_hz: best.1,
        pairs: best.2,
    }))
}
