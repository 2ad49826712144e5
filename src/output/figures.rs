//! `study plot`: the figures a track engineer reads a study by (thesis Figures 4.1–4.13), drawn
//! from the Parquet tables of a results folder (read with polars), one file per figure:
//!
//! - receptance magnitude (log) and phase against frequency per excitation and response, one
//!   line per case, the resonances the summaries found marked (thesis Fig. 4.1–4.3);
//! - track stiffness against x, rail seats marked, a 3D case's solid section shaded (Fig. 4.4);
//! - contact force against the wheel's position per wheelset, seats marked (Fig. 4.8–4.10), and
//!   its spectrum with the seat-passing frequency v / a and its harmonics (Fig. 4.11);
//! - envelopes of the slab bending moment and the foundation force against x;
//! - real modes' frequencies against mode number; complex modes' damping ratio against
//!   frequency;
//! - for grids: each summary against each varied parameter, one line per level of the others;
//!   for sensitivity designs: the factors ranked per output;
//! - for calibrations: per data set the measured values (dots) against the fitted case's
//!   (line), magnitude and phase of a receptance, and the weighted residuals; and the cost of
//!   every start against its iterations.
//!
//! A case that failed, or a table that is missing, gives a figure with a note, never an error.

use super::chart::{Chart, Colour, Format, LEGEND_LIMIT, Marker, Panel, Series};
use super::error::{Error, Result, TableCause};
use polars::prelude as pl;
use polars::prelude::SerReader;
use std::collections::BTreeMap;
use std::path::Path;

/// One figure: its file stem and what to draw.
#[derive(Debug, Clone)]
pub struct Figure {
    pub name: String,
    pub chart: Chart,
}

/// A case of the study as the figures name and colour it.
#[derive(Debug, Clone)]
pub struct CaseInfo {
    pub id: String,
    pub index: i64,
    pub status: String,
    pub error: Option<String>,
    /// The varied parameters, `path = value unit`, joined by commas.
    pub label: String,
    /// Each parameter's value (numbers only), by path.
    pub numbers: BTreeMap<String, f64>,
    /// Each parameter's value as text, by path.
    pub texts: BTreeMap<String, String>,
}

/// The cases of a results folder, in case order, and how they are coloured.
#[derive(Debug, Clone)]
pub struct Cases {
    pub list: Vec<CaseInfo>,
    pub varied: Vec<String>,
    /// The parameter that shades the lines when there are too many for a legend.
    pub shade: Option<(String, f64, f64)>,
    pub design: bool,
}

impl Cases {
    fn position(&self, id: &str) -> Option<usize> {
        self.list.iter().position(|c| c.id == id)
    }

    fn colour(&self, i: usize) -> Colour {
        match &self.shade {
            Some((path, lo, hi)) if self.list.len() > LEGEND_LIMIT => {
                let v = self.list[i].numbers.get(path).copied().unwrap_or(f64::NAN);
                Colour::Shade(if hi > lo { (v - lo) / (hi - lo) } else { 0.5 })
            }
            _ if self.list.len() > LEGEND_LIMIT => Colour::Shade(i as f64 / (self.list.len().max(2) - 1) as f64),
            _ => Colour::Cycle(i),
        }
    }

    fn colour_bar(&self) -> Option<(String, f64, f64)> {
        if self.list.len() <= LEGEND_LIMIT {
            return None;
        }
        Some(self.shade.clone().unwrap_or(("case index".into(), 0.0, (self.list.len() - 1) as f64)))
    }

    fn series(&self, i: usize, points: Vec<(f64, f64)>) -> Series {
        Series { label: self.list[i].label.clone(), points, colour: self.colour(i), dots: false }
    }

    /// A note naming the cases that have no rows in a table, and why.
    fn missing_note(&self, present: &[bool]) -> Option<String> {
        let missing: Vec<String> = self
            .list
            .iter()
            .zip(present)
            .filter(|(_, p)| !**p)
            .map(|(c, _)| match &c.error {
                Some(e) => format!("case {} {}: {}", c.index, c.status, first_line(e, 80)),
                None => format!("case {} {}", c.index, c.status),
            })
            .collect();
        if missing.is_empty() {
            None
        } else if missing.len() > 3 {
            Some(format!("{} cases without results ({}, ...)", missing.len(), missing[..2].join("; ")))
        } else {
            Some(format!("without results: {}", missing.join("; ")))
        }
    }
}

fn first_line(text: &str, max: usize) -> String {
    let line = text.lines().next().unwrap_or("");
    if line.chars().count() > max { format!("{}...", line.chars().take(max).collect::<String>()) } else { line.into() }
}

/// The unit of a parameter as the tables carry it (SI).
pub fn unit_of(path: &str) -> String {
    use crate::model::schema::{Kind, all_params};
    match all_params().find(|p| p.path == path).map(|p| &p.kind) {
        Some(k @ Kind::Real { .. }) => k.describe().0,
        _ => String::new(),
    }
}

