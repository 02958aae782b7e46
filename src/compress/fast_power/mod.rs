//! The paper's power model and objective (section 5, Eq. 4), solved fast: [`PowerBatch`] fits
//! [`LANES`] texel channels in lockstep, [`fit_power`] one.
//!
//! With k = s_(N-1) fixed, only slices 1 .. N-2 depend on K, and minimizing the paper's error
//! is minimizing g(K) = sum_i (r_i^K - x_i)^2 with x_i = s_i / k. The r_i are the same for
//! every texel, so r_i^K on the paper's coarse grid is a table shared by all texels
//! ([`PowerTables`]).
//!
//! 1. Coarse pass, by branch and bound over blocks of the coarse grid: r_i^K falls with K, so
//!    within a block each term is at least the squared distance from x_i to the block's range
//!    of r_i^K, a lower bound on g over the whole block from its two end columns. g at every
//!    block's first point bounds the minimum from above; only blocks whose lower bound is below
//!    it are scanned. The result is the paper's coarse minimum (up to f32 rounding, with a
//!    margin), at a fraction of the coarse scan's cost.
//! 2. Refinement within one coarse step of it (the paper's fine-pass interval): Newton on
//!    g'(K) from the coarse minimum, with r_i^(K_j + d) = r_i^K_j e^(d ln r_i) and e^y from a
//!    short series. Its error is never above the fine grid's where g is convex there, and
//!    never above the coarse point's. (Starting at the vertex of the parabola through the
//!    three coarse values saves about one Newton step but costs more than the step: measured.)
//!
//! The two hot loops (the coarse pass and the Newton sums) run on all lanes at once, one lane
//! per vector element: `avx2` with AVX2 and FMA where the CPU has them (chosen at run time),
//! the portable loops below elsewhere. Both do the same operations in the same order, so they
//! give the same bits (a test checks it). A lane's result does not depend on the other lanes:
//! a block is scanned for every lane when any lane needs it, which can only find the same
//! minimum, and a lane stops refining on its own criterion.

#[cfg(target_arch = "x86_64")]
mod avx2;

use super::power_fit::{PowerFit, PowerTables, BLOCK, COARSE_STEP, K_MAX, K_MIN, K_UNDETERMINED};

/// Texel channels fitted together.
pub const LANES: usize = 8;

type Lanes<T> = [T; LANES];

/// The most blocks of the coarse grid a table holds (for stack buffers in the hot loop).
const MAX_BLOCKS: usize = 64;

/// Newton steps at most per lane (two or three are usual).
const MAX_NEWTON_STEPS: usize = 10;

/// A step below this changes nothing that is kept (K is stored as f32).
const STEP_TOLERANCE: f64 = 1e-10;

/// A Newton step below this, from the best point so far, is taken without evaluating where it
/// lands: Newton converges quadratically, so the point is within about 1e-12 of the minimum
/// (far below f32's resolution of K) and what g gains or loses there is below rounding.
const ACCEPT_STEP: f64 = 1e-6;

/// The relative margin for f32 rounding in the branch and bound: a block pruned with it cannot
/// hold a smaller value.
const PRUNE_MARGIN: f32 = 1.0 + 1e-5;

/// Which implementation of the hot loops runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// Plain Rust loops: any CPU.
    Portable,
    /// AVX2 and FMA intrinsics (x86_64 CPUs since 2013).
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

impl Kernel {
    /// The fastest kernel this CPU runs.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return Self::Avx2;
        }
        Self::Portable
    }
}

/// Scratch for fitting [`LANES`] curves of one slice count; reuse it across batches.
#[derive(Debug, Clone)]
pub struct PowerBatch {
    kernel: Kernel,
    /// x_i = s_i / k for slices 1 .. N-2, per lane, in f64 and f32.
    targets: Vec<Lanes<f64>>,
    targets_f32: Vec<Lanes<f32>>,
    /// r_i^K at each lane's coarse minimum.
    at_centre: Vec<Lanes<f64>>,
}

