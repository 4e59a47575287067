//! How a viable-region cell is run and judged: the ramp of its command ([`Ramp`]) and the test that
//! counts it as a success ([`Success`]), this project's defaults beside the original code's.
//!
//! The original code (the multi-simulation scenario script of its viable-region runs, PyBullet)
//! ramped each command from tick 960 (0.96 s) at 0.1 m/s² and 0.4 rad/s² (`β = max(|V|·10000, 100)`
//! ticks for vx, vy, `max(|ω|·2500, 100)` for ωz: [`RampParams::default`]), ran the simulation for
//! `max(|vx|·10000, |vy|·10000, |ωz|·2500) + 3000` ticks of 1 ms (`|V|` rounded to 0.1 and the
//! total to whole seconds), and counted a run as a success when its loop reached the last tick.
//! The velocity reached was never checked, and the loop ended early only when the centre of mass
//! became NaN: its `break` on a controller error (NaN feed-forward torques) left only the inner
//! loop of the tick's PD step, so that tick was not simulated and the run went on. Here a fall or
//! a controller failure ends the run; [`Success::Original`] counts the runs that neither fell nor
//! failed, which is stricter than the original's loop, which also counted runs that fell without
//! crashing the simulation.

use super::region::{Plane, RegionCell, RegionSettings};
use crate::closed_loop::SETTLING_TIME;
use crate::mpc::OcpKind;
use crate::planning::RampParams;

/// The test that makes a region cell viable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Success {
    /// This project's test: the run reached its last tick (the robot did not fall and the
    /// controller did not fail) **and** the mean velocity over the steady window is within
    /// [`RegionSettings::velocity_tolerance`] (horizontal, m/s) and
    /// [`RegionSettings::yaw_rate_tolerance`] (rad/s) of the command.
    #[default]
    Strict,
    /// The original code's test: the run reached its last tick (the robot did not fall and the
    /// controller did not fail); the velocity is not checked. (The original's loop did not stop at
    /// a fall: see the module's documentation.)
    Original,
}

impl Success {
    /// Both, in the order of the reports.
    pub const ALL: [Success; 2] = [Success::Strict, Success::Original];

    /// `"strict"` or `"original"` (the CLI's `--success` values).
    pub fn name(self) -> &'static str {
        match self {
            Success::Strict => "strict",
            Success::Original => "original",
        }
    }

    /// Parses a CLI name.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|x| x.name() == s)
    }

    /// The verdict of this test on the run of `cell` swept with the settings `s` (their
    /// tolerances). A run that did not fall reached its last tick: `fell` is set both by a fall
    /// and by a controller failure, the only two ways a run ends early. Under [`Success::Strict`]
    /// a run whose steady window was never reached (NaN means) is not a success: NaN comparisons
    /// are false.
    pub fn judge(self, cell: &RegionCell, s: &RegionSettings) -> bool {
        let survived = !cell.fell;
        match self {
            Success::Original => survived,
            Success::Strict => {
                let (c, m) = (cell.command, cell.mean);
                let verr = ((m[0] - c[0]).powi(2) + (m[1] - c[1]).powi(2)).sqrt();
                let werr = (m[2] - c[2]).abs();
                survived && verr <= s.velocity_tolerance && werr <= s.yaw_rate_tolerance
            }
        }
    }

    /// The cells of `ocp` in `plane` that pass this test (whatever test the sweep itself used).
    pub fn count(self, cells: &[RegionCell], ocp: OcpKind, plane: Plane, s: &RegionSettings) -> usize {
        cells.iter().filter(|c| c.ocp == ocp.name() && c.plane == plane.name() && self.judge(c, s)).count()
    }
}

/// This project's default ramp: linear acceleration (m/s²).
const DEFAULT_ACCELERATION: f64 = 0.5;
/// This project's default ramp: start (s).
const DEFAULT_START: f64 = 0.5;
/// The steady window (s) after [`SETTLING_TIME`] under every ramp but the original's.
pub const DEFAULT_STEADY: f64 = 2.0;
/// How long (s) the original's run went on past its longest ramp length, counted from `t = 0`:
/// its 3000 extra ticks of 1 ms. Its ramp started at 0.96 s, so it ran 2.04 s at the command.
pub const ORIGINAL_TAIL: f64 = 3.0;

