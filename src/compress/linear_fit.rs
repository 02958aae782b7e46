//! Fits that are linear in their parameters: the quadratic (polynomial texture maps along one
//! light axis, Malzbender et al. 2001) and PCA basis curves learned from the map itself.
//!
//! The eigen-decomposition is a cyclic Jacobi on the N x N second-moment matrix (N <= 256):
//! a few dozen lines for one small symmetric matrix per map, where a linear-algebra crate would
//! add more build time than code.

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

/// The second moment sum v v^T (`size` x `size`) of `rows * per_row` vectors, where
/// `fill(row, item, out)` writes each one. Rows run in parallel and their sums are added in row
/// order, so the result is the same for any thread count. Both the PCA basis of compression
/// and the appearance space of synthesis are built on it.
pub fn second_moment(
    size: usize,
    rows: usize,
    per_row: usize,
    fill: impl Fn(usize, usize, &mut [f64]) + Sync,
) -> Vec<f64> {
    use rayon::prelude::*;
    let partials: Vec<Vec<f64>> = (0..rows)
        .into_par_iter()
        .map(|row| {
            let mut moment = vec![0.0f64; size * size];
            let mut vector = vec![0.0f64; size];
            for item in 0..per_row {
                fill(row, item, &mut vector);
                for i in 0..size {
                    for j in 0..size {
                        moment[i * size + j] += vector[i] * vector[j];
                    }
                }
            }
            moment
        })
        .collect();
    let mut moment = vec![0.0f64; size * size];
    for partial in &partials {
        for (m, p) in moment.iter_mut().zip(partial) {
            *m += p;
        }
    }
    moment
}

/// The `count` eigenvectors of a symmetric matrix with the largest eigenvalues, by cyclic
/// Jacobi rotations; each vector has unit length and a non-negative sum (a fixed sign, so
/// results do not depend on rounding).
pub fn leading_eigenvectors(matrix: &[f64], size: usize, count: usize) -> Vec<Vec<f64>> {
    let mut a = matrix.to_vec();
    let mut vectors = vec![0.0; size * size];
    for i in 0..size {
        vectors[i * size + i] = 1.0;
    }
    for _sweep in 0..100 {
        let off: f64 = (0..size)
            .flat_map(|p| (0..size).filter(move |&q| q != p).map(move |q| (p, q)))
            .map(|(p, q)| a[p * size + q] * a[p * size + q])
            .sum();
        let scale: f64 = (0..size).map(|p| a[p * size + p] * a[p * size + p]).sum();
        if off <= 1e-30 * scale.max(1e-300) {
            break;
        }
        for p in 0..size {
            for q in p + 1..size {
                let apq = a[p * size + q];
                if apq.abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q * size + q] - a[p * size + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..size {
                    let (akp, akq) = (a[k * size + p], a[k * size + q]);
                    a[k * size + p] = c * akp - s * akq;
                    a[k * size + q] = s * akp + c * akq;
                }
                for k in 0..size {
                    let (apk, aqk) = (a[p * size + k], a[q * size + k]);
                    a[p * size + k] = c * apk - s * aqk;
                    a[q * size + k] = s * apk + c * aqk;
                }
                for k in 0..size {
                    let (vkp, vkq) = (vectors[k * size + p], vectors[k * size + q]);
                    vectors[k * size + p] = c * vkp - s * vkq;
                    vectors[k * size + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..size).collect();
    order.sort_by(|&x, &y| a[y * size + y].total_cmp(&a[x * size + x]).then(x.cmp(&y)));
    order
        .into_iter()
        .take(count)
        .map(|column| {
            let mut vector: Vec<f64> = (0..size).map(|row| vectors[row * size + column]).collect();
            if vector.iter().sum::<f64>() < 0.0 {
                vector.iter_mut().for_each(|v| *v = -*v);
            }
            vector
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

    #[test]
    fn jacobi_finds_the_leading_eigenvector() {
        // [[2, 1], [1, 2]]: eigenvalues 3 (along (1, 1)) and 1.
        let vectors = leading_eigenvectors(&[2.0, 1.0, 1.0, 2.0], 2, 2);
        let h = 0.5f64.sqrt();
        assert!((vectors[0][0] - h).abs() < 1e-12 && (vectors[0][1] - h).abs() < 1e-12);
        assert!((vectors[1][0].abs() - h).abs() < 1e-12);
    }
}
