//! The figures of `quadruped walk`, made to be read at a glance: one panel per quantity (per foot
//! for the feet and the forces), commands and plans in black dashes over the coloured
//! measurements, the legends in a column right of the data, the feet and forces over a window
//! short enough to show each step.
//!
//! Every figure is a title band of [`TITLE_H`] pixels over equal panels stacked top to bottom;
//! each panel keeps its right [`LEGEND_W`] pixels for its legend.

use super::plots::{register_font, Area, Err, WalkTrace, COLORS, FEET};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::ops::Range;

/// Height of a figure's title band (px).
pub const TITLE_H: u32 = 50;
/// Width of the legend column right of each panel (px).
pub const LEGEND_W: u32 = 200;
/// `feet.png`: four height panels (FL, FR, HL, HR) and the stance diagram, 220 px each.
pub const FEET_SIZE: (u32, u32) = (1000, TITLE_H + 5 * 220);
/// `forces.png`: one panel per foot (FL, FR, HL, HR), 220 px each.
pub const FORCES_SIZE: (u32, u32) = (1000, TITLE_H + 4 * 220);
/// `velocity.png`: the linear velocities (m/s) over the yaw rate (rad/s), 300 px each.
pub const VELOCITY_SIZE: (u32, u32) = (1000, TITLE_H + 2 * 300);
/// `orientation.png`: one panel.
pub const ORIENTATION_SIZE: (u32, u32) = (1000, TITLE_H + 400);
/// The window of the feet and force figures: the last seconds of the run, a handful of steps.
pub const STEP_WINDOW_S: f64 = 2.0;

const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
const GRID_BOLD: RGBColor = RGBColor(200, 200, 200);
const STANCE_LEVEL: RGBColor = RGBColor(110, 110, 110);

/// One line of a panel: `dash` is `Some((dash, gap))` in pixels for a dashed line.
struct Line {
    name: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    dash: Option<(i32, i32)>,
}

impl Line {
    fn style(&self) -> ShapeStyle {
        ShapeStyle { color: self.color.to_rgba(), filled: false, stroke_width: 2 }
    }
}

/// The indices of the samples in the last `seconds` of `t` (all of them for a shorter run).
pub fn window(t: &[f64], seconds: f64) -> Range<usize> {
    let Some(&end) = t.last() else { return 0..0 };
    let first = t.iter().position(|&x| x >= end - seconds).unwrap_or(0);
    first..t.len()
}

/// The intervals `(start, end)` over which `stance` holds, sample `k` at time `t[k]`; an interval
/// still open at the last sample ends there.
pub fn stance_intervals(t: &[f64], stance: impl IntoIterator<Item = bool>) -> Vec<(f64, f64)> {
    let mut bars = Vec::new();
    let mut start: Option<f64> = None;
    for (&tk, st) in t.iter().zip(stance) {
        match (st, start) {
            (true, None) => start = Some(tk),
            (false, Some(a)) => {
                bars.push((a, tk));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(&end)) = (start, t.last()) {
        bars.push((a, end));
    }
    bars
}

/// The title band with `title`; returns the area below it. Every figure starts here, so the font
/// is registered here too (a figure drawn into a buffer needs it as much as one in a file).
fn titled<'b>(root: &Area<'b>, title: &str) -> Result<Area<'b>, Err> {
    register_font();
    let (band, rest) = root.split_vertically(TITLE_H);
    let (w, _) = band.dim_in_pixel();
    let style = ("sans-serif", 22).into_font().into_text_style(&band).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    ));
    band.draw(&Text::new(title.to_string(), (w as i32 / 2, TITLE_H as i32 / 2), style))?;
    Ok(rest)
}

