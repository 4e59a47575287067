//! The viable operating region (paper §IX-B, Figs. 3–4): a grid of velocity commands in one
//! plane, one closed-loop run per cell, a cell viable when it passes the sweep's success test
//! ([`Success`]).
//!
//! The default test is stricter than the original code's: the robot must not fall **and** its mean
//! velocity over a steady window must match the command; the original counted a run as a success
//! when the simulation reached its last tick ([`Success::Original`], with [`Ramp::Original`] for
//! its ramp too; [`super::criteria`] gives the original's rules).

use super::criteria::{Ramp, Success};
use crate::closed_loop::{run, LoopConfig, LoopError};
use crate::mpc::OcpKind;
use crate::planning::BaseVelocity;
use crate::sim::SimKind;
use rayon::prelude::*;
use serde::Serialize;

/// A plane of velocity commands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Plane {
    /// `(vx, vy)` with `ωz = 0`, both in `[−1, 1]` m/s (Fig. 3).
    VxVy,
    /// `(vx, ωz)` with `vy = 0`: `vx ∈ [−1, 1]` m/s, `ωz ∈ [−2.7, 2.7]` rad/s (Fig. 4).
    VxWz,
}

impl Plane {
    /// Both planes.
    pub const ALL: [Plane; 2] = [Plane::VxVy, Plane::VxWz];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Plane::VxVy => "vx-vy",
            Plane::VxWz => "vx-wz",
        }
    }

    /// Parses a CLI name.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == s)
    }

    /// Ranges of the first (`vx`) and second axis.
    pub fn ranges(self) -> [(f64, f64); 2] {
        match self {
            Plane::VxVy => [(-1.0, 1.0), (-1.0, 1.0)],
            Plane::VxWz => [(-1.0, 1.0), (-2.7, 2.7)],
        }
    }

    /// Axis labels.
    pub fn labels(self) -> [&'static str; 2] {
        match self {
            Plane::VxVy => ["vx (m/s)", "vy (m/s)"],
            Plane::VxWz => ["vx (m/s)", "ωz (rad/s)"],
        }
    }

    /// The command of the point `(a, b)` of the plane.
    pub fn command(self, a: f64, b: f64) -> BaseVelocity {
        match self {
            Plane::VxVy => BaseVelocity::new(a, b, 0.0),
            Plane::VxWz => BaseVelocity::new(a, 0.0, b),
        }
    }
}

/// How the sweep runs and judges each cell.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionSettings {
    /// Points per axis (the original: 29, so 841 cells per plane). At least 2.
    pub grid: usize,
    /// The command ramp. Default [`Ramp::Default`]: from 0.5 s at 0.5 m/s² and 1.35 rad/s² (every
    /// corner reached in 2 s; the original's 0.1 m/s² would need 10 s at |vx| = 1). Set it with
    /// [`RegionSettings::with_ramp`], which sets [`Self::steady`] to the ramp's window.
    pub ramp: Ramp,
    /// Length (s) of the steady window, after the ramp and [`crate::closed_loop::SETTLING_TIME`];
    /// each run ends with it. Default 2 ([`Ramp::steady`]; 1.54 under the original's ramp, whose
    /// runs went on 2.04 s after the ramp).
    pub steady: f64,
    /// Largest `|mean v_xy − v_cmd|` (m/s) over the window. Default 0.1.
    pub velocity_tolerance: f64,
    /// Largest `|mean ωz − ωz_cmd|` (rad/s) over the window. Default 0.2.
    pub yaw_rate_tolerance: f64,
    /// The test that makes a cell viable ([`RegionCell::viable`], the counts, the figures).
    /// Default [`Success::Strict`].
    pub success: Success,
    /// The simulator of every cell. Default: the built-in one.
    pub simulator: SimKind,
}

impl Default for RegionSettings {
    fn default() -> Self {
        Self {
            grid: 29,
            ramp: Ramp::Default,
            steady: Ramp::Default.steady(),
            velocity_tolerance: 0.1,
            yaw_rate_tolerance: 0.2,
            success: Success::Strict,
            simulator: SimKind::Builtin,
        }
    }
}

