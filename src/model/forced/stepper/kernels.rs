//! The two loops a step with inputs spends its time in, written over blocks of [`LANES`]
//! modes (the step) and over the outputs (the output pass) so that they run in vector
//! registers. The vectors run across independent sums (modes, outputs), never along one, so the
//! results do not depend on the vector width the processor offers.

use multiversion::multiversion;

use super::{Factors, Tables, INPUTS, LANES, OUTPUTS};

type Block = [f64; LANES];

/// The block of `v` starting at mode `k0`.
#[inline(always)]
fn block(v: &[f64], k0: usize) -> Block {
    let mut b = [0.0; LANES];
    b.copy_from_slice(&v[k0..k0 + LANES]);
    b
}

/// sum_i beta_{k i} x_i for the block of modes at k0, real and imaginary parts.
#[inline(always)]
fn drive(t: &Tables, k0: usize, x: &[f64; INPUTS]) -> (Block, Block) {
    let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
    for (i, xi) in x.iter().enumerate() {
        let br = block(&t.beta_re, i * t.padded + k0);
        let bi = block(&t.beta_im, i * t.padded + k0);
        for j in 0..LANES {
            ar[j] += br[j] * xi;
            ai[j] += bi[j] * xi;
        }
    }
    (ar, ai)
}

/// zeta_k <- e_k zeta_k + f1_k (beta_k . u) + f2_k (beta_k . u'), every mode (the padding's
/// factors and drives are zero, so it stays zero).
#[allow(clippy::too_many_arguments)]
#[multiversion(targets("x86_64+avx2+avx"))]
pub(super) fn step(
    t: &Tables,
    f: &Factors,
    zr: &mut [f64],
    zi: &mut [f64],
    u: &[f64; INPUTS],
    u_dot: &[f64; INPUTS],
    with_u: bool,
    with_rate: bool,
) {
    for k0 in (0..t.padded).step_by(LANES) {
        let (r, i) = (block(zr, k0), block(zi, k0));
        let (er, ei) = (block(&f.er, k0), block(&f.ei, k0));
        let (mut nr, mut ni) = ([0.0; LANES], [0.0; LANES]);
        for j in 0..LANES {
            nr[j] = er[j] * r[j] - ei[j] * i[j];
            ni[j] = er[j] * i[j] + ei[j] * r[j];
        }
        if with_u {
            let (ar, ai) = drive(t, k0, u);
            let (gr, gi) = (block(&f.f1r, k0), block(&f.f1i, k0));
            for j in 0..LANES {
                nr[j] += gr[j] * ar[j] - gi[j] * ai[j];
                ni[j] += gr[j] * ai[j] + gi[j] * ar[j];
            }
        }
        if with_rate {
            let (ar, ai) = drive(t, k0, u_dot);
            let (gr, gi) = (block(&f.f2r, k0), block(&f.f2i, k0));
            for j in 0..LANES {
                nr[j] += gr[j] * ar[j] - gi[j] * ai[j];
                ni[j] += gr[j] * ai[j] + gi[j] * ar[j];
            }
        }
        zr[k0..k0 + LANES].copy_from_slice(&nr);
        zi[k0..k0 + LANES].copy_from_slice(&ni);
    }
}

/// y = D u + D1 u' + sum_k Re(out_k zeta_k): the non-zero feed-through columns, then the sum
/// over the modes outside and the outputs inside.
#[multiversion(targets("x86_64+avx2+avx"))]
pub(super) fn outputs(
    t: &Tables,
    zr: &[f64],
    zi: &[f64],
    u: &[f64; INPUTS],
    u_dot: &[f64; INPUTS],
    y: &mut [f64; OUTPUTS],
) {
    let mut acc = [0.0; OUTPUTS];
    for f in &t.feed {
        let x = if f.rate { u_dot[f.i] } else { u[f.i] };
        for o in 0..OUTPUTS {
            acc[o] += f.column[o] * x;
        }
    }
    for (k, (r, i)) in zr.iter().zip(zi).enumerate() {
        let cr = &t.out_re[k * OUTPUTS..(k + 1) * OUTPUTS];
        let ci = &t.out_im[k * OUTPUTS..(k + 1) * OUTPUTS];
        for o in 0..OUTPUTS {
            acc[o] += cr[o] * r - ci[o] * i;
        }
    }
    *y = acc;
}
