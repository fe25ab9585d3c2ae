//! PNG figures of the study report (plotters into an RGB buffer, encoded by the `png` crate):
//! manipulation time per condition, the fixture forces over one trial, and the gating map of
//! Fig. 5. Labels use DejaVu Sans (Debian's fonts-dejavu-core, `scripts/ensure-deps.sh`), or the
//! TrueType file named by `VFBENCH_FONT`.

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use plotters::prelude::*;

use vfbench_trial::condition::Condition;
use vfbench_trial::metrics::ForceSample;

/// A line of the forces figure: (name, colour, line width, value of a sample).
type Series = (&'static str, RGBColor, u32, fn(&ForceSample) -> f64);
/// A panel of the gating map: its title and the weight at (x, y).
pub type Panel<'a> = (String, Box<dyn Fn(f64, f64) -> f64 + 'a>);

const FONT_PATHS: [&str; 2] = ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"];

/// Registers the label font once; an error says which file was missing.
pub fn init_font() -> Result<()> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let candidates: Vec<String> = std::env::var("VFBENCH_FONT").into_iter().chain(FONT_PATHS.iter().map(|s| s.to_string())).collect();
        for path in &candidates {
            if let Ok(bytes) = std::fs::read(path) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                return plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
                    .map_err(|_| format!("{path}: not a usable font"));
            }
        }
        Err(format!("no label font found (tried {candidates:?}; install fonts-dejavu-core or set VFBENCH_FONT)"))
    })
    .clone()
    .map_err(|e| anyhow!(e))
}

fn save_png(path: &Path, rgb: &[u8], (w, h): (u32, u32)) -> Result<()> {
    vfbench_sim::image::save_png_rgb(path, w, h, rgb).with_context(|| format!("writing {}", path.display()))
}

pub(crate) fn draw<F>(path: &Path, size: (u32, u32), f: F) -> Result<()>
where
    F: FnOnce(DrawingArea<BitMapBackend, plotters::coord::Shift>) -> Result<()>,
{
    init_font()?;
    let mut buf = vec![255u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        f(root.clone())?;
        root.present().map_err(|e| anyhow!("{e}"))?;
    }
    save_png(path, &buf, size)
}

/// Each condition's colour (0xRRGGBB), in `Condition::ALL`'s order (matplotlib's tab10).
const COLOURS: [u32; Condition::ALL.len()] =
    [0x1f77b4, 0x2ca02c, 0xd62728, 0x7f7f7f, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0xbcbd22, 0x17becf, 0xffbb78, 0x98df8a];

fn condition_colour(c: Condition) -> RGBColor {
    let rgb = Condition::ALL.iter().position(|x| *x == c).map_or(0, |i| COLOURS[i]);
    RGBColor((rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8)
}

/// A box plot's numbers (Tukey): quartiles by linear interpolation between order statistics
/// (numpy's default), whiskers at the most extreme trials within 1.5 IQR of the box, the mean.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxStats {
    /// The lowest trial within 1.5 IQR below Q1.
    pub whisker_low: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// The highest trial within 1.5 IQR above Q3.
    pub whisker_high: f64,
    /// Mean.
    pub mean: f64,
}

impl BoxStats {
    /// None for no values; non-finite values are left out.
    pub fn of(values: &[f64]) -> Option<BoxStats> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let quantile = |p: f64| {
            let h = p * (v.len() - 1) as f64;
            let (i, f) = (h.floor() as usize, h - h.floor());
            v[i] + f * (v[(i + 1).min(v.len() - 1)] - v[i])
        };
        let (q1, median, q3) = (quantile(0.25), quantile(0.5), quantile(0.75));
        let iqr = q3 - q1;
        let whisker_low = v.iter().copied().find(|&x| x >= q1 - 1.5 * iqr).unwrap_or(q1);
        let whisker_high = v.iter().rev().copied().find(|&x| x <= q3 + 1.5 * iqr).unwrap_or(q3);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        Some(BoxStats { whisker_low, q1, median, q3, whisker_high, mean })
    }
}

