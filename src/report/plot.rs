//! PNG figures for the report: line plots and phase portraits with plotters' bitmap
//! backend. The font is DejaVu Sans compiled into the binary, so figures render the same on
//! a machine without system fonts.

use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
        // The bytes are a valid TTF shipped in the repository; registering cannot fail.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// A solid line.
    Line,
    /// A thin line, for a ghost or reference beside a solid one.
    Thin,
    /// Separate dots.
    Dots,
    /// Large markers (switching points, halts).
    Markers,
}

/// One curve of a figure.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points (x, y) in the plot's units.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Line or points.
    pub style: Style,
}

impl Series {
    /// A series from parallel x and y values.
    pub fn new(label: &str, x: &[f64], y: &[f64], color: RGBColor, style: Style) -> Self {
        Self {
            label: label.to_string(),
            points: x.iter().copied().zip(y.iter().copied()).collect(),
            color,
            style,
        }
    }
}

/// One panel: axes, labels and curves.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Label of the horizontal axis, with units.
    pub x_label: String,
    /// Label of the vertical axis, with units.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Horizontal reference lines (value, label), e.g. the web plane z = 0.
    pub reference_lines: Vec<(f64, String)>,
    /// Same scale on both axes (paths in space).
    pub equal_aspect: bool,
    /// Logarithmic vertical axis (errors).
    pub log_y: bool,
}

/// Colours used throughout the report: ODE, engine, references.
pub const ODE: RGBColor = RGBColor(31, 119, 180);
/// The engine's colour.
pub const ENGINE: RGBColor = RGBColor(214, 39, 40);
/// References and formulas.
pub const REFERENCE: RGBColor = RGBColor(90, 90, 90);
/// Further series.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
];

/// Tick labels: plain numbers, or powers of ten on a logarithmic axis.
fn tick(value: f64, log: bool) -> String {
    if log {
        format!("{value:.0e}")
    } else if value != 0.0 && (value.abs() >= 1e4 || value.abs() < 1e-3) {
        format!("{value:.1e}")
    } else {
        let text = format!("{value:.3}");
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn bounds(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &panel.series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() && (!panel.log_y || y > 0.0) {
                xs = (xs.0.min(x), xs.1.max(x));
                ys = (ys.0.min(y), ys.1.max(y));
            }
        }
    }
    for (y, _) in &panel.reference_lines {
        ys = (ys.0.min(*y), ys.1.max(*y));
    }
    if !xs.0.is_finite() {
        xs = (0.0, 1.0);
        ys = (0.0, 1.0);
    }
    let pad = |(lo, hi): (f64, f64)| {
        let span = if hi > lo {
            hi - lo
        } else {
            lo.abs().max(1e-12)
        };
        (lo - 0.05 * span, hi + 0.05 * span)
    };
    let (mut xr, mut yr) = (pad(xs), pad(ys));
    if panel.log_y {
        yr = (ys.0.max(1e-300) / 2.0, ys.1 * 2.0);
    }
    if panel.equal_aspect {
        let (cx, cy) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
        let half = 0.5 * (xr.1 - xr.0).max(yr.1 - yr.0);
        xr = (cx - half, cx + half);
        yr = (cy - half, cy + half);
    }
    (xr, yr)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let ((x0, x1), (y0, y1)) = bounds(panel);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(38)
        .y_label_area_size(64);
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    macro_rules! body {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(panel.x_label.as_str())
                .x_label_formatter(&|v| tick(*v, false))
                .y_label_formatter(&|v| tick(*v, panel.log_y))
                .y_desc(panel.y_label.as_str())
                .label_style(("sans-serif", 13))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(err)?;
            for (y, label) in &panel.reference_lines {
                chart
                    .draw_series(LineSeries::new(
                        vec![(x0, *y), (x1, *y)],
                        REFERENCE.stroke_width(1),
                    ))
                    .map_err(err)?
                    .label(label.as_str())
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], REFERENCE));
            }
            for s in &panel.series {
                let pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite() && (!panel.log_y || *y > 0.0))
                    .collect();
                let color = s.color;
                let anno = match s.style {
                    Style::Line => chart
                        .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                        .map_err(err)?,
                    Style::Thin => chart
                        .draw_series(LineSeries::new(pts, color.mix(0.7).stroke_width(1)))
                        .map_err(err)?,
                    Style::Dots => chart
                        .draw_series(pts.into_iter().map(|p| Circle::new(p, 2, color.filled())))
                        .map_err(err)?,
                    Style::Markers => chart
                        .draw_series(
                            pts.into_iter()
                                .map(|p| Cross::new(p, 6, color.stroke_width(2))),
                        )
                        .map_err(err)?,
                };
                if !s.label.is_empty() {
                    anno.label(s.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
                }
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font(("sans-serif", 13))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }};
    }
    if panel.log_y {
        body!(
            builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(err)?
        );
    } else {
        body!(builder.build_cartesian_2d(x0..x1, y0..y1).map_err(err)?);
    }
    Ok(())
}

/// Render `panels` in a grid of `columns` to a PNG at `path`, each panel `size` pixels.
pub fn render(
    path: &Path,
    panels: &[Panel],
    columns: usize,
    size: (u32, u32),
) -> Result<(), String> {
    register_font();
    let rows = panels.len().div_ceil(columns.max(1)) as u32;
    let width = size.0 * columns.min(panels.len()).max(1) as u32;
    let root = BitMapBackend::new(path, (width, size.1 * rows)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((rows as usize, columns.min(panels.len()).max(1)));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    root.present()
        .map_err(|e| format!("{}: {e}", path.display()))
}
