//! How close the stepped forced model is to the exact one: the frequency response of every
//! input to every output of the modal model ([`super::stepper::ForcedModel::transfer`])
//! against the exact transfer functions ([`super::exact::ExactModel`]), which use the beam's
//! Green's function itself and share no approximation with the fit.
//!
//! The measure is the one the forced response is specified by: abs(H_model - H_exact) divided
//! by the allowance max(1 % of abs(H_exact), 0.1 % of the band's largest abs(H_exact)), worst
//! over a log-spaced grid, every input and every checked output. A transfer that vanishes by
//! symmetry (its largest abs(H) below 1e-9 of the output's largest over all inputs: the carbody
//! force to pitch at v = 0) is measured against 1e-4 of that scale instead.

use num_complex::Complex64 as C64;

use super::exact::ExactModel;
use super::realization::PROBE;
use super::stepper::ForcedModel;
use super::{Input, INPUTS};
use crate::error::ModelError;
use crate::params::Params;
use crate::response::Channel;

/// The outputs checked: every acceleration, contact and suspension force and rail deflection
/// (the displacements and velocities follow from the accelerations' rows).
pub const CHECKED: [Channel; 10] = [
    Channel::CarbodyZDdot,
    Channel::CarbodyPsiDdot,
    Channel::Wheelset1ZDdot,
    Channel::Wheelset2ZDdot,
    Channel::Contact1F,
    Channel::Contact2F,
    Channel::Suspension1F,
    Channel::Suspension2F,
    Channel::Contact1RailZ,
    Channel::Contact2RailZ,
];

/// The worst error found, where.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    /// abs(H_model - H_exact) / allowance (below 1 meets the specification).
    pub ratio: f64,
    pub input: Input,
    /// The output's name (a channel's, or `rail.z_probe`).
    pub output: &'static str,
    pub f_hz: f64,
}

impl std::fmt::Display for Worst {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.3} of the allowance ({} -> {} at {:.1} Hz)",
            self.ratio,
            self.input.name(),
            self.output,
            self.f_hz
        )
    }
}

/// `points` log-spaced frequencies from `f_min` to `f_max` [Hz].
pub fn log_grid(f_min: f64, f_max: f64, points: usize) -> Vec<f64> {
    (0..points)
        .map(|j| f_min * (f_max / f_min).powf(j as f64 / (points - 1).max(1) as f64))
        .collect()
}

/// The worst error of `model` (formed for `p` with the probe at `probe_xi`) over `freqs` [Hz].
pub fn worst_error(
    p: &Params,
    probe_xi: f64,
    model: &ForcedModel,
    freqs: &[f64],
) -> Result<Worst, ModelError> {
    let exact = ExactModel::new(p, probe_xi);
    let two_pi = 2.0 * std::f64::consts::PI;
    let exact_h = freqs
        .iter()
        .map(|f| exact.transfer(C64::new(0.0, two_pi * f)))
        .collect::<Result<Vec<_>, _>>()?;
    let outputs = CHECKED
        .iter()
        .map(|c| (c.index(), c.name()))
        .chain([(PROBE, "rail.z_probe")]);
    let value = |j: usize, i: usize, o: usize| {
        let t = &exact_h[j][i];
        if o == PROBE {
            t.probe
        } else {
            t.channels[o]
        }
    };
    let mut worst = Worst {
        ratio: 0.0,
        input: Input::Irregularity1,
        output: "",
        f_hz: 0.0,
    };
    for (o, name) in outputs {
        let scale = (0..freqs.len())
            .flat_map(|j| (0..INPUTS).map(move |i| (j, i)))
            .map(|(j, i)| value(j, i, o).norm())
            .fold(0.0, f64::max);
        for input in Input::ALL {
            let i = input.index();
            let hmax = (0..freqs.len())
                .map(|j| value(j, i, o).norm())
                .fold(0.0, f64::max);
            let vanishing = hmax < 1e-9 * scale;
            for (j, f) in freqs.iter().enumerate() {
                let he = value(j, i, o);
                let hm = model.transfer(C64::new(0.0, two_pi * f), o, i);
                let allow = if vanishing {
                    1e-4 * scale
                } else {
                    (0.01 * he.norm()).max(1e-3 * hmax)
                };
                let r = (hm - he).norm() / allow;
                // (NaN is the worst of all.)
                if r.is_nan() || r > worst.ratio {
                    worst = Worst {
                        ratio: r,
                        input,
                        output: name,
                        f_hz: *f,
                    };
                }
            }
        }
    }
    Ok(worst)
}
