//! The paper's wagon on layered foundations (issue 11, part 1): the parameter file's
//! `"foundation"` object, the validation, the static part against global equilibrium and the
//! spectrum with its argument-principle count.

mod common;

use trackvehicle_model::foundation::Layers;
use trackvehicle_model::{ModeKind, Params, Spectrum, StaticSolution};

fn on(layers: Layers, v: f64) -> Params {
    let mut p = Params::default();
    p.track.layers = Some(layers);
    p.v = v;
    p
}

#[test]
fn the_parameter_file_takes_the_foundation_object_and_keeps_the_flat_keys() {
    let flat = Params::from_json(r#"{"track": {"s": 5e7, "k": 4e4}}"#).unwrap();
    let object =
        Params::from_json(r#"{"track": {"foundation": {"type": "winkler", "s": 5e7, "k": 4e4}}}"#)
            .unwrap();
    assert_eq!(flat, object);
    assert_eq!(
        (flat.track.s, flat.track.k, flat.track.layers),
        (5e7, 4e4, None)
    );
    let three = Params::from_json(
        r#"{"track": {"E": 2e11, "foundation": {"type": "three_layer", "sp": 2.17e8,
            "kp": 2.5e5, "ms": 418, "sb": 4.59e8, "kb": 1.96e5, "mb": 1771, "sg": 2.58e8,
            "kg": 1.04e5}}, "v": 30}"#,
    )
    .unwrap();
    assert_eq!(three.track.layers, Some(Layers::typical_three_layer()));
    assert_eq!(three.track.young, 2e11);
    // What is written reads back the same, the layered foundation as its object.
    let text = serde_json::to_string(&three).unwrap();
    assert!(
        text.contains(r#""foundation":{"type":"three_layer""#),
        "{text}"
    );
    assert!(!text.contains(r#""s":"#), "{text}");
    assert_eq!(Params::from_json(&text).unwrap(), three);
    let default = serde_json::to_string(&Params::default()).unwrap();
    assert!(default.contains(r#""s":70000000.0"#) && !default.contains("foundation"));
    // Refused: both forms at once, an unknown type, a key of another type.
    for bad in [
        r#"{"track": {"s": 5e7, "foundation": {"type": "winkler", "s": 5e7, "k": 4e4}}}"#,
        r#"{"track": {"foundation": {"type": "slab", "s": 5e7}}}"#,
        r#"{"track": {"foundation": {"type": "two_layer", "sp": 1e9, "kp": 1e5, "ms": 400,
            "sb": 1e8, "kb": 1e5, "sg": 1e8}}}"#,
    ] {
        let e = Params::from_json(bad).unwrap_err().to_string();
        assert!(e.contains("parameter file"), "{e}");
    }
}

#[test]
fn a_layered_foundation_is_validated_naming_the_parameter_and_its_range() {
    let mut layers = Layers::typical_two_layer();
    layers.ms = -1.0;
    let e = on(layers, 30.0).validate_ranges().unwrap_err().to_string();
    assert!(
        e.contains("track.foundation.ms") && e.contains("-1") && e.contains("1e0 to 1e4"),
        "{e}"
    );
    // Undamped pads: the rail's short bending waves would not decay.
    let mut undamped = Layers::typical_two_layer();
    undamped.kp = 0.0;
    let e = on(undamped, 0.0).validate_ranges().unwrap_err().to_string();
    assert!(
        e.contains("track.foundation.kp") && e.contains("1e3 to 1e7"),
        "{e}"
    );
}

/// The static field integrates to the load over the static stiffness at any speed: the Fourier
/// transform of B(., 0) at kappa = 0 is Q(0) / N(0; 0) = 1 / K(0), the layers' springs in
/// series. The third derivative jumps by each contact force over E I.
#[test]
fn the_static_part_on_a_layered_track_carries_the_weight() {
    for layers in [Layers::typical_two_layer(), Layers::typical_three_layer()] {
        for v in [0.0, 30.0, 80.0] {
            let p = on(layers, v);
            let st = StaticSolution::new(&p).unwrap();
            for (i, l) in p.oriented_lengths().iter().enumerate() {
                let jump = p.ei() * (st.rail_field(l + 1e-12)[3] - st.rail_field(l - 1e-12)[3]);
                assert!((jump - st.contact_force[i]).abs() < 1e-8 * st.contact_force[i]);
            }
            let integral = common::rail_integral(&st);
            let weight = st.contact_force[0] + st.contact_force[1];
            let err = (layers.static_stiffness() * integral - weight).abs() / weight;
            assert!(err < 1e-9, "{} v={v}: {err:e}", layers.kind());
            // At rest the deflection under a wheel is the Winkler beam's on K(0) (the masses
            // do not act).
            if v == 0.0 {
                let mut w = Params::default();
                w.track.s = layers.static_stiffness();
                w.track.k = 0.0;
                w.v = 0.0;
                let winkler = StaticSolution::new(&w).unwrap();
                for i in 0..2 {
                    let d = (st.rail[i] - winkler.rail[i]).abs() / winkler.rail[i];
                    assert!(d < 1e-12, "{} wheel {i}: {d:e}", layers.kind());
                }
            }
        }
    }
}

/// Every zero in the search region right of the layered track's continuous spectrum, counted
/// by the argument principle; the eight vehicle modes continued from the rigid track.
#[test]
fn the_wagon_on_a_layered_track_has_every_zero_counted() {
    for layers in [Layers::typical_two_layer(), Layers::typical_three_layer()] {
        for v in [0.0, 30.0, 80.0] {
            let s = Spectrum::solve(&on(layers, v)).unwrap();
            assert_eq!(s.count, s.modes.len(), "{} v={v}", layers.kind());
            let vehicle = s
                .modes
                .iter()
                .filter(|m| m.kind == ModeKind::Vehicle)
                .count();
            assert_eq!(vehicle, 8, "{} v={v}", layers.kind());
            assert!(
                s.modes.iter().all(|m| m.w.re > s.cut.re_max),
                "{} v={v}",
                layers.kind()
            );
            assert!(s.critical_velocity > 100.0 && s.critical_velocity.is_finite());
        }
    }
}

/// What does not have the layers says so instead of answering for a Winkler track: the
/// finite element's start from the closed form's rail field alone (the layers' fields are not
/// in it; the layered runs start from the finite element's own static state,
/// tests/fe_layered.rs).
#[test]
fn what_lacks_the_layers_refuses_them_by_name() {
    use trackvehicle_model::InitialOffsets;
    use trackvehicle_reference::fe::{simulate, FeStart, SmoothRail};
    use trackvehicle_reference::FeConfig;
    let p = on(Layers::typical_three_layer(), 30.0);
    let start = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let e = match simulate(&p, &FeConfig::default(), start, &SmoothRail) {
        Ok(_) => panic!("the finite elements started a layered track from a rail field alone"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("layered"), "{e}");
}

/// The stepped model's frequency responses against the exact ones (the Green's function of the
/// layered beam itself), every input to every checked output and the probe, 0.1 Hz to 2 kHz,
/// at 0, 30 and 80 m/s on both typical tracks: the bar of issue 8 (accuracy.rs: within
/// max(1 % abs(H), 0.1 % of its largest abs(H))).
#[test]
fn the_forced_response_on_a_layered_track_meets_the_bar_to_2_khz() {
    use trackvehicle::model::forced::accuracy::{log_grid, worst_error};
    use trackvehicle::model::forced::continuum::FitSettings;
    use trackvehicle::model::forced::ForcedResponse;
    let set = FitSettings::for_band(2000.0);
    for layers in [Layers::typical_two_layer(), Layers::typical_three_layer()] {
        for v in [0.0, 30.0, 80.0] {
            let p = on(layers, v);
            let forced = ForcedResponse::with_settings(&p, 0.0, false, &set).expect("forced");
            let worst =
                worst_error(&p, 0.0, &forced.model, &log_grid(0.1, 2000.0, 400)).expect("exact");
            println!(
                "{} v={v}: {} pairs, {worst}",
                layers.kind(),
                forced.fit.fit.order() / 2
            );
            assert!(worst.ratio < 1.0, "{} v={v}: {worst}", layers.kind());
        }
    }
}

/// Random layered tracks: every layer's stiffness, damping and mass 0.3 to 3 times a typical
/// track's (two or three layers, log-uniform), the wagon's wheelset masses and suspension and
/// the contact stiffness 0.5 to 2 times the defaults, v up to 100 m/s. The static part carries
/// the weight; the spectrum either solves, with the argument-principle count equal to the
/// zeros returned and eight vehicle modes, or is refused because vehicle modes lie behind the
/// continuous spectrum (about a quarter of these sets: a lightly damped layer puts the cut a
/// few 1/s left of the axis, right of the wheelsets' modes; docs/track.md, "What is missing"),
/// never with another error.
mod random {
    use super::*;
    use proptest::prelude::*;

    fn layered() -> impl Strategy<Value = Params> {
        (
            any::<bool>(),
            prop::array::uniform8(0.3f64.ln()..3f64.ln()),
            prop::array::uniform4(0.5f64..2.0),
            0.0f64..100.0,
        )
            .prop_map(|(three, f, vehicle, v)| {
                let l = common::scaled_layers(three, f);
                let mut p = on(l, v);
                let d = Params::default();
                p.vehicle.m1 = d.vehicle.m1 * vehicle[0];
                p.vehicle.m2 = d.vehicle.m1 * vehicle[0];
                p.vehicle.m = d.vehicle.m * vehicle[1];
                p.vehicle.s1 = d.vehicle.s1 * vehicle[2];
                p.vehicle.s2 = d.vehicle.s2 * vehicle[2];
                p.contact.s_h = d.contact.s_h * vehicle[3];
                p
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

        #[test]
        fn a_random_layered_track_solves_or_is_refused_for_modes_behind_its_spectrum(p in layered()) {
            prop_assert!(p.validate_ranges().is_ok());
            match Spectrum::solve(&p) {
                Ok(s) => {
                    prop_assert_eq!(s.count, s.modes.len());
                    prop_assert_eq!(s.vehicle_modes().count(), 8);
                    for m in &s.modes {
                        prop_assert!(s.region.contains(m.w));
                    }
                }
                Err(e) => {
                    let e = e.to_string();
                    prop_assert!(e.contains("of the 8 vehicle modes exist in the search region"), "{}", e);
                }
            }
            let st = StaticSolution::new(&p).map_err(|e| TestCaseError::fail(format!("{e}")))?;
            let weight = (p.vehicle.m + p.vehicle.m1 + p.vehicle.m2) * p.g;
            let total = st.contact_force[0] + st.contact_force[1];
            prop_assert!((total - weight).abs() < 1e-9 * weight);
        }
    }
}

/// Where the spectrum gives up on a layered track (the wheelset modes behind the continuous
/// spectrum: a heavy sleeper and ballast mass at 53 m/s), the diagnosis names the layer value
/// to change and how far: the ballast mass, moved towards the typical track's, solves there
/// (checked by solving), as given it does not.
#[test]
fn a_refusal_on_a_layered_track_names_the_layer_to_change() {
    use trackvehicle_model::diagnosis::remedies;
    use trackvehicle_model::foundation::Subgrade;
    let heavy = Layers {
        sp: 2.8e8,
        kp: 1.2e5,
        ms: 1100.0,
        sb: 4.4e8,
        kb: 2.1e5,
        subgrade: Some(Subgrade {
            mb: 3500.0,
            sg: 3.5e8,
            kg: 1.0e5,
        }),
    };
    let p = on(heavy, 53.0);
    let e = Spectrum::solve(&p).unwrap_err();
    assert!(e.to_string().contains("vehicle modes exist"), "{e}");
    // (A generous budget: the FMU's 400 ms could end the search early on a loaded machine.)
    let found = remedies(&p, std::time::Duration::from_secs(60));
    let mb = found
        .iter()
        .find(|r| r.name == "track.foundation.mb")
        .unwrap_or_else(|| panic!("{found:?}"));
    assert_eq!((mb.given, mb.default), (3500.0, 1771.0));
    assert!(mb.works > mb.default && mb.works < mb.given, "{mb:?}");
    let mut fixed = heavy;
    fixed.subgrade.as_mut().unwrap().mb = mb.works;
    assert!(Spectrum::solve(&on(fixed, 53.0)).is_ok());
}
