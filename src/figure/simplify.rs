//! Curves and outlines with fewer points: Douglas and Peucker's method, for the sampled
//! curves of charts and the warped cells of grids. Lines cost triangles per point on a
//! CPU rasteriser, and a smooth curve needs tens of its thousands of points.

/// Deviation a simplified curve may have, as a fraction of its extent on each axis: a
/// quarter of a pixel where it spans a whole figure of the largest size (8192 pixels).
pub const CURVE_TOLERANCE: f64 = 1.0 / 32768.0;

/// `points` less those that the line through the points kept passes within
/// [`CURVE_TOLERANCE`] of (Douglas and Peucker's method, distances measured with both axes
/// scaled to the curve's extent). Non-finite points are kept, as the breaks they draw.
/// A line is drawn as some triangles per point on the CPU rasteriser: a sampled curve keeps
/// tens of its 4097 points where it is smooth.
pub fn simplify_curve(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let finite = |p: &&[f64; 2]| p[0].is_finite() && p[1].is_finite();
    let extent = |axis: usize| {
        let (lo, hi) = points
            .iter()
            .filter(finite)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[axis]), hi.max(p[axis])));
        if (hi - lo).is_finite() && hi > lo { hi - lo } else { 1.0 }
    };
    let scale = [extent(0), extent(1)];
    let mut kept = Vec::with_capacity(points.len().min(256));
    let mut start = 0;
    while start < points.len() {
        if !finite(&&points[start]) {
            kept.push(points[start]);
            start += 1;
            continue;
        }
        let end = points[start..].iter().position(|p| !finite(&p)).map_or(points.len(), |k| start + k);
        simplify_run(&points[start..end], scale, CURVE_TOLERANCE, &mut kept);
        start = end;
    }
    kept
}

/// Douglas-Peucker on a run of finite points, distances to the kept segments measured with
/// the axes divided by `scale`, appending what it keeps (both ends included).
fn simplify_run(run: &[[f64; 2]], scale: [f64; 2], tolerance: f64, kept: &mut Vec<[f64; 2]>) {
    let mut keep = vec![false; run.len()];
    keep[0] = true;
    keep[run.len() - 1] = true;
    let mut spans = vec![(0, run.len() - 1)];
    while let Some((first, last)) = spans.pop() {
        if last <= first + 1 {
            continue;
        }
        let (mut farthest, mut distance) = (first, 0.0);
        for (k, p) in run.iter().enumerate().take(last).skip(first + 1) {
            let d = distance_to_segment(*p, run[first], run[last], scale);
            if d > distance {
                (farthest, distance) = (k, d);
            }
        }
        if distance > tolerance {
            keep[farthest] = true;
            spans.push((first, farthest));
            spans.push((farthest, last));
        }
    }
    kept.extend(run.iter().zip(keep).filter(|(_, k)| *k).map(|(p, _)| *p));
}

/// A closed outline without the points that lie within `tolerance` (in its own units, pixels
/// for a cell on screen) of what is kept: split at the point farthest from the first, each
/// half simplified as an open run. A straight edge keeps its ends, a curved one what its
/// curve needs; the result lists each kept point once, from the first.
pub fn simplify_closed(points: &[[f64; 2]], tolerance: f64) -> Vec<[f64; 2]> {
    if points.len() < 4 {
        return points.to_vec();
    }
    let d2 = |p: [f64; 2]| (p[0] - points[0][0]).powi(2) + (p[1] - points[0][1]).powi(2);
    let far =
        (1..points.len()).max_by(|&a, &b| d2(points[a]).total_cmp(&d2(points[b]))).expect("four points");
    let mut kept = Vec::new();
    simplify_run(&points[..=far], [1.0, 1.0], tolerance, &mut kept);
    kept.pop();
    let mut back = points[far..].to_vec();
    back.push(points[0]);
    simplify_run(&back, [1.0, 1.0], tolerance, &mut kept);
    kept.pop();
    kept
}

/// Distance from `p` to the segment from `a` to `b` (to the segment, not its line: a path
/// may turn back), with the axes divided by `scale`.
fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2], scale: [f64; 2]) -> f64 {
    let s = |q: [f64; 2]| [q[0] / scale[0], q[1] / scale[1]];
    let (p, a, b) = (s(p), s(a), s(b));
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length2 = dx * dx + dy * dy;
    let t = if length2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Distance from p to the segment ab, both axes scaled: the tests' own, apart from the
    /// simplifier's.
    pub(crate) fn to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2], scale: [f64; 2]) -> f64 {
        let s = |q: [f64; 2]| [q[0] / scale[0], q[1] / scale[1]];
        let (p, a, b) = (s(p), s(a), s(b));
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
    }

    fn sampled(f: impl Fn(f64) -> f64, a: f64, b: f64) -> Vec<[f64; 2]> {
        (0..=4096).map(|i| a + (b - a) * i as f64 / 4096.0).map(|x| [x, f(x)]).collect()
    }

    /// Every sampled point lies within the tolerance of the simplified line (of the piece
    /// over its x), the ends are kept, and smooth curves keep few points.
    #[test]
    fn simplified_curves_stay_within_a_fraction_of_a_pixel() {
        let high = |x: f64| (2.0 * std::f64::consts::PI * 128.0 * x).sin() * (1.0 - x);
        for (name, points, most) in [
            ("cos", sampled(f64::cos, 0.0, std::f64::consts::FRAC_PI_2), 150),
            ("exp", sampled(|x| (-5.0 * x).exp() * 5.0, 0.0, 3.0), 300),
            ("128 periods", sampled(high, 0.0, 1.0), 4097),
        ] {
            let kept = simplify_curve(&points);
            assert!(kept.len() <= most, "{name}: {} points kept", kept.len());
            assert_eq!((kept[0], kept[kept.len() - 1]), (points[0], points[4096]), "{name}");
            let extent = |k: usize| {
                let v = points.iter().map(|p| p[k]);
                v.clone().fold(f64::MIN, f64::max) - v.fold(f64::MAX, f64::min)
            };
            let scale = [extent(0), extent(1)];
            for p in &points {
                let piece =
                    kept.windows(2).find(|w| w[0][0] <= p[0] && p[0] <= w[1][0]).expect("x is covered");
                let d = to_segment(*p, piece[0], piece[1], scale);
                assert!(d <= CURVE_TOLERANCE * 1.000001, "{name}: {p:?} is {d:e} from the line");
            }
        }
    }

    /// A non-finite point stays where it was, between the runs it breaks.
    #[test]
    fn simplified_curves_keep_their_breaks() {
        let mut points = sampled(|x| x, 0.0, 1.0);
        points[2000][1] = f64::NAN;
        let kept = simplify_curve(&points);
        let nan = kept.iter().position(|p| p[1].is_nan()).expect("the break is kept");
        assert_eq!(kept[nan - 1], points[1999]);
        assert_eq!(kept[nan + 1], points[2001]);
        assert_eq!(kept.len(), 5, "a straight line keeps its ends and the break's neighbours: {kept:?}");
    }
}
