//! The argument-principle machinery: phase changes of det M along contours, the count of the
//! zeros in the search region, and the location of zeros the count says are missing (see the
//! module docs of [`super::spectrum`]).

use num_complex::Complex64 as C64;

use super::beam::Cut;
use super::error::ModelError;
use super::spectrum::SearchRegion;
use super::system::{Characteristic, LogProduct};
use super::tracking::newton_ratio;

/// A complex number as a unit phase factor and the logarithm of its modulus: the deflated
/// determinant of a train is det M over a product of a hundred or more distances |w - w_j| of
/// hundreds, far below the smallest double (a coach and its 24 zeros reach 1e-60, four coaches
/// 1e-169, where the complex division of two samples already underflows).
#[derive(Debug, Clone, Copy)]
struct Scaled {
    unit: C64,
    log_modulus: f64,
}

impl Scaled {
    /// arg(self / other) and ln|self / other| (NaN if either is zero or not finite).
    fn change_from(self, other: Scaled) -> (f64, f64) {
        (
            (self.unit * other.unit.conj()).arg(),
            self.log_modulus - other.log_modulus,
        )
    }
}

/// det M(w) / prod (w - w_j) over known zeros (the product as a [`LogProduct`]).
fn deflated<S: Characteristic>(sys: &S, known: &[C64], w: C64) -> Result<Scaled, ModelError> {
    let (unit, log_modulus) = sys.det_scaled(w)?;
    let mut product = LogProduct::new();
    for r in known {
        product.mul(w - r);
    }
    let (u, l) = product.finish();
    Ok(Scaled {
        unit: unit * u.conj(),
        log_modulus: log_modulus - l,
    })
}

/// Largest accepted phase increment between samples [rad].
const MAX_PHASE_STEP: f64 = 0.5;
/// Largest accepted change of ln |g| between samples.
const MAX_LOG_MODULUS_STEP: f64 = 1.0;
/// Longest initial segment of a contour [1/s].
pub(crate) const MAX_SEGMENT: f64 = 250.0;
/// Segments near a branch point of the cut are at most this fraction of their distance to it.
const NEAR_BRANCH: f64 = 0.25;

/// Phase changes of a function along polylines by adaptive bisection. A segment is accepted when
/// the phase and the log-modulus change by less than [`MAX_PHASE_STEP`] and
/// [`MAX_LOG_MODULUS_STEP`] from each end to its midpoint (log g is analytic: a fast turn of the
/// phase comes with a fast change of |g| unless the sampling is already fine), and when it is
/// short against its distance to the branch points of the cut, where B and det M change on the
/// scale of that distance. Without that last rule a zero next to a branch point can turn the
/// phase by 2 pi between two samples that look alike (seen with a track mode 0.1 1/s inside the
/// region edge, 39 1/s above the branch point).
struct Contour<'a> {
    g: &'a dyn Fn(C64) -> Result<Scaled, ModelError>,
    branch_points: Vec<C64>,
    max_segment: f64,
    /// Every sample taken, with ln |g| there, where asked for ([`zeros_near_boundary`]).
    samples: Option<std::cell::RefCell<Vec<(C64, f64)>>>,
}

