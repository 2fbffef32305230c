//! The coupled track-vehicle system in the frequency domain: the pole-free characteristic
//! matrix whose determinant vanishes at the complex frequencies (the paper's eqs. (12)-(13)),
//! the mode vectors, and the vehicle on a rigid track.
//!
//! A mode z_0, psi, Z_i, F_i ~ e^{w t} satisfies (z positive down, L_1 = l1, L_2 = -l2,
//! z_i = z_0 - L_i psi, suspension force S_i = (s_i + k_i w)(z_i - Z_i), contact force F_i):
//!
//! ```text
//! carbody bounce (2):  m w^2 z_0 + S_1 + S_2 = 0
//! carbody pitch  (3):  Theta w^2 psi - L_1 S_1 - L_2 S_2 = 0
//! wheelset i     (1):  m_i w^2 Z_i - S_i + F_i = 0
//! contact i      (1):  F_i - (s_H + k_H w) (Z_i - sum_j B(L_i - L_j, w) F_j) = 0
//! ```
//!
//! The last row is eq. (12) with the misprint of NOTES.md corrected (the contact acts on the
//! wheelset amplitude zeta_ik). Keeping z_0, psi, Z_i and F_i as unknowns leaves every entry a
//! polynomial in w except the B terms, so det M(w) has no poles: the argument principle counts
//! exactly its zeros. (Eliminating Z_i and F_i as the paper does introduces the poles
//! w = -s_i/k_i of C(w).) The unknowns are scaled to lengths, x = [z_0, psi l, Z_1, Z_2, F_1/s_H,
//! F_2/s_H] with l = L/2, and the rows to accelerations (first four) and lengths (last two).

use nalgebra::{DMatrix, SMatrix};
use num_complex::Complex64 as C64;

use super::beam::{Factored, MovingBeam};
use super::error::ModelError;
use super::params::Params;

/// Size of the characteristic matrix.
pub const N: usize = 6;

/// The constants of the coupled system that the characteristic matrix needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct System {
    pub beam: MovingBeam,
    /// Oriented lengths L_1 = l1, L_2 = -l2 [m].
    pub lengths: [f64; 2],
    /// Axle base L = l1 + l2 [m].
    pub axle_base: f64,
    /// Pitch scaling length l = L/2 [m].
    ell: f64,
    pub m: f64,
    pub theta: f64,
    pub m_w: [f64; 2],
    pub s_w: [f64; 2],
    pub k_w: [f64; 2],
    pub s_h: f64,
    pub k_h: f64,
}

/// Amplitudes of one mode: carbody points z_i (xi_ik of the paper), wheelsets Z_i (zeta_ik),
/// contact forces F_i (c_ik of eq. (10)) and rail deflection under the wheels A_k(L_i).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeShape {
    /// Carbody displacement over wheelset i, xi_ik [m].
    pub xi: [C64; 2],
    /// Wheelset displacement, zeta_ik [m].
    pub zeta: [C64; 2],
    /// Contact force, c_ik [N].
    pub force: [C64; 2],
    /// Rail deflection under wheel i, A_k(L_i) [m].
    pub rail: [C64; 2],
}

/// The beam's Green's function at the three wheel separations a system needs:
/// B(0), B(L_1 - L_2) = B(L), B(L_2 - L_1) = B(-L).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelGreens {
    pub b0: C64,
    pub b_ahead: C64,
    pub b_behind: C64,
}

impl WheelGreens {
    /// B(L_i - L_j, w) for wheels i, j.
    pub fn get(&self, i: usize, j: usize) -> C64 {
        match (i, j) {
            (0, 1) => self.b_ahead,
            (1, 0) => self.b_behind,
            _ => self.b0,
        }
    }
}

