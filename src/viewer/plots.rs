//! Live plots of the dashboard: the followed vessel's heave, roll and pitch and each load's
//! tension and swing over the last [`WINDOW_S`] seconds, as the paper's apps showed them.
//! Samples are taken every [`SAMPLE_S`] seconds of simulated time and drawn with egui's painter
//! (one polyline per plot), which costs little even under a software renderer.

use std::collections::VecDeque;

use kiss3d::egui;

use crate::sim::SimWorld;

/// Length of the plotted history, s.
pub const WINDOW_S: f64 = 60.0;
/// Interval between samples, s (simulated time).
pub const SAMPLE_S: f64 = 0.1;

/// Colour of every plotted line (the screenshot test looks for it).
pub const LINE: egui::Color32 = egui::Color32::from_rgb(255, 196, 0);

/// One sample of the plotted channels.
#[derive(Debug, Clone)]
struct Sample {
    /// Simulated time, s.
    t: f64,
    /// Per vessel: heave (m), roll (°), pitch (°).
    vessels: Vec<[f32; 3]>,
    /// Per load: wire tension (kN), swing from the vertical (°).
    loads: Vec<[f32; 2]>,
}

/// The plotted history of a world.
#[derive(Debug, Default)]
pub struct History {
    samples: VecDeque<Sample>,
}