impl Contour<'_> {
    fn new<'a>(
        g: &'a dyn Fn(C64) -> Result<Scaled, ModelError>,
        cut: &Cut,
        max_segment: f64,
    ) -> Contour<'a> {
        let branch_points = match cut.gap {
            Some(gap) => vec![C64::new(cut.re_max, gap), C64::new(cut.re_max, -gap)],
            None => vec![C64::new(cut.re_max, 0.0)],
        };
        Contour {
            g,
            branch_points,
            max_segment,
            samples: None,
        }
    }

    /// g at w, logged where samples are asked for.
    fn sample(&self, w: C64) -> Result<Scaled, ModelError> {
        let v = (self.g)(w)?;
        if let Some(log) = &self.samples {
            log.borrow_mut().push((w, v.log_modulus));
        }
        Ok(v)
    }

    /// Distance from the segment [a, b] to the nearest branch point.
    fn clearance(&self, a: C64, b: C64) -> f64 {
        let d = b - a;
        self.branch_points
            .iter()
            .map(|p| {
                let t = (((p - a) * d.conj()).re / d.norm_sqr()).clamp(0.0, 1.0);
                (a + d * t - p).norm()
            })
            .fold(f64::MAX, f64::min)
    }

    fn phase_change(&self, path: &[C64]) -> Result<f64, ModelError> {
        let mut total = 0.0;
        for pair in path.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let pieces = ((b - a).norm() / self.max_segment).ceil().max(2.0) as usize;
            let mut za = a;
            let mut ga = self.sample(a)?;
            for k in 1..=pieces {
                let zb = a + (b - a) * (k as f64 / pieces as f64);
                let gb = self.sample(zb)?;
                total += self.segment(za, zb, ga, gb, 0)?;
                za = zb;
                ga = gb;
            }
        }
        Ok(total)
    }

    fn segment(
        &self,
        a: C64,
        b: C64,
        ga: Scaled,
        gb: Scaled,
        depth: u32,
    ) -> Result<f64, ModelError> {
        let m = 0.5 * (a + b);
        let gm = self.sample(m)?;
        let (phase1, modulus1) = gm.change_from(ga);
        let (phase2, modulus2) = gb.change_from(gm);
        let smooth = phase1.abs() <= MAX_PHASE_STEP
            && phase2.abs() <= MAX_PHASE_STEP
            && modulus1.abs() <= MAX_LOG_MODULUS_STEP
            && modulus2.abs() <= MAX_LOG_MODULUS_STEP;
        let short = (b - a).norm() <= NEAR_BRANCH * self.clearance(a, b);
        if smooth && short {
            return Ok(phase1 + phase2);
        }
        if depth > 48 || (b - a).norm() < 1e-10 * a.norm().max(1.0) {
            return Err(ModelError::CountFailed {
                reason: format!(
                    "a zero of det M lies on or extremely close to the contour near w = {m}"
                ),
            });
        }
        Ok(self.segment(a, m, ga, gm, depth + 1)? + self.segment(m, b, gm, gb, depth + 1)?)
    }
}

/// Winding number of det M / prod(w - known) along the region boundary: the zeros not yet found.
pub(crate) fn remaining_in_region<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    cut: &Cut,
    known: &[C64],
    max_segment: f64,
) -> Result<i64, ModelError> {
    Ok(count_on_boundary(sys, region, cut, known, max_segment)?.remaining)
}

/// The count along the region's boundary ([`remaining_in_region`]) with the samples it took,
/// from whose minima [`Boundary::zeros_at_minima`] starts Newton.
pub(crate) struct Boundary {
    pub remaining: i64,
    samples: Vec<(C64, f64)>,
}

impl Boundary {
    /// [`zeros_near_boundary`] from the count's own samples (the same deflated function along
    /// the same path, so no determinant is evaluated twice).
    pub(crate) fn zeros_at_minima<S: Characteristic>(
        &self,
        sys: &S,
        region: &SearchRegion,
        known: &[C64],
    ) -> Vec<C64> {
        zeros_at_minima(sys, region, known, &region.upper_boundary(), &self.samples)
    }
}

/// [`remaining_in_region`] keeping its samples.
pub(crate) fn count_on_boundary<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    cut: &Cut,
    known: &[C64],
    max_segment: f64,
) -> Result<Boundary, ModelError> {
    let g = |w: C64| deflated(sys, known, w);
    let mut contour = Contour::new(&g, cut, max_segment);
    contour.samples = Some(Default::default());
    let half = contour.phase_change(&region.upper_boundary())?;
    let samples = contour.samples.take().unwrap_or_default().into_inner();
    let n = half / std::f64::consts::PI;
    let rounded = n.round();
    if (n - rounded).abs() > 1e-3 {
        return Err(ModelError::CountFailed {
            reason: format!("non-integer winding number {n:.6} along the search-region boundary"),
        });
    }
    Ok(Boundary {
        remaining: rounded as i64,
        samples,
    })
}

