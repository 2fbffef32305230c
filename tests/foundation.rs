//! The layered foundations' Green's function and critical velocity against checks that share
//! no code with them: Hetenyi's closed form with the layered dynamic stiffness at v = 0, the
//! Fourier integral of Q / N by quadrature at speed, the jump conditions, and the free waves of
//! the undamped chain (issue 11, part 1).

mod common;

use num_complex::Complex64 as C64;
use trackvehicle_model::foundation::{polynomial_roots, LayeredBeam, Layers, Subgrade};
use trackvehicle_model::Params;

fn beam(layers: Layers, v: f64) -> LayeredBeam {
    let p = Params::default();
    LayeredBeam::new(p.ei(), p.rho_a(), v, layers)
}

fn layer_sets() -> Vec<Layers> {
    let mut soft = Layers::typical_two_layer();
    soft.sp = 1.5e8;
    soft.kp = 5e3;
    let mut light = Layers::typical_three_layer();
    light.kb = 2e3;
    light.subgrade = Some(Subgrade {
        mb: 900.0,
        sg: 4e7,
        kg: 2e4,
    });
    vec![
        Layers::typical_two_layer(),
        Layers::typical_three_layer(),
        soft,
        light,
    ]
}

/// At v = 0 the rail is a Winkler beam with the complex stiffness k = K(w) + rho A w^2:
/// B(eta) = e^{-beta |eta|} (cos beta eta + sin beta |eta|) / (8 E I beta^3), beta^4 = k / (4 E I).
#[test]
fn at_rest_the_green_function_is_hetenyis_with_the_layered_stiffness() {
    let p = Params::default();
    let mut worst = 0.0f64;
    for layers in layer_sets() {
        let b = beam(layers, 0.0);
        for w in [
            C64::new(0.0, 0.0),
            C64::new(-20.0, 300.0),
            C64::new(-5.0, 1200.0),
            C64::new(40.0, -3000.0),
            C64::new(-100.0, 12000.0),
        ] {
            let k = layers.dynamic_stiffness(w) + p.rho_a() * w * w;
            let beta = (k / (4.0 * p.ei())).powf(0.25);
            let f = b.factor(w).unwrap();
            for eta in [-7.0, -2.0, -0.3, 0.0, 0.3, 2.0, 7.0f64] {
                let x = beta * eta.abs();
                let exact = (-x).exp() * (x.cos() + x.sin()) / (8.0 * p.ei() * beta.powi(3));
                let scale = 1.0 / (8.0 * p.ei() * beta.norm().powi(3));
                let err = (f.green_value(eta) - exact).norm() / scale;
                worst = worst.max(err);
                assert!(err < 1e-12, "{layers:?} w={w} eta={eta}: {err:e}");
            }
        }
    }
    eprintln!("worst relative difference from the closed form at v = 0: {worst:.1e}");
}

/// B(eta, w) = (1 / 2 pi) int Q(i kappa) / N(i kappa) e^{i kappa eta} d kappa: 4-point
/// Gauss-Legendre panels, fine near kappa = 0 where the rail's and the foundation's poles lie
/// close to the real axis, to |kappa| = 3000 1/m (the tail is below 1e-9 of B).
fn fourier(b: &LayeredBeam, w: C64, etas: &[f64]) -> Vec<C64> {
    const X: [f64; 4] = [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856_3,
        0.339_981_043_584_856_3,
        0.861_136_311_594_052_6,
    ];
    const WT: [f64; 4] = [
        0.347_854_845_137_453_9,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_9,
    ];
    let (f, q) = b.layers.stiffness_polynomials();
    let integrand = |kappa: f64| {
        let lambda = C64::new(0.0, kappa);
        let pp = w - b.v * lambda;
        let qv = q.eval(pp);
        let n = (b.ei * kappa.powi(4) + b.rho_a * pp * pp) * qv + f.eval(pp);
        qv / n
    };
    let mut sum = vec![C64::new(0.0, 0.0); etas.len()];
    let mut panel = |a: f64, h: f64| {
        for (x, wt) in X.iter().zip(WT) {
            let kappa = a + 0.5 * h * (1.0 + x);
            let g = integrand(kappa) * (0.5 * h * wt);
            for (s, eta) in sum.iter_mut().zip(etas) {
                *s += g * C64::new(0.0, kappa * eta).exp();
            }
        }
    };
    let pieces = [
        (-3000.0, -30.0, 0.02),
        (-30.0, 30.0, 0.0005),
        (30.0, 3000.0, 0.02),
    ];
    for (lo, hi, h) in pieces {
        let n = ((hi - lo) / h) as usize;
        for i in 0..n {
            panel(lo + h * i as f64, h);
        }
    }
    sum.into_iter()
        .map(|s| s / (2.0 * std::f64::consts::PI))
        .collect()
}

