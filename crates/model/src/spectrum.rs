//! The complex frequencies: every zero of det M(w) in the search region, counted by the
//! argument principle, with mode vectors, and the eight vehicle modes among them.
//!
//! **Search region.** B(eta, w) is analytic off the cut (see [`Cut`]). The region is the
//! rectangle `re_cut + 0.5 <= Re w <= 300`, `|Im w| <= 4000` (about 640 Hz), and, when the cut
//! has a gap around the real axis (underdamped foundation below the gap-closing speed), the
//! channel through that gap, `2 re_cut - 300 <= Re w <= re_cut + 0.5`, `|Im w| <= G - 0.5`: the
//! mirror image of the rectangle's width through the line of the cut. With light foundation
//! damping the vehicle modes lie left of the cut line, inside the channel.
//!
//! **Vehicle modes (the paper's w_1..w_8).** The zeros that continue from the eight eigenvalues
//! of the vehicle on a rigid track as the track is made stiffer: with the bending stiffness E I
//! and the foundation stiffness s divided by epsilon (mass and damping kept), B -> 0 as
//! epsilon -> 0 and the zeros of det M are the eigenvalues of the 4-DOF vehicle on its contact
//! springs. They are followed (simultaneous Newton with Aberth's repulsion, adaptive steps in
//! log epsilon) from epsilon = 1e-6 to 1. The gap of the cut grows like epsilon^(-1/2), so the
//! paths start on the principal sheet; a path that crosses the cut or ends outside the region
//! means that vehicle mode does not exist there: an error. (Dividing every track property by
//! epsilon instead keeps the cut fixed, but then the wheelset modes, which start at 230 Hz above
//! the cut-on frequency of the rail, cross the cut on their way down to 47 Hz.) Every other zero
//! is a track mode.
//!
//! **Count.** The number of zeros in the region is the winding number of det M along its
//! boundary. det M is real on the real axis and M(conj w) = conj M(w), so the phase change
//! along the upper half of the boundary is half the total. The function followed is det M
//! divided by prod (w - w_j) over the zeros already found: its winding number must be zero.
//! Phase increments are kept below 0.5 rad by adaptive bisection with a midpoint check.

use num_complex::Complex64 as C64;

use super::beam::Cut;
use super::counting::{count_on_boundary, find_missing, zeros_near_line, MAX_SEGMENT};
use super::error::ModelError;
use super::params::Params;
use super::system::{Characteristic, ModeShape, System};
use super::tracking::{follow_clusters_from_rigid_track, follow_from_rigid_track, has_clusters};

/// Right edge of the search region [1/s] (unstable modes up to this growth rate are found).
pub const RE_MAX: f64 = 300.0;
/// Half-height of the search region [1/s] (about 640 Hz).
pub const IM_MAX: f64 = 4000.0;
/// Distance kept from the cut [1/s].
pub const CUT_MARGIN: f64 = 0.5;

/// The region in which zeros are searched and counted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchRegion {
    /// Left edge of the main rectangle, the cut's real part plus [`CUT_MARGIN`] [1/s].
    pub re_left: f64,
    /// Right edge [1/s].
    pub re_right: f64,
    /// |Im w| bound of the main rectangle [1/s].
    pub im_max: f64,
    /// The channel through the gap of the cut, if there is one.
    pub channel: Option<Channel>,
}

/// The part of the region left of the cut line, reached through the gap around the real axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    /// Left edge [1/s].
    pub re_left: f64,
    /// |Im w| bound: the gap half-width minus [`CUT_MARGIN`], at most [`IM_MAX`] [1/s].
    pub half_height: f64,
}

/// Whether a zero is one of the paper's eight vehicle modes or a track mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeKind {
    Vehicle,
    Track,
}

impl ModeKind {
    pub fn as_str(self) -> &'static str {
        match self {
            ModeKind::Vehicle => "vehicle",
            ModeKind::Track => "track",
        }
    }
}

/// One zero of det M with its mode vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Complex frequency w [1/s].
    pub w: C64,
    pub kind: ModeKind,
    pub shape: ModeShape,
}

impl Mode {
    /// Damped natural frequency |Im w| / (2 pi) [Hz].
    pub fn hz(&self) -> f64 {
        self.w.im.abs() / (2.0 * std::f64::consts::PI)
    }

