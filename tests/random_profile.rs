//! The built-in random profile (`geometry.random.*`, crates/model/src/geometry.rs): the
//! TrackIrregularity companion's harmonics of the German and FRA spectra, faded in and out,
//! held as cubic Hermite pieces; refused by name where invalid; independent of the
//! communication step in TrackVehicle.fmu.

mod common;

use common::c_api::{callbacks, get, with};
use trackvehicle::exports::*;
use trackvehicle::model::geometry::{
    Features, Profile, RandomProfile, PIECES_PER_SHORTEST, RANDOM_HARMONICS,
};
use trackvehicle_fmi2::c_api::bindings::fmi2Status_fmi2OK as OK;
use trackvehicle_spectra::{synthesize, Spectrum};

fn settings(code: f64, seed: f64) -> RandomProfile {
    RandomProfile {
        spectrum: code,
        seed,
        start: 20.0,
        end: 1020.0,
        lambda_min: 1.0,
        lambda_max: 120.0,
    }
}

/// Away from the fades the profile is the sum of the companion's harmonics for the same seed
/// (evaluated here directly, A cos(Omega x + phi)): between the breakpoints within the cubic
/// Hermite pieces' error bound h^4 / 384 sum A_n Omega_n^4 (measured 7e-7 of the profile's
/// standard deviation, a sixteenth of the bound), at the breakpoints to 1e-9 of the standard
/// deviation (the rotation's rounding: measured 5e-14); zero at both ends, continuous with its
/// slope. Every spectrum, three seeds.
#[test]
fn the_profile_is_the_companions_harmonics_faded_in_and_out() {
    for code in 1..=8 {
        for seed in [1u32, 42, 2_000_000_000] {
            let r = settings(code as f64, seed as f64);
            let clock = std::time::Instant::now();
            let profile = Profile::random("geometry.random", &r).unwrap();
            let built = clock.elapsed().as_secs_f64();
            let spectrum = Spectrum::from_code(code).unwrap();
            let harmonics = synthesize(spectrum, 1.0, 120.0, RANDOM_HARMONICS, 1.0, seed as u64);
            let exact = |x: f64| -> f64 {
                harmonics
                    .iter()
                    .map(|h| h.amplitude * (h.omega * x + h.phase).cos())
                    .sum()
            };
            let sigma = harmonics
                .iter()
                .map(|h| h.amplitude * h.amplitude / 2.0)
                .sum::<f64>()
                .sqrt();
            let pieces = profile.pieces();
            let h = pieces[0].x1 - pieces[0].x0;
            let hermite: f64 = harmonics
                .iter()
                .map(|c| c.amplitude * (c.omega * h).powi(4) / 384.0)
                .sum();
            assert_eq!(pieces.len(), 1000 * PIECES_PER_SHORTEST);
            // The fade is a quarter of lambda_max: 30 m at each end.
            let (mut at_nodes, mut between) = (0.0f64, 0.0f64);
            for (k, piece) in pieces.iter().enumerate().step_by(37) {
                if piece.x0 < 50.0 + 1e-9 || piece.x1 > 990.0 {
                    continue;
                }
                at_nodes = at_nodes.max((profile.value(piece.x0)[0] - exact(piece.x0)).abs());
                let mid = piece.x0 + (0.3 + 0.4 * (k % 2) as f64) * (piece.x1 - piece.x0);
                between = between.max((profile.value(mid)[0] - exact(mid)).abs());
            }
            if seed == 1 {
                println!(
                    "spectrum {code}: sigma {sigma:.3e} m; |r - harmonics| {:.1e} sigma at nodes, {:.1e} between (bound {:.1e}); built in {:.1} ms",
                    at_nodes / sigma,
                    between / sigma,
                    hermite / sigma,
                    1e3 * built
                );
            }
            // The cubic Hermite interpolant's error bound, h^4 / 384 max |r^(4)|, harmonic by
            // harmonic (h the pieces' length).
            assert!(at_nodes < 1e-9 * sigma, "{code} {seed}: {at_nodes}");
            assert!(between <= hermite, "{code} {seed}: {between} > {hermite}");
            // Zero at the ends, and value and slope continuous at every breakpoint.
            assert_eq!(profile.value(20.0)[0], 0.0);
            assert!(profile.value(1020.0 - 1e-12)[0].abs() < 1e-12 * sigma);
            for w in pieces.windows(2).step_by(101) {
                let (a, b) = (&w[0], &w[1]);
                let h = a.x1 - a.x0;
                let end = [
                    a.c[0] + h * (a.c[1] + h * (a.c[2] + h * a.c[3])),
                    a.c[1] + h * (2.0 * a.c[2] + 3.0 * h * a.c[3]),
                ];
                assert!((end[0] - b.c[0]).abs() < 1e-12 * sigma);
                assert!((end[1] - b.c[1]).abs() < 1e-9 * sigma);
            }
        }
    }
}

