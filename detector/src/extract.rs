//! Per-threshold rectangle extraction: B = I > T, external contours, filters, and the four
//! corners of each surviving blob with its polarity.
//!
//! Corners: the contour is approximated by a quadrilateral (approxPolyDP; minAreaRect's box if
//! that does not give four vertices), then each side is refitted to the contour points along it
//! (total least squares, corners' 15% excluded) and adjacent sides are intersected. This keeps
//! the perspective of the real quadrilateral, which minAreaRect's perfect rectangle loses.
//!
//! Polarity: the housing's dark slot is shifted away from the polarity end; the centroid of the
//! dark pixels inside the outline, relative to its centre along the long axis, tells which end
//! that is.

use opencv::core::{Mat, Point, Vector};
use opencv::imgproc;

use crate::{DetectorError, DetectorParams, GrayImage, Rect};

type P2 = (f64, f64);

/// Checks the image buffer.
pub fn validate(image: &GrayImage) -> Result<(), DetectorError> {
    validate_buffer(image.data.len(), image.width, image.height)
}

/// Checks a `width` × `height` buffer of `len` bytes: not empty, not past
/// [`MAX_IMAGE_SIDE_PX`](crate::MAX_IMAGE_SIDE_PX), and of the stated size.
pub fn validate_buffer(len: usize, width: u32, height: u32) -> Result<(), DetectorError> {
    if width == 0 || height == 0 {
        return Err(DetectorError::EmptyImage { width, height });
    }
    let max = crate::MAX_IMAGE_SIDE_PX;
    if width > max || height > max {
        return Err(DetectorError::TooLarge { width, height, max });
    }
    let expected = width as usize * height as usize;
    if len != expected {
        return Err(DetectorError::WrongSize { got: len, expected, width, height });
    }
    Ok(())
}

/// The rectangles of one threshold, from the whole image.
pub fn rectangles(image: &GrayImage, threshold: u8, params: &DetectorParams) -> Result<Vec<Rect>, DetectorError> {
    validate(image)?;
    let mut out = Vec::new();
    for contour in outer_contours(image, threshold)?.iter() {
        out.extend(rect_of(&contour, image, threshold, params)?);
    }
    Ok(out)
}

/// The rectangles of every threshold (given increasing), the same as [`rectangles`] for each
/// in turn, with the whole image scanned once.
///
/// Why the same: the binary images are nested, {I > T} ⊂ {I > T₀} for T > T₀, so every blob of
/// a higher threshold lies in the filled outline R_c of one outer contour c of the lowest (the
/// R_c are disjoint; a blob nested in another's hole lies in the same R_c as the blob around
/// it). Each higher threshold is therefore binarised and traced only inside the bounding box of
/// each c (one pixel wider, so that no blob of R_c touches the crop's edge inside the image),
/// and a contour found there is kept if its first pixel lies in R_c (`pointPolygonTest` on c:
/// exact for pixel coordinates) — the others belong to a neighbour's R_c and are found there.
/// Boxes smaller than the smallest admissible area hold no admissible blob and are skipped.
/// The rectangles come in another order than threshold by threshold ([`crate::group`] sorts).
pub fn rectangles_all(image: &GrayImage, thresholds: &[u8], params: &DetectorParams) -> Result<Vec<Rect>, DetectorError> {
    validate(image)?;
    if thresholds.windows(2).any(|t| t[0] >= t[1]) {
        return Err(DetectorError::InvalidParams(format!("thresholds must increase, got {thresholds:?}")));
    }
    let Some((&lowest, higher)) = thresholds.split_first() else { return Ok(Vec::new()) };
    let (w, h) = (image.width as i32, image.height as i32);
    let outer = outer_contours(image, lowest)?;
    let mut out = Vec::new();
    let mut boxes = Vec::with_capacity(outer.len());
    for contour in outer.iter() {
        out.extend(rect_of(&contour, image, lowest, params)?);
        let bb = imgproc::bounding_rect(&contour)?;
        if (bb.width as f64) * (bb.height as f64) >= params.min_area_px {
            let (x0, y0) = ((bb.x - 1).max(0), (bb.y - 1).max(0));
            let (x1, y1) = ((bb.x + bb.width + 1).min(w), (bb.y + bb.height + 1).min(h));
            boxes.push((contour, x0, y0, x1 - x0, y1 - y0));
        }
    }
    let mut crop: Vec<u8> = Vec::new();
    for &t in higher {
        for (outline, x0, y0, cw, ch) in &boxes {
            crop.clear();
            for y in *y0..y0 + ch {
                let row = (y * w + x0) as usize;
                crop.extend(image.data[row..row + *cw as usize].iter().map(|&v| if v > t { 255u8 } else { 0 }));
            }
            let binary = Mat::new_rows_cols_with_data(*ch, *cw, crop.as_slice())?;
            let mut found: Vector<Vector<Point>> = Vector::new();
            imgproc::find_contours(&binary, &mut found, imgproc::RETR_EXTERNAL, imgproc::CHAIN_APPROX_NONE, Point::new(*x0, *y0))?;
            for contour in found.iter() {
                let first = contour.get(0)?;
                let start = opencv::core::Point2f::new(first.x as f32, first.y as f32);
                if imgproc::point_polygon_test(outline, start, false)? < 0.0 {
                    continue;
                }
                out.extend(rect_of(&contour, image, t, params)?);
            }
        }
    }
    Ok(out)
}

