//! Fitting f(r) = k r^K to one texel channel's N samples s_i at r_i = i / (N - 1) (paper
//! section 5, Eq. 4), three ways:
//!
//! - [`fit_paper`]: the paper's method. k = s_(N-1); K by brute force over [`K_MIN`, `K_MAX`]:
//!   a coarse pass in steps of [`COARSE_STEP`], then a fine pass in steps of [`FINE_STEP`]
//!   within one coarse step of the coarse minimum. The error is the sum of squares over all N
//!   samples.
//! - [`fit_power`](super::fast_power): the same model and objective, solved fast from the
//!   [`PowerTables`] shared by all texels (module `fast_power`). Tested against `fit_paper` on
//!   every texel of the sample and on random curves.
//! - [`fit_power_free`]: k and K both fitted. For fixed K the best k is sum s_i p_i / sum p_i^2
//!   (p_i = r_i^K), leaving E(K) = sum s_i^2 - (sum s_i p_i)^2 / sum p_i^2 to minimize in K.

/// Smallest exponent K searched (K > 0 keeps f(0) = 0, as slice 0 is black).
pub const K_MIN: f64 = 0.1;
/// Largest exponent K searched.
pub const K_MAX: f64 = 16.0;
/// Step of the paper's coarse pass.
pub const COARSE_STEP: f64 = 0.1;
/// Step of the paper's fine pass.
pub const FINE_STEP: f64 = 0.001;
/// The exponent stored where every K fits equally (k = 0): the linear ramp.
pub const K_UNDETERMINED: f64 = 1.0;

/// One channel's fitted power function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerFit {
    pub k: f64,
    pub exponent: f64,
}

/// The sum of squared errors of k r^K against the samples.
pub fn power_error(samples: &[f64], fit: PowerFit) -> f64 {
    let top = (samples.len() - 1) as f64;
    samples
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let r = i as f64 / top;
            let value = if i == 0 {
                0.0
            } else {
                fit.k * r.powf(fit.exponent)
            };
            (value - s) * (value - s)
        })
        .sum()
}

/// The coarse grid K_j = K_MIN + j * COARSE_STEP.
pub fn coarse_exponents() -> Vec<f64> {
    let count = ((K_MAX - K_MIN) / COARSE_STEP).round() as usize + 1;
    (0..count)
        .map(|j| (K_MIN + j as f64 * COARSE_STEP).min(K_MAX))
        .collect()
}

/// The paper's brute-force fit.
pub fn fit_paper(samples: &[f64]) -> PowerFit {
    let k = samples[samples.len() - 1];
    if k <= 0.0 {
        return PowerFit {
            k: 0.0,
            exponent: K_UNDETERMINED,
        };
    }
    let error = |exponent: f64| power_error(samples, PowerFit { k, exponent });
    let mut best = (f64::INFINITY, K_UNDETERMINED);
    for exponent in coarse_exponents() {
        let e = error(exponent);
        if e < best.0 {
            best = (e, exponent);
        }
    }
    let centre = best.1;
    let steps = (COARSE_STEP / FINE_STEP).round() as i64;
    for step in -steps..=steps {
        let exponent = centre + step as f64 * FINE_STEP;
        if !(K_MIN..=K_MAX).contains(&exponent) {
            continue;
        }
        let e = error(exponent);
        if e < best.0 {
            best = (e, exponent);
        }
    }
    PowerFit {
        k,
        exponent: best.1,
    }
}

/// Tables shared by every texel of a map with N slices: ln r_i and r_i^K_j on the coarse grid.
#[derive(Debug, Clone)]
pub struct PowerTables {
    /// ln r_i for i = 1 .. N-1 (slice 0 has r = 0 and contributes only s_0^2).
    pub log_r: Vec<f64>,
    pub exponents: Vec<f64>,
    /// powers[j * (N-1) + (i-1)] = r_i^K_j.
    pub powers: Vec<f64>,
    /// sum_i r_i^(2 K_j).
    pub power_squares: Vec<f64>,
    /// r_i^K_j for the slices whose power varies with K (i = 1 .. N-2), laid out [i][j] so the
    /// coarse pass runs along j in vector registers.
    pub(crate) varying: Vec<f64>,
    /// The same in f32, for the coarse pass: twice the lanes, and f32 ranks the grid points as
    /// f64 does except where two are within rounding of each other.
    pub(crate) varying_f32: Vec<f32>,
    /// Blocks of the coarse grid for the branch and bound: how many, and the powers at each
    /// block's first and last grid point, laid out [i][block].
    pub(crate) block_count: usize,
    pub(crate) block_first: Vec<f32>,
    pub(crate) block_last: Vec<f32>,
}

/// Grid points per block of the coarse pass's branch and bound.
pub(crate) const BLOCK: usize = 16;

