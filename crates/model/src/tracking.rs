//! Continuation of the vehicle modes from the rigid track (the rule that identifies the paper's
//! w_1..w_8; see the module docs of [`super::spectrum`]).
//!
//! The track's E I and s are divided by epsilon; the eight zeros of det M are followed from
//! epsilon = 1e-6 (where they sit within 1e-5 of the rigid-track eigenvalues) to epsilon = 1 in
//! steps of log10 epsilon. Predictor: quadratic extrapolation in epsilon; for a pair of nearly
//! coincident zeros (the two wheelset modes are 1e-6 apart relative on a rigid track) the pair's
//! centre and squared half-splitting are extrapolated instead, which stay smooth where the
//! individual zeros swing around each other. Corrector: simultaneous Newton with Aberth's
//! repulsion, so two paths cannot converge to one zero. A step is accepted when the corrector
//! converged and moved each path (or pair centre) by less than a quarter of the distance it
//! travelled, and no path crossed the cut.

use num_complex::Complex64 as C64;

use super::beam::Cut;
use super::cmath::sqrt_near;
use super::error::ModelError;
use super::spectrum::{SearchRegion, CUT_MARGIN};
use super::system::Characteristic;

/// Smallest track-stiffness factor epsilon of the continuation, as log10.
const LOG_EPS_START: f64 = -6.0;
/// Relative Newton step below which an intermediate point counts as converged.
const STEP_TOL: f64 = 1e-8;
/// Two zeros closer than this (relative) are predicted as a pair.
const PAIR_DISTANCE: f64 = 1e-2;

/// The Newton ratio det M / det M' (forward difference with relative step 1e-8, far below the
/// 1e-6 relative spacing of the nearly coincident wheelset modes; its error slows Newton's last
/// digits only, not the point it converges to).
pub(crate) fn newton_ratio<S: Characteristic>(sys: &S, w: C64) -> Result<C64, ModelError> {
    newton_ratio_with(sys, w, sys.det(w)?)
}

fn newton_ratio_with<S: Characteristic>(sys: &S, w: C64, f0: C64) -> Result<C64, ModelError> {
    let h = 1e-8 * w.norm().max(1.0);
    let fp = sys.det(w + h)?;
    Ok(f0 * h / (fp - f0))
}

/// Corrects the zeros with Im w >= 0 (their conjugates follow; real zeros stay real) until
/// every relative change is below `tol`, at most `max_sweeps` sweeps: a nearly coincident pair
/// (per `pair`) by the pair method [`pair_step`], every other zero by Newton with Aberth's
/// repulsion from all the others. A zero that has converged is left alone in later sweeps.
/// Returns the number of sweeps, or `None` if it did not converge.
pub(crate) fn correct<S: Characteristic>(
    sys: &S,
    roots: &mut [C64],
    pair: &[Option<usize>],
    tol: f64,
    max_sweeps: usize,
) -> Result<Option<usize>, ModelError> {
    let mut active: Vec<bool> = roots.iter().map(|w| w.im >= 0.0).collect();
    for sweep in 1..=max_sweeps {
        correction_sweep(sys, roots, pair, tol, &mut active)?;
        if !active.iter().any(|a| *a) {
            return Ok(Some(sweep));
        }
    }
    Ok(None)
}

fn correction_sweep<S: Characteristic>(
    sys: &S,
    roots: &mut [C64],
    pair: &[Option<usize>],
    tol: f64,
    active: &mut [bool],
) -> Result<(), ModelError> {
    let n = roots.len();
    let set = |roots: &mut [C64], j: usize, new: C64| {
        let old = roots[j];
        if old.im > 0.0 {
            if let Some(partner) = (0..n).find(|&l| l != j && roots[l] == old.conj()) {
                roots[partner] = new.conj();
            }
        }
        roots[j] = new;
    };
    for j in 0..n {
        let w = roots[j];
        if !active[j] {
            continue;
        }
        match pair[j] {
            Some(l) if l < j => continue,
            Some(l) => {
                let Ok((a, b)) = pair_step(sys, w, roots[l]) else {
                    active[j] = false;
                    active[l] = false;
                    continue;
                };
                let change = (a - w).norm().max((b - roots[l]).norm()) / a.norm().max(1.0);
                set(roots, j, a);
                set(roots, l, b);
                if change < tol {
                    active[j] = false;
                    active[l] = false;
                }
            }
            None => {
                let ratio = newton_ratio(sys, w)?;
                let repulsion: C64 = (0..n)
                    .filter(|&l| l != j)
                    .map(|l| 1.0 / (w - roots[l]))
                    .sum();
                let mut step = ratio / (1.0 - ratio * repulsion);
                if !(step.re.is_finite() && step.im.is_finite()) {
                    // det M vanished to rounding at w, or its difference did: nothing left to
                    // correct.
                    active[j] = false;
                    continue;
                }
                if w.im == 0.0 {
                    step.im = 0.0;
                }
                let new = w - step;
                set(roots, j, new);
                if step.norm() < tol * new.norm().max(1.0) {
                    active[j] = false;
                }
            }
        }
    }
    Ok(())
}

