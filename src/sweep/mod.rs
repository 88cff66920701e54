//! Operability sweeps: one scene run over a grid (or a list) of cases, each case a set of
//! `--set` overrides (wave height, period, heading, seed, any scene path), every run judged
//! against limiting criteria, and the results turned into operational limits (the limiting
//! wave height against the period, per heading) and, with a wave scatter diagram, a
//! workability per heading.
//!
//! * [`SweepSpec`]: the sweep file (format in `scenes/README.md`), parsed and checked with the
//!   JSON path of every error; [`SweepSpec::cases`] expands it into [`Case`]s in grid order
//!   (the Cartesian product, the first key varying slowest) or list order.
//! * [`judge`]: the statistics of a run's channels and hook loads, pass or fail per criterion.
//! * [`operability`]: limiting heights and workability from the judged cases (pure).
//! * [`run`]: running the cases on a pool of workers, the case store (resume, shards, merge)
//!   and the output files.

pub mod judge;
pub mod operability;
pub mod run;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::Value;

use crate::error::{Error, Result};
use judge::Statistic;

/// A JSON object with its keys in the order written.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Ordered(pub Vec<(String, Value)>);

impl Serialize for Ordered {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Ordered {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Ordered;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of --set paths and values")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut m: A,
            ) -> std::result::Result<Ordered, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = m.next_entry::<String, Value>()? {
                    out.push((k, v));
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(V)
    }
}

/// One criterion of a sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CriterionSpec {
    /// Name (a column of `cases.csv`).
    pub name: String,
    /// Channel (a `timeseries.csv` column, e.g. `load.swing_deg`); for the hook-load
    /// statistics a load's id or any of its channels.
    pub channel: String,
    /// Statistic: `max`, `min`, `max_abs`, `mean`, `std`, `significant_amplitude`, `daf`,
    /// `daf_submerged_weight`, `slack_events`, `snap_events`, `max_tension`.
    pub statistic: String,
    /// Limit, in the channel's unit.
    pub limit: f64,
    /// Start of the statistic, s (default: the end of the ramp).
    #[serde(default)]
    pub after_s: Option<f64>,
    /// Passes when the statistic is at least the limit (default: at most).
    #[serde(default)]
    pub at_least: bool,
}

/// A wave scatter diagram: probability of each (Hs, Tp) cell.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScatterSpec {
    /// Significant wave heights of the rows, m (cell centres).
    pub hs_m: Vec<f64>,
    /// Peak periods of the columns, s (cell centres).
    pub tp_s: Vec<f64>,
    /// Probabilities, rows Hs × columns Tp, summing to 1.
    pub probability: Vec<Vec<f64>>,
}

/// The sweep file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// What the sweep is for (free text).
    #[serde(default)]
    pub description: Option<String>,
    /// The base scene, relative to the sweep file.
    pub scene: String,
    /// Duration of every run, s (default the scene's).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Start-up ramp of the waves, s (default 0, or the scene's).
    #[serde(default)]
    pub ramp_s: Option<f64>,
    /// `--set` overrides applied to every case before its own.
    #[serde(default)]
    pub set: Vec<String>,
    /// Variables: `--set` path → values (a Cartesian product, the first key slowest).
    #[serde(default)]
    pub grid: Option<Ordered>,
    /// Or an explicit list of cases (`--set` path → value).
    #[serde(default)]
    pub cases: Option<Vec<Ordered>>,
    /// The criteria.
    pub criteria: Vec<CriterionSpec>,
    /// Optional scatter diagram for the workability.
    #[serde(default)]
    pub scatter: Option<ScatterSpec>,
}

/// One case: its index (grid order) and its overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// 0-based index.
    pub index: usize,
    /// (`--set` path, value) in the order of the variables.
    pub values: Vec<(String, Value)>,
    /// Why its scene is refused (e.g. a sea beyond the breaking limit), when it is: the case
    /// is not run and its row carries this error.
    pub invalid: Option<String>,
    /// Hash of the files its scene reads (its vessels' specs' texts; a database by its size and
    /// modification time), part of its hash: a case whose spec was edited is run again.
    pub inputs: u128,
}