/// The profile's variance over the stretch inside the fades is the band's (the harmonics
/// sample it; a kilometre of a 120 m longest wave holds few of the longest waves, so the sample
/// variance spreads: within 35 % for every spectrum and seed, on average over 8 seeds within
/// 12 %).
#[test]
fn the_profile_carries_the_spectrums_variance() {
    for code in [1, 6, 7, 8] {
        let spectrum = Spectrum::from_code(code).unwrap();
        let band = spectrum.band_variance(std::f64::consts::TAU / 120.0, std::f64::consts::TAU);
        let mut mean = 0.0;
        for seed in 1..=8 {
            let profile =
                Profile::random("geometry.random", &settings(code as f64, seed as f64)).unwrap();
            let (mut sum, mut n) = (0.0, 0);
            let mut x = 50.0;
            while x < 990.0 {
                sum += profile.value(x)[0].powi(2);
                n += 1;
                x += 0.05;
            }
            let var = sum / n as f64;
            assert!(
                (var / band - 1.0).abs() < 0.35,
                "{code} {seed}: {var} {band}"
            );
            mean += var / 8.0;
        }
        println!(
            "spectrum {code}: variance over 8 seeds / band variance {:.3}",
            mean / band
        );
        assert!((mean / band - 1.0).abs() < 0.12, "{code}: {mean} {band}");
    }
}

/// What is not a random profile is refused naming its parameter; without a spectrum there is
/// none.
#[test]
fn an_invalid_random_profile_is_refused_by_name() {
    let bad = |f: &dyn Fn(&mut RandomProfile)| {
        let mut r = settings(7.0, 1.0);
        f(&mut r);
        Profile::random("geometry.random", &r).unwrap_err().what
    };
    assert!(bad(&|r| r.spectrum = 9.0).contains("geometry.random.spectrum = 9"));
    assert!(bad(&|r| r.spectrum = 2.5).contains("geometry.random.spectrum"));
    assert!(bad(&|r| r.seed = 1.5).contains("geometry.random.seed"));
    assert!(bad(&|r| r.end = 10.0).contains("geometry.random.end"));
    assert!(bad(&|r| r.lambda_max = 0.5).contains("geometry.random.lambda_max"));
    assert!(bad(&|r| r.end = 2e4).contains("at most 10000"));
    let mut f = Features {
        random_spectrum: 3.0,
        ..Default::default()
    };
    assert!(!f.is_flat() && f.profile().is_ok());
    f.random_spectrum = 12.0;
    let e = f.profile().unwrap_err().to_string();
    assert!(e.contains("geometry.random.spectrum"), "{e}");
    assert!(Features::default().is_flat());
}

/// TrackVehicle.fmu over 100 m of the German high-disturbance profile (seed 7) at 30 m/s for
/// 1 s: the contact forces at 1 ms communication steps equal those at 0.1 ms at every
/// millisecond to 1e-6 of their swing (the FMU steps through every breakpoint a wheel crosses); the profile moves
/// them by kilonewtons.
#[test]
fn the_fmu_rolls_over_a_random_profile_whatever_the_step() {
    let cb = callbacks();
    let set = [
        ("geometry.random.spectrum", 8.0),
        ("geometry.random.seed", 7.0),
        // Ahead of the wheels at the release (a profile under a wheel at t = 0 is an
        // irregularity present from the start, against the vehicle's flat-track equilibrium).
        ("geometry.random.start", 10.0),
        ("geometry.random.end", 110.0),
    ];
    let run = |per_ms: usize| -> Vec<f64> {
        let c = with(&cb, &set).expect("valid");
        let h = 1e-3 / per_ms as f64;
        let mut out = Vec::new();
        for n in 0..1000 * per_ms {
            // SAFETY: a live instance.
            let status = unsafe { fmi2DoStep(c, n as f64 * h, h, 1) };
            assert_eq!(
                status,
                OK,
                "step {n} at h = {h}: contact1.F = {}",
                get(c, "contact1.F")
            );
            if (n + 1) % per_ms == 0 {
                out.push(get(c, "contact1.F"));
            }
        }
        // SAFETY: a live instance, freed once.
        unsafe { fmi2FreeInstance(c) };
        out
    };
    let (coarse, fine) = (run(1), run(10));
    let (lo, hi) = coarse
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let worst = coarse
        .iter()
        .zip(&fine)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "contact1.F {lo:.0} to {hi:.0} N; 1 ms against 0.1 ms: {worst:.2e} N ({:.1e} of the swing)",
        worst / (hi - lo)
    );
    assert!(hi - lo > 1e3, "{lo} {hi}");
    assert!(worst < 1e-6 * (hi - lo), "{worst}");
}