/// Box plot of the successful trials' manipulation times per condition: box at the quartiles,
/// median line, whiskers at the most extreme trials within 1.5 IQR (Tukey), the mean as a black
/// diamond (Table I compares means), every trial as a dot beside its box.
pub fn manipulation_time_boxplot(path: &Path, groups: &[(Condition, Vec<f64>)]) -> Result<()> {
    let max = groups.iter().flat_map(|(_, v)| v.iter().copied()).fold(10.0f64, f64::max) * 1.1;
    let labels: Vec<String> = groups.iter().map(|(c, v)| format!("{} (n={})", c.name(), v.len())).collect();
    let n = groups.len().max(1) as f64;
    draw(path, (900, 580), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption("Manipulation time per condition (successful trials)", ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(60)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5f64..n - 0.5, 0f64..max)
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .y_desc("manipulation time (s)")
            .x_desc("box: quartiles and median · whiskers: furthest trials within 1.5 IQR · ◆ mean · dots: trials")
            .x_labels(groups.len())
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 {
                    labels.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 14))
            .disable_x_mesh()
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let e = |r: Result<(), _>| r.map_err(|e: DrawingAreaErrorKind<_>| anyhow!("{e}"));
        for (i, (c, v)) in groups.iter().enumerate() {
            let Some(b) = BoxStats::of(v) else { continue };
            let x = i as f64;
            let colour = condition_colour(*c);
            let style = colour.stroke_width(2);
            e(chart.draw_series(std::iter::once(Rectangle::new([(x - 0.15, b.q1), (x + 0.15, b.q3)], style))).map(|_| ()))?;
            e(chart
                .draw_series(std::iter::once(PathElement::new(vec![(x - 0.15, b.median), (x + 0.15, b.median)], colour.stroke_width(3))))
                .map(|_| ()))?;
            for (from, to) in [(b.q1, b.whisker_low), (b.q3, b.whisker_high)] {
                e(chart.draw_series(std::iter::once(PathElement::new(vec![(x, from), (x, to)], style))).map(|_| ()))?;
                e(chart.draw_series(std::iter::once(PathElement::new(vec![(x - 0.07, to), (x + 0.07, to)], style))).map(|_| ()))?;
            }
            e(chart.draw_series(v.iter().map(|&t| Circle::new((x + 0.25, t), 3, colour.mix(0.5).filled()))).map(|_| ()))?;
            e(chart
                .draw_series(std::iter::once(Polygon::new(
                    vec![(x - 0.04, b.mean), (x, b.mean + max * 0.012), (x + 0.04, b.mean), (x, b.mean - max * 0.012)],
                    BLACK.filled(),
                )))
                .map(|_| ()))?;
        }
        Ok(())
    })
}