impl Case {
    /// Its overrides as `--set` assignments.
    pub fn sets(&self) -> Vec<String> {
        self.values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect()
    }
}

/// Largest number of cases of a sweep.
pub const MAX_CASES: usize = 100_000;

/// A sweep file read and checked, with its scene's location.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The file it came from (for errors).
    pub file: String,
    /// The parsed file.
    pub spec: SweepSpec,
    /// The base scene's path.
    pub scene_path: PathBuf,
    /// The base scene's text (part of every case's hash).
    pub scene_text: String,
    /// Hash of what every case shares (the scene's text, the criteria, keel's version); each
    /// case adds the files its own scene reads ([`Case::inputs`]), so that `--resume` does not
    /// reuse results of edited inputs; hashed once.
    pub base_hash: u128,
    /// The variables' paths, in order.
    pub variables: Vec<String>,
    /// The cases.
    pub cases: Vec<Case>,
}

impl Sweep {
    /// Reads and checks a sweep file: every case's scene is loaded and checked too, so a
    /// sweep that cannot run stops before it starts.
    pub fn load(path: &Path) -> Result<Sweep> {
        let file = path.display().to_string();
        let text = crate::spec::read_text(path)?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        let spec: SweepSpec = crate::spec::parse_json(text, &file)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Sweep::from_spec(spec, &file, &dir)
    }

    /// A sweep from a parsed file; `dir` is where the scene path is relative to.
    pub fn from_spec(spec: SweepSpec, file: &str, dir: &Path) -> Result<Sweep> {
        let e = |path: &str, r: String| Error::spec(file, path, r);
        if spec.scene.trim().is_empty() {
            return Err(e(
                "scene",
                "expected the path of the base scene, found \"\"".into(),
            ));
        }
        let scene_path = dir.join(&spec.scene);
        let scene_path = scene_path.canonicalize().unwrap_or(scene_path);
        let scene_text = crate::spec::read_text(&scene_path)
            .map_err(|x| e("scene", format!("cannot read the scene: {x}")))?;
        if let Some(d) = spec.duration_s
            && !(d.is_finite() && d > 0.0)
        {
            return Err(e(
                "duration_s",
                format!("expected a positive number, found {d}"),
            ));
        }
        if let Some(r) = spec.ramp_s
            && !(r.is_finite() && r >= 0.0)
        {
            return Err(e("ramp_s", format!("expected a number ≥ 0, found {r}")));
        }
        let (variables, cases) = match (&spec.grid, &spec.cases) {
            (Some(_), Some(_)) => {
                return Err(e("grid", "give a grid or a list of cases, not both".into()));
            }
            (None, None) => {
                return Err(e("grid", "a sweep needs a grid or a list of cases".into()));
            }
            (Some(g), None) => expand_grid(g).map_err(|(p, r)| e(&p, r))?,
            (None, Some(c)) => list_cases(c).map_err(|(p, r)| e(&p, r))?,
        };
        if spec.criteria.is_empty() {
            return Err(e("criteria", "a sweep needs at least one criterion".into()));
        }
        let mut sweep = Sweep {
            file: file.to_string(),
            spec,
            scene_path,
            scene_text,
            base_hash: 0,
            variables,
            cases,
        };
        sweep.check_variables()?;
        sweep.check_cases()?;
        let criteria = serde_json::to_string(&sweep.spec.criteria).expect("criteria serialise");
        let base = format!(
            "keel sweep v4\n{}\n{criteria}\n{}",
            sweep.scene_text,
            env!("CARGO_PKG_VERSION")
        );
        sweep.base_hash = twox_hash::XxHash3_128::oneshot(base.as_bytes());
        sweep.check()?;
        Ok(sweep)
    }

    /// The `--set` overrides of a case: the sweep's own (duration, ramp, `set`), then the
    /// case's.
    pub fn case_sets(&self, case: &Case) -> Vec<String> {
        let mut sets = self.spec.set.clone();
        if let Some(d) = self.spec.duration_s {
            sets.push(format!("simulation.duration_s={d}"));
        }
        if let Some(r) = self.spec.ramp_s {
            sets.push(format!("simulation.ramp_s={r}"));
        }
        sets.extend(case.sets());
        sets
    }

