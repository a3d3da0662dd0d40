//! Gathering [`LANES`] node records into a block's per-component arrays on x86-64: each
//! 24-byte record is read as two loads, (ω_x, ω_y, ω_z, r) and (g, b), and those of
//! four records are transposed in registers. Moving whole records
//! and shuffling them costs a fraction of loading each float on its own and storing
//! it into its lane. SSE2 (every x86-64) takes four records per step; AVX2 puts two
//! records in each 32-byte register and takes eight per step. Loads and shuffles
//! move bits unchanged, so both fill the block identically.

#![cfg(target_arch = "x86_64")]

use std::arch::x86_64::{
    __m128, __m256, _MM_HINT_T0, _mm_castpd_ps, _mm_load_sd, _mm_loadu_ps, _mm_movehl_ps,
    _mm_movelh_ps, _mm_prefetch, _mm_storeu_ps, _mm_unpackhi_ps, _mm_unpacklo_ps, _mm256_set_m128,
    _mm256_shuffle_ps, _mm256_storeu_ps, _mm256_unpackhi_ps, _mm256_unpacklo_ps,
};

use super::block::Block;
use crate::lanes::LANES;
use crate::light::NodeRecord;

/// Record `i` of `recs` as (ω_x, ω_y, ω_z, r) and (g, b, 0, 0).
///
/// # Safety
///
/// `i` must be in range (a [`NodeRecord`] is six f32 without padding).
#[inline(always)]
unsafe fn halves(recs: &[NodeRecord], i: u32) -> (__m128, __m128) {
    // SAFETY: the caller guarantees `i` is in range; a record is 6 f32, read as 4 and 2.
    unsafe {
        let p = recs.as_ptr().add(i as usize).cast::<f32>();
        let hi = _mm_castpd_ps(_mm_load_sd(p.add(4).cast::<f64>()));
        (_mm_loadu_ps(p), hi)
    }
}

/// Asks for the cache line of record pointer `r` (a hint, which may point anywhere: it
/// reads nothing and has no effect on results).
#[inline(always)]
pub(super) fn prefetch(r: *const NodeRecord) {
    prefetch_bytes(r.cast::<u8>());
}

/// Asks for the cache line holding byte pointer `p` (a hint, as [`prefetch`]).
#[inline(always)]
pub(super) fn prefetch_bytes(p: *const u8) {
    // SAFETY: SSE is part of x86-64; a prefetch never faults.
    unsafe { _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>()) };
}

/// SSE2: four records at a time.
///
/// # Safety
///
/// Every index of `idx[..LANES]` must be in range of `recs`.
#[inline(always)]
pub(super) unsafe fn records_sse2(recs: &[NodeRecord], idx: &[u32], b: &mut Block) {
    assert!(idx.len() >= LANES);
    for o in (0..LANES).step_by(4) {
        // SAFETY: the caller guarantees the indices are in range.
        let [(l0, h0), (l1, h1), (l2, h2), (l3, h3)] =
            std::array::from_fn(|k| unsafe { halves(recs, idx[o + k]) });
        // SAFETY: SSE2 is part of x86-64; the stores write lanes o..o + 4 of 8-lane
        // arrays.
        unsafe {
            let t0 = _mm_unpacklo_ps(l0, l1); // x0 x1 y0 y1
            let t1 = _mm_unpackhi_ps(l0, l1); // z0 z1 r0 r1
            let t2 = _mm_unpacklo_ps(l2, l3); // x2 x3 y2 y3
            let t3 = _mm_unpackhi_ps(l2, l3); // z2 z3 r2 r3
            let u0 = _mm_unpacklo_ps(h0, h1); // g0 g1 b0 b1
            let u1 = _mm_unpacklo_ps(h2, h3); // g2 g3 b2 b3
            _mm_storeu_ps(b.w[0][o..].as_mut_ptr(), _mm_movelh_ps(t0, t2));
            _mm_storeu_ps(b.w[1][o..].as_mut_ptr(), _mm_movehl_ps(t2, t0));
            _mm_storeu_ps(b.w[2][o..].as_mut_ptr(), _mm_movelh_ps(t1, t3));
            _mm_storeu_ps(b.l[0][o..].as_mut_ptr(), _mm_movehl_ps(t3, t1));
            _mm_storeu_ps(b.l[1][o..].as_mut_ptr(), _mm_movelh_ps(u0, u1));
            _mm_storeu_ps(b.l[2][o..].as_mut_ptr(), _mm_movehl_ps(u1, u0));
        }
    }
}

/// AVX2: eight records per step, lanes o..o + 4 in the low halves of the registers
/// and o + 4..o + 8 in the high halves.
///
/// # Safety
///
/// Every index of `idx[..LANES]` must be in range of `recs`, and the CPU must have
/// AVX2.
#[target_feature(enable = "avx2")]
#[inline]
pub(super) unsafe fn records_avx2(recs: &[NodeRecord], idx: &[u32], b: &mut Block) {
    assert!(idx.len() >= LANES);
    for o in (0..LANES).step_by(8) {
        let pair = |k: usize| -> (__m256, __m256) {
            // SAFETY: the caller guarantees the indices are in range.
            let ((la, ha), (lb, hb)) =
                unsafe { (halves(recs, idx[o + k]), halves(recs, idx[o + k + 4])) };
            (_mm256_set_m128(lb, la), _mm256_set_m128(hb, ha))
        };
        let (l0, h0) = pair(0);
        let (l1, h1) = pair(1);
        let (l2, h2) = pair(2);
        let (l3, h3) = pair(3);
        let t0 = _mm256_unpacklo_ps(l0, l1);
        let t1 = _mm256_unpackhi_ps(l0, l1);
        let t2 = _mm256_unpacklo_ps(l2, l3);
        let t3 = _mm256_unpackhi_ps(l2, l3);
        let u0 = _mm256_unpacklo_ps(h0, h1);
        let u1 = _mm256_unpacklo_ps(h2, h3);
        // SAFETY: each store writes lanes o..o + 8 of a LANES-lane array.
        unsafe {
            _mm256_storeu_ps(b.w[0][o..].as_mut_ptr(), _mm256_shuffle_ps::<0x44>(t0, t2));
            _mm256_storeu_ps(b.w[1][o..].as_mut_ptr(), _mm256_shuffle_ps::<0xee>(t0, t2));
            _mm256_storeu_ps(b.w[2][o..].as_mut_ptr(), _mm256_shuffle_ps::<0x44>(t1, t3));
            _mm256_storeu_ps(b.l[0][o..].as_mut_ptr(), _mm256_shuffle_ps::<0xee>(t1, t3));
            _mm256_storeu_ps(b.l[1][o..].as_mut_ptr(), _mm256_shuffle_ps::<0x44>(u0, u1));
            _mm256_storeu_ps(b.l[2][o..].as_mut_ptr(), _mm256_shuffle_ps::<0xee>(u0, u1));
        }
    }
}
