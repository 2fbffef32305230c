//! The Hermite cubic beam element: the uniform mesh, the shape functions at a contact point,
//! the element matrices (those of the moving frame for the static start too), and the
//! element's interior flexibility under a point load.
//!
//! On an element of length h with local coordinate r = (x - x_e) / h the four shape functions
//! (DOFs z and z_x at both ends) are
//!
//! ```text
//! N = [1 - 3 r^2 + 2 r^3,  h (r - 2 r^2 + r^3),  3 r^2 - 2 r^3,  h (r^3 - r^2)].
//! ```
//!
//! **Interior flexibility.** A point load F at r h inside an element is not represented exactly
//! by the cubics: the exact deflection has a jump of F / (E I) in its third derivative there.
//! For pure bending the difference is the deflection of the element clamped at both ends,
//! beta F with beta = h^3 r^3 (1 - r)^3 / (3 E I) under the load (Roark, Formulas for Stress
//! and Strain, clamped beam with a point load: F a^3 b^3 / (3 E I h^3)); it is O(h^3), largest
//! mid-element (h^3 / (192 E I)) and zero at the nodes, so a plain Hermite mesh sees a rail
//! whose flexibility under a moving wheel pulsates at v / h. That bubble is orthogonal in
//! bending energy to the cubics (integrate by parts twice onto the cubic's zero fourth
//! derivative), so adding it as a massless, foundation-free interior mode and condensing it out
//! leaves the beam matrices unchanged and puts beta F_i in series with the contact spring: the
//! static flexibility under the load is then O(h^4) for every r (measured in
//! docs/fe-validation-section.md).

use super::fe::{FeConfig, FeError};

/// Largest mesh accepted (1e7 elements: 2e7 DOFs, about 1 GB of work vectors).
pub(super) const MAX_ELEMENTS: usize = 10_000_000;

/// The uniform mesh: nodes x_min + j h, j = 0..=elements; x = 0 is a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mesh {
    /// Clamped left end, a multiple of h [m].
    pub x_min: f64,
    /// Element length [m].
    pub h: f64,
    /// Number of elements.
    pub elements: usize,
    /// Degrees of freedom per node: the rail's z and z_x first, then the foundation's
    /// (`track.rs`); 2 on the Winkler layer.
    pub node_dofs: usize,
}

impl Mesh {
    /// The beam from `margin_behind` behind the rearmost contact at t = 0 (train position
    /// `rear`) to `margin_ahead` ahead of the leading one (`front`) at t_end at speed `v`, in
    /// whole elements; at most [`MAX_ELEMENTS`]; `node_dofs` degrees of freedom per node.
    pub(super) fn new(
        front: f64,
        rear: f64,
        v: f64,
        cfg: &FeConfig,
        node_dofs: usize,
    ) -> Result<Mesh, FeError> {
        let h = cfg.element_length;
        let x_min = ((rear - cfg.margin_behind) / h).floor() * h;
        let x_end = v * cfg.t_end + front + cfg.margin_ahead;
        let elements = ((x_end - x_min) / h).ceil().max(3.0);
        // Also refuses NaN (a non-finite x_end).
        if elements.is_nan() || elements > MAX_ELEMENTS as f64 {
            return Err(FeError::InvalidConfig {
                name: "element_length",
                value: h,
                allowed: "a length giving at most 1e7 elements over the beam [m]",
            });
        }
        Ok(Mesh {
            x_min,
            h,
            elements: elements as usize,
            node_dofs,
        })
    }

    pub fn x_max(&self) -> f64 {
        self.x_min + self.elements as f64 * self.h
    }

    /// Position of node j [m].
    pub fn node(&self, j: usize) -> f64 {
        self.x_min + j as f64 * self.h
    }

    /// Degrees of freedom, clamped ones included: `node_dofs` at every node.
    pub fn dofs(&self) -> usize {
        self.node_dofs * (self.elements + 1)
    }

    /// The DOF of the rail's z at node j (z_x is the next one).
    pub fn rail_dof(&self, j: usize) -> usize {
        self.node_dofs * j
    }

    /// The Hermite shape functions at x and their x-derivatives, on an element that is not an
    /// end element (its clamped DOFs would otherwise receive load).
    pub(super) fn contact(&self, wheel: usize, x: f64) -> Result<ContactVector, FeError> {
        let u = (x - self.x_min) / self.h;
        let e = u.floor();
        if !(e >= 1.0 && e <= (self.elements - 2) as f64) {
            return Err(FeError::OffBeam {
                wheel,
                x,
                x_min: self.x_min,
                x_max: self.x_max(),
            });
        }
        let r = u - e;
        let (n, dn) = shape(r, self.h);
        let first = self.node_dofs * e as usize;
        Ok(ContactVector {
            dofs: [
                first,
                first + 1,
                first + self.node_dofs,
                first + self.node_dofs + 1,
            ],
            r,
            n,
            dn,
        })
    }
}

