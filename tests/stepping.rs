//! Exact stepping: the modal state advanced N times by h equals one evaluation at t = N h.

use trackvehicle::model::{Channel, FreeResponse, InitialOffsets, ModalState, ModelError, Params};

fn response() -> FreeResponse {
    let init = InitialOffsets {
        z1: 0.01,
        z2: 0.005,
        wheelset_z1_dot: 0.1,
        ..Default::default()
    };
    FreeResponse::new(&Params::default(), &init).unwrap()
}

/// Largest relative difference of the modal amplitudes (each against its own size).
/// The largest relative difference of the modal amplitudes, relative to at least 1e-230 (the
/// stepped state sets amplitudes below NEGLIGIBLE_AMPLITUDE = 1e-250 to zero; the amplitudes
/// of a release are of order 1e-3).
fn amplitude_error(a: &ModalState, b: &ModalState) -> f64 {
    a.amplitudes()
        .zip(b.amplitudes())
        .map(|((_, qa), (_, qb))| (qa - qb).norm() / qb.norm().max(1e-230))
        .fold(0.0, f64::max)
}

/// A long run: every amplitude decays through the range where it would become subnormal; the
/// stepped state has none (they are set to zero below 1e-250) and still equals the direct
/// evaluation, and a mode once zero stays zero.
#[test]
fn decayed_amplitudes_become_zero_instead_of_subnormal() {
    use trackvehicle::model::response::NEGLIGIBLE_AMPLITUDE;
    let r = response();
    let mut s = r.state_at(0.0);
    let h = 0.05;
    let mut zeros_before = 0;
    for k in 1..=60_000u32 {
        s.step(h).unwrap();
        let zeros = s
            .amplitudes()
            .filter(|(_, q)| q.re == 0.0 && q.im == 0.0)
            .count();
        assert!(zeros >= zeros_before, "a zero mode came back at step {k}");
        zeros_before = zeros;
        for (_, q) in s.amplitudes() {
            for part in [q.re, q.im] {
                assert!(
                    part == 0.0 || part.is_normal(),
                    "subnormal amplitude {part:e} at step {k}"
                );
                assert!(part == 0.0 || q.re.abs().max(q.im.abs()) >= NEGLIGIBLE_AMPLITUDE);
            }
        }
        if k % 10_000 == 0 {
            let direct = r.state_at(f64::from(k) * h);
            let err = amplitude_error(&s, &direct);
            assert!(err < 1e-11, "{err:e} at t = {} s", f64::from(k) * h);
        }
    }
    assert_eq!(
        zeros_before,
        s.amplitudes().count(),
        "every mode has decayed to zero"
    );
}

#[test]
fn n_steps_equal_one_evaluation_up_to_a_million_steps() {
    let r = response();
    for (n, h) in [
        (1_000_000u64, 1e-6),
        (100_000, 1e-5),
        (10_000, 1e-3),
        (1_000, 2.5e-4),
        (10, 0.1),
    ] {
        let mut s = r.state_at(0.0);
        for _ in 0..n {
            s.step(h).unwrap();
        }
        let t = n as f64 * h;
        let direct = r.state_at(t);
        // Direct evaluation itself carries |w t| eps (3e-14 at t = 1 s for the 47 Hz modes);
        // stepping adds a random walk of sqrt(N) eps (1e-13 at N = 1e6).
        let err = amplitude_error(&s, &direct);
        assert!(err < 1e-12, "N={n} h={h}: {err:e}");
        assert!(
            (s.time() - t).abs() <= 1e-15 * t,
            "time {} vs {t}",
            s.time()
        );
        // Every output, relative to its dynamic range (max |value - static| over the run).
        let (a, b) = (r.outputs(&s), r.outputs(&direct));
        for c in Channel::ALL {
            let scale = b.get(c).abs().max(1e-3);
            assert!(
                (a.get(c) - b.get(c)).abs() < 1e-12 * scale,
                "{} N={n}",
                c.name()
            );
        }
    }
}

#[test]
fn variable_steps_compose_exactly() {
    let r = response();
    let mut s = r.state_at(0.0);
    // A deterministic irregular sequence of steps (a linear congruential generator).
    let mut x: u64 = 12345;
    let mut t = 0.0f64;
    let mut comp = 0.0f64;
    for _ in 0..200_000 {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let h = 1e-6 + 9e-6 * ((x >> 11) as f64 / (1u64 << 53) as f64);
        s.step(h).unwrap();
        // Kahan sum of the steps, the exact time to well below 1e-16 relative.
        let y = h - comp;
        let tt = t + y;
        comp = (tt - t) - y;
        t = tt;
    }
    let err = amplitude_error(&s, &r.state_at(t));
    assert!(err < 1e-12, "{err:e}");
    assert!((s.time() - t).abs() <= 2e-16 * t);
}

#[test]
fn step_rejects_non_positive_or_non_finite_h() {
    let r = response();
    let mut s = r.state_at(0.0);
    let before = s;
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(s.step(h), Err(ModelError::InvalidStep { .. })));
        assert_eq!(s, before, "a refused step leaves the state as it was");
    }
}

#[test]
fn steps_that_differ_in_the_last_bits_stay_exact() {
    // A master that forms h = t_{n+1} - t_n with t_n = n dt: h changes in its last bits from
    // step to step; the factors are corrected from the last full one by a short series.
    let r = response();
    let mut s = r.state_at(0.0);
    let dt = 1e-3;
    let n = 20_000u64;
    let mut distinct = std::collections::BTreeSet::new();
    for k in 0..n {
        let h = (k + 1) as f64 * dt - k as f64 * dt;
        distinct.insert(h.to_bits());
        s.step(h).unwrap();
    }
    assert!(
        distinct.len() > 2,
        "the step sizes should vary in their last bits"
    );
    let t = n as f64 * dt;
    let err = amplitude_error(&s, &r.state_at(t));
    // Same bound as for constant steps (direct evaluation's own |w t| eps at t = 20 s ~ 1e-12).
    assert!(err < 2e-12, "{err:e}");
}