    /// Damping ratio -Re w / |w| (negative for a growing mode).
    pub fn damping_ratio(&self) -> f64 {
        -self.w.re / self.w.norm()
    }
}

/// All zeros of det M in the search region.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Critical velocity of the undamped beam [m/s].
    pub critical_velocity: f64,
    pub cut: Cut,
    pub region: SearchRegion,
    /// Every zero, sorted by |Im w| then Im w; vehicle and track modes.
    pub modes: Vec<Mode>,
    /// The argument-principle count over the region (equal to `modes.len()`).
    pub count: usize,
    /// How the vehicle modes were identified.
    pub selection: VehicleSelection,
}

/// How the eight vehicle modes were identified (module docs).
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleSelection {
    /// Continued from the rigid-track eigenvalues: the paper's w_1..w_8.
    FromRigidTrack,
    /// The continuation left the principal sheet (near and above the critical velocity a
    /// vehicle mode's path runs into the cut): the eight least damped zeros are taken instead.
    LeastDamped { reason: String },
    /// A train whose parts feel each other only through the rail: each part's vehicle modes
    /// (by that part's own rule), each resolved into the cluster its copies in the train split
    /// into (train/coupled.rs).
    FromVehicles,
}

impl SearchRegion {
    pub fn new(cut: &Cut) -> SearchRegion {
        let re_left = cut.re_max + CUT_MARGIN;
        let channel = cut.gap.filter(|g| *g > 2.0 * CUT_MARGIN).map(|g| Channel {
            re_left: 2.0 * cut.re_max - RE_MAX,
            half_height: g - CUT_MARGIN,
        });
        SearchRegion {
            re_left,
            re_right: RE_MAX,
            im_max: IM_MAX,
            channel,
        }
    }

    pub fn contains(&self, w: C64) -> bool {
        let main = w.re >= self.re_left && w.re <= self.re_right && w.im.abs() <= self.im_max;
        let chan = self.channel.is_some_and(|c| {
            w.re >= c.re_left && w.re <= self.re_left && w.im.abs() <= c.half_height
        });
        main || chan
    }

    /// The upper half of the boundary, counter-clockwise from the real axis on the right edge to
    /// the real axis on the left edge.
    pub(crate) fn upper_boundary(&self) -> Vec<C64> {
        let c = C64::new;
        let mut path = vec![
            c(self.re_right, 0.0),
            c(self.re_right, self.im_max),
            c(self.re_left, self.im_max),
        ];
        match self.channel {
            Some(ch) => {
                if ch.half_height < self.im_max {
                    path.push(c(self.re_left, ch.half_height));
                }
                path.push(c(ch.re_left, ch.half_height));
                path.push(c(ch.re_left, 0.0));
            }
            None => path.push(c(self.re_left, 0.0)),
        }
        path
    }

    /// Rectangles covering the upper half of the region, their bottom edges `below` (< 0) just
    /// below the real axis, so that real zeros lie inside.
    pub(crate) fn upper_cells(&self, below: f64) -> Vec<[f64; 4]> {
        let mut cells = vec![[self.re_left, self.re_right, below, self.im_max]];
        if let Some(ch) = self.channel {
            cells.push([ch.re_left, self.re_left, below, ch.half_height]);
        }
        cells
    }
}