/// The angle of a load's rope from the vertical, degrees.
pub fn swing_deg(world: &SimWorld, i: usize) -> f64 {
    let d = world.load_state(i).position - world.load_tip(i);
    (-d.z / d.norm().max(1e-9))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

impl History {
    /// Forgets every sample (the world was rebuilt).
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// Takes a sample if [`SAMPLE_S`] has passed since the last one, and drops the samples
    /// older than [`WINDOW_S`].
    pub fn record(&mut self, world: &SimWorld) {
        let t = world.time();
        if self
            .samples
            .back()
            .is_some_and(|s| t < s.t + SAMPLE_S - 1e-9 && t >= s.t)
        {
            return;
        }
        if self.samples.back().is_some_and(|s| t < s.t) {
            self.samples.clear();
        }
        let vessels = world
            .vessel_models()
            .enumerate()
            .map(|(i, m)| {
                let mo = m.motions(&world.vessel_state(i));
                [
                    mo[0] as f32,
                    mo[1].to_degrees() as f32,
                    mo[2].to_degrees() as f32,
                ]
            })
            .collect();
        let loads = (0..world.load_models().count())
            .map(|i| {
                [
                    (world.load_tension(i) / 1e3) as f32,
                    swing_deg(world, i) as f32,
                ]
            })
            .collect();
        self.samples.push_back(Sample { t, vessels, loads });
        while self
            .samples
            .front()
            .is_some_and(|s| s.t < t - WINDOW_S - 1e-9)
        {
            self.samples.pop_front();
        }
    }

    /// Draws the plots of vessel `follow` and of every load, each `height` points high.
    pub fn ui(
        &self,
        ui: &mut egui::Ui,
        follow: usize,
        vessel: &str,
        loads: &[String],
        height: f32,
    ) {
        let now = self.samples.back().map_or(0.0, |s| s.t);
        let series = |f: &dyn Fn(&Sample) -> Option<f32>| -> Vec<(f64, f32)> {
            self.samples
                .iter()
                .filter_map(|s| f(s).map(|v| (s.t, v)))
                .collect()
        };
        let names = [
            ("heave", "m", 0.05),
            ("roll", "°", 0.2),
            ("pitch", "°", 0.2),
        ];
        for (k, (name, unit, span)) in names.iter().enumerate() {
            let pts = series(&|s| s.vessels.get(follow).map(|v| v[k]));
            plot(
                ui,
                &format!("{vessel} {name}"),
                unit,
                *span,
                &pts,
                now,
                height,
            );
        }
        for (i, id) in loads.iter().enumerate() {
            let pts = series(&|s| s.loads.get(i).map(|v| v[0]));
            plot(ui, &format!("{id} tension"), "kN", 1.0, &pts, now, height);
            let pts = series(&|s| s.loads.get(i).map(|v| v[1]));
            plot(ui, &format!("{id} swing"), "°", 0.2, &pts, now, height);
        }
    }
}

/// One plot: a title with the latest value, the range of the last [`WINDOW_S`] seconds on the
/// left, the zero line when in range, and the series as a polyline (x: time, right = now).
/// `min_span` is the smallest vertical range shown, in the series' unit; `height` the plot's
/// height in points.
#[allow(clippy::too_many_arguments)]
fn plot(
    ui: &mut egui::Ui,
    title: &str,
    unit: &str,
    min_span: f32,
    pts: &[(f64, f32)],
    now: f64,
    height: f32,
) {
    let last = pts.last().map_or(0.0, |p| p.1);
    ui.label(
        egui::RichText::new(format!("{title}: {last:+.2} {unit}"))
            .size(11.0)
            .color(egui::Color32::from_gray(225)),
    );
    let width = ui.available_width().max(120.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 2.0, egui::Color32::from_gray(18));
    let (mut lo, mut hi) = pts
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    if !lo.is_finite() {
        (lo, hi) = (-min_span / 2.0, min_span / 2.0);
    }
    if hi - lo < min_span {
        let mid = 0.5 * (hi + lo);
        (lo, hi) = (mid - min_span / 2.0, mid + min_span / 2.0);
    }
    let pad = 0.08 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let y = |v: f32| rect.bottom() - (v - lo) / (hi - lo) * rect.height();
    let x = |t: f64| rect.right() - ((now - t) / WINDOW_S) as f32 * rect.width();
    if lo < 0.0 && hi > 0.0 {
        painter.line_segment(
            [
                egui::pos2(rect.left(), y(0.0)),
                egui::pos2(rect.right(), y(0.0)),
            ],
            egui::Stroke::new(1.0, egui::Color32::from_gray(70)),
        );
    }
    let line = column_extremes(pts.iter().map(|&(t, v)| egui::pos2(x(t), y(v))), COLUMN_PT);
    if line.len() >= 2 {
        painter.line(line, egui::Stroke::new(1.5, LINE));
    }
    let font = egui::FontId::monospace(9.0);
    let grey = egui::Color32::from_gray(150);
    painter.text(
        rect.left_top() + egui::vec2(3.0, 1.0),
        egui::Align2::LEFT_TOP,
        format!("{hi:.2}"),
        font.clone(),
        grey,
    );
    painter.text(
        rect.left_bottom() + egui::vec2(3.0, -1.0),
        egui::Align2::LEFT_BOTTOM,
        format!("{lo:.2}"),
        font.clone(),
        grey,
    );
    painter.text(
        rect.right_bottom() + egui::vec2(-3.0, -1.0),
        egui::Align2::RIGHT_BOTTOM,
        format!("−{WINDOW_S:.0} s … now"),
        font,
        grey,
    );
}

/// Width of the columns a plotted line is thinned to, egui points.
const COLUMN_PT: f32 = 2.0;

/// The points of a line (in order of increasing x) thinned to the lowest and the highest point
/// of each `width`-wide column, in their order along the line, with the line's first and last
/// points; points that are not finite are left out. The line's envelope as drawn is kept (no
/// peak is lost) and it still ends at the latest sample, while a 60 s history of 600 samples on
/// a 300-point-wide plot is drawn with at most one point per point of width, which halves the
/// dashboard's cost under a software renderer.
fn column_extremes(line: impl Iterator<Item = egui::Pos2>, width: f32) -> Vec<egui::Pos2> {
    fn push(out: &mut Vec<egui::Pos2>, p: egui::Pos2) {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    fn flush(out: &mut Vec<egui::Pos2>, (_, a, b): (i64, egui::Pos2, egui::Pos2)) {
        let (first, second) = if a.x <= b.x { (a, b) } else { (b, a) };
        push(out, first);
        push(out, second);
    }
    let mut out: Vec<egui::Pos2> = Vec::new();
    // The current column, its lowest and highest points (screen y grows downwards).
    let mut col: Option<(i64, egui::Pos2, egui::Pos2)> = None;
    let mut last = None;
    for p in line.filter(|p| p.x.is_finite() && p.y.is_finite()) {
        if last.is_none() {
            push(&mut out, p);
        }
        last = Some(p);
        let c = (p.x / width).floor() as i64;
        col = match col {
            Some((k, lo, hi)) if k == c => Some((
                k,
                if p.y > lo.y { p } else { lo },
                if p.y < hi.y { p } else { hi },
            )),
            Some(done) => {
                flush(&mut out, done);
                Some((c, p, p))
            }
            None => Some((c, p, p)),
        };
    }
    if let Some(done) = col {
        flush(&mut out, done);
    }
    if let Some(p) = last {
        push(&mut out, p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_every_column_extreme_in_order() {
        // 600 samples of a fast oscillation with a single spike, over 300 points of width.
        let pts: Vec<egui::Pos2> = (0..600)
            .map(|i| {
                let x = i as f32 * 0.5;
                let y = 50.0 + 20.0 * (i as f32 * 0.9).sin() + if i == 377 { -45.0 } else { 0.0 };
                egui::pos2(x, y)
            })
            .collect();
        let thin = column_extremes(pts.iter().copied(), COLUMN_PT);
        // At most two points per 2-point column (150 columns), and the first and last.
        assert!(thin.len() <= 302, "{} points", thin.len());
        assert!(thin.windows(2).all(|w| w[0].x <= w[1].x), "out of order");
        // Every column's extremes survive, the spike included.
        for c in 0..150 {
            let inside = |p: &&egui::Pos2| (p.x / COLUMN_PT).floor() as i64 == c;
            let lo = pts
                .iter()
                .filter(inside)
                .map(|p| p.y)
                .fold(f32::MIN, f32::max);
            let hi = pts
                .iter()
                .filter(inside)
                .map(|p| p.y)
                .fold(f32::MAX, f32::min);
            let kept: Vec<f32> = thin.iter().filter(inside).map(|p| p.y).collect();
            assert!(kept.contains(&lo) && kept.contains(&hi), "column {c}");
        }
        assert!(thin.iter().any(|p| p.y == pts[377].y), "spike lost");
        // The line still starts and ends where the samples do.
        assert_eq!(thin.first(), pts.first());
        assert_eq!(thin.last(), pts.last());
    }

    #[test]
    fn thinning_leaves_out_points_that_are_not_finite() {
        let pts = [
            egui::pos2(0.1, f32::NAN),
            egui::pos2(0.2, 5.0),
            egui::pos2(0.3, 9.0),
            egui::pos2(f32::INFINITY, 1.0),
            egui::pos2(0.4, 2.0),
        ];
        let thin = column_extremes(pts.iter().copied(), COLUMN_PT);
        assert_eq!(
            thin,
            vec![
                egui::pos2(0.2, 5.0),
                egui::pos2(0.3, 9.0),
                egui::pos2(0.4, 2.0)
            ]
        );
        assert!(column_extremes(std::iter::empty(), COLUMN_PT).is_empty());
    }
}
