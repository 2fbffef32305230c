//! The track under the rail in the finite elements: the paper's Winkler layer, or the layered
//! foundations of docs/track.md (rail pads, sleepers, ballast, subgrade), smeared along the
//! track as in the closed form or concentrated on discrete sleepers.
//!
//! **Fields.** The rail is field 0 (mass per length rho A, bending E I); a two-layer foundation
//! adds the sleeper layer w_s (field 1, m_s), a three-layer one the ballast layer w_b (field 2,
//! m_b). The foundation's springs and dampers couple neighbouring fields and the last one to
//! the ground; per metre of track (both rails together, the closed form's values):
//!
//! ```text
//! rho A z_tt + E I z_xxxx + s_p (z - w_s) + k_p (z_t - w_s,t)                     = loads,
//! m_s w_s,tt + s_p (w_s - z) + k_p (w_s,t - z_t) + s_b (w_s - w_b) + k_b (w_s,t - w_b,t) = 0,
//! m_b w_b,tt + s_b (w_b - w_s) + k_b (w_b,t - w_s,t) + s_g w_b + k_g w_b,t          = 0,
//! ```
//!
//! (w_b = 0 and no third row for two layers; the Winkler layer is s z + k z_t on the rail
//! alone): M w'' + C w' + K w with the field vector w and the symmetric coupling matrices
//! `stiffness` and `damping` of [`TrackModel`].
//!
//! **Smeared** ([`FeConfig::sleepers`] `None`): every field is discretised with the rail's
//! Hermite cubics on the same mesh (Galerkin): the foundation's matrices are the coupling
//! coefficients times the consistent mass matrix of unit density, and the nodal DOFs are
//! (z, z_x, w_s, w_s,x, w_b, w_b,x). The Winkler case is exactly `fe.rs`'s
//! `M d'' + c M d' + (K_b + (s / rho A) M) d` (damping proportional to the mass).
//!
//! **Discrete sleepers** (`Some(d)`): a sleeper every d metres (at x = n d, on nodes: the
//! element length must divide d), carrying the foundation of a length d of track: the pads are
//! springs s_p d and dampers k_p d between the rail's node and a sleeper of mass m_s d, on
//! ballast springs s_b d and dampers k_b d (and, with three layers, a ballast mass m_b d on
//! the subgrade s_g d, k_g d); a Winkler track becomes discrete springs s d and dampers k d.
//! Each node carries (z, z_x) and one DOF per layer, used (and not clamped) at sleeper nodes
//! only.

use super::banded::{Band, SymBand};
use super::fe::{FeConfig, FeError};
use super::hermite::{element_matrices, moving_frame_matrices, Mesh};
use trackvehicle_model::Params;

/// The coefficients of the rail and its foundation (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TrackModel {
    /// Number of fields: 1 (Winkler), 2 (two layers) or 3 (three layers).
    pub fields: usize,
    /// Mass per length of each field [kg/m]: rho A, m_s, m_b.
    pub mass: [f64; 3],
    /// The foundation's stiffness [N/m^2] and damping [N s/m^2] per length coupling the fields
    /// (symmetric, positive definite for the layers' positive values).
    pub stiffness: [[f64; 3]; 3],
    pub damping: [[f64; 3]; 3],
    /// E I [N m^2].
    pub ei: f64,
    /// Discrete sleepers: their spacing d [m] and the elements per spacing.
    pub sleepers: Option<(f64, usize)>,
}

impl TrackModel {
    /// The track of `p` under the settings of `cfg` (the sleeper spacing a multiple of the
    /// element length).
    pub fn new(p: &Params, cfg: &FeConfig) -> Result<TrackModel, FeError> {
        let t = &p.track;
        let (fields, mass, stiffness, damping) = match &t.layers {
            None => (
                1,
                [p.rho_a(), 0.0, 0.0],
                [[t.s, 0.0, 0.0], [0.0; 3], [0.0; 3]],
                [[t.k, 0.0, 0.0], [0.0; 3], [0.0; 3]],
            ),
            Some(l) => {
                let (mb, sg, kg) = l.subgrade.map_or((0.0, 0.0, 0.0), |g| (g.mb, g.sg, g.kg));
                let chain =
                    |a: f64, b: f64, c: f64| [[a, -a, 0.0], [-a, a + b, -b], [0.0, -b, b + c]];
                let (fields, stiffness, damping) = match l.subgrade {
                    // The sleepers on the ground through the ballast: the third field's row
                    // and column stay zero.
                    None => (
                        2,
                        [[l.sp, -l.sp, 0.0], [-l.sp, l.sp + l.sb, 0.0], [0.0; 3]],
                        [[l.kp, -l.kp, 0.0], [-l.kp, l.kp + l.kb, 0.0], [0.0; 3]],
                    ),
                    Some(_) => (3, chain(l.sp, l.sb, sg), chain(l.kp, l.kb, kg)),
                };
                (fields, [p.rho_a(), l.ms, mb], stiffness, damping)
            }
        };
        let sleepers = match cfg.sleepers {
            None => None,
            Some(d) => {
                let per = (d / cfg.element_length).round();
                if !(d.is_finite()
                    && per >= 1.0
                    && (per * cfg.element_length - d).abs() <= 1e-9 * d)
                {
                    return Err(FeError::InvalidConfig {
                        name: "sleepers",
                        value: d,
                        allowed: "a multiple of element_length [m]",
                    });
                }
                Some((d, per as usize))
            }
        };
        Ok(TrackModel {
            fields,
            mass,
            stiffness,
            damping,
            ei: p.ei(),
            sleepers,
        })
    }

