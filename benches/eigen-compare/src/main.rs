//! The forced model's modal form from three eigen solvers, on the realizations of named
//! parameter sets (12 to 40 pole pairs): the time of each (median of repeated runs, all on the
//! same balanced matrix) and the accuracy of the modal transfer functions it gives against the
//! direct solve C (sI - A)^{-1} B + D + s D_1 (`Realization::transfer`), 0.1 Hz to BAND
//! (environment, default 500 Hz, the product's band), each input-output pair against the
//! largest |H| of its band (the accuracy bar is 1e-3).

// Index loops over outputs and inputs mirror H[o][i].
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use faer::linalg::solvers::DenseSolveCore;
use faer::Mat;
use nalgebra::DMatrix;
use num_complex::Complex64 as C64;
use trackvehicle_model::forced::accuracy::CHECKED;
use trackvehicle_model::forced::eigen::balance;
use trackvehicle_model::forced::realization::{Realization, OUTPUTS, PROBE};
use trackvehicle_model::forced::stepper::ForcedModel;
use trackvehicle_model::forced::{ForcedResponse, INPUTS};
use trackvehicle_model::Params;

fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[runs / 2]
}

/// faer's right eigenvectors V and eigenvalues of the balanced A, and V^{-1} (LU).
struct FaerModal {
    lambda: Vec<C64>,
    v: Mat<C64>,
    v_inv: Mat<C64>,
}

fn faer_modal(ab: &DMatrix<f64>) -> Option<FaerModal> {
    let n = ab.nrows();
    let a = Mat::<f64>::from_fn(n, n, |i, j| ab[(i, j)]);
    let evd = a.eigen().ok()?;
    let v = evd.U().to_owned();
    let s = evd.S();
    let lambda: Vec<C64> = (0..n).map(|k| s[k]).collect();
    let v_inv = v.partial_piv_lu().inverse();
    Some(FaerModal { lambda, v, v_inv })
}

/// C D V (sI - Lambda)^{-1} V^{-1} D^{-1} B + D + s D_1 with faer's factors.
fn faer_transfer(r: &Realization, d: &[f64], m: &FaerModal, s: C64) -> [[C64; INPUTS]; OUTPUTS] {
    let n = r.n;
    let mut h = [[C64::new(0.0, 0.0); INPUTS]; OUTPUTS];
    // beta = V^{-1} D^{-1} B (n x INPUTS), cv = C D V (OUTPUTS x n).
    let beta = DMatrix::<C64>::from_fn(n, INPUTS, |k, i| {
        (0..n).map(|c| m.v_inv[(k, c)] * (r.b[(c, i)] / d[c])).sum()
    });
    for o in 0..OUTPUTS {
        for k in 0..n {
            let cv: C64 = (0..n).map(|c| r.c[(o, c)] * d[c] * m.v[(c, k)]).sum();
            let g = cv / (s - m.lambda[k]);
            for i in 0..INPUTS {
                h[o][i] += g * beta[(k, i)];
            }
        }
        for i in 0..INPUTS {
            h[o][i] += r.d[(o, i)] + s * r.d1[(o, i)];
        }
    }
    h
}

/// Worst error of `modal` against the direct solve, as a fraction of the product's allowance
/// (`accuracy::worst_error`: 1 % of |H| or 0.1 % of the band's largest |H| of the pair, and a
/// pair that vanishes against the output's largest |H| held to 1e-4 of that), over the checked
/// outputs and the probe.
fn worst(r: &Realization, modal: impl Fn(C64) -> [[C64; INPUTS]; OUTPUTS]) -> f64 {
    let band: f64 = std::env::var("BAND")
        .ok()
        .and_then(|b| b.parse().ok())
        .unwrap_or(500.0);
    let grid: Vec<C64> = (0..200)
        .map(|j| {
            let f = 0.1 * (band / 0.1).powf(j as f64 / 199.0);
            C64::new(0.0, 2.0 * std::f64::consts::PI * f)
        })
        .collect();
    let exact: Vec<[[C64; INPUTS]; OUTPUTS]> = grid
        .iter()
        .map(|s| {
            let t = r.transfer(*s);
            let mut h = [[C64::new(0.0, 0.0); INPUTS]; OUTPUTS];
            for (o, row) in h.iter_mut().enumerate() {
                for (i, x) in row.iter_mut().enumerate() {
                    *x = t[(o, i)];
                }
            }
            h
        })
        .collect();
    let model: Vec<[[C64; INPUTS]; OUTPUTS]> = grid.iter().map(|s| modal(*s)).collect();
    ratio(&exact, &model)
}