/// What the spectrum's search (counting.rs, tracking.rs) needs of a coupled system: its
/// characteristic function, the same system on a track stiffened by 1/epsilon, the eigenvalues
/// on a rigid track the vehicle modes continue from, and its moving beam (the cut). The paper's
/// wagon ([`System`]) and any configuration ([`crate::train::TrainSystem`]) are searched by the
/// same code.
pub trait Characteristic: Sized {
    fn det(&self, w: C64) -> Result<C64, ModelError>;
    /// det as a unit phase factor and the logarithm of its modulus: a long train's determinant
    /// leaves the range of doubles (sixteen coaches' vehicle blocks alone reach 1e-330 near
    /// the real axis), its phase and its ratios do not.
    fn det_scaled(&self, w: C64) -> Result<(C64, f64), ModelError> {
        Ok(unit_and_log(self.det(w)?))
    }
    /// The Newton ratio det / det' ([`det_newton_ratio`]).
    fn newton_ratio(&self, w: C64) -> Result<C64, ModelError> {
        det_newton_ratio(self, w)
    }
    /// det at K nearby points (a Newton ratio's two, a pair step's three): [`Characteristic::det`]
    /// at each, the first exactly so; a system may share work between them (the wagon on a
    /// layered track continues the first point's roots of N to the others).
    fn dets<const K: usize>(&self, ws: [C64; K]) -> Result<[C64; K], ModelError> {
        let mut out = [C64::new(0.0, 0.0); K];
        for (o, w) in out.iter_mut().zip(ws) {
            *o = self.det(w)?;
        }
        Ok(out)
    }
    fn stiffened(&self, epsilon: f64) -> Self;
    fn rigid_track_eigenvalues(&self) -> Vec<C64>;
    fn beam(&self) -> &MovingBeam;
    /// Whether every rigid-track eigenvalue must have its zero in the region (the paper's
    /// free response needs all eight of the wagon's). A general configuration's may leave it
    /// (a mode radiating into the rail); its zeros are then all the region holds.
    fn needs_every_vehicle_mode(&self) -> bool {
        true
    }
    /// The `n` zeros of a cluster near `w` found by Newton on the characteristic matrix's
    /// eigenvalues rather than on its determinant (the k-th follows the eigenvalue k-th nearest
    /// zero at `w`): each eigenvalue has a simple zero where the determinant has a (nearly)
    /// multiple one (identical subsystems coupled only through the rail). None where not
    /// provided or not converged.
    fn polish_cluster(&self, _w: C64, _n: usize) -> Option<Vec<C64>> {
        None
    }
    /// The method of successive linear problems about `c`: T(c + d) ~ T(c) + d T'(c) for the
    /// characteristic matrix T, so the zeros near c are c - nu for the eigenvalues nu of
    /// T'(c)^-1 T(c), returned nearest zero first. Every member of a cluster at once, each a
    /// simple zero of its eigenvalue where the determinant's is (nearly) multiple. None where
    /// not provided (the wagon's determinant is not formed from a matrix) or singular.
    fn linear_offsets(&self, _c: C64) -> Option<Vec<C64>> {
        None
    }
    /// [`Characteristic::linear_offsets`] for the clusters' continuation, where each step needs
    /// only its tolerance (a system may take a cheaper linearisation there); the same by
    /// default.
    fn continuation_offsets(&self, c: C64) -> Option<Vec<C64>> {
        self.linear_offsets(c)
    }
    /// Whether the vehicle modes are followed from the rigid track cluster by cluster by
    /// [`Characteristic::linear_offsets`] where Newton on the determinant cannot start
    /// (tracking.rs, `follow_clusters_from_rigid_track`): where its matrices are small enough
    /// for an eigenvalue problem per step to pay.
    fn follows_clusters(&self) -> bool {
        false
    }
}

/// z as a unit phase factor and the logarithm of its modulus.
pub(crate) fn unit_and_log(z: C64) -> (C64, f64) {
    let r = z.norm();
    (z / r, r.ln())
}

/// A product of complex factors as a unit phase factor and the logarithm of its modulus,
/// carried as a complex number and split only when it leaves [1e-150, 1e150] (a train's
/// deflation over hundreds of zeros and its pivots: one logarithm per factor had been a sixth
/// of eight coaches' search).
pub(crate) struct LogProduct {
    unit: C64,
    log_modulus: f64,
    product: C64,
}

impl LogProduct {
    pub(crate) fn new() -> LogProduct {
        LogProduct {
            unit: C64::new(1.0, 0.0),
            log_modulus: 0.0,
            product: C64::new(1.0, 0.0),
        }
    }

    pub(crate) fn mul(&mut self, z: C64) {
        self.product *= z;
        let size = self.product.re.abs() + self.product.im.abs();
        if !(1e-150..=1e150).contains(&size) {
            self.fold();
        }
    }

    fn fold(&mut self) {
        let (u, l) = unit_and_log(self.product);
        self.unit *= u;
        self.log_modulus += l;
        self.product = C64::new(1.0, 0.0);
    }

    /// The product's unit phase factor and the logarithm of its modulus.
    pub(crate) fn finish(mut self) -> (C64, f64) {
        self.fold();
        (self.unit, self.log_modulus)
    }
}

