//! Symmetric positive-definite banded systems, solved by Cholesky factorization: the normal
//! equations of the least-squares sector maps ([`crate::shading_map::sector_fit`]), whose
//! unknowns couple only to neighbours in slice and azimuth. The factor keeps the band (no
//! fill outside it), so a system of n unknowns and half-bandwidth b costs n b^2, not n^3: 64
//! sectors of 256 slices stay a fraction of a second. A few dozen lines, where a linear-algebra
//! crate with band storage would add more build time than code.

use crate::error::{Error, Result};

/// The lower band of a symmetric matrix: entry (row, column) for column in
/// [row - bandwidth, row], row-major.
#[derive(Debug, Clone)]
pub struct BandedMatrix {
    size: usize,
    bandwidth: usize,
    band: Vec<f64>,
}

impl BandedMatrix {
    /// An all-zero `size` x `size` matrix that may hold entries up to `bandwidth` off the
    /// diagonal.
    pub fn zeros(size: usize, bandwidth: usize) -> Self {
        let bandwidth = bandwidth.min(size.saturating_sub(1));
        Self {
            size,
            bandwidth,
            band: vec![0.0; size * (bandwidth + 1)],
        }
    }

    pub fn size(&self) -> usize {
        self.size
    }

    fn slot(&self, row: usize, column: usize) -> usize {
        row * (self.bandwidth + 1) + column + self.bandwidth - row
    }

    /// Adds `value` at (row, column) and, by symmetry, at (column, row).
    ///
    /// # Panics
    /// Where the entry lies outside the band: a caller's indexing bug, not bad input.
    pub fn add(&mut self, row: usize, column: usize, value: f64) {
        let (row, column) = if row >= column {
            (row, column)
        } else {
            (column, row)
        };
        assert!(
            row - column <= self.bandwidth && row < self.size,
            "entry ({row}, {column}) outside a band of {} in {} unknowns",
            self.bandwidth,
            self.size
        );
        let slot = self.slot(row, column);
        self.band[slot] += value;
    }

    fn get(&self, row: usize, column: usize) -> f64 {
        self.band[self.slot(row, column)]
    }

    /// The Cholesky factor L (A = L L^T), in place; an error where A is not positive definite.
    pub fn factor(mut self) -> Result<CholeskyFactor> {
        let b = self.bandwidth;
        for row in 0..self.size {
            for column in row.saturating_sub(b)..=row {
                let start = row.saturating_sub(b).max(column.saturating_sub(b));
                let mut sum = self.get(row, column);
                for k in start..column {
                    sum -= self.get(row, k) * self.get(column, k);
                }
                let slot = self.slot(row, column);
                if row == column {
                    if !(sum > 0.0 && sum.is_finite()) {
                        return Err(Error::parameter(
                            "least-squares system",
                            format!("pivot {sum:e} at unknown {row}"),
                            "a positive-definite matrix (every unknown tied to data or a neighbour)",
                        ));
                    }
                    self.band[slot] = sum.sqrt();
                } else {
                    self.band[slot] = sum / self.get(column, column);
                }
            }
        }
        Ok(CholeskyFactor { lower: self })
    }
}

/// L of A = L L^T, banded like A.
#[derive(Debug, Clone)]
pub struct CholeskyFactor {
    lower: BandedMatrix,
}

impl CholeskyFactor {
    /// Solves A x = `rhs` in place.
    pub fn solve(&self, rhs: &mut [f64]) {
        let l = &self.lower;
        let (size, b) = (l.size, l.bandwidth);
        assert_eq!(rhs.len(), size, "right-hand side of the wrong length");
        for row in 0..size {
            let start = row.saturating_sub(b);
            let solved: f64 = (start..row)
                .zip(&rhs[start..row])
                .map(|(k, x)| l.get(row, k) * x)
                .sum();
            rhs[row] = (rhs[row] - solved) / l.get(row, row);
        }
        for row in (0..size).rev() {
            let end = (row + b + 1).min(size);
            let solved: f64 = (row + 1..end)
                .zip(&rhs[row + 1..end])
                .map(|(k, x)| l.get(k, row) * x)
                .sum();
            rhs[row] = (rhs[row] - solved) / l.get(row, row);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tridiagonal system and a wider one with a known solution, against the product A x.
    #[test]
    fn solves_banded_systems_exactly() {
        for (size, bandwidth) in [(1, 0), (5, 1), (12, 4), (9, 20)] {
            let mut matrix = BandedMatrix::zeros(size, bandwidth);
            let band = matrix.bandwidth;
            let mut dense = vec![0.0; size * size];
            for row in 0..size {
                for column in row.saturating_sub(band)..=row {
                    let value = if row == column {
                        4.0 + band as f64 * 2.0
                    } else {
                        1.0 / (1.0 + (row + column) as f64)
                    };
                    matrix.add(row, column, value);
                    dense[row * size + column] = value;
                    dense[column * size + row] = value;
                }
            }
            let wanted: Vec<f64> = (0..size).map(|i| (i as f64 * 0.7).sin()).collect();
            let mut rhs: Vec<f64> = (0..size)
                .map(|row| (0..size).map(|c| dense[row * size + c] * wanted[c]).sum())
                .collect();
            matrix.factor().unwrap().solve(&mut rhs);
            for (got, want) in rhs.iter().zip(&wanted) {
                assert!((got - want).abs() < 1e-12, "{got} against {want}");
            }
        }
    }

    #[test]
    fn a_singular_matrix_is_an_error() {
        let mut matrix = BandedMatrix::zeros(3, 1);
        matrix.add(0, 0, 1.0);
        matrix.add(1, 1, 1.0);
        let message = matrix.factor().unwrap_err().to_string();
        assert!(message.contains("positive-definite"), "{message}");
    }
}
