//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod c_api;
pub mod dip;
pub mod jenkins;

use serde_json::Value;
use trackvehicle::model::params::{Contact, Track, Vehicle};
use trackvehicle::model::{Params, StaticSolution};

/// The read-only `shared/` folder beside the repository: `$TRACKVEHICLE_SHARED` if set, else
/// `../shared` next to the checkout (as in CI), else `/work/shared` (a clone elsewhere on the
/// development machine).
pub fn shared_dir() -> std::path::PathBuf {
    let candidates = [
        std::env::var_os("TRACKVEHICLE_SHARED").map(std::path::PathBuf::from),
        Some(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared")),
        Some(std::path::PathBuf::from("/work/shared")),
    ];
    candidates
        .into_iter()
        .flatten()
        .find(|p| p.join("paper/default-case.json").is_file())
        .expect("shared/paper/default-case.json: set TRACKVEHICLE_SHARED to the shared folder")
}

/// `shared/paper/default-case.json`: the independent high-precision reference.
pub fn reference() -> Value {
    let path = shared_dir().join("paper/default-case.json");
    let text = std::fs::read_to_string(&path).expect("default-case.json is readable");
    serde_json::from_str(&text).expect("default-case.json is JSON")
}

/// The reference's flat parameter list as [`Params`] (g is not in the file: 9.81 per NOTES.md).
pub fn reference_params(r: &Value) -> Params {
    let p = &r["params"];
    let f = |k: &str| p[k].as_f64().unwrap_or_else(|| panic!("params.{k}"));
    Params {
        track: Track {
            rho: f("rho"),
            area: f("A"),
            inertia: f("I"),
            young: f("E"),
            s: f("s"),
            k: f("k"),
            layers: None,
        },
        vehicle: Vehicle {
            l1: f("l1"),
            l2: f("l2"),
            h: f("h"),
            m1: f("m1"),
            m2: f("m2"),
            m: f("m"),
            theta: f("Theta"),
            s1: f("s1"),
            s2: f("s2"),
            k1: f("k1"),
            k2: f("k2"),
            a: f("a"),
        },
        contact: Contact {
            s_h: f("sH"),
            k_h: f("kH"),
        },
        v: f("v"),
        g: 9.81,
    }
}

/// An asymmetric vehicle at speed, so that every term of the equations matters: unequal
/// lengths, wheelset masses, springs and dampers, a large drag moment.
pub fn asymmetric() -> Params {
    let mut p = Params {
        v: 80.0,
        ..Params::default()
    };
    let v = &mut p.vehicle;
    v.l1 = 5.2;
    v.l2 = 3.8;
    v.m1 = 1500.0;
    v.m2 = 1200.0;
    v.s1 = 1.6e6;
    v.s2 = 2.4e6;
    v.k2 = 3.0e4;
    v.h = 2.0;
    v.a = 6.0;
    p.contact.k_h = 5.0e3;
    p
}

/// A JSON array of numbers.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// Relative difference |a - b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The integral of the static rail deflection over [-60, 60] m: trapezoidal rule with 1 mm
/// steps, the kinks at the wheels on grid points (below 1e-9 of the load for the fields the
/// tests integrate).
pub fn rail_integral(st: &StaticSolution) -> f64 {
    let (h, n) = (1e-3, 120_000);
    (0..=n)
        .map(|j| {
            let w = if j == 0 || j == n { 0.5 } else { 1.0 };
            w * st.rail_field(-60.0 + h * j as f64)[0]
        })
        .sum::<f64>()
        * h
}

/// A typical layered track (two or three layers) with its values multiplied by e^{f[k]}, in the
/// order sp, kp, ms, sb, kb, mb, sg, kg (the last three on three layers only): the random
/// layered tracks of the property tests.
pub fn scaled_layers(three: bool, f: [f64; 8]) -> trackvehicle::model::foundation::Layers {
    use trackvehicle::model::foundation::Layers;
    let t = if three {
        Layers::typical_three_layer()
    } else {
        Layers::typical_two_layer()
    };
    let mut l = t;
    l.sp = t.sp * f[0].exp();
    l.kp = t.kp * f[1].exp();
    l.ms = t.ms * f[2].exp();
    l.sb = t.sb * f[3].exp();
    l.kb = t.kb * f[4].exp();
    if let (Some(g), Some(tg)) = (l.subgrade.as_mut(), t.subgrade) {
        g.mb = tg.mb * f[5].exp();
        g.sg = tg.sg * f[6].exp();
        g.kg = tg.kg * f[7].exp();
    }
    l
}
