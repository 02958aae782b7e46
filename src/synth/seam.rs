//! Minimum-error boundary cuts (Efros and Freeman, "Image quilting", SIGGRAPH 2001): dynamic
//! programming finds the path of least summed error through an overlap strip.

/// The path of least total error from the top to the bottom of a `width` x `height` error
/// strip (row-major), moving at most one column per row. Returns the path's column per row.
/// Ties go to the smaller column, so the cut is deterministic.
pub fn vertical_cut(errors: &[f32], width: usize, height: usize) -> Vec<usize> {
    if width == 0 || height == 0 {
        return vec![0; height];
    }
    let mut cost = errors[..width].to_vec();
    let mut from = vec![0u32; width * height];
    let mut next = vec![0.0f32; width];
    for y in 1..height {
        for x in 0..width {
            let mut best = (cost[x], x);
            if x > 0 && cost[x - 1] <= best.0 {
                best = (cost[x - 1], x - 1);
            }
            if x + 1 < width && cost[x + 1] < best.0 {
                best = (cost[x + 1], x + 1);
            }
            next[x] = best.0 + errors[y * width + x];
            from[y * width + x] = best.1 as u32;
        }
        std::mem::swap(&mut cost, &mut next);
    }
    let mut column = (0..width)
        .min_by(|&a, &b| cost[a].total_cmp(&cost[b]).then(a.cmp(&b)))
        .unwrap_or(0);
    let mut path = vec![0; height];
    for y in (0..height).rev() {
        path[y] = column;
        column = from[y * width + column] as usize;
    }
    path
}

/// The same for a horizontal strip: the path's row per column.
pub fn horizontal_cut(errors: &[f32], width: usize, height: usize) -> Vec<usize> {
    let mut transposed = vec![0.0f32; width * height];
    for y in 0..height {
        for x in 0..width {
            transposed[x * height + y] = errors[y * width + x];
        }
    }
    vertical_cut(&transposed, height, width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cut_follows_the_valley() {
        // A 5-wide strip whose zero-error valley moves from column 1 to column 3.
        let valley = [1, 1, 2, 3, 3];
        let mut errors = vec![1.0f32; 25];
        for (y, &x) in valley.iter().enumerate() {
            errors[y * 5 + x] = 0.0;
        }
        assert_eq!(vertical_cut(&errors, 5, 5), valley.to_vec());
        let mut transposed = vec![0.0f32; 25];
        for y in 0..5 {
            for x in 0..5 {
                transposed[x * 5 + y] = errors[y * 5 + x];
            }
        }
        assert_eq!(horizontal_cut(&transposed, 5, 5), valley.to_vec());
        // Uniform errors: every path ties and the leftmost wins.
        assert_eq!(vertical_cut(&[0.5; 12], 3, 4), vec![0; 4]);
    }
}