fn read_frame(dir: &Path, name: &str) -> Result<Option<pl::DataFrame>> {
    let path = dir.join(format!("{name}.parquet"));
    if !path.exists() {
        return Ok(None);
    }
    let file = std::fs::File::open(&path).map_err(super::files::io("read", &path))?;
    let df = pl::ParquetReader::new(file).finish().map_err(|e| Error::Table {
        action: "read",
        path: path.clone(),
        cause: TableCause::Polars(e),
    })?;
    Ok(Some(df))
}

fn numbers(df: &pl::DataFrame, column: &str) -> Vec<f64> {
    let Ok(c) = df.column(column) else { return vec![f64::NAN; df.height()] };
    match c.cast(&pl::DataType::Float64) {
        Ok(c) => c.f64().map(|a| a.iter().map(|v| v.unwrap_or(f64::NAN)).collect()).unwrap_or_default(),
        Err(_) => vec![f64::NAN; df.height()],
    }
}

fn texts(df: &pl::DataFrame, column: &str) -> Vec<String> {
    let Ok(c) = df.column(column) else { return vec![String::new(); df.height()] };
    match c.cast(&pl::DataType::String) {
        Ok(c) => c.str().map(|a| a.iter().map(|v| v.unwrap_or("").to_string()).collect()).unwrap_or_default(),
        Err(_) => vec![String::new(); df.height()],
    }
}

/// The cases of the folder (all, or those whose index or id is in `select`).
pub fn cases(dir: &Path, select: &[String]) -> Result<Cases> {
    super::folder::check_results(dir)?;
    let df = read_frame(dir, "cases")?.ok_or_else(|| Error::Io {
        action: "read",
        path: dir.join("cases.parquet"),
        source: std::io::Error::new(std::io::ErrorKind::NotFound, "no cases table: is this a results folder?"),
    })?;
    let manifest = std::fs::read_to_string(dir.join("manifest.json")).unwrap_or_default();
    let json: serde_json::Value = serde_json::from_str(&manifest).unwrap_or_default();
    let design = json["sensitivity"].is_object();
    let varied = super::summary::varied_paths(dir).unwrap_or_default();
    let (ids, index, status, error) =
        (texts(&df, "case_id"), numbers(&df, "case_index"), texts(&df, "status"), texts(&df, "error"));
    // Every parameter the table has (the markers need the seat spacing, speed and the solid
    // section whether varied or not); the labels name the varied ones.
    let columns: Vec<(String, Vec<f64>, Vec<String>)> = df
        .get_column_names()
        .iter()
        .map(|c| c.to_string())
        .filter(|c| crate::model::schema::all_params().any(|p| p.path == c))
        .map(|p| (p.clone(), numbers(&df, &p), texts(&df, &p)))
        .collect();
    let mut list = Vec::new();
    for r in 0..df.height() {
        let selected =
            select.is_empty() || select.iter().any(|s| *s == ids[r] || s.parse::<f64>().ok() == Some(index[r]));
        if !selected {
            continue;
        }
        let mut label = Vec::new();
        let (mut nums, mut txts) = (BTreeMap::new(), BTreeMap::new());
        for (path, n, t) in &columns {
            if n[r].is_finite() {
                nums.insert(path.clone(), n[r]);
            }
            txts.insert(path.clone(), t[r].clone());
            if varied.contains(path) {
                label.push(if n[r].is_finite() {
                    format!("{path} = {} {}", super::chart::tick(n[r]), unit_of(path)).trim_end().to_string()
                } else {
                    format!("{path} = {}", t[r])
                });
            }
        }
        let label = if label.is_empty() { format!("case {}", index[r]) } else { label.join(", ") };
        list.push(CaseInfo {
            id: ids[r].clone(),
            index: index[r] as i64,
            status: status[r].clone(),
            error: Some(error[r].clone()).filter(|e| !e.is_empty()),
            label,
            numbers: nums,
            texts: txts,
        });
    }
    let shade = varied.iter().find_map(|p| {
        let vals: Vec<f64> = list.iter().filter_map(|c| c.numbers.get(p).copied()).collect();
        (vals.len() == list.len() && !vals.is_empty()).then(|| {
            (
                p.clone(),
                vals.iter().copied().fold(f64::INFINITY, f64::min),
                vals.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            )
        })
    });
    Ok(Cases { list, varied, shade, design })
}

/// Rows of a table grouped by case (in the cases' order), each group's rows in table order.
fn by_case(cases: &Cases, ids: &[String]) -> Vec<Vec<usize>> {
    let mut groups = vec![Vec::new(); cases.list.len()];
    let lookup: std::collections::HashMap<&str, usize> =
        cases.list.iter().enumerate().map(|(i, c)| (c.id.as_str(), i)).collect();
    for (r, id) in ids.iter().enumerate() {
        if let Some(&i) = lookup.get(id.as_str()) {
            groups[i].push(r);
        }
    }
    groups
}

fn chart(title: String, cases: &Cases, panels: Vec<Panel>) -> Chart {
    let height = 70 + 330 * panels.len() as u32;
    Chart { title, panels, size: (1000, height), colour_bar: cases.colour_bar() }
}

