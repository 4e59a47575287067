//! A region sweep in deterministic parts: shard `K/N` runs the cells whose index in the
//! unsharded order (OCP, plane, `i`, `j`) is `K − 1` modulo `N`, and writes them as one part file
//! (JSON lines, full precision); merging the `N` parts gives back the unsharded cells exactly, so
//! the CSV, PNG and counts written from them are byte-identical to an unsharded run.

use super::criteria::{Ramp, Success};
use super::region::{run_cell, Plane, RegionCell, RegionSettings};
use crate::closed_loop::LoopError;
use crate::mpc::OcpKind;
use crate::sim::SimKind;
use rayon::prelude::*;
use serde_json::{json, Value};
use std::fmt;

/// Part `k` (1-based) of `n`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This part, `1 ≤ k ≤ n`.
    pub k: usize,
    /// The number of parts.
    pub n: usize,
}

impl Shard {
    /// Parses `K/N` with `1 ≤ K ≤ N`.
    pub fn parse(s: &str) -> Result<Self, ShardError> {
        let bad = || ShardError(format!("--shard must be K/N with 1 ≤ K ≤ N, got {s:?}"));
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n) = (k.trim().parse::<usize>().map_err(|_| bad())?, n.trim().parse::<usize>().map_err(|_| bad())?);
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Self { k, n })
    }
    /// Whether the cell of index `index` (unsharded order) belongs to this part.
    pub fn holds(self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
    /// The part's file name, `region.part-K-of-N.jsonl`.
    pub fn file_name(self) -> String {
        format!("region.part-{}-of-{}.jsonl", self.k, self.n)
    }
}

/// A malformed shard, part file or set of parts.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardError(pub String);

impl fmt::Display for ShardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ShardError {}

/// What a sweep covers: its OCPs and planes (in order) and its settings.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The OCPs, in the order of the sweep.
    pub ocps: Vec<OcpKind>,
    /// The planes, in the order of the sweep.
    pub planes: Vec<Plane>,
    /// Grid, ramp, success test, tolerances and simulator.
    pub settings: RegionSettings,
}

/// The header keys that name the sweep's settings a CLI run can choose, besides its OCPs and
/// planes; `settings` holds all of them (`{:?}`), so that a part of settings the CLI cannot give is
/// refused.
const SETTING_KEYS: [&str; 4] = ["grid", "success", "ramp", "simulator"];

impl SweepSpec {
    /// Every cell `(ocp, plane, i, j)` in the unsharded order.
    fn jobs(&self) -> Vec<(OcpKind, Plane, usize, usize)> {
        let g = self.settings.grid;
        let mut jobs = Vec::with_capacity(self.ocps.len() * self.planes.len() * g * g);
        for &o in &self.ocps {
            for &p in &self.planes {
                jobs.extend((0..g).flat_map(|i| (0..g).map(move |j| (o, p, i, j))));
            }
        }
        jobs
    }
    /// The header line of a part file: the spec, so parts of different sweeps are not merged.
    fn header(&self, shard: Shard) -> Value {
        let s = &self.settings;
        json!({
            "shard": [shard.k, shard.n],
            "ocps": self.ocps.iter().map(|o| o.name()).collect::<Vec<_>>(),
            "planes": self.planes.iter().map(|p| p.name()).collect::<Vec<_>>(),
            "grid": s.grid,
            "success": s.success.name(),
            "ramp": s.ramp.label(),
            "simulator": s.simulator.name(),
            "settings": format!("{s:?}"),
        })
    }
}

/// Runs the cells of `shard` in parallel, in the unsharded order.
pub fn run_shard(spec: &SweepSpec, shard: Shard, progress: &(dyn Fn() + Sync)) -> Result<Vec<RegionCell>, LoopError> {
    spec.settings.validate()?;
    let jobs: Vec<_> = spec.jobs().into_iter().enumerate().filter(|(n, _)| shard.holds(*n)).map(|(_, j)| j).collect();
    jobs.par_iter()
        .map(|&(o, p, i, j)| {
            let c = run_cell(o, p, i, j, &spec.settings);
            progress();
            c
        })
        .collect()
}

/// The part file of `cells`: the header line, then one JSON object per cell (floats at full
/// precision; a NaN mean is `null`).
pub fn part_text(spec: &SweepSpec, shard: Shard, cells: &[RegionCell]) -> Result<String, serde_json::Error> {
    let mut out = serde_json::to_string(&spec.header(shard))? + "\n";
    for c in cells {
        out += &serde_json::to_string(c)?;
        out.push('\n');
    }
    Ok(out)
}

fn field<'a>(v: &'a Value, key: &str, line: usize) -> Result<&'a Value, ShardError> {
    v.get(key).ok_or_else(|| ShardError(format!("line {line}: no field {key:?}")))
}

