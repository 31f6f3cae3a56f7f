//! Figures as PNG: learning curves with a band and reference lines.

use crate::io::atomic::write_png;
use crate::{Error, Result};
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

/// DejaVu Sans (see `assets/DejaVuSans-LICENSE.txt`), embedded so figures have text on any machine.
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("the embedded font is a valid TrueType file"));
    });
}

/// One curve: `(x, mean, half-width of the band)` points.
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64, f64)>,
}

/// A horizontal reference line (expert, random...).
pub struct Reference {
    pub label: String,
    pub value: f64,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(127, 127, 127),
];

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Draws an 800x500 figure with `draw` and writes it to `path` as PNG, atomically.
fn draw_png(
    path: &Path,
    draw: impl FnOnce(&Area<'_>) -> std::result::Result<(), String>,
) -> Result<()> {
    register_font();
    let (width, height) = (800u32, 500u32);
    let mut buffer = vec![0u8; (width * height * 3) as usize];
    let fail =
        |e: &dyn std::fmt::Display| Error::data(path, format!("cannot draw the figure: {e}"));
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(&e))?;
        draw(&root).map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))?;
    }
    let image =
        image::RgbImage::from_raw(width, height, buffer).expect("buffer matches the figure size");
    write_png(path, &image)
}

/// Draws curves (mean with a shaded band) and reference lines into a PNG at `path`.
pub fn learning_curves(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    references: &[Reference],
) -> Result<()> {
    draw_png(path, |root| {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        let xs = curves.iter().flat_map(|c| c.points.iter().map(|p| p.0));
        let (x_min, x_max) = bounds(xs);
        let ys = curves
            .iter()
            .flat_map(|c| c.points.iter().flat_map(|p| [p.1 - p.2, p.1 + p.2]))
            .chain(references.iter().map(|r| r.value));
        let (y_min, y_max) = bounds(ys);
        let pad = ((y_max - y_min) * 0.05).max(1e-6);
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x_min..x_max.max(x_min + 1e-9), (y_min - pad)..(y_max + pad))
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|x| e(&x))?;
        for (i, curve) in curves.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let band: Vec<(f64, f64)> = curve
                .points
                .iter()
                .map(|p| (p.0, p.1 + p.2))
                .chain(curve.points.iter().rev().map(|p| (p.0, p.1 - p.2)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(band, color.mix(0.2).filled())))
                .map_err(|x| e(&x))?;
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().map(|p| (p.0, p.1)),
                    color.stroke_width(2),
                ))
                .map_err(|x| e(&x))?
                .label(curve.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        for (i, reference) in references.iter().enumerate() {
            let color = PALETTE[(curves.len() + i) % PALETTE.len()];
            let line = vec![(x_min, reference.value), (x_max, reference.value)];
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(1)))
                .map_err(|x| e(&x))?
                .label(reference.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(1))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(|x| e(&x))
    })
}

/// A bar chart of `values` (e.g. the share of transitions per latent action).
pub fn bars(path: &Path, title: &str, x_label: &str, y_label: &str, values: &[f64]) -> Result<()> {
    draw_png(path, |root| {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        let top = values.iter().copied().fold(0.0, f64::max).max(1e-9) * 1.1;
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((0..values.len()).into_segmented(), 0.0..top)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|x| e(&x))?;
        chart
            .draw_series(values.iter().enumerate().map(|(i, &v)| {
                Rectangle::new(
                    [
                        (SegmentValue::Exact(i), 0.0),
                        (SegmentValue::Exact(i + 1), v),
                    ],
                    PALETTE[0].filled(),
                )
            }))
            .map_err(|x| e(&x))?;
        Ok(())
    })
}

/// Finite min and max of `values` (0..1 when there are none).
fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_a_png_with_curves_and_references() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("curve.png");
        let curve = Curve {
            label: "dqn".into(),
            points: (0..10)
                .map(|i| (i as f64 * 100.0, i as f64 * 10.0, 5.0))
                .collect(),
        };
        let reference = Reference {
            label: "expert".into(),
            value: 80.0,
        };
        learning_curves(&path, "test", "env steps", "return", &[curve], &[reference]).unwrap();
        let image = image::open(&path).unwrap().to_rgb8();
        assert_eq!(image.dimensions(), (800, 500));
        let blue = image.pixels().filter(|p| p.0 == [31, 119, 180]).count();
        assert!(blue > 100, "the curve's colour covers {blue} pixels");

        let path = dir.path().join("bars.png");
        bars(&path, "usage", "latent", "share", &[0.2, 0.8]).unwrap();
        let image = image::open(&path).unwrap().to_rgb8();
        let blue = image.pixels().filter(|p| p.0 == [31, 119, 180]).count();
        assert!(blue > 10_000, "the bars cover {blue} pixels");
    }
}
