//! The in-hand camera's sensor model, applied to the renderer's ideal image before detection.
//!
//! The renderer draws edges one pixel sharp (no multisampling). A real camera's optics blur them
//! over a few pixels (the soft borders of the paper's Fig. 3) and its sensor adds noise. Both are
//! modelled: a Gaussian point-spread function of standard deviation `blur_sigma_px` (OpenCV's
//! 8-bit GaussianBlur, `vfbench_detector::optics`, borders replicated) and additive Gaussian noise of `noise_sigma` gray levels from a
//! seeded generator, so a frame is reproducible from its seed. Assumptions (no camera is
//! specified in the paper): σ_blur = 1.2 px, a sharp but not perfect lens at 640×480; noise
//! σ = 2 gray levels, a well-lit industrial sensor.

use rand::Rng;
use vfbench_detector::DetectorError;

/// The camera model between the render and Algorithm 1: blur, then sensor noise.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraModel {
    /// Gaussian blur's σ (px); 0 for none.
    pub blur_sigma_px: f64,
    /// Sensor noise's σ (grey levels); 0 for none.
    pub noise_sigma: f64,
}

impl Default for CameraModel {
    fn default() -> Self {
        CameraModel { blur_sigma_px: 1.2, noise_sigma: 2.0 }
    }
}

impl CameraModel {
    /// No blur, no noise.
    pub const IDEAL: CameraModel = CameraModel { blur_sigma_px: 0.0, noise_sigma: 0.0 };

    /// Applies blur and noise to a grayscale image in place (a one-off [`Sensor`]; a loop keeps
    /// one [`Sensor`] instead).
    pub fn apply(&self, gray: &mut [u8], width: usize, height: usize, rng: &mut impl Rng) -> Result<(), DetectorError> {
        Sensor::new(*self).apply(gray, width, height, rng)
    }
}

/// The camera model with what every frame needs made once: the noise table and the blur's
/// scratch image, so a frame allocates nothing once the first has set the sizes.
pub struct Sensor {
    model: CameraModel,
    blur: bool,
    /// The noise's quantile table; None without noise.
    noise: Option<Box<NoiseTable>>,
    scratch: Vec<u8>,
    /// A frame's random words, drawn in one call.
    bits: Vec<u64>,
    /// The next frame's noise per pixel, drawn ahead ([`Sensor::prepare_noise`]), when
    /// `prepared_ready`; the buffer is kept between frames.
    prepared: Vec<i16>,
    prepared_ready: bool,
}

/// round(σ Φ⁻¹((i + ½)/4096)) for i in 0..4096: a 12-bit index is always in it.
type NoiseTable = [i16; 4096];

/// The noise of five pixels from one 64-bit word: its 12-bit fields, lowest first.
#[inline(always)]
fn noise_of_word(table: &NoiseTable, word: u64) -> [i16; 5] {
    std::array::from_fn(|k| table[((word >> (12 * k)) & 0xFFF) as usize])
}

/// Calls `f` on every element of `out` (a frame's pixels, or their noise) with that pixel's
/// noise: the five pixels of each word in `words` in turn, the last word's for the rest.
#[inline(always)]
fn for_each_noise<T>(table: &NoiseTable, words: &[u64], out: &mut [T], mut f: impl FnMut(&mut T, i16)) {
    let mut chunks = out.chunks_exact_mut(5);
    let mut words = words.iter();
    for (chunk, &word) in (&mut chunks).zip(&mut words) {
        for (o, n) in chunk.iter_mut().zip(noise_of_word(table, word)) {
            f(o, n);
        }
    }
    if let Some(&word) = words.next() {
        for (o, n) in chunks.into_remainder().iter_mut().zip(noise_of_word(table, word)) {
            f(o, n);
        }
    }
}

/// A pixel plus its noise, clamped to 0…255.
#[inline(always)]
fn add_noise(p: u8, n: i16) -> u8 {
    (p as i16 + n).clamp(0, 255) as u8
}

impl Sensor {
    /// A sensor of `model`.
    pub fn new(model: CameraModel) -> Sensor {
        let blur = model.blur_sigma_px > 0.0 && model.blur_sigma_px.is_finite();
        let noisy = model.noise_sigma > 0.0 && model.noise_sigma.is_finite();
        Sensor {
            model,
            blur,
            noise: noisy.then(|| noise_table(model.noise_sigma)),
            scratch: Vec::new(),
            bits: Vec::new(),
            prepared: Vec::new(),
            prepared_ready: false,
        }
    }

