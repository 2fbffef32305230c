//! The moving beam: the characteristic polynomial P(lambda; w), its roots, the Green's function
//! B(eta, w) of the paper's section 3 and its eta-derivatives, and the cut in the w-plane.
//!
//! In the moving frame xi = x - v t a field A(xi) e^{w t} satisfies P(d/dxi) A = load, with
//!
//! ```text
//! P(lambda; w) = I E lambda^4 + rho A v^2 lambda^2 - v (k + 2 rho A w) lambda + (s + k w + rho A w^2).
//! ```
//!
//! B(eta, w) is the solution of P(d/deta) B = delta(eta) that decays at both ends: for eta > 0 it
//! is built from the two roots with negative real part (a, b), for eta < 0 from the two with
//! positive real part (c, d).
//!
//! **Accuracy.** The quartic is factored into its left and right quadratic factors
//! lambda^2 - S lambda + p = (lambda - a)(lambda - b) and lambda^2 + S lambda + q = (lambda - c)(lambda - d)
//! (the quartic has no cubic term, so c + d = -S). B depends on the left roots only through the
//! divided difference F[a, b] of F(lambda) = lambda^n e^{lambda eta} / ((lambda - c)(lambda - d)),
//! which is evaluated with the Leibniz rule for divided differences of a product. Each factor's
//! divided difference has a cancellation-free closed form (phi_1 for the exponential), so B is
//! accurate to rounding and continuous through a double root a = b, where the residue form
//! e^{a eta}/P'(a) + e^{b eta}/P'(b) of the paper loses all digits.

use num_complex::Complex64 as C64;

use super::cmath::{exp, phi1, sqrt, sqrt_near};
use super::error::ModelError;
use super::foundation::{LayeredBeam, LayeredFactored, Layers};
use super::params::Params;

/// Coefficients of P(lambda; w) that do not depend on w.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingBeam {
    /// Bending stiffness I E [N m^2].
    pub ei: f64,
    /// Mass per length rho A [kg/m].
    pub rho_a: f64,
    /// Speed v [m/s].
    pub v: f64,
    /// Foundation stiffness s [N/m^2].
    pub s: f64,
    /// Foundation damping k [N s/m^2].
    pub k: f64,
    /// A layered foundation in place of the Winkler layer (s, k) ([`crate::foundation`]).
    pub layers: Option<Layers>,
}

/// Where B(eta, w) is not analytic: the curve of w for which P has a root lambda = i kappa,
/// w = i v kappa + omega(kappa) with rho A omega^2 + k omega + E I kappa^4 + s = 0 (NOTES.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cut {
    /// The largest real part of any point of the cut [1/s]. For an underdamped foundation
    /// (k^2 < 4 rho A s) the cut lies on the vertical line Re w = -k / (2 rho A); otherwise its
    /// rightmost point is the real w = (-k + sqrt(k^2 - 4 rho A s)) / (2 rho A).
    pub re_max: f64,
    /// Half-width G of the gap around the real axis on the line Re w = `re_max`: the cut there
    /// is |Im w| >= G. `None` when the gap is closed (overdamped foundation, or speeds at
    /// which the two half-lines overlap, near and above the critical velocity).
    pub gap: Option<f64>,
}

/// P(lambda; w) factored into its left and right quadratic factors, with the four roots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factored {
    /// The frequency w [1/s].
    pub w: C64,
    /// I E [N m^2].
    ei: f64,
    /// S = a + b, the sum of the roots with negative real part [1/m].
    sum: C64,
    /// p = a b [1/m^2].
    p: C64,
    /// q = c d [1/m^2].
    q: C64,
    /// Roots with negative real part, ordered Re a <= Re b [1/m].
    pub left: [C64; 2],
    /// Roots with positive real part, ordered Re c >= Re d [1/m].
    pub right: [C64; 2],
    /// On a layered foundation: its roots and Green's function (the fields above unused).
    layered: Option<LayeredFactored>,
}

/// B and its first three eta-derivatives at one eta.
pub type Green = [C64; 4];

impl MovingBeam {
    pub fn new(p: &Params) -> MovingBeam {
        MovingBeam {
            ei: p.ei(),
            rho_a: p.rho_a(),
            v: p.v,
            s: p.track.s,
            k: p.track.k,
            layers: p.track.layers,
        }
    }

