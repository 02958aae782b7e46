//! Graph-cut seams (Kwatra, Schödl, Essa, Turk and Bobick, "Graphcut Textures", SIGGRAPH 2003):
//! where a new patch overlaps what is written, each texel keeps the old value or takes the new
//! one so that the summed seam cost between neighbours with different choices is least, found
//! as a minimum s-t cut. Unlike the dynamic-programming cuts of quilting, which run one path
//! per overlap strip and join them at the corner, the cut may take any shape through the whole
//! overlap, the L-shaped corner and the wrapped strips included.

/// Which texels of a `width` x `height` footprint take the new patch. `errors` holds each
/// texel's squared appearance distance between the new patch and what is written there;
/// `written` says where something is. Unwritten texels take the new patch; written texels on the
/// footprint's border keep the old one, so nothing changes where the footprint meets the rest
/// of the output. The cost of a seam between neighbours s and t is |A(s) - B(s)| + |A(t) -
/// B(t)| (Kwatra et al., Eq. 1; where t is unwritten, twice the term of s). Ties resolve to the
/// smallest set of texels that keep the old value, so the result is deterministic.
pub fn graph_cut_mask(errors: &[f32], written: &[bool], width: usize, height: usize) -> Vec<bool> {
    let distance: Vec<f64> = errors.iter().map(|&e| (e.max(0.0) as f64).sqrt()).collect();
    // Nodes: the written texels, then the source (old) and the sink (new).
    let mut node = vec![u32::MAX; width * height];
    let mut count = 0u32;
    for (slot, &w) in node.iter_mut().zip(written) {
        if w {
            *slot = count;
            count += 1;
        }
    }
    let mut take: Vec<bool> = written.iter().map(|&w| !w).collect();
    if count == 0 {
        return take;
    }
    let (source, sink) = (count, count + 1);
    let mut graph = FlowGraph::new(count as usize + 2);
    let largest = distance.iter().cloned().fold(0.0, f64::max);
    for y in 0..height {
        for x in 0..width {
            let here = y * width + x;
            if !written[here] {
                continue;
            }
            let on_border = x == 0 || y == 0 || x + 1 == width || y + 1 == height;
            if on_border {
                graph.add_edge(source, node[here], f64::INFINITY, 0.0);
            }
            for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                if nx >= width || ny >= height {
                    continue;
                }
                let there = ny * width + nx;
                if written[there] {
                    let cost = distance[here] + distance[there];
                    graph.add_edge(node[here], node[there], cost, cost);
                } else {
                    graph.add_edge(node[here], sink, 2.0 * distance[here], 0.0);
                }
            }
            // Unwritten neighbours to the left and above.
            for (nx, ny) in [(x.wrapping_sub(1), y), (x, y.wrapping_sub(1))] {
                if nx < width && ny < height && !written[ny * width + nx] {
                    graph.add_edge(node[here], sink, 2.0 * distance[here], 0.0);
                }
            }
        }
    }
    let old = graph.source_side(source, sink, largest * 1e-9);
    for (t, &n) in take.iter_mut().zip(&node) {
        if n != u32::MAX {
            *t = !old[n as usize];
        }
    }
    take
}

/// A flow network (Dinic's algorithm: breadth-first levels, then blocking flows by depth-first
/// search), arcs in pairs so each arc's reverse is `arc ^ 1`.
struct FlowGraph {
    first: Vec<u32>,
    next: Vec<u32>,
    to: Vec<u32>,
    capacity: Vec<f64>,
}

const NONE: u32 = u32::MAX;

impl FlowGraph {
    fn new(nodes: usize) -> Self {
        Self {
            first: vec![NONE; nodes],
            next: Vec::new(),
            to: Vec::new(),
            capacity: Vec::new(),
        }
    }

    /// An arc a -> b of `forward` capacity and its reverse of `backward`.
    fn add_edge(&mut self, a: u32, b: u32, forward: f64, backward: f64) {
        for (from, to, capacity) in [(a, b, forward), (b, a, backward)] {
            self.next.push(self.first[from as usize]);
            self.first[from as usize] = self.to.len() as u32;
            self.to.push(to);
            self.capacity.push(capacity);
        }
    }

    /// Runs the maximum flow and returns, per node, whether it is on the source's side of the
    /// minimum cut (reachable in the residual network). Residual capacities up to `epsilon`
    /// count as saturated.
    fn source_side(&mut self, source: u32, sink: u32, epsilon: f64) -> Vec<bool> {
        let nodes = self.first.len();
        let mut level = vec![u32::MAX; nodes];
        let mut cursor = vec![NONE; nodes];
        loop {
            if !self.levels(source, epsilon, &mut level) || level[sink as usize] == u32::MAX {
                break;
            }
            cursor.copy_from_slice(&self.first);
            while self.augment(source, sink, f64::INFINITY, epsilon, &level, &mut cursor) > epsilon
            {
            }
        }
        self.levels(source, epsilon, &mut level);
        level.iter().map(|&l| l != u32::MAX).collect()
    }