    /// Its model.
    pub fn model(&self) -> &CameraModel {
        &self.model
    }

    /// Applies blur and noise to a grayscale image in place.
    ///
    /// Noise: the rounded Gaussian round(N(0, σ²)) drawn by inverse transform from a table of
    /// its 4096 quantiles, 12 random bits per pixel (five pixels per 64-bit word, the frame's
    /// words drawn with one `fill`: for ChaCha the same words as one `next_u64` per five pixels,
    /// tested). Since every
    /// pixel is an integer, round(v + n) = v + round(n): the result is exactly the rounded noisy
    /// value, with the tails cut at the 1/8192 quantile (±3.4σ).
    pub fn apply(&mut self, gray: &mut [u8], width: usize, height: usize, rng: &mut impl Rng) -> Result<(), DetectorError> {
        if gray.len() != width * height || width == 0 || height == 0 {
            return Err(DetectorError::WrongSize { got: gray.len(), expected: width * height, width: width as u32, height: height as u32 });
        }
        if self.blur {
            vfbench_detector::optics::gaussian_blur(gray, width as u32, height as u32, self.model.blur_sigma_px, &mut self.scratch)?;
        }
        let Some(table) = self.noise.as_deref() else { return Ok(()) };
        if !self.prepared_ready {
            draw_words(&mut self.bits, gray.len(), rng);
            for_each_noise(table, &self.bits, gray, |p, n| *p = add_noise(*p, n));
        } else {
            if self.prepared.len() != gray.len() {
                return Err(DetectorError::WrongSize {
                    got: gray.len(),
                    expected: self.prepared.len(),
                    width: width as u32,
                    height: height as u32,
                });
            }
            for (p, &n) in gray.iter_mut().zip(&self.prepared) {
                *p = add_noise(*p, n);
            }
            self.prepared_ready = false;
        }
        Ok(())
    }

    /// Draws the noise of the next frame, of `pixels` pixels, now: the words and values
    /// [`Sensor::apply`] would draw then, in the same order, so that the next `apply` only adds
    /// them (tested). The detection thread does it while it waits for its next frame. That
    /// frame must have `pixels` pixels (else `apply` refuses it); no-op without noise.
    pub fn prepare_noise(&mut self, pixels: usize, rng: &mut impl Rng) {
        if self.prepared_ready || pixels == 0 {
            return;
        }
        let Some(table) = self.noise.as_deref() else { return };
        draw_words(&mut self.bits, pixels, rng);
        // Every value is written below: the buffer is only resized, once per frame size.
        self.prepared.resize(pixels, 0);
        for_each_noise(table, &self.bits, &mut self.prepared, |out, n| *out = n);
        self.prepared_ready = true;
    }
}

/// One frame's random words: 12 bits per pixel, five pixels per word.
fn draw_words(bits: &mut Vec<u64>, pixels: usize, rng: &mut impl Rng) {
    bits.resize(pixels.div_ceil(5), 0);
    rng.fill(bits.as_mut_slice());
}

/// The quantile table of round(N(0, σ²)), tails clamped to ±255.
fn noise_table(sigma: f64) -> Box<NoiseTable> {
    Box::new(std::array::from_fn(|i| (sigma * inverse_normal_cdf((i as f64 + 0.5) / 4096.0)).round().clamp(-255.0, 255.0) as i16))
}