    /// The scene of a case, checked.
    pub fn case_scene(&self, case: &Case) -> Result<crate::scene::Scene> {
        let dir = self
            .scene_path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        crate::scene::Scene::from_json_str(
            &self.scene_text,
            &self.scene_path.display().to_string(),
            &dir,
            &self.case_sets(case),
        )
    }

    /// A hash of everything a case's result depends on (the scene's text, the sweep's
    /// overrides, the case's and the criteria), as 32 hex digits: the case store's key.
    pub fn case_hash(&self, case: &Case) -> String {
        let text = format!(
            "{:032x}\n{:032x}\n{}\n{}",
            self.base_hash,
            case.inputs,
            case.index,
            self.case_sets(case).join("\n")
        );
        format!("{:032x}", twox_hash::XxHash3_128::oneshot(text.as_bytes()))
    }

    /// A hash of the whole sweep's plan (its scene, cases and criteria), without the files the
    /// cases read: `--resume` continues a sweep of the same plan, running again the cases
    /// whose files changed.
    pub fn plan_hash(&self) -> String {
        let all: Vec<String> = self
            .cases
            .iter()
            .map(|c| {
                self.case_hash(&Case {
                    inputs: 0,
                    ..c.clone()
                })
            })
            .collect();
        format!(
            "{:032x}",
            twox_hash::XxHash3_128::oneshot(all.join(",").as_bytes())
        )
    }

    /// A hash of the whole sweep (its cases and criteria, and the files they read): shards
    /// must agree on it to merge.
    pub fn sweep_hash(&self) -> String {
        let all: Vec<String> = self.cases.iter().map(|c| self.case_hash(c)).collect();
        format!(
            "{:032x}",
            twox_hash::XxHash3_128::oneshot(all.join(",").as_bytes())
        )
    }

    /// The hash of the files `scene` reads (its vessels' specs' texts; a database by its size
    /// and modification time), each file read once per sweep (`seen`).
    fn inputs(scene: &crate::scene::Scene, seen: &mut HashMap<PathBuf, u128>) -> u128 {
        let mut out = String::new();
        for v in &scene.spec.vessels {
            let p = scene.dir.join(&v.spec);
            let h = *seen.entry(p.clone()).or_insert_with(|| {
                twox_hash::XxHash3_128::oneshot(&std::fs::read(&p).unwrap_or_default())
            });
            out.push_str(&format!("{h:032x}\n"));
            if let Some(h) = &v.hydrodynamics {
                let d = scene.dir.join(&h.database);
                if let Ok(m) = std::fs::metadata(&d) {
                    out.push_str(&format!("{} {:?}\n", m.len(), m.modified().ok()));
                }
            }
        }
        twox_hash::XxHash3_128::oneshot(out.as_bytes())
    }