/// The forces of one trial per condition over time (one panel each).
pub fn forces_over_trial(path: &Path, traces: &[(Condition, String, Vec<ForceSample>)]) -> Result<()> {
    let rows = traces.len().max(1);
    draw(path, (1000, 300 * rows as u32), |root| {
        let panels = root.split_evenly((rows, 1));
        for (panel, (c, title, samples)) in panels.iter().zip(traces) {
            let t_max = samples.last().map(|s| s.t_s).unwrap_or(1.0).max(1.0);
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{} — {title}", c.name()), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(55)
                .right_y_label_area_size(55)
                .build_cartesian_2d(0f64..t_max, 0f64..16.0)
                .map_err(|e| anyhow!("{e}"))?
                .set_secondary_coord(0f64..t_max, -10f64..220.0);
            chart
                .configure_mesh()
                .x_desc("time (s)")
                .y_desc("force (N, clipped at 16)")
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
            chart
                .configure_secondary_axes()
                .y_desc("plug height (mm)")
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
            // (name, colour, line width, value), drawn in this order. Width 1 for the contact
            // spikes: plotters' polygons for wide, near-vertical segments overshoot far beyond
            // the segment. Where series coincide (the hand feels the fixture; with P = 1 the
            // product is the visual fixture) each stays visible: the fused wrench a broad band
            // underneath, the visual fixture a narrower one on it, the hand's force (with the
            // operator's tremor) a thin line on top.
            let series: [Series; 5] = [
                ("fused fixture ŵ_VF (on the robot)", RGBColor(197, 176, 213), 7, |s| s.fused_n),
                ("visual fixture alone", RGBColor(44, 160, 44), 3, |s| s.visual_n.unwrap_or(f64::NAN)),
                ("trajectory fixture alone (before the product)", RGBColor(255, 127, 14), 2, |s| s.trajectory_n.unwrap_or(f64::NAN)),
                ("hand", RGBColor(31, 119, 180), 1, |s| s.hand_n),
                ("contact", RGBColor(120, 120, 120), 1, |s| s.contact_n),
            ];
            for (name, colour, width, f) in series {
                if samples.iter().all(|s| !f(s).is_finite()) {
                    continue;
                }
                // Every series clipped to the axis: plotters does not clip lines, and a far
                // out-of-range point (a contact spike felt by the hand) is drawn across the figure.
                chart
                    .draw_series(LineSeries::new(
                        samples.iter().filter(|s| f(s).is_finite()).map(|s| (s.t_s, f(s).clamp(0.0, 16.0))),
                        colour.stroke_width(width),
                    ))
                    .map_err(|e| anyhow!("{e}"))?
                    .label(name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
            }
            chart
                .draw_secondary_series(LineSeries::new(
                    samples.iter().map(|s| (s.t_s, (s.height_m * 1e3).clamp(-10.0, 220.0))),
                    BLACK.mix(0.4),
                ))
                .map_err(|e| anyhow!("{e}"))?
                .label("height")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.4)));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK.mix(0.3))
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        Ok(())
    })
}

/// Fig. 5: the raw gating weights max_m h_m over the board's xy plane (other distances zero),
/// one panel per gating length. `connectors` are (label, x, y) in metres, `extent` the half
/// size of the plotted square around `centre`.
/// A vertical viridis scale 0…1 with ticks and a label.
fn colour_bar(area: &DrawingArea<BitMapBackend, plotters::coord::Shift>, label: &str) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(45)
        .margin_bottom(45)
        .margin_right(8)
        .y_label_area_size(45)
        .build_cartesian_2d(0f64..1.0, 0f64..1.0)
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .x_labels(0)
        .y_labels(6)
        .y_desc(label)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 12))
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    let steps = 100;
    chart
        .draw_series((0..steps).map(|i| {
            let (lo, hi) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
            Rectangle::new([(0.0, lo), (1.0, hi)], ViridisRGB::get_color(0.5 * (lo + hi)).filled())
        }))
        .map_err(|e| anyhow!("{e}"))?;
    Ok(())
}

