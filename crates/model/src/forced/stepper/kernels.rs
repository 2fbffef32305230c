//! The two loops a step with inputs spends its time in, written over blocks of [`LANES`]
//! modes (the step) and over the outputs (the output pass) so that they run in vector
//! registers. The vectors run across independent sums (modes, outputs), never along one, so the
//! results do not depend on the vector width the processor offers.

use multiversion::multiversion;

use super::{Block, Factors, Tables, LANES};
use crate::forced::realization::OUTPUTS;
use crate::forced::INPUTS;
use crate::response::NEGLIGIBLE_AMPLITUDE;

/// sum_i beta_{k i} x_i for one block of modes (its rows of beta, one per input), real and
/// imaginary parts.
#[inline(always)]
fn drive(re: &[Block], im: &[Block], x: &[f64]) -> (Block, Block) {
    let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
    for ((br, bi), xi) in re.iter().zip(im).zip(x) {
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
/// factors and drives are zero, so it stays zero); a negligible part becomes zero. Block by
/// block: every array of the loop is a whole block, so nothing is index-checked inside it.
/// `FIXED` is the number of inputs when known at compile time (the wagon's), 0 otherwise.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn step_body<const FIXED: usize>(
    t: &Tables,
    f: &Factors,
    zr: &mut [f64],
    zi: &mut [f64],
    u: &[f64],
    u_dot: &[f64],
    with_u: bool,
    with_rate: bool,
) {
    let stride = if FIXED > 0 { FIXED } else { t.stride };
    let (u, u_dot) = if FIXED > 0 {
        (&u[..FIXED], &u_dot[..FIXED])
    } else {
        (u, u_dot)
    };
    let blocks = zr
        .chunks_exact_mut(LANES)
        .zip(zi.chunks_exact_mut(LANES))
        .zip(
            f.blocks.iter().zip(
                t.beta_re
                    .chunks_exact(stride)
                    .zip(t.beta_im.chunks_exact(stride)),
            ),
        );
    for ((zr, zi), (fb, (br, bi))) in blocks {
        let (mut nr, mut ni) = ([0.0; LANES], [0.0; LANES]);
        for j in 0..LANES {
            nr[j] = fb.er[j] * zr[j] - fb.ei[j] * zi[j];
            ni[j] = fb.er[j] * zi[j] + fb.ei[j] * zr[j];
        }
        if with_u {
            add_product(&mut nr, &mut ni, (&fb.f1r, &fb.f1i), drive(br, bi, u));
        }
        if with_rate {
            add_product(&mut nr, &mut ni, (&fb.f2r, &fb.f2i), drive(br, bi, u_dot));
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

/// [`step_body`] for the wagon's number of inputs (unrolled) or any other.
#[allow(clippy::too_many_arguments)]
#[multiversion(targets("x86_64+avx2+avx"))]
pub(super) fn step(
    t: &Tables,
    f: &Factors,
    zr: &mut [f64],
    zi: &mut [f64],
    u: &[f64],
    u_dot: &[f64],
    with_u: bool,
    with_rate: bool,
) {
    if t.inputs == INPUTS {
        step_body::<INPUTS>(t, f, zr, zi, u, u_dot, with_u, with_rate)
    } else {
        step_body::<0>(t, f, zr, zi, u, u_dot, with_u, with_rate)
    }
}

/// y = D u + D1 u' + sum_k Re(out_k zeta_k): the non-zero feed-through columns, then the sum
/// over the modes outside and the outputs inside, accumulated in `acc` (of the outputs'
/// length: an array when it is known at compile time).
#[inline(always)]
fn outputs_body(t: &Tables, zr: &[f64], zi: &[f64], u: &[f64], u_dot: &[f64], acc: &mut [f64]) {
    let no = acc.len();
    for f in &t.feed {
        let x = if f.rate { u_dot[f.i] } else { u[f.i] };
        for (a, c) in acc.iter_mut().zip(&f.column[..no]) {
            *a += c * x;
        }
    }
    if no == 0 {
        return;
    }
    let modes = zr
        .iter()
        .zip(zi)
        .zip(t.out_re.chunks_exact(no).zip(t.out_im.chunks_exact(no)));
    for ((r, i), (cr, ci)) in modes {
        for ((a, cr), ci) in acc.iter_mut().zip(cr).zip(ci) {
            *a += cr * r - ci * i;
        }
    }
}

/// [`outputs_body`] for the wagon's rows (on a stack array of known length) or any others.
#[multiversion(targets("x86_64+avx2+avx"))]
pub(super) fn outputs(t: &Tables, zr: &[f64], zi: &[f64], u: &[f64], u_dot: &[f64], y: &mut [f64]) {
    if t.outputs == OUTPUTS {
        let mut acc = [0.0; OUTPUTS];
        outputs_body(t, zr, zi, u, u_dot, &mut acc);
        y[..OUTPUTS].copy_from_slice(&acc);
    } else {
        let y = &mut y[..t.outputs];
        y.fill(0.0);
        outputs_body(t, zr, zi, u, u_dot, y);
    }
}
