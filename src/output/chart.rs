//! Line and bar charts as SVG or PNG, drawn with plotters and the bundled DejaVu Sans (no system
//! font is needed): a chart is one or more panels stacked vertically, sharing a title.
//!
//! A chart describes what to draw ([`Chart`], [`Panel`], [`Series`], [`Marker`]); [`render`]
//! draws it. Series of up to [`LEGEND_LIMIT`] cases get a colour each and a legend; more get
//! a shade of one colour scale by a continuous parameter and a colour bar, so that 50 cases stay
//! legible. Long series are thinned to the minimum and maximum of each of [`MAX_POINTS`]
//! buckets, which keeps every peak.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::OnceLock;

/// Most series that get a legend entry each.
pub const LEGEND_LIMIT: usize = 12;
/// Largest number of points drawn per series (min and max of half as many buckets).
pub const MAX_POINTS: usize = 4000;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub panels: Vec<Panel>,
    /// Width and height [px] of the whole chart.
    pub size: (u32, u32),
    /// The parameter whose value shades the series ([`Colour::Shade`]): its name and range.
    pub colour_bar: Option<(String, f64, f64)>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
    pub markers: Vec<Marker>,
    /// Horizontal bars (label, value), drawn top to bottom in this order, instead of series.
    pub bars: Vec<(String, f64)>,
    /// Said in the panel when it has nothing to draw (or beside what it draws).
    pub note: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub colour: Colour,
    /// Points (a marker each) instead of a line.
    pub dots: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Colour {
    /// The i-th colour of the categorical palette.
    Cycle(usize),
    /// A place in [0, 1] on the colour scale of the chart's colour bar.
    Shade(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Marker {
    /// A thin vertical line at x (rail seats, harmonics), labelled if the label is not empty.
    Vertical { x: f64, label: String },
    /// A shaded band from x to x (the solid section of a 3D track).
    Span { from: f64, to: f64, label: String },
}

/// The Tableau 10 palette.
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

/// Viridis at five stops, interpolated linearly.
const VIRIDIS: [(f64, f64, f64); 5] =
    [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];

fn rgb(c: Colour) -> RGBColor {
    match c {
        Colour::Cycle(i) => {
            let (r, g, b) = PALETTE[i % PALETTE.len()];
            RGBColor(r, g, b)
        }
        Colour::Shade(t) => {
            let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 } * (VIRIDIS.len() - 1) as f64;
            let i = (t.floor() as usize).min(VIRIDIS.len() - 2);
            let f = t - i as f64;
            let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
            let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
            RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
        }
    }
}

/// The bundled font, registered with plotters once before the first chart is laid out.
fn font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(
                "sans-serif",
                FontStyle::Normal,
                include_bytes!("../../assets/fonts/DejaVuSans.ttf"),
            )
            .map_err(|_| "the bundled font DejaVuSans.ttf cannot be read".to_string())
        })
        .clone()
}

/// A tick label: at most four significant digits, plain between 1e-3 and 1e5, else scientific.
pub fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        let s = format!("{v:.2e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
        format!("{m}e{e}")
    }
}

/// The points of a series thinned to the minimum and maximum of each bucket.
pub fn thin(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    if points.len() <= max_points {
        return points.to_vec();
    }
    let buckets = (max_points / 2).max(1);
    let per = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(per) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

/// Draws a chart: the SVG text's bytes, or a PNG file's.
pub fn render(chart: &Chart, format: Format) -> Result<Vec<u8>, String> {
    font()?;
    let (w, h) = chart.size;
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                draw(&root, chart)?;
                root.present().map_err(|e| e.to_string())?;
            }
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut pixels = vec![0u8; (w * h * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
                draw(&root, chart)?;
                root.present().map_err(|e| e.to_string())?;
            }
            let mut png = Vec::new();
            use image::ImageEncoder;
            image::codecs::png::PngEncoder::new(&mut png)
                .write_image(&pixels, w, h, image::ColorType::Rgb8)
                .map_err(|e| e.to_string())?;
            Ok(png)
        }
    }
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, chart: &Chart) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let title_height = 40;
    let (top, body) = root.split_vertically(title_height);
    top.draw(&Text::new(chart.title.clone(), (12, 10), ("sans-serif", 20).into_font())).map_err(err)?;
    if let Some((name, lo, hi)) = &chart.colour_bar {
        let (w, _) = top.dim_in_pixel();
        let (x0, bar) = (w as i32 - 330, 160);
        for i in 0..bar {
            let c = rgb(Colour::Shade(i as f64 / (bar - 1) as f64));
            top.draw(&Rectangle::new([(x0 + i, 8), (x0 + i + 1, 20)], c.filled())).map_err(err)?;
        }
        let small = ("sans-serif", 12).into_font();
        top.draw(&Text::new(tick(*lo), (x0 - 4 - 7 * tick(*lo).len() as i32, 8), small.clone())).map_err(err)?;
        top.draw(&Text::new(tick(*hi), (x0 + bar + 4, 8), small.clone())).map_err(err)?;
        top.draw(&Text::new(name.clone(), (x0, 23), small)).map_err(err)?;
    }
    let areas = body.split_evenly((chart.panels.len().max(1), 1));
    for (panel, area) in chart.panels.iter().zip(&areas) {
        if panel.bars.is_empty() {
            draw_lines(area, panel)?;
        } else {
            draw_bars(area, panel)?;
        }
    }
    Ok(())
}