/// The Newton ratio det / det' from the determinant itself (forward difference with relative
/// step 1e-8, far below the 1e-6 relative spacing of the nearly coincident wheelset modes; its
/// error slows Newton's last digits only, not the point it converges to).
pub(crate) fn det_newton_ratio<S: Characteristic>(sys: &S, w: C64) -> Result<C64, ModelError> {
    let h = 1e-8 * w.norm().max(1.0);
    let [f0, fp] = sys.dets([w, w + h])?;
    Ok(f0 * h / (fp - f0))
}

impl Characteristic for System {
    fn det(&self, w: C64) -> Result<C64, ModelError> {
        System::det(self, w)
    }
    /// The first point factored, the others' roots continued from its (the same bits as
    /// [`System::det`] at each on the Winkler track, whose quartic is in closed form).
    fn dets<const K: usize>(&self, ws: [C64; K]) -> Result<[C64; K], ModelError> {
        let mut out = [C64::new(0.0, 0.0); K];
        let Some(&first) = ws.first() else {
            return Ok(out);
        };
        let f = self.beam.factor(first)?;
        for (o, w) in out.iter_mut().zip(ws) {
            let g = if w == first {
                f
            } else {
                self.beam.factor_near(w, &f)?
            };
            *o = lu_det(self.matrix(w, &self.wheel_greens(&g)));
        }
        Ok(out)
    }
    fn stiffened(&self, epsilon: f64) -> System {
        System::stiffened(self, epsilon)
    }
    fn rigid_track_eigenvalues(&self) -> Vec<C64> {
        System::rigid_track_eigenvalues(self)
    }
    fn beam(&self) -> &MovingBeam {
        &self.beam
    }
}

impl System {
    pub fn new(p: &Params) -> System {
        System {
            beam: MovingBeam::new(p),
            lengths: p.oriented_lengths(),
            axle_base: p.axle_base(),
            ell: 0.5 * p.axle_base(),
            m: p.vehicle.m,
            theta: p.vehicle.theta,
            m_w: p.wheelset_masses(),
            s_w: p.suspension_stiffness(),
            k_w: p.suspension_damping(),
            s_h: p.contact.s_h,
            k_h: p.contact.k_h,
        }
    }

    /// B at the wheel separations for a factored P.
    pub fn wheel_greens(&self, f: &Factored) -> WheelGreens {
        WheelGreens {
            b0: f.green_value(0.0),
            b_ahead: f.green_value(self.axle_base),
            b_behind: f.green_value(-self.axle_base),
        }
    }

    /// The characteristic matrix M(w) with the Green's function values `g`.
    pub fn matrix(&self, w: C64, g: &WheelGreens) -> [[C64; N]; N] {
        let zero = C64::new(0.0, 0.0);
        let mut a = [[zero; N]; N];
        let w2 = w * w;
        let kappa = self.s_h + self.k_h * w;
        for i in 0..2 {
            let li = self.lengths[i];
            let sigma = self.s_w[i] + self.k_w[i] * w;
            // dS_i/dx for x = [z0, psi l, Z1, Z2, F1/sH, F2/sH].
            let mut ds = [zero; N];
            ds[0] = sigma;
            ds[1] = -sigma * (li / self.ell);
            ds[2 + i] = -sigma;
            for c in 0..N {
                a[0][c] += ds[c] / self.m;
                a[1][c] -= ds[c] * (self.ell * li / self.theta);
                a[2 + i][c] -= ds[c] / self.m_w[i];
            }
            a[2 + i][2 + i] += w2;
            a[2 + i][4 + i] += self.s_h / self.m_w[i];
            a[4 + i][4 + i] += 1.0;
            a[4 + i][2 + i] -= kappa / self.s_h;
            for j in 0..2 {
                a[4 + i][4 + j] += kappa * g.get(i, j);
            }
        }
        a[0][0] += w2;
        a[1][1] += w2;
        a
    }

    /// det M(w), the characteristic function whose zeros are the complex frequencies.
    pub fn det(&self, w: C64) -> Result<C64, ModelError> {
        let f = self.beam.factor(w)?;
        let g = self.wheel_greens(&f);
        Ok(lu_det(self.matrix(w, &g)))
    }

    /// The same system on a track stiffened by 1/epsilon (see [`Params::with_track_stiffened`]).
    pub fn stiffened(&self, epsilon: f64) -> System {
        let mut s = *self;
        s.beam = s.beam.stiffened(epsilon);
        s
    }

