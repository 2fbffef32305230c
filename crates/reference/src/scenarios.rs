//! Reference scenarios for the forced response, run on the finite-element solver of `fe.rs`:
//! a cosine dip in the rail surface rolled over by both wheels ([`cosine_dip`]), and the
//! physical release from the static state with the vehicle displaced ([`release`]); the same
//! for any train ([`train_cosine_dip`], [`train_release`]), from the finite element's own
//! static state. Their
//! converged values and error estimates are in docs/validation.md ("Finite-element reference
//! for the cosine dip"); `examples/fe_dip.rs` measures them.
//!
//! **The dip.** A fixed-frame surface profile, the same under both wheels (positive down, a dip):
//!
//! ```text
//! r(x) = (d / 2) (1 - cos(2 pi (x - x0) / L_d))   for x0 <= x <= x0 + L_d,  0 elsewhere,
//! r_i(t) = r(v t + L_i),   dr_i/dt = v r'(v t + L_i)   (a train's wheel j: L_j = X_j).
//! ```
//!
//! r is C^1 (r' vanishes at both ends of the dip), r'' jumps there, and so does F_i'' (by
//! s_H |r''|): the largest unloading comes a few microseconds after a wheel leaves the dip, on
//! that corner. The metrics' extremes are over the recorded samples t_n = n dt; a grid that
//! holds the dip's ends (dt dividing L_d / v) samples F_i at the corner, within about 1 N of the
//! continuous-time minimum with the defaults (docs/validation.md), while a grid that straddles
//! it can miss it by up to |F_i'| dt. [`DipMetrics::of_every`] evaluates a finer run on a
//! coarser grid, to compare like with like.
//!
//! The run starts from [`FeStart::StaticRail`] without offsets: the exact model is then in its static state and
//! stays there until the leading wheel reaches x0, so the dynamic parts F_i - c_i0 (c_i0 the
//! static contact forces of [`StaticSolution`]) and z_0'' are the response to the dip alone.
//! The finite-element rail carries the static load with a small error of its own that pulsates
//! as the wheels cross elements (docs/validation.md, the finite-element section's static
//! check); it is part of the run and of the metrics, and it converges away with the mesh
//! (0.35 N at h = 0.05 m with the interior flexibility, against a dip response of 45 kN).

use super::fe::{simulate, FeConfig, FeError, FeSample, FeSeries, FeStart, SmoothRail};
use super::statics::FeStatics;
use super::train::{simulate_train, FeTrain, TrainSeries, TrainStart};
use trackvehicle_model::{InitialOffsets, Params, StaticSolution};

/// A cosine dip in the rail surface at a fixed track position (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosineDip {
    /// Depth d [m], positive down (a dip; negative is a bump). Finite.
    pub depth: f64,
    /// Length L_d along the track [m]. Finite and > 0.
    pub length: f64,
    /// Fixed-frame position of the dip's start x0 [m] (x = 0 is the carbody's mass centre at
    /// t = 0, so wheel i is at v t + L_i). Finite.
    pub x0: f64,
}

impl CosineDip {
    /// The dip that the leading wheel reaches `delay` seconds after release: x0 = v delay + l1.
    pub fn reached_after(p: &Params, delay: f64, depth: f64, length: f64) -> CosineDip {
        CosineDip::reached_by(p.v, p.oriented_lengths()[0], delay, depth, length)
    }

    /// The dip that a wheel at train position `front` [m] reaches `delay` seconds after
    /// release at speed v: x0 = v delay + front (for a train, its leading wheel's X).
    pub fn reached_by(v: f64, front: f64, delay: f64, depth: f64, length: f64) -> CosineDip {
        CosineDip {
            depth,
            length,
            x0: v * delay + front,
        }
    }

    /// Checks the fields against the ranges they document.
    pub fn validate(&self) -> Result<(), FeError> {
        let bad = |name, value, allowed| {
            Err(FeError::InvalidConfig {
                name,
                value,
                allowed,
            })
        };
        if !self.depth.is_finite() {
            return bad("dip.depth", self.depth, "a finite number [m]");
        }
        if !(self.length.is_finite() && self.length > 0.0) {
            return bad("dip.length", self.length, "a finite number > 0 [m]");
        }
        if !self.x0.is_finite() {
            return bad("dip.x0", self.x0, "a finite number [m]");
        }
        Ok(())
    }

    /// The profile r(x) and its slope r'(x) at track position x [m].
    pub fn profile(&self, x: f64) -> (f64, f64) {
        let u = (x - self.x0) / self.length;
        if !(0.0..=1.0).contains(&u) {
            return (0.0, 0.0);
        }
        let w = 2.0 * std::f64::consts::PI;
        let half = 0.5 * self.depth;
        let (sin, cos) = (w * u).sin_cos();
        (half * (1.0 - cos), half * w / self.length * sin)
    }