/// Every figure the folder's tables allow, for the selected cases.
pub fn figures(dir: &Path, cases: &Cases) -> Result<Vec<Figure>> {
    let mut out = Vec::new();
    receptance(dir, cases, &mut out)?;
    stiffness(dir, cases, &mut out)?;
    contact(dir, cases, &mut out)?;
    envelopes(dir, cases, &mut out)?;
    modes(dir, cases, &mut out)?;
    if cases.design {
        sensitivity(dir, &mut out)?;
    } else if dir.join("calibration.parquet").exists() {
        calibration(dir, &mut out)?;
    } else {
        summaries(dir, cases, &mut out)?;
    }
    Ok(out)
}

/// A calibration's figures: per data set, measured against fitted and the residuals; the cost
/// of every start against its iterations.
fn calibration(dir: &Path, out: &mut Vec<Figure>) -> Result<()> {
    if let Some(df) = read_frame(dir, "calibration_residuals")? {
        let (set, quantity) = (texts(&df, "data_set"), texts(&df, "quantity"));
        let (f, x) = (numbers(&df, "freq_hz"), numbers(&df, "x_m"));
        let (measured, fitted, residual) = (numbers(&df, "measured"), numbers(&df, "fitted"), numbers(&df, "residual"));
        let mut sets: Vec<String> = Vec::new();
        for s in &set {
            if !sets.contains(s) {
                sets.push(s.clone());
            }
        }
        for (n, name) in sets.iter().enumerate() {
            let rows =
                |q: &str| -> Vec<usize> { (0..df.height()).filter(|&r| set[r] == *name && quantity[r] == q).collect() };
            let dots = |label: &str, points: Vec<(f64, f64)>, colour| Series {
                label: label.into(),
                points,
                colour,
                dots: true,
            };
            let line = |label: &str, points: Vec<(f64, f64)>, colour| Series {
                label: label.into(),
                points,
                colour,
                dots: false,
            };
            let mut panels = Vec::new();
            let mut res = Panel { y_label: "weighted residual [-]".into(), ..Default::default() };
            let stiffness = rows("stiffness_n_per_m");
            let force = rows("force_rms_n");
            let (freq, damping) = (rows("freq_hz"), rows("damping_ratio"));
            if !freq.is_empty() {
                let at = |rows: &[usize], v: &[f64]| rows.iter().map(|&r| (f[r], v[r])).collect();
                panels.push(Panel {
                    y_label: "natural frequency [Hz]".into(),
                    series: vec![
                        line("measured", at(&freq, &measured), Colour::Cycle(0)),
                        dots("fitted", at(&freq, &fitted), Colour::Cycle(1)),
                    ],
                    ..Default::default()
                });
                if !damping.is_empty() {
                    panels.push(Panel {
                        y_label: "damping ratio [-]".into(),
                        series: vec![
                            dots("measured", at(&damping, &measured), Colour::Cycle(0)),
                            dots("fitted", at(&damping, &fitted), Colour::Cycle(1)),
                        ],
                        ..Default::default()
                    });
                }
                res.series = vec![
                    dots("ln f", at(&freq, &residual), Colour::Cycle(2)),
                    dots("ln zeta", at(&damping, &residual), Colour::Cycle(3)),
                ];
                res.x_label = "measured natural frequency [Hz]".into();
            } else if !force.is_empty() {
                let at = |v: &[f64], scale: f64| force.iter().map(|&r| (f[r], v[r] * scale)).collect();
                panels.push(Panel {
                    y_label: "band RMS of the dynamic wheel force [kN]".into(),
                    log_x: true,
                    log_y: true,
                    series: vec![
                        dots("measured", at(&measured, 1e-3), Colour::Cycle(0)),
                        line("fitted", at(&fitted, 1e-3), Colour::Cycle(1)),
                    ],
                    ..Default::default()
                });
                res.series = vec![dots("ln RMS", at(&residual, 1.0), Colour::Cycle(2))];
                res.log_x = true;
                res.x_label = "one-third-octave band centre [Hz]".into();
            } else if stiffness.is_empty() {
                let (m, p) = (rows("abs_m_per_n"), rows("phase_rad"));
                let at = |rows: &[usize], v: &[f64], scale: f64| rows.iter().map(|&r| (f[r], v[r] * scale)).collect();
                let deg = 180.0 / std::f64::consts::PI;
                panels.push(Panel {
                    y_label: "|H| [m/N]".into(),
                    log_y: true,
                    series: vec![
                        dots("measured", at(&m, &measured, 1.0), Colour::Cycle(0)),
                        line("fitted", at(&m, &fitted, 1.0), Colour::Cycle(1)),
                    ],
                    ..Default::default()
                });
                panels.push(Panel {
                    y_label: "phase [deg]".into(),
                    series: vec![
                        dots("measured", at(&p, &measured, deg), Colour::Cycle(0)),
                        line("fitted", at(&p, &fitted, deg), Colour::Cycle(1)),
                    ],
                    ..Default::default()
                });
                res.series = vec![
                    dots("ln |H|", at(&m, &residual, 1.0), Colour::Cycle(2)),
                    dots("phase", at(&p, &residual, 1.0), Colour::Cycle(3)),
                ];
                res.x_label = "frequency [Hz]".into();
            } else {
                let at = |v: &[f64], scale: f64| stiffness.iter().map(|&r| (x[r], v[r] * scale)).collect();
                panels.push(Panel {
                    y_label: "track stiffness [MN/m]".into(),
                    series: vec![
                        dots("measured", at(&measured, 1e-6), Colour::Cycle(0)),
                        line("fitted", at(&fitted, 1e-6), Colour::Cycle(1)),
                    ],
                    ..Default::default()
                });
                res.series = vec![dots("ln k", at(&residual, 1.0), Colour::Cycle(2))];
                res.x_label = "x [m]".into();
            }
            for p in panels.iter_mut() {
                p.x_label = res.x_label.clone();
            }
            panels.push(res);
            let height = 70 + 300 * panels.len() as u32;
            out.push(Figure {
                name: format!("calibration_data_{n}"),
                chart: Chart {
                    title: format!("Calibration, data set {name}: measured and fitted"),
                    panels,
                    size: (1000, height),
                    colour_bar: None,
                },
            });
        }
    }
    if let Some(df) = read_frame(dir, "calibration_iterations")? {
        let (start, iteration, cost) = (numbers(&df, "start"), numbers(&df, "iteration"), numbers(&df, "cost"));
        let mut starts: Vec<i64> = start.iter().map(|&s| s as i64).collect();
        starts.dedup();
        let series = starts
            .iter()
            .map(|&s| Series {
                label: format!("start {s}"),
                points: (0..df.height()).filter(|&r| start[r] as i64 == s).map(|r| (iteration[r], cost[r])).collect(),
                colour: Colour::Cycle(s as usize),
                dots: false,
            })
            .collect();
        let panel = Panel {
            x_label: "iteration".into(),
            y_label: "cost ½ Σ r² [-]".into(),
            log_y: true,
            series,
            ..Default::default()
        };
        out.push(Figure {
            name: "calibration_cost".into(),
            chart: Chart {
                title: "Calibration: the cost of every start".into(),
                panels: vec![panel],
                size: (1000, 400),
                colour_bar: None,
            },
        });
    }
    Ok(())
}