impl PowerBatch {
    pub fn new(slice_count: usize) -> Self {
        Self::with_kernel(slice_count, Kernel::detect())
    }

    /// A batch that runs `kernel`, which must run on this CPU: the portable one, or what
    /// [`Kernel::detect`] finds. (Checked: the AVX2 kernel's intrinsics on a CPU without them
    /// would be undefined behaviour, so asking for it there is a panic.)
    pub fn with_kernel(slice_count: usize, kernel: Kernel) -> Self {
        assert!(
            kernel == Kernel::Portable || kernel == Kernel::detect(),
            "the {kernel:?} kernel does not run on this CPU"
        );
        let varying = slice_count.saturating_sub(2);
        Self {
            kernel,
            targets: vec![[0.0; LANES]; varying],
            targets_f32: vec![[0.0; LANES]; varying],
            at_centre: vec![[0.0; LANES]; varying],
        }
    }

    /// Fits the curves `samples[slice][lane]`: N rows of [`LANES`] samples.
    pub fn fit(&mut self, tables: &PowerTables, samples: &[Lanes<f64>]) -> Lanes<PowerFit> {
        assert_eq!(
            self.targets.len(),
            samples.len().saturating_sub(2),
            "a PowerBatch serves one slice count"
        );
        match self.kernel {
            Kernel::Portable => fit_lanes(tables, samples, self),
            // SAFETY: a batch is made with this kernel only where the CPU has AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { avx2::fit_lanes(tables, samples, self) },
        }
    }

    fn coarse_minimum(&self, tables: &PowerTables) -> Lanes<u32> {
        match self.kernel {
            Kernel::Portable => coarse_minimum(tables, &self.targets_f32),
            // SAFETY: a batch is made with this kernel only where the CPU has AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => unsafe { avx2::coarse_minimum(tables, &self.targets_f32) },
        }
    }

    /// `log_r`: ln r_i for slices 1 .. N-2; `short`: N <= 8 (see [`series_terms`]).
    fn refine(&self, log_r: &[f64], refinement: &Refinement, short: bool) -> Lanes<f64> {
        match (self.kernel, short) {
            (Kernel::Portable, true) => refine::<true>(self, log_r, refinement),
            (Kernel::Portable, false) => refine::<false>(self, log_r, refinement),
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            (Kernel::Avx2, true) => unsafe { avx2::refine::<true>(self, log_r, refinement) },
            #[cfg(target_arch = "x86_64")]
            (Kernel::Avx2, false) => unsafe { avx2::refine::<false>(self, log_r, refinement) },
        }
    }
}

/// Fits one curve (every lane of a batch gets it).
pub fn fit_power(tables: &PowerTables, samples: &[f64]) -> PowerFit {
    let rows: Vec<Lanes<f64>> = samples.iter().map(|&s| [s; LANES]).collect();
    PowerBatch::new(samples.len()).fit(tables, &rows)[0]
}

/// Taylor coefficients of e^y: to degree 11 for |y| <= 0.6 (relative error below 1e-11), or
/// to degree 7 where |y| <= 0.2 (below 6e-11). Refinement steps stay within one coarse step
/// (0.1) of a grid point, so |y| <= 0.1 |ln r_1| = 0.1 ln(N - 1): at most 0.2 for N <= 8 and
/// 0.56 for N <= 256.
const EXP_SERIES: [f64; 12] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362880.0,
    1.0 / 3628800.0,
    1.0 / 39916800.0,
];

/// The degree of the series: 7 for N <= 8 (`SHORT`), else 11.
const fn series_terms(short: bool) -> usize {
    if short {
        8
    } else {
        12
    }
}