fn sets() -> Vec<(&'static str, Params)> {
    let d = Params::default();
    let mut softer = d;
    softer.track.s = 2e7;
    softer.track.k = 1e4;
    softer.v = 40.0;
    let mut fast = d;
    fast.v = 0.9 * d.critical_velocity();
    let mut light = d;
    light.track.k = 0.3 * d.track.k;
    light.vehicle.l1 = 9.0;
    light.vehicle.l2 = 9.0;
    let mut lighter = light;
    lighter.track.k = 0.12 * d.track.k;
    lighter.vehicle.l1 = 6.0;
    lighter.vehicle.l2 = 6.0;
    let mut stiff = d;
    stiff.track.s = 3.0 * d.track.s;
    stiff.track.young = 0.3 * d.track.young;
    vec![
        ("defaults", d),
        ("softer track (issue 8)", softer),
        ("v = 0.9 v_cr", fast),
        ("light damping, 18 m wheelbase", light),
        ("lighter damping, 12 m wheelbase", lighter),
        ("stiff foundation, soft rail", stiff),
    ]
}

/// `corner FILE XI`: the set of FILE with the probe at XI, every fit the adaptive search
/// offers (the order growing to its end): whether the hand-written modal form forms, faer's
/// modal form against the realization's direct solve, and that realization against the exact
/// model (the product's measure, 0.1-500 Hz).
fn corner(file: &str, xi: f64) {
    use trackvehicle_model::forced::accuracy::log_grid;
    use trackvehicle_model::forced::continuum::{fit_beam_with, FitSettings, Refusal};
    use trackvehicle_model::forced::exact::ExactModel;
    let p = Params::from_json(&std::fs::read_to_string(file).expect("a parameter file"))
        .expect("parameters");
    let exact = ExactModel::new(&p, xi);
    let freqs = log_grid(0.1, 500.0, 200);
    let grid: Vec<C64> = freqs
        .iter()
        .map(|f| C64::new(0.0, 2.0 * std::f64::consts::PI * f))
        .collect();
    let exact_h: Vec<[[C64; INPUTS]; OUTPUTS]> = grid
        .iter()
        .map(|s| {
            let t = exact.transfer(*s).expect("exact transfer");
            let mut h = [[C64::new(0.0, 0.0); INPUTS]; OUTPUTS];
            for (i, ti) in t.iter().enumerate() {
                for o in 0..OUTPUTS {
                    h[o][i] = if o == PROBE { ti.probe } else { ti.channels[o] };
                }
            }
            h
        })
        .collect();
    println!(
        "| pairs | states | ours | faer modal vs direct | direct vs exact | faer modal vs exact |"
    );
    println!("|---|---|---|---|---|---|");
    let _ = fit_beam_with(&p, xi, &FitSettings::default(), |fit| {
        let r = Realization::new(&p, &fit.fit);
        let ours = match ForcedModel::new(&r, false) {
            Ok(_) => "formed".to_string(),
            Err(e) => e.to_string(),
        };
        let (ab, dscale) = balance(&r.a);
        let direct: Vec<[[C64; INPUTS]; OUTPUTS]> = grid
            .iter()
            .map(|s| {
                let t = r.transfer(*s);
                let mut h = [[C64::new(0.0, 0.0); INPUTS]; OUTPUTS];
                for o in 0..OUTPUTS {
                    for i in 0..INPUTS {
                        h[o][i] = t[(o, i)];
                    }
                }
                h
            })
            .collect();
        let (faer_direct, faer_exact) = match faer_modal(&ab) {
            Some(m) => {
                let modal: Vec<_> = grid
                    .iter()
                    .map(|s| faer_transfer(&r, &dscale, &m, *s))
                    .collect();
                (
                    format!("{:.1e}", ratio(&direct, &modal)),
                    format!("{:.1e}", ratio(&exact_h, &modal)),
                )
            }
            None => ("no convergence".into(), String::new()),
        };
        println!(
            "| {} | {} | {ours} | {faer_direct} | {:.1e} | {faer_exact} |",
            fit.fit.order() / 2,
            r.n,
            ratio(&exact_h, &direct)
        );
        Err::<(), _>(Refusal::Retry(trackvehicle_model::ModelError::FitFailed {
            what: "shown",
        }))
    });
}