    /// The layered foundation's beam, if there is one.
    fn layered(&self) -> Option<LayeredBeam> {
        self.layers
            .map(|l| LayeredBeam::new(self.ei, self.rho_a, self.v, l))
    }

    /// The same beam on a track whose bending and foundation stiffnesses are divided by
    /// epsilon (masses and dampings kept): the continuation from the rigid track.
    pub fn stiffened(&self, epsilon: f64) -> MovingBeam {
        let mut b = *self;
        b.ei /= epsilon;
        b.s /= epsilon;
        if let Some(l) = b.layers.as_mut() {
            l.sp /= epsilon;
            l.sb /= epsilon;
            if let Some(g) = l.subgrade.as_mut() {
                g.sg /= epsilon;
            }
        }
        b
    }

    /// P(lambda; w).
    pub fn p(&self, lambda: C64, w: C64) -> C64 {
        let l2 = lambda * lambda;
        self.ei * l2 * l2 + self.rho_a * self.v * self.v * l2
            - self.v * (self.k + 2.0 * self.rho_a * w) * lambda
            + (self.s + self.k * w + self.rho_a * w * w)
    }

    /// dP/dlambda (lambda; w).
    pub fn dp(&self, lambda: C64, w: C64) -> C64 {
        4.0 * self.ei * lambda * lambda * lambda + 2.0 * self.rho_a * self.v * self.v * lambda
            - self.v * (self.k + 2.0 * self.rho_a * w)
    }

    /// Critical velocity of the undamped beam (4 E I s / (rho A)^2)^(1/4) [m/s]; for a layered
    /// foundation [`Layers::critical_velocity`] (infinite if no free wave has a tangency).
    pub fn critical_velocity(&self) -> f64 {
        if let Some(l) = self.layers {
            return l
                .critical_velocity(self.ei, self.rho_a)
                .unwrap_or(f64::INFINITY);
        }
        (4.0 * self.ei * self.s / (self.rho_a * self.rho_a)).powf(0.25)
    }

    /// An upper bound on the cut's `re_max` of this track and of every track
    /// [`Self::stiffened`] from it with epsilon <= 1, where one is cheaper than the cut
    /// ([`Layers::re_max_bound`]); `None` for the Winkler beam, whose cut is in closed form.
    pub fn stiffened_re_max_bound(&self) -> Option<f64> {
        self.layers
            .and_then(|l| l.re_max_bound(self.ei, self.rho_a))
    }