impl Spectrum {
    /// Finds and counts every zero in the search region and identifies the vehicle modes.
    pub fn solve(params: &Params) -> Result<Spectrum, ModelError> {
        params.validate()?;
        let sys = System::new(params);
        let Zeros {
            zeros,
            selection,
            cut,
            region,
        } = find_zeros(&sys)?;
        let mut modes = zeros
            .into_iter()
            .map(|(w, kind)| {
                Ok(Mode {
                    w,
                    kind,
                    shape: sys.mode_shape(w)?,
                })
            })
            .collect::<Result<Vec<Mode>, ModelError>>()?;
        modes.sort_by(|a, b| {
            (a.w.im.abs(), a.w.im, a.w.re)
                .partial_cmp(&(b.w.im.abs(), b.w.im, b.w.re))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        Ok(Spectrum {
            selection,
            critical_velocity: sys.beam.critical_velocity(),
            cut,
            region,
            count: modes.len(),
            modes,
        })
    }

    /// The eight vehicle modes, in the order of [`Spectrum::modes`].
    pub fn vehicle_modes(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| m.kind == ModeKind::Vehicle)
    }

    /// Whether any zero grows (Re w > 0): the moving vehicle is unstable.
    pub fn is_unstable(&self) -> bool {
        self.modes.iter().any(|m| m.w.re > 0.0)
    }
}

/// Every zero of a system in its search region, counted, the vehicle modes marked.
pub(crate) struct Zeros {
    pub zeros: Vec<(C64, ModeKind)>,
    pub selection: VehicleSelection,
    pub cut: Cut,
    pub region: SearchRegion,
}

/// The search of [`Spectrum::solve`] for any system (the paper's wagon, any configuration):
/// the vehicle modes continued from the rigid track, then every other zero the argument
/// principle says the region holds, until the count and the zeros found agree.
pub(crate) fn find_zeros<S: Characteristic>(sys: &S) -> Result<Zeros, ModelError> {
    let region = SearchRegion::new(&sys.beam().cut());
    // Newton on the determinant from each rigid-track eigenvalue (the wagon), else whole
    // clusters by successive linear problems (identical bogies and coaches); the clusters
    // first where the rigid track has near-equal eigenvalues (Newton alone then fails: the
    // coach's in 2.4 ms spent for nothing).
    let clusters = sys.follows_clusters() && has_clusters(&sys.rigid_track_eigenvalues());
    let followed = if clusters {
        follow_clusters_from_rigid_track(sys, &region)
            .or_else(|_| follow_from_rigid_track(sys, &region))
    } else {
        follow_from_rigid_track(sys, &region).or_else(|e| match e {
            ModelError::TooFewVehicleModes { .. } if sys.follows_clusters() => {
                follow_clusters_from_rigid_track(sys, &region).map_err(|_| e)
            }
            e => Err(e),
        })
    };
    let (vehicle, selection) = match followed {
        Ok(v) => (v, VehicleSelection::FromRigidTrack),
        Err(ModelError::TooFewVehicleModes { detail, .. }) => {
            (Vec::new(), VehicleSelection::LeastDamped { reason: detail })
        }
        Err(e) => return Err(e),
    };
    let zeros: Vec<(C64, ModeKind)> = vehicle.iter().map(|w| (*w, ModeKind::Vehicle)).collect();
    complete(sys, zeros, selection)
}

/// Distances from the region's side along the cut of the lines [`complete`] searches last
/// [1/s].
const LINE_OFFSETS: [f64; 10] = [0.35, 0.7, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0];

/// Rounds of the count and the search in [`complete`] (each of the boundary's minima or of the
/// subdivision, or a finer count).
const ROUNDS: usize = 16;

/// The rest of [`find_zeros`] from zeros already known (with their kinds): every other zero
/// the argument principle says the region holds, until the count and the zeros found agree;
/// where the vehicle modes are not identified (`LeastDamped`), the least damped marked.
pub(crate) fn complete<S: Characteristic>(
    sys: &S,
    mut zeros: Vec<(C64, ModeKind)>,
    selection: VehicleSelection,
) -> Result<Zeros, ModelError> {
    let cut = sys.beam().cut();
    let region = SearchRegion::new(&cut);
    let vehicle_count = sys.rigid_track_eigenvalues().len();
    // The count is repeated with every new zero deflated; a negative remainder means an
    // earlier count missed a 2 pi turn, so the contour is sampled four times finer.
    let mut count = zeros.len() as i64;
    let mut max_segment = if zeros.is_empty() {
        0.2 * MAX_SEGMENT
    } else {
        MAX_SEGMENT
    };
    for _round in 0..ROUNDS {
        let known: Vec<C64> = zeros.iter().map(|z| z.0).collect();
        let boundary = count_on_boundary(sys, &region, &cut, &known, max_segment)?;
        let remaining = boundary.remaining;
        count = known.len() as i64 + remaining;
        if remaining == 0 {
            // Confirmed by a second count, its segments half as long (its samples include the
            // first's): the adaptive sampling can step over a phase turn, and then the count
            // agrees with a search that missed zeros (sixteen coaches: 828 counted and found,
            // 832 at every finer sampling, each a zero to rounding: the smallest singular
            // value 1e-16 of the largest). Where they differ the finer one is followed.
            if max_segment / 2.0 < MAX_SEGMENT / 64.0
                || count_on_boundary(sys, &region, &cut, &known, max_segment / 2.0)?.remaining == 0
            {
                break;
            }
            max_segment /= 2.0;
            continue;
        }
        // Zeros missing: first Newton from the minima of |g| among the count's own samples
        // (a single vehicle's rail modes lie next to the region's side along the cut, where
        // the subdivision is slowest: the coach's four in 1.7 ms against 7.6 ms), then the
        // count again; the subdivision only where those find none.
        if remaining > 0 {
            let near = boundary.zeros_at_minima(sys, &region, &known);
            if !near.is_empty() {
                zeros.extend(near.into_iter().map(|w| (w, ModeKind::Track)));
                continue;
            }
        }
        if remaining < 0 {
            if max_segment > MAX_SEGMENT / 64.0 {
                max_segment /= 4.0;
                continue;
            }
            return Err(ModelError::RootCountMismatch {
                expected: count,
                found: known.len(),
            });
        }
        let mut found = find_missing(sys, &region, &cut, &known, remaining)?;
        // Where the subdivision finds none (its cells along the cut side are held small by the
        // branch points' rule, and its budget ends), Newton from the minima along lines
        // parallel to that side, where the rail's modes between a train's parts crowd
        // (sixteen coaches: the last pair, 6.5 1/s inside, from the line 1.5 1/s in).
        if found.is_empty() {
            for offset in LINE_OFFSETS {
                found = zeros_near_line(sys, &region, &cut, &known, offset)?;
                if !found.is_empty() {
                    break;
                }
            }
        }
        // Zeros the count says are there but the search cannot find: the count may have missed
        // turns of the phase as it can the other way (two coaches on a soft, heavy track: 8
        // counted at the coarsest sampling, 0 at every finer one), so it is repeated four times
        // finer before the search gives up.
        if found.is_empty() && max_segment > MAX_SEGMENT / 64.0 {
            max_segment /= 4.0;
            continue;
        }
        zeros.extend(found.into_iter().map(|w| (w, ModeKind::Track)));
    }
    if let VehicleSelection::LeastDamped { reason } = &selection {
        if sys.needs_every_vehicle_mode() || zeros.len() >= vehicle_count {
            select_least_damped(&mut zeros, vehicle_count, reason)?;
        }
    }
    if count != zeros.len() as i64 {
        return Err(ModelError::RootCountMismatch {
            expected: count,
            found: zeros.len(),
        });
    }
    Ok(Zeros {
        zeros,
        selection,
        cut,
        region,
    })
}

/// Marks the `n` zeros with the largest real part as the vehicle modes (eight for the paper's
/// wagon); an error if there are fewer than n or the n-th and the next are a conjugate pair (no
/// conjugate-closed choice).
fn select_least_damped(
    zeros: &mut [(C64, ModeKind)],
    n: usize,
    reason: &str,
) -> Result<(), ModelError> {
    if zeros.len() < n {
        return Err(ModelError::TooFewVehicleModes {
            found: zeros.len(),
            detail: format!(
                "{reason}; the search region holds only {} zeros in all",
                zeros.len()
            ),
        });
    }
    zeros.sort_by(|a, b| b.0.re.total_cmp(&a.0.re).then(a.0.im.total_cmp(&b.0.im)));
    if zeros.len() > n
        && (zeros[n - 1].0 - zeros[n].0.conj()).norm() < 1e-9 * zeros[n - 1].0.norm()
        && zeros[n - 1].0.im != 0.0
    {
        return Err(ModelError::TooFewVehicleModes {
            found: n - 1,
            detail: format!(
                "{reason}; the least damped zero number {n}, {}, has its conjugate next",
                zeros[n - 1].0
            ),
        });
    }
    for (k, z) in zeros.iter_mut().enumerate() {
        z.1 = if k < n {
            ModeKind::Vehicle
        } else {
            ModeKind::Track
        };
    }
    Ok(())
}
