//! Judging a run against criteria: the statistic of a channel from a start time on (a [`Sink`]
//! fed with the record's rows), or of a load's hook-load statistics (taken at every step), and
//! pass or fail against the limit.

use crate::channel::Sink;
use crate::error::Result;
use crate::hook_load::HookLoad;

/// A statistic a criterion takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Statistic {
    /// Largest value.
    Max,
    /// Smallest value.
    Min,
    /// Largest absolute value.
    MaxAbs,
    /// Mean.
    Mean,
    /// Standard deviation.
    Std,
    /// Significant amplitude 2σ.
    SignificantAmplitude,
    /// Dynamic amplification factor of a load's wire.
    Daf,
    /// Slack events of a load's wire.
    SlackEvents,
    /// Snap events of a load's wire.
    SnapEvents,
    /// Largest wire tension of a load, N.
    MaxTension,
    /// A load's DAF on the submerged weight of the load and its wire
    /// ([`HookLoad::daf_submerged_weight`]).
    DafSubmergedWeight,
}

impl Statistic {
    /// The names in sweep files.
    pub const NAMES: [&'static str; 11] = [
        "max",
        "min",
        "max_abs",
        "mean",
        "std",
        "significant_amplitude",
        "daf",
        "slack_events",
        "snap_events",
        "max_tension",
        "daf_submerged_weight",
    ];

    /// The statistic of a name.
    pub fn parse(name: &str) -> Option<Statistic> {
        use Statistic::*;
        let all = [
            Max,
            Min,
            MaxAbs,
            Mean,
            Std,
            SignificantAmplitude,
            Daf,
            SlackEvents,
            SnapEvents,
            MaxTension,
            DafSubmergedWeight,
        ];
        Self::NAMES.iter().position(|n| *n == name).map(|k| all[k])
    }

    /// Whether it comes from a load's hook-load statistics (every step) rather than a channel.
    pub fn is_hook_load(self) -> bool {
        matches!(
            self,
            Statistic::Daf
                | Statistic::SlackEvents
                | Statistic::SnapEvents
                | Statistic::MaxTension
                | Statistic::DafSubmergedWeight
        )
    }

    /// Whether it counts events (a whole number).
    pub fn is_count(self) -> bool {
        matches!(self, Statistic::SlackEvents | Statistic::SnapEvents)
    }

    /// The statistic of a load's hook-load statistics (for the hook-load statistics).
    pub fn of_hook_load(self, h: &HookLoad) -> Option<f64> {
        match self {
            Statistic::Daf => Some(h.daf),
            Statistic::SlackEvents => Some(h.slack_events as f64),
            Statistic::SnapEvents => Some(h.snap_events as f64),
            Statistic::MaxTension => Some(h.max_tension_n),
            // None when no step qualified (a load that nearly floats throughout).
            Statistic::DafSubmergedWeight => Some(h.daf_submerged_weight).filter(|d| *d > 0.0),
            _ => None,
        }
    }
}

/// Online moments and extremes of one channel from a start time on.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelStats {
    /// Column of the channel in the rows.
    pub column: usize,
    /// Start time, s.
    pub after_s: f64,
    n: usize,
    mean: f64,
    m2: f64,
    max: f64,
    min: f64,
}

impl ChannelStats {
    /// Empty statistics of column `column` from `after_s` on.
    pub fn new(column: usize, after_s: f64) -> ChannelStats {
        ChannelStats {
            column,
            after_s,
            n: 0,
            mean: 0.0,
            m2: 0.0,
            max: f64::NEG_INFINITY,
            min: f64::INFINITY,
        }
    }

    /// Adds a value (Welford's update).
    pub fn push(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
        self.max = self.max.max(x);
        self.min = self.min.min(x);
    }

    /// The statistic, if there were values (and it is a channel statistic); a spread (`std`,
    /// `significant_amplitude`) needs two (one sample's is not 0: it is not known, and a
    /// case judged on it fails).
    pub fn value(&self, s: Statistic) -> Option<f64> {
        let spread = matches!(s, Statistic::Std | Statistic::SignificantAmplitude);
        if self.n == 0 || (spread && self.n < 2) {
            return None;
        }
        let std = (self.m2 / self.n as f64).max(0.0).sqrt();
        match s {
            Statistic::Max => Some(self.max),
            Statistic::Min => Some(self.min),
            Statistic::MaxAbs => Some(self.max.abs().max(self.min.abs())),
            Statistic::Mean => Some(self.mean),
            Statistic::Std => Some(std),
            Statistic::SignificantAmplitude => Some(2.0 * std),
            _ => None,
        }
    }
}

/// A sink that keeps the statistics of a set of channels, each from its own start time.
#[derive(Debug, Clone, Default)]
pub struct CriteriaSink {
    /// One per channel criterion.
    pub stats: Vec<ChannelStats>,
}

impl Sink for CriteriaSink {
    fn row(&mut self, row: &[f64]) -> Result<()> {
        let t = row[0];
        for s in &mut self.stats {
            if t >= s.after_s - 1e-9 {
                s.push(row[s.column]);
            }
        }
        Ok(())
    }
}

/// Whether a statistic passes a limit (at most it, or at least with `at_least`).
pub fn passes(value: f64, limit: f64, at_least: bool) -> bool {
    if at_least {
        value >= limit
    } else {
        value <= limit
    }
}

/// The boundary a count (of whole events) is interpolated on: half an event beyond the last
/// whole count that passes the limit (⌊limit⌋ + ½ for at most, ⌈limit⌉ − ½ for at least), so
/// that a count has a positive margin to it exactly when it passes.
pub fn count_boundary(limit: f64, at_least: bool) -> f64 {
    if at_least {
        limit.ceil() - 0.5
    } else {
        limit.floor() + 0.5
    }
}

/// The margin of a statistic to its limit, as a fraction of the limit (positive when it
/// passes; on the limit's own scale when the limit is zero): what the operational limit is
/// interpolated on.
pub fn margin(value: f64, limit: f64, at_least: bool) -> f64 {
    let scale = if limit.abs() > 0.0 { limit.abs() } else { 1.0 };
    if at_least {
        (value - limit) / scale
    } else {
        (limit - value) / scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spread_of_one_sample_is_not_known() {
        // An after_s one sample before the end gave a significant amplitude of 0, which
        // passed any limit.
        let mut c = ChannelStats::new(1, 0.0);
        c.push(0.7);
        assert_eq!(c.value(Statistic::SignificantAmplitude), None);
        assert_eq!(c.value(Statistic::Std), None);
        assert_eq!(c.value(Statistic::Max), Some(0.7));
        c.push(-0.7);
        assert_eq!(c.value(Statistic::SignificantAmplitude), Some(1.4));
    }

    #[test]
    fn a_count_has_a_margin_to_its_boundary_exactly_when_it_passes() {
        // A limit of 55.7 slack events put the boundary at 56.2: a failing 56 had a margin and
        // was interpolated as passing in the operability table.
        for tenths in -20..=600 {
            let limit = tenths as f64 / 10.0;
            for at_least in [false, true] {
                let b = count_boundary(limit, at_least);
                for n in 0..=70 {
                    let n = n as f64;
                    assert_eq!(
                        margin(n, b, at_least) > 0.0,
                        passes(n, limit, at_least),
                        "limit {limit}, at least {at_least}, count {n}"
                    );
                }
            }
        }
    }
}