    /// Breadth-first levels from `source` over unsaturated arcs; whether any node was reached.
    fn levels(&self, source: u32, epsilon: f64, level: &mut [u32]) -> bool {
        level.fill(u32::MAX);
        level[source as usize] = 0;
        let mut queue = std::collections::VecDeque::from([source]);
        while let Some(node) = queue.pop_front() {
            let mut arc = self.first[node as usize];
            while arc != NONE {
                let to = self.to[arc as usize] as usize;
                if self.capacity[arc as usize] > epsilon && level[to] == u32::MAX {
                    level[to] = level[node as usize] + 1;
                    queue.push_back(to as u32);
                }
                arc = self.next[arc as usize];
            }
        }
        true
    }

    /// One augmenting path along increasing levels (iteratively, with an explicit stack);
    /// returns the flow it carries.
    fn augment(
        &mut self,
        source: u32,
        sink: u32,
        limit: f64,
        epsilon: f64,
        level: &[u32],
        cursor: &mut [u32],
    ) -> f64 {
        let mut path: Vec<u32> = Vec::new();
        let mut node = source;
        loop {
            if node == sink {
                let flow = path
                    .iter()
                    .map(|&arc| self.capacity[arc as usize])
                    .fold(limit, f64::min);
                for &arc in &path {
                    self.capacity[arc as usize] -= flow;
                    self.capacity[(arc ^ 1) as usize] += flow;
                }
                return flow;
            }
            let mut arc = cursor[node as usize];
            while arc != NONE {
                let to = self.to[arc as usize] as usize;
                if self.capacity[arc as usize] > epsilon && level[to] == level[node as usize] + 1 {
                    break;
                }
                arc = self.next[arc as usize];
            }
            cursor[node as usize] = arc;
            if arc == NONE {
                // A dead end: retreat, and skip the arc that led here.
                match path.pop() {
                    None => return 0.0,
                    Some(back) => {
                        node = self.to[(back ^ 1) as usize];
                        cursor[node as usize] = self.next[cursor[node as usize] as usize];
                    }
                }
            } else {
                path.push(arc);
                node = self.to[arc as usize];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seam cost of a choice, as graph_cut_mask defines it.
    fn seam_cost(errors: &[f32], written: &[bool], take: &[bool], w: usize, h: usize) -> f64 {
        let d = |i: usize| (errors[i] as f64).sqrt();
        let mut cost = 0.0;
        for y in 0..h {
            for x in 0..w {
                for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                    if nx >= w || ny >= h {
                        continue;
                    }
                    let (p, q) = (y * w + x, ny * w + nx);
                    match (written[p], written[q]) {
                        (true, true) if take[p] != take[q] => cost += d(p) + d(q),
                        (true, false) if !take[p] => cost += 2.0 * d(p),
                        (false, true) if !take[q] => cost += 2.0 * d(q),
                        _ => {}
                    }
                }
            }
        }
        cost
    }

    #[test]
    fn the_cut_is_the_cheapest_of_every_choice() {
        use rand::{Rng, SeedableRng};
        let mut random = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (w, h) = (6, 5);
        for _ in 0..30 {
            // An L-shaped overlap of random widths, random errors (some zero).
            let (strip_x, strip_y) = (random.random_range(1..4), random.random_range(1..4));
            let written: Vec<bool> = (0..w * h)
                .map(|i| i % w < strip_x || i / w < strip_y)
                .collect();
            let errors: Vec<f32> = (0..w * h)
                .map(|_| {
                    if random.random_bool(0.3) {
                        0.0
                    } else {
                        random.random_range(0.0..4.0)
                    }
                })
                .collect();
            let take = graph_cut_mask(&errors, &written, w, h);
            let on_border = |i: usize| {
                let (x, y) = (i % w, i / w);
                x == 0 || y == 0 || x == w - 1 || y == h - 1
            };
            let free: Vec<usize> = (0..w * h)
                .filter(|&i| written[i] && !on_border(i))
                .collect();
            for i in 0..w * h {
                if !written[i] {
                    assert!(take[i], "unwritten texels take the new patch");
                } else if on_border(i) {
                    assert!(!take[i], "written border texels keep the old one");
                }
            }
            let found = seam_cost(&errors, &written, &take, w, h);
            let mut best = f64::INFINITY;
            for choice in 0..1u32 << free.len() {
                let mut trial = take.clone();
                for (bit, &i) in free.iter().enumerate() {
                    trial[i] = choice >> bit & 1 == 1;
                }
                best = best.min(seam_cost(&errors, &written, &trial, w, h));
            }
            assert!(found <= best + 1e-9, "cut {found} against the best {best}");
        }
    }

    #[test]
    fn nothing_written_takes_everything_and_the_border_stays() {
        assert!(graph_cut_mask(&[0.0; 9], &[false; 9], 3, 3)
            .iter()
            .all(|&t| t));
        let take = graph_cut_mask(&[1.0; 9], &[true; 9], 3, 3);
        // Everything written and the centre surrounded by the border: no cut is cheaper than
        // keeping it all.
        assert!(take.iter().all(|&t| !t));
    }
}
