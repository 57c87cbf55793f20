//! PNG plots with plotters and a bundled font (DejaVu Sans, from the `dejavu` crate), so
//! nothing needs the system's font libraries.

use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

/// Encodes an RGB buffer as PNG with the best compression and adaptive filtering.
fn save_png(path: &Path, buf: &[u8], w: u32, h: u32) -> Result<(), String> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Best);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut wr = enc.write_header().map_err(|e| e.to_string())?;
        wr.write_image_data(buf).map_err(|e| e.to_string())?;
    }
    crate::results::write_atomic(path, &bytes).map_err(|e| e.to_string())
}

/// Registers the bundled font under "sans-serif" (once per process).
pub fn init_font() {
    FONT.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .unwrap_or_else(|_| panic!("the bundled DejaVu Sans font loads"));
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// Solid line.
    Line,
    /// Dashed line (references).
    Dashed,
    /// Markers (data points).
    Points,
}

/// One series of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// Style.
    pub style: Style,
}

/// A chart: series, an optional tolerance band (x, low, high), axis labels.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x: String,
    /// y-axis label with unit.
    pub y: String,
    /// Series.
    pub series: Vec<Series>,
    /// Tolerance band around the reference.
    pub band: Vec<(f64, f64, f64)>,
    /// Label of the band.
    pub band_label: String,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * hi.abs().max(1e-300) {
        let d = if hi == 0.0 { 1.0 } else { 0.05 * hi.abs() };
        return (lo - d, hi + d);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Draws a chart to `path` (800 x 450 PNG).
pub fn line_chart(path: &Path, c: &Chart) -> Result<(), String> {
    init_font();
    let (x0, x1) = range(
        c.series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .chain(c.band.iter().map(|b| b.0)),
    );
    let (y0, y1) = range(
        c.series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .chain(c.band.iter().flat_map(|b| [b.1, b.2])),
    );
    let (w, hgt) = (800u32, 450u32);
    let mut buf = vec![0u8; (w * hgt * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, hgt)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&c.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(&c.x)
            .y_desc(&c.y)
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| e.to_string())?;
        if !c.band.is_empty() {
            let mut poly: Vec<(f64, f64)> = c.band.iter().map(|b| (b.0, b.2)).collect();
            poly.extend(c.band.iter().rev().map(|b| (b.0, b.1)));
            let grey = RGBColor(190, 190, 190).mix(0.5);
            chart
                .draw_series(std::iter::once(Polygon::new(poly, grey.filled())))
                .map_err(|e| e.to_string())?
                .label(&c.band_label)
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], grey.filled()));
        }
        for (k, s) in c.series.iter().enumerate() {
            let col = PALETTE[k % PALETTE.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .cloned()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            match s.style {
                Style::Line => {
                    chart
                        .draw_series(LineSeries::new(pts, col.stroke_width(2)))
                        .map_err(|e| e.to_string())?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                        });
                }
                Style::Dashed => {
                    chart
                        .draw_series(DashedLineSeries::new(pts, 8, 5, col.stroke_width(2)))
                        .map_err(|e| e.to_string())?
                        .label(&s.label)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(1))
                        });
                }
                Style::Points => {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, col.filled())))
                        .map_err(|e| e.to_string())?
                        .label(&s.label)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    save_png(path, &buf, w, hgt)
}

/// What colours a particle snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Colour {
    /// Phase index.
    Phase,
    /// Speed.
    Speed,
    /// Pressure.
    Pressure,
}

/// The plot area (width, height in pixels) of a domain `aspect` = height/width long: as
/// wide as `max_w` unless that makes it taller than `max_h`.
fn plot_area(aspect: f64, max_w: f64, max_h: f64) -> (f64, f64) {
    if max_w * aspect <= max_h {
        (max_w, (max_w * aspect).max(90.0))
    } else {
        (max_h / aspect, max_h)
    }
}

/// Particle positions coloured by phase, speed or pressure; equal axis scales.
pub fn particles(
    path: &Path,
    title: &str,
    xy: &[(f64, f64)],
    values: &[f64],
    colour: Colour,
) -> Result<(), String> {
    init_font();
    let (x0, x1) = range(xy.iter().map(|p| p.0));
    let (y0, y1) = range(xy.iter().map(|p| p.1));
    // Compact: 720 pixels wide, at most 1,000 tall, and a colour scale of 12 levels, so the
    // PNG stays well under 300 KB however many particles there are. One metre is as long
    // along y as along x: a tall domain gets a narrow plot centred under the caption.
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.1, 10.0);
    let (plot_w, plot_h) = plot_area(aspect, 650.0, 860.0);
    let w = 720u32;
    // Caption 30, margins 2 x 10, x labels 30: the chart's plot area is plot_w x plot_h.
    let hgt = (plot_h + 30.0 + 50.0) as u32;
    let mut buf = vec![0u8; (w * hgt * 3) as usize];
    let (lo, hi) = range(values.iter().cloned());
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, hgt)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let caption = match colour {
            Colour::Phase => format!("{title} — phase"),
            Colour::Speed => format!("{title} — |v| from {lo:.3} to {hi:.3} m/s (blue to red)"),
            Colour::Pressure => format!("{title} — p from {lo:.3} to {hi:.3} Pa (blue to red)"),
        };
        let (top, rest) = root.split_vertically(30);
        top.titled(&caption, ("sans-serif", 16))
            .map_err(|e| e.to_string())?;
        let side = ((w as f64 - plot_w - 70.0) / 2.0).max(0.0) as i32;
        let area = rest.margin(0, 0, side, side);
        let mut chart = ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(|e| e.to_string())?;
        let size = if xy.len() > 5_000 { 1 } else { 2 };
        chart
            .draw_series(xy.iter().zip(values).map(|(&p, &v)| {
                let c = match colour {
                    Colour::Phase => PALETTE[(v as usize) % PALETTE.len()],
                    _ => {
                        let f = if hi > lo {
                            ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
                        } else {
                            0.5
                        };
                        let f = (f * 11.0).round() / 11.0;
                        let HSLColor(h, s, l) = HSLColor(0.66 * (1.0 - f), 0.85, 0.45);
                        let rgb = HSLColor(h, s, l).to_backend_color().rgb;
                        RGBColor(rgb.0, rgb.1, rgb.2)
                    }
                };
                Circle::new(p, size, c.filled())
            }))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    save_png(path, &buf, w, hgt)
}

#[cfg(test)]
mod tests {
    use super::plot_area;

    #[test]
    fn the_plot_area_keeps_one_metre_as_long_along_y_as_along_x() {
        for aspect in [0.1, 0.5, 1.0, 1.3, 2.0, 4.0, 10.0] {
            let (w, h) = plot_area(aspect, 650.0, 860.0);
            assert!(w <= 650.0 && h <= 860.0, "{aspect}: {w} x {h}");
            if 650.0 * aspect >= 90.0 {
                assert!((h / w - aspect).abs() < 1e-12, "{aspect}: {w} x {h}");
            }
        }
        // A 2 m x 8 m bed fills the height and is a quarter as wide.
        assert_eq!(plot_area(4.0, 650.0, 860.0), (215.0, 860.0));
    }
}
