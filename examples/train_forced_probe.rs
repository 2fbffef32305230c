//! Scratch: the train forced model's fit for the shipped configurations.
use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::forced::continuum::FitSettings;
use trackvehicle::model::train::{Train, TrainForced};
use trackvehicle::model::Params;

fn main() {
    for name in std::env::args().skip(1) {
        let path = format!("{}/configs/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let c = TrainConfig::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let train = Train::new(&c);
        let p = Params::default();
        let t0 = std::time::Instant::now();
        match TrainForced::new(&train, &p, false, &FitSettings::default()) {
            Ok(f) => println!(
                "{name}: {} functions, {} poles, {} states, err {:.2e} at {:.1} Hz, attempts {}, check {:.3}, {:.3} s",
                f.etas.len(),
                f.fit.fit.order(),
                f.realization.n,
                f.fit.max_error,
                f.fit.worst_f,
                f.fit.attempts,
                f.check_ratio,
                t0.elapsed().as_secs_f64()
            ),
            Err(e) => println!("{name}: {e} after {:.3} s", t0.elapsed().as_secs_f64()),
        }
    }
}
