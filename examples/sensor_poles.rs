//! What the forced part of `rail.z_sensor` would cost (docs/forced.md, "rail.z_sensor"): the
//! rail at a track-fixed sensor is B(eta, s) at every offset eta the vehicle passes, so a rational
//! representation needs poles common to the whole window of offsets, not only to the five fitted
//! ones.
//!
//! 1. With the forced model's own poles (the defaults' 12 pairs), the coefficients of B(eta, s)
//!    by weighted least squares (value at s = 0 imposed), the error against the exact B over
//!    0.02-600 Hz on a grid that resolves its oscillation, in units of the specification's bar
//!    (1 % of abs B(eta) or 0.1 % of the largest abs B(0), the rail under the wheel), per eta.
//! 2. Vector fitting of B(eta_i) at 17 offsets over the window [-W, W] (W = 40 m) with common
//!    poles: the pairs needed for the bar at 161 offsets, and the fit's time.
//!
//! `cargo run --release --example sensor_poles -- [PARAMS.json|-] [W]`

use std::time::Instant;

use num_complex::Complex64 as C64;
use trackvehicle::model::beam::MovingBeam;
use trackvehicle::model::forced::continuum::{validation_grid, FitSettings};
use trackvehicle::model::forced::fit::{residues, vector_fit, FitProblem, Pole, RationalFit};
use trackvehicle::model::forced::ForcedResponse;
use trackvehicle::model::Params;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// The coefficients of one function with `poles` fixed, weights `weight`.
fn fit_one(poles: &[Pole], omega: &[f64], values: Vec<C64>, weight: Vec<f64>) -> RationalFit {
    let at_zero = [values[0].re];
    let (values, weight) = (vec![values], vec![weight]);
    let problem = FitProblem {
        omega,
        values: &values,
        weight: &weight,
        relocation_weight: &[],
        at_zero: &at_zero,
        relocation_stride: 1,
        relocate_with: 0,
    };
    RationalFit {
        poles: poles.to_vec(),
        coefficients: residues(&problem, poles).expect("least squares"),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let p: Params = match args.get(1).map(String::as_str) {
        Some(f) if f != "-" => {
            serde_json::from_str(&std::fs::read_to_string(f).expect("read")).expect("params")
        }
        _ => Params::default(),
    };
    let window: f64 = args.get(2).map_or(40.0, |w| w.parse().expect("W [m]"));
    let beam = MovingBeam::new(&p);
    let b = |eta: f64, omega: &[f64]| -> Vec<C64> {
        omega
            .iter()
            .map(|&w| {
                beam.factor(C64::new(0.0, w))
                    .expect("factor")
                    .green_value(eta)
            })
            .collect()
    };
    let set = FitSettings::default();
    let ratio = 10f64.powf(1.0 / set.per_decade as f64) - 1.0;
    let grid_for = |eta_max: f64, hi: f64, r: f64| {
        validation_grid(&beam, eta_max, TWO_PI * 0.02, TWO_PI * hi, r).expect("grid")
    };
    let b0 = b(0.0, &grid_for(window, set.f_max, ratio));
    let m = b0.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let bar = |x: C64| (1e-2 * x.norm()).max(1e-3 * m);
    // The worst error over the check grid at eta, in units of the bar.
    let worst = |fit: &RationalFit, fine: &[f64], exact: &[C64]| {
        let mut w = (0.0, 0.0);
        for (om, x) in fine.iter().zip(exact) {
            let e = (fit.eval(0, C64::new(0.0, *om)) - x).norm() / bar(*x);
            if e > w.0 {
                w = (e, om / TWO_PI);
            }
        }
        w
    };

    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let poles = forced.fit.fit.poles.clone();
    let span = p.vehicle.l1 + p.vehicle.l2;
    println!(
        "1. the forced model's {} pairs (v = {} m/s, wheelbase {span} m):",
        poles.len(),
        p.v
    );
    for eta in [
        -40.0_f64, -30.0, -20.0, -15.0, -10.0, -5.0, -1.0, 1.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0,
    ] {
        let grid = grid_for(eta.abs() + span, set.f_max, ratio);
        let vals = b(eta, &grid);
        let weight = vals.iter().map(|x| 1.0 / bar(*x)).collect();
        let fit = fit_one(&poles, &grid, vals, weight);
        let fine = grid_for(eta.abs() + span, set.f_check, 0.02);
        let exact = b(eta, &fine);
        let own = exact.iter().map(|x| x.norm()).fold(0.0, f64::max);
        let (e, f) = worst(&fit, &fine, &exact);
        println!(
            "   eta {eta:6.1} m: max abs B / M {:.1e}, error {e:.2e} of the bar at {f:.0} Hz",
            own / m
        );
    }

    let grid = grid_for(window, set.f_max, ratio);
    let fine = grid_for(1.5 * window, set.f_check, 0.02);
    let offsets = 17;
    let etas: Vec<f64> = (0..offsets)
        .map(|i| -window + 2.0 * window * i as f64 / (offsets - 1) as f64)
        .collect();
    let values: Vec<Vec<C64>> = etas.iter().map(|&e| b(e, &grid)).collect();
    let b0 = b(0.0, &grid);
    let common: Vec<f64> = b0.iter().map(|z| 1.0 / bar(*z)).collect();
    let weight = vec![common.clone(); offsets];
    let at_zero: Vec<f64> = values.iter().map(|v| v[0].re).collect();
    let checks: Vec<(f64, Vec<C64>, Vec<C64>)> = (0..=160)
        .map(|i| -window + 2.0 * window * i as f64 / 160.0)
        .map(|e| (e, b(e, &grid), b(e, &fine)))
        .collect();
    let cut = beam.cut().re_max.min(0.0);
    println!("2. common poles for B(eta) over [-{window}, {window}] m:");
    for pairs in [12usize, 16, 24, 32, 40, 48, 56] {
        let start: Vec<Pole> = (0..pairs)
            .map(|k| {
                let im = TWO_PI * set.f_max.powf((k as f64 + 0.5) / pairs as f64);
                Pole::Pair(C64::new(cut - 0.1 * im, im))
            })
            .collect();
        let problem = FitProblem {
            omega: &grid,
            values: &values,
            weight: &weight,
            relocation_weight: &common,
            at_zero: &at_zero,
            relocation_stride: (grid.len() / (6 * pairs)).max(1),
            relocate_with: offsets,
        };
        let t = Instant::now();
        let Ok(fit) = vector_fit(&problem, &start, 4) else {
            println!("   {pairs} pairs: the fit failed");
            continue;
        };
        let took = t.elapsed();
        let mut w = (0.0, 0.0, 0.0);
        for (eta, on_grid, exact) in &checks {
            let f = fit_one(&fit.poles, &grid, on_grid.clone(), common.clone());
            let (e, fr) = worst(&f, &fine, exact);
            if e > w.0 {
                w = (e, *eta, fr);
            }
        }
        println!(
            "   {pairs} pairs: fit {:.0} ms, worst error {:.2e} of the bar (eta {:.1} m, {:.0} Hz)",
            took.as_secs_f64() * 1e3,
            w.0,
            w.1,
            w.2
        );
    }
}