    /// Degrees of freedom per node: 2 per field smeared, 2 + one per layer on sleepers.
    pub fn node_dofs(&self) -> usize {
        match self.sleepers {
            None => 2 * self.fields,
            Some(_) => 1 + self.fields,
        }
    }

    /// Whether the static start is the state at rest rather than the moving-frame steady
    /// state: on layers or sleepers ([`assemble_steady`]).
    pub fn at_rest(&self) -> bool {
        self.fields > 1 || self.sleepers.is_some()
    }

    /// Whether node j of `mesh` carries a sleeper (x_j a multiple of the spacing).
    fn sleeper_at(&self, mesh: &Mesh, j: usize) -> bool {
        match self.sleepers {
            None => false,
            Some((_, per)) => {
                let first = (mesh.x_min / mesh.h).round() as i64;
                (first + j as i64).rem_euclid(per as i64) == 0
            }
        }
    }

    /// The global DOF of element-local DOF a (0..4: z, z_x at its left node, then its right)
    /// of field f on element e (smeared).
    fn dof(&self, nd: usize, e: usize, f: usize, a: usize) -> usize {
        nd * (e + a / 2) + 2 * f + a % 2
    }

    /// The DOFs to clamp: every DOF of both end nodes, and on sleepers the layer DOFs of the
    /// nodes without one.
    fn clamped(&self, mesh: &Mesh) -> Vec<usize> {
        let nd = self.node_dofs();
        let last = mesh.elements;
        let mut out: Vec<usize> = (0..nd).chain(nd * last..nd * (last + 1)).collect();
        if self.sleepers.is_some() {
            for j in 1..last {
                if !self.sleeper_at(mesh, j) {
                    out.extend((2..nd).map(|k| nd * j + k));
                }
            }
        }
        out
    }
}

/// M, C and K of the rail on its foundation.
pub(super) struct Matrices {
    pub mass: SymBand,
    pub stiffness: SymBand,
    pub damping: Damping,
}

/// The track's damping matrix: c M (the Winkler layer, c = k / rho A) or any.
pub(super) enum Damping {
    Proportional(f64),
    Matrix(SymBand),
}

/// The global matrices on `mesh`, the clamped DOFs' rows and columns those of the identity
/// (zero in the damping matrix).
pub(super) fn assemble(track: &TrackModel, mesh: &Mesh) -> Matrices {
    let (me, ke) = element_matrices(mesh.h);
    let nd = track.node_dofs();
    let n = mesh.dofs();
    let band = 2 * nd - 1;
    let (mut mass, mut stiffness, mut damping) = (
        SymBand::zeros(n, band),
        SymBand::zeros(n, band),
        SymBand::zeros(n, band),
    );
    let winkler = track.fields == 1 && track.sleepers.is_none();
    for e in 0..mesh.elements {
        for a in 0..4 {
            for b in 0..4 {
                let (row, col) = (nd * e + a, nd * e + b);
                // The rail's own matrices (field 0: its DOFs come first at every node).
                let (row, col) = (row + (nd - 2) * (a / 2), col + (nd - 2) * (b / 2));
                if row >= col {
                    mass.add(row, col, track.mass[0] * me[a][b]);
                    stiffness.add(row, col, track.ei * ke[a][b]);
                }
            }
        }
        if track.sleepers.is_some() || winkler {
            continue;
        }
        // The smeared foundation (the layers' masses on their own fields).
        for f in 0..track.fields {
            for g in 0..track.fields {
                for a in 0..4 {
                    for b in 0..4 {
                        let (row, col) = (track.dof(nd, e, f, a), track.dof(nd, e, g, b));
                        if row < col {
                            continue;
                        }
                        if f == g && f > 0 {
                            mass.add(row, col, track.mass[f] * me[a][b]);
                        }
                        stiffness.add(row, col, track.stiffness[f][g] * me[a][b]);
                        damping.add(row, col, track.damping[f][g] * me[a][b]);
                    }
                }
            }
        }
    }
    if let Some((d, _)) = track.sleepers {
        // Node DOFs: z, z_x, then layer f (1..) at 1 + f; the rail's field 0 is z.
        let at = |j: usize, f: usize| if f == 0 { nd * j } else { nd * j + 1 + f };
        for j in 1..mesh.elements {
            if !track.sleeper_at(mesh, j) {
                continue;
            }
            for f in 0..track.fields {
                if f > 0 {
                    mass.add(at(j, f), at(j, f), track.mass[f] * d);
                }
                for g in 0..=f {
                    stiffness.add(at(j, f), at(j, g), track.stiffness[f][g] * d);
                    damping.add(at(j, f), at(j, g), track.damping[f][g] * d);
                }
            }
        }
    }
    let clamped = track.clamped(mesh);
    if winkler {
        // fe.rs's K_b + (s / rho A) M and c M, as they always were.
        for &dof in &clamped {
            mass.clamp(dof);
            stiffness.clamp(dof);
        }
        let stiffness = SymBand::combine(
            1.0,
            &stiffness,
            track.stiffness[0][0] / track.mass[0],
            &mass,
        );
        return Matrices {
            mass,
            stiffness,
            damping: Damping::Proportional(track.damping[0][0] / track.mass[0]),
        };
    }
    for &dof in &clamped {
        mass.clamp(dof);
        stiffness.clamp(dof);
        damping.clamp_to(dof, 0.0);
    }
    Matrices {
        mass,
        stiffness,
        damping: Damping::Matrix(damping),
    }
}