#[test]
fn at_speed_the_green_function_is_the_fourier_integral() {
    let mut worst = 0.0f64;
    for layers in layer_sets() {
        for v in [1.0, 30.0, 80.0, 200.0] {
            let b = beam(layers, v);
            // Right of the continuous spectrum (and w = 0, the static part, which is too).
            let re = b.cut().re_max + 5.0;
            for w in [
                C64::new(0.0, 0.0),
                C64::new(re, 400.0),
                C64::new(re + 30.0, -2500.0),
            ] {
                let f = b.factor(w).unwrap();
                let scale = f.green_value(0.0).norm();
                let etas = [-6.0, -1.5, -0.2, 0.0, 0.2, 1.5, 6.0];
                for (eta, integral) in etas.into_iter().zip(fourier(&b, w, &etas)) {
                    let err = (f.green_value(eta) - integral).norm() / scale;
                    worst = worst.max(err);
                    assert!(err < 1e-8, "{layers:?} v={v} w={w} eta={eta}: {err:e}");
                }
            }
        }
    }
    eprintln!("worst difference from the Fourier integral, relative to |B(0)|: {worst:.1e}");
}

#[test]
fn the_green_function_is_smooth_at_the_load_and_its_third_derivative_jumps_by_one_over_ei() {
    let ei = Params::default().ei();
    for layers in layer_sets() {
        for v in [0.0, 30.0, 150.0] {
            let f = beam(layers, v).factor(C64::new(-15.0, 700.0)).unwrap();
            let (ahead, behind) = (f.green(1e-12), f.green(-1e-12));
            let roots = f.roots().iter().map(|r| r.norm()).fold(0.0, f64::max);
            for n in 0..3 {
                let scale = ahead[0].norm() * roots.powi(n as i32);
                assert!(
                    (ahead[n] - behind[n]).norm() < 1e-9 * scale,
                    "{layers:?} v={v} derivative {n}: {} vs {}",
                    ahead[n],
                    behind[n]
                );
            }
            let jump = ahead[3] - behind[3];
            assert!(
                (jump * ei - 1.0).norm() < 1e-9,
                "v={v}: jump x E I = {}",
                jump * ei
            );
        }
    }
}

/// For an undamped track N(i kappa; 0) is real, and zero where a free wave runs with the
/// load. Tangency (the critical velocity) adds two such wave numbers near kappa*: just above
/// v_cr there are two more sign changes than just below. (Sign changes at large kappa, the
/// sleepers' flat branch, are there at every speed.)
#[test]
fn the_critical_velocity_is_where_the_load_becomes_tangent_to_a_free_wave() {
    let p = Params::default();
    let mut found = 0;
    for mut layers in layer_sets() {
        layers.kp = 0.0;
        layers.kb = 0.0;
        if let Some(g) = layers.subgrade.as_mut() {
            g.kg = 0.0;
        }
        let Some(v_cr) = layers.critical_velocity(p.ei(), p.rho_a()) else {
            continue;
        };
        found += 1;
        let sign_changes = |v: f64| {
            let b = beam(layers, v);
            let n = |kappa: f64| b.n(C64::new(0.0, kappa), C64::new(0.0, 0.0)).re;
            let mut prev = n(1e-3);
            (1..400_000)
                .filter(|i| {
                    let x = n(1e-3 + 1e-4 * *i as f64);
                    let change = x.signum() != prev.signum();
                    prev = x;
                    change
                })
                .count()
        };
        let (below, above) = (sign_changes(0.999 * v_cr), sign_changes(1.001 * v_cr));
        assert_eq!(above, below + 2, "{layers:?}: v_cr = {v_cr}");
    }
    assert!(found >= 2, "{found}");
    // Rigid pads: the rail and sleepers move as one, a Winkler beam of mass rho A + ms on the
    // ballast: the paper's formula.
    let mut rigid = Layers::typical_two_layer();
    rigid.sp = 1e15;
    let m = p.rho_a() + rigid.ms;
    let expected = (4.0 * p.ei() * rigid.sb / (m * m)).powf(0.25);
    let got = rigid.critical_velocity(p.ei(), p.rho_a()).unwrap();
    assert!((got / expected - 1.0).abs() < 1e-6, "{got} vs {expected}");
}