/// Gating weights over the board (Fig. 5), one panel per setting, with a shared colour bar.
pub fn gating_map(path: &Path, centre: (f64, f64), extent_m: f64, connectors: &[(char, f64, f64)], panels: &[Panel<'_>]) -> Result<()> {
    let n = panels.len().max(1) as u32;
    const BAR_PX: u32 = 110;
    draw(path, (520 * n + BAR_PX, 560), |root| {
        let (maps, bar) = root.split_horizontally(520 * n);
        colour_bar(&bar, "gating weight h_m of (8), unnormalised (max over connectors)")?;
        let areas = maps.split_evenly((1, n as usize));
        for (area, (title, h)) in areas.iter().zip(panels) {
            let (x0, x1, y0, y1) = (centre.0 - extent_m, centre.0 + extent_m, centre.1 - extent_m, centre.1 + extent_m);
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(50)
                .build_cartesian_2d((x0 - centre.0) * 1e3..(x1 - centre.0) * 1e3, (y0 - centre.1) * 1e3..(y1 - centre.1) * 1e3)
                .map_err(|e| anyhow!("{e}"))?;
            chart.configure_mesh().x_desc("x (mm)").y_desc("y (mm)").label_style(("sans-serif", 13)).draw().map_err(|e| anyhow!("{e}"))?;
            let steps = 120;
            let d = 2.0 * extent_m / steps as f64;
            let mut cells = Vec::with_capacity(steps * steps);
            for i in 0..steps {
                for j in 0..steps {
                    let (x, y) = (x0 + (i as f64 + 0.5) * d, y0 + (j as f64 + 0.5) * d);
                    let v = h(x, y).clamp(0.0, 1.0);
                    let c = ViridisRGB::get_color(v);
                    let r = [
                        ((x - 0.5 * d - centre.0) * 1e3, (y - 0.5 * d - centre.1) * 1e3),
                        ((x + 0.5 * d - centre.0) * 1e3, (y + 0.5 * d - centre.1) * 1e3),
                    ];
                    cells.push(Rectangle::new(r, c.filled()));
                }
            }
            chart.draw_series(cells).map_err(|e| anyhow!("{e}"))?;
            chart
                .draw_series(connectors.iter().map(|(l, x, y)| {
                    Text::new(
                        format!("{l}"),
                        ((x - centre.0) * 1e3 - 2.0, (y - centre.1) * 1e3 + 2.0),
                        ("sans-serif", 18).into_font().color(&WHITE),
                    )
                }))
                .map_err(|e| anyhow!("{e}"))?;
        }
        Ok(())
    })
}

/// One series of an interval panel: a name, a colour, filled or hollow markers, and per
/// category (estimate, 95 % interval low, high); NaN values are not drawn.
pub struct IntervalSeries {
    /// The legend's name.
    pub name: String,
    /// Its colour.
    pub colour: RGBColor,
    /// Filled or hollow markers.
    pub filled: bool,
    /// Per category: (estimate, interval low, interval high).
    pub points: Vec<(f64, f64, f64)>,
}

/// A panel of estimates with their intervals over categories (the x axis).
pub struct IntervalPanel {
    /// The panel's title.
    pub title: String,
    /// The y axis' label.
    pub y_desc: String,
    /// The y axis' range.
    pub y_range: (f64, f64),
    /// The x axis' categories, in order.
    pub categories: Vec<String>,
    /// The series drawn over them.
    pub series: Vec<IntervalSeries>,
    /// Where the legend goes: where the data are not.
    pub legend: SeriesLabelPosition,
}

/// Panels side by side of estimates with 95 % intervals (a dot and a bar per series and
/// category, series offset so that they do not hide each other; the legend names them).
pub fn interval_panels(path: &Path, panels: &[IntervalPanel]) -> Result<()> {
    let width = 560 * panels.len().max(1) as u32;
    draw(path, (width, 520), |root| {
        let areas = root.split_evenly((1, panels.len().max(1)));
        for (area, panel) in areas.iter().zip(panels) {
            let n = panel.categories.len().max(1) as f64;
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(70)
                .y_label_area_size(55)
                .build_cartesian_2d(-0.5f64..n - 0.5, panel.y_range.0..panel.y_range.1)
                .map_err(|e| anyhow!("{e}"))?;
            let categories = panel.categories.clone();
            chart
                .configure_mesh()
                .y_desc(panel.y_desc.as_str())
                .x_labels(categories.len())
                .x_label_formatter(&|x| {
                    let i = x.round();
                    if (x - i).abs() < 1e-6 && i >= 0.0 {
                        categories.get(i as usize).cloned().unwrap_or_default()
                    } else {
                        String::new()
                    }
                })
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 14))
                .disable_x_mesh()
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
            let k = panel.series.len().max(1) as f64;
            for (j, s) in panel.series.iter().enumerate() {
                let offset = if k > 1.0 { -0.25 + 0.5 * j as f64 / (k - 1.0) } else { 0.0 };
                let style = s.colour.stroke_width(2);
                let finite: Vec<(f64, (f64, f64, f64))> =
                    s.points.iter().enumerate().filter(|(_, p)| p.0.is_finite()).map(|(i, p)| (i as f64 + offset, *p)).collect();
                chart
                    .draw_series(
                        finite
                            .iter()
                            .filter(|(_, p)| p.1.is_finite() && p.2.is_finite())
                            .map(|(x, p)| PathElement::new(vec![(*x, p.1), (*x, p.2)], style)),
                    )
                    .map_err(|e| anyhow!("{e}"))?;
                let (colour, filled) = (s.colour, s.filled);
                chart
                    .draw_series(finite.iter().map(move |(x, p)| {
                        let st = if filled { colour.filled() } else { colour.stroke_width(2) };
                        Circle::new((*x, p.0), 5, st)
                    }))
                    .map_err(|e| anyhow!("{e}"))?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| {
                        let st = if filled { colour.filled() } else { colour.stroke_width(2) };
                        Circle::new((x, y), 5, st)
                    });
            }
            chart
                .configure_series_labels()
                .position(panel.legend.clone())
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        Ok(())
    })
}

