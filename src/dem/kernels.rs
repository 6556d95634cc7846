//! The three kernels of a step — the force stage and the two element passes — each in the
//! copy the CPU runs fastest: compiled for AVX2 (`dem::avx`) where the CPU has it, else the
//! portable lanes (`dem::lanes::F4`). Both copies give the same bits.

use super::beams::BeamSet;
use super::elements::ElementSet;
use super::forces::{Load3, loads_into};
use super::lanes::{F4, LANES, avx2};
use super::passes::{Bad, Body, Kick, Kicked, Moving, first_half_in, second_half_in};
use rayon::prelude::*;

/// Beams per rayon task (a multiple of [`LANES`]).
const BEAM_CHUNK: usize = 2048;
const _: () = assert!(BEAM_CHUNK.is_multiple_of(LANES));

/// Every beam's load into `out` (one slot per beam), in parallel.
pub(crate) fn beam_loads(e: &ElementSet, b: &BeamSet, out: &mut [Load3]) {
    let wide = avx2();
    out.par_chunks_mut(BEAM_CHUNK).enumerate().for_each(|(c, chunk)| {
        let first = c * BEAM_CHUNK;
        #[cfg(target_arch = "x86_64")]
        if wide {
            // SAFETY: the CPU has AVX2, checked just above.
            unsafe { super::avx::loads(e, b, first, chunk) };
            return;
        }
        let _ = wide;
        loads_into::<F4>(e, b, first, chunk);
    });
}

/// The first half kick (damping decay first) and the drift of the elements `m` under the
/// loads of `body`. Returns the kinetic energy the decay removed [J], summed in element order.
pub(crate) fn first_half(m: Moving, body: Body, kick: Kick) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { super::avx::first_half(m, body, kick) };
    }
    first_half_in::<F4>(m, body, kick)
}

/// The second half kick (damping decay after it) of the elements `k` under the new loads of
/// `body`, and their health check. Returns the kinetic energy the decay removed [J] and the
/// first bad element of the run.
pub(crate) fn second_half(k: Kicked, body: Body, kick: Kick) -> (f64, Bad) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { super::avx::second_half(k, body, kick) };
    }
    second_half_in::<F4>(k, body, kick)
}