#[test]
fn the_continuous_spectrum_carries_an_imaginary_root_and_lies_left_of_the_analytic_side() {
    for layers in layer_sets() {
        for v in [0.0, 30.0, 80.0] {
            let b = beam(layers, v);
            for kappa in [-20.0, -3.0, -0.5, 0.0, 0.1, 1.0, 4.0, 50.0] {
                let points = b.cut_points(kappa);
                assert_eq!(points.len(), if layers.subgrade.is_some() { 6 } else { 4 });
                for w in points {
                    let n = b.n(C64::new(0.0, kappa), w);
                    let pp = w - C64::new(0.0, b.v * kappa);
                    // The size of the terms that cancel: |E I kappa^4 + rho A p^2| |Q| and |F|
                    // with every coefficient taken by its modulus.
                    let (f, q) = b.layers.stiffness_polynomials();
                    let size =
                        |c: &[f64]| c.iter().rev().fold(0.0, |acc, x| acc * pp.norm() + x.abs());
                    let scale =
                        (b.ei * kappa.powi(4) + b.rho_a * pp.norm_sqr()) * size(&q.0) + size(&f.0);
                    assert!(n.norm() < 1e-10 * scale, "kappa={kappa} w={w}: {n}");
                    assert!(w.re < 0.0, "a free wave grows: {w}");
                }
            }
        }
    }
}

/// The cut's extent (sampled at 301 wave numbers and refined by golden sections, with the
/// limits at large kappa) against a scan of 20,001 wave numbers (and their negatives) over the
/// same 1e-3 to 1e3 1/m, its five highest local maxima rescanned 2,000 times finer: neither the rightmost
/// real part nor the gap overstated, both within 1e-6.
#[test]
fn the_continuous_spectrum_extent_matches_a_dense_scan() {
    for layers in layer_sets() {
        for v in [0.0, 30.0, 80.0] {
            let b = beam(layers, v);
            let cut = b.cut();
            let limit = 2.0 * cut.re_max - trackvehicle_model::spectrum::RE_MAX - 1.0;
            let (mut re_max, mut gap) = (f64::MIN, f64::MAX);
            let n = 20_000;
            let kappa_at = |x: f64| 1e-3 * 1e6f64.powf(x / n as f64);
            let rightmost = |kappa: f64| {
                b.free_waves(kappa)
                    .iter()
                    .map(|p| p.re)
                    .fold(f64::MIN, f64::max)
            };
            let mut right = Vec::with_capacity(n + 1);
            for i in 0..=n {
                let kappa = kappa_at(i as f64);
                let ws = b.free_waves(kappa);
                right.push(ws.iter().map(|p| p.re).fold(f64::MIN, f64::max));
                for p in ws.iter().filter(|p| p.re >= limit) {
                    for k in [kappa, -kappa] {
                        gap = gap.min((v * k + p.im).abs());
                    }
                }
            }
            // Avoided crossings of lightly damped branches make peaks of Re narrower than the
            // scan's spacing: the five highest local maxima scanned again 2,000 times finer.
            let mut peaks: Vec<usize> = (1..n)
                .filter(|&i| right[i] >= right[i - 1] && right[i] >= right[i + 1])
                .collect();
            peaks.sort_by(|a, b| right[*b].total_cmp(&right[*a]));
            for &i in peaks.iter().take(5) {
                for j in 0..=2000 {
                    let x = (i - 1) as f64 + j as f64 / 1000.0;
                    re_max = re_max.max(rightmost(kappa_at(x)));
                }
            }
            re_max = re_max.max(right.iter().copied().fold(f64::MIN, f64::max));
            // The limits as kappa -> infinity: the rail on its pads, -kp / (2 rho A), and the
            // layers on a clamped rail, the zeros of Q.
            let q = layers.stiffness_polynomials().1;
            let q: Vec<C64> = q.0.iter().map(|c| C64::new(*c, 0.0)).collect();
            for p in polynomial_roots(&q).unwrap() {
                re_max = re_max.max(p.re);
            }
            re_max = re_max.max(-layers.kp / (2.0 * b.rho_a));
            let label = format!("{} v={v}", layers.kind());
            assert!(
                cut.re_max >= re_max - 1e-9 * re_max.abs(),
                "{label}: {cut:?} vs {re_max}"
            );
            assert!(
                cut.re_max - re_max <= 1e-6 * re_max.abs(),
                "{label}: {cut:?} vs {re_max}"
            );
            match cut.gap {
                Some(g) => {
                    assert!(g <= gap * (1.0 + 1e-9), "{label}: gap {g} vs {gap}");
                    assert!(gap - g <= 1e-6 * gap, "{label}: gap {g} vs {gap}");
                }
                // A closed gap: the scan comes within a small fraction of the real axis.
                None => assert!(gap < 1.0, "{label}: no gap, the scan's {gap}"),
            }
        }
    }
}

