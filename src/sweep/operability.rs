//! Operational limits and workability from judged cases (pure).
//!
//! The variables are recognised by the end of their `--set` path: the wave height `…hs_m`
//! (else `…amplitude_m` or `…height_m`), the period `…tp_s` (else `…period_s`), the heading
//! `…heading_deg` (the waves' if several) and a seed `…seed`. Cases that differ only in the seed
//! are one sea state: it passes when every seed passes (the smallest margin counts).
//!
//! **Limiting height** per heading, period and any other variable: the cases sorted by height,
//! the limit lies between the last passing case below the first failing one and that failing
//! case, interpolated linearly on the smallest criterion margin (statistic to limit, as a
//! fraction of the limit; see [`crate::sweep::judge::margin`]) crossing zero. A failed run
//! counts as failing with no margin (the limit is then the last passing height). `bound` says
//! `interpolated`, `above_grid` (every height passed: the limit is at least the largest) or
//! `below_grid` (the smallest height failed: the limit is below it; reported as 0),
//! `not_run_above` (the next height up was not run, its sea refused, e.g. beyond the breaking
//! limit: the limit is at least the last passing height) or `not_run` (the smallest height was
//! not run; reported as 0).
//!
//! **Workability** per heading: the probability of the scatter diagram's cells whose Hs is at
//! most the limiting Hs at their Tp (linear in Tp between the swept periods). Conservative:
//! cells outside the swept Tp range, and cells above the largest swept Hs, count as not
//! workable; the probability outside the Tp range is reported.

use serde::Serialize;
use serde_json::Value;

use super::ScatterSpec;

/// The other variables of a case, (path, value as written).
type Others = Vec<(String, String)>;

/// The height variable among `variables`.
pub fn height_variable(variables: &[String]) -> Option<&String> {
    ["hs_m", "amplitude_m", "height_m"]
        .iter()
        .find_map(|s| variables.iter().find(|v| v.ends_with(s)))
}

/// The period variable.
pub fn period_variable(variables: &[String]) -> Option<&String> {
    ["tp_s", "period_s"]
        .iter()
        .find_map(|s| variables.iter().find(|v| v.ends_with(s)))
}

/// The heading variable (the waves' when several end in `heading_deg`).
pub fn heading_variable(variables: &[String]) -> Option<&String> {
    let all: Vec<&String> = variables
        .iter()
        .filter(|v| v.ends_with("heading_deg"))
        .collect();
    all.iter()
        .find(|v| v.contains("waves"))
        .or(all.first())
        .copied()
}

/// A judged case, as operability needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// Its variables' values.
    pub values: Vec<(String, Value)>,
    /// The smallest criterion margin (negative: fails); `None` when the run failed.
    pub margin: Option<f64>,
    /// Whether the case ran: a case whose scene is refused (a sea beyond the breaking limit)
    /// is not judged, and a limit below it says so.
    pub ran: bool,
}

/// One row of `operability.csv`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitRow {
    /// Heading, deg (when swept).
    pub heading_deg: Option<f64>,
    /// Period, s.
    pub period_s: f64,
    /// The other variables (neither height, period, heading nor seed), as written.
    pub others: Vec<(String, String)>,
    /// Limiting height (in the height variable's unit).
    pub limiting: f64,
    /// `interpolated`, `above_grid`, `below_grid`, `not_run_above` (the next height up was
    /// not run: the limit is at least the last passing height) or `not_run` (the smallest
    /// height was not run; reported as 0).
    pub bound: &'static str,
}

fn num(values: &[(String, Value)], key: Option<&String>) -> Option<f64> {
    let k = key?;
    values
        .iter()
        .find(|(n, _)| n == k)
        .and_then(|(_, v)| v.as_f64())
}

