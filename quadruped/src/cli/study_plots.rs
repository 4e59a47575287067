//! PNG figures of the study: viable-region boundaries per plane (Figs. 3–4) and the perturbation
//! plots (Figs. 5–6), drawn into the output set of their command.

use super::output::{OutputError, Outputs};
use super::plots::{chart, draw_png, COLORS};
use crate::mpc::OcpKind;
use crate::study::{PerturbRun, PerturbSettings, Plane, RegionCell, RegionSettings};
use plotters::prelude::*;

/// The boundary of each OCP's viable cells in `plane`: a cell edge is drawn where a viable cell meets
/// a non-viable one (or the grid's border), one colour per OCP; viable cells are lightly filled.
pub fn region_plot(
    out: &mut Outputs,
    name: &str,
    plane: Plane,
    s: &RegionSettings,
    cells: &[RegionCell],
    ocps: &[OcpKind],
) -> Result<(), OutputError> {
    let [ra, rb] = plane.ranges();
    let g = s.grid;
    let (ha, hb) = (0.5 * (ra.1 - ra.0) / (g - 1) as f64, 0.5 * (rb.1 - rb.0) / (g - 1) as f64);
    draw_png(out, name, (820, 760), |root| {
        let title = format!("Viable region, plane {} ({}×{} grid)", plane.name(), g, g);
        let mut c = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((ra.0 - ha)..(ra.1 + ha), (rb.0 - hb)..(rb.1 + hb))?;
        let [la, lb] = plane.labels();
        c.configure_mesh().x_desc(la).y_desc(lb).label_style(("sans-serif", 14)).draw()?;
        for (k, ocp) in ocps.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            let mut ok = vec![false; g * g];
            for cell in cells.iter().filter(|c| c.ocp == ocp.name() && c.plane == plane.name()) {
                ok[cell.i * g + cell.j] = cell.viable;
            }
            let at = |i: isize, j: isize| {
                i >= 0 && j >= 0 && (i as usize) < g && (j as usize) < g && ok[i as usize * g + j as usize]
            };
            let mut fills = Vec::new();
            let mut edges = Vec::new();
            // a small per-OCP offset keeps coincident boundaries visible
            let off = (k as f64 - 1.5) * 0.06;
            for i in 0..g as isize {
                for j in 0..g as isize {
                    if !at(i, j) {
                        continue;
                    }
                    let (a, b) = (s.axis_value(ra, i as usize), s.axis_value(rb, j as usize));
                    fills.push(Rectangle::new([(a - ha, b - hb), (a + ha, b + hb)], color.mix(0.08).filled()));
                    let (a0, a1, b0, b1) =
                        (a - ha * (1.0 + off), a + ha * (1.0 + off), b - hb * (1.0 + off), b + hb * (1.0 + off));
                    if !at(i - 1, j) {
                        edges.push(vec![(a0, b0), (a0, b1)]);
                    }
                    if !at(i + 1, j) {
                        edges.push(vec![(a1, b0), (a1, b1)]);
                    }
                    if !at(i, j - 1) {
                        edges.push(vec![(a0, b0), (a1, b0)]);
                    }
                    if !at(i, j + 1) {
                        edges.push(vec![(a0, b1), (a1, b1)]);
                    }
                }
            }
            c.draw_series(fills)?;
            let style = ShapeStyle { color: color.to_rgba(), filled: false, stroke_width: 2 };
            let n = ok.iter().filter(|v| **v).count();
            c.draw_series(edges.into_iter().map(|e| PathElement::new(e, style)))?
                .label(format!("{} ({n}/{})", ocp.name(), g * g))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
        Ok(())
    })
}