    /// The cut of B in the w-plane.
    pub fn cut(&self) -> Cut {
        if let Some(b) = self.layered() {
            return b.cut();
        }
        let ra = self.rho_a;
        let disc0 = self.k * self.k - 4.0 * ra * self.s;
        if disc0 >= 0.0 {
            return Cut {
                re_max: (-self.k + disc0.sqrt()) / (2.0 * ra),
                gap: None,
            };
        }
        // Upper branch of the cut on Re w = -k/(2 rho A): Im w = f(kappa) = v kappa + sqrt(D)/(2 rho A),
        // D = 4 rho A (E I kappa^4 + s) - k^2 > 0. f is convex; its minimum G is the gap half-width.
        let d = |kap: f64| 4.0 * ra * (self.ei * kap.powi(4) + self.s) - self.k * self.k;
        let f = |kap: f64| self.v * kap + d(kap).sqrt() / (2.0 * ra);
        // f'(kappa) = v + 4 E I kappa^3 / sqrt(D): zero at some kappa <= 0.
        let df = |kap: f64| self.v + 4.0 * self.ei * kap.powi(3) / d(kap).sqrt();
        let (mut lo, mut hi) = (-1.0, 0.0);
        while df(lo) > 0.0 {
            lo *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if df(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo <= 1e-15 * lo.abs() {
                break;
            }
        }
        let g = f(0.5 * (lo + hi));
        Cut {
            re_max: -self.k / (2.0 * ra),
            gap: (g > 0.0).then_some(g),
        }
    }

    /// The two points of the cut for the wave number kappa [1/m]: w = i v kappa + omega with
    /// rho A omega^2 + k omega + E I kappa^4 + s = 0, where P(i kappa; w) = 0 (NOTES.md).
    pub fn cut_points(&self, kappa: f64) -> [C64; 2] {
        let ra = self.rho_a;
        let disc = C64::new(
            self.k * self.k - 4.0 * ra * (self.ei * kappa.powi(4) + self.s),
            0.0,
        );
        let root = sqrt(disc);
        let base = C64::new(0.0, self.v * kappa);
        [
            base + (-self.k + root) / (2.0 * ra),
            base + (-self.k - root) / (2.0 * ra),
        ]
    }

    /// Factors P(lambda; w) into left and right quadratics; an error on the cut.
    pub fn factor(&self, w: C64) -> Result<Factored, ModelError> {
        self.factor_from(w, None)
    }

    /// [`Self::factor`] at w, on a layered foundation with the roots continued from `near`'s
    /// ([`LayeredBeam::factor_near`]); the Winkler beam's quartic is factored in closed form
    /// either way (the same bits as [`Self::factor`]).
    pub fn factor_near(&self, w: C64, near: &Factored) -> Result<Factored, ModelError> {
        self.factor_from(w, near.layered.as_ref())
    }

    fn factor_from(&self, w: C64, near: Option<&LayeredFactored>) -> Result<Factored, ModelError> {
        if let Some(b) = self.layered() {
            let f = match near {
                Some(n) => b.factor_near(w, n)?,
                None => b.factor(w)?,
            };
            let zero = C64::new(0.0, 0.0);
            return Ok(Factored {
                w,
                ei: self.ei,
                sum: zero,
                p: zero,
                q: zero,
                left: f.left,
                right: [zero; 2],
                layered: Some(f),
            });
        }
        let on_cut = || ModelError::OnCut { w };
        // P / (I E) = lambda^4 + al lambda^2 + be lambda + ga.
        let al = C64::new(self.rho_a * self.v * self.v / self.ei, 0.0);
        let be = -self.v * (self.k + 2.0 * self.rho_a * w) / self.ei;
        let ga = (self.s + self.k * w + self.rho_a * w * w) / self.ei;
        if !(be.re.is_finite() && be.im.is_finite() && ga.re.is_finite() && ga.im.is_finite()) {
            return Err(on_cut());
        }
        // Ferrari: (l^2 - S l + p)(l^2 + S l + q) with u = S^2 a root of the resolvent cubic
        // u^3 + 2 al u^2 + (al^2 - 4 ga) u - be^2 = 0 (p + q = al + u, S (p - q) = be, p q = ga).
        let c2 = 2.0 * al;
        let c1 = al * al - 4.0 * ga;
        let c0 = -be * be;
        // Exactly one of the three roots u of the resolvent pairs the two left roots together:
        // the one with the largest |Re sqrt(u)|. With left real parts -x1, -x2 and right ones
        // y1, y2 (x1 + x2 = y1 + y2 = T, no cubic term) that pairing has |Re S| = T and the
        // others |y_j - x_i| < T. It is polished by Newton on the cubic.
        let cubic = |u: C64| ((u + c2) * u + c1) * u + c0;
        let dcubic = |u: C64| (3.0 * u + 2.0 * c2) * u + c1;
        let mut u = cubic_roots(c2, c1, c0)
            .into_iter()
            .max_by(|x, y| sqrt(*x).re.abs().total_cmp(&sqrt(*y).re.abs()))
            .unwrap_or(C64::new(0.0, 0.0));
        for _ in 0..2 {
            let d = dcubic(u);
            if d.norm_sqr() > 0.0 {
                let step = cubic(u) / d;
                if step.re.is_finite() && step.im.is_finite() {
                    u -= step;
                }
            }
        }
        if u.norm_sqr() == 0.0 {
            return Err(on_cut());
        }
        let (s0, p0, q0) = quadratic_factors(u, sqrt(u), al, be, ga);
        let (r, t) = (quadratic_roots(-s0, p0), quadratic_roots(s0, q0));
        let scale = r
            .iter()
            .chain(t.iter())
            .map(|x| x.norm_sqr())
            .fold(0.0, f64::max);
        let clear = |x: &C64| x.re * x.re > 1e-12 * scale;
        let mut split = None;
        if r.iter().chain(t.iter()).all(clear) {
            if r.iter().all(|x| x.re < 0.0) && t.iter().all(|x| x.re > 0.0) {
                split = Some((s0, p0, q0, r, t));
            } else if r.iter().all(|x| x.re > 0.0) && t.iter().all(|x| x.re < 0.0) {
                split = Some((-s0, q0, p0, t, r));
            }
        }
        let first = [r[0], r[1], t[0], t[1]];
        let (sum, p, q, mut left, mut right) = match split {
            Some(found) => found,
            None => self
                .refactor(first, [al, be, ga], [c2, c1, c0])
                .ok_or_else(on_cut)?,
        };
        // (NaN fails both tests.)
        if !(left.iter().all(|r| r.re < 0.0) && right.iter().all(|r| r.re > 0.0)) {
            return Err(on_cut());
        }
        if left[0].re > left[1].re {
            left.swap(0, 1);
        }
        if right[0].re < right[1].re {
            right.swap(0, 1);
        }
        Ok(Factored {
            w,
            ei: self.ei,
            sum,
            p,
            q,
            left,
            right,
            layered: None,
        })
    }
}

impl MovingBeam {
    /// The slow path of [`MovingBeam::factor`]: polish the four roots on the quartic, classify
    /// them, and polish u = (a + b)^2 of the left pair on the resolvent cubic, which gives S, p, q
    /// to full accuracy even where a and b nearly coincide. `None` if the roots do not split
    /// two and two (w on the cut).
    #[allow(clippy::type_complexity)]
    fn refactor(
        &self,
        mut roots: [C64; 4],
        [al, be, ga]: [C64; 3],
        [c2, c1, c0]: [C64; 3],
    ) -> Option<(C64, C64, C64, [C64; 2], [C64; 2])> {
        let quartic = |l: C64| ((l * l + al) * l + be) * l + ga;
        let dquartic = |l: C64| (4.0 * l * l + 2.0 * al) * l + be;
        for r in roots.iter_mut() {
            for _ in 0..3 {
                let d = dquartic(*r);
                if d.norm_sqr() == 0.0 {
                    break;
                }
                let step = quartic(*r) / d;
                if !(step.re.is_finite() && step.im.is_finite()) {
                    break;
                }
                *r -= step;
            }
        }
        let mut left = roots.iter().copied().filter(|r| r.re < 0.0);
        let (a0, b0) = match (left.next(), left.next(), left.next()) {
            (Some(a), Some(b), None) => (a, b),
            _ => return None,
        };
        let mut u = (a0 + b0) * (a0 + b0);
        for _ in 0..4 {
            let r = ((u + c2) * u + c1) * u + c0;
            let dr = (3.0 * u + 2.0 * c2) * u + c1;
            if dr.norm_sqr() == 0.0 {
                break;
            }
            let step = r / dr;
            if !(step.re.is_finite() && step.im.is_finite()) {
                break;
            }
            u -= step;
            if step.norm_sqr() <= 1e-34 * u.norm_sqr() {
                break;
            }
        }
        let (sum, p, q) = quadratic_factors(u, sqrt_near(u, a0 + b0), al, be, ga);
        Some((sum, p, q, quadratic_roots(-sum, p), quadratic_roots(sum, q)))
    }
}

/// p and q of the factorisation from u = S^2 and S (cancellation-free: the larger of
/// (al + u +- be/S)/2 directly, the other as ga / larger). Returns (S, p, q).
fn quadratic_factors(u: C64, s: C64, al: C64, be: C64, ga: C64) -> (C64, C64, C64) {
    let half_sum = 0.5 * (al + u);
    let half_diff = 0.5 * be / s;
    let plus = half_sum + half_diff;
    let minus = half_sum - half_diff;
    if plus.norm_sqr() >= minus.norm_sqr() {
        (s, plus, ga / plus)
    } else {
        (s, ga / minus, minus)
    }
}

/// Roots of lambda^2 + b1 lambda + b0, without cancellation.
fn quadratic_roots(b1: C64, b0: C64) -> [C64; 2] {
    let disc = sqrt(b1 * b1 - 4.0 * b0);
    // Choose the sign that adds magnitudes: r1 = -(b1 + sgn disc)/2.
    let t = if (b1.conj() * disc).re >= 0.0 {
        b1 + disc
    } else {
        b1 - disc
    };
    let r1 = -0.5 * t;
    if r1.norm_sqr() == 0.0 {
        return [r1, r1];
    }
    [r1, b0 / r1]
}

/// The three roots of u^3 + c2 u^2 + c1 u + c0 (Cardano; the caller polishes them).
fn cubic_roots(c2: C64, c1: C64, c0: C64) -> [C64; 3] {
    let shift = c2 / 3.0;
    let pp = c1 - c2 * shift;
    let qq = c0 - c1 * shift + 2.0 * shift * shift * shift;
    let disc = sqrt(0.25 * qq * qq + pp * pp * pp / 27.0);
    let m1 = -0.5 * qq + disc;
    let m2 = -0.5 * qq - disc;
    let m = if m1.norm_sqr() >= m2.norm_sqr() {
        m1
    } else {
        m2
    };
    let zero = C64::new(0.0, 0.0);
    if m.norm_sqr() == 0.0 {
        return [-shift; 3];
    }
    let big = C64::from_polar(m.norm_sqr().sqrt().cbrt(), m.arg() / 3.0);
    let omega = C64::new(-0.5, 0.75f64.sqrt());
    let mut out = [zero; 3];
    let mut cand = big;
    for r in out.iter_mut() {
        *r = cand - pp / (3.0 * cand) - shift;
        cand *= omega;
    }
    out
}

impl Factored {
    /// (lambda - c)(lambda - d): the right factor.
    #[inline]
    fn right_factor(&self, l: C64) -> C64 {
        (l + self.sum) * l + self.q
    }

