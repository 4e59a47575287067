//! The ranges of the command-line options and their parsers: a value outside what the robot (or
//! the command) can do is refused before anything runs, with a message that names the option,
//! the range and what was given (`--vx must be within [-1.5, 1.5] m/s, got 1e9`).
//!
//! The velocity ranges are 1.5 times the study's region sweeps (vx, vy in [-1, 1] m/s, ωz in
//! [-2.7, 2.7] rad/s, `study::Plane::ranges`): a command a little beyond the largest one swept is
//! still accepted, to see the robot fail; one far beyond is a typo.

use crate::study::Ramp;
use clap::builder::TypedValueParser;
use std::fmt;

/// An interval of an option's values: `[lo, hi]`, or `(lo, hi]` when `lo` is excluded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower end.
    pub lo: f64,
    /// Upper end (included).
    pub hi: f64,
    /// Whether `lo` itself is excluded.
    pub lo_open: bool,
    /// Unit, for the messages.
    pub unit: &'static str,
}

/// Forward and lateral velocity commands (m/s).
pub const LINEAR_VELOCITY: Bounds = Bounds { lo: -1.5, hi: 1.5, lo_open: false, unit: "m/s" };
/// Yaw-rate command (rad/s).
pub const YAW_RATE: Bounds = Bounds { lo: -4.0, hi: 4.0, lo_open: false, unit: "rad/s" };
/// Simulated seconds of a walk: up to ten minutes (about 70 s of wall time).
pub const WALK_DURATION: Bounds = Bounds { lo: 0.0, hi: 600.0, lo_open: true, unit: "s" };
/// Lateral push force (N): the bisection of the largest survivable push brackets 800 N.
pub const PUSH_FORCE: Bounds = Bounds { lo: -1000.0, hi: 1000.0, lo_open: false, unit: "N" };
/// Push duration (s): the push starts at 2 s and must end before the 5 s run does.
pub const PUSH_DURATION: Bounds = Bounds { lo: 0.0, hi: 1.0, lo_open: true, unit: "s" };
/// Timed iterations of `bench` (one iteration takes 0.04–0.1 ms).
pub const TRIALS: Count = Count { lo: 1, hi: 1_000_000 };
/// Points per axis of a region grid (the original: 29).
pub const GRID: Count = Count { lo: 2, hi: 201 };
/// Linear acceleration of a region sweep's ramp (m/s²): from 20 s to |vx| = 1 m/s down to the
/// shortest ramp (0.1 s) at 10 m/s²; the original's is 0.1, the default 0.5.
pub const RAMP_ACCELERATION: Bounds = Bounds { lo: 0.05, hi: 10.0, lo_open: false, unit: "m/s²" };

impl fmt::Display for Bounds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.lo_open { "(" } else { "[" };
        write!(f, "{open}{}, {}] {}", self.lo, self.hi, self.unit)
    }
}

impl Bounds {
    /// Whether `v` is in the interval (a non-finite value never is).
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && (if self.lo_open { v > self.lo } else { v >= self.lo }) && v <= self.hi
    }

    /// `v`, or the error naming `option`; `given` is how the value was written (the user's text).
    pub fn check(&self, option: &str, v: f64, given: &str) -> Result<f64, ArgError> {
        if self.contains(v) {
            return Ok(v);
        }
        let (option, bounds, got) = (option.to_string(), *self, given.to_string());
        Err(if v.is_finite() {
            ArgError::OutOfRange { option, bounds, got }
        } else {
            ArgError::NotFinite { option, bounds, got }
        })
    }

    /// The option's help: `text`, then the range.
    pub fn help(&self, text: &str) -> String {
        format!("{text}, within {self}")
    }
}

/// An interval of whole numbers `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Count {
    /// Smallest value.
    pub lo: u64,
    /// Largest value.
    pub hi: u64,
}

impl fmt::Display for Count {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}, {}]", self.lo, self.hi)
    }
}