fn seat_markers(cases: &Cases, x_range: (f64, f64)) -> Vec<Marker> {
    let spacing = cases
        .list
        .first()
        .and_then(|c| c.numbers.get("geometry.seat_spacing").copied())
        .unwrap_or(crate::model::track::Track::default().geometry.seat_spacing);
    let (positive, ordered) = (spacing > 0.0, x_range.1 > x_range.0);
    if !positive || !ordered || (x_range.1 - x_range.0) / spacing > 200.0 {
        return Vec::new();
    }
    let first = (x_range.0 / spacing).ceil() as i64;
    let last = (x_range.1 / spacing).floor() as i64;
    (first..=last).map(|k| Marker::Vertical { x: k as f64 * spacing, label: String::new() }).collect()
}

fn x_range(points: &[Vec<(f64, f64)>]) -> (f64, f64) {
    let xs = points.iter().flatten().map(|p| p.0).filter(|x| x.is_finite());
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    (lo, hi)
}

/// One figure per response with every excitation when the lines fit a legend (a line per case
/// and excitation), else one per excitation and response.
fn receptance(dir: &Path, cases: &Cases, out: &mut Vec<Figure>) -> Result<()> {
    let Some(df) = read_frame(dir, "receptance")? else { return Ok(()) };
    let (ids, response, excitation) = (texts(&df, "case_id"), texts(&df, "response"), texts(&df, "excitation"));
    let (f, abs, phase) = (numbers(&df, "freq_hz"), numbers(&df, "abs_m_per_n"), numbers(&df, "phase_rad"));
    let distinct = |v: &[String]| {
        let mut d: Vec<String> = Vec::new();
        for x in v {
            if !d.contains(x) {
                d.push(x.clone());
            }
        }
        d
    };
    let (responses, excitations) = (distinct(&response), distinct(&excitation));
    let summaries = read_frame(dir, "cases")?;
    let groups = by_case(cases, &ids);
    let together = cases.list.len() * excitations.len() <= LEGEND_LIMIT;
    let sets: Vec<Vec<String>> =
        if together { vec![excitations.clone()] } else { excitations.iter().map(|e| vec![e.clone()]).collect() };
    for resp in &responses {
        for set in &sets {
            let (mut magnitude, mut angle) = (Panel::default(), Panel::default());
            let mut present = vec![false; cases.list.len()];
            let mut notes = Vec::new();
            for (k, exc) in set.iter().enumerate() {
                for (i, rows) in groups.iter().enumerate() {
                    let rows: Vec<usize> =
                        rows.iter().copied().filter(|&r| excitation[r] == *exc && response[r] == *resp).collect();
                    if rows.is_empty() {
                        continue;
                    }
                    present[i] = true;
                    let mut m = cases.series(i, rows.iter().map(|&r| (f[r], abs[r])).collect());
                    let mut p = cases.series(i, rows.iter().map(|&r| (f[r], phase[r].to_degrees())).collect());
                    if set.len() > 1 {
                        let colour = Colour::Cycle(i * set.len() + k);
                        let label = if cases.list.len() == 1 {
                            format!("force at the {exc}")
                        } else {
                            format!("{}; at the {exc}", m.label)
                        };
                        (m.colour, p.colour, m.label, p.label) = (colour, colour, label.clone(), label);
                    }
                    magnitude.series.push(m);
                    angle.series.push(p);
                }
                // The resonances the summaries found (on the rail's direct receptance they
                // describe), as dots in the colour of their line.
                let Some(s) = summaries.as_ref().filter(|_| resp == "rail_direct") else { continue };
                let keys: &[(&str, &str)] = if exc == "seat" {
                    &[
                        ("receptance_peak1", "f1"),
                        ("receptance_peak2", "f2"),
                        ("pinned_pinned_dip", "pinned-pinned dip"),
                    ]
                } else {
                    &[("pinned_pinned", "pinned-pinned")]
                };
                let sid = texts(s, "case_id");
                for (key, name) in keys {
                    let (hz, h) = (numbers(s, &format!("{key}_hz")), numbers(s, &format!("{key}_m_per_n")));
                    let mut found = false;
                    for (r, id) in sid.iter().enumerate() {
                        let Some(i) = cases.position(id) else { continue };
                        if hz[r].is_finite() && h[r].is_finite() {
                            found = true;
                            let colour = if set.len() > 1 { Colour::Cycle(i * set.len() + k) } else { cases.colour(i) };
                            magnitude.series.push(Series {
                                label: String::new(),
                                points: vec![(hz[r], h[r])],
                                colour,
                                dots: true,
                            });
                        }
                    }
                    if found {
                        notes.push(*name);
                    }
                }
            }
            if !notes.is_empty() {
                magnitude.note = Some(format!("dots: resonances of the summaries ({})", notes.join(", ")));
            }
            if let Some(n) = cases.missing_note(&present) {
                magnitude.note = Some(match magnitude.note.take() {
                    Some(dots) => format!("{n}; {dots}"),
                    None => n.clone(),
                });
                angle.note = Some(n);
            }
            magnitude.log_y = true;
            magnitude.x_label = "frequency [Hz]".into();
            magnitude.y_label = "|H| [m/N]".into();
            angle.x_label = "frequency [Hz]".into();
            angle.y_label = "phase [deg]".into();
            let what = if resp == "rail_direct" { "rail, direct" } else { "slab, cross" };
            let (name, title) = if together {
                (format!("receptance_{resp}"), format!("Receptance, {what}; unit force on the rail"))
            } else {
                (
                    format!("receptance_{}_{resp}", set[0]),
                    format!("Receptance, {what}; unit force on the rail at the {}", set[0]),
                )
            };
            out.push(Figure { name, chart: chart(title, cases, vec![magnitude, angle]) });
        }
    }
    Ok(())
}