/// x and y ranges of a panel's series and markers (y over the positive values on a log axis),
/// widened a little; (0, 1) where there is nothing.
fn ranges(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for s in &panel.series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() && (!panel.log_y || y > 0.0) && (!panel.log_x || x > 0.0) {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
    }
    if !x0.is_finite() {
        return ((0.0, 1.0), if panel.log_y { (0.1, 1.0) } else { (0.0, 1.0) });
    }
    if x1 == x0 {
        (x0, x1) = if panel.log_x {
            (x0 / 2.0, x1 * 2.0)
        } else {
            (x0 - 0.5 * x0.abs().max(1.0), x1 + 0.5 * x1.abs().max(1.0))
        };
    }
    if panel.log_y {
        let (l0, l1) = (y0.log10(), y1.log10());
        let pad = ((l1 - l0) * 0.05).max(0.05);
        ((x0, x1), (10f64.powf(l0 - pad), 10f64.powf(l1 + pad)))
    } else {
        let span = if y1 > y0 { y1 - y0 } else { y0.abs().max(1.0) };
        ((x0, x1), (y0 - 0.05 * span, y1 + 0.05 * span))
    }
}

fn draw_lines<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<(), String> {
    let ((x0, x1), (y0, y1)) = ranges(panel);
    macro_rules! with_axes {
        ($x:expr, $y:expr) => {{
            let mut c = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d($x, $y)
                .map_err(|e| e.to_string())?;
            c.configure_mesh()
                .x_desc(panel.x_label.as_str())
                .y_desc(panel.y_label.as_str())
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|e| e.to_string())?;
            series(&mut c, panel, (y0, y1))
        }};
    }
    match (panel.log_x, panel.log_y) {
        (false, false) => with_axes!(x0..x1, y0..y1),
        (false, true) => with_axes!(x0..x1, (y0..y1).log_scale()),
        (true, false) => with_axes!((x0..x1).log_scale(), y0..y1),
        (true, true) => with_axes!((x0..x1).log_scale(), (y0..y1).log_scale()),
    }
}

fn series<'a, DB, X, Y>(
    c: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    panel: &Panel,
    (y0, y1): (f64, f64),
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    for m in &panel.markers {
        match m {
            Marker::Span { from, to, .. } => {
                c.draw_series(std::iter::once(Rectangle::new(
                    [(*from, y0), (*to, y1)],
                    RGBColor(255, 200, 120).mix(0.25).filled(),
                )))
                .map_err(err)?;
            }
            Marker::Vertical { x, .. } => {
                c.draw_series(std::iter::once(PathElement::new(vec![(*x, y0), (*x, y1)], BLACK.mix(0.15))))
                    .map_err(err)?;
            }
        }
    }
    let labelled = panel.series.iter().filter(|s| !s.label.is_empty()).count();
    let legend = labelled > 0 && labelled <= LEGEND_LIMIT;
    for s in &panel.series {
        let colour = rgb(s.colour);
        let points: Vec<(f64, f64)> = thin(&s.points, MAX_POINTS)
            .into_iter()
            .filter(|&(x, y)| x.is_finite() && y.is_finite() && y >= y0 && y <= y1)
            .collect();
        let drawn = if s.dots {
            c.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled()))).map_err(err)?
        } else {
            c.draw_series(LineSeries::new(points, colour.stroke_width(if legend { 2 } else { 1 }))).map_err(err)?
        };
        if legend && !s.label.is_empty() {
            drawn
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
    }
    // Marker labels along the top of the panel, skipping those that would overlap.
    let mut last_px: Option<i32> = None;
    for m in &panel.markers {
        let (x, label) = match m {
            Marker::Vertical { x, label } => (*x, label),
            Marker::Span { from, to, label } => (0.5 * (from + to), label),
        };
        if label.is_empty() {
            continue;
        }
        let (px, _) = c.backend_coord(&(x, y1));
        if last_px.is_some_and(|last| px - last < 8 * label.len() as i32) {
            continue;
        }
        last_px = Some(px);
        c.plotting_area()
            .draw(&Text::new(label.clone(), (x, y1), ("sans-serif", 11).into_font().color(&BLACK.mix(0.6))))
            .map_err(err)?;
    }
    if legend {
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(err)?;
    }
    if let Some(note) = &panel.note {
        let area = c.plotting_area();
        let (w, h) = area.dim_in_pixel();
        let text = if panel.series.is_empty() { format!("no data: {note}") } else { note.clone() };
        let y = if panel.series.is_empty() { h as i32 / 2 } else { h as i32 - 18 };
        area.strip_coord_spec()
            .draw(&Text::new(text, (10.min(w as i32), y), ("sans-serif", 14).into_font().color(&RED.mix(0.8))))
            .map_err(err)?;
    }
    Ok(())
}