impl Count {
    /// `v` parsed and checked, or the error naming `option`.
    pub fn parse(&self, option: &str, v: &str) -> Result<u64, ArgError> {
        let (option, got) = (option.to_string(), v.to_string());
        let n: u64 = v.trim().parse().map_err(|_| ArgError::NotAWholeNumber {
            option: option.clone(),
            count: *self,
            got: got.clone(),
        })?;
        if (self.lo..=self.hi).contains(&n) {
            return Ok(n);
        }
        // a count that only has to be positive reads best as "at least 1" / "at most N"
        Err(if self.lo > 1 {
            ArgError::CountOutOfRange { option, count: *self, got }
        } else if n < self.lo {
            ArgError::TooSmall { option, min: self.lo, got }
        } else {
            ArgError::TooLarge { option, max: self.hi, got }
        })
    }

    /// The option's help: `text`, then the range.
    pub fn help(&self, text: &str) -> String {
        format!("{text}, within {self}")
    }
}

/// An option's value that is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ArgError {
    /// Not a number at all.
    #[error("{option} must be a number, got '{got}'")]
    NotANumber {
        /// The option, e.g. `--vx`.
        option: String,
        /// What was given.
        got: String,
    },
    /// A number, but NaN or infinite.
    #[error("{option} must be a finite number within {bounds}, got {got}")]
    NotFinite {
        /// The option.
        option: String,
        /// Its range.
        bounds: Bounds,
        /// What was given.
        got: String,
    },
    /// A finite number outside the range.
    #[error("{option} must be {}, got {got}", describe(bounds))]
    OutOfRange {
        /// The option.
        option: String,
        /// Its range.
        bounds: Bounds,
        /// What was given.
        got: String,
    },
    /// Not a whole number (or negative).
    #[error("{option} must be a whole number within {count}, got '{got}'")]
    NotAWholeNumber {
        /// The option.
        option: String,
        /// Its range.
        count: Count,
        /// What was given.
        got: String,
    },
    /// A count below its smallest value.
    #[error("{option} must be at least {min}, got {got}")]
    TooSmall {
        /// The option.
        option: String,
        /// Smallest value.
        min: u64,
        /// What was given.
        got: String,
    },
    /// A count above its largest value.
    #[error("{option} must be at most {max}, got {got}")]
    TooLarge {
        /// The option.
        option: String,
        /// Largest value.
        max: u64,
        /// What was given.
        got: String,
    },
    /// Neither a named ramp nor a number.
    #[error("{option} must be default, original or an acceleration within {bounds}, got '{got}'")]
    NotARamp {
        /// The option.
        option: String,
        /// The range of the acceleration.
        bounds: Bounds,
        /// What was given.
        got: String,
    },
    /// A count outside its range.
    #[error("{option} must be within {count}, got {got}")]
    CountOutOfRange {
        /// The option.
        option: String,
        /// Its range.
        count: Count,
        /// What was given.
        got: String,
    },
}

/// `within [lo, hi] unit`, or for `(0, hi]`: `positive and at most hi unit`.
fn describe(b: &Bounds) -> String {
    if b.lo_open && b.lo == 0.0 {
        format!("positive and at most {} {}", b.hi, b.unit)
    } else {
        format!("within {b}")
    }
}

/// The option's name for the messages: `--long`, else its id.
fn option_name(arg: Option<&clap::Arg>) -> String {
    match arg {
        Some(a) => match a.get_long() {
            Some(l) => format!("--{l}"),
            None => a.get_id().to_string(),
        },
        None => "the value".to_string(),
    }
}

/// The usage error of `e`: `error: <e>`, the usage and the hint to `--help`.
fn usage_error(cmd: &clap::Command, e: &ArgError) -> clap::Error {
    clap::Error::raw(clap::error::ErrorKind::ValueValidation, e).format(&mut cmd.clone())
}

/// The clap parser of a real option within `Bounds`.
#[derive(Debug, Clone, Copy)]
pub struct Real(pub Bounds);

