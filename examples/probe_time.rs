use std::time::Instant;
use trackvehicle::model::forced::ForcedResponse;
use trackvehicle::model::Params;
fn main() {
    let corner: Params = serde_json::from_str(
        &std::fs::read_to_string("examples/params/lightly_damped_18m.json").unwrap(),
    )
    .unwrap();
    for (name, p) in [("defaults", Params::default()), ("corner", corner)] {
        for d in [0.0, 2.5, 5.0, 7.5] {
            for xi in [p.vehicle.l1 + d, -p.vehicle.l2 - d] {
                let t = Instant::now();
                let r = ForcedResponse::new(&p, xi, false);
                println!(
                    "{name} probe.xi {xi}: {:?} {:?}",
                    t.elapsed(),
                    r.map(|f| f.fit.fit.poles.len()).map_err(|e| e
                        .to_string()
                        .chars()
                        .take(60)
                        .collect::<String>())
                );
            }
        }
    }
}
