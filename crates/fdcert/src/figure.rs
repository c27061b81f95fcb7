//! Figures and CSV files for the reproductions and the CLI's `--out`: one
//! drawing rendered as SVG and as PNG.  Text in the PNG is drawn with the
//! bundled DejaVu Sans (assets/, Bitstream Vera licence), so figures render
//! the same on a machine with no fonts installed.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// A failure to write a figure or a table.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {message}")]
pub struct OutputError {
    /// The file that could not be written.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

impl OutputError {
    fn new(path: &Path, message: impl ToString) -> Self {
        OutputError { path: path.to_path_buf(), message: message.to_string() }
    }
}

/// How an axis maps values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Base-10 logarithmic (the range must be positive).
    Log,
}

/// One axis: label (with units), range and scale.
#[derive(Debug, Clone)]
pub struct Axis {
    /// The label, with units.
    pub label: String,
    /// The range shown.
    pub range: (f64, f64),
    /// Linear or log.
    pub scale: Scale,
}

/// A line: solid or dashed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line.
    Solid,
    /// A dashed line.
    Dashed,
    /// Filled dots at the points, not joined (samples at chosen steps).
    Dots,
    /// Hollow rings at the points, not joined.
    Rings,
}

/// One curve of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend entry.
    pub name: String,
    /// The points, in data coordinates.
    pub points: Vec<(f64, f64)>,
    /// Index into the palette.
    pub color: usize,
    /// Solid or dashed.
    pub stroke: Stroke,
}

/// A marked point (an optimum, a published value).
#[derive(Debug, Clone)]
pub struct Marker {
    /// The legend entry.
    pub name: String,
    /// Where it is.
    pub at: (f64, f64),
    /// Index into the palette.
    pub color: usize,
}

/// One chart.
#[derive(Debug, Clone)]
pub struct Panel {
    /// The caption.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The curves.
    pub series: Vec<Series>,
    /// The marked points.
    pub markers: Vec<Marker>,
}

/// Panels stacked vertically, written as `stem.svg` and `stem.png`.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Width and height in pixels of each panel.
    pub panel_size: (u32, u32),
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(80, 80, 80),
];

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled file is a valid TrueType font; a failure would only
        // leave the PNG without text, never stop the run.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// [lo, hi] widened to whole powers of ten, so that a log axis is labelled at
/// every decade it spans (positive, finite ends; anything else is returned as given).
///
/// [ref: support]
pub fn decade_range(lo: f64, hi: f64) -> (f64, f64) {
    if lo > 0.0 && hi > lo && hi.is_finite() {
        (10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil()))
    } else {
        (lo, hi)
    }
}

/// Tick label: plain for moderate values, powers of ten otherwise.
fn tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.0e}")
    }
}

type DrawResult<E> = Result<(), DrawingAreaErrorKind<E>>;

fn draw_in<DB, X, Y>(area: &DrawingArea<DB, Shift>, p: &Panel, x: X, y: Y) -> DrawResult<DB::ErrorType>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(60)
        .y_label_area_size(72)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(&p.x.label)
        .y_desc(&p.y.label)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for s in &p.series {
        let style = ShapeStyle::from(color(s.color)).stroke_width(2);
        let c = color(s.color);
        // The legend's sample is drawn in the series' own stroke: two short dashes for a dashed
        // one, a dot or a ring for points.
        let stroke = s.stroke;
        let legend = move |(x, y): (i32, i32)| {
            let gap = if stroke == Stroke::Dashed { 6 } else { 0 };
            let none = TRANSPARENT.stroke_width(0);
            let (line, mark) = match stroke {
                Stroke::Dots => (none, c.filled()),
                Stroke::Rings => (none, c.stroke_width(2)),
                Stroke::Solid | Stroke::Dashed => (c.stroke_width(2), none),
            };
            EmptyElement::at((0, 0))
                + PathElement::new(vec![(x, y), (x + 12 - gap / 2, y)], line)
                + PathElement::new(vec![(x + 12 + gap / 2, y), (x + 24, y)], line)
                + Circle::new((x + 12, y), 4, mark)
        };
        let points = s.points.iter().copied();
        match s.stroke {
            Stroke::Solid => chart.draw_series(LineSeries::new(points, style))?,
            Stroke::Dashed => chart.draw_series(DashedLineSeries::new(points, 8, 5, style))?,
            Stroke::Dots => chart.draw_series(points.map(|p| Circle::new(p, 4, c.filled())))?,
            Stroke::Rings => chart.draw_series(points.map(|p| Circle::new(p, 4, c.stroke_width(2))))?,
        }
        .label(&s.name)
        .legend(legend);
    }
    for m in &p.markers {
        let c = color(m.color);
        chart
            .draw_series(std::iter::once(Circle::new(m.at, 6, c.filled())))?
            .label(&m.name)
            .legend(move |(x, y)| Circle::new((x + 12, y), 5, c.filled()));
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult<DB::ErrorType> {
    let (x0, x1) = p.x.range;
    let (y0, y1) = p.y.range;
    match (p.x.scale, p.y.scale) {
        (Scale::Linear, Scale::Linear) => draw_in(area, p, x0..x1, y0..y1),
        (Scale::Linear, Scale::Log) => draw_in(area, p, x0..x1, (y0..y1).log_scale()),
        (Scale::Log, Scale::Linear) => draw_in(area, p, (x0..x1).log_scale(), y0..y1),
        (Scale::Log, Scale::Log) => draw_in(area, p, (x0..x1).log_scale(), (y0..y1).log_scale()),
    }
}

fn draw_all<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, f: &Figure) -> DrawResult<DB::ErrorType> {
    root.fill(&WHITE)?;
    let areas = root.split_evenly((f.panels.len().max(1), 1));
    for (area, p) in areas.iter().zip(&f.panels) {
        draw_panel(area, p)?;
    }
    root.present()
}