/// `perturb_angles.png`, `perturb_velocity.png` (both controllers overlaid, from 0.5 s before the
/// push to 2 s after) and `perturb_stance.png` (stance diagram of each controller around the push).
pub fn perturb_plots(out: &mut Outputs, runs: &[PerturbRun], s: &PerturbSettings) -> Result<(), OutputError> {
    let (t0, t1) = (s.start - 0.5, s.start + 2.0);
    let len = runs.iter().map(|r| r.trace.t.iter().filter(|t| **t <= t1).count()).min().unwrap_or(0);
    let first = runs.first().map(|r| r.trace.t.iter().take(len).filter(|t| **t < t0).count()).unwrap_or(0);
    let t: Vec<f64> = runs.first().map(|r| r.trace.t[first..len].to_vec()).unwrap_or_default();
    let mut angles = Vec::new();
    let mut vel = Vec::new();
    for (k, r) in runs.iter().enumerate() {
        let dashed = k == 1;
        let tr = &r.trace;
        for (n, name) in ["roll", "pitch"].iter().enumerate() {
            let v = tr.rpy[first..len].iter().map(|x| x[n]).collect();
            angles.push((format!("{} {name}", r.ocp), v, COLORS[n], dashed));
        }
        for (n, name) in ["vx", "vy", "wz"].iter().enumerate() {
            let v = tr.vel[first..len].iter().map(|x| x[n]).collect();
            vel.push((format!("{} {name}", r.ocp), v, COLORS[n], dashed));
        }
    }
    let title = format!("Base angles, push {:.0} N for {:.0} ms at {:.2} s", s.force, s.duration * 1e3, s.start);
    chart(out, "perturb_angles.png", &title, "rad", &t, &angles)?;
    let title = format!("Base velocity (heading frame), push {:.0} N for {:.0} ms", s.force, s.duration * 1e3);
    chart(out, "perturb_velocity.png", &title, "m/s, rad/s", &t, &vel)?;
    stance_plot(out, runs, s.start - 0.3, s.start + 1.2, s.start)
}

fn stance_plot(out: &mut Outputs, runs: &[PerturbRun], t0: f64, t1: f64, push: f64) -> Result<(), OutputError> {
    draw_png(out, "perturb_stance.png", (1000, 420), |root| {
        let rows = (runs.len() * 4) as f64;
        // the left part of the x range holds the row names
        let left = t0 - 0.3 * (t1 - t0);
        let mut c = ChartBuilder::on(root)
            .caption("Stance (bars) around the push (red line)", ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(10)
            .build_cartesian_2d(left..t1, 0.0..rows)?;
        c.configure_mesh().x_desc("time (s)").label_style(("sans-serif", 13)).disable_y_mesh().y_labels(0).draw()?;
        let names: Vec<String> =
            runs.iter().flat_map(|r| ["FL", "FR", "HL", "HR"].map(|f| format!("{} {f}", r.ocp))).collect();
        c.draw_series(names.iter().enumerate().map(|(k, n)| {
            Text::new(n.clone(), (left + 0.02 * (t1 - t0), rows - k as f64 - 0.7), ("sans-serif", 15).into_font())
        }))?;
        for (r_idx, r) in runs.iter().enumerate() {
            let tr = &r.trace;
            for foot in 0..4 {
                let row = rows - 1.0 - (r_idx * 4 + foot) as f64;
                let mut bars = Vec::new();
                let mut start: Option<f64> = None;
                for (k, st) in tr.stance.iter().enumerate() {
                    let t = tr.t[k];
                    if t < t0 || t > t1 {
                        continue;
                    }
                    match (st[foot], start) {
                        (true, None) => start = Some(t),
                        (false, Some(a)) => {
                            bars.push((a, t));
                            start = None;
                        }
                        _ => {}
                    }
                }
                if let Some(a) = start {
                    bars.push((a, tr.t.iter().copied().filter(|t| *t <= t1).fold(a, f64::max)));
                }
                let color = COLORS[foot];
                c.draw_series(
                    bars.into_iter().map(|(a, b)| Rectangle::new([(a, row + 0.15), (b, row + 0.85)], color.filled())),
                )?;
            }
        }
        c.draw_series(std::iter::once(PathElement::new(vec![(push, 0.0), (push, rows)], RED.stroke_width(2))))?;
        Ok(())
    })
}
