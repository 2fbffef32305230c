//! TrackVehicle's inputs in its variable table against the forced model.

use trackvehicle::fmu::FmuModel;
use trackvehicle::model::forced::realization::PROBE;
use trackvehicle::model::forced::{ForcedResponse, Input};
use trackvehicle::model::{Channel, Params};
use trackvehicle::track_vehicle::TrackVehicle;

/// ModelStructure's feed-through (the `step` dependencies of each output) is exactly the
/// non-zero pattern of the forced model's feed-through matrix D (relative threshold 1e-12 of
/// the output's largest entry, against rounding in the realization).
#[test]
fn declared_feed_through_is_the_forced_models() {
    let forced = ForcedResponse::new(&Params::default(), 0.0, false).unwrap();
    let table = TrackVehicle::default().table();
    let mut wrong = Vec::new();
    let rows: Vec<(String, usize)> = Channel::ALL
        .iter()
        .map(|c| (c.name().to_string(), c.index()))
        .chain([("rail.z_probe".to_string(), PROBE)])
        .collect();
    for (name, o) in rows {
        let row = table.rows().iter().find(|v| v.name == name).unwrap();
        let d = forced.model.d.row(o);
        let scale = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for input in Input::ALL {
            let nonzero = d[input.index()].abs() > 1e-12 * scale && scale > 0.0;
            let declared = row.step.names.contains(&input.name());
            if nonzero != declared {
                wrong.push(format!(
                    "{name} <- {}: D = {:e}, declared {declared}",
                    input.name(),
                    d[input.index()]
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
