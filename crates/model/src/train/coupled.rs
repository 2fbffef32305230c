//! The spectrum of a train whose parts (vehicles, or vehicles joined by couplers) feel each
//! other only through the rail, started from the spectra of its parts: issue 10's "exploit the
//! structure" for the clusters of N near-equal zeros a train of N identical coaches has.
//!
//! **Why it works.** Switch off the rail's coupling between the parts (B(X_j - X_k, w) = 0 for
//! wheels j, k of different parts): the Schur complement S(w) of the characteristic matrix
//! onto the contacts ([`Train::log_det_on`]) becomes block diagonal, one block per part, and its
//! zeros are the union of the parts' own zeros, a part repeated r times giving r-fold zeros.
//! Switched back on, each r-fold zero z splits into a cluster of r (by about the coupling,
//! e^{-beta L} for parts L apart). To first order the members are z + delta for the eigenvalues
//! delta of the r x r pencil L^H S(z) R + delta L^H S'(z) R, with R and L the parts' right and
//! left null vectors of their blocks at z placed in the train's contacts.
//!
//! **Each member exactly.** From its first-order estimate, each member is refined by Newton on
//! the nonlinear eigenproblem S(w) f = 0, u^H f = 1 (nonlinear inverse iteration:
//! f <- S(w)^-1 S'(w) f, w <- w - 1 / (u^H f)), whose fixed points are exactly the w where S(w)
//! is singular, and which converges quadratically to a simple eigenvalue: each member is one,
//! even where the determinant's zero is nearly multiple (a coach's carbody bounce, four times
//! within 2.6e-5 of each other, cannot be separated on det S, whose rounding moves a four-fold
//! zero by its fourth root). The first solve, from the member's eigenvector of the pencil at
//! its estimate, picks that member's vector out.
//!
//! **The rail between the parts.** Its own modes (no part has them) lie within a few 1/s of the
//! region's side along the cut: Newton from the minima of the deflated determinant's modulus
//! along the region's boundary, then along lines parallel to that side while the count says
//! any are missing ([`crate::counting::zeros_near_boundary`]).
//!
//! **Nothing rests on it.** A member that does not converge, leaves the cluster or repeats
//! another is dropped; the argument principle then counts the region with every zero found
//! deflated, and the subdivision ([`crate::counting`]) finds what is missing. The vehicle
//! modes are the members of the parts' vehicle modes' clusters (each part's by its own rule,
//! for a coach the continuation from the rigid track); where not every one is resolved, the
//! least damped are taken, as before.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C64;

use super::{Element, Train, TrainSystem};
use crate::beam::MovingBeam;
use crate::counting::{
    remaining_in_region, zeros_in_square, zeros_near_boundary, zeros_near_line, MAX_SEGMENT,
};
use crate::error::ModelError;
use crate::spectrum::{complete, find_zeros, ModeKind, SearchRegion, VehicleSelection, Zeros};

/// A zero of the train found from a cluster, with its null vector of S (unit length).
struct Member {
    w: C64,
    vector: DVector<C64>,
}

impl Member {
    /// One zero found twice: the same w and the same vector. Members of a (nearly) repeated
    /// zero share w to 1e-13 relative in a train of identical coaches (the middle coaches'
    /// modes) but not their vectors, which are independent.
    fn same_as(&self, other: &Member) -> bool {
        (self.w - other.w).norm() <= DISTINCT * self.w.norm()
            && self.vector.dotc(&other.vector).norm() > 0.99
    }
}

/// A zero of one part, with its null vectors placed in the train's contacts.
struct Seed {
    w: C64,
    kind: ModeKind,
    /// Right and left null vectors of S(w) of the part, over the train's wheels.
    right: DVector<C64>,
    left: DVector<C64>,
}

/// Zeros of the parts closer than this (relative) form one cluster: identical parts' are
/// equal to rounding, and a part's own near-double zeros (identical bogies, 3e-8 apart in a
/// coach) split together.
const SAME_ZERO: f64 = 1e-4;
/// The most parts (vehicles, or vehicles joined by couplers) a train may have for its search
/// from nothing to be tried where the search from its vehicles fails.
const FROM_NOTHING_PARTS: usize = 4;

/// Rounds of [`zeros_near_boundary`] (four coaches: 34, 16, 6, then none).
const BOUNDARY_ROUNDS: usize = 6;
/// Distances from the region's side along the cut of the lines [`zeros_near_line`] searches
/// [1/s].
const LINE_OFFSETS: [f64; 4] = [0.7, 1.5, 3.0, 6.0];
/// Members of a cluster closer than this (relative) with the same vector are one zero found
/// twice.
const DISTINCT: f64 = 1e-9;