fn cell_from(v: &Value, line: usize) -> Result<RegionCell, ShardError> {
    let bad = |what: &str| ShardError(format!("line {line}: {what}"));
    let text = |k: &str| field(v, k, line)?.as_str().ok_or_else(|| bad(&format!("{k} is not a string")));
    let index =
        |k: &str| field(v, k, line)?.as_u64().map(|x| x as usize).ok_or_else(|| bad(&format!("{k} is not an index")));
    let flag = |k: &str| field(v, k, line)?.as_bool().ok_or_else(|| bad(&format!("{k} is not a boolean")));
    let number = |x: &Value| if x.is_null() { Some(f64::NAN) } else { x.as_f64() };
    let triple = |k: &str| -> Result<[f64; 3], ShardError> {
        let a = field(v, k, line)?
            .as_array()
            .filter(|a| a.len() == 3)
            .ok_or_else(|| bad(&format!("{k} is not 3 numbers")))?;
        let mut out = [0.0; 3];
        for (o, x) in out.iter_mut().zip(a) {
            *o = number(x).ok_or_else(|| bad(&format!("{k} is not 3 numbers")))?;
        }
        Ok(out)
    };
    let ocp = OcpKind::from_name(text("ocp")?).ok_or_else(|| bad("unknown OCP"))?;
    let plane = Plane::from_name(text("plane")?).ok_or_else(|| bad("unknown plane"))?;
    let failure = match field(v, "failure", line)? {
        Value::Null => None,
        f => Some(f.as_str().ok_or_else(|| bad("failure is not a string"))?.to_string()),
    };
    Ok(RegionCell {
        ocp: ocp.name(),
        plane: plane.name(),
        i: index("i")?,
        j: index("j")?,
        command: triple("command")?,
        fell: flag("fell")?,
        failure,
        time: number(field(v, "time", line)?).ok_or_else(|| bad("time is not a number"))?,
        mean: triple("mean")?,
        viable: flag("viable")?,
    })
}

/// One parsed part file.
#[derive(Debug, Clone)]
struct Part {
    shard: Shard,
    header: Value,
    cells: Vec<RegionCell>,
}

fn parse_part(name: &str, text: &str) -> Result<Part, ShardError> {
    let err = |e: ShardError| ShardError(format!("{name}: {}", e.0));
    let mut lines = text.lines().enumerate();
    let (_, head) = lines.next().ok_or_else(|| err(ShardError("empty file".into())))?;
    let header: Value = serde_json::from_str(head).map_err(|e| err(ShardError(format!("line 1: {e}"))))?;
    let s = header.get("shard").and_then(Value::as_array).filter(|a| a.len() == 2);
    let s = s.and_then(|a| Some((a[0].as_u64()? as usize, a[1].as_u64()? as usize)));
    let (k, n) =
        s.filter(|&(k, n)| k >= 1 && k <= n).ok_or_else(|| err(ShardError("line 1: not a part header".into())))?;
    let mut cells = Vec::new();
    for (l, line) in lines {
        let v: Value = serde_json::from_str(line).map_err(|e| err(ShardError(format!("line {}: {e}", l + 1))))?;
        cells.push(cell_from(&v, l + 1).map_err(err)?);
    }
    Ok(Part { shard: Shard { k, n }, header, cells })
}