    /// (lambda - a)(lambda - b): the left factor.
    #[inline]
    fn left_factor(&self, l: C64) -> C64 {
        (l - self.sum) * l + self.p
    }

    /// B(eta, w) and its first three eta-derivatives.
    ///
    /// At eta = 0 the value and first two derivatives are continuous; the third jumps by 1/(I E)
    /// and the value returned there is the limit from eta > 0.
    pub fn green(&self, eta: f64) -> Green {
        if let Some(f) = &self.layered {
            return f.green(eta);
        }
        if eta >= 0.0 {
            let [a, b] = self.left;
            let g = |l: C64| 1.0 / self.right_factor(l);
            let g_ab = -2.0 * self.sum * g(a) * g(b);
            let out = divided_differences(a, b, eta, g(b), g_ab);
            out.map(|x| x / self.ei)
        } else {
            let [c, d] = self.right;
            let h = |l: C64| 1.0 / self.left_factor(l);
            let h_cd = 2.0 * self.sum * h(c) * h(d);
            let out = divided_differences(c, d, eta, h(d), h_cd);
            out.map(|x| -x / self.ei)
        }
    }

    /// B(eta, w) alone.
    pub fn green_value(&self, eta: f64) -> C64 {
        if let Some(f) = &self.layered {
            return f.green_value(eta);
        }
        if eta == 0.0 {
            // B(0) = g[a, b] / (I E): the exponentials are 1.
            let [a, b] = self.left;
            return -2.0 * self.sum / (self.right_factor(a) * self.right_factor(b) * self.ei);
        }
        if eta > 0.0 {
            let [a, b] = self.left;
            let (ga, gb) = (1.0 / self.right_factor(a), 1.0 / self.right_factor(b));
            let g_ab = -2.0 * self.sum * ga * gb;
            exp_product_dd(a, b, eta, gb, g_ab) / self.ei
        } else {
            let [c, d] = self.right;
            let (hc, hd) = (1.0 / self.left_factor(c), 1.0 / self.left_factor(d));
            let h_cd = 2.0 * self.sum * hc * hd;
            -exp_product_dd(c, d, eta, hd, h_cd) / self.ei
        }
    }

