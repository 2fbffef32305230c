//! Bogie vehicles over random parameter sets (seeded, shrinking on failure): every zero of the
//! search region found with the argument principle's count equal to the zeros returned, and
//! the forced response formed. The sets: every mass and pitch inertia of the configuration 0.5
//! to 2 times its value, every stiffness and damping (suspensions, contact) 0.3 to 3 times, each
//! held to the configuration's own range; the track's rho, A, I 0.5 to 2 times and E, s, k 0.3
//! to 3 times the defaults; v up to 0.9 v_cr (the ranges of tests/forced_property.rs). Found by
//! the exported FMU's dependency test: the freight wagon with track.I 1 % above the default lost
//! 8 of its 20 zeros (a Newton iteration cycling at the determinant's rounding).

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::forced::continuum::FitSettings;
use trackvehicle::model::train::{Train, TrainForced};
use trackvehicle::model::Params;

fn config(name: &str) -> TrainConfig {
    let path = format!("{}/configs/{name}.json", env!("CARGO_MANIFEST_DIR"));
    TrainConfig::from_json(&std::fs::read_to_string(&path).expect("a shipped configuration"))
        .expect("valid")
}

/// Factors (log-uniform in [lo, hi]) for `n` numbers.
fn factors(n: usize, lo: f64, hi: f64) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec((lo.ln()..hi.ln()).prop_map(f64::exp), n)
}

/// A configuration's numbers and the track scaled by the factors; v a fraction of v_cr.
fn scaled(
    c: &TrainConfig,
    masses: &[f64],
    elastic: &[f64],
    track: &[f64],
    v: f64,
) -> (TrainConfig, Params) {
    let mut c = c.clone();
    let (mut im, mut ie) = (0, 0);
    for f in c.fields() {
        let factor = match f.unit {
            "kg" | "kg.m2" => {
                im += 1;
                masses[im - 1]
            }
            "N/m" | "N.s/m" => {
                ie += 1;
                elastic[ie - 1]
            }
            _ => continue,
        };
        let x = f.field.get(&c) * factor;
        let x = match f.range {
            Some((lo, hi)) => x.clamp(lo, hi),
            None => x,
        };
        f.field.set(&mut c, x);
    }
    let d = Params::default();
    let mut p = d;
    p.track.rho = d.track.rho * track[0];
    p.track.area = d.track.area * track[1];
    p.track.inertia = d.track.inertia * track[2];
    p.track.young = d.track.young * track[3];
    p.track.s = d.track.s * track[4];
    p.track.k = d.track.k * track[5];
    p.v = v * p.critical_velocity();
    (c, p)
}

fn counts(c: &TrainConfig) -> (usize, usize) {
    let f = c.fields();
    let masses = f
        .iter()
        .filter(|x| matches!(x.unit, "kg" | "kg.m2"))
        .count();
    let elastic = f
        .iter()
        .filter(|x| matches!(x.unit, "N/m" | "N.s/m"))
        .count();
    (masses, elastic)
}

fn sets(name: &'static str) -> impl Strategy<Value = (TrainConfig, Params)> {
    let c = config(name);
    let (nm, ne) = counts(&c);
    (
        factors(nm, 0.5, 2.0),
        factors(ne, 0.3, 3.0),
        (factors(3, 0.5, 2.0), factors(3, 0.3, 3.0)),
        0.0f64..0.9,
    )
        .prop_map(move |(m, e, (t1, t2), v)| {
            let track: Vec<f64> = t1.into_iter().chain(t2).collect();
            scaled(&c, &m, &e, &track, v)
        })
}

