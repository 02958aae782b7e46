//! Fits that are linear in their parameters: the quadratic (polynomial texture maps along one
//! light axis, Malzbender et al. 2001); the PCA basis curves come from
//! [`crate::principal_components`].

/// Least-squares weights for a + b r + c r^2 at r_i = i / (N - 1): a 3 x N matrix M with
/// (a, b, c) = M s. With N = 2 the quadratic term is dropped (two points fix a line).
pub fn quadratic_projection(slice_count: usize) -> Vec<[f64; 3]> {
    let top = (slice_count - 1) as f64;
    let degree = if slice_count >= 3 { 3 } else { 2 };
    let basis = |i: usize| {
        let r = i as f64 / top;
        [1.0, r, r * r]
    };
    // Normal equations X^T X (degree x degree), inverted by Gauss-Jordan.
    let mut normal = [[0.0f64; 6]; 3];
    for i in 0..slice_count {
        let b = basis(i);
        for row in 0..degree {
            for column in 0..degree {
                normal[row][column] += b[row] * b[column];
            }
        }
    }
    for (row, line) in normal.iter_mut().enumerate().take(degree) {
        line[3 + row] = 1.0;
    }
    for pivot in 0..degree {
        let value = normal[pivot][pivot];
        for entry in normal[pivot].iter_mut() {
            *entry /= value;
        }
        for row in 0..degree {
            if row != pivot {
                let factor = normal[row][pivot];
                let pivot_row = normal[pivot];
                for (entry, p) in normal[row].iter_mut().zip(pivot_row) {
                    *entry -= factor * p;
                }
            }
        }
    }
    (0..slice_count)
        .map(|i| {
            let b = basis(i);
            let mut weights = [0.0; 3];
            for (row, weight) in weights.iter_mut().enumerate().take(degree) {
                *weight = (0..degree)
                    .map(|column| normal[row][3 + column] * b[column])
                    .sum();
            }
            weights
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quadratic_projection_reproduces_quadratics() {
        for n in [2usize, 3, 8, 64] {
            let projection = quadratic_projection(n);
            let (a, b, c) = (0.1, 0.5, if n >= 3 { 0.3 } else { 0.0 });
            let samples: Vec<f64> = (0..n)
                .map(|i| {
                    let r = i as f64 / (n - 1) as f64;
                    a + b * r + c * r * r
                })
                .collect();
            let mut fitted = [0.0; 3];
            for (weights, s) in projection.iter().zip(&samples) {
                for (f, w) in fitted.iter_mut().zip(weights) {
                    *f += w * s;
                }
            }
            assert!(
                (fitted[0] - a).abs() < 1e-9
                    && (fitted[1] - b).abs() < 1e-9
                    && (fitted[2] - c).abs() < 1e-9,
                "{n}: {fitted:?}"
            );
        }
    }
}