/// The ramp of the commands of a region sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ramp {
    /// This project's default: from 0.5 s at 0.5 m/s² and 1.35 rad/s², so that every corner of
    /// both planes (|vx|, |vy| = 1 m/s, |ωz| = 2.7 rad/s) is reached 2 s after the start.
    Default,
    /// The original's: from 0.96 s at 0.1 m/s² and 0.4 rad/s² ([`RampParams::default`]), 10 s to
    /// reach |vx| = 1 m/s.
    Original,
    /// From 0.5 s at this linear acceleration (m/s²), the yaw rate at 2.7 times it (rad/s²) as
    /// the default does, so that both planes' corners are reached at the same time.
    Linear(f64),
}

impl Ramp {
    /// The ramp's parameters. [`Ramp::Linear`] scales the default's ramp lengths by
    /// `0.5 / acceleration`, so that `Linear(0.5)` is the default bit for bit.
    pub fn params(self) -> RampParams {
        let default = RampParams {
            start_time: DEFAULT_START,
            linear_ticks_per_unit: 2000.0,
            angular_ticks_per_unit: 2000.0 / 2.7,
            ..RampParams::default()
        };
        match self {
            Ramp::Default => default,
            Ramp::Original => RampParams::default(),
            Ramp::Linear(a) => {
                let k = DEFAULT_ACCELERATION / a;
                RampParams {
                    linear_ticks_per_unit: default.linear_ticks_per_unit * k,
                    angular_ticks_per_unit: default.angular_ticks_per_unit * k,
                    ..default
                }
            }
        }
    }

    /// The length (s) of the steady window under this ramp, after the ramp and
    /// [`SETTLING_TIME`]: [`DEFAULT_STEADY`], or under [`Ramp::Original`] what makes a run end
    /// when the original's did, [`ORIGINAL_TAIL`] after its longest ramp length counted from
    /// `t = 0` (0.96 + 0.5 + 1.54 s = 3 s after it; without the original's rounding of `|V|` to
    /// 0.1 and of the total to whole seconds, which moves its end by up to ±0.5 s).
    pub fn steady(self) -> f64 {
        match self {
            Ramp::Original => ORIGINAL_TAIL - RampParams::default().start_time - SETTLING_TIME,
            Ramp::Default | Ramp::Linear(_) => DEFAULT_STEADY,
        }
    }

    /// The CLI's `--ramp` value: `"default"`, `"original"` or the acceleration (shortest
    /// round-trip form, so that [`Ramp::parse`] gives the same ramp back).
    pub fn label(self) -> String {
        match self {
            Ramp::Default => "default".into(),
            Ramp::Original => "original".into(),
            Ramp::Linear(a) => format!("{a}"),
        }
    }

