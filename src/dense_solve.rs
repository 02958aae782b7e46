//! Small dense linear systems (at most a few dozen unknowns): the light bases' normal
//! equations and the capture fit's azimuth gains. A linear-algebra crate would add more than it
//! saves at these sizes.

/// The inverse of a symmetric matrix by Gauss-Jordan elimination with partial pivoting; None
/// where it is singular to working precision. (At most 16 unknowns: a linear-algebra crate
/// would add more than it saves.)
pub fn invert(matrix: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
    let size = matrix.len();
    let scale = matrix
        .iter()
        .flatten()
        .fold(0.0f64, |a, &b| a.max(b.abs()))
        .max(f64::MIN_POSITIVE);
    let mut left = matrix;
    let mut right: Vec<Vec<f64>> = (0..size)
        .map(|row| {
            (0..size)
                .map(|column| (row == column) as u8 as f64)
                .collect()
        })
        .collect();
    for column in 0..size {
        let pivot = (column..size)
            .max_by(|&a, &b| left[a][column].abs().total_cmp(&left[b][column].abs()))?;
        if left[pivot][column].abs() <= scale * 1e-10 {
            return None;
        }
        left.swap(column, pivot);
        right.swap(column, pivot);
        let divisor = left[column][column];
        for k in 0..size {
            left[column][k] /= divisor;
            right[column][k] /= divisor;
        }
        for row in 0..size {
            if row != column {
                let factor = left[row][column];
                for k in 0..size {
                    left[row][k] -= factor * left[column][k];
                    right[row][k] -= factor * right[column][k];
                }
            }
        }
    }
    Some(right)
}

/// The solution of `matrix` x = `right`, or None where the matrix is singular.
pub fn solve(matrix: Vec<Vec<f64>>, right: &[f64]) -> Option<Vec<f64>> {
    let inverse = invert(matrix)?;
    Some(
        inverse
            .iter()
            .map(|row| row.iter().zip(right).map(|(a, b)| a * b).sum())
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_system_and_refuses_a_singular_one() {
        let matrix = vec![
            vec![4.0, 1.0, 0.0],
            vec![1.0, 3.0, 1.0],
            vec![0.0, 1.0, 2.0],
        ];
        let x = solve(matrix.clone(), &[1.0, 2.0, 3.0]).unwrap();
        for (row, expected) in matrix.iter().zip([1.0, 2.0, 3.0]) {
            let got: f64 = row.iter().zip(&x).map(|(a, b)| a * b).sum();
            assert!((got - expected).abs() < 1e-12);
        }
        assert!(invert(vec![vec![1.0, 2.0], vec![2.0, 4.0]]).is_none());
    }
}