/// The bound that lets the continuation from the rigid track skip the stiffened tracks' cuts
/// ([`Layers::re_max_bound`]): on random layered tracks (every layer's stiffness, damping and
/// mass 0.3 to 3 times a typical track's, log-uniform) stiffened by 1 / epsilon (rail bending,
/// pads, ballast, subgrade; epsilon log-uniform from 1e-6 to 1), no free wave at any of 601
/// wave numbers from 0 to 1e3 1/m, nor a limit as kappa -> infinity, lies right of it.
mod bound {
    use super::*;
    use proptest::prelude::*;

    fn track() -> impl Strategy<Value = (Layers, f64)> {
        (
            any::<bool>(),
            prop::array::uniform8(0.3f64.ln()..3f64.ln()),
            (1e-6f64).ln()..0.0,
        )
            .prop_map(|(three, f, ln_eps)| {
                let l = common::scaled_layers(three, f);
                (l, ln_eps.exp())
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 200, .. ProptestConfig::default() })]

        #[test]
        fn no_free_wave_of_a_stiffened_track_lies_right_of_the_bound((layers, eps) in track()) {
            let p = Params::default();
            let bound = layers.re_max_bound(p.ei(), p.rho_a()).expect("a finite bound");
            let mut stiff = layers;
            stiff.sp /= eps;
            stiff.sb /= eps;
            if let Some(g) = stiff.subgrade.as_mut() {
                g.sg /= eps;
            }
            let b = LayeredBeam::new(p.ei() / eps, p.rho_a(), 0.0, stiff);
            let mut rightmost = f64::MIN;
            for i in 0..=600 {
                let kappa = if i == 0 { 0.0 } else { 1e-3 * 1e6f64.powf((i - 1) as f64 / 599.0) };
                for w in b.free_waves(kappa) {
                    rightmost = rightmost.max(w.re);
                }
            }
            let q = stiff.stiffness_polynomials().1;
            let q: Vec<C64> = q.0.iter().map(|c| C64::new(*c, 0.0)).collect();
            for w in polynomial_roots(&q).unwrap() {
                rightmost = rightmost.max(w.re);
            }
            rightmost = rightmost.max(-stiff.kp / (2.0 * p.rho_a()));
            prop_assert!(
                rightmost <= bound + 1e-9 * bound.abs(),
                "{layers:?} at epsilon {eps:e}: a free wave at Re p = {rightmost}, the bound {bound}"
            );
        }
    }
}

/// A factorisation continued from a nearby one ([`LayeredBeam::factor_near`], the Newton
/// ratio's and the pair step's second and third points) has the fresh one's roots and Green's
/// function: on every layer set at 0, 30 and 80 m/s, at frequencies across the search region
/// (1 to 5 1/s right of the cut and far from it), at the offsets the search uses (1e-8 and 1e-4 of |w|) and one fifty times larger.
#[test]
fn a_factorisation_continued_from_a_nearby_one_is_the_fresh_one() {
    for layers in layer_sets() {
        for v in [0.0, 30.0, 80.0] {
            let b = beam(layers, v);
            // Right of the cut, near it and far.
            let x0 = b.cut().re_max;
            for w in [
                C64::new(x0 + 1.0, 60.0),
                C64::new(x0 + 5.0, 300.0),
                C64::new(40.0, 1200.0),
                C64::new(x0 + 2.0, 3000.0),
            ] {
                let near = b.factor(w).unwrap();
                for rel in [1e-8, 1e-4, 5e-3] {
                    let x = w + C64::new(0.3, 1.0) * (rel * w.norm());
                    let fresh = b.factor(x).unwrap();
                    let continued = b.factor_near(x, &near).unwrap();
                    for r in fresh.roots() {
                        let d = continued
                            .roots()
                            .iter()
                            .map(|c| (c - r).norm())
                            .fold(f64::MAX, f64::min);
                        assert!(
                            d <= 1e-10 * r.norm(),
                            "{} v={v} w={x}: root {r} off by {d:e}",
                            layers.kind()
                        );
                    }
                    for eta in [0.0, 4.5, -9.0] {
                        let (g, h) = (fresh.green_value(eta), continued.green_value(eta));
                        assert!(
                            (g - h).norm() <= 1e-10 * g.norm(),
                            "{} v={v} w={x} eta={eta}: {g} vs {h}",
                            layers.kind()
                        );
                    }
                }
            }
        }
    }
}