impl Figure {
    /// Writes `dir/stem.svg` and `dir/stem.png`; returns both paths.
    ///
    /// # Errors
    /// [`OutputError`] naming the file if a drawing or write fails.
    ///
    /// [ref: support]
    pub fn write(&self, dir: &Path, stem: &str) -> Result<[PathBuf; 2], OutputError> {
        register_font();
        std::fs::create_dir_all(dir).map_err(|e| OutputError::new(dir, e))?;
        let size = (self.panel_size.0, self.panel_size.1 * self.panels.len().max(1) as u32);
        let svg = dir.join(format!("{stem}.svg"));
        let png = dir.join(format!("{stem}.png"));
        replace_file(&svg, |tmp| {
            draw_all(SVGBackend::new(tmp, size).into_drawing_area(), self).map_err(|e| e.to_string())
        })?;
        replace_file(&png, |tmp| {
            draw_all(BitMapBackend::new(tmp, size).into_drawing_area(), self).map_err(|e| e.to_string())
        })?;
        Ok([svg, png])
    }
}

/// Writes a text file (a report), creating its folder, and returns its path;
/// an existing file or link of that name is replaced, never written through.
///
/// # Errors
/// [`OutputError`] naming the file.
///
/// [ref: support]
pub fn write_file(path: &Path, text: &str) -> Result<PathBuf, OutputError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| OutputError::new(dir, e))?;
    }
    replace_file(path, |tmp| std::fs::write(tmp, text).map_err(|e| e.to_string()))?;
    Ok(path.to_path_buf())
}

/// Writes `path` by `write` into a new temporary file beside it, renamed over
/// `path` once complete: an existing `path`, a symbolic link included, is
/// replaced and never written through, so nothing is written outside the
/// folder, and a failed write leaves no partial file.
///
/// # Errors
/// [`OutputError`] naming `path` (the temporary file is removed).
pub(crate) fn replace_file(path: &Path, write: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), OutputError> {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| OutputError::new(path, "not a file name"))?;
    let serial = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    // Hidden, this run's own, and with the file's extension (the PNG encoder goes by it).
    let mut tmp_name = std::ffi::OsString::from(format!(".fdcert-{}-{serial}-", std::process::id()));
    tmp_name.push(name);
    let tmp = dir.join(tmp_name);
    // create_new: the temporary name is this run's own, never an existing file or link.
    std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp).map_err(|e| OutputError::new(path, e))?;
    let written = write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(|e| e.to_string()));
    written.map_err(|message| {
        let _ = std::fs::remove_file(&tmp);
        OutputError::new(path, message)
    })
}

/// Writes a CSV table with a header row (numbers in shortest round-trip form); returns its path.
///
/// # Errors
/// [`OutputError`] naming the file.
///
/// [ref: support]
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<PathBuf, OutputError> {
    let mut text = header.join(",");
    text.push('\n');
    // Whole numbers (frame indices, counts) plainly, others in shortest round-trip form, NaN (a value
    // that does not exist, e.g. P^D before any failure is possible) as an empty cell.
    let cell = |v: f64| -> String {
        if v.is_nan() {
            String::new()
        } else if v.fract() == 0.0 && v.abs() < 1e15 {
            format!("{}", v as i64)
        } else {
            format!("{v:e}")
        }
    };
    for row in rows {
        let cells: Vec<String> = row.iter().map(|&v| cell(v)).collect();
        let _ = writeln!(text, "{}", cells.join(","));
    }
    write_file(path, &text)
}
