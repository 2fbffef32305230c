//! Roots of the small complex polynomials of the layered track (degree 4 to 10): N(lambda; w)
//! at each frequency of a spectrum search, the free waves at each wave number of the cut.
//!
//! **Method.** The Aberth-Ehrlich iteration (Bini, Numer. Algorithms 13 (1996) 179), all roots
//! at once: each approximation z_i moves by
//!
//! ```text
//! delta_i = r_i / (1 - r_i sum_{j != i} 1 / (z_i - z_j)),   r_i = p(z_i) / p'(z_i),
//! ```
//!
//! (Newton's step with the other roots deflated), updated in place (Gauss-Seidel). It starts
//! from circles whose radii come from the Newton polygon of the coefficients (the upper convex
//! hull of (k, log |c_k|)), so roots spread over many decades start at their own scale. An
//! approximation stops moving once p(z_i) is below the rounding error of evaluating p there,
//! 4 n u sum |c_k| |z_i|^k (u the unit roundoff): it is then a root of a polynomial within
//! rounding of the given one, and no iteration can do better. A multiple root converges
//! linearly but still stops at that bound. The bound is a worst case, the actual rounding
//! of Horner's rule typically far below it: each root is finally polished by Newton's method
//! on the given (unscaled) polynomial as long as that lowers |p| (at most three steps). That
//! matters at near-double roots (the avoided crossings of lightly damped branches of the
//! layered track's free waves), whose error goes with the square root of the residual: on the
//! softened two-layer track of tests/foundation.rs the cut's rightmost point moved by 4e-7 1/s
//! (2e-8 of it) without the polish.
//!
//! **Fallback.** Where the iteration does not settle within its budget (not once in 87,034
//! root findings of 40 spectrum solves on random layered tracks, each layer 0.3 to 3 times a
//! typical track's, v up to 100 m/s; but a guarantee must not rest on that), the roots are the
//! eigenvalues of the companion matrix (faer's complex Schur form), polished the same way.
//! The two agree to the roots' conditioning (tests below); the iteration is 4 to 5 times
//! cheaper (docs/performance.md).

use num_complex::Complex64 as C64;

/// Aberth sweeps before the eigenvalue fallback (degree 8 from the Newton polygon's circles
/// needs 6 to 12).
const MAX_SWEEPS: usize = 60;

/// p(z) and p'(z) by Horner's rule, ascending coefficients.
fn eval(c: &[C64], z: C64) -> (C64, C64) {
    let zero = C64::new(0.0, 0.0);
    let (mut p, mut dp) = (zero, zero);
    for a in c.iter().rev() {
        dp = dp * z + p;
        p = p * z + a;
    }
    (p, dp)
}