fn runner(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(20261221),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// The spectrum: solved, the count equal to the zeros returned, each in the region.
fn solves(c: &TrainConfig, p: &Params) -> Result<(), TestCaseError> {
    c.validate()
        .map_err(|e| TestCaseError::reject(format!("outside the configuration's rules: {e}")))?;
    let train = Train::new(c);
    let s = train
        .spectrum(p)
        .map_err(|e| TestCaseError::fail(format!("{e}\n{p:?}")))?;
    prop_assert_eq!(s.count, s.modes.len());
    for m in &s.modes {
        prop_assert!(s.region.contains(m.w), "{} outside the region", m.w);
    }
    Ok(())
}

proptest! {
    #![proptest_config(runner(150))]

    #[test]
    fn every_zero_of_the_coach_is_found_over_random_sets((c, p) in sets("coach")) {
        solves(&c, &p)?;
    }

    #[test]
    fn every_zero_of_the_freight_wagon_is_found_over_random_sets((c, p) in sets("freight")) {
        solves(&c, &p)?;
    }
}

proptest! {
    #![proptest_config(runner(12))]

    /// The forced response forms (meeting its bar against the exact transfers, which
    /// `TrainForced::new` checks) for random sets of both bogie vehicles.
    #[test]
    fn the_forced_response_forms_over_random_sets(
        (c, p) in prop_oneof![sets("coach"), sets("freight")]
    ) {
        let train = Train::new(&c);
        let growing = train
            .spectrum(&p)
            .map_err(|e| TestCaseError::fail(e.to_string()))?
            .modes
            .iter()
            .any(|m| m.w.re > 0.0);
        let f = TrainForced::new(&train, &p, growing, &FitSettings::default())
            .map_err(|e| TestCaseError::fail(format!("{e}\n{p:?}")))?;
        prop_assert!(f.check_ratio <= 0.5);
    }
}

/// Two coaches (the first two of configs/train4.json, `gap` metres further apart), every
/// number of each scaled by its own factor, up to `v_max` of v_cr: two different parts,
/// solved from their own spectra (train/coupled.rs); with `track`, the track scaled as well
/// (the ranges of the single vehicles' sets).
fn pairs(track: bool, v_max: f64) -> impl Strategy<Value = (TrainConfig, Params)> {
    let c = config("train4");
    let mut two = c.clone();
    two.vehicles.truncate(2);
    let (nm, ne) = counts(&two);
    let (lo, hi): (f64, f64) = if track {
        (0.3, 3.0)
    } else {
        (1.0, 1.0 + 1e-12)
    };
    (
        factors(nm, 0.5, 2.0),
        factors(ne, 0.3, 3.0),
        (factors(3, lo.max(0.5), hi.min(2.0)), factors(3, lo, hi)),
        0.0f64..v_max,
        0.0f64..30.0,
    )
        .prop_map(move |(m, e, (t1, t2), v, gap)| {
            let track: Vec<f64> = t1.into_iter().chain(t2).collect();
            let mut two = two.clone();
            two.vehicles[1].position -= gap;
            scaled(&two, &m, &e, &track, v)
        })
}

/// Trains of two different coaches: every zero found and counted, none taken twice (a
/// zero listed k times has k singular values of the characteristic matrix at rounding),
/// and the vehicle modes those of the two coaches.
fn pair_solves(c: &TrainConfig, p: &Params) -> Result<(), TestCaseError> {
    solves(c, p)?;
    let train = Train::new(c);
    let s = train
        .spectrum(p)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    for m in s.modes.iter().filter(|m| m.w.im >= 0.0) {
        let k = s
            .modes
            .iter()
            .filter(|o| (o.w - m.w).norm() <= 1e-9 * m.w.norm())
            .count();
        let a = train
            .characteristic_matrix(p, m.w)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let mut sv: Vec<f64> = a.singular_values().iter().copied().collect();
        sv.sort_by(f64::total_cmp);
        let kth = sv[k - 1] / sv[sv.len() - 1];
        prop_assert!(
            kth < 1e-11,
            "{} listed {} times: singular value {} is {:e}",
            m.w,
            k,
            k,
            kth
        );
    }
    if s.from_vehicles {
        let vehicle = s
            .modes
            .iter()
            .filter(|m| m.kind == trackvehicle::model::ModeKind::Vehicle)
            .count();
        prop_assert_eq!(vehicle, 2 * train.dofs.len());
    }
    Ok(())
}

proptest! {
    #![proptest_config(runner(24))]

    #[test]
    fn every_zero_of_two_different_coaches_is_found_once((c, p) in pairs(false, 0.5)) {
        pair_solves(&c, &p)?;
    }

    /// With the track scaled as well and up to 0.9 v_cr. Found failing before the count's
    /// refinement for a search that finds nothing (spectrum.rs): the shrunk set (rho 1.33,
    /// A 1.8, s 0.45, k 2.3 times the defaults, 106 m/s) had 166 zeros by the count at its
    /// coarsest sampling and 158 found; every finer sampling counts 158.
    #[test]
    fn every_zero_of_two_different_coaches_on_any_track_is_found_once(
        (c, p) in pairs(true, 0.9)
    ) {
        pair_solves(&c, &p)?;
    }
}

/// The set that lost 8 of the freight wagon's 20 zeros.
#[test]
fn the_freight_wagon_with_track_i_one_percent_up_keeps_every_zero() {
    let c = config("freight");
    let mut p = Params::default();
    p.track.inertia *= 1.01;
    let s = Train::new(&c).spectrum(&p).expect("solved");
    assert_eq!(s.count, 20);
    assert_eq!(s.modes.len(), 20);
}