/// The product's measure of `model` against `reference` on a common grid (see [`worst`]).
fn ratio(reference: &[[[C64; INPUTS]; OUTPUTS]], model: &[[[C64; INPUTS]; OUTPUTS]]) -> f64 {
    let outputs = CHECKED.iter().map(|c| c.index()).chain([PROBE]);
    let mut worst = 0.0f64;
    for o in outputs {
        let scale = reference
            .iter()
            .flat_map(|h| h[o].iter().map(|x| x.norm()))
            .fold(0.0, f64::max);
        for i in 0..INPUTS {
            let hmax = reference.iter().map(|h| h[o][i].norm()).fold(0.0, f64::max);
            for (he, hm) in reference.iter().zip(model) {
                let he = he[o][i];
                let allow = if hmax < 1e-9 * scale {
                    1e-4 * scale
                } else {
                    (0.01 * he.norm()).max(1e-3 * hmax)
                };
                let r = (hm[o][i] - he).norm() / allow;
                if r.is_nan() || r > worst {
                    worst = r;
                }
            }
        }
    }
    worst
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("corner") {
        corner(&args[1], args[2].parse().expect("XI"));
        return;
    }
    println!(
        "| set | states | ours: modal form [ms] | faer: eigen + LU inverse [ms] | nalgebra: Schur eigenvalues only [ms] | ours: worst error / allowance | faer: worst error / allowance | max eigenvalue difference / max abs |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (name, p) in sets() {
        let growing = false;
        let forced = match ForcedResponse::new(&p, 0.0, growing) {
            Ok(f) => f,
            Err(e) => {
                println!("| {name} | | not formed: {e} | | | | | |");
                continue;
            }
        };
        let r = &forced.realization;
        let runs = 51;
        let ours_ms = median_ms(runs, || {
            std::hint::black_box(ForcedModel::new(r, growing).ok());
        });
        let (ab, dscale) = balance(&r.a);
        let faer_ms = median_ms(runs, || {
            std::hint::black_box(faer_modal(&ab).map(|m| m.lambda.len()));
        });
        let nalgebra_ms = median_ms(runs, || {
            std::hint::black_box(ab.clone().complex_eigenvalues());
        });
        let ours = ForcedModel::new(r, growing).expect("formed above");
        let ours_err = worst(r, |s| {
            let mut h = [[C64::new(0.0, 0.0); INPUTS]; OUTPUTS];
            for (o, row) in h.iter_mut().enumerate() {
                for (i, x) in row.iter_mut().enumerate() {
                    *x = ours.transfer(s, o, i);
                }
            }
            h
        });
        let (faer_err, eig_diff) = match faer_modal(&ab) {
            Some(m) => {
                let e = worst(r, |s| faer_transfer(r, &dscale, &m, s));
                let scale = m.lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
                let theirs: Vec<C64> = ab.complex_eigenvalues().iter().copied().collect();
                // Each of faer's eigenvalues against the nearest of nalgebra's.
                let diff = m
                    .lambda
                    .iter()
                    .map(|l| {
                        theirs
                            .iter()
                            .map(|t| (t - l).norm())
                            .fold(f64::INFINITY, f64::min)
                    })
                    .fold(0.0, f64::max);
                (format!("{e:.1e}"), format!("{:.1e}", diff / scale))
            }
            None => ("no convergence".into(), String::new()),
        };
        println!(
            "| {name} | {} | {ours_ms:.3} | {faer_ms:.3} | {nalgebra_ms:.3} | {ours_err:.1e} | {faer_err} | {eig_diff} |",
            r.n
        );
    }
}