/// |z|_1 = |re| + |im|: within a factor sqrt 2 of the modulus, without `hypot`.
fn l1(z: C64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// The roots of the polynomial with ascending complex coefficients `c` (leading one nonzero),
/// in no particular order; `None` if its degree is 0, its leading coefficient zero or a
/// coefficient not finite.
pub fn polynomial_roots(c: &[C64]) -> Option<Vec<C64>> {
    let n = c.len().checked_sub(1)?;
    let lead = c[n];
    if n == 0 || lead.norm_sqr() == 0.0 || c.iter().any(|a| !(a.re.is_finite() && a.im.is_finite()))
    {
        return None;
    }
    // lambda = sigma mu, with sigma the geometric mean of the root moduli |c0 / cn|^(1/n), and
    // the polynomial in mu made monic: its coefficients stay within the range of f64 for any
    // scale of the roots.
    let sigma = match (c[0].norm_sqr() / lead.norm_sqr()).powf(0.5 / n as f64) {
        s if s.is_finite() && s > 0.0 => s,
        _ => 1.0,
    };
    let scaled: Vec<C64> = (0..=n)
        .map(|i| c[i] / lead * sigma.powi(i as i32 - n as i32))
        .collect();
    let mu = aberth(&scaled).or_else(|| companion_eigenvalues(&scaled))?;
    Some(mu.into_iter().map(|m| polish(c, m * sigma)).collect())
}

/// Up to three Newton steps on `c` from `z`, each kept only if it lowers |p|.
fn polish(c: &[C64], mut z: C64) -> C64 {
    let (mut p, mut dp) = eval(c, z);
    for _ in 0..3 {
        let step = p / dp;
        if !(step.re.is_finite() && step.im.is_finite()) {
            break;
        }
        let next = z - step;
        let (pn, dpn) = eval(c, next);
        if pn.norm_sqr() >= p.norm_sqr() {
            break;
        }
        (z, p, dp) = (next, pn, dpn);
    }
    z
}

/// Starting points on the Newton polygon's circles: for each edge of the upper convex hull of
/// (k, log |c_k|) from k = i to k = j, j - i points on the circle of radius
/// (|c_i| / |c_j|)^(1 / (j - i)), at angles spread evenly and turned off the axes.
fn starting_points(c: &[C64]) -> Vec<C64> {
    let n = c.len() - 1;
    let logs: Vec<f64> = c
        .iter()
        .map(|a| match a.norm_sqr() {
            0.0 => f64::NEG_INFINITY,
            m => 0.5 * m.ln(),
        })
        .collect();
    // The hull by Andrew's monotone chain over the points with finite log (k = 0 may be
    // missing: a zero root; it is then approached from a tiny circle).
    let mut hull: Vec<usize> = Vec::new();
    for k in (0..=n).filter(|&k| logs[k].is_finite()) {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            // Drop b if it lies on or below the segment from a to k.
            let cross = (b - a) as f64 * (logs[k] - logs[a]) - (k - a) as f64 * (logs[b] - logs[a]);
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(k);
    }
    let mut z = Vec::with_capacity(n);
    if hull[0] > 0 {
        // c_0 = ... = c_{h0 - 1} = 0: h0 roots at zero, started near it.
        let r = 1e-3
            * (logs[hull[0]] - logs[n])
                .exp()
                .powf(1.0 / (n - hull[0]).max(1) as f64);
        for k in 0..hull[0] {
            z.push(C64::from_polar(r.max(1e-300), 0.4 + k as f64));
        }
    }
    for e in hull.windows(2) {
        let (i, j) = (e[0], e[1]);
        let m = j - i;
        let r = ((logs[i] - logs[j]) / m as f64).exp();
        let turn = C64::from_polar(1.0, 2.0 * std::f64::consts::PI / m as f64);
        let mut point = C64::from_polar(r, 2.0 * std::f64::consts::PI * i as f64 / n as f64 + 0.4);
        for _ in 0..m {
            z.push(point);
            point *= turn;
        }
    }
    z
}

/// The Aberth-Ehrlich iteration (module docs) on the monic polynomial `c`; `None` if it does
/// not settle within [`MAX_SWEEPS`] or leaves the finite numbers.
fn aberth(c: &[C64]) -> Option<Vec<C64>> {
    let n = c.len() - 1;
    let mut z = starting_points(c);
    let abs_c: Vec<f64> = c.iter().map(|a| l1(*a)).collect();
    let bound = 4.0 * (n as f64) * f64::EPSILON;
    let mut done = vec![false; n];
    for _ in 0..MAX_SWEEPS {
        let mut moving = false;
        for i in 0..n {
            if done[i] {
                continue;
            }
            let zi = z[i];
            let (p, dp) = eval(c, zi);
            let r = l1(zi);
            let e = abs_c.iter().rev().fold(0.0, |acc, a| acc * r + a);
            if l1(p) <= bound * e {
                done[i] = true;
                continue;
            }
            moving = true;
            let ratio = p / dp;
            // sum 1 / (z_i - z_j) as conj(d) / |d|^2.
            let sum = (0..n)
                .filter(|&j| j != i)
                .fold(C64::new(0.0, 0.0), |acc, j| {
                    let d = zi - z[j];
                    acc + d.conj() * (1.0 / d.norm_sqr())
                });
            let delta = ratio / (1.0 - ratio * sum);
            if !(delta.re.is_finite() && delta.im.is_finite()) {
                return None;
            }
            z[i] = zi - delta;
        }
        if !moving {
            return Some(z);
        }
    }
    None
}

/// The eigenvalues of the companion matrix of the monic polynomial `c` (faer's QR iteration,
/// with exceptional shifts: nalgebra's Schur form cycles for ever on the companion matrix of
/// lambda^4 + c).
fn companion_eigenvalues(c: &[C64]) -> Option<Vec<C64>> {
    let n = c.len() - 1;
    let m = faer::Mat::<C64>::from_fn(n, n, |i, j| {
        if j == n - 1 {
            -c[i]
        } else if i == j + 1 {
            C64::new(1.0, 0.0)
        } else {
            C64::new(0.0, 0.0)
        }
    });
    let eig = m.eigenvalues().ok()?;
    Some(eig.to_vec())
}

/// The roots of the polynomial with ascending coefficients `c` by Newton's method from the
/// approximations `guess` (as many as its degree), or `None` unless every one converges (a
/// step below 1e-12 of the root) to a distinct root (apart by more than 1e-6 of their size):
/// n distinct roots of a polynomial of degree n are all of them.
pub fn polish_roots(c: &[C64], guess: &[C64]) -> Option<Vec<C64>> {
    let n = c.len().checked_sub(1)?;
    if guess.len() != n || n == 0 {
        return None;
    }
    let mut out = Vec::with_capacity(n);
    for g in guess {
        let mut l = *g;
        let mut converged = false;
        for _ in 0..8 {
            let (p, dp) = eval(c, l);
            let step = p / dp;
            if !(step.re.is_finite() && step.im.is_finite()) {
                return None;
            }
            l -= step;
            if step.norm_sqr() <= 1e-24 * l.norm_sqr() {
                converged = true;
                break;
            }
        }
        if !converged {
            return None;
        }
        out.push(l);
    }
    for i in 0..n {
        for j in 0..i {
            if (out[i] - out[j]).norm_sqr() <= 1e-12 * out[i].norm_sqr().max(out[j].norm_sqr()) {
                return None;
            }
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ascending coefficients of scale * prod (lambda - r).
    fn from_roots(roots: &[C64], scale: f64) -> Vec<C64> {
        let mut c = vec![C64::new(scale, 0.0)];
        for r in roots {
            let mut next = vec![C64::new(0.0, 0.0); c.len() + 1];
            for (i, a) in c.iter().enumerate() {
                next[i + 1] += a;
                next[i] -= a * r;
            }
            c = next;
        }
        c
    }

    /// The distance from r to the nearest of `found`.
    fn nearest(found: &[C64], r: C64) -> f64 {
        found
            .iter()
            .map(|f| (f - r).norm())
            .fold(f64::MAX, f64::min)
    }

    /// Roots of polynomials built from known roots spread over eight decades, with a double
    /// one: each found to its conditioning, by the iteration and by the eigenvalues alike.
    #[test]
    fn polynomial_roots_recover_known_roots() {
        let known = [
            C64::new(-1.0, 1.0),
            C64::new(-1.0, -1.0),
            C64::new(2.0, 0.5),
            C64::new(150.0, -1200.0),
            C64::new(150.0, 1200.0),
            C64::new(3e4, 7e4),
            C64::new(-1e-4, 0.0),
            C64::new(5.0, 5.0),
        ];
        let c = from_roots(&known, 3.5f64.powi(8));
        let found = polynomial_roots(&c).unwrap();
        let n = c.len() - 1;
        let lead = c[n];
        let monic: Vec<C64> = c.iter().map(|a| a / lead).collect();
        let eig: Vec<C64> = companion_eigenvalues(&monic)
            .unwrap()
            .into_iter()
            .map(|z| polish(&c, z))
            .collect();
        for r in known {
            assert!(nearest(&found, r) < 1e-9 * r.norm().max(1.0), "{r}");
            assert!(nearest(&eig, r) < 1e-9 * r.norm().max(1.0), "{r}");
        }
    }

    /// A double root and a zero root: every root found (the double to sqrt of rounding).
    #[test]
    fn multiple_and_zero_roots() {
        let double = C64::new(2.0, -3.0);
        let known = [double, double, C64::new(0.0, 0.0), C64::new(-7.0, 1.0)];
        let found = polynomial_roots(&from_roots(&known, 1.0)).unwrap();
        assert_eq!(found.len(), 4);
        for r in known {
            assert!(
                nearest(&found, r) < 1e-6 * r.norm().max(1.0),
                "{r}: {found:?}"
            );
        }
    }

    /// Random polynomials of degree 2 to 10 from random roots whose moduli span six decades
    /// (seeded): the iteration finds every root to 1e-8 of its modulus times its conditioning
    /// proxy (the roots are well separated by construction), and agrees with the companion
    /// matrix's eigenvalues.
    #[test]
    fn random_polynomials_agree_with_the_companion_eigenvalues() {
        let mut uniform = crate::testing::uniform(0x9e37_79b9_7f4a_7c15);
        for case in 0..500 {
            let n = 2 + case % 9;
            let mut roots: Vec<C64> = Vec::new();
            while roots.len() < n {
                let r = 10f64.powf(6.0 * uniform() - 3.0);
                let z = C64::from_polar(r, 2.0 * std::f64::consts::PI * uniform());
                // Separated from the others by 10 % of the larger modulus.
                if roots.iter().all(|q| (q - z).norm() > 0.1 * q.norm().max(r)) {
                    roots.push(z);
                }
            }
            let c = from_roots(&roots, 10f64.powf(8.0 * uniform() - 4.0));
            let found = polynomial_roots(&c).unwrap();
            let lead = c[n];
            let monic: Vec<C64> = c.iter().map(|a| a / lead).collect();
            let sigma = (c[0] / lead).norm().powf(1.0 / n as f64);
            let scaled: Vec<C64> = (0..=n)
                .map(|i| monic[i] * sigma.powi(i as i32 - n as i32))
                .collect();
            let eig: Vec<C64> = companion_eigenvalues(&scaled)
                .unwrap()
                .into_iter()
                .map(|m| polish(&c, m * sigma))
                .collect();
            assert!(
                aberth(&scaled).is_some(),
                "case {case}: the iteration did not settle"
            );
            for r in &roots {
                let tol = 1e-8 * r.norm();
                assert!(
                    nearest(&found, *r) < tol,
                    "case {case}, root {r}: {found:?}"
                );
                assert!(nearest(&eig, *r) < tol, "case {case}, root {r}: {eig:?}");
            }
        }
    }

    #[test]
    fn degenerate_input_is_refused() {
        assert!(polynomial_roots(&[C64::new(1.0, 0.0)]).is_none());
        assert!(polynomial_roots(&[C64::new(1.0, 0.0), C64::new(0.0, 0.0)]).is_none());
        assert!(polynomial_roots(&[C64::new(f64::NAN, 0.0), C64::new(1.0, 0.0)]).is_none());
        assert!(polynomial_roots(&[]).is_none());
    }
}
