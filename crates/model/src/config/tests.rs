use super::*;

const WAGON: &str = include_str!("../../../../configs/wagon.json");
const SHIPPED: [(&str, &str); 4] = [
    ("wagon", WAGON),
    ("coach", include_str!("../../../../configs/coach.json")),
    ("train4", include_str!("../../../../configs/train4.json")),
    ("freight", include_str!("../../../../configs/freight.json")),
];

#[test]
fn every_shipped_configuration_is_valid() {
    for (name, text) in SHIPPED {
        let c = TrainConfig::from_json(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(c.name, name);
        assert!(
            !c.description.is_empty(),
            "{name}: says where its values come from"
        );
    }
}

/// The paper's wagon maps onto the defaults of the model to the bit (so every result computed
/// from it, frequencies, static part, responses, FMU outputs, is today's exactly).
#[test]
fn the_wagon_configuration_is_the_papers_defaults() {
    let c = TrainConfig::from_json(WAGON).expect("valid");
    let p = c.wagon_params(&Params::default()).expect("a wagon");
    assert_eq!(p, Params::default());
    // Also with the vehicle listed the other way round (wheelsets and suspensions in another
    // order): the leading wheelset is the one ahead.
    let mut r = c.clone();
    r.vehicles[0].wheelsets.reverse();
    r.vehicles[0].suspensions.reverse();
    assert_eq!(r.wagon_params(&Params::default()).expect("a wagon"), p);
}

#[test]
fn the_other_shipped_vehicles_are_refused_by_the_wagon_model_saying_why() {
    for (name, text) in &SHIPPED[1..] {
        let c = TrainConfig::from_json(text).expect("valid");
        let e = c.wagon_params(&Params::default()).unwrap_err();
        assert!(
            e.message.contains("only for the paper's two-axle wagon")
                && e.message.contains("forced response"),
            "{name}: {e}"
        );
    }
}

/// Each physically impossible configuration is refused with the path of what is wrong and what
/// to change.
#[test]
fn impossible_configurations_are_refused_with_their_path() {
    let coach: serde_json::Value = serde_json::from_str(SHIPPED[1].1).expect("the coach as JSON");
    // (what, the change to the coach, the path, what the message says)
    type Change = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(&str, Change, &str, &str)> = vec![
        (
            "a suspension to a body that does not exist",
            Box::new(|c| c["vehicles"][0]["suspensions"][2]["to"] = "bogie3".into()),
            "vehicles[0].suspensions[2].to",
            "no body or wheelset \"bogie3\" in vehicle \"coach\"",
        ),
        (
            "a suspension hanging from a wheelset",
            Box::new(|c| c["vehicles"][0]["suspensions"][2]["from"] = "wheelset2".into()),
            "vehicles[0].suspensions[2].from",
            "is a wheelset",
        ),
        (
            "a negative mass",
            Box::new(|c| c["vehicles"][0]["bodies"][1]["mass"] = (-2615.0).into()),
            "vehicles[0].bodies[1].mass",
            "outside the physical range",
        ),
        (
            "a floating bogie (its primary suspensions gone)",
            Box::new(|c| {
                let s = c["vehicles"][0]["suspensions"]
                    .as_array_mut()
                    .expect("a list");
                s.retain(|e| e["from"] != "bogie2");
                c["vehicles"][0]["wheelsets"]
                    .as_array_mut()
                    .expect("a list")
                    .truncate(2);
            }),
            "vehicles[0].bodies[2]",
            "floats",
        ),
        (
            "coinciding wheels",
            Box::new(|c| c["vehicles"][0]["wheelsets"][1]["x"] = 10.7.into()),
            "vehicles[0].wheelsets[1]",
            "at least 0.2 m apart",
        ),
        (
            "a wheel beyond its vehicle's reach",
            Box::new(|c| c["vehicles"][0]["wheelsets"][0]["x"] = 80.0.into()),
            "vehicles[0].wheelsets[0].x",
            "within 50 m",
        ),
        (
            "a pitching body held at one point",
            Box::new(|c| {
                let s = c["vehicles"][0]["suspensions"]
                    .as_array_mut()
                    .expect("a list");
                s.retain(|e| e["name"] != "secondary2");
                s.push(serde_json::json!({"name": "secondary2", "from": "carbody",
                    "to": "bogie2", "x": 9.5, "stiffness": 0.86e6}));
            }),
            "vehicles[0].bodies[0].pitch_inertia",
            "its pitch floats",
        ),
        (
            "a wheelset that carries nothing",
            Box::new(|c| {
                let s = c["vehicles"][0]["suspensions"]
                    .as_array_mut()
                    .expect("a list");
                s.retain(|e| e["to"] != "wheelset4");
            }),
            "vehicles[0].wheelsets[3]",
            "carries nothing",
        ),
        (
            "two bodies of one name",
            Box::new(|c| c["vehicles"][0]["bodies"][2]["name"] = "bogie1".into()),
            "vehicles[0].bodies[2].name",
            "a second body or wheelset named \"bogie1\"",
        ),
        (
            "no contact anywhere",
            Box::new(|c| {
                c.as_object_mut().expect("an object").remove("contact");
            }),
            "vehicles[0].wheelsets[0].contact",
            "no contact parameters",
        ),
        (
            "an unknown key",
            Box::new(|c| c["vehicles"][0]["bodies"][0]["masss"] = 1.0.into()),
            "line",
            "unknown field `masss`",
        ),
    ];
    for (what, change, path, needle) in cases {
        let mut c = coach.clone();
        change(&mut c);
        let e = TrainConfig::from_json(&c.to_string()).expect_err(what);
        assert!(
            e.path.starts_with(path) && e.message.contains(needle),
            "{what}: {e}"
        );
    }
}

/// A train's vehicles: unique names, couplers between neighbours only, no two wheels of
/// different vehicles at one place.
#[test]
fn trains_are_checked_across_their_vehicles() {
    let train: serde_json::Value = serde_json::from_str(SHIPPED[2].1).expect("JSON");
    let mut overlapping = train.clone();
    overlapping["vehicles"][1]["position"] = (-21.56).into();
    let e = TrainConfig::from_json(&overlapping.to_string()).unwrap_err();
    assert!(
        e.path.starts_with("vehicles[") && e.message.contains("apart"),
        "{e}"
    );
    let mut coupled = train.clone();
    coupled["couplers"] = serde_json::json!([{"between": ["coach1", "coach3"],
        "bodies": ["carbody", "carbody"], "x": [-13.0, 13.0], "stiffness": 1e6}]);
    let e = TrainConfig::from_json(&coupled.to_string()).unwrap_err();
    assert!(
        e.path == "couplers[0].between" && e.message.contains("neighbours"),
        "{e}"
    );
    coupled["couplers"][0]["between"][1] = "coach2".into();
    TrainConfig::from_json(&coupled.to_string()).expect("a coupler between neighbours");
    let mut twins = train;
    twins["vehicles"][3]["name"] = "coach1".into();
    let e = TrainConfig::from_json(&twins.to_string()).unwrap_err();
    assert_eq!(e.path, "vehicles[3].name", "{e}");
}

/// Every number of every shipped configuration is listed once, under a unique name, and reads
/// back what was written; a value out of its range written through a field is refused by
/// validation at the field's own path.
#[test]
fn every_number_of_a_configuration_is_a_named_field() {
    for (name, text) in SHIPPED {
        let c = TrainConfig::from_json(text).expect("valid");
        let fields = c.fields();
        let mut names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
        names.sort();
        let before = names.len();
        names.dedup();
        assert_eq!(names.len(), before, "{name}: a field name twice");
        // Count the numbers in the JSON text itself (every one is a field).
        let value: serde_json::Value = serde_json::from_str(text).expect("JSON");
        fn numbers(v: &serde_json::Value) -> usize {
            match v {
                serde_json::Value::Number(_) => 1,
                serde_json::Value::Array(a) => a.iter().map(numbers).sum(),
                serde_json::Value::Object(o) => o.values().map(numbers).sum(),
                _ => 0,
            }
        }
        // ... and the defaulted ones: a vehicle's position, a body's x.
        let vehicles = value["vehicles"].as_array().expect("vehicles");
        let defaulted: usize = vehicles
            .iter()
            .map(|v| {
                let bodies = v["bodies"].as_array().expect("bodies");
                usize::from(v.get("position").is_none())
                    + bodies.iter().filter(|b| b.get("x").is_none()).count()
            })
            .sum();
        assert_eq!(
            fields.len(),
            numbers(&value) + defaulted,
            "{name}: every number is a field"
        );
        for f in &fields {
            let mut d = c.clone();
            let x = f.field.get(&c) * 1.25 + 0.125;
            f.field.set(&mut d, x);
            assert_eq!(f.field.get(&d), x, "{}", f.name);
            if f.unit == "kg" {
                f.field.set(&mut d, -1.0);
                let e = d.validate().expect_err("a negative mass");
                assert_eq!(e.path, f.path, "{}", f.name);
            }
        }
    }
}

/// A configuration's own track (the parameter file's "track" object): parsed with its
/// foundation, the base of its runs, and refused at the path "track" with the parameter's name
/// where a value leaves its range.
#[test]
fn a_configuration_carries_its_own_track() {
    let mut wagon: serde_json::Value = serde_json::from_str(WAGON).expect("JSON");
    wagon["track"] = serde_json::json!({"E": 2.0e11, "foundation": {"type": "two_layer",
        "sp": 8e8, "kp": 6e4, "ms": 600.0, "sb": 7e7, "kb": 1.2e5}});
    let c = TrainConfig::from_json(&wagon.to_string()).expect("valid");
    let base = Params {
        v: 41.0,
        ..Params::default()
    };
    let p = c.on_track(&base);
    assert_eq!(p.v, 41.0);
    assert_eq!(p.track.young, 2.0e11);
    assert_eq!(p.track.rho, Params::default().track.rho);
    let l = p.track.layers.expect("two layers");
    assert_eq!(
        (l.sp, l.kp, l.ms, l.sb, l.kb),
        (8e8, 6e4, 600.0, 7e7, 1.2e5)
    );
    assert!(l.subgrade.is_none());
    // Without a track of its own the base's is kept.
    let plain = TrainConfig::from_json(WAGON).expect("valid");
    assert_eq!(plain.on_track(&base), base);
    for (change, needle) in [
        (serde_json::json!({"s": -1.0}), "track.s"),
        (serde_json::json!({"E": 1e20}), "track.E"),
        (
            serde_json::json!({"foundation": {"type": "two_layer", "sp": 8e8, "kp": 6e4,
                "ms": 600.0, "sb": 0.0, "kb": 1.2e5}}),
            "track.foundation.sb",
        ),
        (
            serde_json::json!({"foundation": {"type": "four_layer"}}),
            "four_layer",
        ),
    ] {
        wagon["track"] = change.clone();
        let e = TrainConfig::from_json(&wagon.to_string()).expect_err(needle);
        assert!(e.to_string().contains(needle), "{change}: {e}");
        if needle.starts_with("track.") {
            assert_eq!(e.path, "track", "{e}");
        }
    }
}