/// The limiting heights of the judged cases (empty without numeric height and period
/// variables), sorted by heading, the other variables and period.
pub fn limits(variables: &[String], cases: &[Judged]) -> Vec<LimitRow> {
    let (Some(hv), Some(pv)) = (height_variable(variables), period_variable(variables)) else {
        return Vec::new();
    };
    let dv = heading_variable(variables);
    let others: Vec<&String> = variables
        .iter()
        .filter(|v| *v != hv && *v != pv && Some(*v) != dv && !v.ends_with("seed"))
        .collect();
    // Group by (heading, others, period); within a group, by height (seeds folded).
    type Key = (Option<u64>, Vec<String>, u64);
    let mut groups: std::collections::BTreeMap<Key, Vec<(f64, f64)>> = Default::default();
    let mut meta: std::collections::BTreeMap<Key, (Option<f64>, Others, f64)> = Default::default();
    for c in cases {
        let (Some(h), Some(p)) = (num(&c.values, Some(hv)), num(&c.values, Some(pv))) else {
            continue;
        };
        let d = num(&c.values, dv);
        let o: Vec<(String, String)> = others
            .iter()
            .map(|k| {
                let v = c
                    .values
                    .iter()
                    .find(|(n, _)| n == *k)
                    .map(|(_, v)| v.to_string());
                ((*k).clone(), v.unwrap_or_default())
            })
            .collect();
        let key = (
            d.map(order_key),
            o.iter().map(|(_, v)| v.clone()).collect(),
            order_key(p),
        );
        meta.entry(key.clone()).or_insert((d, o, p));
        // Not run: NaN (a margin of a case that ran wins over it in the fold below).
        let m = if c.ran {
            c.margin.unwrap_or(f64::NEG_INFINITY)
        } else {
            f64::NAN
        };
        let g = groups.entry(key).or_default();
        match g.iter_mut().find(|(x, _)| *x == h) {
            Some(e) => e.1 = e.1.min(m),
            None => g.push((h, m)),
        }
    }
    let mut rows = Vec::new();
    for (key, mut pts) in groups {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (d, o, p) = meta[&key].clone();
        let (limiting, bound) = match pts.iter().position(|(_, m)| *m < 0.0 || m.is_nan()) {
            None => (pts.last().map_or(0.0, |x| x.0), "above_grid"),
            // The next height up was not run: the limit is at least the last passing one.
            Some(0) if pts[0].1.is_nan() => (0.0, "not_run"),
            Some(k) if pts[k].1.is_nan() => (pts[k - 1].0, "not_run_above"),
            Some(0) => (0.0, "below_grid"),
            Some(k) => {
                let (h0, m0) = pts[k - 1];
                let (h1, m1) = pts[k];
                let h = if m1.is_finite() && m0 - m1 > 0.0 {
                    h0 + (h1 - h0) * m0 / (m0 - m1)
                } else {
                    h0
                };
                (h, "interpolated")
            }
        };
        rows.push(LimitRow {
            heading_deg: d,
            period_s: p,
            others: o,
            limiting,
            bound,
        });
    }
    rows
}

/// A sortable key of a finite number (its order preserved).
fn order_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | (1 << 63) }
}

/// Workability of one heading (and set of other variables).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Workability {
    /// Heading, deg (when swept).
    pub heading_deg: Option<f64>,
    /// The other variables, as written.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub others: Vec<(String, String)>,
    /// Percentage of the time the operation can be done.
    pub workability_percent: f64,
}

/// The workability of each heading from its limiting heights and the scatter diagram, and
/// the probability outside the swept period range.
pub fn workability(rows: &[LimitRow], scatter: &ScatterSpec) -> (Vec<Workability>, f64) {
    let mut groups: Vec<(Option<f64>, Others, Vec<&LimitRow>)> = Vec::new();
    for r in rows {
        match groups
            .iter_mut()
            .find(|g| g.0 == r.heading_deg && g.1 == r.others)
        {
            Some(g) => g.2.push(r),
            None => groups.push((r.heading_deg, r.others.clone(), vec![r])),
        }
    }
    let mut outside = 0.0;
    let mut out = Vec::new();
    for (gi, (d, o, mut pts)) in groups.into_iter().enumerate() {
        pts.sort_by(|a, b| a.period_s.total_cmp(&b.period_s));
        let lo = pts.first().map_or(f64::INFINITY, |r| r.period_s);
        let hi = pts.last().map_or(f64::NEG_INFINITY, |r| r.period_s);
        let mut p = 0.0;
        for (i, hs) in scatter.hs_m.iter().enumerate() {
            for (j, tp) in scatter.tp_s.iter().enumerate() {
                let prob = scatter.probability[i][j];
                if *tp < lo - 1e-9 || *tp > hi + 1e-9 {
                    if gi == 0 {
                        outside += prob;
                    }
                    continue;
                }
                let k = pts
                    .windows(2)
                    .position(|w| *tp <= w[1].period_s)
                    .unwrap_or(0);
                let (a, b) = if pts.len() == 1 {
                    (pts[0], pts[0])
                } else {
                    (pts[k], pts[k + 1])
                };
                let f = if b.period_s > a.period_s {
                    (tp - a.period_s) / (b.period_s - a.period_s)
                } else {
                    0.0
                };
                let limit = a.limiting + (b.limiting - a.limiting) * f.clamp(0.0, 1.0);
                if *hs <= limit + 1e-12 {
                    p += prob;
                }
            }
        }
        out.push(Workability {
            heading_deg: d,
            others: o,
            workability_percent: 100.0 * p,
        });
    }
    (out, outside)
}