    /// Every variable must name a value of the base scene (after the sweep's own overrides),
    /// and all its values must be of that value's JSON type: a typo or a wrong type in one
    /// case is refused, not turned into a failing row.
    fn check_variables(&mut self) -> Result<()> {
        let mut doc: Value =
            crate::spec::parse_json(&self.scene_text, &self.scene_path.display().to_string())?;
        let mut base = self.spec.set.clone();
        if let Some(d) = self.spec.duration_s {
            base.push(format!("simulation.duration_s={d}"));
        }
        for (k, s) in base.iter().enumerate() {
            crate::scene::apply_set(&mut doc, s)
                .map_err(|x| Error::spec(&self.file, format!("set[{k}]"), x.to_string()))?;
        }
        for (ci, case) in self.cases.iter().enumerate() {
            for (k, v) in &case.values {
                let where_ = if self.spec.grid.is_some() {
                    format!("grid.{k}")
                } else {
                    format!("cases[{ci}].{k}")
                };
                let Some(base) = crate::scene::lookup(&doc, k) else {
                    return Err(Error::spec(
                        &self.file,
                        where_,
                        format!("\"{k}\" names no value of the scene (after the sweep's set)"),
                    ));
                };
                let kind = |v: &Value| match v {
                    Value::Number(_) => "a number",
                    Value::String(_) => "a string",
                    Value::Bool(_) => "a boolean",
                    Value::Array(_) => "an array",
                    Value::Object(_) => "an object",
                    Value::Null => "null",
                };
                if kind(base) != kind(v) && !base.is_null() {
                    return Err(Error::spec(
                        &self.file,
                        where_,
                        format!("expected {} like the scene's {base}, found {v}", kind(base)),
                    ));
                }
            }
        }
        // A listed case that leaves a variable out runs with the scene's value of it: that
        // value is its own (in its row and in the operability tables, which dropped the case).
        for case in &mut self.cases {
            if self
                .variables
                .iter()
                .all(|k| case.values.iter().any(|(c, _)| c == k))
            {
                continue;
            }
            case.values = self
                .variables
                .iter()
                .filter_map(|k| {
                    let v = case
                        .values
                        .iter()
                        .find(|(c, _)| c == k)
                        .map(|(_, v)| v.clone())
                        .or_else(|| crate::scene::lookup(&doc, k).cloned())?;
                    Some((k.clone(), v))
                })
                .collect();
        }
        Ok(())
    }

    /// Loads every case's scene: a case the scene checks refuse (a sea beyond the breaking
    /// limit in a corner of the grid) is marked and not run; when every case is refused (a
    /// wrong path, a bad value everywhere) the sweep is refused with the first reason.
    fn check_cases(&mut self) -> Result<()> {
        let mut first_error = None;
        let mut seen = HashMap::new();
        for k in 0..self.cases.len() {
            match self.case_scene(&self.cases[k]) {
                Ok(scene) => self.cases[k].inputs = Self::inputs(&scene, &mut seen),
                Err(x) => {
                    let c = &self.cases[k];
                    let why = format!("case {} ({}): {x}", c.index, c.sets().join(", "));
                    first_error.get_or_insert_with(|| why.clone());
                    self.cases[k].invalid = Some(x.to_string());
                }
            }
        }
        if self.cases.iter().all(|c| c.invalid.is_some()) {
            let path = if self.spec.grid.is_some() {
                "grid"
            } else {
                "cases"
            };
            return Err(Error::spec(
                &self.file,
                path,
                format!("no case can run; {}", first_error.unwrap_or_default()),
            ));
        }
        Ok(())
    }