/// One step for a pair of nearly coincident zeros near z1, z2: det M is sampled at z2, the
/// midpoint and z1 and both zeros of the interpolating quadratic are the new estimates. Newton
/// on either zero alone converges only linearly while the estimates are farther apart than the
/// zeros; the quadratic model sees both.
fn pair_step<S: Characteristic>(sys: &S, z1: C64, z2: C64) -> Result<(C64, C64), ModelError> {
    let c = 0.5 * (z1 + z2);
    let mut r = 0.5 * (z1 - z2);
    let floor = 1e-7 * c.norm().max(1.0);
    if r.norm() < floor {
        r = C64::new(floor, 0.0);
    }
    let (fm, f0, fp) = (sys.det(c - r)?, sys.det(c)?, sys.det(c + r)?);
    // q(u) = a u^2 + b u + f0 with u = (w - c) / r.
    let a = 0.5 * (fp - 2.0 * f0 + fm);
    let b = 0.5 * (fp - fm);
    let disc = (b * b - 4.0 * a * f0).sqrt();
    let big = if (b.conj() * disc).re >= 0.0 {
        b + disc
    } else {
        b - disc
    };
    if big.norm() == 0.0 || a.norm() == 0.0 {
        return Err(ModelError::NoConvergence { w: c });
    }
    let u1 = -big / (2.0 * a);
    let u2 = -2.0 * f0 / big;
    let (w1, w2) = (c + r * u1, c + r * u2);
    if !(w1.re.is_finite() && w1.im.is_finite() && w2.re.is_finite() && w2.im.is_finite()) {
        return Err(ModelError::NoConvergence { w: c });
    }
    // Keep each estimate's identity: the assignment closest to the old estimates.
    if (w1 - z1).norm() + (w2 - z2).norm() <= (w2 - z1).norm() + (w1 - z2).norm() {
        Ok((w1, w2))
    } else {
        Ok((w2, w1))
    }
}

/// For each zero, the index of its nearly coincident partner (mutual nearest neighbour closer
/// than [`PAIR_DISTANCE`] relative, both complex).
fn pairs(roots: &[C64]) -> Vec<Option<usize>> {
    let nearest = |j: usize| {
        (0..roots.len()).filter(|&l| l != j).min_by(|&a, &b| {
            (roots[a] - roots[j])
                .norm()
                .total_cmp(&(roots[b] - roots[j]).norm())
        })
    };
    (0..roots.len())
        .map(|j| {
            let l = nearest(j)?;
            let close = (roots[l] - roots[j]).norm() < PAIR_DISTANCE * roots[j].norm();
            let mutual = nearest(l) == Some(j);
            let complex = roots[j].im != 0.0 && roots[l].im != 0.0;
            (close && mutual && complex).then_some(l)
        })
        .collect()
}

/// Predicted zeros: a linear combination with `weights` of the accepted points `points`
/// (newest first). It is applied to 1/w^2, which a wheelset on its contact spring in series with
/// a track compliance proportional to epsilon has linear in epsilon, and for a nearly
/// coincident pair to the centre and squared half-splitting of 1/w^2, which stay smooth where
/// the two zeros swing around each other.
fn predict(points: &[&[C64]], weights: &[f64], pair: &[Option<usize>]) -> Vec<C64> {
    let y = |w: C64| 1.0 / (w * w);
    let combine = |f: &dyn Fn(&[C64]) -> C64| -> C64 {
        points.iter().zip(weights).map(|(p, w)| f(p) * *w).sum()
    };
    let now = points[0];
    (0..now.len())
        .map(|j| {
            let yj = match pair[j] {
                Some(l) => {
                    let c = combine(&|v| 0.5 * (y(v[j]) + y(v[l])));
                    let d2 = combine(&|v| 0.25 * (y(v[j]) - y(v[l])) * (y(v[j]) - y(v[l])));
                    c + sqrt_near(d2, 0.5 * (y(now[j]) - y(now[l])))
                }
                None => combine(&|v| y(v[j])),
            };
            let w = sqrt_near(1.0 / yj, now[j]);
            if now[j].im == 0.0 {
                C64::new(w.re, 0.0)
            } else {
                w
            }
        })
        .collect()
}

/// Extrapolation weights to `x_new` for the samples at `xs` (newest first): Lagrange
/// interpolation through all of them.
fn lagrange_weights(xs: &[f64], x_new: f64) -> Vec<f64> {
    (0..xs.len())
        .map(|k| {
            (0..xs.len())
                .filter(|&m| m != k)
                .map(|m| (x_new - xs[m]) / (xs[k] - xs[m]))
                .product()
        })
        .collect()
}

