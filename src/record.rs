//! Statistics of a run's record kept online, in memory that does not grow with the duration:
//! per channel the minimum, maximum and mean; the count and the first and last of its local
//! maxima (for periods and logarithmic decrements); the samples of a trailing window (for the
//! steady-state fit at the wave frequency); the variance after a settling time (significant
//! amplitudes); and a decimated copy for plots (at most [`PLOT_POINTS`] to 2 × that many
//! rows: the stride doubles when the copy fills, so it is the same whatever the duration's
//! history). Pure: no I/O.

use std::collections::VecDeque;

/// Rows kept for plots (between this and twice this).
pub const PLOT_POINTS: usize = 4000;

/// One local maximum of a channel: time (s) and value, refined by a parabola through three
/// samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Time, s.
    pub t: f64,
    /// Value.
    pub x: f64,
}

/// The maximum at the middle of three samples (t, x), refined by the parabola through them, when
/// the middle one is a local maximum (greater than the first, not less than the last).
pub fn peak_of(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> Option<Peak> {
    if !(b.1 > a.1 && b.1 >= c.1) {
        return None;
    }
    let den = a.1 - 2.0 * b.1 + c.1;
    let off = if den != 0.0 {
        0.5 * (a.1 - c.1) / den
    } else {
        0.0
    };
    Some(Peak {
        t: b.0 + off * (c.0 - b.0),
        x: b.1 - 0.25 * (a.1 - c.1) * off,
    })
}

/// The maxima of one channel: how many, the first and the last.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peaks {
    /// Number of maxima.
    pub count: usize,
    /// The first.
    pub first: Option<Peak>,
    /// The last.
    pub last: Option<Peak>,
}

impl Peaks {
    /// Adds a maximum.
    pub fn push(&mut self, p: Peak) {
        self.count += 1;
        if self.first.is_none() {
            self.first = Some(p);
        }
        self.last = Some(p);
    }

    /// Mean spacing of the maxima (s), with at least three of them.
    pub fn period(&self) -> Option<f64> {
        match (self.first, self.last) {
            (Some(a), Some(b)) if self.count >= 3 => Some((b.t - a.t) / (self.count - 1) as f64),
            _ => None,
        }
    }

    /// Damping ratio from the mean logarithmic decrement between the first and last maximum.
    pub fn damping_ratio(&self) -> Option<f64> {
        let (a, b) = (self.first?, self.last?);
        if self.count < 3 || a.x <= 0.0 || b.x <= 0.0 {
            return None;
        }
        let d = (a.x / b.x).ln() / (self.count - 1) as f64;
        Some(d / (4.0 * std::f64::consts::PI * std::f64::consts::PI + d * d).sqrt())
    }
}

/// Online statistics of a record with a fixed header (first column `t_s`).
#[derive(Debug, Clone)]
pub struct RecordStats {
    /// Column names.
    pub header: Vec<String>,
    /// Rows seen.
    pub rows: usize,
    /// Per channel minimum, maximum and sum.
    pub min: Vec<f64>,
    /// Per channel maximum.
    pub max: Vec<f64>,
    sum: Vec<f64>,
    /// Positive maxima per channel (decays).
    pub positive_peaks: Vec<Peaks>,
    /// All maxima per channel (swings about a non-zero mean).
    pub all_peaks: Vec<Peaks>,
    recent: [Option<Vec<f64>>; 2],
    /// The last rows, within `window_s` of the newest.
    pub window: VecDeque<Vec<f64>>,
    window_s: f64,
    settle: Vec<f64>,
    welford: Vec<(usize, f64, f64)>,
    /// Decimated rows for plots.
    pub plot: Vec<Vec<f64>>,
    stride: usize,
    /// Time of the last row, s.
    pub t_end: f64,
}

impl RecordStats {
    /// Statistics for `header`; `window_s` is the length of the trailing window kept (s),
    /// `settle[k]` the time after which channel k's variance is accumulated (s).
    pub fn new(header: Vec<String>, window_s: f64, settle: Vec<f64>) -> RecordStats {
        let n = header.len();
        RecordStats {
            header,
            rows: 0,
            min: vec![f64::INFINITY; n],
            max: vec![f64::NEG_INFINITY; n],
            sum: vec![0.0; n],
            positive_peaks: vec![Peaks::default(); n],
            all_peaks: vec![Peaks::default(); n],
            recent: [None, None],
            window: VecDeque::new(),
            window_s,
            settle: if settle.len() == n {
                settle
            } else {
                vec![0.0; n]
            },
            welford: vec![(0, 0.0, 0.0); n],
            plot: Vec::new(),
            stride: 1,
            t_end: 0.0,
        }
    }

    /// Index of a channel.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Adds one row (same length as the header).
    pub fn push(&mut self, row: &[f64]) {
        let t = row[0];
        for (k, &x) in row.iter().enumerate() {
            self.min[k] = self.min[k].min(x);
            self.max[k] = self.max[k].max(x);
            self.sum[k] += x;
            if t >= self.settle[k] {
                let (n, mean, m2) = &mut self.welford[k];
                *n += 1;
                let d = x - *mean;
                *mean += d / *n as f64;
                *m2 += d * (x - *mean);
            }
        }
        if let [Some(a), Some(b)] = &self.recent {
            for k in 1..row.len() {
                let (xa, xb, xc) = (a[k], b[k], row[k]);
                if xb > xa && xb >= xc {
                    let den = xa - 2.0 * xb + xc;
                    let off = if den != 0.0 {
                        0.5 * (xa - xc) / den
                    } else {
                        0.0
                    };
                    let p = Peak {
                        t: b[0] + off * (row[0] - b[0]),
                        x: xb - 0.25 * (xa - xc) * off,
                    };
                    self.all_peaks[k].push(p);
                    if xb > 0.0 {
                        self.positive_peaks[k].push(p);
                    }
                }
            }
        }
        self.recent = [self.recent[1].take(), Some(row.to_vec())];
        if self.window_s > 0.0 {
            self.window.push_back(row.to_vec());
            while self
                .window
                .front()
                .is_some_and(|r| r[0] < t - self.window_s - 1e-9)
            {
                self.window.pop_front();
            }
        }
        if self.rows.is_multiple_of(self.stride) {
            self.plot.push(row.to_vec());
            if self.plot.len() >= 2 * PLOT_POINTS {
                self.plot = self.plot.iter().step_by(2).cloned().collect();
                self.stride *= 2;
            }
        }
        self.rows += 1;
        self.t_end = t;
    }

    /// Mean of channel k.
    pub fn mean(&self, k: usize) -> f64 {
        self.sum[k] / self.rows.max(1) as f64
    }

    /// Standard deviation of channel k after its settling time (`None` with fewer than two
    /// samples there).
    pub fn settled_std(&self, k: usize) -> Option<f64> {
        let (n, _, m2) = self.welford[k];
        (n >= 2).then(|| (m2 / n as f64).sqrt())
    }

    /// The trailing window's times and channel k.
    pub fn window_column(&self, k: usize) -> (Vec<f64>, Vec<f64>) {
        self.window.iter().map(|r| (r[0], r[k])).unzip()
    }

    /// The decimated plot copy's times and channel k.
    pub fn plot_column(&self, k: usize) -> Vec<(f64, f64)> {
        self.plot.iter().map(|r| (r[0], r[k])).collect()
    }
}

impl crate::channel::Sink for RecordStats {
    fn row(&mut self, row: &[f64]) -> crate::error::Result<()> {
        self.push(row);
        Ok(())
    }
}