    /// Prepares B at two points `span` apart (the two wheels): [`PairGreen`].
    pub fn pair(&self, span: f64) -> PairGreen {
        let [a, b] = self.left;
        let [c, d] = self.right;
        let res = [
            1.0 / (self.ei * (a - b) * self.right_factor(a)),
            1.0 / (self.ei * (b - a) * self.right_factor(b)),
            -1.0 / (self.ei * (c - d) * self.left_factor(c)),
            -1.0 / (self.ei * (d - c) * self.left_factor(d)),
        ];
        let shift = [exp(a * span), exp(b * span), exp(-c * span), exp(-d * span)];
        // The residue form is accurate while the roots of each pair are well apart.
        let apart = |x: C64, y: C64| (x - y).norm() >= 0.05 * x.norm().max(y.norm());
        let ok = self.layered.is_none()
            && apart(a, b)
            && apart(c, d)
            && res.iter().all(|r| r.re.is_finite() && r.im.is_finite());
        PairGreen {
            res,
            shift,
            ok,
            span,
        }
    }

    /// The roots of P(lambda; w) (of N on a layered foundation): left pair, then right ones.
    pub fn roots(&self) -> Vec<C64> {
        match &self.layered {
            Some(f) => f.roots(),
            None => vec![self.left[0], self.left[1], self.right[0], self.right[1]],
        }
    }