impl TypedValueParser for Real {
    type Value = f64;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<f64, clap::Error> {
        let option = option_name(arg);
        let text = value.to_string_lossy();
        let parsed = text
            .trim()
            .parse::<f64>()
            .map_err(|_| ArgError::NotANumber { option: option.clone(), got: text.to_string() });
        parsed.and_then(|v| self.0.check(&option, v, &text)).map_err(|e| usage_error(cmd, &e))
    }
}

/// The clap parser of a whole-number option within `Count`.
#[derive(Debug, Clone, Copy)]
pub struct Whole(pub Count);

impl TypedValueParser for Whole {
    type Value = u64;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<u64, clap::Error> {
        self.0.parse(&option_name(arg), &value.to_string_lossy()).map_err(|e| usage_error(cmd, &e))
    }
}

/// The clap parser of a region sweep's ramp: `default`, `original` (the original's, from 0.96 s at
/// 0.1 m/s² and 0.4 rad/s²) or a linear acceleration within [`RAMP_ACCELERATION`] (m/s², the yaw
/// rate's at 2.7 times it, from 0.5 s: [`Ramp::Linear`]).
#[derive(Debug, Clone, Copy)]
pub struct RampArg;

impl RampArg {
    /// `text` as a ramp, or the error naming `option`.
    pub fn parse(option: &str, text: &str) -> Result<Ramp, ArgError> {
        let named = |t: &str| matches!(t, "default" | "original");
        let word = text.trim();
        if !named(word) {
            let not_a_ramp =
                || ArgError::NotARamp { option: option.to_string(), bounds: RAMP_ACCELERATION, got: text.to_string() };
            let a = word.parse::<f64>().map_err(|_| not_a_ramp())?;
            RAMP_ACCELERATION.check(option, a, text)?;
        }
        // a named ramp, or an acceleration within the range (finite and positive)
        Ramp::parse(word).ok_or_else(|| ArgError::NotARamp {
            option: option.to_string(),
            bounds: RAMP_ACCELERATION,
            got: text.to_string(),
        })
    }

    /// The option's help.
    pub fn help() -> String {
        format!(
            "Ramp of the commands: default (from 0.5 s at 0.5 m/s² and 1.35 rad/s²), original (the original's: \
             from 0.96 s at 0.1 m/s² and 0.4 rad/s², runs of up to 13 s, each ending when the original's did) \
             or a linear acceleration within {RAMP_ACCELERATION} (the yaw rate's 2.7 times it, from 0.5 s)"
        )
    }
}

impl TypedValueParser for RampArg {
    type Value = Ramp;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<Ramp, clap::Error> {
        Self::parse(&option_name(arg), &value.to_string_lossy()).map_err(|e| usage_error(cmd, &e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_is_named_or_an_acceleration_within_its_range() {
        assert_eq!(RampArg::parse("--ramp", "original"), Ok(Ramp::Original));
        assert_eq!(RampArg::parse("--ramp", "default"), Ok(Ramp::Default));
        assert_eq!(RampArg::parse("--ramp", " 0.25"), Ok(Ramp::Linear(0.25)));
        assert_eq!(RampArg::parse("--ramp", "0.5"), Ok(Ramp::Default));
        let msg = |t: &str| RampArg::parse("--ramp", t).unwrap_err().to_string();
        assert_eq!(
            msg("fast"),
            "--ramp must be default, original or an acceleration within [0.05, 10] m/s², got 'fast'"
        );
        assert_eq!(msg("0"), "--ramp must be within [0.05, 10] m/s², got 0");
        assert_eq!(msg("-1"), "--ramp must be within [0.05, 10] m/s², got -1");
        assert_eq!(msg("nan"), "--ramp must be a finite number within [0.05, 10] m/s², got nan");
        assert_eq!(
            msg("Original"),
            "--ramp must be default, original or an acceleration within [0.05, 10] m/s², got 'Original'"
        );
    }
}