/// The y range of `lines` with 8 % of room above and below (a flat or empty set gets ±1e-3).
fn y_range(lines: &[Line]) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, y) in lines.iter().flat_map(|l| &l.points) {
        if y.is_finite() {
            lo = lo.min(*y);
            hi = hi.max(*y);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    (lo - pad)..(hi + pad)
}

/// One panel: `caption` above, `lines` against time over `x`, its legend in the right column.
fn panel(area: &Area<'_>, caption: &str, ylabel: &str, x: Range<f64>, lines: &[Line]) -> Result<(), Err> {
    let (w, _) = area.dim_in_pixel();
    let (plot, legend) = area.split_horizontally(w.saturating_sub(LEGEND_W));
    let mut c = ChartBuilder::on(&plot)
        .caption(caption, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y_range(lines))?;
    c.configure_mesh()
        .x_desc("time (s)")
        .y_desc(ylabel)
        .y_labels(6)
        .label_style(("sans-serif", 13))
        .light_line_style(GRID_LIGHT)
        .bold_line_style(GRID_BOLD)
        .draw()?;
    for l in lines {
        let pts = l.points.iter().copied().filter(|(_, y)| y.is_finite());
        match l.dash {
            Some((dash, gap)) => c.draw_series(DashedLineSeries::new(pts, dash, gap, l.style()))?,
            None => c.draw_series(LineSeries::new(pts, l.style()))?,
        };
    }
    draw_legend(&legend, lines)
}

/// The legend of `lines` in the column `area`, top aligned with the panel's plot.
fn draw_legend(area: &Area<'_>, lines: &[Line]) -> Result<(), Err> {
    for (k, l) in lines.iter().enumerate() {
        let y = 40 + 24 * k as i32;
        let sample = vec![(10, y), (44, y)];
        match l.dash {
            Some((dash, gap)) => area.draw(&DashedPathElement::new(sample, dash, gap, l.style()))?,
            None => area.draw(&PathElement::new(sample, l.style()))?,
        }
        area.draw(&Text::new(l.name.clone(), (52, y - 8), ("sans-serif", 14).into_font()))?;
    }
    Ok(())
}

/// The time range of the samples `idx` (at least 1 ms wide).
fn time_range(t: &[f64], idx: &Range<usize>) -> Range<f64> {
    let t0 = t.get(idx.start).copied().unwrap_or(0.0);
    let t1 = idx.end.checked_sub(1).and_then(|k| t.get(k)).copied().unwrap_or(1.0);
    t0..t1.max(t0 + 1e-3)
}

fn series(t: &[f64], idx: &Range<usize>, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    idx.clone().filter(|&k| k < t.len()).map(|k| (t[k], f(k))).collect()
}

/// The median height of foot `i` over the samples of `idx` planned in stance (its lowest height if
/// none is).
fn stance_level(tr: &WalkTrace, idx: &Range<usize>, i: usize) -> f64 {
    let mut z: Vec<f64> = idx
        .clone()
        .filter(|&k| tr.stance.get(k).is_some_and(|s| s[i]))
        .filter_map(|k| tr.foot_z.get(k).map(|z| z[i]))
        .collect();
    if z.is_empty() {
        z = idx.clone().filter_map(|k| tr.foot_z.get(k).map(|z| z[i])).collect();
    }
    z.retain(|v| v.is_finite());
    z.sort_by(f64::total_cmp);
    z.get(z.len() / 2).copied().unwrap_or(0.0)
}

fn window_words(x: &Range<f64>) -> String {
    format!("{:.1}–{:.1} s", x.start, x.end)
}

/// `feet.png`: the height of each foot in its own panel, with its stance level (the median height
/// while planned in stance, dashed), then the planned stance of the four feet as a Gantt chart;
/// all over the last [`STEP_WINDOW_S`] seconds.
pub fn draw_feet(root: &Area<'_>, tr: &WalkTrace) -> Result<(), Err> {
    let idx = window(&tr.t, STEP_WINDOW_S);
    let x = time_range(&tr.t, &idx);
    let title = format!("Feet: contact-point height and planned stance, {}", window_words(&x));
    let panels = titled(root, &title)?.split_evenly((5, 1));
    for (i, area) in panels.iter().take(4).enumerate() {
        let level = stance_level(tr, &idx, i);
        let lines = [
            Line {
                name: format!("{} height", FEET[i]),
                points: series(&tr.t, &idx, |k| tr.foot_z.get(k).map_or(f64::NAN, |z| z[i])),
                color: COLORS[i],
                dash: None,
            },
            Line {
                name: format!("stance level {:.3} m", level),
                points: vec![(x.start, level), (x.end, level)],
                color: STANCE_LEVEL,
                dash: Some((8, 5)),
            },
        ];
        panel(area, &format!("{} foot height", FEET[i]), "m", x.clone(), &lines)?;
    }
    gantt(&panels[4], tr, &idx, x)
}

/// The planned stance of each foot as bars on its own row (FL on top), like `perturb_stance.png`.
fn gantt(area: &Area<'_>, tr: &WalkTrace, idx: &Range<usize>, x: Range<f64>) -> Result<(), Err> {
    let (w, _) = area.dim_in_pixel();
    let (plot, legend) = area.split_horizontally(w.saturating_sub(LEGEND_W));
    // the row of foot i spans [3 − i, 4 − i] (FL on top)
    let mut c = ChartBuilder::on(&plot)
        .caption("Planned stance (bars)", ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(64)
        .build_cartesian_2d(x.clone(), 0.0..4.0)?;
    c.configure_mesh()
        .x_desc("time (s)")
        .label_style(("sans-serif", 13))
        .y_labels(0)
        .disable_y_mesh()
        .light_line_style(GRID_LIGHT)
        .bold_line_style(GRID_BOLD)
        .draw()?;
    let t = tr.t.get(idx.clone()).unwrap_or(&[]);
    for foot in 0..4 {
        let row = 3.0 - foot as f64;
        let stance = tr.stance.get(idx.clone()).unwrap_or(&[]).iter().map(|s| s[foot]);
        let bars = stance_intervals(t, stance);
        let color = COLORS[foot].filled();
        c.draw_series(bars.into_iter().map(|(a, b)| Rectangle::new([(a, row + 0.15), (b, row + 0.85)], color)))?;
    }
    // the feet's names left of their rows, where the other panels have their y labels
    let base = plot.get_base_pixel();
    for (foot, name) in FEET.iter().enumerate() {
        let (px, py) = c.backend_coord(&(x.start, 3.5 - foot as f64));
        plot.draw(&Text::new(name.to_string(), (px - base.0 - 34, py - base.1 - 8), ("sans-serif", 15).into_font()))?;
    }
    legend.draw(&Text::new("bar: foot planned", (10, 32), ("sans-serif", 14).into_font()))?;
    legend.draw(&Text::new("in stance", (10, 50), ("sans-serif", 14).into_font()))?;
    Ok(())
}

/// `forces.png`: the normal force of each foot in its own panel, measured (the simulator, solid,
/// the foot's colour) and planned (the MPC, black dashes), over the last [`STEP_WINDOW_S`] seconds.
pub fn draw_forces(root: &Area<'_>, tr: &WalkTrace) -> Result<(), Err> {
    let idx = window(&tr.t, STEP_WINDOW_S);
    let x = time_range(&tr.t, &idx);
    let title = format!("Normal contact forces: measured and planned, {}", window_words(&x));
    let panels = titled(root, &title)?.split_evenly((4, 1));
    for (i, area) in panels.iter().enumerate() {
        let lines = [
            Line {
                name: format!("{} measured", FEET[i]),
                points: series(&tr.t, &idx, |k| tr.fz.get(k).map_or(f64::NAN, |f| f[i])),
                color: COLORS[i],
                dash: None,
            },
            Line {
                name: format!("{} planned (MPC)", FEET[i]),
                points: series(&tr.t, &idx, |k| tr.plan_fz.get(k).map_or(f64::NAN, |f| f[i])),
                color: BLACK,
                dash: Some((7, 5)),
            },
        ];
        panel(area, &format!("{} normal force", FEET[i]), "N", x.clone(), &lines)?;
    }
    Ok(())
}

/// `velocity.png`: the linear velocities (m/s, heading frame) over the yaw rate (rad/s), each
/// measurement in colour and its command in black dashes, over the whole run.
pub fn draw_velocity(root: &Area<'_>, tr: &WalkTrace) -> Result<(), Err> {
    let idx = 0..tr.t.len();
    let x = time_range(&tr.t, &idx);
    let panels = titled(root, "Base velocity (heading frame) and command")?.split_evenly((2, 1));
    let get = |v: &[[f64; 3]], k: usize, n: usize| v.get(k).map_or(f64::NAN, |x| x[n]);
    let line = |name: &str, v: &[[f64; 3]], n: usize, color: RGBColor, dash: Option<(i32, i32)>| Line {
        name: name.to_string(),
        points: series(&tr.t, &idx, |k| get(v, k, n)),
        color,
        dash,
    };
    let linear = [
        line("vx", &tr.vel, 0, COLORS[0], None),
        line("vy", &tr.vel, 1, COLORS[1], None),
        line("vx command", &tr.cmd, 0, BLACK, Some((10, 6))),
        line("vy command", &tr.cmd, 1, BLACK, Some((3, 4))),
    ];
    panel(&panels[0], "Linear velocity", "m/s", x.clone(), &linear)?;
    let yaw = [line("ωz", &tr.vel, 2, COLORS[2], None), line("ωz command", &tr.cmd, 2, BLACK, Some((10, 6)))];
    panel(&panels[1], "Yaw rate", "rad/s", x, &yaw)
}

/// `orientation.png`: roll, pitch and yaw of the base over the whole run.
pub fn draw_orientation(root: &Area<'_>, tr: &WalkTrace) -> Result<(), Err> {
    let idx = 0..tr.t.len();
    let x = time_range(&tr.t, &idx);
    let area = titled(root, "Base orientation")?;
    let lines: Vec<Line> = ["roll", "pitch", "yaw"]
        .iter()
        .enumerate()
        .map(|(n, name)| Line {
            name: name.to_string(),
            points: series(&tr.t, &idx, |k| tr.rpy.get(k).map_or(f64::NAN, |r| r[n])),
            color: COLORS[n],
            dash: None,
        })
        .collect();
    panel(&area, "Roll, pitch, yaw", "rad", x, &lines)
}