    /// The irregularity under the wheels of a vehicle with parameters `p`:
    /// r_i(t) = r(v t + L_i), dr_i/dt = v r'(v t + L_i).
    pub fn under_wheels(&self, p: &Params) -> impl Fn(usize, f64) -> (f64, f64) {
        self.under_train(p.v, &p.oriented_lengths())
    }

    /// The irregularity under the wheels at train positions `wheel_x` at speed v:
    /// r_j(t) = r(v t + X_j), dr_j/dt = v r'(v t + X_j).
    pub fn under_train(&self, v: f64, wheel_x: &[f64]) -> impl Fn(usize, f64) -> (f64, f64) {
        let (dip, wheel_x) = (*self, wheel_x.to_vec());
        move |wheel, t| {
            let (r, slope) = dip.profile(v * t + wheel_x[wheel]);
            (r, v * slope)
        }
    }
}

/// Extremes and RMS of one signal over the recorded window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalStats {
    /// Largest value and the time it is taken [s].
    pub max: f64,
    pub t_max: f64,
    /// Smallest value and the time it is taken [s].
    pub min: f64,
    pub t_min: f64,
    /// Root mean square over [t_0, t_end]: sqrt(int x^2 dt / (t_end - t_0)), by the trapezoidal
    /// rule over the samples (|x| of the one sample if there is only one).
    pub rms: f64,
}

impl SignalStats {
    /// Of the values `x` at the equally spaced times `t` (the same length, at least one).
    pub fn of(t: &[f64], x: &[f64]) -> SignalStats {
        let (mut max, mut t_max, mut min, mut t_min) = (x[0], t[0], x[0], t[0]);
        for (&tn, &xn) in t.iter().zip(x) {
            if xn > max {
                (max, t_max) = (xn, tn);
            }
            if xn < min {
                (min, t_min) = (xn, tn);
            }
        }
        let n = x.len();
        let rms = if n < 2 {
            x[0].abs()
        } else {
            let sum: f64 =
                x.iter().map(|v| v * v).sum::<f64>() - 0.5 * (x[0] * x[0] + x[n - 1] * x[n - 1]);
            let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
            (sum * dt / (t[n - 1] - t[0])).sqrt()
        };
        SignalStats {
            max,
            t_max,
            min,
            t_min,
            rms,
        }
    }

    /// Largest magnitude, max(|max|, |min|).
    pub fn peak(&self) -> f64 {
        self.max.abs().max(self.min.abs())
    }
}

/// What the dip does: the dynamic contact forces F_i - c_i0 (i = 0 leading, 1 trailing), the
/// carbody bounce acceleration z_0'' and the smallest contact forces, over [0, t_end].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DipMetrics {
    /// F_i - c_i0 [N]: `max` is the largest overload, `min` the largest unloading.
    pub dynamic_force: [SignalStats; 2],
    /// z_0'' [m/s^2] (zero in the static state).
    pub carbody_acceleration: SignalStats,
    /// min_t F_i [N] (loss of contact would show as a negative value: the model is linear and
    /// lets the contact pull).
    pub min_contact_force: [f64; 2],
}

impl DipMetrics {
    /// Of a run from the static state, with the static contact forces `c0`.
    pub fn of(series: &FeSeries, c0: [f64; 2]) -> DipMetrics {
        DipMetrics::of_every(series, c0, 1)
    }

    /// The same over every `stride`-th sample only (at least 1): the metrics of a finer run
    /// on a coarser run's time grid, so that extremes sampled on a grid (which miss a sharp
    /// extremum by up to |F'| times the spacing) compare like with like.
    pub fn of_every(series: &FeSeries, c0: [f64; 2], stride: usize) -> DipMetrics {
        let samples: Vec<&FeSample> = series.samples.iter().step_by(stride.max(1)).collect();
        let t: Vec<f64> = samples.iter().map(|x| x.t).collect();
        let channel =
            |f: &dyn Fn(&FeSample) -> f64| -> Vec<f64> { samples.iter().map(|x| f(x)).collect() };
        let force = [0, 1].map(|i| channel(&|x| x.contact_force[i] - c0[i]));
        let dynamic_force = [0, 1].map(|i| SignalStats::of(&t, &force[i]));
        DipMetrics {
            dynamic_force,
            carbody_acceleration: SignalStats::of(&t, &channel(&|x| x.carbody_z_ddot)),
            min_contact_force: [0, 1].map(|i| c0[i] + dynamic_force[i].min),
        }
    }