fn stiffness(dir: &Path, cases: &Cases, out: &mut Vec<Figure>) -> Result<()> {
    let Some(df) = read_frame(dir, "track_stiffness")? else { return Ok(()) };
    let (ids, x, k) = (texts(&df, "case_id"), numbers(&df, "x_m"), numbers(&df, "stiffness_n_per_m"));
    let mut panel = Panel {
        x_label: "x along the track [m]".into(),
        y_label: "track stiffness [MN/m]".into(),
        ..Default::default()
    };
    let mut present = vec![false; cases.list.len()];
    let mut all = Vec::new();
    for (i, rows) in by_case(cases, &ids).iter().enumerate() {
        if rows.is_empty() {
            continue;
        }
        present[i] = true;
        let points: Vec<(f64, f64)> = rows.iter().map(|&r| (x[r], k[r] * 1e-6)).collect();
        all.push(points.clone());
        panel.series.push(cases.series(i, points));
    }
    panel.markers = seat_markers(cases, x_range(&all));
    // The solid section of 3D cases: centred on the middle seat.
    let spans: Vec<(f64, f64)> = cases
        .list
        .iter()
        .filter_map(|c| {
            let (len, bays, a) = (
                c.numbers.get("solid.length")?,
                c.numbers.get("geometry.bays")?,
                c.numbers.get("geometry.seat_spacing")?,
            );
            let mid = (*bays as usize / 2) as f64 * a;
            (*len > 0.0).then(|| (mid - 0.5 * len, mid + 0.5 * len))
        })
        .collect();
    let mut spans_unique: Vec<(f64, f64)> = Vec::new();
    for s in spans {
        if !spans_unique.iter().any(|u| (u.0 - s.0).abs() < 1e-9 && (u.1 - s.1).abs() < 1e-9) {
            spans_unique.push(s);
        }
    }
    for (from, to) in spans_unique {
        panel.markers.push(Marker::Span { from, to, label: "solid section".into() });
    }
    panel.note = cases.missing_note(&present);
    out.push(Figure {
        name: "track_stiffness".into(),
        chart: chart(
            "Track stiffness under a static load on the rail (vertical lines: rail seats)".into(),
            cases,
            vec![panel],
        ),
    });
    Ok(())
}

