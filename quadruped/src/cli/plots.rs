//! PNG plots of a walk (plotters, bitmap backend, DejaVu Sans embedded: no system font libraries).

use super::output::{OutputError, Outputs};
use super::walk_plots::{
    draw_feet, draw_forces, draw_orientation, draw_velocity, FEET_SIZE, FORCES_SIZE, ORIENTATION_SIZE, VELOCITY_SIZE,
};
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

/// The feet, in the order of the trace's arrays.
pub const FEET: [&str; 4] = ["FL", "FR", "HL", "HR"];
/// The colours of the series: the feet, or the first quantities of a figure.
pub const COLORS: [RGBColor; 4] =
    [RGBColor(31, 119, 180), RGBColor(255, 127, 14), RGBColor(44, 160, 44), RGBColor(214, 39, 40)];

/// Registers the embedded DejaVu Sans as "sans-serif" (once).
pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

/// What drawing a figure can fail with (the plotting library's errors).
pub type Err = Box<dyn std::error::Error>;
/// The drawing area of a figure: a PNG file or an RGB buffer.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Draws the PNG `name` of `size` pixels with `draw` on a white canvas (font registered) into
/// the output set `out` (its temporary file until the set is committed).
pub(crate) fn draw_png(
    out: &mut Outputs,
    name: &str,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), Err>,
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

/// Writes `velocity.png`, `orientation.png`, `feet.png` and `forces.png` (see
/// [`super::walk_plots`]) into the output set `out`.
pub fn write_plots(out: &mut Outputs, tr: &WalkTrace) -> Result<(), OutputError> {
    draw_png(out, "velocity.png", VELOCITY_SIZE, |root| draw_velocity(root, tr))?;
    draw_png(out, "orientation.png", ORIENTATION_SIZE, |root| draw_orientation(root, tr))?;
    draw_png(out, "feet.png", FEET_SIZE, |root| draw_feet(root, tr))?;
    draw_png(out, "forces.png", FORCES_SIZE, |root| draw_forces(root, tr))
}
