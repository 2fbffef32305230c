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

/// The Newton ratio det M / det M' ([`Characteristic::newton_ratio`]).
pub(crate) fn newton_ratio<S: Characteristic>(sys: &S, w: C64) -> Result<C64, ModelError> {
    sys.newton_ratio(w)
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
    let [f0, fm, fp] = sys.dets([c, c - r, c + r])?;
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

/// Whether every step from `from[j]` to `to[j]` stays right of `bound` (an upper bound on the
/// cut's `re_max`, [`crate::beam::MovingBeam::stiffened_re_max_bound`]) by the margin: then
/// none can leave the sheet ([`step_leaves_sheet`] is false whatever the cut's gap), and the
/// cut need not be computed.
fn clear_of_cut(bound: Option<f64>, from: &[C64], to: &[C64]) -> bool {
    bound.is_some_and(|b| from.iter().chain(to).all(|w| w.re >= b + CUT_MARGIN))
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
    let bound = sys.beam().stiffened_re_max_bound();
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
        let mut leaves = None;
        let mut accepted = converged;
        if converged && !at_start {
            // The stiffened track's cut only where a step might reach it (on a layered track
            // it costs as much as the step's Newton sweeps).
            let cut = (!clear_of_cut(bound, &roots, &trial)).then(|| stiff.beam().cut());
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
                if cut
                    .as_ref()
                    .is_some_and(|c| step_leaves_sheet(c, roots[j], trial[j]))
                {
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

/// Zeros closer than this (relative) are followed as one cluster.
const CLUSTER_DISTANCE: f64 = 1e-3;

/// Whether any two rigid-track eigenvalues of the upper half plane (Im >= 0) are closer than
/// [`CLUSTER_DISTANCE`]: identical bogies or coaches, where Newton on the determinant cannot
/// start and [`follow_clusters_from_rigid_track`] is tried first.
pub(crate) fn has_clusters(rigid: &[C64]) -> bool {
    let scale = rigid.iter().map(|w| w.norm()).fold(0.0, f64::max);
    let upper: Vec<C64> = rigid
        .iter()
        .filter(|w| w.im >= -1e-12 * scale)
        .copied()
        .collect();
    groups(&upper, CLUSTER_DISTANCE).iter().any(|g| g.len() > 1)
}

/// Steps (accepted or not) after which the clusters' continuation is given up.
const MAX_CLUSTER_STEPS: usize = 200;

/// The indices of `w` grouped by single linkage: members closer than `distance` (relative)
/// share a group, in the order of their first members.
fn groups(w: &[C64], distance: f64) -> Vec<Vec<usize>> {
    let n = w.len();
    let mut label: Vec<usize> = (0..n).collect();
    for i in 0..n {
        for j in 0..i {
            if (w[i] - w[j]).norm() < distance * w[i].norm().max(1.0) {
                let (a, b) = (label[i], label[j]);
                label.iter_mut().filter(|l| **l == a).for_each(|l| *l = b);
            }
        }
    }
    let mut out: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        match out.iter_mut().find(|c| label[c[0]] == label[i]) {
            Some(c) => c.push(i),
            None => out.push(vec![i]),
        }
    }
    out
}

/// The zeros of one cluster near the predicted `members` by successive linear problems
/// ([`Characteristic::continuation_offsets`]): about the members' centroid, each member takes the
/// zero of the linearisation nearest its prediction (each zero once, the closest pairs first),
/// and the centroid moves to theirs until it settles (within relative `tol`, or at the rounding:
/// below 1e-12 and no longer shrinking). None if the linearisation fails or does not settle.
fn cluster_step<S: Characteristic>(sys: &S, members: &[C64], tol: f64) -> Option<Vec<C64>> {
    let k = members.len();
    if k == 1 {
        return single_step(sys, members[0], tol).map(|w| vec![w]);
    }
    let mut c: C64 = members.iter().sum::<C64>() / k as f64;
    let real = members.iter().all(|w| w.im == 0.0);
    let mut last = f64::INFINITY;
    for _ in 0..12 {
        let nu = sys.continuation_offsets(c)?;
        if nu.len() < k {
            return None;
        }
        // The linearisation is good near c: its zeros within a few cluster radii of it.
        let mut zeros: Vec<C64> = nu.iter().take(4 * k + 4).map(|n| c - n).collect();
        if real {
            zeros.iter_mut().for_each(|z| z.im = 0.0);
        }
        let mut pairs: Vec<(f64, usize, usize)> = (0..zeros.len())
            .flat_map(|z| (0..k).map(move |m| (z, m)))
            .map(|(z, m)| ((zeros[z] - members[m]).norm(), z, m))
            .collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut out = vec![None; k];
        let mut used = vec![false; zeros.len()];
        for (_, z, m) in pairs {
            if out[m].is_none() && !used[z] {
                out[m] = Some(zeros[z]);
                used[z] = true;
            }
        }
        let out: Vec<C64> = out.into_iter().collect::<Option<_>>()?;
        let next: C64 = out.iter().sum::<C64>() / k as f64;
        let moved = (next - c).norm() / next.norm().max(1.0);
        c = next;
        let settled = moved <= tol || (moved <= 1e-12 && moved > 0.25 * last);
        last = moved;
        if settled {
            return Some(out);
        }
    }
    None
}

/// A cluster of one: Newton on the determinant from the prediction `w` until a step is below
/// relative `tol` (or at the rounding, as [`cluster_step`]). Two determinants a step against
/// the linear problem's two matrices, a solve and an eigendecomposition: the coach's
/// continuation in a third of the time (its wheelsets' and bogies' clusters keep theirs).
fn single_step<S: Characteristic>(sys: &S, w: C64, tol: f64) -> Option<C64> {
    newton_steps(w, tol, 1e-12, 12, |z| newton_ratio(sys, z).ok())
}

/// Refines one zero by Newton steps `step(z)` until a step is below 1e-15 relative or at the
/// rounding (below `floor` and no longer shrinking by a factor of four).
fn polish_with(w: C64, floor: f64, step: impl Fn(C64) -> Option<C64>) -> Option<C64> {
    newton_steps(w, 1e-15, floor, 30, step)
}

/// At most `steps` Newton steps `step(z)` from `w` (real where `w` is) until a step is below
/// relative `tol`, or below `floor` and no longer shrinking by a factor of four (the rounding).
fn newton_steps(
    w: C64,
    tol: f64,
    floor: f64,
    steps: usize,
    step: impl Fn(C64) -> Option<C64>,
) -> Option<C64> {
    let mut z = w;
    let mut last = f64::INFINITY;
    for _ in 0..steps {
        let mut s = step(z)?;
        if !(s.re.is_finite() && s.im.is_finite()) {
            return None;
        }
        if w.im == 0.0 {
            s.im = 0.0;
        }
        z -= s;
        let size = s.norm() / z.norm().max(1.0);
        if size <= tol || (size <= floor && size > 0.25 * last) {
            return Some(z);
        }
        last = size;
    }
    None
}

/// A simple zero polished by Newton on the determinant (rounding near 1e-14 relative).
fn polish_simple<S: Characteristic>(sys: &S, w: C64) -> Option<C64> {
    polish_with(w, 1e-13, |z| newton_ratio(sys, z).ok())
}

/// A member of a near-multiple zero polished by successive linear problems about itself (the
/// eigenvalue of the linearisation nearest zero: quadratic convergence to the nearest zero,
/// simple for its eigenvalue where the determinant's is nearly multiple; the eigenvalues'
/// rounding near 1e-11 relative).
fn polish_member<S: Characteristic>(sys: &S, w: C64) -> Option<C64> {
    polish_with(w, 1e-10, |z| sys.linear_offsets(z)?.first().copied())
}

/// [`follow_from_rigid_track`] for systems with near-equal rigid-track eigenvalues (identical
/// bogies, identical coaches: clusters whose members the rail splits by e^{-beta L}), where
/// Newton on the determinant cannot start: the rigid-track eigenvalues (Im >= 0) are grouped
/// into clusters of members closer than [`CLUSTER_DISTANCE`] (regrouped at every step), and each
/// cluster is followed as a whole by successive linear problems about its centroid (every member at once, distinct as
/// the linearisation's eigenvalues are), the track stiffness factor epsilon from 1e-6 to 1 as
/// there. A step is accepted when every cluster settled, each centroid moved by less than a
/// quarter of the distance it travelled from its prediction, no zero crossed the cut and all
/// the zeros are distinct; at epsilon = 1 each zero is polished alone (Newton on the
/// determinant, or for the members of a near-multiple zero successive linear problems). Needs
/// [`Characteristic::linear_offsets`].
pub(crate) fn follow_clusters_from_rigid_track<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
) -> Result<Vec<C64>, ModelError> {
    let lost = |detail: String| ModelError::TooFewVehicleModes { found: 0, detail };
    let all = sys.rigid_track_eigenvalues();
    let scale = all.iter().map(|w| w.norm()).fold(0.0, f64::max);
    let mut reps: Vec<C64> = all
        .iter()
        .filter(|w| w.im >= -1e-12 * scale)
        .map(|w| {
            if w.im.abs() <= 1e-12 * scale {
                C64::new(w.re, 0.0)
            } else {
                *w
            }
        })
        .collect();
    reps.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    let n = reps.len();
    let centroid = |w: &[C64], c: &[usize]| c.iter().map(|&i| w[i]).sum::<C64>() / c.len() as f64;
    let mut roots = reps.clone();
    let mut s = LOG_EPS_START;
    let mut ds = 1.0f64;
    let mut history: Vec<(f64, Vec<C64>)> = vec![(0.0, reps.clone())];
    let bound = sys.beam().stiffened_re_max_bound();
    let mut at_start = true;
    // (The coach takes 16 steps, the freight wagon 93, its wheelset modes swinging about the
    // track's between epsilon = 0.05 and 0.2; one that needs far more is given up, and the
    // subdivision of the region then finds its zeros.)
    for attempt in 0.. {
        if attempt == MAX_CLUSTER_STEPS {
            return Err(lost(format!(
                "the clusters' continuation from the rigid track took more than \
                 {MAX_CLUSTER_STEPS} steps"
            )));
        }
        let s_new = if at_start { s } else { (s + ds).min(0.0) };
        let e_new = 10f64.powf(s_new);
        let predicted = if at_start {
            roots.clone()
        } else {
            let mut points: Vec<&[C64]> = vec![&roots];
            points.extend(history.iter().map(|h| h.1.as_slice()));
            let mut xs = vec![10f64.powf(s)];
            xs.extend(history.iter().map(|h| h.0));
            predict(&points, &lagrange_weights(&xs, e_new), &vec![None; n])
        };
        let stiff = sys.stiffened(e_new);
        let cut = std::cell::OnceCell::new();
        let mut trial = predicted.clone();
        let mut accepted = true;
        let mut leaves = None;
        // The clusters of the last accepted zeros: members that drift apart are followed
        // apart, zeros that meet together.
        let clusters = groups(&roots, CLUSTER_DISTANCE);
        for c in &clusters {
            let members: Vec<C64> = c.iter().map(|&i| predicted[i]).collect();
            match cluster_step(&stiff, &members, STEP_TOL) {
                Some(z) => {
                    for (&i, w) in c.iter().zip(z) {
                        trial[i] = w;
                    }
                }
                None => {
                    accepted = false;
                    break;
                }
            }
            if !at_start && history.len() > 1 {
                let (new, pred, from) = (
                    centroid(&trial, c),
                    centroid(&predicted, c),
                    centroid(&roots, c),
                );
                let noise = 10.0 * STEP_TOL * new.norm();
                if (new - pred).norm() > 0.25 * (new - from).norm() + noise {
                    accepted = false;
                }
            }
            let from: Vec<C64> = c.iter().map(|&i| roots[i]).collect();
            let to: Vec<C64> = c.iter().map(|&i| trial[i]).collect();
            let cut =
                (!clear_of_cut(bound, &from, &to)).then(|| *cut.get_or_init(|| stiff.beam().cut()));
            for &i in c {
                if cut
                    .as_ref()
                    .is_some_and(|cut| step_leaves_sheet(cut, roots[i], trial[i]))
                {
                    leaves = Some(i);
                    accepted = false;
                }
            }
        }
        // Distinct zeros across clusters (two clusters must not claim one zero; within one the
        // linearisation's eigenvalues are its members, equal to rounding where the rail's
        // coupling is still below it at small epsilon).
        if accepted {
            let label = |i: usize| clusters.iter().position(|c| c.contains(&i));
            'pairs: for i in 0..n {
                for j in 0..i {
                    let apart = (trial[i] - trial[j]).norm() > 1e-13 * trial[i].norm().max(1.0);
                    if !apart && label(i) != label(j) {
                        accepted = false;
                        break 'pairs;
                    }
                }
            }
        }
        if accepted {
            if at_start {
                at_start = false;
                roots = trial;
                continue;
            }
            history.insert(0, (10f64.powf(s), std::mem::replace(&mut roots, trial)));
            history.truncate(2);
            s = s_new;
            if s >= 0.0 {
                break;
            }
            ds = (ds * 1.25).min(1.5);
            continue;
        }
        if at_start {
            return Err(lost(
                "the clusters' continuation from the rigid track did not start".into(),
            ));
        }
        ds *= 0.5;
        if ds < 1e-4 {
            let eps = 10f64.powf(s);
            return Err(lost(match leaves {
                Some(j) => format!(
                    "the vehicle mode that starts at the rigid-track eigenvalue {} reaches the \
                     cut at track-stiffness factor epsilon = {eps:.3e}",
                    reps[j]
                ),
                None => format!(
                    "the clusters' continuation from the rigid track stalled at epsilon = \
                     {eps:.3e}"
                ),
            }));
        }
    }
    // At epsilon = 1, level by level: the zeros regrouped by closeness (1e-2, 1e-4, 1e-6
    // relative) and each group's members taken from the linearisation about its settled
    // centroid, each within the square of its group's radius of its zero (a wide cluster's
    // centroid linearisation is off by that square: 1e-4 relative for the coach's four
    // wheelset modes, 2.7 % apart, whose pairs are 3e-8 apart); then each polished alone.
    for level in [1e-2, 1e-4, 1e-6] {
        for c in groups(&roots, level) {
            if c.len() < 2 {
                continue;
            }
            let members: Vec<C64> = c.iter().map(|&i| roots[i]).collect();
            let z = cluster_step(sys, &members, 1e-14)
                .ok_or_else(|| lost("the clusters' final linearisation did not settle".into()))?;
            for (&i, w) in c.iter().zip(z) {
                roots[i] = w;
            }
        }
    }
    let mut alone = vec![true; n];
    for c in groups(&roots, 1e-6) {
        if c.len() > 1 {
            c.iter().for_each(|&i| alone[i] = false);
        }
    }
    let mut out = Vec::with_capacity(2 * n);
    for (w, alone) in roots.into_iter().zip(alone) {
        let polished = if alone {
            polish_simple(sys, w)
        } else {
            polish_member(sys, w)
        };
        let w = polished.ok_or_else(|| {
            lost(format!(
                "the polish of the vehicle mode near w = {w} failed"
            ))
        })?;
        if !region.contains(w) {
            return Err(lost(format!(
                "the vehicle mode at w = {w} lies outside the search region"
            )));
        }
        out.push(w);
        if w.im != 0.0 {
            out.push(w.conj());
        }
    }
    // Distinct after the polish too (each member its own zero).
    for i in 0..out.len() {
        for j in 0..i {
            if (out[i] - out[j]).norm() <= 1e-13 * out[i].norm().max(1.0) {
                return Err(lost(format!(
                    "two vehicle modes polished to one zero at w = {}",
                    out[i]
                )));
            }
        }
    }
    Ok(out)
}
