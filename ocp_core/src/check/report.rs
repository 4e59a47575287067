//! Reports of the derivative checker.

use std::fmt;

/// Comparison of one analytic block against its finite-difference estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockReport {
    /// Block name (`"Fx"`, `"Lxu"`, `"Jdiff/x0"`, …).
    pub name: String,
    /// Rows × columns.
    pub shape: (usize, usize),
    /// `max |analytic − numeric|`.
    pub max_abs_error: f64,
    /// `max |analytic − numeric| / (1 + |numeric|)`.
    pub max_rel_error: f64,
    /// Entry with the largest absolute error.
    pub worst: (usize, usize),
    /// Analytic value at the worst entry.
    pub analytic: f64,
    /// Numeric value at the worst entry.
    pub numeric: f64,
    /// Tolerance on the absolute error.
    pub tolerance: f64,
    /// The first entry whose analytic or numeric value is NaN or infinite (the block fails).
    pub non_finite: Option<NonFiniteEntry>,
}

/// An entry of a checked block that is not a finite number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonFiniteEntry {
    /// (row, column) in the block.
    pub entry: (usize, usize),
    /// The analytic value there.
    pub analytic: f64,
    /// The finite-difference value there.
    pub numeric: f64,
}

impl BlockReport {
    /// Compares two column-major blocks of shape `(rows, cols)`.
    pub fn compare(name: &str, rows: usize, cols: usize, analytic: &[f64], numeric: &[f64], tolerance: f64) -> Self {
        let mut r = BlockReport {
            name: name.to_string(),
            shape: (rows, cols),
            max_abs_error: 0.0,
            max_rel_error: 0.0,
            worst: (0, 0),
            analytic: analytic.first().copied().unwrap_or(0.0),
            numeric: numeric.first().copied().unwrap_or(0.0),
            tolerance,
            non_finite: None,
        };
        let at = |k: usize| (k % rows.max(1), k / rows.max(1));
        for (k, (a, n)) in analytic.iter().zip(numeric).enumerate() {
            if r.non_finite.is_none() && !(a.is_finite() && n.is_finite()) {
                r.non_finite = Some(NonFiniteEntry { entry: at(k), analytic: *a, numeric: *n });
            }
            let e = (a - n).abs();
            let e = if e.is_nan() { f64::INFINITY } else { e };
            if e > r.max_abs_error {
                r.max_abs_error = e;
                r.worst = at(k);
                r.analytic = *a;
                r.numeric = *n;
            }
            r.max_rel_error = r.max_rel_error.max(e / (1.0 + n.abs()));
        }
        r
    }
    /// True when every entry is finite and the largest error is within the (finite) tolerance.
    pub fn passed(&self) -> bool {
        self.non_finite.is_none() && self.tolerance.is_finite() && self.max_abs_error <= self.tolerance
    }
}

/// All block comparisons for one model or state at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// What was checked (the model's name).
    pub subject: String,
    /// One entry per block.
    pub blocks: Vec<BlockReport>,
}

impl CheckReport {
    /// True when every block passed.
    pub fn passed(&self) -> bool {
        self.blocks.iter().all(BlockReport::passed)
    }
    /// The blocks that failed.
    pub fn failures(&self) -> impl Iterator<Item = &BlockReport> {
        self.blocks.iter().filter(|b| !b.passed())
    }
    /// The block named `name`, if it was checked.
    pub fn block(&self, name: &str) -> Option<&BlockReport> {
        self.blocks.iter().find(|b| b.name == name)
    }
    /// Panics with the report's table when a block failed (for use in tests).
    #[track_caller]
    pub fn assert_passed(&self) {
        if !self.passed() {
            panic!("derivative check failed\n{self}");
        }
    }
}

impl fmt::Display for CheckReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "derivative check of {}", self.subject)?;
        writeln!(
            f,
            "{:<20} {:>7} {:>11} {:>11} {:>11} {:>9} {:>13} {:>13}  result",
            "block", "shape", "max abs", "max rel", "tolerance", "worst", "analytic", "numeric"
        )?;
        for b in &self.blocks {
            if let Some(e) = b.non_finite {
                writeln!(
                    f,
                    "{:<20} {:>7} FAILED: entry ({},{}) is not finite (analytic {:e}, numeric {:e})",
                    b.name,
                    format!("{}x{}", b.shape.0, b.shape.1),
                    e.entry.0,
                    e.entry.1,
                    e.analytic,
                    e.numeric
                )?;
                continue;
            }
            writeln!(
                f,
                "{:<20} {:>7} {:>11.3e} {:>11.3e} {:>11.3e} {:>9} {:>13.6e} {:>13.6e}  {}",
                b.name,
                format!("{}x{}", b.shape.0, b.shape.1),
                b.max_abs_error,
                b.max_rel_error,
                b.tolerance,
                format!("({},{})", b.worst.0, b.worst.1),
                b.analytic,
                b.numeric,
                if b.passed() { "ok" } else { "FAILED" }
            )?;
        }
        Ok(())
    }
}
