//! PNG plots of a walk (plotters, bitmap backend, DejaVu Sans embedded: no system font libraries).

use super::output::{OutputError, Outputs};
use plotters::prelude::*;
use std::sync::Once;

/// The series of a walk, one entry per logged tick.
#[derive(Debug, Default, Clone)]
pub struct WalkTrace {
    /// Time (s).
    pub t: Vec<f64>,
    /// Base velocity `(vx, vy)` in the heading frame (the command's) and the yaw rate.
    pub vel: Vec<[f64; 3]>,
    /// Commanded `(vx, vy, ωz)`.
    pub cmd: Vec<[f64; 3]>,
    /// Base roll, pitch, yaw.
    pub rpy: Vec<[f64; 3]>,
    /// Foot contact-point heights.
    pub foot_z: Vec<[f64; 4]>,
    /// Planned stance flags.
    pub stance: Vec<[bool; 4]>,
    /// Simulated normal forces.
    pub fz: Vec<[f64; 4]>,
    /// Planned normal forces.
    pub plan_fz: Vec<[f64; 4]>,
}

const FEET: [&str; 4] = ["FL", "FR", "HL", "HR"];
pub(crate) const COLORS: [RGBColor; 4] =
    [RGBColor(31, 119, 180), RGBColor(255, 127, 14), RGBColor(44, 160, 44), RGBColor(214, 39, 40)];

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

pub(crate) type Err = Box<dyn std::error::Error>;

/// Draws the PNG `name` of `size` pixels with `draw` on a white canvas (font registered) into
/// the output set `out` (its temporary file until the set is committed).
pub(crate) fn draw_png(
    out: &mut Outputs,
    name: &str,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>) -> Result<(), Err>,
) -> Result<(), OutputError> {
    register_font();
    out.draw(name, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
        Ok(())
    })
}

/// One chart of several named series `(name, values, colour, dashed)` against time, drawn as the
/// PNG `name` of the output set `out`.
pub(crate) fn chart(
    out: &mut Outputs,
    name: &str,
    title: &str,
    ylabel: &str,
    t: &[f64],
    series: &[(String, Vec<f64>, RGBColor, bool)],
) -> Result<(), OutputError> {
    draw_png(out, name, (1000, 420), |root| {
        let (t0, t1) = (t.first().copied().unwrap_or(0.0), t.last().copied().unwrap_or(1.0).max(1e-3));
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, v, _, _) in series {
            for &y in v {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (0.0, 1.0);
        }
        let pad = ((hi - lo) * 0.08).max(1e-3);
        let mut c = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))?;
        c.configure_mesh().x_desc("time (s)").y_desc(ylabel).label_style(("sans-serif", 14)).draw()?;
        for (name, v, color, dashed) in series {
            let pts = t.iter().copied().zip(v.iter().copied());
            let style = ShapeStyle { color: color.to_rgba(), filled: false, stroke_width: if *dashed { 1 } else { 2 } };
            c.draw_series(LineSeries::new(pts, style))?
                .label(name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
        Ok(())
    })
}

/// Writes `velocity.png`, `orientation.png`, `feet.png` (heights, and the stance diagram as
/// offset bars) and `forces.png` into the output set `out`.
pub fn write_plots(out: &mut Outputs, tr: &WalkTrace) -> Result<(), OutputError> {
    let col = |f: &dyn Fn(usize) -> f64| (0..tr.t.len()).map(f).collect::<Vec<f64>>();
    chart(
        out,
        "velocity.png",
        "Base velocity and command",
        "m/s, rad/s",
        &tr.t,
        &[
            ("vx".into(), col(&|k| tr.vel[k][0]), COLORS[0], false),
            ("vx command".into(), col(&|k| tr.cmd[k][0]), COLORS[0], true),
            ("vy".into(), col(&|k| tr.vel[k][1]), COLORS[1], false),
            ("vy command".into(), col(&|k| tr.cmd[k][1]), COLORS[1], true),
            ("wz".into(), col(&|k| tr.vel[k][2]), COLORS[2], false),
            ("wz command".into(), col(&|k| tr.cmd[k][2]), COLORS[2], true),
        ],
    )?;
    chart(
        out,
        "orientation.png",
        "Base orientation",
        "rad",
        &tr.t,
        &[
            ("roll".into(), col(&|k| tr.rpy[k][0]), COLORS[0], false),
            ("pitch".into(), col(&|k| tr.rpy[k][1]), COLORS[1], false),
            ("yaw".into(), col(&|k| tr.rpy[k][2]), COLORS[2], false),
        ],
    )?;
    let mut feet = Vec::new();
    for i in 0..4 {
        feet.push((format!("{} height", FEET[i]), col(&|k| tr.foot_z[k][i]), COLORS[i], false));
        // the gait diagram: a bar at −0.02·(i+1) m while the foot is planned in stance
        feet.push((
            format!("{} stance", FEET[i]),
            col(&|k| if tr.stance[k][i] { -0.02 * (i as f64 + 1.0) } else { f64::NAN }),
            COLORS[i],
            true,
        ));
    }
    // NaN gaps break the stance bars into segments
    let feet: Vec<(String, Vec<f64>, RGBColor, bool)> = feet
        .into_iter()
        .map(|(n, v, c, d)| (n, v.into_iter().map(|y| if y.is_nan() { -0.1 } else { y }).collect(), c, d))
        .collect();
    chart(out, "feet.png", "Foot heights and stance (bars)", "m", &tr.t, &feet)?;
    let mut forces = Vec::new();
    for i in 0..4 {
        forces.push((format!("{} fz", FEET[i]), col(&|k| tr.fz[k][i]), COLORS[i], false));
        forces.push((format!("{} planned", FEET[i]), col(&|k| tr.plan_fz[k][i]), COLORS[i], true));
    }
    chart(out, "forces.png", "Normal contact forces: simulated and planned", "N", &tr.t, &forces)?;
    Ok(())
}