/// The larger of two values as SSE's max does it (the second where either is NaN), so the
/// portable and AVX2 kernels agree bit for bit.
#[inline(always)]
fn max_as_sse<T: PartialOrd>(a: T, b: T) -> T {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of two values as SSE's min does it (the second where either is NaN).
#[inline(always)]
fn min_as_sse<T: PartialOrd>(a: T, b: T) -> T {
    if a < b {
        a
    } else {
        b
    }
}

/// The coarse pass (step 1 of the module docs): each lane's index of the coarse minimum.
fn coarse_minimum(tables: &PowerTables, targets: &[Lanes<f32>]) -> Lanes<u32> {
    let count = tables.exponents.len();
    let blocks = tables.block_count;
    let mut bound = [[0.0f32; LANES]; MAX_BLOCKS];
    let mut start = [[0.0f32; LANES]; MAX_BLOCKS];
    for (i, x) in targets.iter().enumerate() {
        for block in 0..blocks {
            let high = tables.block_first[i * blocks + block];
            let low = tables.block_last[i * blocks + block];
            for lane in 0..LANES {
                let above = x[lane] - high;
                start[block][lane] = above.mul_add(above, start[block][lane]);
                // At most one of the two is positive, as low <= high.
                let outside = max_as_sse(max_as_sse(low - x[lane], above), 0.0);
                bound[block][lane] = outside.mul_add(outside, bound[block][lane]);
            }
        }
    }
    let mut lowest = [f32::INFINITY; LANES];
    let mut centre = [0u32; LANES];
    let mut consider = |values: &Lanes<f32>, index: usize, lowest: &mut Lanes<f32>| {
        for lane in 0..LANES {
            if values[lane] < lowest[lane] {
                lowest[lane] = values[lane];
                centre[lane] = index as u32;
            }
        }
    };
    for (block, values) in start[..blocks].iter().enumerate() {
        consider(values, block * BLOCK, &mut lowest);
    }
    for (block, block_bound) in bound[..blocks].iter().enumerate() {
        if (0..LANES).all(|lane| block_bound[lane] > lowest[lane] * PRUNE_MARGIN) {
            continue;
        }
        for j in block * BLOCK..((block + 1) * BLOCK).min(count) {
            let mut values = [0.0f32; LANES];
            for (i, x) in targets.iter().enumerate() {
                let p = tables.varying_f32[i * count + j];
                for lane in 0..LANES {
                    let d = p - x[lane];
                    values[lane] = d.mul_add(d, values[lane]);
                }
            }
            consider(&values, j, &mut lowest);
        }
    }
    centre
}

/// g(d), g'(d)/2 and g''(d)/2 at K = K_centre + d, per lane.
struct NewtonTerms {
    g: Lanes<f64>,
    first: Lanes<f64>,
    second: Lanes<f64>,
}

/// How far each lane's refinement may go, in d = K - K_centre: one coarse step, within
/// [`K_MIN`, `K_MAX`].
struct Refinement {
    low: Lanes<f64>,
    high: Lanes<f64>,
}

/// Newton on g' from d = 0, per lane, keeping the best d seen (d = 0 included). A lane stops
/// where g'' <= 0 (no minimum ahead), where its step is negligible, after a step below
/// [`ACCEPT_STEP`] from its best point, or after [`MAX_NEWTON_STEPS`]. Branch-free, as the AVX2
/// kernel runs it.
fn refine<const SHORT: bool>(
    batch: &PowerBatch,
    log_r: &[f64],
    refinement: &Refinement,
) -> Lanes<f64> {
    let mut d = [0.0; LANES];
    let mut best = ([f64::INFINITY; LANES], [0.0; LANES]);
    let mut active = [true; LANES];
    for _ in 0..MAX_NEWTON_STEPS {
        let terms = newton_terms::<SHORT>(batch, log_r, &d);
        for lane in 0..LANES {
            let improves = active[lane] & (terms.g[lane] < best.0[lane]);
            best.0[lane] = if improves {
                terms.g[lane]
            } else {
                best.0[lane]
            };
            best.1[lane] = if improves { d[lane] } else { best.1[lane] };
            let step = d[lane] - terms.first[lane] / terms.second[lane];
            let next = min_as_sse(
                max_as_sse(step, refinement.low[lane]),
                refinement.high[lane],
            );
            let moved = (next - d[lane]).abs();
            let moves = active[lane] & (terms.second[lane] > 0.0) & (moved >= STEP_TOLERANCE);
            let accepts = moves & improves & (moved < ACCEPT_STEP);
            best.1[lane] = if accepts { next } else { best.1[lane] };
            d[lane] = if moves { next } else { d[lane] };
            active[lane] = moves & !accepts;
        }
        if !active.contains(&true) {
            break;
        }
    }
    best.1
}

fn newton_terms<const SHORT: bool>(
    batch: &PowerBatch,
    log_r: &[f64],
    d: &Lanes<f64>,
) -> NewtonTerms {
    let mut terms = NewtonTerms {
        g: [0.0; LANES],
        first: [0.0; LANES],
        second: [0.0; LANES],
    };
    let series = &EXP_SERIES[..series_terms(SHORT)];
    for ((at_centre, targets), &l) in batch.at_centre.iter().zip(&batch.targets).zip(log_r) {
        for lane in 0..LANES {
            let y = d[lane] * l;
            let e = series
                .iter()
                .rev()
                .fold(0.0, |sum: f64, &c| sum.mul_add(y, c));
            let p = at_centre[lane] * e;
            let x = targets[lane];
            let residual = p - x;
            terms.g[lane] = residual.mul_add(residual, terms.g[lane]);
            let lp = l * p;
            terms.first[lane] = lp.mul_add(residual, terms.first[lane]);
            terms.second[lane] = (l * lp).mul_add(2.0f64.mul_add(p, -x), terms.second[lane]);
        }
    }
    terms
}

/// The whole fit of one batch; inlined into [`avx2::fit_lanes`] too, where the compiler may use
/// AVX2 and FMA for its loops.
#[inline(always)]
fn fit_lanes(
    tables: &PowerTables,
    samples: &[Lanes<f64>],
    batch: &mut PowerBatch,
) -> Lanes<PowerFit> {
    let n = samples.len();
    let top = samples[n - 1];
    let undetermined = |k: f64| PowerFit {
        k: k.max(0.0),
        exponent: K_UNDETERMINED,
    };
    if n < 3 {
        // N = 2 (r is 0 or 1 only): every K fits equally.
        return top.map(undetermined);
    }
    let count = tables.exponents.len();
    let varying = n - 2;
    // k = 0: every K fits equally; the lane runs on zeros and is replaced at the end.
    let reciprocal = top.map(|k| if k > 0.0 { 1.0 / k } else { 0.0 });
    for ((target, target_f32), row) in batch
        .targets
        .iter_mut()
        .zip(batch.targets_f32.iter_mut())
        .zip(&samples[1..n - 1])
    {
        for lane in 0..LANES {
            target[lane] = row[lane] * reciprocal[lane];
            target_f32[lane] = target[lane] as f32;
        }
    }

    // 1. The coarse minimum, and the powers there.
    let centre = batch.coarse_minimum(tables).map(|j| j as usize);
    for (i, row) in tables.varying.chunks_exact(count).enumerate() {
        for lane in 0..LANES {
            batch.at_centre[i][lane] = row[centre[lane]];
        }
    }

    // 2. Refinement in d = K - K_centre, within the paper's fine-pass interval.
    let mut refinement = Refinement {
        low: [0.0; LANES],
        high: [0.0; LANES],
    };
    for ((low, high), &j) in refinement
        .low
        .iter_mut()
        .zip(refinement.high.iter_mut())
        .zip(&centre)
    {
        *low = (K_MIN - tables.exponents[j]).max(-COARSE_STEP);
        *high = (K_MAX - tables.exponents[j]).min(COARSE_STEP);
    }
    let offsets = batch.refine(&tables.log_r[..varying], &refinement, n <= 8);
    std::array::from_fn(|lane| {
        if top[lane] > 0.0 {
            PowerFit {
                k: top[lane],
                exponent: (tables.exponents[centre[lane]] + offsets[lane]).clamp(K_MIN, K_MAX),
            }
        } else {
            undetermined(top[lane])
        }
    })
}