/// The Hermite shape functions N(r) at local coordinate r on an element of length h and their
/// x-derivatives dN/dx (module docs).
fn shape(r: f64, h: f64) -> ([f64; 4], [f64; 4]) {
    let (r2, r3) = (r * r, r * r * r);
    (
        [
            1.0 - 3.0 * r2 + 2.0 * r3,
            h * (r - 2.0 * r2 + r3),
            3.0 * r2 - 2.0 * r3,
            h * (r3 - r2),
        ],
        [
            6.0 * (r2 - r) / h,
            1.0 - 4.0 * r + 3.0 * r2,
            6.0 * (r - r2) / h,
            3.0 * r2 - 2.0 * r,
        ],
    )
}

/// N(x_i) and N'(x_i) on the four DOFs of the element holding contact point i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ContactVector {
    /// The rail's z and z_x at the element's two nodes.
    dofs: [usize; 4],
    /// Local coordinate (x_i - x_e) / h in [0, 1).
    r: f64,
    n: [f64; 4],
    dn: [f64; 4],
}

impl ContactVector {
    /// z(x_i) = N . d.
    pub(super) fn value(&self, d: &[f64]) -> f64 {
        (0..4).map(|k| self.n[k] * d[self.dofs[k]]).sum()
    }

    /// z_x(x_i) = N' . d.
    pub(super) fn slope(&self, d: &[f64]) -> f64 {
        (0..4).map(|k| self.dn[k] * d[self.dofs[k]]).sum()
    }

    /// The element's four global rail DOFs.
    pub(super) fn dofs(&self) -> &[usize; 4] {
        &self.dofs
    }

    /// N on the element's four DOFs.
    pub(super) fn shape(&self) -> &[f64; 4] {
        &self.n
    }

    /// out += f N.
    pub(super) fn scatter(&self, f: f64, out: &mut [f64]) {
        for k in 0..4 {
            out[self.dofs[k]] += f * self.n[k];
        }
    }

    /// The interior flexibility in units of h^3 / (3 E I), (r (1 - r))^3, and its r-derivative
    /// (module docs).
    pub(super) fn interior_flexibility(&self) -> (f64, f64) {
        let q = self.r * (1.0 - self.r);
        (q * q * q, 3.0 * q * q * (1.0 - 2.0 * self.r))
    }
}

/// Consistent mass M_e / (rho A) and bending stiffness K_e / (E I) of the Hermite element of
/// length h (e.g. Przemieniecki, Theory of Matrix Structural Analysis, ch. 5): the integrals
/// of N^T N and N''^T N''.
pub(super) fn element_matrices(h: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let (m, k, h2) = (h / 420.0, 1.0 / (h * h * h), h * h);
    let me = [
        [156.0, 22.0 * h, 54.0, -13.0 * h],
        [22.0 * h, 4.0 * h2, 13.0 * h, -3.0 * h2],
        [54.0, 13.0 * h, 156.0, -22.0 * h],
        [-13.0 * h, -3.0 * h2, -22.0 * h, 4.0 * h2],
    ];
    let ke = [
        [12.0, 6.0 * h, -12.0, 6.0 * h],
        [6.0 * h, 4.0 * h2, -6.0 * h, 2.0 * h2],
        [-12.0, -6.0 * h, 12.0, -6.0 * h],
        [6.0 * h, 2.0 * h2, -6.0 * h, 4.0 * h2],
    ];
    (
        me.map(|row| row.map(|x| m * x)),
        ke.map(|row| row.map(|x| k * x)),
    )
}

