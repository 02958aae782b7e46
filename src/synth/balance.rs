//! The brightness balance of the quilting: while patches are chosen, the output's mean
//! brightness in every lit slice is kept near the exemplar's, so the slices' average radiances
//! stay on Eq. 1's line (a non-stationary exemplar otherwise drifts by 15% or more).

/// Weight of the brightness balance against the overlap match (both normalized by their
/// variances): without it, a non-stationary exemplar's brighter or darker parts can win most
/// patches and move the slices' average radiance by 15% or more.
pub(super) const BALANCE_WEIGHT: f64 = 1.0;
/// How strongly a new patch is asked to make up for the output's running brightness error.
const BALANCE_GAIN: f64 = 8.0;

/// Keeps the output's mean brightness in every lit slice near the exemplar's while patches are
/// chosen.
pub(super) struct Balance {
    /// Per lit slice, a summed-area table of luminance, (width + 1) x (height + 1).
    sums: Vec<Vec<f64>>,
    stride: usize,
    targets: Vec<f64>,
    variances: Vec<f64>,
    written_sums: Vec<f64>,
    written_count: f64,
}

impl Balance {
    /// `brightness[s][texel]`: the luminance of lit slice s.
    pub(super) fn new(brightness: &[Vec<f32>], width: u32, height: u32) -> Self {
        let (w, h) = (width as usize, height as usize);
        let stride = w + 1;
        let count = (w * h) as f64;
        let mut sums = Vec::new();
        let mut targets = Vec::new();
        let mut variances = Vec::new();
        for slice in brightness {
            let mut table = vec![0.0f64; stride * (h + 1)];
            for y in 0..h {
                let mut row = 0.0;
                for x in 0..w {
                    row += slice[y * w + x] as f64;
                    table[(y + 1) * stride + x + 1] = table[y * stride + x + 1] + row;
                }
            }
            let target = table[h * stride + w] / count;
            let variance = slice
                .iter()
                .map(|&b| (b as f64 - target).powi(2))
                .sum::<f64>()
                / count;
            sums.push(table);
            targets.push(target);
            variances.push(variance.max(1e-30));
        }
        Self {
            written_sums: vec![0.0; sums.len()],
            sums,
            stride,
            targets,
            variances,
            written_count: 0.0,
        }
    }

    fn rectangle_mean(table: &[f64], stride: usize, x: u32, y: u32, w: usize, h: usize) -> f64 {
        let (x0, y0) = (x as usize, y as usize);
        let (x1, y1) = (x0 + w, y0 + h);
        (table[y1 * stride + x1] + table[y0 * stride + x0]
            - table[y0 * stride + x1]
            - table[y1 * stride + x0])
            / (w * h) as f64
    }

    /// How far a patch at (x, y) of w x h is, averaged over the lit slices, from the mean a new
    /// patch should have now: the target, pushed against the output's running error so that
    /// the running mean returns to the target (normalized by the exemplar's variance).
    pub(super) fn cost(&self, x: u32, y: u32, w: usize, h: usize) -> f64 {
        let mut total = 0.0;
        for (s, table) in self.sums.iter().enumerate() {
            let running = if self.written_count > 0.0 {
                self.written_sums[s] / self.written_count
            } else {
                self.targets[s]
            };
            let desired = self.targets[s] - BALANCE_GAIN * (running - self.targets[s]);
            let mean = Self::rectangle_mean(table, self.stride, x, y, w, h);
            total += (mean - desired).powi(2) / self.variances[s];
        }
        total / self.sums.len().max(1) as f64
    }

    /// Texel `from` of the exemplar replaces `previous` (None: an empty texel) in the output.
    pub(super) fn write(&mut self, brightness: &[Vec<f32>], previous: Option<usize>, from: usize) {
        match previous {
            None => self.written_count += 1.0,
            Some(previous) => {
                for (sum, slice) in self.written_sums.iter_mut().zip(brightness) {
                    *sum -= slice[previous] as f64;
                }
            }
        }
        for (sum, slice) in self.written_sums.iter_mut().zip(brightness) {
            *sum += slice[from] as f64;
        }
    }
}