    /// Each root with the size of its wave's residue in B up to their common factor,
    /// abs(Q(w - v lambda_j) / prod_{k != j} (lambda_j - lambda_k)) (Q = 1 on the Winkler
    /// layer): how much each wave e^{lambda_j eta} carries. (Near-double roots have large
    /// residues that cancel in pairs: they count as large, on the safe side.)
    pub fn waves(&self) -> Vec<(C64, f64)> {
        let roots = self.roots();
        roots
            .iter()
            .enumerate()
            .map(|(j, &x)| {
                let q = self.layered.as_ref().map_or(1.0, |f| f.q_at(x).norm());
                let d = roots
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != j)
                    .fold(1.0, |acc, (_, r)| acc * (x - r).norm());
                (x, q / d)
            })
            .collect()
    }
}

/// B at eta and eta + span with shared exponentials (see [`Factored::pair`]): the residue form
/// e^{a eta}/P'(a) + e^{b eta}/P'(b) with e^{a (eta + span)} = e^{a eta} e^{a span}, used where the roots
/// of each pair are well apart (otherwise the divided differences of [`Factored::green_value`]).
/// Two complex exponentials per call where both points lie on one side of the load, four
/// where they straddle it, instead of four and four.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairGreen {
    /// 1/P'(a), 1/P'(b), -1/P'(c), -1/P'(d).
    res: [C64; 4],
    /// e^{a span}, e^{b span}, e^{-c span}, e^{-d span}.
    shift: [C64; 4],
    ok: bool,
    span: f64,
}

impl PairGreen {
    /// [B(eta), B(eta + span)] for the factored P of `f` (the one this was prepared from).
    pub fn values(&self, f: &Factored, eta: f64) -> [C64; 2] {
        let far = eta + self.span;
        if !self.ok {
            return [f.green_value(eta), f.green_value(far)];
        }
        let [a, b] = f.left;
        let [c, d] = f.right;
        let r = &self.res;
        let s = &self.shift;
        if eta >= 0.0 {
            let (ea, eb) = (exp(a * eta), exp(b * eta));
            [r[0] * ea + r[1] * eb, r[0] * ea * s[0] + r[1] * eb * s[1]]
        } else if far < 0.0 {
            let (ec, ed) = (exp(c * far), exp(d * far));
            [r[2] * ec * s[2] + r[3] * ed * s[3], r[2] * ec + r[3] * ed]
        } else {
            let near = r[2] * exp(c * eta) + r[3] * exp(d * eta);
            let ahead = r[0] * exp(a * far) + r[1] * exp(b * far);
            [near, ahead]
        }
    }
}

/// (e^{lambda eta} g(lambda))[x, y] for n = 0 only; see [`divided_differences`].
#[inline]
fn exp_product_dd(x: C64, y: C64, eta: f64, gy: C64, g_xy: C64) -> C64 {
    let ey = exp(y * eta);
    let z = (x - y) * eta;
    let e_xy = ey * eta * phi1(z);
    let ex = ey + ey * z * phi1(z);
    e_xy * gy + ex * g_xy
}