fn wheelsets(df: &pl::DataFrame) -> (Vec<String>, Vec<String>) {
    let w = texts(df, "wheelset");
    let mut kinds: Vec<String> = Vec::new();
    for v in &w {
        if !kinds.contains(v) {
            kinds.push(v.clone());
        }
    }
    (w, kinds)
}

fn contact(dir: &Path, cases: &Cases, out: &mut Vec<Figure>) -> Result<()> {
    if let Some(df) = read_frame(dir, "contact_force")? {
        let (ids, x, force) = (texts(&df, "case_id"), numbers(&df, "x_m"), numbers(&df, "force_n"));
        let (wheel, kinds) = wheelsets(&df);
        let groups = by_case(cases, &ids);
        let mut panels = Vec::new();
        for w in &kinds {
            let mut p = Panel {
                x_label: "wheel position x [m]".into(),
                y_label: format!("contact force, wheelset {w} [kN]"),
                ..Default::default()
            };
            let mut present = vec![false; cases.list.len()];
            let mut all = Vec::new();
            for (i, rows) in groups.iter().enumerate() {
                let points: Vec<(f64, f64)> =
                    rows.iter().filter(|&&r| wheel[r] == *w).map(|&r| (x[r], force[r] * 1e-3)).collect();
                if points.is_empty() {
                    continue;
                }
                present[i] = true;
                all.push(points.clone());
                p.series.push(cases.series(i, points));
            }
            p.markers = seat_markers(cases, x_range(&all));
            p.note = cases.missing_note(&present);
            panels.push(p);
        }
        out.push(Figure {
            name: "contact_force".into(),
            chart: chart("Wheel-rail contact force (vertical lines: rail seats)".into(), cases, panels),
        });
    }
    if let Some(df) = read_frame(dir, "contact_spectrum")? {
        let (ids, f, amp) = (texts(&df, "case_id"), numbers(&df, "freq_hz"), numbers(&df, "amplitude_n"));
        let (wheel, kinds) = wheelsets(&df);
        let groups = by_case(cases, &ids);
        let mut panels = Vec::new();
        // Seat passing v / a of the first case (the lines are per case if the speed varies).
        let passing = cases.list.first().and_then(|c| {
            Some(c.numbers.get("vehicle.speed")? / c.numbers.get("geometry.seat_spacing").copied().unwrap_or(0.65))
        });
        for w in &kinds {
            let mut p = Panel {
                x_label: "frequency [Hz]".into(),
                y_label: format!("contact force amplitude, wheelset {w} [N]"),
                log_y: true,
                ..Default::default()
            };
            let mut present = vec![false; cases.list.len()];
            let mut f_max: f64 = 0.0;
            for (i, rows) in groups.iter().enumerate() {
                let points: Vec<(f64, f64)> =
                    rows.iter().filter(|&&r| wheel[r] == *w).map(|&r| (f[r], amp[r])).collect();
                if points.is_empty() {
                    continue;
                }
                present[i] = true;
                f_max = points.iter().map(|q| q.0).fold(f_max, f64::max);
                p.series.push(cases.series(i, points));
            }
            if let Some(fs) = passing.filter(|v| v.is_finite() && *v > 0.0) {
                let mut k = 1;
                while k as f64 * fs <= f_max && k <= 40 {
                    let label = if k == 1 { format!("v/a = {:.0} Hz", fs) } else { format!("{k}v/a") };
                    p.markers.push(Marker::Vertical { x: k as f64 * fs, label });
                    k += 1;
                }
            }
            p.note = cases.missing_note(&present);
            panels.push(p);
        }
        out.push(Figure {
            name: "contact_spectrum".into(),
            chart: chart(
                "Contact-force spectrum (vertical lines: the seat-passing frequency and its harmonics)".into(),
                cases,
                panels,
            ),
        });
    }
    Ok(())
}

fn envelopes(dir: &Path, cases: &Cases, out: &mut Vec<Figure>) -> Result<()> {
    let mut panels = Vec::new();
    for (table, max, min, scale, label) in [
        ("slab_moment", "moment_max_nm", "moment_min_nm", 1e-3, "slab bending moment, max and min [kN m]"),
        ("foundation_force", "force_max_n_per_m", "force_min_n_per_m", 1e-3, "foundation force, max and min [kN/m]"),
    ] {
        let Some(df) = read_frame(dir, table)? else { continue };
        let (ids, x, hi, lo) = (texts(&df, "case_id"), numbers(&df, "x_m"), numbers(&df, max), numbers(&df, min));
        let mut p = Panel { x_label: "x along the track [m]".into(), y_label: label.into(), ..Default::default() };
        let mut present = vec![false; cases.list.len()];
        for (i, rows) in by_case(cases, &ids).iter().enumerate() {
            if rows.is_empty() {
                continue;
            }
            present[i] = true;
            p.series.push(cases.series(i, rows.iter().map(|&r| (x[r], hi[r] * scale)).collect()));
            let mut lower = cases.series(i, rows.iter().map(|&r| (x[r], lo[r] * scale)).collect());
            lower.label.clear();
            p.series.push(lower);
        }
        p.note = cases.missing_note(&present);
        panels.push(p);
    }
    if !panels.is_empty() {
        out.push(Figure {
            name: "slab_envelopes".into(),
            chart: chart("Envelopes under the passing vehicle".into(), cases, panels),
        });
    }
    Ok(())
}