/// A panel of measurements against a continuous x: each series' individual values as small
/// dots and a summary (e.g. the median per x) as a line with markers.
pub struct ScatterPanel {
    /// The panel's title.
    pub title: String,
    /// The x axis' label.
    pub x_desc: String,
    /// The y axis' label.
    pub y_desc: String,
    /// The x axis' range.
    pub x_range: (f64, f64),
    /// Values above the top are drawn at it (as open circles), and the y label says so.
    pub y_range: (f64, f64),
    /// The series drawn.
    pub series: Vec<ScatterSeries>,
}

/// One series of a scatter panel: its values as dots and its summary as a line.
pub struct ScatterSeries {
    /// The legend's name.
    pub name: String,
    /// Its colour.
    pub colour: RGBColor,
    /// Every value, (x, y).
    pub points: Vec<(f64, f64)>,
    /// The summary line's points, (x, y).
    pub line: Vec<(f64, f64)>,
}

/// Panels in a grid of `columns` of [`ScatterPanel`]s. Each series is offset a little along x
/// (1 % of the range per series) so that equal values do not hide each other.
pub fn scatter_panels(path: &Path, columns: usize, panels: &[ScatterPanel]) -> Result<()> {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    draw(path, (560 * columns as u32, 420 * rows as u32), |root| {
        let areas = root.split_evenly((rows, columns));
        for (area, panel) in areas.iter().zip(panels) {
            let (y0, y1) = panel.y_range;
            let mut chart = ChartBuilder::on(area)
                .caption(&panel.title, ("sans-serif", 17))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(panel.x_range.0..panel.x_range.1, y0..y1)
                .map_err(|e| anyhow!("{e}"))?;
            chart
                .configure_mesh()
                .x_desc(panel.x_desc.as_str())
                .y_desc(panel.y_desc.as_str())
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 14))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
            let k = panel.series.len().max(1) as f64;
            let dx = 0.01 * (panel.x_range.1 - panel.x_range.0);
            for (j, s) in panel.series.iter().enumerate() {
                let offset = (j as f64 - 0.5 * (k - 1.0)) * dx;
                let colour = s.colour;
                let finite = |v: &&(f64, f64)| v.0.is_finite() && v.1.is_finite();
                chart
                    .draw_series(s.points.iter().filter(finite).map(move |&(x, y)| {
                        if y > y1 {
                            Circle::new((x + offset, y1), 3, colour.stroke_width(1))
                        } else {
                            Circle::new((x + offset, y.max(y0)), 2, colour.mix(0.45).filled())
                        }
                    }))
                    .map_err(|e| anyhow!("{e}"))?;
                let line: Vec<(f64, f64)> = s.line.iter().filter(finite).map(|&(x, y)| (x + offset, y.clamp(y0, y1))).collect();
                chart
                    .draw_series(LineSeries::new(line.iter().copied(), colour.stroke_width(2)))
                    .map_err(|e| anyhow!("{e}"))?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
                chart.draw_series(line.iter().map(move |&p| Circle::new(p, 4, colour.filled()))).map_err(|e| anyhow!("{e}"))?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK.mix(0.3))
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
        }
        Ok(())
    })
}

