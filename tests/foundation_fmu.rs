//! The layered foundations through TrackVehicle.fmu's C API (`track.foundation`,
//! `track.foundation.*`): the same model as the parameter file's `"foundation"` object,
//! refused by name where invalid, the Winkler layer unchanged.

mod common;

use common::c_api::{callbacks, get, with};
use trackvehicle::exports::*;
use trackvehicle::model::foundation::{FoundationChoice, Layers, LAYER_PARAMETERS};
use trackvehicle::model::{Params, Spectrum};
use trackvehicle_fmi2::c_api::bindings::fmi2Status_fmi2OK as OK;

/// The FMU's layer parameters set to `layers`' values, type `kind`.
fn setting(kind: f64, layers: &Layers) -> Vec<(&'static str, f64)> {
    let mut set = vec![("track.foundation", kind)];
    set.extend(LAYER_PARAMETERS.iter().map(|p| p.name).zip(layers.values()));
    set
}

/// Each type at 30 m/s: v_critical and the modes' frequencies are those of the model on the
/// same layers (the parameter file's path, `Params.track.layers`) to rounding, and a dipped
/// joint rolled over at 1 ms steps gives contact forces that are finite and move.
#[test]
fn the_fmu_solves_the_layered_foundation_the_parameter_file_would() {
    let cb = callbacks();
    for layers in [Layers::typical_two_layer(), Layers::typical_three_layer()] {
        let kind = if layers.subgrade.is_some() { 2.0 } else { 1.0 };
        let mut set = setting(kind, &layers);
        set.extend([
            ("geometry.joint.x", 20.0),
            ("geometry.joint.angle", 0.01),
            ("geometry.joint.half_length", 1.0),
        ]);
        let c = with(&cb, &set).expect("valid");
        let mut p = Params::default();
        p.track.layers = Some(layers);
        let s = Spectrum::solve(&p).unwrap();
        let v_cr = get(c, "v_critical");
        println!("{}: v_critical {v_cr} m/s", layers.kind());
        assert!((v_cr / s.critical_velocity - 1.0).abs() < 1e-12);
        let vehicle: Vec<f64> = s
            .modes
            .iter()
            .filter(|m| m.kind == trackvehicle::model::ModeKind::Vehicle && m.w.im > 0.0)
            .map(|m| m.w.im / (2.0 * std::f64::consts::PI))
            .collect();
        for k in 1..=4 {
            let hz = get(c, &format!("mode[{k}].hz"));
            assert!(
                vehicle.iter().any(|f| (f / hz - 1.0).abs() < 1e-12),
                "mode[{k}].hz = {hz} not in {vehicle:?}"
            );
        }
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for n in 0..1000 {
            // SAFETY: a live instance.
            assert_eq!(unsafe { fmi2DoStep(c, n as f64 * 1e-3, 1e-3, 1) }, OK);
            let f = get(c, "contact1.F");
            assert!(f.is_finite());
            (lo, hi) = (lo.min(f), hi.max(f));
        }
        println!("{}: contact1.F {lo:.0} to {hi:.0} N", layers.kind());
        assert!(hi - lo > 1e4, "{lo} {hi}");
        // SAFETY: a live instance, freed once.
        unsafe { fmi2FreeInstance(c) };
    }
}

/// The type's defaults: 0, the paper's Winkler layer, whatever the layer values; the default
/// layer values solve with either layered type.
#[test]
fn the_defaults_are_the_winkler_layer_and_layer_values_that_solve() {
    let cb = callbacks();
    let winkler = with(&cb, &[]).expect("valid");
    let ignored = with(&cb, &[("track.foundation.sp", 1e7)]).expect("valid");
    let v = get(winkler, "v_critical");
    assert_eq!(v, Params::default().critical_velocity());
    assert_eq!(get(ignored, "v_critical"), v);
    assert_eq!(FoundationChoice::default().kind, 0);
    for kind in [1.0, 2.0] {
        let c = with(&cb, &[("track.foundation", kind)]).expect("the defaults solve");
        assert!(get(c, "v_critical").is_finite());
        // SAFETY: a live instance, freed once.
        unsafe { fmi2FreeInstance(c) };
    }
    // SAFETY: live instances, freed once.
    unsafe {
        fmi2FreeInstance(winkler);
        fmi2FreeInstance(ignored);
    }
}

/// An unknown type and a layer value out of its range are refused at
/// fmi2ExitInitializationMode, the message naming the parameter (checked on the model's
/// validation, which the FMU's log repeats).
#[test]
fn an_invalid_foundation_is_refused_by_name() {
    let cb = callbacks();
    assert!(with(&cb, &[("track.foundation", 3.0)]).is_none());
    assert!(with(
        &cb,
        &[("track.foundation", 2.0), ("track.foundation.kp", 10.0)]
    )
    .is_none());
    let mut bad = FoundationChoice {
        kind: 3,
        ..Default::default()
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(
        e.contains("track.foundation") && e.contains("0 (winkler"),
        "{e}"
    );
    bad.kind = 2;
    bad.values[1] = 10.0;
    let mut p = Params::default();
    p.track.layers = bad.layers();
    let e = p.validate().unwrap_err().to_string();
    assert!(e.contains("track.foundation.kp"), "{e}");
}