impl PowerTables {
    pub fn new(slice_count: usize) -> Self {
        let top = (slice_count - 1) as f64;
        let log_r: Vec<f64> = (1..slice_count).map(|i| (i as f64 / top).ln()).collect();
        let exponents = coarse_exponents();
        let mut powers = Vec::with_capacity(exponents.len() * log_r.len());
        let mut power_squares = Vec::with_capacity(exponents.len());
        for &exponent in &exponents {
            let mut square_sum = 0.0;
            for &l in &log_r {
                let p = (exponent * l).exp();
                powers.push(p);
                square_sum += p * p;
            }
            power_squares.push(square_sum);
        }
        let count = exponents.len();
        let varying_terms = slice_count.saturating_sub(2);
        let mut varying = vec![0.0; varying_terms * count];
        for i in 0..varying_terms {
            for j in 0..count {
                varying[i * count + j] = powers[j * log_r.len() + i];
            }
        }
        let varying_f32: Vec<f32> = varying.iter().map(|&p| p as f32).collect();
        let block_count = count.div_ceil(BLOCK);
        let mut block_first = Vec::with_capacity(varying_terms * block_count);
        let mut block_last = Vec::with_capacity(varying_terms * block_count);
        for row in varying_f32.chunks_exact(count) {
            for block in 0..block_count {
                block_first.push(row[block * BLOCK]);
                block_last.push(row[((block + 1) * BLOCK).min(count) - 1]);
            }
        }
        Self {
            log_r,
            exponents,
            powers,
            power_squares,
            varying,
            varying_f32,
            block_count,
            block_first,
            block_last,
        }
    }

    /// B_j = sum_i s_i r_i^K_j for every coarse K_j, into `out`.
    fn projections(&self, samples: &[f64], out: &mut [f64]) {
        let n = self.log_r.len();
        let lit = &samples[1..];
        for (projection, row) in out.iter_mut().zip(self.powers.chunks_exact(n)) {
            *projection = row.iter().zip(lit).map(|(p, s)| p * s).sum();
        }
    }
}

/// The most coarse grid points a table holds (for stack buffers in the hot loop).
const MAX_COARSE: usize = 256;

/// k and K both fitted (see the module docs).
pub fn fit_power_free(tables: &PowerTables, samples: &[f64]) -> PowerFit {
    let mut projections = [0.0f64; MAX_COARSE];
    let projections = &mut projections[..tables.exponents.len()];
    tables.projections(samples, projections);
    // Maximize B^2 / A over the coarse grid (B > 0), i.e. minimize the residual.
    let mut best = (0.0, usize::MAX);
    for (j, (&a, &b)) in tables
        .power_squares
        .iter()
        .zip(projections.iter())
        .enumerate()
    {
        if b > 0.0 && b * b / a > best.0 {
            best = (b * b / a, j);
        }
    }
    if best.1 == usize::MAX {
        return PowerFit {
            k: 0.0,
            exponent: K_UNDETERMINED,
        };
    }
    // Residual up to the constant sum s_i^2, and the best k, at any K.
    let explained = |exponent: f64| -> (f64, f64) {
        let (mut a, mut b) = (0.0, 0.0);
        for (&l, &s) in tables.log_r.iter().zip(&samples[1..]) {
            let p = (exponent * l).exp();
            a += p * p;
            b += p * s;
        }
        (b * b / a, (b / a).max(0.0))
    };
    // Golden-section search for the largest explained energy within one coarse step.
    let centre = tables.exponents[best.1];
    let (mut low, mut high) = (
        (centre - COARSE_STEP).max(K_MIN),
        (centre + COARSE_STEP).min(K_MAX),
    );
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut left = high - ratio * (high - low);
    let mut right = low + ratio * (high - low);
    let (mut f_left, mut f_right) = (explained(left).0, explained(right).0);
    for _ in 0..48 {
        if f_left > f_right {
            high = right;
            right = left;
            f_right = f_left;
            left = high - ratio * (high - low);
            f_left = explained(left).0;
        } else {
            low = left;
            left = right;
            f_left = f_right;
            right = low + ratio * (high - low);
            f_right = explained(right).0;
        }
        if high - low < 1e-9 {
            break;
        }
    }
    let refined = 0.5 * (low + high);
    let exponent = if explained(refined).0 >= explained(centre).0 {
        refined
    } else {
        centre
    };
    PowerFit {
        k: explained(exponent).1,
        exponent,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compress::fast_power::fit_power;

    fn curve(k: f64, exponent: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| k * (i as f64 / (n - 1) as f64).powf(exponent))
            .collect()
    }

    #[test]
    fn exact_power_curves_are_recovered() {
        for (k, exponent) in [(0.8, 2.5), (0.3, 0.7), (1e4, 6.0), (1e-5, 1.3)] {
            let samples = curve(k, exponent, 8);
            let tables = PowerTables::new(8);
            for fit in [
                fit_power(&tables, &samples),
                fit_power_free(&tables, &samples),
            ] {
                assert!((fit.exponent - exponent).abs() < 1e-5, "{fit:?}");
                assert!((fit.k - k).abs() < 1e-6 * k, "{fit:?}");
            }
            assert!((fit_paper(&samples).exponent - exponent).abs() < 1e-9 + FINE_STEP / 2.0);
        }
    }
}
