//! The files of the whole-body example: per gait a trajectory CSV and plots of the base, the
//! feet and the joint torques.

use super::output::{OutputError, Outputs};
use super::plots::{chart, COLORS};
use crate::whole_body::{Trajectory, LEGS};
use plotters::style::RGBColor;

/// The names of the files written for `gait`.
pub fn file_names(gait: &str) -> [String; 4] {
    [format!("{gait}.csv"), format!("{gait}_base.png"), format!("{gait}_feet.png"), format!("{gait}_torques.png")]
}

/// Writes the files of [`file_names`] for `gait` into `out`.
pub fn write_gait(out: &mut Outputs, gait: &str, tr: &Trajectory) -> Result<(), OutputError> {
    let [csv, base, feet, torques] = file_names(gait);
    out.write(&csv, tr.to_csv().as_bytes())?;
    let axes = ["x", "y", "z"];
    let series: Vec<(String, Vec<f64>, RGBColor, bool)> = (0..3)
        .map(|i| (format!("base {}", axes[i]), tr.base.iter().map(|p| p[i]).collect(), COLORS[i], false))
        .chain((0..3).map(|i| {
            let name = ["roll", "pitch", "yaw"][i];
            (format!("{name} (rad)"), tr.rpy.iter().map(|r| r[i]).collect(), COLORS[i], true)
        }))
        .collect();
    chart(
        out,
        &base,
        &format!("{gait}: base position (solid, m) and orientation (dashed, rad)"),
        "m, rad",
        &tr.t,
        &series,
    )?;
    let mut series: Vec<(String, Vec<f64>, RGBColor, bool)> = Vec::new();
    for (l, name) in LEGS.iter().enumerate() {
        series.push((format!("{name} z"), tr.feet.iter().map(|f| f[l].z).collect(), COLORS[l], false));
        series.push((format!("{name} x"), tr.feet.iter().map(|f| f[l].x).collect(), COLORS[l], true));
    }
    chart(out, &feet, &format!("{gait}: feet height (solid) and forward position (dashed)"), "m", &tr.t, &series)?;
    // Torques of the contact nodes (impulse and terminal nodes have none: left out).
    let (mut t, mut rows) = (Vec::new(), Vec::new());
    for (k, u) in tr.torques.iter().enumerate() {
        if !u.is_empty() {
            t.push(tr.t[k]);
            rows.push(u.clone());
        }
    }
    let joints = ["HAA", "HFE", "KFE"];
    let mut series: Vec<(String, Vec<f64>, RGBColor, bool)> = Vec::new();
    for (l, leg) in LEGS.iter().enumerate() {
        for (j, joint) in joints.iter().enumerate() {
            let i = 3 * l + j;
            let values = rows.iter().map(|u| u.get(i).copied().unwrap_or(f64::NAN)).collect();
            series.push((format!("{leg}_{joint}"), values, COLORS[l], j == 2));
        }
    }
    chart(out, &torques, &format!("{gait}: joint torques (knees dashed)"), "N·m", &t, &series)
}