/// A search's history: each evaluation's objective (dots, the first, the hand-set values, in
/// red) and the best so far (a line), against the evaluation's index.
pub fn search_history(path: &Path, objectives: &[f64]) -> Result<()> {
    let finite: Vec<(f64, f64)> = objectives.iter().enumerate().filter(|(_, v)| v.is_finite()).map(|(i, v)| (i as f64, *v)).collect();
    let (lo, hi) = finite.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, v)| (lo.min(*v), hi.max(*v)));
    let (lo, hi) = if lo.is_finite() { (lo - 0.05 * (hi - lo + 1.0), hi + 0.05 * (hi - lo + 1.0)) } else { (0.0, 1.0) };
    draw(path, (800, 480), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption("Search history (training population)", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5f64..objectives.len().max(1) as f64 - 0.5, lo..hi)
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .x_desc("evaluation")
            .y_desc("objective (s)")
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let blue = RGBColor(31, 119, 180);
        chart
            .draw_series(finite.iter().skip_while(|(i, _)| *i == 0.0).map(|p| Circle::new(*p, 4, blue.filled())))
            .map_err(|e| anyhow!("{e}"))?
            .label("candidate")
            .legend(move |(x, y)| Circle::new((x, y), 4, blue.filled()));
        let red = RGBColor(214, 39, 40);
        chart
            .draw_series(finite.iter().take_while(|(i, _)| *i == 0.0).map(|p| Circle::new(*p, 6, red.filled())))
            .map_err(|e| anyhow!("{e}"))?
            .label("hand-set")
            .legend(move |(x, y)| Circle::new((x, y), 6, red.filled()));
        let mut best = f64::INFINITY;
        let line: Vec<(f64, f64)> = finite
            .iter()
            .map(|(i, v)| {
                best = best.min(*v);
                (*i, best)
            })
            .collect();
        chart
            .draw_series(LineSeries::new(line, BLACK.stroke_width(2)))
            .map_err(|e| anyhow!("{e}"))?
            .label("best so far")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        Ok(())
    })
}

/// The colour of a condition in every figure.
pub fn colour_of(c: Condition) -> RGBColor {
    condition_colour(c)
}

#[cfg(test)]
mod tests {
    use super::BoxStats;

    /// Reference values by hand (numpy.percentile's linear method gives the same quartiles).
    #[test]
    fn whiskers_end_at_the_furthest_data_within_the_fences() {
        let v = [8.2, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0, 60.0];
        let b = BoxStats::of(&v).unwrap();
        assert!((b.q1 - 10.75).abs() < 1e-12 && (b.median - 12.5).abs() < 1e-12 && (b.q3 - 14.25).abs() < 1e-12);
        // Fences 5.5 and 19.5: the low whisker is the fastest trial (8.2 s), not 5.5 or 0; 60 s is an outlier.
        assert_eq!((b.whisker_low, b.whisker_high), (8.2, 15.0));
        assert!((b.mean - 17.9).abs() < 1e-12);
        assert!(BoxStats::of(&[]).is_none());
        assert_eq!(BoxStats::of(&[3.0]).map(|b| (b.whisker_low, b.median, b.whisker_high)), Some((3.0, 3.0, 3.0)));
    }
}
