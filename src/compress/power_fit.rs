//! Fitting f(r) = k r^K to one texel channel's N samples s_i at r_i = i / (N - 1) (paper
//! section 5, Eq. 4), three ways:
//!
//! - [`fit_paper`]: the paper's method. k = s_(N-1); K by brute force over [`K_MIN`, `K_MAX`]:
//!   a coarse pass in steps of [`COARSE_STEP`], then a fine pass in steps of [`FINE_STEP`]
//!   within one coarse step of the coarse minimum. The error is the sum of squares over all N
//!   samples.
//! - [`fit_power`]: the same model and objective, solved fast. The r_i are the same for every
//!   texel, so the coarse pass is a table: E(K_j) = k^2 A_j - 2k B_j + C with A_j = sum r_i^2K_j
//!   fixed and B_j = sum s_i r_i^K_j one short dot product. The minimum within one coarse step
//!   of the coarse minimum (the paper's fine-pass interval) is then found by safeguarded Newton
//!   on E'(K), so its error is never above the paper's fine grid's (where E is unimodal there).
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
}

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
        Self {
            log_r,
            exponents,
            powers,
            power_squares,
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

/// The coarse grid index holding the smallest error for fixed k (paper objective).
fn coarse_minimum_fixed_k(tables: &PowerTables, samples: &[f64], k: f64) -> usize {
    let mut projections = [0.0f64; 256];
    let projections = &mut projections[..tables.exponents.len()];
    tables.projections(samples, projections);
    let mut best = (f64::INFINITY, 0);
    for (j, (&a, &b)) in tables
        .power_squares
        .iter()
        .zip(projections.iter())
        .enumerate()
    {
        // E_j - C = k^2 A_j - 2 k B_j.
        let e = k * (k * a - 2.0 * b);
        if e < best.0 {
            best = (e, j);
        }
    }
    best.1
}

/// E'(K) / 2k and E''(K) / 2k for fixed k.
fn derivatives(tables: &PowerTables, samples: &[f64], k: f64, exponent: f64) -> (f64, f64) {
    let mut first = 0.0;
    let mut second = 0.0;
    for (&l, &s) in tables.log_r.iter().zip(&samples[1..]) {
        let p = (exponent * l).exp();
        first += l * p * (k * p - s);
        second += l * l * p * (2.0 * k * p - s);
    }
    (first, second)
}

/// The paper's model and objective, fast (see the module docs).
pub fn fit_power(tables: &PowerTables, samples: &[f64]) -> PowerFit {
    let k = samples[samples.len() - 1];
    if k <= 0.0 {
        return PowerFit {
            k: 0.0,
            exponent: K_UNDETERMINED,
        };
    }
    let centre = tables.exponents[coarse_minimum_fixed_k(tables, samples, k)];
    let mut low = (centre - COARSE_STEP).max(K_MIN);
    let mut high = (centre + COARSE_STEP).min(K_MAX);
    let slope = |exponent: f64| derivatives(tables, samples, k, exponent);
    let candidate = if slope(low).0 >= 0.0 {
        low
    } else if slope(high).0 <= 0.0 {
        high
    } else {
        // Safeguarded Newton (Press et al., Numerical Recipes, rtsafe): the bracket always holds
        // a sign change of E'; a step leaving it, or a non-convex point, bisects instead.
        let mut x = centre;
        for _ in 0..60 {
            let (d, dd) = slope(x);
            if d < 0.0 {
                low = x;
            } else {
                high = x;
            }
            let newton = x - d / dd;
            let next = if dd > 0.0 && newton > low && newton < high {
                newton
            } else {
                0.5 * (low + high)
            };
            let done = (next - x).abs() < 1e-10 || high - low < 1e-10;
            x = next;
            if done {
                break;
            }
        }
        x
    };
    // The coarse point is also a point of the paper's fine grid: never end above it.
    let at = |exponent| power_error(samples, PowerFit { k, exponent });
    let exponent = if at(candidate) <= at(centre) {
        candidate
    } else {
        centre
    };
    PowerFit { k, exponent }
}

/// k and K both fitted (see the module docs).
pub fn fit_power_free(tables: &PowerTables, samples: &[f64]) -> PowerFit {
    let mut projections = [0.0f64; 256];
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