/// Zeros near the region's boundary: Newton on the deflated determinant from each local
/// minimum of |g| along the boundary's edges, sampled as the count samples them (the samples
/// crowd where the phase turns fast, next to a zero just inside). A train's rail modes, which
/// no part alone has, lie within a few 1/s of the region's side along the cut, where the
/// subdivision's cells are held small by the branch points' rule and the subdivision is
/// slowest. Each returned zero is a converged zero inside the region and not yet known (with
/// its conjugate); whether any is still missing is for the count to say.
pub(crate) fn zeros_near_boundary<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    cut: &Cut,
    known: &[C64],
) -> Result<Vec<C64>, ModelError> {
    zeros_along(sys, region, cut, known, &region.upper_boundary())
}

/// As [`zeros_near_boundary`], from the minima along the vertical line `offset` 1/s inside the
/// region's side along the cut, from the real axis to the top: for the rail modes a little
/// further in (four coaches: 0.65 to 2.8 1/s), which the boundary's minima miss.
pub(crate) fn zeros_near_line<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    cut: &Cut,
    known: &[C64],
    offset: f64,
) -> Result<Vec<C64>, ModelError> {
    let x = region.re_left + offset;
    let path = [C64::new(x, 0.0), C64::new(x, region.im_max)];
    zeros_along(sys, region, cut, known, &path)
}

/// Newton from each local minimum of the deflated determinant's modulus along the polyline
/// `path` (horizontal and vertical edges), sampled adaptively as the count samples.
fn zeros_along<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    cut: &Cut,
    known: &[C64],
    path: &[C64],
) -> Result<Vec<C64>, ModelError> {
    let g = |w: C64| deflated(sys, known, w);
    let mut contour = Contour::new(&g, cut, MAX_SEGMENT);
    contour.samples = Some(Default::default());
    contour.phase_change(path)?;
    let samples = contour.samples.take().unwrap_or_default().into_inner();
    Ok(zeros_at_minima(sys, region, known, path, &samples))
}

/// Newton on the deflated determinant from each local minimum of |g| among `samples` on each
/// edge of `path` (horizontal and vertical edges).
fn zeros_at_minima<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    known: &[C64],
    path: &[C64],
    samples: &[(C64, f64)],
) -> Vec<C64> {
    let mut found: Vec<C64> = Vec::new();
    for edge in path.windows(2) {
        let (a, b) = (edge[0], edge[1]);
        // The edges are horizontal or vertical: a sample on one shares its coordinate exactly.
        let vertical = a.re == b.re;
        let mut on: Vec<(f64, C64, f64)> = samples
            .iter()
            .filter(|(w, _)| {
                let (lo, hi) = if vertical { (a.im, b.im) } else { (a.re, b.re) };
                let t = if vertical { w.im } else { w.re };
                let fixed = if vertical { w.re == a.re } else { w.im == a.im };
                fixed && t >= lo.min(hi) && t <= lo.max(hi)
            })
            .map(|&(w, l)| (if vertical { w.im } else { w.re }, w, l))
            .collect();
        on.sort_by(|x, y| x.0.total_cmp(&y.0));
        on.dedup_by(|x, y| x.0 == y.0);
        for k in 1..on.len().saturating_sub(1) {
            if !(on[k].2 < on[k - 1].2 && on[k].2 < on[k + 1].2) {
                continue;
            }
            let all: Vec<C64> = known.iter().chain(found.iter()).copied().collect();
            let Some(w) = newton_deflated(sys, &all, on[k].1, NEAR_BOUNDARY_STEPS) else {
                continue;
            };
            if region.contains(w) && all.iter().all(|r| (r - w).norm() > 1e-9 * w.norm()) {
                if w.im.abs() <= 1e-9 * w.norm() {
                    found.push(C64::new(w.re, 0.0));
                } else {
                    found.push(w);
                    found.push(w.conj());
                }
            }
        }
    }
    found
}

