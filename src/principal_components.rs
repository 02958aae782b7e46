//! Principal components of many small vectors: their second moment and its leading
//! eigenvectors. Compression's PCA basis (paper section 5, our alternative at equal storage) and
//! synthesis's appearance space (Lefebvre and Hoppe 2006) are both built on it, so it sits below
//! both stages.
//!
//! The eigen-decomposition is a cyclic Jacobi on the N x N second-moment matrix (N <= 256):
//! a few dozen lines for one small symmetric matrix per map, where a linear-algebra crate would
//! add more build time than code.

/// The second moment sum v v^T (`size` x `size`) of `rows * per_row` vectors, where
/// `fill(row, item, out)` writes each one. Rows run in parallel and their sums are added in row
/// order, so the result is the same for any thread count. Both the PCA basis of compression
/// and the appearance space of synthesis are built on it. Only the upper triangle is summed
/// (the matrix is symmetric: each entry's sum is the same either way) and mirrored at the end:
/// half the work, which is most of a synthesis of many sectors (96 values a texel for 4
/// sectors of 8 slices).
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
                    let vi = vector[i];
                    for (m, vj) in moment[i * size + i..(i + 1) * size]
                        .iter_mut()
                        .zip(&vector[i..])
                    {
                        *m += vi * vj;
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
    for i in 0..size {
        for j in 0..i {
            moment[i * size + j] = moment[j * size + i];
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
    fn jacobi_finds_the_leading_eigenvector() {
        // [[2, 1], [1, 2]]: eigenvalues 3 (along (1, 1)) and 1.
        let vectors = leading_eigenvectors(&[2.0, 1.0, 1.0, 2.0], 2, 2);
        let h = 0.5f64.sqrt();
        assert!((vectors[0][0] - h).abs() < 1e-12 && (vectors[0][1] - h).abs() < 1e-12);
        assert!((vectors[1][0].abs() - h).abs() < 1e-12);
    }
}