/// Whether the straight step from `from` to `to` crosses the cut or ends within the margin of it.
pub(crate) fn step_leaves_sheet(cut: &Cut, from: C64, to: C64) -> bool {
    let x = cut.re_max;
    match cut.gap {
        None => to.re < x + CUT_MARGIN,
        Some(g) => {
            let near_line = (to.re - x).abs() < CUT_MARGIN && to.im.abs() > g - CUT_MARGIN;
            let crosses = (from.re - x) * (to.re - x) < 0.0 && {
                let t = (x - from.re) / (to.re - from.re);
                (from.im + t * (to.im - from.im)).abs() >= g - CUT_MARGIN
            };
            near_line || crosses
        }
    }
}

/// Follows the eight rigid-track eigenvalues to the vehicle modes of `sys`.
pub(crate) fn follow_from_rigid_track<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
) -> Result<Vec<C64>, ModelError> {
    let start = sys.rigid_track_eigenvalues();
    let lost = |detail: String| ModelError::TooFewVehicleModes { found: 0, detail };
    let mut roots = start.clone();
    let mut s = LOG_EPS_START;
    let mut ds = 1.0f64;
    // The previous accepted points (epsilon, zeros), newest first, at most two (the rigid track
    // at epsilon = 0 is the first). The zeros move like epsilon for small epsilon and curve at
    // larger epsilon: the predictor is the Lagrange polynomial in epsilon through the current
    // and previous points.
    let mut history: Vec<(f64, Vec<C64>)> = Vec::new();
    let mut at_start = true;
    loop {
        let s_new = if at_start { s } else { (s + ds).min(0.0) };
        let mut trial = if history.is_empty() {
            roots.clone()
        } else {
            let e_new = 10f64.powf(s_new);
            let mut points: Vec<&[C64]> = vec![&roots];
            points.extend(history.iter().map(|h| h.1.as_slice()));
            let mut xs = vec![10f64.powf(s)];
            xs.extend(history.iter().map(|h| h.0));
            predict(&points, &lagrange_weights(&xs, e_new), &pairs(&roots))
        };
        let predicted = trial.clone();
        let stiff = sys.stiffened(10f64.powf(s_new));
        let pair = pairs(&roots);
        let max_sweeps = if at_start { 30 } else { 6 };
        let sweeps = correct(&stiff, &mut trial, &pair, STEP_TOL, max_sweeps).unwrap_or(None);
        let converged = sweeps.is_some();
        let iterations = sweeps.unwrap_or(max_sweeps);
        let cut = stiff.beam().cut();
        let mut leaves = None;
        let mut accepted = converged;
        if converged && !at_start {
            for j in 0..trial.len() {
                let (new, pred, from) = match pair[j] {
                    Some(l) => (
                        0.5 * (trial[j] + trial[l]),
                        0.5 * (predicted[j] + predicted[l]),
                        0.5 * (roots[j] + roots[l]),
                    ),
                    None => (trial[j], predicted[j], roots[j]),
                };
                let noise = 10.0 * STEP_TOL * new.norm();
                let jumped = (new - pred).norm() > 0.25 * (new - from).norm() + noise;
                if jumped && !history.is_empty() {
                    accepted = false;
                }
                if step_leaves_sheet(&cut, roots[j], trial[j]) {
                    leaves = Some(j);
                    accepted = false;
                }
            }
        }
        if accepted {
            if at_start {
                // The rigid track (epsilon = 0) is the previous point of the first step.
                at_start = false;
                history.insert(0, (0.0, std::mem::replace(&mut roots, trial)));
                continue;
            }
            history.insert(0, (10f64.powf(s), std::mem::replace(&mut roots, trial)));
            history.truncate(2);
            s = s_new;
            if s >= 0.0 {
                break;
            }
            if iterations <= 3 {
                ds = (ds * 1.5).min(1.5);
            }
            continue;
        }
        if at_start {
            return Err(lost(
                "the continuation from the rigid track did not start".into(),
            ));
        }
        ds *= 0.5;
        if ds < 1e-4 {
            let eps = 10f64.powf(s);
            return Err(lost(match leaves {
                Some(j) => format!(
                    "the vehicle mode that starts at the rigid-track eigenvalue {} reaches the \
                     cut at track-stiffness factor epsilon = {eps:.3e}",
                    start[j]
                ),
                None => {
                    format!("the continuation from the rigid track stalled at epsilon = {eps:.3e}")
                }
            }));
        }
    }
    // Polish at epsilon = 1 to full precision.
    let pair = pairs(&roots);
    correct(sys, &mut roots, &pair, 1e-15, 12)?;
    for w in &roots {
        if !region.contains(*w) {
            return Err(lost(format!(
                "the vehicle mode at w = {w} lies outside the search region"
            )));
        }
    }
    Ok(roots)
}
