//! Every parameter alone at each end of its documented range (`Params::ranges`, docs/model.md):
//! whether TrackVehicle initialises (or refuses, and with what), how long it takes, and whether
//! 100 steps of 1 ms give finite outputs. `cargo run --release --example range_edges`
use std::time::Instant;
use trackvehicle::fmu::{Causality, FmiState, FmuModel, LogSink, ScalarType, Value};
use trackvehicle::model::Params;
use trackvehicle::track_vehicle::TrackVehicle;

struct Quiet;
impl LogSink for Quiet {
    fn is_on(&self, _c: usize) -> bool {
        false
    }
    fn log(&self, _w: bool, _c: usize, _m: &str) {}
}

fn main() {
    let rows = TrackVehicle::default().table().rows();
    let mut worst = (0.0, String::new());
    for (k, name) in Params::names().iter().enumerate() {
        let (lo, hi) = Params::ranges()[k];
        for x in [lo, hi] {
            let v = rows
                .iter()
                .find(|r| r.name == *name)
                .expect("a parameter row");
            let mut m = TrackVehicle::default();
            m.set(&v.access, Value::Real(x));
            let t = Instant::now();
            let r = m.exit_initialization(&Quiet);
            let init = t.elapsed().as_secs_f64() * 1e3;
            let mut outcome = String::from("ok");
            match r {
                Ok(_) => {
                    for _ in 0..100 {
                        if let Err(e) = m.do_step(1e-3, &Quiet) {
                            outcome = format!("step: {e}");
                            break;
                        }
                    }
                    for o in rows
                        .iter()
                        .filter(|o| o.causality == Causality::Output && o.ty == ScalarType::Real)
                    {
                        let mut y = [0.0];
                        m.get_real(FmiState::StepComplete, &[o.access], &mut y)
                            .unwrap();
                        if !y[0].is_finite() {
                            outcome = format!("NOT FINITE: {} = {}", o.name, y[0]);
                        }
                    }
                }
                Err(e) => {
                    outcome = format!(
                        "refused: {}",
                        e.to_string().chars().take(100).collect::<String>()
                    )
                }
            }
            if init > worst.0 {
                worst = (init, format!("{name} = {x:e}"));
            }
            println!("{name:14} {x:10.3e}  {init:8.1} ms  {outcome}");
        }
    }
    println!("slowest: {} ({:.1} ms)", worst.1, worst.0);
}