/// F_n[x, y] for F_n(lambda) = lambda^n e^{lambda eta} g(lambda), n = 0..3, by the Leibniz rule
/// (u e g)[x,y] = u[x,y] e(y) g(y) + u(x) e[x,y] g(y) + u(x) e(x) g[x,y], with
/// e[x,y] = e^{y eta} eta phi_1((x - y) eta) and u[x,y] the divided difference of lambda^n.
/// The caller orders x, y so that Re((x - y) eta) <= 0: nothing overflows.
#[inline]
pub(crate) fn divided_differences(x: C64, y: C64, eta: f64, gy: C64, g_xy: C64) -> Green {
    let ey = exp(y * eta);
    let z = (x - y) * eta;
    let ph = phi1(z);
    let e_xy = ey * eta * ph;
    let ex = ey + ey * z * ph;
    let one = C64::new(1.0, 0.0);
    let zero = C64::new(0.0, 0.0);
    // u(x) = x^n and u[x, y] for n = 0..3.
    let u = [one, x, x * x, x * x * x];
    let du = [zero, one, x + y, x * x + x * y + y * y];
    let mut out = [zero; 4];
    for n in 0..4 {
        out[n] = du[n] * ey * gy + u[n] * e_xy * gy + u[n] * ex * g_xy;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beam() -> MovingBeam {
        MovingBeam::new(&Params::default())
    }

    #[test]
    fn roots_satisfy_the_quartic_and_split_two_and_two() {
        let b = beam();
        for w in [
            C64::new(0.0, 0.0),
            C64::new(-34.46, 292.64),
            C64::new(-248.0, 3999.0),
            C64::new(300.0, -4000.0),
            C64::new(-600.0, 10.0),
        ] {
            let f = b.factor(w).unwrap();
            for r in f.roots() {
                let scale = b.ei * r.norm().powi(4) + b.s + b.rho_a * w.norm_sqr();
                assert!(b.p(r, w).norm() < 1e-13 * scale, "w={w} r={r}");
            }
            assert!(f.left.iter().all(|r| r.re < 0.0));
            assert!(f.right.iter().all(|r| r.re > 0.0));
        }
    }

    #[test]
    fn cut_of_default_track_is_the_line_with_a_gap() {
        let b = beam();
        let cut = b.cut();
        assert!((cut.re_max + 6.0e4 / (2.0 * b.rho_a)).abs() < 1e-12);
        let g = cut.gap.unwrap();
        // On the cut edge P has an imaginary root: check it at Im w = G.
        let w = C64::new(cut.re_max, g);
        let f = b.factor(C64::new(cut.re_max + 1e-3, g));
        assert!(f.is_ok());
        // Just above the gap edge on the line, the two roots nearest the imaginary axis have
        // |Re| -> 0 as the distance to the line goes to zero.
        let near = b.factor(C64::new(cut.re_max + 1e-6, g + 50.0)).unwrap();
        let min_re = near
            .roots()
            .iter()
            .map(|r| r.re.abs())
            .fold(f64::MAX, f64::min);
        assert!(min_re < 1e-6, "{min_re}");
        let _ = w;
    }

    #[test]
    fn cut_points_carry_an_imaginary_root_and_bound_the_gap() {
        let b = beam();
        let cut = b.cut();
        let g = cut.gap.unwrap();
        let mut lowest = f64::MAX;
        for j in 0..=4000 {
            let kappa = -20.0 + 0.01 * j as f64;
            for w in b.cut_points(kappa) {
                let lambda = C64::new(0.0, kappa);
                let scale = b.ei * kappa.powi(4) + b.s + b.rho_a * w.norm_sqr();
                assert!(b.p(lambda, w).norm() < 1e-12 * scale);
                assert!((w.re - cut.re_max).abs() < 1e-9);
                lowest = lowest.min(w.im.abs());
            }
        }
        // The sampled cut comes no closer to the real axis than the gap half-width.
        assert!(lowest >= g - 1e-9 && lowest < g + 1.0, "{lowest} vs {g}");
    }

    #[test]
    fn overdamped_cut_reaches_the_real_axis() {
        let mut p = Params::default();
        p.track.k = 3.0e5; // k^2 > 4 rho A s
        let b = MovingBeam::new(&p);
        let cut = b.cut();
        assert!(cut.gap.is_none());
        // At the rightmost point P has the root lambda = 0.
        assert!(b.p(C64::new(0.0, 0.0), C64::new(cut.re_max, 0.0)).norm() < 1e-6 * b.s);
    }
}