    /// The mode vector at a zero w of det M: the null vector of M(w) by inverse iteration,
    /// normalised so that the largest of xi_1, xi_2, zeta_1, zeta_2 is 1.
    pub fn mode_shape(&self, w: C64) -> Result<ModeShape, ModelError> {
        let f = self.beam.factor(w)?;
        let g = self.wheel_greens(&f);
        let a = self.matrix(w, &g);
        let mut x = [C64::new(1.0, 0.0); N];
        for _ in 0..3 {
            x = lu_solve(a, x);
            let norm = x.iter().map(|c| c.norm()).fold(0.0, f64::max);
            if !(norm.is_finite() && norm > 0.0) {
                return Err(ModelError::NoConvergence { w });
            }
            for c in x.iter_mut() {
                *c /= norm;
            }
        }
        let z0 = x[0];
        let psi = x[1] / self.ell;
        let xi = [0, 1].map(|i| z0 - self.lengths[i] * psi);
        let zeta = [x[2], x[3]];
        let force = [x[4] * self.s_h, x[5] * self.s_h];
        let rail = [0, 1].map(|i| g.get(i, 0) * force[0] + g.get(i, 1) * force[1]);
        let scale = [xi[0], xi[1], zeta[0], zeta[1]]
            .into_iter()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(C64::new(1.0, 0.0));
        let n = |c: C64| c / scale;
        Ok(ModeShape {
            xi: xi.map(n),
            zeta: zeta.map(n),
            force: force.map(n),
            rail: rail.map(n),
        })
    }

    /// Mass, damping and stiffness matrices of the vehicle on a rigid track (its wheels on the
    /// contact springs), coordinates [z_0, psi, Z_1, Z_2].
    pub fn rigid_track_matrices(&self) -> [SMatrix<f64, 4, 4>; 3] {
        let mass = SMatrix::<f64, 4, 4>::from_diagonal(&nalgebra::Vector4::new(
            self.m,
            self.theta,
            self.m_w[0],
            self.m_w[1],
        ));
        let mut damping = SMatrix::<f64, 4, 4>::zeros();
        let mut stiffness = SMatrix::<f64, 4, 4>::zeros();
        for i in 0..2 {
            // Suspension elongation z_0 - L_i psi - Z_i.
            let mut e = nalgebra::Vector4::new(1.0, -self.lengths[i], 0.0, 0.0);
            e[2 + i] = -1.0;
            stiffness += self.s_w[i] * e * e.transpose();
            damping += self.k_w[i] * e * e.transpose();
            stiffness[(2 + i, 2 + i)] += self.s_h;
            damping[(2 + i, 2 + i)] += self.k_h;
        }
        [mass, damping, stiffness]
    }

    /// The eight eigenvalues of the vehicle on a rigid track (the limit B -> 0 of det M).
    pub fn rigid_track_eigenvalues(&self) -> Vec<C64> {
        let [mass, damping, stiffness] = self.rigid_track_matrices();
        let minv = mass.try_inverse().unwrap_or_else(SMatrix::zeros);
        let mut a = DMatrix::<f64>::zeros(8, 8);
        for i in 0..4 {
            a[(i, 4 + i)] = 1.0;
            for j in 0..4 {
                a[(4 + i, j)] = -(minv * stiffness)[(i, j)];
                a[(4 + i, 4 + j)] = -(minv * damping)[(i, j)];
            }
        }
        a.complex_eigenvalues().iter().copied().collect()
    }
}

/// Determinant by LU decomposition with partial pivoting.
pub fn lu_det<const M: usize>(mut a: [[C64; M]; M]) -> C64 {
    let mut det = C64::new(1.0, 0.0);
    for col in 0..M {
        let piv = (col..M)
            .max_by(|&r, &s| a[r][col].norm_sqr().total_cmp(&a[s][col].norm_sqr()))
            .unwrap_or(col);
        if a[piv][col].norm_sqr() == 0.0 {
            return C64::new(0.0, 0.0);
        }
        if piv != col {
            a.swap(piv, col);
            det = -det;
        }
        let p = a[col][col];
        det *= p;
        let inv = 1.0 / p;
        for r in col + 1..M {
            let f = a[r][col] * inv;
            if f.norm_sqr() == 0.0 {
                continue;
            }
            for c in col + 1..M {
                let t = a[col][c];
                a[r][c] -= f * t;
            }
        }
    }
    det
}