impl Train {
    /// Every zero of the region for a train of several parts: the parts' zeros resolved into
    /// their clusters (module docs), then the count and the subdivision for the rest.
    pub(super) fn zeros_from_parts(&self, sys: &TrainSystem) -> Result<Zeros, ModelError> {
        let beam = sys.beam;
        let region = SearchRegion::new(&beam.cut());
        let mut solved: Vec<(Train, Vec<(C64, ModeKind)>)> = Vec::new();
        // Whether every part's vehicle modes follow the rigid track (else the train's are its
        // least damped, as a part's would be).
        let mut rigid = true;
        let mut seeds: Vec<Seed> = Vec::new();
        for (_, wheels) in &self.blocks {
            let part = self.part(wheels);
            let k = match solved.iter().position(|(p, _)| same_part(p, &part)) {
                Some(k) => k,
                None => {
                    let part_sys = TrainSystem {
                        train: &part,
                        beam,
                        cache: Default::default(),
                    };
                    let z = find_zeros(&part_sys)?;
                    rigid &= z.selection == VehicleSelection::FromRigidTrack;
                    solved.push((part, z.zeros));
                    solved.len() - 1
                }
            };
            let (part, zeros) = &solved[k];
            for &(w, kind) in zeros {
                if w.im <= DISTINCT * w.norm() {
                    continue;
                }
                let Some((right, left)) = part.null_vectors(&beam, w) else {
                    continue;
                };
                let place = |v: &DVector<C64>| {
                    let mut x = DVector::<C64>::zeros(self.wheels.len());
                    for (a, &j) in wheels.iter().enumerate() {
                        x[j] = v[a];
                    }
                    x
                };
                seeds.push(Seed {
                    w,
                    kind,
                    right: place(&right),
                    left: place(&left),
                });
            }
        }
        seeds.sort_by(|a, b| a.w.im.total_cmp(&b.w.im).then(a.w.re.total_cmp(&b.w.re)));
        let mut clusters: Vec<Vec<Seed>> = Vec::new();
        for seed in seeds {
            match clusters
                .iter_mut()
                .find(|c| (c[0].w - seed.w).norm() <= SAME_ZERO * seed.w.norm())
            {
                Some(c) => c.push(seed),
                None => clusters.push(vec![seed]),
            }
        }
        let mut zeros: Vec<(C64, ModeKind)> = Vec::new();
        let mut accepted: Vec<Member> = Vec::new();
        for cluster in &clusters {
            for m in self.members(&beam, cluster).unwrap_or_default() {
                let w = m.w;
                let near = (w - cluster[0].w).norm() <= 1e-2 * cluster[0].w.norm() + 1.0;
                let twice = accepted.iter().any(|o| o.same_as(&m));
                let new = !twice || self.is_repeated(sys, &accepted, w);
                if near && new && w.im > DISTINCT * w.norm() && region.contains(w) {
                    zeros.push((w, cluster[0].kind));
                    zeros.push((w.conj(), cluster[0].kind));
                    accepted.push(m);
                }
            }
        }
        // A seed wrong in a way the checks above cannot see (one zero taken twice with
        // independent-looking vectors) makes the count disagree, and a sample on a zero stops
        // the count: then the search from nothing, where it takes seconds (four coaches:
        // 2.0-2.4 s); a longer train is refused with the reason (sixteen coaches' search from
        // nothing ran past ten minutes).
        self.complete_from(sys, zeros, rigid).or_else(|e| {
            if self.blocks.len() <= FROM_NOTHING_PARTS {
                find_zeros(sys)
            } else {
                Err(ModelError::TrainSpectrum {
                    reason: format!(
                        "the search from its {} vehicles failed ({e}), and the search from \
                         nothing is not tried beyond {FROM_NOTHING_PARTS} (it takes minutes)",
                        self.blocks.len()
                    ),
                })
            }
        })
    }