/// The outer contours of B = I > T over the whole image.
fn outer_contours(image: &GrayImage, threshold: u8) -> Result<Vector<Vector<Point>>, DetectorError> {
    let src = Mat::new_rows_cols_with_data(image.height as i32, image.width as i32, image.data)?;
    let mut binary = Mat::default();
    imgproc::threshold(&src, &mut binary, threshold as f64, 255.0, imgproc::THRESH_BINARY)?;
    let mut contours: Vector<Vector<Point>> = Vector::new();
    imgproc::find_contours(&binary, &mut contours, imgproc::RETR_EXTERNAL, imgproc::CHAIN_APPROX_NONE, Point::new(0, 0))?;
    Ok(contours)
}

/// One contour's rectangle, if it passes the filters (area, border, aspect, fill, polarity).
fn rect_of(contour: &Vector<Point>, image: &GrayImage, threshold: u8, params: &DetectorParams) -> Result<Option<Rect>, DetectorError> {
    let (w, h) = (image.width as i32, image.height as i32);
    let max_area = params.max_area_fraction * (w as f64) * (h as f64);
    let area = imgproc::contour_area(contour, false)?;
    if area < params.min_area_px || area > max_area {
        return Ok(None);
    }
    let bb = imgproc::bounding_rect(contour)?;
    let m = params.border_margin_px;
    if bb.x < m || bb.y < m || bb.x + bb.width > w - m || bb.y + bb.height > h - m {
        return Ok(None);
    }
    let rr = imgproc::min_area_rect(contour)?;
    let (a, b) = (rr.size.width as f64, rr.size.height as f64);
    let (long, short) = (a.max(b), a.min(b));
    if short <= 0.0 {
        return Ok(None);
    }
    let aspect = long / short;
    if aspect < params.min_aspect || aspect > params.max_aspect || area / (long * short) < params.min_fill {
        return Ok(None);
    }
    let points: Vec<P2> = contour.iter().map(|p| (p.x as f64, p.y as f64)).collect();
    let mut approx: Vector<Point> = Vector::new();
    let perimeter = imgproc::arc_length(contour, true)?;
    imgproc::approx_poly_dp(contour, &mut approx, 0.02 * perimeter, true)?;
    let quad: [P2; 4] = if approx.len() == 4 {
        let v: Vec<Point> = approx.iter().collect();
        [(v[0].x as f64, v[0].y as f64), (v[1].x as f64, v[1].y as f64), (v[2].x as f64, v[2].y as f64), (v[3].x as f64, v[3].y as f64)]
    } else {
        let mut pts = [opencv::core::Point2f::default(); 4];
        rr.points(&mut pts)?;
        [
            (pts[0].x as f64, pts[0].y as f64),
            (pts[1].x as f64, pts[1].y as f64),
            (pts[2].x as f64, pts[2].y as f64),
            (pts[3].x as f64, pts[3].y as f64),
        ]
    };
    let quad = refine_corners(&quad, &points).unwrap_or(quad);
    Ok(orient(&quad, image, threshold, params))
}