impl RegionSettings {
    /// These settings with the ramp `ramp` and its steady window ([`Ramp::steady`]).
    pub fn with_ramp(self, ramp: Ramp) -> Self {
        Self { ramp, steady: ramp.steady(), ..self }
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LoopError> {
        if !self.simulator.available() {
            return Err(LoopError(crate::sim::MUJOCO_MISSING.into()));
        }
        if self.grid < 2 {
            return Err(LoopError(format!("the grid needs at least 2 points per axis, got {}", self.grid)));
        }
        if let Ramp::Linear(a) = self.ramp {
            if !(a.is_finite() && a > 0.0) {
                return Err(LoopError(format!("the ramp's acceleration must be positive and finite, got {a} m/s²")));
            }
        }
        for (name, v) in [
            ("steady", self.steady),
            ("velocity_tolerance", self.velocity_tolerance),
            ("yaw_rate_tolerance", self.yaw_rate_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(LoopError(format!("{name} must be positive and finite, got {v}")));
            }
        }
        Ok(())
    }

    /// The value of grid point `i` on an axis `[lo, hi]` (`linspace`).
    pub fn axis_value(&self, (lo, hi): (f64, f64), i: usize) -> f64 {
        lo + (hi - lo) * i as f64 / (self.grid - 1) as f64
    }
}

/// One cell's run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegionCell {
    /// The OCP.
    pub ocp: &'static str,
    /// The plane.
    pub plane: &'static str,
    /// Index on the first axis (`vx`).
    pub i: usize,
    /// Index on the second axis (`vy` or `ωz`).
    pub j: usize,
    /// The command `(vx, vy, ωz)`.
    pub command: [f64; 3],
    /// Whether the robot fell (or the controller failed).
    pub fell: bool,
    /// Why the controller stopped the run, if it did.
    pub failure: Option<String>,
    /// Simulated time reached (s).
    pub time: f64,
    /// Mean `(vx, vy, ωz)` over the steady window (heading frame; NaN if not reached).
    pub mean: [f64; 3],
    /// Whether the run passes the sweep's success test ([`RegionSettings::success`]); the
    /// original's test is `!fell`.
    pub viable: bool,
}

/// The counts of one OCP in one plane (the `--json` object).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegionCount {
    /// The OCP.
    pub ocp: &'static str,
    /// The plane.
    pub plane: &'static str,
    /// Points per axis.
    pub grid: usize,
    /// Viable cells (under the sweep's success test).
    pub viable: usize,
    /// Cells (`grid²`).
    pub total: usize,
}

/// Runs one cell: the command of grid point `(i, j)` ramped by [`RegionSettings::ramp`], the run
/// going on [`RegionSettings::steady`] seconds past the ramp and the settling time, the cell
/// viable when it passes [`RegionSettings::success`] ([`Success::judge`]).
pub fn run_cell(ocp: OcpKind, plane: Plane, i: usize, j: usize, s: &RegionSettings) -> Result<RegionCell, LoopError> {
    let [ra, rb] = plane.ranges();
    let command = plane.command(s.axis_value(ra, i), s.axis_value(rb, j));
    let mut cfg = LoopConfig::trot(ocp, 0.0, 1.0)?;
    (cfg.command, cfg.ramp) = (command, s.ramp.params());
    let steady_from = cfg.steady_from()?;
    cfg.duration = steady_from + s.steady;
    cfg.simulator = s.simulator;
    let m = run(&cfg)?;
    let mut cell = RegionCell {
        ocp: ocp.name(),
        plane: plane.name(),
        i,
        j,
        command: [command.vx, command.vy, command.wz],
        fell: m.fell,
        failure: m.failure,
        time: m.time,
        mean: [m.vx_mean, m.vy_mean, m.wz_mean],
        viable: false,
    };
    cell.viable = s.success.judge(&cell, s);
    Ok(cell)
}

