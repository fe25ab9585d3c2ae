//! groupByXy of Algorithm 1: rectangles of all thresholds grouped by image position, with at most
//! one rectangle per threshold in a group. Rectangles come in increasing threshold; each joins
//! the nearest group (centre distance below `group_radius_fraction` × short side) that has none
//! of its threshold yet, or starts a group. Groups with fewer than `min_samples` are dropped.

use crate::{DetectorParams, Rect};

/// Groups `rects` (of every threshold) into connectors, as the module says.
pub fn group_by_xy(rects: &[Rect], params: &DetectorParams) -> Vec<Vec<Rect>> {
    let mut order: Vec<&Rect> = rects.iter().collect();
    order.sort_by(|a, b| {
        a.threshold.cmp(&b.threshold).then(a.center_px.1.total_cmp(&b.center_px.1)).then(a.center_px.0.total_cmp(&b.center_px.0))
    });
    let mut groups: Vec<Vec<Rect>> = Vec::new();
    for r in order {
        let mut best: Option<(f64, usize)> = None;
        for (gi, g) in groups.iter().enumerate() {
            if g.iter().any(|m| m.threshold == r.threshold) {
                continue;
            }
            let n = g.len() as f64;
            let c = (g.iter().map(|m| m.center_px.0).sum::<f64>() / n, g.iter().map(|m| m.center_px.1).sum::<f64>() / n);
            let short = g.iter().map(|m| m.short_px).sum::<f64>() / n;
            let d = ((c.0 - r.center_px.0).powi(2) + (c.1 - r.center_px.1).powi(2)).sqrt();
            if d <= params.group_radius_fraction * short.min(r.short_px) && best.map(|b| d < b.0).unwrap_or(true) {
                best = Some((d, gi));
            }
        }
        match best {
            Some((_, gi)) => groups[gi].push(*r),
            None => groups.push(vec![*r]),
        }
    }
    groups.retain(|g| g.len() >= params.min_samples);
    groups
}
