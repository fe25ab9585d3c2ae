//! vfbench-detector: Algorithm 1 of Mühlbauer et al. (RA-L 2024, Section IV-A) on a grayscale
//! image. For each threshold T_i = T_nom ± ΔT_k the image is binarised (I > T_i), the external
//! contours are extracted and filtered, and each surviving blob gives a rectangle
//! ([`extract`]); rectangles are grouped by image position with exactly one per threshold
//! (`groupByXy`, [`group`]); each rectangle becomes a 6-D pose of the connector in the camera frame
//! (`convertTo6D`, [`pose`]). The result per connector is a set of pose samples, from which the
//! controller builds its Gaussian. No probability here, no MuJoCo; OpenCV types never leave the
//! crate.

pub mod extract;
pub mod group;
pub mod optics;
pub mod pose;

use nalgebra::{Isometry3, Vector3};

/// A borrowed 8-bit grayscale image, row-major, top row first.
#[derive(Debug, Clone, Copy)]
pub struct GrayImage<'a> {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// width × height grey levels.
    pub data: &'a [u8],
}

/// Pinhole intrinsics (OpenCV convention, pixels; no distortion: the simulated camera has none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intrinsics {
    /// Focal length along x (px).
    pub fx_px: f64,
    /// Focal length along y (px).
    pub fy_px: f64,
    /// Principal point x (px).
    pub cx_px: f64,
    /// Principal point y (px).
    pub cy_px: f64,
}

/// The connector as the camera sees it: the four corners of its visible outline (the top face of
/// the housing) in the connector frame, ordered (−x,−y), (+x,−y), (+x,+y), (−x,+y), where +x is the
/// polarity end (the end away from which the dark slot is shifted).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConnectorModel {
    /// The four corners (m, connector frame), in the order above.
    pub outline_m: [Vector3<f64>; 4],
}

impl ConnectorModel {
    /// Long and short side of the outline (m).
    pub fn size_m(&self) -> (f64, f64) {
        let l = (self.outline_m[1] - self.outline_m[0]).norm();
        let s = (self.outline_m[3] - self.outline_m[0]).norm();
        (l.max(s), l.min(s))
    }
}

/// A plane n · X = d in camera coordinates (n unit), on which the outline lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// n (unit).
    pub normal: Vector3<f64>,
    /// d (m).
    pub offset_m: f64,
}

/// Parameters of the detection. Defaults and their reasons in [`DetectorParams::default`].
#[derive(Debug, Clone, PartialEq)]
pub struct DetectorParams {
    /// T_nom.
    pub nominal_threshold: u8,
    /// ΔT_k: thresholds T_nom and T_nom ± ΔT_k for every k (0 need not be listed).
    pub threshold_steps: Vec<u8>,
    /// Smallest blob area (px²).
    pub min_area_px: f64,
    /// Largest blob area as a fraction of the image.
    pub max_area_fraction: f64,
    /// Admissible long/short side ratio of the rectangle.
    pub min_aspect: f64,
    /// … and at most this.
    pub max_aspect: f64,
    /// Contour area over rectangle area: rejects blobs that are not rectangles.
    pub min_fill: f64,
    /// A blob whose bounding box comes this close to the image border is cut by it: rejected.
    pub border_margin_px: i32,
    /// Rectangles of different thresholds belong to one group when their centres are this close,
    /// as a fraction of the short side.
    pub group_radius_fraction: f64,
    /// A group needs at least this many thresholds (one rectangle each).
    pub min_samples: usize,
    /// The slot's offset along the long axis, as a fraction of the long side, below which the
    /// polarity counts as undecided (the rectangle is then dropped).
    pub min_polarity_offset: f64,
}

impl Default for DetectorParams {
    /// T_nom = 100 with steps 10, 20, 30 (seven thresholds, 70…130): the housings render at gray
    /// 200–220 and the board at 30–45 under the study's lighting and at ≈ 105 and ≈ 18 at half
    /// the light, so at least four thresholds separate them in both, and the spread comes from the
    /// soft borders. Area from 150 px² (a connector 30 cm away
    /// at 640×480 covers ≈ 1200 px²). Aspect 2–6 around the housing's 3.85. Fill ≥ 0.8. Groups
    /// within 0.3 short sides. At least 3 samples. Polarity offset ≥ 3%.
    fn default() -> Self {
        DetectorParams {
            nominal_threshold: 100,
            threshold_steps: vec![10, 20, 30],
            min_area_px: 150.0,
            max_area_fraction: 0.5,
            min_aspect: 2.0,
            max_aspect: 6.0,
            min_fill: 0.8,
            border_margin_px: 2,
            group_radius_fraction: 0.3,
            min_samples: 3,
            min_polarity_offset: 0.03,
        }
    }
}

impl DetectorParams {
    /// The single fixed-threshold detection of the paper's ref. [3] (the Multi-Modal baseline):
    /// the same code with one threshold and one sample per connector.
    pub fn single_threshold(threshold: u8) -> Self {
        DetectorParams { nominal_threshold: threshold, threshold_steps: Vec::new(), min_samples: 1, ..Default::default() }
    }

