//! The two loops a step with inputs spends its time in, written over blocks of [`LANES`]
//! modes (the step) and over the outputs (the output pass) so that they run in vector
//! registers. The vectors run across independent sums (modes, outputs), never along one, so the
//! results do not depend on the vector width the processor offers.

use multiversion::multiversion;

use super::{BetaBlock, Factors, Tables, INPUTS, LANES, OUTPUTS};
use crate::response::NEGLIGIBLE_AMPLITUDE;

type Block = [f64; LANES];

/// sum_i beta_{k i} x_i for one block of modes, real and imaginary parts.
#[inline(always)]
fn drive(b: &BetaBlock, x: &[f64; INPUTS]) -> (Block, Block) {
    let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
    for ((br, bi), xi) in b.re.iter().zip(&b.im).zip(x) {
        for j in 0..LANES {
            ar[j] += br[j] * xi;
            ai[j] += bi[j] * xi;
        }
    }
    (ar, ai)
}

/// n += g a for complex n, g, a by parts.
#[inline(always)]
fn add_product(
    nr: &mut Block,
    ni: &mut Block,
    (gr, gi): (&Block, &Block),
    (ar, ai): (Block, Block),
) {
    for j in 0..LANES {
        nr[j] += gr[j] * ar[j] - gi[j] * ai[j];
        ni[j] += gr[j] * ai[j] + gi[j] * ar[j];
    }
}

/// zeta_k <- e_k zeta_k + f1_k (beta_k . u) + f2_k (beta_k . u'), every mode (the padding's
/// factors and drives are zero, so it stays zero); a negligible part becomes zero. Block by block: every array of the loop is
/// a whole block, so nothing is index-checked inside it.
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
    let blocks = zr
        .chunks_exact_mut(LANES)
        .zip(zi.chunks_exact_mut(LANES))
        .zip(f.blocks.iter().zip(&t.beta));
    for ((zr, zi), (fb, bb)) in blocks {
        let (mut nr, mut ni) = ([0.0; LANES], [0.0; LANES]);
        for j in 0..LANES {
            nr[j] = fb.er[j] * zr[j] - fb.ei[j] * zi[j];
            ni[j] = fb.er[j] * zi[j] + fb.ei[j] * zr[j];
        }
        if with_u {
            add_product(&mut nr, &mut ni, (&fb.f1r, &fb.f1i), drive(bb, u));
        }
        if with_rate {
            add_product(&mut nr, &mut ni, (&fb.f2r, &fb.f2i), drive(bb, u_dot));
        }
        // Negligible amplitudes become zero (see NEGLIGIBLE_AMPLITUDE: no subnormal numbers).
        for j in 0..LANES {
            nr[j] = if nr[j].abs() < NEGLIGIBLE_AMPLITUDE {
                0.0
            } else {
                nr[j]
            };
            ni[j] = if ni[j].abs() < NEGLIGIBLE_AMPLITUDE {
                0.0
            } else {
                ni[j]
            };
        }
        zr.copy_from_slice(&nr);
        zi.copy_from_slice(&ni);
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
    let modes = zr.iter().zip(zi).zip(
        t.out_re
            .chunks_exact(OUTPUTS)
            .zip(t.out_im.chunks_exact(OUTPUTS)),
    );
    for ((r, i), (cr, ci)) in modes {
        for o in 0..OUTPUTS {
            acc[o] += cr[o] * r - ci[o] * i;
        }
    }
    *y = acc;
}
