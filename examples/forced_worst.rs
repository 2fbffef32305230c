//! The forced model over random parameter sets in the documented ranges (those of
//! tests/forced_property.rs, drawn here by a seeded xorshift): for each, the start-up time of
//! the forced model (fit, realization, modal form; the minimum of three), the fit's order and
//! samples, and the worst frequency-response error against the exact model over 0.1-500 Hz;
//! the slowest and the least accurate sets are listed at the end (docs/performance.md).
//!
//! `cargo run --release --example forced_worst -- [SETS]` (default 300); `-- default` times the
//! default parameters alone. `BAND=2000` (Hz) holds the transfers to that band instead of
//! 500 Hz: the fit validated to 1.1 x BAND, its grid to 1.3 x BAND, up to 80 pole pairs
//! (docs/forced.md, "The 2 kHz band").

use std::time::Instant;

use trackvehicle::model::forced::accuracy::{log_grid, worst_error};
use trackvehicle::model::forced::continuum::{fit_beam, FitSettings};
use trackvehicle::model::forced::realization::OUTPUTS;
use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::ForcedResponse;
use trackvehicle::model::Params;

struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Log-uniform between lo and hi.
    fn factor(&mut self, lo: f64, hi: f64) -> f64 {
        lo * (hi / lo).powf(self.uniform())
    }
}

fn random(rng: &mut Rng) -> Params {
    let d = Params::default();
    let mut p = d;
    let (t, v) = (&mut p.track, &mut p.vehicle);
    for (x, lo, hi) in [
        (&mut t.rho, 0.5, 2.0),
        (&mut t.area, 0.5, 2.0),
        (&mut t.inertia, 0.5, 2.0),
        (&mut t.young, 0.3, 3.0),
        (&mut t.s, 0.3, 3.0),
        (&mut t.k, 0.3, 3.0),
        (&mut v.l1, 0.5, 2.0),
        (&mut v.l2, 0.5, 2.0),
        (&mut v.m1, 0.5, 2.0),
        (&mut v.m2, 0.5, 2.0),
        (&mut v.m, 0.5, 2.0),
        (&mut v.theta, 0.5, 2.0),
        (&mut v.s1, 0.3, 3.0),
        (&mut v.s2, 0.3, 3.0),
        (&mut v.k1, 0.3, 3.0),
        (&mut v.k2, 0.3, 3.0),
    ] {
        *x *= rng.factor(lo, hi);
    }
    p.contact.s_h = rng.factor(5e8, 5e9);
    p.contact.k_h = rng.factor(1e2, 1e5);
    p.v = 0.9 * rng.uniform() * p.critical_velocity();
    p
}

/// The fit's settings and the checked band [Hz]: those for the band in the environment's BAND,
/// 500 Hz (the defaults) without it.
fn settings() -> (FitSettings, f64) {
    let band = std::env::var("BAND")
        .ok()
        .and_then(|b| b.parse::<f64>().ok())
        .unwrap_or(500.0);
    (FitSettings::for_band(band), band)
}