/// Runs every cell of `plane` for every OCP of `ocps` in parallel (rayon, whatever the thread
/// count the results are the same: each run is deterministic and independent), calling
/// `progress` after each run. Cells come back ordered by OCP, then `i`, then `j`.
pub fn run_region(
    ocps: &[OcpKind],
    plane: Plane,
    settings: &RegionSettings,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<RegionCell>, LoopError> {
    settings.validate()?;
    let g = settings.grid;
    let jobs: Vec<(OcpKind, usize, usize)> =
        ocps.iter().flat_map(|&o| (0..g).flat_map(move |i| (0..g).map(move |j| (o, i, j)))).collect();
    jobs.par_iter()
        .map(|&(o, i, j)| {
            let c = run_cell(o, plane, i, j, settings);
            progress();
            c
        })
        .collect()
}

/// Viable counts per OCP, in the order of `ocps`.
pub fn count(cells: &[RegionCell], ocps: &[OcpKind], plane: Plane, grid: usize) -> Vec<RegionCount> {
    ocps.iter()
        .map(|o| RegionCount {
            ocp: o.name(),
            plane: plane.name(),
            grid,
            viable: cells.iter().filter(|c| c.ocp == o.name() && c.plane == plane.name() && c.viable).count(),
            total: grid * grid,
        })
        .collect()
}

/// The contiguous viable interval containing 0 along each axis through the origin (the "axis
/// extents" of facts §7): `[(vx_min, vx_max), (b_min, b_max)]`, `None` when the origin cell itself is
/// not viable. Needs an odd grid (a point at 0).
pub fn axis_extents(cells: &[RegionCell], ocp: OcpKind, plane: Plane, s: &RegionSettings) -> Option<[(f64, f64); 2]> {
    let g = s.grid;
    if g.is_multiple_of(2) {
        return None;
    }
    let mid = g / 2;
    let ok = |i: usize, j: usize| {
        cells.iter().any(|c| c.ocp == ocp.name() && c.plane == plane.name() && c.i == i && c.j == j && c.viable)
    };
    if !ok(mid, mid) {
        return None;
    }
    let ranges = plane.ranges();
    let extent = |along_first: bool| {
        let at = |k: usize| if along_first { ok(k, mid) } else { ok(mid, k) };
        let (mut lo, mut hi) = (mid, mid);
        while lo > 0 && at(lo - 1) {
            lo -= 1;
        }
        while hi + 1 < g && at(hi + 1) {
            hi += 1;
        }
        let r = if along_first { ranges[0] } else { ranges[1] };
        (s.axis_value(r, lo), s.axis_value(r, hi))
    };
    Some([extent(true), extent(false)])
}

/// The cells as CSV (one header line, one row per cell).
pub fn to_csv(cells: &[RegionCell]) -> String {
    let mut out = String::from("ocp,plane,i,j,vx,vy,wz,fell,time,vx_mean,vy_mean,wz_mean,viable,failure\n");
    for c in cells {
        out.push_str(&format!(
            "{},{},{},{},{:.4},{:.4},{:.4},{},{:.3},{:.4},{:.4},{:.4},{},\"{}\"\n",
            c.ocp,
            c.plane,
            c.i,
            c.j,
            c.command[0],
            c.command[1],
            c.command[2],
            c.fell as u8,
            c.time,
            c.mean[0],
            c.mean[1],
            c.mean[2],
            c.viable as u8,
            c.failure.as_deref().unwrap_or("").replace('"', "'")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(i: usize, j: usize, viable: bool) -> RegionCell {
        RegionCell {
            ocp: "linear",
            plane: "vx-vy",
            i,
            j,
            command: [0.0; 3],
            fell: !viable,
            failure: None,
            time: 1.0,
            mean: [0.0; 3],
            viable,
        }
    }

    #[test]
    fn axis_extents_follow_the_contiguous_viable_run_through_the_origin() {
        let s = RegionSettings { grid: 5, ..RegionSettings::default() };
        // along vx (j = 2): i = 1..=4 viable; along vy (i = 2): the origin, and j = 0 beyond a gap
        let mut cells = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                let v = (j == 2 && (1..=4).contains(&i)) || (i == 2 && (j == 2 || j == 0));
                cells.push(cell(i, j, v));
            }
        }
        let e = axis_extents(&cells, OcpKind::Linear, Plane::VxVy, &s).unwrap();
        assert_eq!(e[0], (-0.5, 1.0));
        // along vy only the origin (j = 0 is viable but not connected)
        assert_eq!(e[1], (0.0, 0.0));
        assert_eq!(count(&cells, &[OcpKind::Linear], Plane::VxVy, 5)[0].viable, 5);
    }

    #[test]
    fn grid_values_are_linspace_and_bad_settings_fail() {
        let s = RegionSettings::default();
        assert_eq!(s.axis_value((-1.0, 1.0), 0), -1.0);
        assert_eq!(s.axis_value((-1.0, 1.0), 28), 1.0);
        assert!((s.axis_value((-2.7, 2.7), 14)).abs() < 1e-12);
        assert!(RegionSettings { grid: 1, ..RegionSettings::default() }.validate().is_err());
        assert!(RegionSettings { steady: 0.0, ..RegionSettings::default() }.validate().is_err());
    }
}