fn sub(a: P2, b: P2) -> P2 {
    (a.0 - b.0, a.1 - b.1)
}
fn dot(a: P2, b: P2) -> f64 {
    a.0 * b.0 + a.1 * b.1
}
fn norm(a: P2) -> f64 {
    dot(a, a).sqrt()
}

/// Distance from p to the segment a–b and the position along it (0…1).
fn segment_param(p: P2, a: P2, b: P2) -> (f64, f64) {
    let ab = sub(b, a);
    let l2 = dot(ab, ab).max(1e-12);
    let t = (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0);
    let q = (a.0 + t * ab.0, a.1 + t * ab.1);
    (norm(sub(p, q)), t)
}

/// Total-least-squares line through points: (point on line, unit direction).
fn fit_line(pts: &[P2]) -> Option<(P2, P2)> {
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let c = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in pts {
        let d = sub(*p, c);
        sxx += d.0 * d.0;
        sxy += d.0 * d.1;
        syy += d.1 * d.1;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Some((c, (angle.cos(), angle.sin())))
}

fn intersect(l1: (P2, P2), l2: (P2, P2)) -> Option<P2> {
    let ((p, r), (q, s)) = (l1, l2);
    let cross = r.0 * s.1 - r.1 * s.0;
    if cross.abs() < 1e-9 {
        return None;
    }
    let qp = sub(q, p);
    let t = (qp.0 * s.1 - qp.1 * s.0) / cross;
    Some((p.0 + t * r.0, p.1 + t * r.1))
}

/// Refits each side of the quadrilateral to the contour points near it.
fn refine_corners(quad: &[P2; 4], contour: &[P2]) -> Option<[P2; 4]> {
    let mut sides: [Vec<P2>; 4] = Default::default();
    for &p in contour {
        let mut best = (f64::INFINITY, 0usize, 0.0);
        for k in 0..4 {
            let (d, t) = segment_param(p, quad[k], quad[(k + 1) % 4]);
            if d < best.0 {
                best = (d, k, t);
            }
        }
        if best.0 < 3.0 && best.2 > 0.15 && best.2 < 0.85 {
            sides[best.1].push(p);
        }
    }
    let centre = ((quad[0].0 + quad[1].0 + quad[2].0 + quad[3].0) / 4.0, (quad[0].1 + quad[1].1 + quad[2].1 + quad[3].1) / 4.0);
    let mut lines: Vec<(P2, P2)> = sides.iter().map(|s| fit_line(s)).collect::<Option<Vec<_>>>()?;
    // The contour runs through the centres of the outermost foreground pixels; the threshold
    // crossing lies half a pixel further out. Shift every side outwards by 0.5 px (this matters
    // for the apparent size, hence for PnP's depth).
    for (p, d) in lines.iter_mut() {
        let normal = (-d.1, d.0);
        let out = if dot(sub(*p, centre), normal) >= 0.0 { normal } else { (-normal.0, -normal.1) };
        *p = (p.0 + 0.5 * out.0, p.1 + 0.5 * out.1);
    }
    let mut out = [(0.0, 0.0); 4];
    for k in 0..4 {
        // Corner k lies between side k−1 and side k.
        out[k] = intersect(lines[(k + 3) % 4], lines[k])?;
        if norm(sub(out[k], quad[k])) > 5.0 {
            return None;
        }
    }
    Some(out)
}

/// Orders the corners as (−x,−y), (+x,−y), (+x,+y), (−x,+y) with +x the polarity end; y is
/// chosen so that z = x × y points towards the camera (image: y_img = x_img turned by −90°).
fn orient(quad: &[P2; 4], image: &GrayImage, threshold: u8, params: &DetectorParams) -> Option<Rect> {
    let c = ((quad[0].0 + quad[1].0 + quad[2].0 + quad[3].0) / 4.0, (quad[0].1 + quad[1].1 + quad[2].1 + quad[3].1) / 4.0);
    let s01 = norm(sub(quad[1], quad[0])) + norm(sub(quad[3], quad[2]));
    let s12 = norm(sub(quad[2], quad[1])) + norm(sub(quad[0], quad[3]));
    let axis =
        if s01 >= s12 { sub(sub(quad[1], quad[0]), sub(quad[3], quad[2])) } else { sub(sub(quad[2], quad[1]), sub(quad[0], quad[3])) };
    let l = norm(axis);
    if l <= 0.0 {
        return None;
    }
    let mut ex = (axis.0 / l, axis.1 / l);
    let long = s01.max(s12) / 2.0;
    let short = s01.min(s12) / 2.0;
    // Dark pixels inside the outline (the slot), polygon test on the bounding box.
    let (mut n, mut sum) = (0usize, 0.0);
    let (u0, u1) = (
        quad.iter().map(|p| p.0).fold(f64::INFINITY, f64::min).floor().max(0.0) as u32,
        quad.iter().map(|p| p.0).fold(0.0, f64::max).ceil() as u32,
    );
    let (v0, v1) = (
        quad.iter().map(|p| p.1).fold(f64::INFINITY, f64::min).floor().max(0.0) as u32,
        quad.iter().map(|p| p.1).fold(0.0, f64::max).ceil() as u32,
    );
    let u1 = u1.min(image.width - 1);
    for v in v0..=v1.min(image.height - 1) {
        // The row's crossings with the outline, as `inside` computes them: a pixel is inside
        // when an odd number of them lie to its right.
        let row = RowCrossings::new(quad, v as f64);
        let pixels = &image.data[(v * image.width) as usize..((v + 1) * image.width) as usize];
        row.for_each_inside(u0, u1, |u| {
            if pixels[u as usize] <= threshold {
                n += 1;
                sum += dot(sub((u as f64, v as f64), c), ex);
            }
        });
    }
    if n == 0 {
        return None;
    }
    let offset = sum / n as f64 / long;
    if offset.abs() < params.min_polarity_offset {
        return None;
    }
    if offset > 0.0 {
        ex = (-ex.0, -ex.1);
    }
    let ey = (ex.1, -ex.0);
    let mut corners = [(0.0, 0.0); 4];
    let mut filled = [false; 4];
    for p in quad {
        let d = sub(*p, c);
        let (a, b) = (dot(d, ex), dot(d, ey));
        let k = match (a >= 0.0, b >= 0.0) {
            (false, false) => 0,
            (true, false) => 1,
            (true, true) => 2,
            (false, true) => 3,
        };
        if filled[k] {
            return None;
        }
        filled[k] = true;
        corners[k] = *p;
    }
    Some(Rect { threshold, corners_px: corners, center_px: c, long_px: long, short_px: short, slot_offset: -offset.abs() })
}

/// The crossings of one image row y with the quadrilateral's sides, computed once per row: the
/// same numbers [`inside`] computes for every point of the row (they do not depend on x), so
/// `RowCrossings::new(q, y).inside(x) == inside(q, (x, y))` for every x, bit for bit.
struct RowCrossings {
    x: [f64; 4],
    n: usize,
}

impl RowCrossings {
    fn new(q: &[P2; 4], y: f64) -> RowCrossings {
        let mut row = RowCrossings { x: [0.0; 4], n: 0 };
        for k in 0..4 {
            let (a, b) = (q[k], q[(k + 1) % 4]);
            if (a.1 > y) != (b.1 > y) {
                row.x[row.n] = a.0 + (y - a.1) * (b.0 - a.0) / (b.1 - a.1);
                row.n += 1;
            }
        }
        row
    }

    #[cfg(test)]
    fn inside(&self, x: f64) -> bool {
        self.x[..self.n].iter().filter(|&&c| x < c).count() % 2 == 1
    }

    /// Calls `f(u)` for every integer u in `u0..=u1` with `inside(u)`, in increasing order,
    /// without testing the others: with the crossings sorted, c₀ ≤ … ≤ c_{n−1}, the count of
    /// crossings greater than u is n − j on the span ⌈c_{j−1}⌉ ≤ u < ⌈c_j⌉, so the inside spans are
    /// those with n − j odd. A NaN crossing never counts in `inside` (u < NaN is false) and is
    /// left out here too.
    fn for_each_inside(&self, u0: u32, u1: u32, mut f: impl FnMut(u32)) {
        let mut c = [0.0f64; 4];
        let mut n = 0;
        for &x in &self.x[..self.n] {
            if !x.is_nan() {
                c[n] = x;
                n += 1;
            }
        }
        c[..n].sort_unstable_by(f64::total_cmp);
        // The first integer u ≥ x, clamped to u0..=u1 + 1.
        let end = u1 as u64 + 1;
        let first_at_or_after = |x: f64| -> u64 { x.ceil().clamp(u0 as f64, end as f64) as u64 };
        for j in 0..=n {
            if (n - j) % 2 == 0 {
                continue;
            }
            let lo = if j == 0 { u0 as u64 } else { first_at_or_after(c[j - 1]) };
            let hi = if j == n { end } else { first_at_or_after(c[j]) };
            for u in lo..hi {
                f(u as u32);
            }
        }
    }
}

/// Point in a convex or simple quadrilateral (crossing number).
#[cfg(test)]
fn inside(q: &[P2; 4], p: P2) -> bool {
    let mut c = false;
    for k in 0..4 {
        let (a, b) = (q[k], q[(k + 1) % 4]);
        if (a.1 > p.1) != (b.1 > p.1) {
            let x = a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1);
            if p.0 < x {
                c = !c;
            }
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};

    /// A random quadrilateral in the 40-pixel square (x in `x_px`): corners on whole pixels when
    /// `on_pixels` (horizontal sides, vertices on rows), anywhere otherwise.
    fn random_quad(rng: &mut impl Rng, on_pixels: bool, x_px: std::ops::Range<f64>) -> [super::P2; 4] {
        let mut q = [(0.0, 0.0); 4];
        for p in q.iter_mut() {
            *p = if on_pixels {
                (rng.random_range(0..40) as f64, rng.random_range(0..40) as f64)
            } else {
                (rng.random_range(x_px.clone()), rng.random_range(0.0..40.0))
            };
        }
        q
    }

    /// The per-row crossings decide every pixel as the per-point crossing test does, on random
    /// quadrilaterals (convex or not, some with horizontal sides and vertices on pixel rows).
    #[test]
    fn row_crossings_agree_with_the_point_test_everywhere() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut inside_count = 0;
        for case in 0..2000 {
            let q = random_quad(&mut rng, case % 3 == 0, 0.0..40.0);
            for v in 0..41 {
                let row = super::RowCrossings::new(&q, v as f64);
                for u in 0..41 {
                    let expected = super::inside(&q, (u as f64, v as f64));
                    assert_eq!(row.inside(u as f64), expected, "{q:?} at ({u}, {v})");
                    inside_count += expected as usize;
                }
            }
        }
        assert!(inside_count > 100_000, "the quadrilaterals cover too little: {inside_count}");
    }

    /// The inside spans of a row hold exactly the pixels the point test finds inside, in
    /// increasing order, for random quadrilaterals and random pixel ranges (some starting or
    /// ending inside the outline, some beyond it), and for crossings that are NaN.
    #[test]
    fn inside_spans_are_the_inside_pixels_in_order() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let mut visited = 0;
        for case in 0..2000 {
            let q = random_quad(&mut rng, case % 3 == 0, -5.0..45.0);
            let (u0, u1) = (rng.random_range(0..20u32), rng.random_range(20..41u32));
            for v in 0..41 {
                let row = super::RowCrossings::new(&q, v as f64);
                let expected: Vec<u32> = (u0..=u1).filter(|&u| row.inside(u as f64)).collect();
                let mut got = Vec::new();
                row.for_each_inside(u0, u1, |u| got.push(u));
                assert_eq!(got, expected, "{q:?} row {v}, pixels {u0}..={u1}");
                visited += got.len();
            }
        }
        assert!(visited > 50_000, "the quadrilaterals cover too little: {visited}");
        let nan_row = super::RowCrossings { x: [3.5, f64::NAN, 9.0, 0.0], n: 3 };
        let mut got = Vec::new();
        nan_row.for_each_inside(0, 12, |u| got.push(u));
        assert_eq!(got, (0..=12).filter(|&u| nan_row.inside(u as f64)).collect::<Vec<_>>());
    }

    /// Random scenes of rotated bright boxes (some with a dark slot, some with bright pins in
    /// the slot, some touching each other or the image border, some of grey levels between
    /// the thresholds) under noise: the shared scan gives exactly the rectangles that each
    /// threshold's own scan of the whole image gives, with filters loose enough that hundreds pass.
    #[test]
    fn the_shared_scan_gives_every_thresholds_own_rectangles() {
        let params = crate::DetectorParams {
            min_area_px: 20.0,
            min_aspect: 1.0,
            max_aspect: 20.0,
            min_fill: 0.3,
            min_polarity_offset: 0.0,
            ..Default::default()
        };
        let thresholds = [70u8, 80, 90, 100, 110, 120, 130];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut total = 0;
        for scene in 0..60 {
            let (w, h) = (160usize, 120usize);
            let mut img = vec![35u8; w * h];
            for _ in 0..rng.random_range(3..12) {
                let (cx, cy) = (rng.random_range(-5.0..165.0), rng.random_range(-5.0..125.0));
                let (a, b) = (rng.random_range(3.0..30.0), rng.random_range(2.0..12.0));
                let (sn, cs) = rng.random_range(0.0..std::f64::consts::PI).sin_cos();
                let level: u8 = rng.random_range(60..230);
                let slot = rng.random_bool(0.6);
                let pins = rng.random_bool(0.4);
                for y in 0..h {
                    for x in 0..w {
                        let (dx, dy) = (x as f64 - cx, y as f64 - cy);
                        let (u, v) = (cs * dx + sn * dy, -sn * dx + cs * dy);
                        if u.abs() <= a && v.abs() <= b {
                            let in_slot = slot && (u - 0.2 * a).abs() < 0.5 * a && v.abs() < 0.5 * b;
                            img[y * w + x] = if in_slot {
                                if pins && (u.round() as i64) % 3 == 0 {
                                    level
                                } else {
                                    20
                                }
                            } else {
                                level
                            };
                        }
                    }
                }
            }
            for p in img.iter_mut() {
                *p = (*p as i16 + rng.random_range(-6..=6)).clamp(0, 255) as u8;
            }
            let image = crate::GrayImage { width: w as u32, height: h as u32, data: &img };
            let key = |r: &crate::Rect| (r.threshold, r.corners_px.map(|c| (c.0.to_bits(), c.1.to_bits())), r.slot_offset.to_bits());
            let mut each: Vec<_> =
                thresholds.iter().flat_map(|&t| super::rectangles(&image, t, &params).unwrap()).map(|r| key(&r)).collect();
            let mut shared: Vec<_> = super::rectangles_all(&image, &thresholds, &params).unwrap().iter().map(key).collect();
            each.sort();
            shared.sort();
            assert_eq!(shared, each, "scene {scene}");
            total += each.len();
        }
        assert!(total > 300, "too few rectangles to compare: {total}");
    }

    #[test]
    fn thresholds_out_of_order_are_refused() {
        let img = vec![0u8; 16];
        let image = crate::GrayImage { width: 4, height: 4, data: &img };
        assert!(super::rectangles_all(&image, &[100, 90], &crate::DetectorParams::default()).is_err());
        assert_eq!(super::rectangles_all(&image, &[], &crate::DetectorParams::default()).unwrap(), Vec::new());
    }
}