/// Φ⁻¹(p) for p in (0, 1): P. J. Acklam's rational approximation (relative error < 1.2e-9),
/// with its lower/central/upper regions split at p = 0.02425.
pub fn inverse_normal_cdf(p: f64) -> f64 {
    const A: [f64; 6] =
        [-3.969683028665376e1, 2.209460984245205e2, -2.759285104469687e2, 1.383_577_518_672_69e2, -3.066479806614716e1, 2.506628277459239];
    const B: [f64; 5] = [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] =
        [-7.784894002430293e-3, -3.223964580411365e-1, -2.400758277161838, -2.549732539343734, 4.374664141464968, 2.938163982698783];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    const P_LOW: f64 = 0.02425;
    if !(p > 0.0 && p < 1.0) {
        return if p <= 0.0 { f64::NEG_INFINITY } else { f64::INFINITY };
    }
    let tail = |q: f64| {
        let q = (-2.0 * q.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5]) / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < P_LOW {
        tail(p)
    } else if p > 1.0 - P_LOW {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn blur(gray: &mut [u8], w: usize, h: usize, sigma: f64) {
        vfbench_detector::optics::gaussian_blur(gray, w as u32, h as u32, sigma, &mut Vec::new()).unwrap();
    }

    #[test]
    fn blur_keeps_a_flat_image_and_spreads_an_edge() {
        let (w, h) = (64, 48);
        let mut flat = vec![137u8; w * h];
        blur(&mut flat, w, h, 1.2);
        assert!(flat.iter().all(|&v| v == 137));
        let mut edge: Vec<u8> = (0..w * h).map(|i| if i % w < 32 { 20 } else { 220 }).collect();
        blur(&mut edge, w, h, 1.2);
        let row = &edge[10 * w..11 * w];
        assert!(row[31] > 20 && row[31] < 120 && row[32] > 120 && row[32] < 220, "{:?}", &row[28..36]);
        assert_eq!((row[0], row[63]), (20, 220));
    }

    /// A sensor kept across frames of other content and size gives what a fresh one gives.
    #[test]
    fn a_reused_sensor_gives_what_a_fresh_one_gives() {
        use rand::SeedableRng;
        let model = CameraModel::default();
        let mut kept = Sensor::new(model);
        for (k, (w, h)) in [(64usize, 48usize), (37, 29), (64, 48)].into_iter().enumerate() {
            let img: Vec<u8> = (0..w * h).map(|i| ((i * 31 + k * 97) % 256) as u8).collect();
            let (mut a, mut b) = (img.clone(), img);
            kept.apply(&mut a, w, h, &mut rand_chacha::ChaCha8Rng::seed_from_u64(k as u64)).unwrap();
            model.apply(&mut b, w, h, &mut rand_chacha::ChaCha8Rng::seed_from_u64(k as u64)).unwrap();
            assert_eq!(a, b, "frame {k}");
        }
    }

    /// The frame's words drawn at once are the words of one `next_u64` per five pixels (the
    /// noise as it was first written), and leave the generator where those draws leave it, for
    /// frame sizes that are and are not multiples of five.
    #[test]
    fn noise_drawn_at_once_is_the_noise_drawn_per_five_pixels() {
        use rand::{RngCore, SeedableRng};
        let model = CameraModel { blur_sigma_px: 0.0, noise_sigma: 2.0 };
        let table = noise_table(model.noise_sigma);
        let mut sensor = Sensor::new(model);
        let mut fast_rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut slow_rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for (w, h) in [(640usize, 480usize), (37, 29), (3, 1), (320, 240)] {
            let img: Vec<u8> = (0..w * h).map(|i| ((i * 7919) % 256) as u8).collect();
            let mut fast = img.clone();
            sensor.apply(&mut fast, w, h, &mut fast_rng).unwrap();
            let mut slow = img;
            for chunk in slow.chunks_mut(5) {
                let mut bits = slow_rng.next_u64();
                for p in chunk.iter_mut() {
                    *p = (*p as i16 + table[(bits & 0xFFF) as usize]).clamp(0, 255) as u8;
                    bits >>= 12;
                }
            }
            assert_eq!(fast, slow, "{w}x{h}");
            assert_eq!(fast_rng.next_u32(), slow_rng.next_u32(), "the generators part after {w}x{h}");
        }
    }

    /// Noise drawn ahead of each frame (the detection thread's order: prepare, then apply) is
    /// the noise drawn at apply, frame after frame, with the blur on and off; a frame of another
    /// size than the one prepared for is refused.
    #[test]
    fn noise_drawn_ahead_is_the_noise_drawn_at_apply() {
        use rand::{RngCore, SeedableRng};
        for model in [CameraModel::default(), CameraModel { blur_sigma_px: 0.0, noise_sigma: 3.5 }] {
            let (mut at_apply, mut ahead) = (Sensor::new(model), Sensor::new(model));
            let mut rng_at_apply = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let mut rng_ahead = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            let (w, h) = (83usize, 61usize);
            for k in 0..4 {
                let img: Vec<u8> = (0..w * h).map(|i| ((i * 131 + k * 17) % 256) as u8).collect();
                let (mut a, mut b) = (img.clone(), img);
                at_apply.apply(&mut a, w, h, &mut rng_at_apply).unwrap();
                ahead.prepare_noise(w * h, &mut rng_ahead);
                // A second call before the frame changes nothing.
                ahead.prepare_noise(w * h, &mut rng_ahead);
                ahead.apply(&mut b, w, h, &mut rng_ahead).unwrap();
                assert_eq!(a, b, "{model:?}, frame {k}");
            }
            assert_eq!(rng_at_apply.next_u64(), rng_ahead.next_u64(), "the generators part");
            ahead.prepare_noise(w * h, &mut rng_ahead);
            let mut other = vec![0u8; 10 * 10];
            assert!(matches!(ahead.apply(&mut other, 10, 10, &mut rng_ahead), Err(DetectorError::WrongSize { .. })));
        }
    }

    /// Reference: a direct 2-D convolution in f64 with the sampled Gaussian of radius ⌈3σ⌉,
    /// normalised (computed here, not by OpenCV).
    #[test]
    fn blur_matches_a_floating_point_convolution() {
        let (w, h) = (37, 29);
        let img: Vec<u8> = (0..w * h).map(|i| ((i * 7919) % 251) as u8).collect();
        let mut fast = img.clone();
        blur(&mut fast, w, h, 1.2);
        let sigma = 1.2f64;
        let r = (3.0 * sigma).ceil() as i64;
        let raw: Vec<f64> = (-r..=r).map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp()).collect();
        let total: f64 = raw.iter().sum();
        let k: Vec<f64> = raw.iter().map(|v| v / total).collect();
        let r = k.len() as i64 / 2;
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                let mut acc = 0.0;
                for (j, ky) in k.iter().enumerate() {
                    for (i, kx) in k.iter().enumerate() {
                        let yy = (y + j as i64 - r).clamp(0, h as i64 - 1) as usize;
                        let xx = (x + i as i64 - r).clamp(0, w as i64 - 1) as usize;
                        acc += ky * kx * img[yy * w + xx] as f64;
                    }
                }
                let got = fast[y as usize * w + x as usize] as f64;
                assert!((got - acc).abs() <= 1.0, "({x}, {y}): {got} vs {acc}");
            }
        }
    }

    /// Reference quantiles of the standard normal (any statistical table, e.g. scipy.stats.norm.ppf).
    #[test]
    fn inverse_normal_cdf_matches_tables() {
        for (p, z) in
            [(0.5, 0.0), (0.975, 1.959963984540054), (0.8413447460685429, 1.0), (0.001, -3.090232306167813), (0.02, -2.053748910631823)]
        {
            assert!((inverse_normal_cdf(p) - z).abs() < 1e-8, "{p}: {} vs {z}", inverse_normal_cdf(p));
        }
        assert_eq!(inverse_normal_cdf(0.0), f64::NEG_INFINITY);
        assert_eq!(inverse_normal_cdf(1.0), f64::INFINITY);
    }

    /// The noise is zero-mean with the variance of a rounded Gaussian (σ² + 1/12, Sheppard),
    /// and the same seed gives the same image.
    #[test]
    fn noise_has_the_modelled_statistics_and_is_seeded() {
        use rand::SeedableRng;
        let model = CameraModel { blur_sigma_px: 0.0, noise_sigma: 2.0 };
        let (w, h) = (640, 480);
        let mut a = vec![128u8; w * h];
        model.apply(&mut a, w, h, &mut rand_chacha::ChaCha8Rng::seed_from_u64(7)).unwrap();
        let n = a.len() as f64;
        let mean = a.iter().map(|&v| v as f64 - 128.0).sum::<f64>() / n;
        let var = a.iter().map(|&v| (v as f64 - 128.0 - mean).powi(2)).sum::<f64>() / n;
        assert!(mean.abs() < 0.02, "mean {mean}");
        assert!((var - (4.0 + 1.0 / 12.0)).abs() < 0.05, "variance {var}");
        let mut b = vec![128u8; w * h];
        model.apply(&mut b, w, h, &mut rand_chacha::ChaCha8Rng::seed_from_u64(7)).unwrap();
        assert_eq!(a, b);
    }
}