    /// The thresholds in increasing order, clipped to 1…254, without duplicates.
    pub fn thresholds(&self) -> Vec<u8> {
        let t = self.nominal_threshold as i32;
        let mut out = vec![t];
        for &s in &self.threshold_steps {
            out.push(t - s as i32);
            out.push(t + s as i32);
        }
        let mut out: Vec<u8> = out.into_iter().map(|v| v.clamp(1, 254) as u8).collect();
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// One rectangle of one threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// The threshold T_i it was found at.
    pub threshold: u8,
    /// Corners in pixels, ordered like [`ConnectorModel::outline_m`] (polarity end = +x).
    pub corners_px: [(f64, f64); 4],
    /// Its centre (px).
    pub center_px: (f64, f64),
    /// Its long side (px).
    pub long_px: f64,
    /// Its short side (px).
    pub short_px: f64,
    /// Slot offset along the long axis, signed fraction of the long side (negative: the
    /// polarity end is the corners' +x end, as it must be after ordering).
    pub slot_offset: f64,
}

/// One detected connector: its rectangles (one per threshold, increasing) and pose samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// One rectangle per threshold, increasing.
    pub rects: Vec<Rect>,
    /// cam_from_connector for each rectangle (same order).
    pub samples: Vec<Isometry3<f64>>,
    /// The middle rectangle's centre (px).
    pub center_px: (f64, f64),
}

/// The largest image side the detector takes (px): 16384² pixels still index within `i32`.
pub const MAX_IMAGE_SIDE_PX: u32 = 16_384;

/// Why a frame could not be processed ("nothing found" is an empty result, not an error).
#[derive(Debug, thiserror::Error)]
pub enum DetectorError {
    /// An image with no pixels.
    #[error("image is empty ({width}x{height})")]
    EmptyImage {
        /// Its width (px).
        width: u32,
        /// Its height (px).
        height: u32,
    },
    /// An image wider or taller than [`MAX_IMAGE_SIDE_PX`]: OpenCV indexes pixels with 32-bit
    /// integers, and past this side the row offsets of Algorithm 1's crops would wrap.
    #[error("image is {width}x{height} px; each side must be at most {max} px")]
    TooLarge {
        /// Its width (px).
        width: u32,
        /// Its height (px).
        height: u32,
        /// The largest side accepted (px).
        max: u32,
    },
    /// A buffer whose length is not width × height.
    #[error("image buffer has {got} bytes, expected {expected} for {width}x{height}")]
    WrongSize {
        /// The buffer's length.
        got: usize,
        /// width × height.
        expected: usize,
        /// The stated width (px).
        width: u32,
        /// The stated height (px).
        height: u32,
    },
    /// A parameter out of range (which, and why).
    #[error("invalid parameter: {0}")]
    InvalidParams(String),
    /// OpenCV's own error.
    #[error("OpenCV: {0}")]
    OpenCv(String),
}

impl From<opencv::Error> for DetectorError {
    fn from(e: opencv::Error) -> Self {
        DetectorError::OpenCv(e.to_string())
    }
}

/// How rectangles become poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PoseMethod {
    /// Intersect the corner rays with the known plane of the outline, then fit the model rigidly
    /// (Kabsch). Accurate in tilt: the plane supplies it.
    Plane(Plane),
    /// Perspective-n-point on the four corners (OpenCV IPPE, for planar targets).
    Pnp,
}

/// Algorithm 1: rectangles for every threshold, grouped, converted to pose samples.
/// Images it cannot use (all black, all white, noise) give an empty result.
pub fn detect(
    image: &GrayImage,
    intrinsics: &Intrinsics,
    model: &ConnectorModel,
    method: PoseMethod,
    params: &DetectorParams,
) -> Result<Vec<Detection>, DetectorError> {
    let k = intrinsics;
    let positive = k.fx_px.is_finite() && k.fy_px.is_finite() && k.fx_px > 0.0 && k.fy_px > 0.0;
    if !(positive && k.cx_px.is_finite() && k.cy_px.is_finite()) {
        return Err(DetectorError::InvalidParams(format!(
            "intrinsics must have finite positive focal lengths and a finite principal point, got fx {} fy {} cx {} cy {}",
            k.fx_px, k.fy_px, k.cx_px, k.cy_px
        )));
    }
    let thresholds = params.thresholds();
    if params.min_samples == 0 || params.min_samples > thresholds.len() {
        return Err(DetectorError::InvalidParams(format!("min_samples {} with {} thresholds", params.min_samples, thresholds.len())));
    }
    let rects = extract::rectangles_all(image, &thresholds, params)?;
    let groups = group::group_by_xy(&rects, params);
    let mut out = Vec::new();
    for g in groups {
        let mut samples = Vec::with_capacity(g.len());
        for r in &g {
            if let Some(p) = pose::convert_to_6d(r, intrinsics, model, method)? {
                samples.push(p);
            }
        }
        if samples.len() != g.len() || samples.len() < params.min_samples {
            continue;
        }
        let n = g.len() as f64;
        let center_px = (g.iter().map(|r| r.center_px.0).sum::<f64>() / n, g.iter().map(|r| r.center_px.1).sum::<f64>() / n);
        out.push(Detection { rects: g, samples, center_px });
    }
    // Deterministic order: by image row, then column.
    out.sort_by(|a, b| a.center_px.1.total_cmp(&b.center_px.1).then(a.center_px.0.total_cmp(&b.center_px.0)));
    Ok(out)
}
