//! The fast power fit's two hot loops with AVX2 and FMA intrinsics: eight f32 lanes in one
//! register for the coarse pass, eight f64 lanes in two for the Newton sums. Each mirrors the
//! portable loop of the same name in `mod.rs` operation for operation, so both give the same
//! bits. Written with intrinsics because the compiler vectorizes the portable loops along the
//! wrong axis (blocks instead of lanes) and spends most of its time shuffling.

use std::arch::x86_64::*;

use super::{
    series_terms, Lanes, PowerBatch, Refinement, ACCEPT_STEP, EXP_SERIES, LANES, MAX_BLOCKS,
    MAX_NEWTON_STEPS, PRUNE_MARGIN, STEP_TOLERANCE,
};
use crate::compress::power_fit::{PowerFit, PowerTables, BLOCK};

/// The portable `fit_lanes`, compiled for AVX2 and FMA (its `mul_add` become instructions).
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn fit_lanes(
    tables: &PowerTables,
    samples: &[Lanes<f64>],
    batch: &mut PowerBatch,
) -> Lanes<PowerFit> {
    super::fit_lanes(tables, samples, batch)
}

/// See the portable `coarse_minimum`.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn coarse_minimum(tables: &PowerTables, targets: &[Lanes<f32>]) -> Lanes<u32> {
    let count = tables.exponents.len();
    let blocks = tables.block_count;
    let zero = _mm256_setzero_ps();
    let mut bound = [zero; MAX_BLOCKS];
    let mut start = [zero; MAX_BLOCKS];
    // Block by block, so the two sums stay in registers while the slices go by.
    for (block, (block_bound, block_start)) in
        bound[..blocks].iter_mut().zip(start.iter_mut()).enumerate()
    {
        let (mut sum_bound, mut sum_start) = (zero, zero);
        for (i, x) in targets.iter().enumerate() {
            let x = _mm256_loadu_ps(x.as_ptr());
            let high = _mm256_set1_ps(tables.block_first[i * blocks + block]);
            let low = _mm256_set1_ps(tables.block_last[i * blocks + block]);
            let above = _mm256_sub_ps(x, high);
            sum_start = _mm256_fmadd_ps(above, above, sum_start);
            let below = _mm256_sub_ps(low, x);
            let outside = _mm256_max_ps(_mm256_max_ps(below, above), zero);
            sum_bound = _mm256_fmadd_ps(outside, outside, sum_bound);
        }
        *block_bound = sum_bound;
        *block_start = sum_start;
    }
    let mut lowest = _mm256_set1_ps(f32::INFINITY);
    let mut centre = _mm256_setzero_ps();
    let mut consider = |values: __m256, index: usize, lowest: &mut __m256| {
        let lower = _mm256_cmp_ps::<_CMP_LT_OQ>(values, *lowest);
        *lowest = _mm256_blendv_ps(*lowest, values, lower);
        let index = _mm256_castsi256_ps(_mm256_set1_epi32(index as i32));
        centre = _mm256_blendv_ps(centre, index, lower);
    };
    for (block, &values) in start[..blocks].iter().enumerate() {
        consider(values, block * BLOCK, &mut lowest);
    }
    let margin = _mm256_set1_ps(PRUNE_MARGIN);
    for (block, &block_bound) in bound[..blocks].iter().enumerate() {
        let pruned = _mm256_cmp_ps::<_CMP_GT_OQ>(block_bound, _mm256_mul_ps(lowest, margin));
        if _mm256_movemask_ps(pruned) == 0xff {
            continue;
        }
        for j in block * BLOCK..((block + 1) * BLOCK).min(count) {
            let mut values = zero;
            for (i, x) in targets.iter().enumerate() {
                let p = _mm256_set1_ps(tables.varying_f32[i * count + j]);
                let d = _mm256_sub_ps(p, _mm256_loadu_ps(x.as_ptr()));
                values = _mm256_fmadd_ps(d, d, values);
            }
            consider(values, j, &mut lowest);
        }
    }
    let mut out = [0u32; LANES];
    _mm256_storeu_si256(out.as_mut_ptr().cast(), _mm256_castps_si256(centre));
    out
}

