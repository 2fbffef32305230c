//! The forced response with the probe anywhere in its range (within 10 m of a wheel): random
//! parameter sets of tests/forced_property.rs's ranges (a seeded generator of its own) with
//! probe.xi uniform in [-(l2 + 10), l1 + 10], and the 18 m corner with the probe at the wheels
//! and beyond. Prints which form, their worst frequency-response error (0.1-500 Hz, in units of
//! the allowance) and their start-up time. `cargo run --release --example forced_probe -- [SETS]`
use std::time::Instant;

use trackvehicle::model::forced::accuracy::{log_grid, worst_error};
use trackvehicle::model::forced::ForcedResponse;
use trackvehicle::model::Params;

fn main() {
    let sets: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(60);
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let freqs = log_grid(0.1, 500.0, 200);
    let mut cases: Vec<(String, Params, f64)> = Vec::new();
    for k in 0..sets {
        let mut p = Params::default();
        for j in 0..18 {
            let (lo, hi): (f64, f64) = if matches!(j, 0..=2 | 6..=12) {
                (0.5, 2.0)
            } else {
                (0.3, 3.0)
            };
            let f = lo * (hi / lo).powf(uniform());
            let (x, _) = p.value(j);
            p = p.with_value(j, x * f);
        }
        p.contact.s_h = 5e8 * 10f64.powf(uniform());
        p.contact.k_h = 1e2 * 1e3f64.powf(uniform());
        p.v = 0.9 * uniform() * p.critical_velocity();
        let xi = -(p.vehicle.l2 + 10.0) + uniform() * (p.vehicle.l1 + p.vehicle.l2 + 20.0);
        cases.push((format!("set {k}"), p, xi));
    }
    let corner: Params = serde_json::from_str(
        &std::fs::read_to_string("examples/params/lightly_damped_18m.json").expect("corner"),
    )
    .expect("params");
    for xi in [0.0, 9.0, -9.0, 14.0, 19.0] {
        cases.push(("18 m corner".to_string(), corner, xi));
    }
    let (mut formed, mut worst, mut slowest) = (0, 0.0f64, (0.0f64, String::new()));
    for (name, p, xi) in &cases {
        let t = Instant::now();
        let r = ForcedResponse::new(p, *xi, false);
        let ms = t.elapsed().as_secs_f64() * 1e3;
        if ms > slowest.0 {
            slowest = (ms, format!("{name}, probe.xi {xi:.2}"));
        }
        match r {
            Ok(f) => {
                formed += 1;
                let w = worst_error(p, *xi, &f.model, &freqs).expect("exact").ratio;
                worst = worst.max(w);
                if w > 0.5 || ms > 200.0 {
                    println!(
                        "{name}, probe.xi {xi:.2}: {ms:.0} ms, {} pairs, worst {w:.3}",
                        f.fit.fit.order() / 2
                    );
                }
            }
            Err(e) => println!("{name}, probe.xi {xi:.2}: REFUSED after {ms:.0} ms: {e}"),
        }
    }
    println!(
        "{formed} of {} formed; worst {worst:.3} of the allowance; slowest {:.0} ms ({})",
        cases.len(),
        slowest.0,
        slowest.1
    );
}