/// Solves a x = b by LU with partial pivoting; a pivot below rounding level (an exactly
/// singular matrix, as at a zero of det M) is replaced by one at rounding level, which is what
/// inverse iteration needs and keeps the solution finite. Rounding level is that of the
/// pivot's own column (its largest entry), so that scaling an unknown does not change the
/// solution: against the whole matrix's largest entry, the contact force's column of the
/// exact forced model (entries s_H / (s_H + k_H w), 3e-7 at contact.sH = 1 N/m and 500 Hz,
/// next to m w^2 = 3e11) had its pivot replaced, and the contact force came out 3000 times
/// too small.
pub fn lu_solve<const M: usize>(mut a: [[C64; M]; M], mut b: [C64; M]) -> [C64; M] {
    let column_scale: [f64; M] = std::array::from_fn(|c| {
        a.iter()
            .map(|r| r[c].norm())
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE)
    });
    for col in 0..M {
        let piv = (col..M)
            .max_by(|&r, &s| a[r][col].norm_sqr().total_cmp(&a[s][col].norm_sqr()))
            .unwrap_or(col);
        a.swap(piv, col);
        b.swap(piv, col);
        let floor = f64::EPSILON * column_scale[col];
        if a[col][col].norm() < floor {
            a[col][col] = C64::new(floor, 0.0);
        }
        let inv = 1.0 / a[col][col];
        for r in col + 1..M {
            let f = a[r][col] * inv;
            for c in col + 1..M {
                let t = a[col][c];
                a[r][c] -= f * t;
            }
            let t = b[col];
            b[r] -= f * t;
        }
    }
    for col in (0..M).rev() {
        let mut s = b[col];
        for c in col + 1..M {
            s -= a[col][c] * b[c];
        }
        b[col] = s / a[col][col];
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_det_matches_a_hand_computed_determinant() {
        let c = |r: f64, i: f64| C64::new(r, i);
        let a = [
            [c(2.0, 0.0), c(1.0, 1.0), c(0.0, 0.0)],
            [c(0.0, 1.0), c(3.0, 0.0), c(1.0, 0.0)],
            [c(1.0, 0.0), c(0.0, 0.0), c(1.0, -1.0)],
        ];
        // Expansion along the first row.
        let want = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        assert!((lu_det(a) - want).norm() < 1e-14);
        let x = lu_solve(a, [c(1.0, 0.0), c(0.0, 2.0), c(-1.0, 0.0)]);
        for r in 0..3 {
            let ax: C64 = (0..3).map(|k| a[r][k] * x[k]).sum();
            let b = [c(1.0, 0.0), c(0.0, 2.0), c(-1.0, 0.0)][r];
            assert!((ax - b).norm() < 1e-14);
        }
    }

    /// Scaling an unknown by 1e-14 (its column by 1e14's inverse) scales that component of the
    /// solution and nothing else: the pivot's floor is relative to its column. Against the
    /// matrix's largest entry, the small column's pivot was replaced (the exact forced model's
    /// contact force at contact.sH = 1 N/m came out 3000 times too small).
    #[test]
    fn lu_solve_does_not_depend_on_the_scale_of_an_unknown() {
        let c = |r: f64, i: f64| C64::new(r, i);
        let a = [
            [c(3e11, 0.0), c(1.0, 1.0), c(2.0, 0.0)],
            [c(0.0, 1.0), c(3.0, 0.0), c(1.0, 0.0)],
            [c(1.0, 0.0), c(0.5, 0.0), c(1.0, -1.0)],
        ];
        let b = [c(1.0, 0.0), c(0.0, 2.0), c(-1.0, 0.0)];
        let x = lu_solve(a, b);
        let t = 1e-14;
        let mut scaled = a;
        for row in scaled.iter_mut() {
            row[2] *= t;
        }
        let y = lu_solve(scaled, b);
        for k in 0..3 {
            let want = if k == 2 { x[k] / t } else { x[k] };
            assert!(
                (y[k] - want).norm() <= 1e-12 * want.norm(),
                "{k}: {} vs {want}",
                y[k]
            );
        }
    }

    #[test]
    fn rigid_track_eigenvalues_are_conjugate_closed() {
        let sys = System::new(&Params::default());
        let ev = sys.rigid_track_eigenvalues();
        assert_eq!(ev.len(), 8);
        for e in &ev {
            assert!(ev.iter().any(|f| (f - e.conj()).norm() < 1e-9 * e.norm()));
        }
    }
}
