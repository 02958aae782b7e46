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

/// Which texels of the footprint the new patch writes: every unwritten one, and written ones
/// on the new patch's side of each boundary cut (left and top strips; right and bottom strips
/// for the last column and row, where the first ones wrap around).
#[allow(clippy::too_many_arguments)]
pub fn new_texel_mask(
    errors: &[f32],
    written: &[bool],
    width: usize,
    height: usize,
    margin_x: usize,
    margin_y: usize,
    last_column: bool,
    last_row: bool,
    overlap: usize,
) -> Vec<bool> {
    let mut take: Vec<bool> = written.iter().map(|&w| !w).collect();
    let mut new_side = vec![true; width * height];
    let strip = |x0: usize, w: usize, y0: usize, h: usize| -> Vec<f32> {
        let mut values = Vec::with_capacity(w * h);
        for y in y0..y0 + h {
            values.extend_from_slice(&errors[y * width + x0..y * width + x0 + w]);
        }
        values
    };
    let strip_width = |margin: usize, size: usize| margin.min(size);
    if margin_x > 0 {
        let w = strip_width(margin_x, width);
        let cut = vertical_cut(&strip(0, w, 0, height), w, height);
        for (y, &c) in cut.iter().enumerate() {
            for x in 0..c {
                new_side[y * width + x] = false;
            }
        }
    }
    if margin_y > 0 {
        let h = strip_width(margin_y, height);
        let cut = horizontal_cut(&strip(0, width, 0, h), width, h);
        for (x, &c) in cut.iter().enumerate() {
            for y in 0..c {
                new_side[y * width + x] = false;
            }
        }
    }
    if last_column && width > overlap {
        let x0 = width - overlap;
        let cut = vertical_cut(&strip(x0, overlap, 0, height), overlap, height);
        for (y, &c) in cut.iter().enumerate() {
            for x in x0 + c + 1..width {
                new_side[y * width + x] = false;
            }
        }
    }
    if last_row && height > overlap {
        let y0 = height - overlap;
        let cut = horizontal_cut(&strip(0, width, y0, overlap), width, overlap);
        for (x, &c) in cut.iter().enumerate() {
            for y in y0 + c + 1..height {
                new_side[y * width + x] = false;
            }
        }
    }
    for (t, (&w, &n)) in take.iter_mut().zip(written.iter().zip(&new_side)) {
        if w && n {
            *t = true;
        }
    }
    take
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