    /// The rest of [`Train::zeros_from_parts`] from the clusters' members: the rail's modes
    /// between the parts, the vehicle modes' rule, the count.
    fn complete_from(
        &self,
        sys: &TrainSystem,
        mut zeros: Vec<(C64, ModeKind)>,
        rigid: bool,
    ) -> Result<Zeros, ModelError> {
        let beam = sys.beam;
        let region = SearchRegion::new(&beam.cut());
        let vehicle = zeros.iter().filter(|z| z.1 == ModeKind::Vehicle).count();
        // The rail's own modes between the parts, next to the cut: from the boundary's
        // minima, again with each round's deflated (a zero found uncovers its neighbour's).
        for _ in 0..BOUNDARY_ROUNDS {
            let known: Vec<C64> = zeros.iter().map(|z| z.0).collect();
            let near = zeros_near_boundary(sys, &region, &beam.cut(), &known)?;
            if near.is_empty() {
                break;
            }
            zeros.extend(near.into_iter().map(|w| (w, ModeKind::Track)));
        }
        // Those a little further in, from lines parallel to the side, while the count says
        // any are missing.
        for offset in LINE_OFFSETS {
            let known: Vec<C64> = zeros.iter().map(|z| z.0).collect();
            let cut = beam.cut();
            if remaining_in_region(sys, &region, &cut, &known, MAX_SEGMENT)? <= 0 {
                break;
            }
            let near = zeros_near_line(sys, &region, &cut, &known, offset)?;
            zeros.extend(near.into_iter().map(|w| (w, ModeKind::Track)));
        }
        // Every degree of freedom has two rigid-track eigenvalues (the first-order form).
        let selection = if rigid && vehicle == 2 * self.dofs.len() {
            VehicleSelection::FromVehicles
        } else {
            for z in zeros.iter_mut() {
                z.1 = ModeKind::Track;
            }
            VehicleSelection::LeastDamped {
                reason: if rigid {
                    format!("{vehicle} of its vehicles' vehicle modes resolved in the clusters")
                } else {
                    "a vehicle's own are its least damped".to_string()
                },
            }
        };
        complete(sys, zeros, selection)
    }

    /// Whether w, found again with the vector of a member already taken, is a zero of higher
    /// multiplicity than the members taken there: the argument principle on a square of
    /// 1e-6 |w| about it, those members deflated. (The middle coaches of four share some
    /// zeros to 1e-13, with one null vector each time.)
    fn is_repeated(&self, sys: &TrainSystem, accepted: &[Member], w: C64) -> bool {
        let half = 1e-6 * w.norm();
        let inside: Vec<C64> = accepted
            .iter()
            .map(|m| m.w)
            .filter(|o| (o - w).norm() <= 2.0 * half)
            .collect();
        zeros_in_square(sys, &sys.beam.cut(), w, half, &inside).is_ok_and(|n| n > 0)
    }

    /// The train reduced to the connected part with `wheels` (one of [`Train::blocks`]): its
    /// degrees of freedom, elements and wheels alone on the rail.
    fn part(&self, wheels: &[usize]) -> Train {
        let (dofs, _) = self
            .blocks
            .iter()
            .find(|b| b.1 == wheels)
            .expect("one of the blocks");
        let local = |d: usize| dofs.iter().position(|&x| x == d);
        let pick = |v: &[f64]| dofs.iter().map(|&d| v[d]).collect::<Vec<f64>>();
        let ends = |e: &[(usize, f64)]| {
            e.iter()
                .map(|&(d, c)| local(d).map(|l| (l, c)))
                .collect::<Option<Vec<_>>>()
        };
        let elements = self
            .elements
            .iter()
            .filter_map(|e| {
                Some(Element {
                    name: e.name.clone(),
                    upper: ends(&e.upper)?,
                    lower: ends(&e.lower)?,
                    stiffness: e.stiffness,
                    damping: e.damping,
                })
            })
            .collect();
        let sub = |m: &DMatrix<f64>| {
            DMatrix::from_fn(dofs.len(), dofs.len(), |a, b| m[(dofs[a], dofs[b])])
        };
        let vehicles: std::collections::BTreeSet<&str> = dofs
            .iter()
            .map(|&d| self.dofs[d].split('.').next().unwrap_or_default())
            .collect();
        let mut part = Train {
            dofs: dofs.iter().map(|&d| self.dofs[d].clone()).collect(),
            inertia: pick(&self.inertia),
            gravity_mass: pick(&self.gravity_mass),
            drag: pick(&self.drag),
            elements,
            wheels: wheels.iter().map(|&j| self.wheels[j].clone()).collect(),
            wheel_x: wheels.iter().map(|&j| self.wheel_x[j]).collect(),
            wheel_dof: wheels
                .iter()
                .map(|&j| local(self.wheel_dof[j]).expect("the part's wheelset"))
                .collect(),
            contact: wheels.iter().map(|&j| self.contact[j]).collect(),
            vehicles: vehicles.len(),
            k_matrix: sub(&self.k_matrix),
            c_matrix: sub(&self.c_matrix),
            blocks: Vec::new(),
            separations: (Vec::new(), Vec::new()),
        };
        part.blocks = part.connected_parts();
        part.separations = super::distinct_separations(&part.wheel_x);
        part
    }

    /// Right and left null vectors of S(w) (the singular vectors of its smallest singular
    /// value); None where P is singular at w.
    fn null_vectors(&self, beam: &MovingBeam, w: C64) -> Option<(DVector<C64>, DVector<C64>)> {
        let (_, s) = self.schur_on(beam, w).ok()??;
        let svd = s.svd(true, true);
        let k = svd.singular_values.imin();
        let right = svd.v_t?.row(k).adjoint();
        let left = svd.u?.column(k).into_owned();
        Some((right, left))
    }

