//! TrackIrregularity through its FmuModel interface: the outputs are the profile under each
//! contact point, the rates follow the rules of the module docs, output derivatives agree with
//! differences in time, bad parameters are refused by name, and FMU states round-trip.

use super::*;
use trackvehicle_fmi2::fmu::LOG_ALL;

struct Quiet;
impl LogSink for Quiet {
    fn is_on(&self, category: usize) -> bool {
        category < LOG_ALL
    }
    fn log(&self, _warning: bool, _category: usize, _message: &str) {}
}

fn row(name: &str) -> Access {
    let t = TrackIrregularity::default().table();
    let (ty, vr) = t.lookup(name).unwrap();
    *t.access(ty, vr).unwrap()
}

fn get(m: &mut TrackIrregularity, names: &[&str]) -> Vec<f64> {
    let rows: Vec<Access> = names.iter().map(|n| row(n)).collect();
    let mut out = vec![0.0; rows.len()];
    m.get_real(FmiState::StepComplete, &rows, &mut out).unwrap();
    out
}

fn set(m: &mut TrackIrregularity, name: &str, x: f64) {
    m.set(&row(name), Value::Real(x));
}

/// A sinusoid of 10 m wavelength (r' is non-zero almost everywhere), initialised, and its
/// profile.
fn sinusoid() -> (TrackIrregularity, Profile) {
    let mut m = TrackIrregularity::default();
    m.set(&row("profile.kind"), Value::Integer(3));
    set(&mut m, "sinusoid.wavelength", 10.0);
    m.exit_initialization(&Quiet).unwrap();
    let p = m.params.profile().unwrap();
    (m, p)
}

#[test]
fn each_output_is_the_profile_under_its_own_contact_point() {
    let mut m = TrackIrregularity::default();
    m.exit_initialization(&Quiet).unwrap();
    // The default cosine dip: depth 1 mm over [20, 25] m, deepest at 22.5 m.
    set(&mut m, "contact1.x", 22.5);
    set(&mut m, "contact2.x", 13.5);
    let r = get(&mut m, &["irregularity1.r", "irregularity2.r"]);
    assert_eq!(r, [1e-3, 0.0]);
    set(&mut m, "contact2.x", 21.25);
    let r2 = get(&mut m, &["irregularity2.r"])[0];
    assert!(
        (r2 - 0.5e-3).abs() < 1e-18,
        "a quarter into the dip: half its depth, {r2}"
    );
}

#[test]
fn without_input_derivatives_the_rate_is_the_difference_over_the_last_step() {
    let (v, h) = (30.0, 1e-3);
    // Inputs set before each step (fmpy's order): after the step the rate is the difference
    // between the last two values set, (x_k - x_{k-1}) / h = v; before any second value, 0.
    let (mut m, p) = sinusoid();
    for k in 0..20 {
        let x = v * h * k as f64;
        set(&mut m, "contact1.x", x);
        m.do_step(h, &Quiet).unwrap();
        let r_dot = get(&mut m, &["irregularity1.r_dot"])[0];
        let expected = if k == 0 { 0.0 } else { p.jet(x)[1] * v };
        assert!(
            (r_dot - expected).abs() < 1e-9 * (p.jet(x)[1] * v).abs().max(1e-9),
            "{k}"
        );
    }
    // Inputs set after each step (a Gauss-Seidel master): the same difference, ending now.
    let (mut m, p) = sinusoid();
    set(&mut m, "contact1.x", 0.0);
    for k in 1..20 {
        m.do_step(h, &Quiet).unwrap();
        let x = v * h * k as f64;
        set(&mut m, "contact1.x", x);
        let r_dot = get(&mut m, &["irregularity1.r_dot"])[0];
        assert!(
            (r_dot - p.jet(x)[1] * v).abs() < 1e-9 * (p.jet(x)[1] * v).abs(),
            "{k}"
        );
    }
}

#[test]
fn input_derivatives_give_the_rate_and_extrapolate_the_input_over_the_step() {
    let (mut m, p) = sinusoid();
    let (x0, v, a, h) = (3.0, 30.0, -2.0, 2e-3);
    set(&mut m, "contact1.x", x0);
    let rows = [row("contact1.x"), row("contact1.x")];
    m.set_input_derivatives(&rows, &[1, 2], &[v, a]).unwrap();
    let r_dot = get(&mut m, &["irregularity1.r_dot"])[0];
    assert_eq!(r_dot, p.jet(x0)[1] * v);
    m.do_step(h, &Quiet).unwrap();
    // x + x' h + x'' h^2 / 2 and x' + x'' h at the end of the step.
    let x1 = x0 + v * h + 0.5 * a * h * h;
    let got = get(
        &mut m,
        &["contact1.x", "irregularity1.r", "irregularity1.r_dot"],
    );
    assert_eq!(got[0], x1);
    assert_eq!(got[1], p.jet(x1)[0]);
    assert!((got[2] - p.jet(x1)[1] * (v + a * h)).abs() < 1e-15);
    // Orders other than 1 and 2 are refused, naming what is allowed.
    let e = m
        .set_input_derivatives(&rows[..1], &[3], &[1.0])
        .unwrap_err();
    assert!(e.to_string().contains("order 3") && e.to_string().contains("1 or 2"));
}