    /// Parses [`Ramp::label`]: `default`, `original` or a finite positive acceleration (m/s²);
    /// `0.5` is the default. `None` for anything else.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "default" => Some(Ramp::Default),
            "original" => Some(Ramp::Original),
            t => match t.parse::<f64>() {
                Ok(a) if a == DEFAULT_ACCELERATION => Some(Ramp::Default),
                Ok(a) if a.is_finite() && a > 0.0 => Some(Ramp::Linear(a)),
                _ => None,
            },
        }
    }

    /// The linear and angular accelerations (m/s², rad/s²).
    pub fn accelerations(self) -> (f64, f64) {
        let p = self.params();
        (1.0 / (p.linear_ticks_per_unit * p.tick), 1.0 / (p.angular_ticks_per_unit * p.tick))
    }

    /// What the report calls it: `"this project's default ramp"`, `"the original's ramp"` or
    /// `"the ramp --ramp A"`.
    pub fn describe(self) -> String {
        match self {
            Ramp::Default => "this project's default ramp".into(),
            Ramp::Original => "the original's ramp".into(),
            Ramp::Linear(a) => format!("the ramp `--ramp {a}`"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::LoopConfig;
    use crate::planning::BaseVelocity;

    fn cell(fell: bool, command: [f64; 3], mean: [f64; 3]) -> RegionCell {
        RegionCell {
            ocp: "linear",
            plane: "vx-vy",
            i: 0,
            j: 0,
            command,
            fell,
            failure: None,
            time: 5.0,
            mean,
            viable: false,
        }
    }

    #[test]
    fn the_original_test_counts_a_run_that_survives_off_the_command_and_the_strict_one_does_not() {
        let s = RegionSettings::default();
        // survived, 0.11 m/s short of the command: the original's success, not ours
        let off = cell(false, [-1.0, -1.0, 0.0], [-0.8907, -0.9956, -0.0647]);
        assert!(Success::Original.judge(&off, &s));
        assert!(!Success::Strict.judge(&off, &s));
        // on the command: both
        let on = cell(false, [1.0, 0.0, 0.0], [0.95, 0.02, 0.1]);
        assert!(Success::Original.judge(&on, &s) && Success::Strict.judge(&on, &s));
        // a yaw rate off by more than 0.2 rad/s: not strict
        assert!(!Success::Strict.judge(&cell(false, [0.0, 0.0, 2.7], [0.0, 0.0, 2.45]), &s));
        // fell (or the controller failed) on the command: neither
        let fell = cell(true, [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
        assert!(!Success::Original.judge(&fell, &s) && !Success::Strict.judge(&fell, &s));
        // no steady window (NaN means): not strict
        assert!(!Success::Strict.judge(&cell(false, [0.0; 3], [f64::NAN; 3]), &s));
        let cells = [off, on];
        assert_eq!(Success::Original.count(&cells, OcpKind::Linear, Plane::VxVy, &s), 2);
        assert_eq!(Success::Strict.count(&cells, OcpKind::Linear, Plane::VxVy, &s), 1);
        assert_eq!(Success::Strict.count(&cells, OcpKind::Linear, Plane::VxWz, &s), 0);
    }

    #[test]
    fn names_round_trip() {
        for x in Success::ALL {
            assert_eq!(Success::from_name(x.name()), Some(x));
        }
        assert_eq!(Success::from_name("lenient"), None);
        for r in [Ramp::Default, Ramp::Original, Ramp::Linear(0.25), Ramp::Linear(1.0 / 3.0)] {
            assert_eq!(Ramp::parse(&r.label()), Some(r));
        }
        assert_eq!(Ramp::parse("0.5"), Some(Ramp::Default));
        for bad in ["", "fast", "0", "-0.1", "nan", "inf"] {
            assert_eq!(Ramp::parse(bad), None, "{bad}");
        }
    }

    #[test]
    fn the_ramps_are_the_defaults_and_the_originals() {
        // the default is the sweep's ramp before `--ramp` existed, bit for bit
        let d = Ramp::Default.params();
        assert_eq!((d.start_time, d.linear_ticks_per_unit, d.angular_ticks_per_unit), (0.5, 2000.0, 2000.0 / 2.7));
        assert_eq!(Ramp::Linear(0.5).params(), d);
        assert_eq!(Ramp::Original.params(), RampParams::default());
        let (a, w) = Ramp::Original.accelerations();
        assert!((a - 0.1).abs() < 1e-12 && (w - 0.4).abs() < 1e-12);
        let (a, w) = Ramp::Linear(0.25).accelerations();
        assert!((a - 0.25).abs() < 1e-12 && (w - 0.675).abs() < 1e-12);
        assert_eq!(Ramp::Default.steady(), 2.0);
        assert_eq!(Ramp::Linear(0.1).steady(), 2.0);
    }

    #[test]
    fn under_the_original_ramp_a_run_ends_when_the_originals_did() {
        // the original's vx = 1 m/s run: 10000 + 3000 ticks; vx = 0.5, ωz = 2.7: max(5000, 6750) + 3000
        let s = RegionSettings::default().with_ramp(Ramp::Original);
        for (command, end) in [(BaseVelocity::new(1.0, 0.0, 0.0), 13.0), (BaseVelocity::new(0.5, 0.0, 2.7), 9.75)] {
            let mut cfg = LoopConfig::trot(OcpKind::Linear, 0.0, 1.0).unwrap();
            (cfg.command, cfg.ramp) = (command, s.ramp.params());
            let duration = cfg.steady_from().unwrap() + s.steady;
            assert!((duration - end).abs() < 1e-9, "{command:?}: {duration}");
        }
    }
}