/// The element's convection and geometric matrices per unit coefficient, D_e = int N^T N' dx
/// (row a the test function N_a, column b the trial N_b) and G_e = int N'^T N' dx, by 3-point
/// Gauss-Legendre quadrature, exact for their integrands of degree 5 and 4.
pub(super) fn moving_frame_matrices(h: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let c = 0.5 * (0.6f64).sqrt();
    let points = [
        (0.5 - c, 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.5 + c, 5.0 / 18.0),
    ];
    let (mut de, mut ge) = ([[0.0; 4]; 4], [[0.0; 4]; 4]);
    for (r, w) in points {
        let (n, dn) = shape(r, h);
        for a in 0..4 {
            for b in 0..4 {
                de[a][b] += w * h * n[a] * dn[b];
                ge[a][b] += w * h * dn[a] * dn[b];
            }
        }
    }
    (de, ge)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh() -> Mesh {
        Mesh {
            x_min: -1.0,
            h: 0.25,
            elements: 12,
            node_dofs: 2,
        }
    }

    #[test]
    fn shape_functions_reproduce_cubics_and_their_slopes() {
        let m = mesh();
        let f = |x: f64| 0.3 - 1.2 * x + 0.7 * x * x - 2.1 * x * x * x;
        let df = |x: f64| -1.2 + 1.4 * x - 6.3 * x * x;
        let d: Vec<f64> = (0..=m.elements)
            .flat_map(|j| [f(m.node(j)), df(m.node(j))])
            .collect();
        for x in [-0.6, -0.13, 0.0, 0.41, 1.2] {
            let c = m.contact(0, x).unwrap();
            // A cubic is in the element's space: exact to rounding.
            assert!((c.value(&d) - f(x)).abs() < 1e-14, "{x}");
            assert!((c.slope(&d) - df(x)).abs() < 1e-13, "{x}");
        }
        assert!(m.contact(0, -0.9).is_err() && m.contact(1, 1.8).is_err());
    }

    #[test]
    fn element_matrices_integrate_a_quadratic_exactly() {
        // w = x^2 on [0, h]: DOFs (0, 0, h^2, 2h); int w^2 = h^5 / 5, int (w'')^2 = 4 h.
        let h = 0.3;
        let d = [0.0, 0.0, h * h, 2.0 * h];
        let (me, ke) = element_matrices(h);
        let quad = |a: &[[f64; 4]; 4]| -> f64 {
            (0..4)
                .map(|i| (0..4).map(|j| d[i] * a[i][j] * d[j]).sum::<f64>())
                .sum()
        };
        assert!((quad(&me) - h.powi(5) / 5.0).abs() < 1e-15);
        assert!((quad(&ke) - 4.0 * h).abs() < 1e-14);
    }

    #[test]
    fn interior_flexibility_vanishes_at_nodes_and_peaks_mid_element() {
        let m = mesh();
        let at = |x: f64| m.contact(0, x).unwrap().interior_flexibility();
        assert_eq!(at(0.0), (0.0, 0.0));
        // Mid-element: (1/4)^3 = 1/64, i.e. h^3 / (192 E I); the slope vanishes there.
        let (b, db) = at(0.125);
        assert!((b - 1.0 / 64.0).abs() < 1e-15 && db.abs() < 1e-15);
    }

    #[test]
    fn moving_frame_matrices_integrate_by_parts() {
        let h = 0.3;
        let (de, ge) = moving_frame_matrices(h);
        // int N_a N_b' + int N_a' N_b = [N_a N_b] over the element: only the end values
        // (value DOFs 0 and 2) are non-zero there, -1 at the left end, +1 at the right.
        for a in 0..4 {
            for b in 0..4 {
                let boundary = match (a, b) {
                    (0, 0) => -1.0,
                    (2, 2) => 1.0,
                    _ => 0.0,
                };
                assert!((de[a][b] + de[b][a] - boundary).abs() < 1e-15, "{a} {b}");
            }
        }
        // The textbook geometric stiffness G_e = (1 / 30 h) [36, 3h, -36, 3h; 3h, 4h^2, -3h,
        // -h^2; ...] (Przemieniecki, Theory of Matrix Structural Analysis, ch. 15), entry by
        // entry.
        let g = |x: f64| x / (30.0 * h);
        let want = [
            [g(36.0), g(3.0 * h), g(-36.0), g(3.0 * h)],
            [g(3.0 * h), g(4.0 * h * h), g(-3.0 * h), g(-h * h)],
            [g(-36.0), g(-3.0 * h), g(36.0), g(-3.0 * h)],
            [g(3.0 * h), g(-h * h), g(-3.0 * h), g(4.0 * h * h)],
        ];
        for a in 0..4 {
            for b in 0..4 {
                assert!((ge[a][b] - want[a][b]).abs() < 1e-13, "{a} {b}");
            }
        }
        // w = x^2 on [0, h], DOFs (0, 0, h^2, 2h): w^T D w = int w w' = h^4 / 2.
        let w = [0.0, 0.0, h * h, 2.0 * h];
        let quad: f64 = (0..4)
            .map(|a| (0..4).map(|b| w[a] * de[a][b] * w[b]).sum::<f64>())
            .sum();
        assert!((quad - h.powi(4) / 2.0).abs() < 1e-16, "{quad}");
    }
}