/// Joins the part files `(name, text)` of one sweep into its cells in the unsharded order, with
/// the sweep's spec. Every part `1 … N` must be there once, all with the same header, and together
/// they must hold every cell exactly once.
pub fn merge_parts(parts: &[(String, String)]) -> Result<(SweepSpec, Vec<RegionCell>), ShardError> {
    let parsed = parts.iter().map(|(name, text)| parse_part(name, text)).collect::<Result<Vec<_>, _>>()?;
    let first = parsed.first().ok_or_else(|| ShardError("region merge: no part files given".into()))?;
    let n = first.shard.n;
    let spec = spec_from(&first.header)?;
    let mut seen = vec![false; n];
    for (p, (name, _)) in parsed.iter().zip(parts) {
        // the settings a user chooses first, by name: "its success test is original, a's strict"
        for key in SETTING_KEYS {
            let (mine, theirs) = (p.header.get(key), first.header.get(key));
            if mine != theirs {
                let show = |v: Option<&Value>| v.map_or("missing".to_string(), |v| v.to_string().replace('"', ""));
                return Err(ShardError(format!(
                    "{name}: a part of another sweep: its {} is {}, {}'s is {}",
                    key_name(key),
                    show(mine),
                    parts[0].0,
                    show(theirs)
                )));
            }
        }
        let same = p.shard.n == n && p.header.get("ocps") == first.header.get("ocps");
        let same = same && ["planes", "settings"].iter().all(|k| p.header.get(k) == first.header.get(k));
        if !same {
            return Err(ShardError(format!(
                "{name}: a part of another sweep (its header differs from {}'s)",
                parts[0].0
            )));
        }
        if std::mem::replace(&mut seen[p.shard.k - 1], true) {
            return Err(ShardError(format!("{name}: part {}/{n} given twice", p.shard.k)));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(ShardError(format!("region merge: part {}/{n} is missing", k + 1)));
    }
    let jobs = spec.jobs();
    let mut slots: Vec<Option<RegionCell>> = vec![None; jobs.len()];
    for p in parsed {
        let mut want = (0..jobs.len()).filter(|&i| p.shard.holds(i));
        for c in p.cells {
            let at =
                want.next().ok_or_else(|| ShardError(format!("part {}/{n}: more cells than its share", p.shard.k)))?;
            let (o, pl, i, j) = jobs[at];
            if (c.ocp, c.plane, c.i, c.j) != (o.name(), pl.name(), i, j) {
                return Err(ShardError(format!(
                    "part {}/{n}: cell {} {} ({}, {}) out of place",
                    p.shard.k, c.ocp, c.plane, c.i, c.j
                )));
            }
            slots[at] = Some(c);
        }
        if want.next().is_some() {
            return Err(ShardError(format!("part {}/{n}: fewer cells than its share (an unfinished run?)", p.shard.k)));
        }
    }
    Ok((spec, slots.into_iter().map(|c| c.expect("every slot filled: each part holds its whole share")).collect()))
}

/// What the merge messages call a header key.
fn key_name(key: &str) -> &str {
    match key {
        "success" => "success test",
        k => k,
    }
}

fn spec_from(header: &Value) -> Result<SweepSpec, ShardError> {
    let bad = |what: &str| ShardError(format!("part header: {what}"));
    let names = |k: &str| -> Result<Vec<String>, ShardError> {
        let a = header.get(k).and_then(Value::as_array).ok_or_else(|| bad(&format!("no {k}")))?;
        a.iter().map(|v| v.as_str().map(str::to_string).ok_or_else(|| bad(&format!("{k} are not names")))).collect()
    };
    let ocps = names("ocps")?
        .iter()
        .map(|s| OcpKind::from_name(s).ok_or_else(|| bad("unknown OCP")))
        .collect::<Result<_, _>>()?;
    let planes = names("planes")?
        .iter()
        .map(|s| Plane::from_name(s).ok_or_else(|| bad("unknown plane")))
        .collect::<Result<_, _>>()?;
    let text = header.get("settings").and_then(Value::as_str).ok_or_else(|| bad("no settings"))?;
    let word = |k: &str| header.get(k).and_then(Value::as_str).ok_or_else(|| bad(&format!("no {}", key_name(k))));
    // the CLI's range of --grid (a header cannot make the merge allocate more)
    let grid = header.get("grid").and_then(Value::as_u64).ok_or_else(|| bad("no grid"))?;
    let grid = Some(grid as usize).filter(|g| (2..=201).contains(g)).ok_or_else(|| bad("a grid other than 2–201"))?;
    let success = Success::from_name(word("success")?).ok_or_else(|| bad("unknown success test"))?;
    let ramp = Ramp::parse(word("ramp")?).ok_or_else(|| bad("unknown ramp"))?;
    let simulator = word("simulator")?;
    let simulator = SimKind::ALL.into_iter().find(|k| k.name() == simulator).ok_or_else(|| bad("unknown simulator"))?;
    // the settings are written by `{:?}`; besides the named ones, all must be the CLI's
    let settings = RegionSettings { grid, success, simulator, ..RegionSettings::default() }.with_ramp(ramp);
    if format!("{settings:?}") != text {
        return Err(bad("settings other than the CLI's (its tolerances and steady window are the defaults)"));
    }
    Ok(SweepSpec { ocps, planes, settings })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(o: OcpKind, p: Plane, i: usize, j: usize) -> RegionCell {
        RegionCell {
            ocp: o.name(),
            plane: p.name(),
            i,
            j,
            command: [0.1 * i as f64, 1.0 / 3.0, -0.2],
            fell: i == j,
            failure: (i == 1).then(|| "a \"quoted\", failure".to_string()),
            time: 2.0 / 3.0,
            mean: [f64::NAN, 0.123456789012345, -1e-300],
            viable: i != j,
        }
    }

    #[test]
    fn parts_merge_back_into_the_unsharded_order_exactly() {
        let spec = SweepSpec {
            ocps: vec![OcpKind::Linear, OcpKind::Footstep],
            planes: Plane::ALL.to_vec(),
            settings: RegionSettings { grid: 3, ..RegionSettings::default() },
        };
        let all: Vec<RegionCell> = spec.jobs().into_iter().map(|(o, p, i, j)| cell(o, p, i, j)).collect();
        let parts: Vec<(String, String)> = (1..=3)
            .map(|k| {
                let s = Shard { k, n: 3 };
                let mine: Vec<_> =
                    all.iter().enumerate().filter(|(n, _)| s.holds(*n)).map(|(_, c)| c.clone()).collect();
                (s.file_name(), part_text(&spec, s, &mine).unwrap())
            })
            .collect();
        let (back, cells) = merge_parts(&[parts[2].clone(), parts[0].clone(), parts[1].clone()]).unwrap();
        assert_eq!(back, spec);
        assert_eq!(format!("{cells:?}"), format!("{all:?}"), "NaN-aware equality, full precision");
        let e = merge_parts(&parts[..2]).unwrap_err();
        assert_eq!(e.0, "region merge: part 3/3 is missing");
        let e = merge_parts(&[parts[0].clone(), parts[0].clone(), parts[1].clone()]).unwrap_err();
        assert!(e.0.contains("given twice"), "{e}");
        let cut = parts[1].1.lines().take(2).collect::<Vec<_>>().join("\n");
        let e = merge_parts(&[parts[0].clone(), ("p2".into(), cut), parts[2].clone()]).unwrap_err();
        assert!(e.0.contains("fewer cells than its share"), "{e}");
        let e = merge_parts(&[("x".into(), "not json".into())]).unwrap_err();
        assert!(e.0.starts_with("x: line 1:"), "{e}");
    }

    /// The part files `1/2`, `2/2` of a one-plane sweep of grid 2, each with its own settings.
    fn two_parts(first: RegionSettings, second: RegionSettings) -> Vec<(String, String)> {
        [first, second]
            .into_iter()
            .enumerate()
            .map(|(n, settings)| {
                let spec = SweepSpec { ocps: vec![OcpKind::Linear], planes: vec![Plane::VxVy], settings };
                let s = Shard { k: n + 1, n: 2 };
                let mine: Vec<_> = spec.jobs().into_iter().enumerate().filter(|(n, _)| s.holds(*n)).collect();
                let cells: Vec<_> = mine.into_iter().map(|(_, (o, p, i, j))| cell(o, p, i, j)).collect();
                (format!("p{}", n + 1), part_text(&spec, s, &cells).unwrap())
            })
            .collect()
    }

    #[test]
    fn parts_of_other_success_tests_ramps_or_simulators_are_refused_by_name() {
        let d = RegionSettings { grid: 2, ..RegionSettings::default() };
        let original = RegionSettings { success: Success::Original, ..d.clone() };
        let e = merge_parts(&two_parts(d.clone(), original.clone())).unwrap_err();
        assert_eq!(e.0, "p2: a part of another sweep: its success test is original, p1's is strict");
        let e = merge_parts(&two_parts(d.clone(), d.clone().with_ramp(Ramp::Original))).unwrap_err();
        assert_eq!(e.0, "p2: a part of another sweep: its ramp is original, p1's is default");
        let e = merge_parts(&two_parts(d.clone().with_ramp(Ramp::Linear(0.25)), d.clone())).unwrap_err();
        assert_eq!(e.0, "p2: a part of another sweep: its ramp is default, p1's is 0.25");
        let grid3 = RegionSettings { grid: 3, ..d.clone() };
        let e = merge_parts(&two_parts(d.clone(), grid3)).unwrap_err();
        assert!(e.0.contains("its grid is 3, p1's is 2"), "{e}");
        // every setting the CLI can choose comes back from the header
        for s in [
            original.clone().with_ramp(Ramp::Original),
            d.clone().with_ramp(Ramp::Linear(1.0 / 3.0)),
            RegionSettings { simulator: SimKind::Mujoco, ..original },
        ] {
            let (spec, _) = merge_parts(&two_parts(s.clone(), s.clone())).unwrap();
            assert_eq!(spec.settings, s);
        }
        // settings the CLI cannot give are refused
        let steady = RegionSettings { steady: 1.0, ..d.clone() };
        let e = merge_parts(&two_parts(steady.clone(), steady)).unwrap_err();
        assert!(e.0.contains("settings other than the CLI's"), "{e}");
        // a part written before the success test and the ramp were named
        let old = two_parts(d.clone(), d).into_iter().map(|(n, t)| (n, t.replacen(",\"success\":\"strict\"", "", 1)));
        let e = merge_parts(&old.collect::<Vec<_>>()).unwrap_err();
        assert_eq!(e.0, "part header: no success test");
    }

    #[test]
    fn a_shard_is_k_of_n() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
        for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        let s = Shard { k: 2, n: 3 };
        assert_eq!((0..7).filter(|&i| s.holds(i)).collect::<Vec<_>>(), vec![1, 4]);
    }
}