#[test]
fn output_derivatives_equal_differences_in_time() {
    // Along x(t) = x0 + v t + a t^2 / 2 the derivatives of r(x(t)) and of r_dot, against
    // central differences in t with dt = 1e-5 s: truncation dt^2 / 6 |d^3/dt^3| ~ 1e-10
    // relative for 10 m waves at 30 m/s (w = 19 rad/s): 1e-7 bounds it with rounding.
    let (mut m, p) = sinusoid();
    let (x0, v, a) = (1.7, 30.0, 3.0);
    set(&mut m, "contact1.x", x0);
    let c = row("contact1.x");
    m.set_input_derivatives(&[c, c], &[1, 2], &[v, a]).unwrap();
    let rows = [
        row("irregularity1.r"),
        row("irregularity1.r"),
        row("irregularity1.r_dot"),
        row("irregularity1.r_dot"),
    ];
    let mut out = [0.0; 4];
    m.get_output_derivatives(FmiState::StepComplete, &rows, &[1, 2, 1, 2], &mut out)
        .unwrap();
    let x = |t: f64| x0 + v * t + 0.5 * a * t * t;
    let r = |t: f64| p.jet(x(t))[0];
    let r_dot = |t: f64| p.jet(x(t))[1] * (v + a * t);
    let dt = 1e-5;
    let d1 = |f: &dyn Fn(f64) -> f64| (f(dt) - f(-dt)) / (2.0 * dt);
    let d2 = |f: &dyn Fn(f64) -> f64| (f(dt) - 2.0 * f(0.0) + f(-dt)) / (dt * dt);
    let expected = [d1(&r), d2(&r), d1(&r_dot), d2(&r_dot)];
    let scale = [1e-3 * 19.0, 1e-3 * 361.0, 1e-3 * 361.0, 1e-3 * 6859.0];
    for k in 0..4 {
        // The second difference loses more to rounding: eps |f| / dt^2 = 2e-9 of its scale.
        let tol = if k % 2 == 1 { 1e-5 } else { 1e-7 };
        assert!(
            (out[k] - expected[k]).abs() < tol * scale[k],
            "{k}: {} vs {}",
            out[k],
            expected[k]
        );
    }
}

#[test]
fn invalid_parameters_are_refused_naming_them_and_what_is_allowed() {
    /// (parameter, bad value, another parameter it needs, what the message says is allowed)
    type Case = (
        &'static str,
        Value,
        Option<(&'static str, Value)>,
        &'static str,
    );
    let cases: [Case; 5] = [
        ("profile.kind", Value::Integer(9), None, "0 (none)"),
        ("profile.length", Value::Real(0.0), None, "> 0"),
        (
            "random.spectrum",
            Value::Integer(0),
            Some(("profile.kind", Value::Integer(4))),
            "FRA class",
        ),
        (
            "random.lambda_max",
            Value::Real(0.5),
            Some(("profile.kind", Value::Integer(4))),
            "random.lambda_min",
        ),
        (
            "random.harmonics",
            Value::Integer(0),
            Some(("profile.kind", Value::Integer(4))),
            "1 to 100000",
        ),
    ];
    for (name, value, also, allowed) in cases {
        let mut m = TrackIrregularity::default();
        if let Some((n, v)) = also {
            m.set(&row(n), v);
        }
        m.set(&row(name), value);
        let e = m.exit_initialization(&Quiet).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(allowed), "{name}: {e}");
    }
}