/// The number of zeros of det M / prod (w - known) in the square of half-width `half` about
/// `centre` (its winding number).
pub(crate) fn zeros_in_square<S: Characteristic>(
    sys: &S,
    cut: &Cut,
    centre: C64,
    half: f64,
    known: &[C64],
) -> Result<i64, ModelError> {
    let g = |w: C64| deflated(sys, known, w);
    let contour = Contour::new(&g, cut, half);
    let cell = [
        centre.re - half,
        centre.re + half,
        centre.im - half,
        centre.im + half,
    ];
    winding_in_cell(cell, &contour)
}

/// Winding number around a rectangle [x0, x1] x [y0, y1] (full contour).
fn winding_in_cell(cell: [f64; 4], contour: &Contour) -> Result<i64, ModelError> {
    let [x0, x1, y0, y1] = cell;
    let c = C64::new;
    let path = [c(x0, y0), c(x1, y0), c(x1, y1), c(x0, y1), c(x0, y0)];
    let n = contour.phase_change(&path)? / (2.0 * std::f64::consts::PI);
    let rounded = n.round();
    if (n - rounded).abs() > 1e-3 {
        return Err(ModelError::CountFailed {
            reason: format!("non-integer winding number {n:.6} around cell {cell:?}"),
        });
    }
    Ok(rounded as i64)
}

/// The cells' bottom edges tried in turn [1/s]: where a nearly real pair of zeros puts one on
/// the first (sixteen coaches: near -92.6 - 0.001i), the next.
const BELOW_AXIS: [f64; 3] = [-1e-3, -3.7e-4, -2.3e-3];

/// Locates the zeros the count says are missing: recursive subdivision of the upper half of
/// the region by winding numbers of the deflated function, then Newton from the cell centre.
/// Returns the new zeros (with their conjugates).
pub(crate) fn find_missing<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    cut: &Cut,
    known: &[C64],
    remaining: i64,
) -> Result<Vec<C64>, ModelError> {
    let mut result = Err(ModelError::CountFailed {
        reason: "no cells".into(),
    });
    for below in BELOW_AXIS {
        result = find_missing_below(sys, region, cut, known, remaining, below);
        if !matches!(result, Err(ModelError::CountFailed { .. })) {
            break;
        }
    }
    result
}

fn find_missing_below<S: Characteristic>(
    sys: &S,
    region: &SearchRegion,
    cut: &Cut,
    known: &[C64],
    mut remaining: i64,
    below: f64,
) -> Result<Vec<C64>, ModelError> {
    let mut found: Vec<C64> = Vec::new();
    let mut cells: Vec<([f64; 4], i64)> = Vec::new();
    {
        let g = |w: C64| deflated(sys, known, w);
        let contour = Contour::new(&g, cut, MAX_SEGMENT);
        for cell in region.upper_cells(below) {
            let n = winding_in_cell(cell, &contour)?;
            if n > 0 {
                cells.push((cell, n));
            }
        }
    }
    let mut budget = 400;
    while let Some((cell, n)) = cells.pop() {
        if remaining <= 0 {
            break;
        }
        budget -= 1;
        if budget == 0 {
            break;
        }
        let all: Vec<C64> = known.iter().chain(found.iter()).copied().collect();
        let g = |w: C64| deflated(sys, &all, w);
        let contour = Contour::new(&g, cut, MAX_SEGMENT);
        let [x0, x1, y0, y1] = cell;
        let centre = C64::new(0.5 * (x0 + x1), 0.5 * (y0 + y1).max(0.0));
        let size = (x1 - x0).max(y1 - y0);
        if n == 1 || size < 20.0 {
            if let Some(w) = newton_deflated(sys, &all, centre, 60) {
                let pad = 0.05 * size;
                let inside =
                    w.re >= x0 - pad && w.re <= x1 + pad && w.im >= y0 - pad && w.im <= y1 + pad;
                if inside
                    && region.contains(w)
                    && all.iter().all(|r| (r - w).norm() > 1e-9 * w.norm())
                {
                    let w = if w.im.abs() <= 1e-9 * w.norm() {
                        C64::new(w.re, 0.0)
                    } else {
                        w
                    };
                    found.push(w);
                    remaining -= 1;
                    if w.im != 0.0 {
                        found.push(w.conj());
                        remaining -= 1;
                    }
                    if n > 1 {
                        cells.push((cell, n - 1));
                    }
                    continue;
                }
            }
            if size < 1e-3 {
                // A cell this small that still holds n zeros the deflated Newton cannot
                // separate: a (nearly) multiple zero, n members within 1e-3 of each other.
                // Where the system can resolve the cluster (Newton on the eigenvalues of its
                // matrix), its members are taken, their conjugates as well.
                let cluster = sys.polish_cluster(centre, n as usize).filter(|ws| {
                    ws.iter()
                        .all(|w| (w - centre).norm() <= size && region.contains(*w))
                });
                match cluster {
                    Some(ws) => {
                        for w in ws {
                            found.push(w);
                            remaining -= 1;
                            if w.im.abs() > 1e-9 * w.norm() {
                                found.push(w.conj());
                                remaining -= 1;
                            }
                        }
                        continue;
                    }
                    None => break,
                }
            }
        }
        let (xm, ym) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        for sub in [
            [x0, xm, y0, ym],
            [xm, x1, y0, ym],
            [x0, xm, ym, y1],
            [xm, x1, ym, y1],
        ] {
            let k = winding_in_cell(sub, &contour)?;
            if k > 0 {
                cells.push((sub, k));
            }
        }
    }
    Ok(found)
}