fn main() {
    let (set, band) = settings();
    let form = |p: &Params| ForcedResponse::with_settings(p, 0.0, false, &set);
    if std::env::args().nth(1).as_deref() == Some("default") {
        // The defaults alone, the minimum of 200 start-ups (for profiling and A/B runs).
        let p = Params::default();
        let mut best = f64::INFINITY;
        for _ in 0..200 {
            let t = Instant::now();
            let f = form(&p).expect("forced model");
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
            std::hint::black_box(f);
        }
        let f = form(&p).expect("forced model");
        println!(
            "defaults: start-up {best:.3} ms (minimum of 200), {} pairs, {} modes, {} attempts",
            f.fit.fit.order() / 2,
            f.model.modes(),
            f.fit.attempts
        );
        return;
    }
    let sets: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(300);
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let freqs = log_grid(0.1, band, if band > 500.0 { 300 } else { 200 });
    let mut rows = Vec::new();
    // The set that needed the most pole pairs, as JSON (for examples/fit_receptance.rs).
    let mut most = (0, 0, Params::default());
    for k in 0..sets {
        let p = random(&mut rng);
        if std::env::var("ONLY").is_ok_and(|o| o != k.to_string()) {
            continue;
        }
        let mut best = f64::INFINITY;
        let mut made = None;
        for _ in 0..3 {
            let t = Instant::now();
            let r = form(&p);
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
            made = Some(r);
        }
        match made.expect("three tries") {
            Ok(f) => {
                let t = Instant::now();
                let refit = fit_beam(&p, 0.0, &set);
                let fit_ms = t.elapsed().as_secs_f64() * 1e3;
                drop(refit);
                let w = worst_error(&p, 0.0, &f.model, &freqs).expect("exact model");
                // One step of 1 ms with every input ramping and all outputs read (the minimum
                // of 20 batches of 200).
                let mut s = f.model.quiet();
                let mut step_ns = f64::INFINITY;
                for _ in 0..20 {
                    let t = Instant::now();
                    for _ in 0..200 {
                        let mut inputs = Inputs {
                            u: [1e-4, 2e-4, 10.0, 20.0, 30.0, 40.0],
                            u_dot: [1e-3, -1e-3, 1.0, -1.0, 2.0, -2.0],
                        };
                        f.model.step(&mut s, &mut inputs, 1e-3);
                        let mut y = [0.0; OUTPUTS];
                        f.model.outputs_into(&s, &inputs, &mut y);
                        std::hint::black_box(y);
                    }
                    step_ns = step_ns.min(t.elapsed().as_secs_f64() * 1e9 / 200.0);
                }
                let damping = p.track.k / (2.0 * (p.rho_a() * p.track.s).sqrt());
                println!(
                    "{k:3}: {best:7.2} ms (fit {fit_ms:.2} ms), step {step_ns:.0} ns, {:2} modes, {:2} pairs, {:3} samples, {} attempts, foundation damping ratio {damping:.3}, v/v_cr {:.2}, worst {w}",
                    f.model.modes(),
                    f.fit.fit.order() / 2,
                    f.fit.samples,
                    f.fit.attempts,
                    p.v / p.critical_velocity(),
                );
                if w.ratio >= 1.0 {
                    let sw = num_complex::Complex64::new(0.0, 2.0 * std::f64::consts::PI * w.f_hz);
                    let o = trackvehicle::model::Channel::ALL
                        .iter()
                        .find(|c| c.name() == w.output)
                        .map_or(trackvehicle::model::forced::realization::PROBE, |c| {
                            c.index()
                        });
                    let i = w.input.index();
                    let ex = trackvehicle::model::forced::exact::ExactModel::new(&p, 0.0)
                        .transfer(sw)
                        .expect("exact")[i];
                    let ex = if o == trackvehicle::model::forced::realization::PROBE {
                        ex.probe
                    } else {
                        ex.channels[o]
                    };
                    println!(
                        "     exact {ex:.6e}, state space {:.6e}, modal {:.6e}, fit error {:.2e} at {:.1} Hz",
                        f.realization.transfer(sw)[(o, i)],
                        f.model.transfer(sw, o, i),
                        f.fit.max_error,
                        f.fit.worst_f
                    );
                    let l = &f.model.lambda;
                    let mut gaps: Vec<(f64, usize)> = (0..l.len())
                        .flat_map(|a| (0..a).map(move |b| (a, b)))
                        .map(|(a, b)| ((l[a] - l[b]).norm() / l[a].norm().max(1.0), a))
                        .collect();
                    gaps.sort_by(|x, y| x.0.total_cmp(&y.0));
                    println!(
                        "     smallest relative gaps {:?}",
                        &gaps[..4.min(gaps.len())]
                    );
                }
                rows.push((best, w.ratio, k));
                if f.fit.fit.order() / 2 > most.0 {
                    most = (f.fit.fit.order() / 2, k, p);
                }
            }
            Err(e) => println!("{k:3}: FAILED: {e}\n     {p:?}"),
        }
    }
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    let times: Vec<f64> = rows.iter().map(|r| r.0).collect();
    let median = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
    println!(
        "{} of {sets} formed; start-up median {median:.2} ms; slowest {:?}",
        rows.len(),
        &rows[..rows.len().min(5)]
    );
    rows.sort_by(|a, b| b.1.total_cmp(&a.1));
    println!("least accurate {:?}", &rows[..rows.len().min(5)]);
    println!(
        "most pole pairs: {} (set {}): {}",
        most.0,
        most.1,
        serde_json::to_string(&most.2).expect("parameters as JSON")
    );
}