fn draw_bars<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<(), String> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let n = panel.bars.len();
    let hi = panel.bars.iter().map(|b| b.1).filter(|v| v.is_finite()).fold(0.0, f64::max);
    let lo = panel.bars.iter().map(|b| b.1).filter(|v| v.is_finite()).fold(0.0, f64::min);
    let (lo, hi) = if hi > lo { (lo, hi * 1.05) } else { (0.0, 1.0) };
    let longest = panel.bars.iter().map(|b| b.0.chars().count()).max().unwrap_or(4) as u32;
    // Bar i (from the top) is centred on y = n - 1 - i; its label is drawn left of the axis.
    let mut c = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size((7 * longest + 16).min(320))
        .build_cartesian_2d(lo..hi, -0.5..n.max(1) as f64 - 0.5)
        .map_err(|e| e.to_string())?;
    c.configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_label_formatter(&|_| String::new())
        .x_label_formatter(&|v| tick(*v))
        .disable_y_mesh()
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| e.to_string())?;
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    c.draw_series(panel.bars.iter().enumerate().filter(|(_, b)| b.1.is_finite()).map(|(i, b)| {
        let y = (n - 1 - i) as f64;
        Rectangle::new([(0.0, y - 0.35), (b.1, y + 0.35)], rgb(Colour::Cycle(0)).filled())
    }))
    .map_err(err)?;
    let (bx, by) = area.get_base_pixel();
    let font = ("sans-serif", 12).into_font();
    for (i, (label, value)) in panel.bars.iter().enumerate() {
        let (px, py) = c.backend_coord(&(lo, (n - 1 - i) as f64));
        let text = if value.is_finite() { label.clone() } else { format!("{label} (none)") };
        let style = font.clone().into_text_style(area).pos(Pos::new(HPos::Right, VPos::Center));
        area.draw(&Text::new(text, (px - bx - 6, py - by), style)).map_err(err)?;
    }
    if let Some(note) = &panel.note {
        c.plotting_area()
            .strip_coord_spec()
            .draw(&Text::new(note.clone(), (10, 6), ("sans-serif", 12).into_font().color(&BLACK.mix(0.6))))
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tick labels: four significant digits at most, no trailing zeros, scientific outside
    /// [1e-3, 1e5).
    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(1500.0), "1500");
        assert_eq!(tick(0.65), "0.65");
        assert_eq!(tick(-12.5), "-12.5");
        assert_eq!(tick(2.5e-9), "2.5e-9");
        assert_eq!(tick(1.0e8), "1e8");
    }

    /// Thinning keeps the extreme values and at most the bound.
    #[test]
    fn thinning_keeps_the_peaks() {
        let points: Vec<(f64, f64)> = (0..100_000).map(|i| (i as f64, ((i * 7919) % 1000) as f64)).collect();
        let mut points = points;
        points[54_321].1 = 5000.0;
        points[12_345].1 = -5000.0;
        let thinned = thin(&points, 1000);
        assert!(thinned.len() <= 1000);
        assert!(thinned.contains(&(54_321.0, 5000.0)) && thinned.contains(&(12_345.0, -5000.0)));
        assert!(thinned.windows(2).all(|w| w[0].0 < w[1].0));
    }
}