/// The moving-frame static operator A of the rail on its foundation (`hermite.rs`,
/// [`assemble_steady`](super::hermite) for the Winkler layer) and the unit projection matrices
/// for the nodal rates: the consistent mass of unit density and the convection D of every
/// field, per unit coefficient, without clamping.
///
/// In the frame xi = x - v t, a steady field u(xi) has u_t = -v u' and u_tt = v^2 u'': the
/// mass becomes -rho A v^2 G and the damper -k v D (G and D of `moving_frame_matrices`). That
/// is for the Winkler layer. On discrete sleepers there is no steady state (the support passes
/// the wheels at v / d), and on smeared layers the operator is indefinite (a layer's mass
/// without bending stiffness: -m_s v^2 G outweighs s M_1 at short wavelengths, where the
/// pivot-free band LU has no guarantee, and it fails with the typical tracks at 30 m/s): for
/// both, A is the static operator at rest, K, and the run starts with the vehicle set in
/// motion on the rail bent at rest. A dip's response is then the difference of the runs with
/// and without it (the system is linear), whatever the start.
pub(super) fn assemble_steady(track: &TrackModel, mesh: &Mesh, v: f64) -> (Band, Band, SymBand) {
    let (me, ke) = element_matrices(mesh.h);
    let (de, ge) = moving_frame_matrices(mesh.h);
    let nd = track.node_dofs();
    let n = mesh.dofs();
    let band = 2 * nd - 1;
    let (mut a, mut d, mut unit) = (
        Band::zeros(n, band),
        Band::zeros(n, band),
        SymBand::zeros(n, band),
    );
    let smeared = track.sleepers.is_none();
    let v = if track.at_rest() { 0.0 } else { v };
    let fields = if smeared { track.fields } else { 1 };
    for e in 0..mesh.elements {
        for f in 0..fields {
            for g in 0..fields {
                for i in 0..4 {
                    for j in 0..4 {
                        let (row, col) = (track.dof(nd, e, f, i), track.dof(nd, e, g, j));
                        // The discrete foundation is added below.
                        let (s, c) = if smeared {
                            (track.stiffness[f][g], track.damping[f][g])
                        } else {
                            (0.0, 0.0)
                        };
                        let mut value = 0.0;
                        if f == g {
                            let bending = if f == 0 { track.ei * ke[i][j] } else { 0.0 };
                            let tension = track.mass[f] * v * v;
                            // In the order of the Winkler operator's terms.
                            value = bending + s * me[i][j] - tension * ge[i][j];
                            d.add(row, col, de[i][j]);
                            if row >= col {
                                unit.add(row, col, me[i][j]);
                            }
                        } else {
                            value += s * me[i][j];
                        }
                        value -= c * v * de[i][j];
                        a.add(row, col, value);
                    }
                }
            }
        }
    }
    if let Some((spacing, _)) = track.sleepers {
        let at = |j: usize, f: usize| if f == 0 { nd * j } else { nd * j + 1 + f };
        for j in 1..mesh.elements {
            if track.sleeper_at(mesh, j) {
                for f in 0..track.fields {
                    for g in 0..track.fields {
                        a.add(at(j, f), at(j, g), track.stiffness[f][g] * spacing);
                    }
                }
            }
        }
    }
    for dof in track.clamped(mesh) {
        a.clamp(dof);
    }
    (a, d, unit)
}
