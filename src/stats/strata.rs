//! Whether a point set is stratified as its sampler promises: one point in each of the k^d
//! strata (`stratified`), one point in each 1/N slab of every axis (`latin-hypercube`).
//! Points are f32: one computed as (cell + jitter) / k may round onto the edge of its cell,
//! so a point within [`EDGE`] of an edge may belong to either side.

/// How far from a cell's edge an f32 point may land, in the unit interval: the sum
/// cell + jitter rounds by at most 2^-24 (cell + 1) and the division by k by at most 2.5
/// ulps (WGSL's bound), together at most 3.5 x 2^-24 once divided by k; 2^-22 covers it.
pub const EDGE: f64 = 4.0 / (1u64 << 24) as f64;

/// What an occupancy check found.
#[derive(Clone, Debug, PartialEq)]
pub struct Occupancy {
    /// Cells checked (k^d strata, or N slabs times the axes).
    pub cells: u64,
    /// Points that lay within [`EDGE`] of a cell's edge.
    pub on_edges: u64,
    /// What broke the promise, the first few cases in words; empty when it holds.
    pub problems: Vec<String>,
}

impl Occupancy {
    pub fn holds(&self) -> bool {
        self.problems.is_empty()
    }
}

/// Most problems an occupancy check lists before it only counts them.
const LISTED: usize = 5;

fn push_problem(problems: &mut Vec<String>, hidden: &mut u64, text: impl FnOnce() -> String) {
    if problems.len() < LISTED {
        problems.push(text());
    } else {
        *hidden += 1;
    }
}

fn finish(cells: u64, on_edges: u64, mut problems: Vec<String>, hidden: u64) -> Occupancy {
    if hidden > 0 {
        problems.push(format!("and {hidden} more"));
    }
    Occupancy { cells, on_edges, problems }
}

/// Latin hypercube occupancy of `n` points in `dims` dimensions, coordinate d of point i
/// being `coord(i, d)`: on every axis the i-th smallest coordinate lies in [i/n, (i+1)/n].
pub fn latin_hypercube(n: usize, dims: usize, coord: impl Fn(usize, usize) -> f32) -> Occupancy {
    let (mut problems, mut hidden, mut on_edges) = (Vec::new(), 0u64, 0u64);
    let scale = n as f64;
    for d in 0..dims {
        let mut xs: Vec<f64> = (0..n).map(|i| coord(i, d) as f64).collect();
        xs.sort_by(f64::total_cmp);
        for (rank, &x) in xs.iter().enumerate() {
            let (lo, hi) = (rank as f64 / scale, (rank + 1) as f64 / scale);
            if x >= lo - EDGE && x <= hi + EDGE {
                on_edges += u64::from(x < lo + EDGE || x > hi - EDGE);
            } else {
                push_problem(&mut problems, &mut hidden, || {
                    format!("axis {d}: the point of rank {rank} is {x}, outside its slab [{lo}, {hi}]")
                });
            }
        }
    }
    check_edges(&mut problems, on_edges, n as u64, dims, n as u64);
    finish((n * dims) as u64, on_edges, problems, hidden)
}