    fn check(&self) -> Result<()> {
        let e = |path: String, r: String| Error::spec(&self.file, path, r);
        let mut duration = f64::INFINITY;
        let mut first = None;
        for case in self.cases.iter().filter(|c| c.invalid.is_none()) {
            let scene = self.case_scene(case)?;
            duration = duration.min(scene.spec.simulation.duration_s);
            if first.is_none() {
                first = Some(scene);
            }
        }
        let scene = first.expect("at least one valid case");
        let world_ids: Vec<String> = scene.spec.vessels.iter().map(|v| v.id.clone()).collect();
        let load_ids: Vec<String> = scene
            .spec
            .equipment
            .iter()
            .map(|q| {
                let crate::scene::EquipmentSpec::AFrame { load, .. } = q;
                load.id.clone()
            })
            .collect();
        let channels = crate::channel::Channels::new(
            &world_ids.iter().map(String::as_str).collect::<Vec<_>>(),
            &load_ids.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        let mut names = std::collections::BTreeSet::new();
        let mut hook_start: Option<f64> = None;
        let ramp = scene.spec.simulation.ramp_s;
        for (i, c) in self.spec.criteria.iter().enumerate() {
            let p = format!("criteria[{i}]");
            crate::scene::check_id(&c.name).map_err(|r| e(format!("{p}.name"), r))?;
            if matches!(c.name.as_str(), "case" | "pass" | "error") || c.name.ends_with("_pass") {
                return Err(e(
                    format!("{p}.name"),
                    format!(
                        "\"{}\" would collide with a column of cases.csv (case, pass, error, <name>_pass)",
                        c.name
                    ),
                ));
            }
            if !names.insert(c.name.clone()) || self.variables.contains(&c.name) {
                return Err(e(
                    format!("{p}.name"),
                    format!("duplicate name \"{}\"", c.name),
                ));
            }
            let stat = Statistic::parse(&c.statistic).ok_or_else(|| {
                e(
                    format!("{p}.statistic"),
                    format!(
                        "unknown statistic \"{}\": expected one of {}",
                        c.statistic,
                        Statistic::NAMES.join(", ")
                    ),
                )
            })?;
            if stat.is_hook_load() {
                let id = c.channel.split('.').next().unwrap_or("");
                let named = c.channel == id || channels.by_name(&c.channel).is_some();
                if !named || !load_ids.iter().any(|l| l == id) {
                    return Err(e(
                        format!("{p}.channel"),
                        format!(
                            "\"{}\" names no load of the scene (loads: {})",
                            c.channel,
                            load_ids.join(", ")
                        ),
                    ));
                }
            } else if channels.by_name(&c.channel).is_none() {
                return Err(e(
                    format!("{p}.channel"),
                    format!(
                        "unknown channel \"{}\": expected a timeseries.csv column such as {}",
                        c.channel,
                        channels
                            .names()
                            .iter()
                            .skip(1)
                            .take(6)
                            .cloned()
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            if !c.limit.is_finite() {
                return Err(e(
                    format!("{p}.limit"),
                    format!("expected a finite number, found {}", c.limit),
                ));
            }
            let after = c.after_s.unwrap_or(ramp);
            if !(after.is_finite() && after >= 0.0 && after < duration) {
                return Err(e(
                    format!("{p}.after_s"),
                    format!("expected 0 ≤ after_s < the duration {duration} s, found {after}"),
                ));
            }
            // A spread needs two samples of the record after its start.
            let sample = scene.spec.output.sample_dt_s;
            if matches!(stat, Statistic::Std | Statistic::SignificantAmplitude)
                && after > duration - sample
            {
                return Err(e(
                    format!("{p}.after_s"),
                    format!(
                        "{after} s leaves fewer than two samples (every {sample} s) before the end at {duration} s for a {}",
                        c.statistic
                    ),
                ));
            }
            if stat.is_hook_load() {
                match hook_start {
                    Some(h) if (h - after).abs() > 1e-12 => {
                        return Err(e(
                            format!("{p}.after_s"),
                            format!(
                                "the hook-load criteria must share one start time: {h} s and {after} s"
                            ),
                        ));
                    }
                    _ => hook_start = Some(after),
                }
            }
        }
        if let Some(s) = &self.spec.scatter {
            let heights = operability::height_variable(&self.variables);
            let periods = operability::period_variable(&self.variables);
            if !heights.is_some_and(|h| h.ends_with("hs_m"))
                || !periods.is_some_and(|p| p.ends_with("tp_s"))
            {
                return Err(e(
                    "scatter".into(),
                    "a scatter diagram needs grid variables ending in hs_m and tp_s (e.g. waves.hs_m, waves.tp_s)".into(),
                ));
            }
            if s.hs_m.is_empty() || s.tp_s.is_empty() {
                return Err(e("scatter".into(), "empty hs_m or tp_s".into()));
            }
            for (k, v) in s.hs_m.iter().enumerate() {
                if !(v.is_finite() && *v >= 0.0) {
                    return Err(e(
                        format!("scatter.hs_m[{k}]"),
                        format!("expected a number ≥ 0, found {v}"),
                    ));
                }
            }
            for (k, v) in s.tp_s.iter().enumerate() {
                if !(v.is_finite() && *v > 0.0) {
                    return Err(e(
                        format!("scatter.tp_s[{k}]"),
                        format!("expected a positive number, found {v}"),
                    ));
                }
            }
            if s.probability.len() != s.hs_m.len() {
                return Err(e(
                    "scatter.probability".into(),
                    format!("{} rows for {} heights", s.probability.len(), s.hs_m.len()),
                ));
            }
            let mut sum = 0.0;
            for (r, row) in s.probability.iter().enumerate() {
                if row.len() != s.tp_s.len() {
                    return Err(e(
                        format!("scatter.probability[{r}]"),
                        format!("{} columns for {} periods", row.len(), s.tp_s.len()),
                    ));
                }
                for (c, p) in row.iter().enumerate() {
                    if !(p.is_finite() && *p >= 0.0) {
                        return Err(e(
                            format!("scatter.probability[{r}][{c}]"),
                            format!("expected a probability ≥ 0, found {p}"),
                        ));
                    }
                    sum += p;
                }
            }
            if (sum - 1.0).abs() > 1e-3 {
                return Err(e(
                    "scatter.probability".into(),
                    format!("the probabilities sum to {sum}, not 1 (within 1e-3)"),
                ));
            }
        }
        Ok(())
    }
}

type Expanded = std::result::Result<(Vec<String>, Vec<Case>), (String, String)>;

fn check_key(k: &str, p: &str) -> std::result::Result<(), (String, String)> {
    let ok = !k.is_empty()
        && k.len() <= 200
        && k.split('.')
            .all(|s| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'));
    if ok {
        Ok(())
    } else {
        Err((
            p.to_string(),
            format!("\"{k}\" is not a --set path (dot-separated keys and indices)"),
        ))
    }
}

fn expand_grid(g: &Ordered) -> Expanded {
    if g.0.is_empty() {
        return Err((
            "grid".into(),
            "an empty grid: give at least one variable".into(),
        ));
    }
    let mut axes = Vec::new();
    let mut n: usize = 1;
    for (k, v) in &g.0 {
        let p = format!("grid.{k}");
        check_key(k, &p)?;
        let Value::Array(vals) = v else {
            return Err((p, "expected an array of values".into()));
        };
        if vals.is_empty() {
            return Err((p, "an empty list of values".into()));
        }
        n = n.saturating_mul(vals.len());
        if n > MAX_CASES {
            return Err(("grid".into(), format!("more than {MAX_CASES} cases")));
        }
        // A value given twice would run the same cases twice and weigh them twice in the
        // workability (numbers compare by value: 1 and 1.0 are one value).
        let mut seen = std::collections::HashMap::with_capacity(vals.len());
        for (j, b) in vals.iter().enumerate() {
            let key = match b.as_f64() {
                Some(x) => format!("{}", x + 0.0),
                None => b.to_string(),
            };
            if let Some(i) = seen.insert(key, j) {
                return Err((
                    format!("{p}[{j}]"),
                    format!("{b} is given twice (also at [{i}])"),
                ));
            }
        }
        axes.push((k.clone(), vals.clone()));
    }
    let variables: Vec<String> = axes.iter().map(|(k, _)| k.clone()).collect();
    let mut cases = Vec::with_capacity(n);
    for index in 0..n {
        // The first key varies slowest.
        let mut rem = index;
        let mut values = vec![(String::new(), Value::Null); axes.len()];
        for (a, (k, vals)) in axes.iter().enumerate().rev() {
            values[a] = (k.clone(), vals[rem % vals.len()].clone());
            rem /= vals.len();
        }
        cases.push(Case {
            index,
            values,
            invalid: None,
            inputs: 0,
        });
    }
    Ok((variables, cases))
}

fn list_cases(list: &[Ordered]) -> Expanded {
    if list.is_empty() {
        return Err(("cases".into(), "an empty list of cases".into()));
    }
    if list.len() > MAX_CASES {
        return Err(("cases".into(), format!("more than {MAX_CASES} cases")));
    }
    let mut variables: Vec<String> = Vec::new();
    for (i, c) in list.iter().enumerate() {
        for (k, _) in &c.0 {
            check_key(k, &format!("cases[{i}].{k}"))?;
            if !variables.contains(k) {
                variables.push(k.clone());
            }
        }
    }
    let cases = list
        .iter()
        .enumerate()
        .map(|(index, c)| Case {
            index,
            values: c.0.clone(),
            invalid: None,
            inputs: 0,
        })
        .collect();
    Ok((variables, cases))
}