#[test]
fn a_saved_state_round_trips_through_its_bytes_and_continues_identically() {
    let (mut a, _) = sinusoid();
    let c = row("contact1.x");
    for k in 0..5 {
        set(&mut a, "contact1.x", 0.03 * k as f64);
        if k == 3 {
            a.set_input_derivatives(&[c], &[1], &[31.0]).unwrap();
        }
        a.do_step(1e-3, &Quiet).unwrap();
    }
    let saved = a.save(FmiState::StepComplete);
    let bytes = postcard::to_allocvec(&saved).unwrap();
    let back: (Clock, [Contact; 2]) = postcard::from_bytes(&bytes).unwrap();
    TrackIrregularity::check_saved(FmiState::StepComplete, &back).unwrap();
    assert_eq!(back, saved);
    let (mut b, _) = sinusoid();
    b.restore(FmiState::StepComplete, &back).unwrap();
    let names = [
        "irregularity1.r",
        "irregularity1.r_dot",
        "irregularity2.r_dot",
    ];
    for _ in 0..3 {
        a.do_step(1e-3, &Quiet).unwrap();
        b.do_step(1e-3, &Quiet).unwrap();
        assert_eq!(get(&mut a, &names), get(&mut b, &names));
    }
    assert_eq!(a.elapsed().to_bits(), b.elapsed().to_bits());
    // Truncated bytes are refused.
    let short = postcard::from_bytes::<(Clock, [Contact; 2])>(&bytes[..bytes.len() - 1]);
    assert!(short.is_err());
    // So is an earlier position that is not earlier, or one dated after the state's time.
    let mut bad = saved;
    bad.1[0].before = Some((bad.1[0].at, 0.0));
    let e = TrackIrregularity::check_saved(FmiState::StepComplete, &bad).unwrap_err();
    assert!(e.contains("not earlier"), "{e}");
    let mut late = saved;
    late.1[1].at = late.0.elapsed() + 1.0;
    let e = TrackIrregularity::check_saved(FmiState::StepComplete, &late).unwrap_err();
    assert!(e.contains("dated after"), "{e}");
}

/// Finite but absurd values are refused by name with their range (before: depth = 1e300 over
/// length = 1e-300 was accepted and its rates were Inf after fmi2OK).
#[test]
fn values_beyond_the_ranges_are_refused_with_the_range() {
    let m = TrackIrregularity::default();
    for (name, x) in [
        ("profile.depth", 1e300),
        ("profile.length", 1e-300),
        ("sinusoid.wavelength", 0.0),
        ("random.scale", 1e300),
        ("profile.x0", -1e300),
    ] {
        let e = m.check(&row(name), Value::Real(x)).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(" to "), "{e}");
    }
    let e = m
        .check(&row("contact1.x"), Value::Real(1e300))
        .unwrap_err()
        .to_string();
    assert!(e.contains("contact1.x = 1e300"), "{e}");
    let mut m = TrackIrregularity::default();
    let e = m
        .set_input_derivatives(&[row("contact1.x")], &[1], &[1e300])
        .unwrap_err()
        .to_string();
    assert!(e.contains("1e4 [m/s]"), "{e}");
}

/// Every profile kind at the corners of its parameters' ranges, read at the ends of the
/// positions' range with the rates at their limits: r and its time derivatives up to the
/// third are finite, so no output is NaN or Inf after fmi2OK.
#[test]
fn profiles_are_finite_at_the_corners_of_the_ranges() {
    let ends = |name: &str| {
        let (lo, hi) = Params::range(name);
        [lo, hi]
    };
    let mut sets = Vec::new();
    for kind in [1, 2] {
        for length in ends("profile.length") {
            for depth in ends("profile.depth") {
                for x0 in ends("profile.x0") {
                    sets.push(Params {
                        kind,
                        x0,
                        length,
                        depth,
                        ..Params::default()
                    });
                }
            }
        }
    }
    for wavelength in ends("sinusoid.wavelength") {
        for amplitude in ends("sinusoid.amplitude") {
            sets.push(Params {
                kind: 3,
                wavelength,
                amplitude,
                ..Params::default()
            });
        }
    }
    let [lmin, lmax] = ends("random.lambda_min");
    for spectrum in 1..=8 {
        for (lambda_min, lambda_max) in [(lmin, lmax), (lmin, ends("random.lambda_max")[1])] {
            sets.push(Params {
                kind: 4,
                spectrum,
                lambda_min,
                lambda_max,
                scale: ends("random.scale")[1],
                ..Params::default()
            });
        }
    }
    let limit = POSITION_LIMIT;
    for p in sets {
        let profile = p.profile().expect("in the ranges");
        for x in [-limit, p.x0, p.x0 + 0.25 * p.length, 0.0, limit] {
            for v in [RATE_LIMITS[0], -RATE_LIMITS[0]] {
                for acc in [RATE_LIMITS[1], -RATE_LIMITS[1]] {
                    let j = profile.jet_toward(x, v);
                    let rates = [
                        j[0],
                        j[1] * v,
                        j[2] * v * v + j[1] * acc,
                        j[3] * v * v * v + 3.0 * j[2] * v * acc,
                    ];
                    assert!(
                        rates.iter().all(|r| r.is_finite()),
                        "{p:?} x = {x}: {rates:?}"
                    );
                }
            }
        }
    }
}