    /// S(w) and its derivative (a forward difference, 1e-7 relative: Newton's fixed points do
    /// not depend on it, only its speed).
    fn schur_and_slope(&self, beam: &MovingBeam, w: C64) -> Option<(DMatrix<C64>, DMatrix<C64>)> {
        let (_, s) = self.schur_on(beam, w).ok()??;
        let h = 1e-7 * w.norm().max(1.0);
        let (_, s_h) = self.schur_on(beam, w + h).ok()??;
        let slope = (s_h - &s) / C64::new(h, 0.0);
        Some((s, slope))
    }

    /// The members of one cluster (module docs): first-order estimates from the pencil of the
    /// parts' null vectors, each refined by nonlinear inverse iteration. None where the
    /// pencil is singular.
    fn members(&self, beam: &MovingBeam, cluster: &[Seed]) -> Option<Vec<Member>> {
        let n = self.wheels.len();
        let r = cluster.len();
        let z = cluster[0].w;
        let right = DMatrix::from_fn(n, r, |i, a| cluster[a].right[i]);
        let left = DMatrix::from_fn(n, r, |i, a| cluster[a].left[i]);
        let (s, slope) = self.schur_and_slope(beam, z)?;
        let a = left.adjoint() * &s * &right;
        let b = left.adjoint() * &slope * &right;
        let pencil = b.lu().solve(&a)?;
        let offsets =
            nalgebra::linalg::Schur::try_new(pencil.clone(), f64::EPSILON, 0)?.eigenvalues()?;
        // Each offset's eigenvector of the pencil by one step of inverse iteration (from a
        // generic vector: the symmetric sum would miss every antisymmetric member), placed in
        // the contacts: the member's vector to first order.
        let generic = DVector::from_fn(r, |a, _| {
            C64::new(1.0 + 0.37 * a as f64, 0.61 * (a * a) as f64)
        });
        let size = pencil.norm();
        Some(
            offsets
                .iter()
                .filter_map(|&d| {
                    let shift = d + 1e-10 * (d.norm() + size);
                    let shifted = &pencil - DMatrix::<C64>::identity(r, r) * shift;
                    let c = shifted.lu().solve(&generic)?;
                    self.refine(beam, z - d, &(&right * c))
                })
                .collect(),
        )
    }

    /// Nonlinear inverse iteration on S(w) f = 0 from w0, its first vector S(w0)^-1 S'(w0)
    /// `start`; the converged w and f, or None.
    fn refine(&self, beam: &MovingBeam, w0: C64, start: &DVector<C64>) -> Option<Member> {
        let (s, slope) = self.schur_and_slope(beam, w0)?;
        let mut f = s.lu().solve(&(slope * start))?;
        let u = &f / C64::new(f.norm_squared(), 0.0);
        let mut w = w0;
        for _ in 0..30 {
            let (s, slope) = self.schur_and_slope(beam, w)?;
            let y = s.lu().solve(&(slope * &f))?;
            let uy = u.dotc(&y);
            let step = 1.0 / uy;
            if !(step.re.is_finite() && step.im.is_finite()) {
                return None;
            }
            w -= step;
            f = y / uy;
            if step.norm() <= 1e-13 * w.norm().max(1.0) {
                let vector = f.normalize();
                return Some(Member { w, vector });
            }
        }
        None
    }
}

/// Whether two parts are the same up to a shift along the train (their zeros are then the
/// same: B depends on the wheels' separations only).
fn same_part(a: &Train, b: &Train) -> bool {
    let same = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
    let all =
        |x: &[f64], y: &[f64]| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(*p, *q));
    let relative = |t: &Train| {
        t.wheel_x
            .iter()
            .map(|x| x - t.wheel_x[0])
            .collect::<Vec<f64>>()
    };
    let (ra, rb) = (relative(a), relative(b));
    // Matrices to rounding of their largest entry (a pitch's coupling to its bounce cancels to
    // 0 in one coach and to 4e-9 of 8e6 in the next, placed 26 m further).
    let matrix = |x: &DMatrix<f64>, y: &DMatrix<f64>| {
        x.shape() == y.shape() && (x - y).amax() <= 1e-12 * x.amax().max(y.amax())
    };
    all(&a.inertia, &b.inertia)
        && a.wheel_dof == b.wheel_dof
        && a.contact == b.contact
        && ra.len() == rb.len()
        && ra.iter().zip(&rb).all(|(p, q)| (p - q).abs() <= 1e-9)
        && matrix(&a.k_matrix, &b.k_matrix)
        && matrix(&a.c_matrix, &b.c_matrix)
}