/// See the portable `refine`: the same per lane, four lanes to a register, both registers in
/// one loop (two independent dependency chains) until every lane stops.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn refine<const SHORT: bool>(
    batch: &PowerBatch,
    log_r: &[f64],
    refinement: &Refinement,
) -> Lanes<f64> {
    let zero = _mm256_setzero_pd();
    let tolerance = _mm256_set1_pd(STEP_TOLERANCE);
    let accept = _mm256_set1_pd(ACCEPT_STEP);
    let sign = _mm256_set1_pd(-0.0);
    let load = |lanes: &Lanes<f64>| {
        [
            _mm256_loadu_pd(lanes.as_ptr()),
            _mm256_loadu_pd(lanes[4..].as_ptr()),
        ]
    };
    let (low, high) = (load(&refinement.low), load(&refinement.high));
    let mut d = [zero; 2];
    let mut best = ([_mm256_set1_pd(f64::INFINITY); 2], [zero; 2]);
    let mut active = [_mm256_cmp_pd::<_CMP_EQ_OQ>(zero, zero); 2];
    for _ in 0..MAX_NEWTON_STEPS {
        let terms = newton_terms::<SHORT>(batch, log_r, d);
        for half in 0..2 {
            let (g, first, second) = (terms.0[half], terms.1[half], terms.2[half]);
            let improves =
                _mm256_and_pd(active[half], _mm256_cmp_pd::<_CMP_LT_OQ>(g, best.0[half]));
            best.0[half] = _mm256_blendv_pd(best.0[half], g, improves);
            best.1[half] = _mm256_blendv_pd(best.1[half], d[half], improves);
            let step = _mm256_sub_pd(d[half], _mm256_div_pd(first, second));
            let next = _mm256_min_pd(_mm256_max_pd(step, low[half]), high[half]);
            let moved = _mm256_andnot_pd(sign, _mm256_sub_pd(next, d[half]));
            let moves = _mm256_and_pd(
                _mm256_and_pd(active[half], _mm256_cmp_pd::<_CMP_GT_OQ>(second, zero)),
                _mm256_cmp_pd::<_CMP_GE_OQ>(moved, tolerance),
            );
            let accepts = _mm256_and_pd(
                _mm256_and_pd(moves, improves),
                _mm256_cmp_pd::<_CMP_LT_OQ>(moved, accept),
            );
            best.1[half] = _mm256_blendv_pd(best.1[half], next, accepts);
            d[half] = _mm256_blendv_pd(d[half], next, moves);
            active[half] = _mm256_andnot_pd(accepts, moves);
        }
        if _mm256_movemask_pd(_mm256_or_pd(active[0], active[1])) == 0 {
            break;
        }
    }
    let mut offsets = [0.0; LANES];
    _mm256_storeu_pd(offsets.as_mut_ptr(), best.1[0]);
    _mm256_storeu_pd(offsets[4..].as_mut_ptr(), best.1[1]);
    offsets
}

/// See the portable `newton_terms`: g, g'/2 and g''/2, lanes 0..4 and 4..8.
#[inline(always)]
unsafe fn newton_terms<const SHORT: bool>(
    batch: &PowerBatch,
    log_r: &[f64],
    d: [__m256d; 2],
) -> ([__m256d; 2], [__m256d; 2], [__m256d; 2]) {
    let series = &EXP_SERIES[..series_terms(SHORT)];
    let two = _mm256_set1_pd(2.0);
    let zero = _mm256_setzero_pd();
    let (mut g, mut first, mut second) = ([zero; 2], [zero; 2], [zero; 2]);
    for ((at_centre, targets), &l) in batch.at_centre.iter().zip(&batch.targets).zip(log_r) {
        let l = _mm256_set1_pd(l);
        for half in 0..2 {
            let y = _mm256_mul_pd(d[half], l);
            let mut e = zero;
            for &c in series.iter().rev() {
                e = _mm256_fmadd_pd(e, y, _mm256_set1_pd(c));
            }
            let p = _mm256_mul_pd(_mm256_loadu_pd(at_centre[half * 4..].as_ptr()), e);
            let x = _mm256_loadu_pd(targets[half * 4..].as_ptr());
            let residual = _mm256_sub_pd(p, x);
            g[half] = _mm256_fmadd_pd(residual, residual, g[half]);
            let lp = _mm256_mul_pd(l, p);
            first[half] = _mm256_fmadd_pd(lp, residual, first[half]);
            let curvature = _mm256_fmsub_pd(two, p, x);
            second[half] = _mm256_fmadd_pd(_mm256_mul_pd(l, lp), curvature, second[half]);
        }
    }
    (g, first, second)
}