    /// The scalar metrics with their names and units, in a fixed order (for tables and
    /// comparisons): per wheel the largest and smallest F_i - c_i0, its RMS and min F_i; then
    /// the peak |z_0''| and its RMS.
    pub fn named(&self) -> [(&'static str, f64); 10] {
        let [f1, f2] = &self.dynamic_force;
        let a = &self.carbody_acceleration;
        [
            ("max dF_1 [N]", f1.max),
            ("min dF_1 [N]", f1.min),
            ("RMS dF_1 [N]", f1.rms),
            ("min F_1 [N]", self.min_contact_force[0]),
            ("max dF_2 [N]", f2.max),
            ("min dF_2 [N]", f2.min),
            ("RMS dF_2 [N]", f2.rms),
            ("min F_2 [N]", self.min_contact_force[1]),
            ("peak z0'' [m/s2]", a.peak()),
            ("RMS z0'' [m/s2]", a.rms),
        ]
    }
}

/// A dip run: its metrics, the series itself, and the static contact forces subtracted.
#[derive(Debug, Clone, PartialEq)]
pub struct DipResponse {
    pub metrics: DipMetrics,
    /// The run, absolute (F_i, z_0'', ... as `simulate` records them).
    pub series: FeSeries,
    /// c_i0 of [`StaticSolution`] [N].
    pub static_force: [f64; 2],
}

/// Rolls the vehicle over `dip` (module docs): from the static state without offsets
/// ([`FeStart::StaticRail`]), to `cfg.t_end`, with the settings of `cfg` (Richardson
/// extrapolation included). The metrics are over every recorded sample from t = 0.
pub fn cosine_dip(p: &Params, dip: &CosineDip, cfg: &FeConfig) -> Result<DipResponse, FeError> {
    dip.validate()?;
    let static_force = StaticSolution::new(p)?.contact_force;
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let series = simulate(p, cfg, start, &dip.under_wheels(p))?;
    Ok(DipResponse {
        metrics: DipMetrics::of(&series, static_force),
        series,
        static_force,
    })
}

/// The physical release: the rail at rest in its static bowl, the vehicle at static
/// equilibrium plus `initial`, a smooth rail ([`FeStart::StaticRail`], [`SmoothRail`]).
pub fn release(p: &Params, initial: &InitialOffsets, cfg: &FeConfig) -> Result<FeSeries, FeError> {
    simulate(
        p,
        cfg,
        FeStart::StaticRail { initial: *initial },
        &SmoothRail,
    )
}

/// A train's dip run: the series and the static contact forces of the finite element's own
/// static state on the same mesh ([`FeStatics`], smooth rail).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainDipResponse {
    /// The run, absolute (F_j, q, ... as [`simulate_train`] records them).
    pub series: TrainSeries,
    /// c_j0 of [`FeStatics`] [N], wheel by wheel.
    pub static_force: Vec<f64>,
}

impl TrainDipResponse {
    /// The dynamic contact force F_j - c_j0 of each wheel over every recorded sample.
    pub fn dynamic_force(&self) -> Vec<SignalStats> {
        let t: Vec<f64> = self.series.samples.iter().map(|x| x.t).collect();
        (0..self.static_force.len())
            .map(|j| {
                let f: Vec<f64> = self
                    .series
                    .samples
                    .iter()
                    .map(|x| x.contact_force[j] - self.static_force[j])
                    .collect();
                SignalStats::of(&t, &f)
            })
            .collect()
    }
}

/// Rolls `train` over `dip` (module docs; every wheel meets the same fixed-track dip at its
/// own time): from the finite element's static state without offsets
/// ([`TrainStart::EQUILIBRIUM`]), to `cfg.t_end`, with the settings of `cfg` (Richardson
/// extrapolation included).
pub fn train_cosine_dip(
    p: &Params,
    train: &FeTrain,
    dip: &CosineDip,
    cfg: &FeConfig,
) -> Result<TrainDipResponse, FeError> {
    dip.validate()?;
    let static_force = FeStatics::new(p, train, cfg)?.contact_force;
    let irregularity = dip.under_train(p.v, &train.wheel_x);
    let series = simulate_train(p, train, cfg, TrainStart::EQUILIBRIUM, &irregularity)?;
    Ok(TrainDipResponse {
        series,
        static_force,
    })
}

/// The physical release of `train`: the rail at rest in its static bowl, the train at static
/// equilibrium (both the finite element's own, [`TrainStart::Static`]) displaced by `offset`
/// with the rates `rate` (each empty for zero, or one value per degree of freedom), a smooth
/// rail.
pub fn train_release(
    p: &Params,
    train: &FeTrain,
    offset: &[f64],
    rate: &[f64],
    cfg: &FeConfig,
) -> Result<TrainSeries, FeError> {
    simulate_train(
        p,
        train,
        cfg,
        TrainStart::Static { offset, rate },
        &SmoothRail,
    )
}

/// The recorded sample at time `t` [s] of `series`: the one nearest to t, if it lies within
/// 1e-9 of the sampling interval of it (None otherwise, or for an empty series).
pub fn sample_at(series: &FeSeries, t: f64) -> Option<&FeSample> {
    let s = &series.samples;
    let interval = if s.len() > 1 { s[1].t - s[0].t } else { 1.0 };
    let n = ((t - s.first()?.t) / interval).round();
    // Also refuses NaN (a non-finite t).
    if n.is_nan() || n < 0.0 {
        return None;
    }
    s.get(n as usize)
        .filter(|x| (x.t - t).abs() <= 1e-9 * interval)
}