/// Newton on det M / prod(w - known) from `start`, at most `steps` steps; `None` if it does not
/// converge. Converged
/// when a step is below 1e-15 relative, or below [`NOISE_FLOOR`] and no longer shrinking (the
/// rounding of the determinant reached: a freight wagon's carbody pitch with track.I 1 % above
/// the default cycled at 5e-15 to 8e-15 relative for sixty steps and was lost).
fn newton_deflated<S: Characteristic>(
    sys: &S,
    known: &[C64],
    start: C64,
    steps: usize,
) -> Option<C64> {
    let mut w = start;
    let mut last = f64::INFINITY;
    for _ in 0..steps {
        let ratio = newton_ratio(sys, w).ok()?;
        let repulsion: C64 = known.iter().map(|r| 1.0 / (w - r)).sum();
        let step = ratio / (1.0 - ratio * repulsion);
        if !(step.re.is_finite() && step.im.is_finite()) {
            return None;
        }
        w -= step;
        let size = step.norm() / w.norm().max(1.0);
        if size <= 1e-15 || (size <= NOISE_FLOOR && size > 0.25 * last) {
            return Some(w);
        }
        last = size;
    }
    None
}

/// Newton steps from a minimum along the boundary: from next to a zero it converges in a few;
/// a minimum that is no zero's is given up early.
const NEAR_BOUNDARY_STEPS: usize = 12;

/// Relative Newton step below which a step that no longer shrinks (by at least a factor of
/// four: quadratic convergence would square it) is the determinant's rounding, not progress.
const NOISE_FLOOR: f64 = 1e-13;

#[cfg(test)]
mod tests {
    use super::*;

    /// The phase is followed through values far below the smallest double's square root (a
    /// deflated determinant of four coaches is about 1e-169, where dividing two samples as
    /// complex numbers underflows), and beyond the range of doubles altogether.
    #[test]
    fn winding_numbers_hold_for_values_beyond_the_double_range() {
        let cut = Cut {
            re_max: -1e3,
            gap: None,
        };
        for log_scale in [-160.0f64, -300.0, -2000.0] {
            // g(w) = e^{log_scale} (w - 1)(w - 2i), sampled as a scaled number.
            let g = |w: C64| {
                let (unit, log_modulus) =
                    crate::system::unit_and_log((w - 1.0) * (w - C64::new(0.0, 2.0)));
                let mut s = Scaled { unit, log_modulus };
                s.log_modulus += log_scale;
                Ok(s)
            };
            let contour = Contour::new(&g, &cut, 1.0);
            assert_eq!(
                winding_in_cell([0.0, 3.0, -1.0, 1.0], &contour).expect("counted"),
                1,
                "{log_scale}"
            );
            assert_eq!(
                winding_in_cell([-3.0, 3.0, -3.0, 3.0], &contour).expect("counted"),
                2,
                "{log_scale}"
            );
        }
    }
}