/// Stratified occupancy: the first k^dims of the points put one point in each of the k^dims
/// cells of a regular grid with k cells an axis, coordinate d of point i being `coord(i, d)`.
/// A point within [`EDGE`] of an edge takes whichever neighbouring cell is still free.
pub fn stratified(k: u32, dims: usize, coord: impl Fn(usize, usize) -> f32) -> Occupancy {
    let (mut problems, mut hidden, mut on_edges) = (Vec::new(), 0u64, 0u64);
    let strata = (k as usize).pow(dims as u32);
    let mut taken = vec![false; strata];
    // Each point's candidate cells, one axis at a time: a point on an edge has two there.
    let candidates = |i: usize| -> Vec<usize> {
        let mut cells = vec![0usize];
        for d in (0..dims).rev() {
            let t = coord(i, d) as f64 * k as f64;
            let cell = (t.floor().max(0.0) as usize).min(k as usize - 1);
            let mut here = vec![cell];
            let tolerance = EDGE * k as f64;
            if t - (cell as f64) < tolerance && cell > 0 {
                here.push(cell - 1);
            }
            if (cell + 1) as f64 - t < tolerance && cell + 1 < k as usize {
                here.push(cell + 1);
            }
            cells = cells.iter().flat_map(|c| here.iter().map(move |h| c * k as usize + h)).collect();
        }
        cells
    };
    let mut ambiguous = Vec::new();
    for i in 0..strata {
        let cells = candidates(i);
        let outside = (0..dims).any(|d| !(0.0..1.0).contains(&coord(i, d)));
        if outside {
            push_problem(&mut problems, &mut hidden, || format!("point {i} lies outside [0, 1)^{dims}"));
        } else if cells.len() > 1 {
            on_edges += 1;
            ambiguous.push((i, cells));
        } else if std::mem::replace(&mut taken[cells[0]], true) {
            push_problem(&mut problems, &mut hidden, || {
                format!("stratum {} holds two points (point {i})", cells[0])
            });
        }
    }
    // The points on edges must go to distinct free strata among their candidates: a
    // bipartite matching, by augmenting paths (Kuhn's algorithm; the sets are small).
    let mut holder: std::collections::HashMap<usize, usize> = std::collections::HashMap::new();
    fn augment(
        point: usize,
        ambiguous: &[(usize, Vec<usize>)],
        taken: &[bool],
        holder: &mut std::collections::HashMap<usize, usize>,
        seen: &mut std::collections::HashSet<usize>,
    ) -> bool {
        for &cell in &ambiguous[point].1 {
            if taken[cell] || !seen.insert(cell) {
                continue;
            }
            let free = match holder.get(&cell) {
                None => true,
                Some(&other) => augment(other, ambiguous, taken, holder, seen),
            };
            if free {
                holder.insert(cell, point);
                return true;
            }
        }
        false
    }
    for point in 0..ambiguous.len() {
        if !augment(point, &ambiguous, &taken, &mut holder, &mut Default::default()) {
            let (i, cells) = &ambiguous[point];
            push_problem(&mut problems, &mut hidden, || {
                format!("point {i} sits on an edge of strata {cells:?}, all of them taken")
            });
        }
    }
    for &cell in holder.keys() {
        taken[cell] = true;
    }
    let empty = taken.iter().filter(|t| !**t).count();
    if empty > 0 && problems.is_empty() {
        problems.push(format!("{empty} of {strata} strata hold no point"));
    }
    check_edges(&mut problems, on_edges, strata as u64, dims, k as u64);
    finish(strata as u64, on_edges, problems, hidden)
}

/// Jittered points land within [`EDGE`] of an edge of one of k cells an axis with chance
/// about 2 EDGE k an axis; points on edges far more often than that (four times, and 16
/// over) are not jittered at all, and the edge tolerance would let them pass.
fn check_edges(problems: &mut Vec<String>, on_edges: u64, points: u64, dims: usize, k: u64) {
    let likely = points as f64 * (dims as f64 * 2.0 * EDGE * k as f64).min(1.0);
    if on_edges as f64 > 4.0 * likely + 16.0 {
        problems.push(format!(
            "{on_edges} of {points} points lie on cell edges, where jittered points would put about {likely:.0}"
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each check accepts what it must and rejects a point set that breaks the promise.
    #[test]
    fn the_checks_tell_stratified_points_from_others() {
        let n = 1000usize;
        let slab = |i: usize, d: usize| ((((i * [1, 3, 7][d] * 7919) % n) as f32) + 0.5) / n as f32;
        assert!(latin_hypercube(n, 3, slab).holds());
        let crowded = |i: usize, d: usize| if i == 3 { slab(4, d) } else { slab(i, d) };
        let occupancy = latin_hypercube(n, 3, crowded);
        assert!(!occupancy.holds(), "{occupancy:?}");

        let k = 10u32;
        let cell = |i: usize, d: usize| (((i / 10usize.pow(d as u32)) % 10) as f32 + 0.5) / k as f32;
        assert!(stratified(k, 2, cell).holds());
        // A point on an edge between its cell and a taken one goes to its own.
        let edge = |i: usize, d: usize| if i == 0 && d == 0 { 0.1 } else { cell(i, d) };
        let occupancy = stratified(k, 2, edge);
        assert!(occupancy.holds() && occupancy.on_edges == 1, "{occupancy:?}");
        let twice = |i: usize, d: usize| if i == 5 { cell(6, d) } else { cell(i, d) };
        assert!(!stratified(k, 2, twice).holds());
        assert!(!stratified(k, 2, |i, d| if i == 7 { 1.0 } else { cell(i, d) }).holds());
        // Points at their cells' corners fill every stratum, but are not jittered.
        let corner = |i: usize, d: usize| ((i / 10usize.pow(d as u32)) % 10) as f32 / k as f32;
        let occupancy = stratified(k, 2, corner);
        let on_edges = |o: &Occupancy| o.problems.iter().any(|p| p.contains("lie on cell edges"));
        assert!(on_edges(&occupancy) && occupancy.on_edges > 50, "{occupancy:?}");
        let occupancy = latin_hypercube(n, 3, |i, d| ((i * [1, 3, 7][d] * 7919) % n) as f32 / n as f32);
        assert!(on_edges(&occupancy), "{occupancy:?}");
        // The same points jittered by a little more than the edge tolerance are not flagged.
        let off = |x: f32| x + 2.0 * EDGE as f32;
        assert!(stratified(k, 2, |i, d| off(corner(i, d))).holds());
    }
}