fn modes(dir: &Path, cases: &Cases, out: &mut Vec<Figure>) -> Result<()> {
    let Some(df) = read_frame(dir, "modes")? else { return Ok(()) };
    let (ids, kind, mode, f, zeta) = (
        texts(&df, "case_id"),
        texts(&df, "kind"),
        numbers(&df, "mode"),
        numbers(&df, "freq_hz"),
        numbers(&df, "damping_ratio"),
    );
    let mut real =
        Panel { x_label: "mode number".into(), y_label: "natural frequency [Hz]".into(), ..Default::default() };
    let mut complex =
        Panel { x_label: "damped frequency [Hz]".into(), y_label: "damping ratio [-]".into(), ..Default::default() };
    let mut present = vec![false; cases.list.len()];
    for (i, rows) in by_case(cases, &ids).iter().enumerate() {
        let r_points: Vec<(f64, f64)> = rows.iter().filter(|&&r| kind[r] == "real").map(|&r| (mode[r], f[r])).collect();
        let c_points: Vec<(f64, f64)> =
            rows.iter().filter(|&&r| kind[r] == "complex").map(|&r| (f[r], zeta[r])).collect();
        present[i] = !(r_points.is_empty() && c_points.is_empty());
        if !r_points.is_empty() {
            real.series.push(cases.series(i, r_points));
        }
        if !c_points.is_empty() {
            let mut s = cases.series(i, c_points);
            s.dots = true;
            complex.series.push(s);
        }
    }
    real.note = cases.missing_note(&present);
    let mut panels = vec![real];
    if !complex.series.is_empty() {
        panels.push(complex);
    }
    out.push(Figure { name: "modes".into(), chart: chart("Modes of the track".into(), cases, panels) });
    Ok(())
}

/// Columns of the cases table that are numeric summaries of the catalogue
/// ([`crate::study::summaries`]), the model's size left out.
pub fn summary_columns(df: &pl::DataFrame) -> Vec<String> {
    df.columns()
        .iter()
        .filter(|c| c.dtype().is_primitive_numeric())
        .map(|c| c.name().to_string())
        .filter(|n| n != "model_equations" && crate::study::summaries::quantity(n).is_some_and(|q| q.unit.is_numeric()))
        .collect()
}

/// "stiffness min [MN/m]", "contact force max, wheelset 2 [kN]": the column's name without its
/// unit suffix, and the unit it is drawn in (from the catalogue).
fn summary_label(column: &str) -> String {
    let Some(q) = crate::study::summaries::quantity(column) else { return column.replace('_', " ") };
    let (unit, _) = q.unit.display();
    let stem = q.name.strip_suffix(&format!("_{}", q.unit.suffix())).unwrap_or(&q.name).replace('_', " ");
    let wheelset = match q.matches(column) {
        Some(Some(w)) => format!(", wheelset {w}"),
        _ => String::new(),
    };
    if unit.is_empty() { format!("{stem}{wheelset}") } else { format!("{stem}{wheelset} [{unit}]") }
}

/// The factor from a summary's SI value to the unit it is drawn in.
fn summary_scale(column: &str) -> f64 {
    crate::study::summaries::quantity(column).map_or(1.0, |q| q.unit.display().1)
}

