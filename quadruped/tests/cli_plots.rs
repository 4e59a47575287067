//! The walk's figures read at a glance: one panel per foot (no foot hides another), the stance
//! diagram as bars on rows of its own, planned forces and commands in black dashes over the
//! coloured measurements, linear velocity and yaw rate on separate axes, legends beside the data.

use plotters::prelude::*;
use quadruped::cli::plots::{WalkTrace, COLORS};
use quadruped::cli::walk_plots::{
    draw_feet, draw_forces, draw_velocity, stance_intervals, window, FEET_SIZE, FORCES_SIZE, LEGEND_W, TITLE_H,
    VELOCITY_SIZE,
};
use std::process::Command;

/// A trot-like trace of 3 s: FL and HR move together, as do FR and HL (the diagonal pairs that hid
/// each other in the single chart); `planned` false leaves the planned forces out.
fn trace(planned: bool) -> WalkTrace {
    let mut tr = WalkTrace::default();
    for k in 0..300 {
        let t = k as f64 * 0.01;
        let phase = (t / 0.32).fract();
        let first = phase < 0.5; // FL + HR in stance
        let swing = |on: bool, p: f64| if on { 0.016 } else { 0.016 + 0.05 * (std::f64::consts::PI * p).sin() };
        let p = (phase * 2.0).fract();
        let z = [swing(first, p), swing(!first, p), swing(!first, p), swing(first, p)];
        let stance = [first, !first, !first, first];
        let f = |s: bool| if s { 12.0 + 3.0 * (20.0 * t).sin() } else { 0.0 };
        let pf = |s: bool| {
            if !planned {
                f64::NAN
            } else if s {
                12.0
            } else {
                0.0
            }
        };
        tr.t.push(t);
        tr.vel.push([0.3 * t / 3.0 + 0.02 * (30.0 * t).sin(), 0.03 * (20.0 * t).sin(), 0.2 * (40.0 * t).sin()]);
        tr.cmd.push([0.3 * t / 3.0, 0.0, 0.0]);
        tr.rpy.push([0.0; 3]);
        tr.foot_z.push(z);
        tr.stance.push(stance);
        tr.fz.push(stance.map(f));
        tr.plan_fz.push(stance.map(pf));
    }
    tr
}

type Figure = fn(&quadruped::cli::plots::Area<'_>, &WalkTrace) -> Result<(), quadruped::cli::plots::Err>;

/// Draws `figure` into an RGB buffer of `size`.
fn render(figure: Figure, tr: &WalkTrace, size: (u32, u32)) -> Vec<u8> {
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).unwrap();
        figure(&root, tr).unwrap();
        root.present().unwrap();
    }
    buf
}

/// Pixels of exactly `color` in rows `rows` and columns `cols`.
fn count(buf: &[u8], width: u32, rows: std::ops::Range<u32>, cols: std::ops::Range<u32>, color: RGBColor) -> usize {
    let mut n = 0;
    for y in rows {
        for x in cols.clone() {
            let i = ((y * width + x) * 3) as usize;
            n += usize::from(buf[i..i + 3] == [color.0, color.1, color.2]);
        }
    }
    n
}

fn band(k: u32, height: u32) -> std::ops::Range<u32> {
    TITLE_H + k * height..TITLE_H + (k + 1) * height
}

#[test]
fn every_foot_has_its_own_panel_and_the_stance_diagram_its_own_rows() {
    let (w, h) = FEET_SIZE;
    let panel = (h - TITLE_H) / 5;
    let buf = render(draw_feet, &trace(true), FEET_SIZE);
    let data = 0..w - LEGEND_W;
    for foot in 0..4u32 {
        for other in 0..4u32 {
            let n = count(&buf, w, band(foot, panel), data.clone(), COLORS[other as usize]);
            if other == foot {
                assert!(n > 300, "foot {foot}: its height is hardly drawn ({n} px)");
            } else {
                assert_eq!(n, 0, "the panel of foot {foot} shows foot {other}");
            }
        }
    }
    // the Gantt chart: filled bars of every foot, and nothing of it in the height panels' axes
    for foot in 0..4 {
        let n = count(&buf, w, band(4, panel), data.clone(), COLORS[foot]);
        assert!(n > 3000, "stance bars of foot {foot}: {n} px");
    }
}

#[test]
fn forces_have_one_panel_per_foot_with_the_plan_in_black_dashes() {
    let (w, h) = FORCES_SIZE;
    let panel = (h - TITLE_H) / 4;
    let with = render(draw_forces, &trace(true), FORCES_SIZE);
    let without = render(draw_forces, &trace(false), FORCES_SIZE);
    let data = 0..w - LEGEND_W;
    for foot in 0..4u32 {
        for other in 0..4u32 {
            let n = count(&with, w, band(foot, panel), data.clone(), COLORS[other as usize]);
            assert_eq!(n > 0, other == foot, "forces panel {foot}, colour of foot {other}: {n} px");
        }
        let black = |b: &[u8]| count(b, w, band(foot, panel), data.clone(), BLACK);
        assert!(black(&with) > black(&without) + 300, "foot {foot}: the planned force is not drawn in black");
    }
}

#[test]
fn velocity_and_yaw_rate_have_their_own_axes_and_the_legend_is_beside_them() {
    let (w, h) = VELOCITY_SIZE;
    let panel = (h - TITLE_H) / 2;
    let buf = render(draw_velocity, &trace(true), VELOCITY_SIZE);
    let data = 0..w - LEGEND_W;
    let n = |k: u32, c: usize| count(&buf, w, band(k, panel), data.clone(), COLORS[c]);
    assert!(n(0, 0) > 300 && n(0, 1) > 300 && n(0, 2) == 0, "linear panel: {} {} {}", n(0, 0), n(0, 1), n(0, 2));
    assert!(n(1, 2) > 300 && n(1, 0) == 0 && n(1, 1) == 0, "yaw panel: {} {} {}", n(1, 0), n(1, 1), n(1, 2));
    for (k, c) in [(0, 0), (0, 1), (1, 2)] {
        let legend = count(&buf, w, band(k, panel), w - LEGEND_W..w, COLORS[c]);
        assert!(legend > 20, "no legend sample of colour {c} beside panel {k}");
    }
}

#[test]
fn windows_and_stance_bars() {
    let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
    assert_eq!(window(&t, 2.0), 80..101);
    assert_eq!(window(&t, 50.0), 0..101);
    assert_eq!(window(&[], 2.0), 0..0);
    let s = [false, true, true, false, true];
    assert_eq!(stance_intervals(&t[..5], s), vec![(0.1, 0.30000000000000004), (0.4, 0.4)]);
}

/// The written PNGs are the multi-panel figures (the single charts were 1000 × 420).
#[test]
fn the_walk_writes_the_multi_panel_figures() {
    let dir = std::env::temp_dir().join(format!("ocp-cli-plots-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_quadruped"))
        .args(["walk", "--duration", "2.5", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for (png, height) in [("feet.png", 1150), ("forces.png", 930), ("velocity.png", 650)] {
        let bytes = std::fs::read(dir.join(png)).unwrap();
        // IHDR: width and height, big-endian, at bytes 16..24
        let h = u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]);
        assert_eq!(h, height, "{png} is {h} px tall");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
