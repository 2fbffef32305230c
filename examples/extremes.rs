//! Each parameter alone at extreme factors of its default: whether TrackVehicle initialises, how
//! long it takes, and whether 100 steps of 1 ms give finite outputs.
use std::time::Instant;
use trackvehicle::fmu::{Causality, FmiState, FmuModel, LogSink, ScalarType, Value};
use trackvehicle::track_vehicle::TrackVehicle;

struct Quiet;
impl LogSink for Quiet {
    fn is_on(&self, _c: usize) -> bool {
        false
    }
    fn log(&self, _w: bool, _c: usize, _m: &str) {}
}

fn main() {
    let factors: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let factors = if factors.is_empty() {
        vec![1e-3, 1e3]
    } else {
        factors
    };
    let rows = TrackVehicle::table().rows();
    for v in rows
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.ty == ScalarType::Real)
    {
        for &f in &factors {
            let mut m = TrackVehicle::new();
            let mut x = [0.0];
            m.get_real(FmiState::Instantiated, &[v.access], &mut x)
                .unwrap();
            let value = if x[0] == 0.0 { f * 1e-3 } else { x[0] * f };
            m.set(&v.access, Value::Real(value));
            let t = Instant::now();
            let r = m.exit_initialization(&Quiet);
            let init = t.elapsed().as_secs_f64() * 1e3;
            let mut finite = true;
            let mut note = String::new();
            match r {
                Ok(_) => {
                    for _ in 0..100 {
                        if let Err(e) = m.do_step(1e-3, &Quiet) {
                            note = format!("step: {e}");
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
                            finite = false;
                            note = format!("{} = {}", o.name, y[0]);
                        }
                    }
                }
                Err(e) => {
                    note = format!(
                        "refused: {}",
                        e.to_string().chars().take(90).collect::<String>()
                    )
                }
            }
            if init > 50.0 || !finite || !note.is_empty() {
                println!(
                    "{:16} x{:<8e} = {:<10.3e} init {:8.1} ms finite {} {}",
                    v.name, f, value, init, finite, note
                );
            }
        }
    }
}