/// Each summary against each numeric varied parameter, one line per combination of the other
/// varied parameters (the grid's "stiffness against the bed modulus, one line per pad").
fn summaries(dir: &Path, cases: &Cases, out: &mut Vec<Figure>) -> Result<()> {
    let Some(df) = read_frame(dir, "cases")? else { return Ok(()) };
    let ids = texts(&df, "case_id");
    let rows: Vec<Option<usize>> = cases.list.iter().map(|c| ids.iter().position(|i| *i == c.id)).collect();
    let numeric: Vec<&String> =
        cases.varied.iter().filter(|p| cases.list.iter().all(|c| c.numbers.contains_key(*p))).collect();
    for column in summary_columns(&df) {
        let values = numbers(&df, &column);
        if values.iter().all(|v| !v.is_finite()) {
            continue;
        }
        let scale = summary_scale(&column);
        for x_path in &numeric {
            let others: Vec<&String> = cases.varied.iter().filter(|p| p != x_path).collect();
            let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
            for (c, row) in cases.list.iter().zip(&rows) {
                let key: Vec<String> = others
                    .iter()
                    .map(|p| match c.numbers.get(*p) {
                        Some(v) => format!("{p} = {} {}", super::chart::tick(*v), unit_of(p)).trim_end().to_string(),
                        None => format!("{p} = {}", c.texts.get(*p).cloned().unwrap_or_default()),
                    })
                    .collect();
                let key = key.join(", ");
                let y = row.map_or(f64::NAN, |r| values[r] * scale);
                let point = (c.numbers[*x_path], y);
                match lines.iter_mut().find(|l| l.0 == key) {
                    Some(l) => l.1.push(point),
                    None => lines.push((key, vec![point])),
                }
            }
            if lines.len() > 50 {
                continue;
            }
            let n = lines.len();
            let missing = lines.iter().flat_map(|l| &l.1).filter(|p| !p.1.is_finite()).count();
            let xs: Vec<f64> = cases.list.iter().map(|c| c.numbers[*x_path]).collect();
            let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let mut panel = Panel {
                log_x: lo > 0.0 && hi >= 10.0 * lo,
                x_label: format!("{x_path} [{}]", unit_of(x_path)),
                y_label: summary_label(&column),
                ..Default::default()
            };
            for (k, (key, mut points)) in lines.into_iter().enumerate() {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                let colour =
                    if n <= LEGEND_LIMIT { Colour::Cycle(k) } else { Colour::Shade(k as f64 / (n - 1) as f64) };
                let points: Vec<(f64, f64)> = points.into_iter().filter(|p| p.1.is_finite()).collect();
                let single = points.len() == 1;
                panel.series.push(Series { label: key, points, colour, dots: single });
            }
            if missing > 0 {
                panel.note =
                    Some(format!("{missing} cases without this summary (failed, or the summary was not found)"));
            }
            let stem = x_path.replace('.', "_");
            out.push(Figure {
                name: format!("summary_{column}_vs_{stem}"),
                chart: Chart {
                    title: format!("{} against {x_path}", summary_label(&column)),
                    panels: vec![panel],
                    size: (1000, 460),
                    colour_bar: None,
                },
            });
        }
    }
    Ok(())
}

/// The factors ranked per output, by the index of the design's method.
fn sensitivity(dir: &Path, out: &mut Vec<Figure>) -> Result<()> {
    let Some(df) = read_frame(dir, "sensitivity")? else { return Ok(()) };
    let (output, factor, method) = (texts(&df, "output"), texts(&df, "factor"), texts(&df, "method"));
    let Some(first) = method.first() else { return Ok(()) };
    // One method per study: the index every row is ranked by.
    let ranking = super::summary::method_of(&dir.join("sensitivity.parquet"), first)?.ranking();
    let index = numbers(&df, ranking.column);
    let mut outputs: Vec<String> = Vec::new();
    for o in &output {
        if !outputs.contains(o) {
            outputs.push(o.clone());
        }
    }
    for o in outputs {
        let mut bars: Vec<(String, f64)> = Vec::new();
        for r in (0..df.height()).filter(|&r| output[r] == o) {
            bars.push((factor[r].clone(), if ranking.magnitude { index[r].abs() } else { index[r] }));
        }
        bars.sort_by(|a, b| b.1.partial_cmp(&a.1).unwrap_or(std::cmp::Ordering::Less).then(a.0.cmp(&b.0)));
        let empty = bars.iter().filter(|b| !b.1.is_finite()).count();
        let panel = Panel {
            x_label: ranking.label.into(),
            note: (empty > 0)
                .then(|| format!("{empty} factors without an index (see the note column of sensitivity.parquet)")),
            bars,
            ..Default::default()
        };
        let height = 120 + 28 * panel.bars.len() as u32;
        out.push(Figure {
            name: format!("sensitivity_{o}"),
            chart: Chart {
                title: format!("Sensitivity of {o}: factors ranked"),
                panels: vec![panel],
                size: (1000, height.max(260)),
                colour_bar: None,
            },
        });
    }
    Ok(())
}

/// Draws every figure (in parallel), in order.
pub fn draw_all(figures: &[Figure], format: Format) -> Result<Vec<(Figure, Vec<u8>)>> {
    use rayon::prelude::*;
    figures
        .par_iter()
        .map(|f| {
            let bytes = super::chart::render(&f.chart, format)
                .map_err(|message| Error::Figure { name: f.name.clone(), message })?;
            Ok((f.clone(), bytes))
        })
        .collect()
}

/// Draws every figure into `out_dir` (atomically, one file each), returning the files.
pub fn write_figures(figures: &[Figure], format: Format, out_dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    super::files::create_dir(out_dir, "create figures folder")?;
    let mut written = Vec::new();
    for (f, bytes) in draw_all(figures, format)? {
        let path = out_dir.join(format!("{}.{}", f.name, format.extension()));
        super::files::write_atomic(&path, &bytes)?;
        written.push(path);
    }
    Ok(written)
}

/// Removes the SVG and PNG files of `dir` that are not in `written` (figures of an earlier
/// plot that no longer apply).
pub fn remove_other_figures(dir: &Path, written: &[std::path::PathBuf]) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(super::files::io("read", dir))?;
    for entry in entries.flatten() {
        let path = entry.path();
        let figure = matches!(path.extension().and_then(|e| e.to_str()), Some("svg" | "png"));
        if figure && !written.contains(&path) {
            std::fs::remove_file(&path).map_err(super::files::io("remove", &path))?;
        }
    }
    Ok(())
}
