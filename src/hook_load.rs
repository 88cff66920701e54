//! Hook-load statistics of a lift, accumulated at every time step (not only at the samples of
//! the record, so no peak between samples is lost): the static tension, the extreme dynamic
//! tensions and the dynamic amplification factor, slack and snap events, the swing, the motion
//! of the A-frame tip and the A-frame's reaction on the vessel.
//!
//! Definitions (after DNV-RP-H103 §4.7 and DNV-ST-N001's lifting criteria):
//! * static tension: the load's weight in air, m g (the wire's own weight excluded);
//! * DAF: the largest tension over the static tension;
//! * DAF on the submerged weight: the largest ratio of the tension to the tension that would
//!   hold the load and its paid-out wire at rest at that step (their weight less the buoyancy
//!   of the load's wet part: DNV-RP-H103 §5's static force of a deep lowering), over the
//!   steps where that is at least a tenth of the weight in air (a load that nearly floats has
//!   no meaningful ratio). In air with a light wire it is the DAF; a long wire's weight or a
//!   submerged load's buoyancy, which the DAF counts as dynamic, it does not;
//! * a **slack event**: the tension falls below [`SLACK_FRACTION`] of the static tension while
//!   the load hangs (not while it rests on a deck: setting a load down slackens the wire by
//!   design). The wire counts as taut again once the tension is back above
//!   [`RETAUT_FRACTION`] of the static tension (hysteresis, so noise near the threshold is one
//!   event);
//! * a **snap event**: after a slack event, the tension comes back above the static tension;
//!   its peak is the largest tension until it falls below the static tension again;
//! * the extreme tensions are taken over the steps in which the load hangs (not resting on a
//!   deck); the tip's speed and acceleration and the A-frame's reaction over every step.

use nalgebra::Vector3;
use serde::Serialize;

/// A slack event starts below this fraction of the static tension.
pub const SLACK_FRACTION: f64 = 0.1;
/// A slack wire is taut again above this fraction of the static tension.
pub const RETAUT_FRACTION: f64 = 0.5;

/// One step's values for [`HookLoad::push`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HookSample {
    /// Time, s.
    pub t: f64,
    /// Wire tension, N.
    pub tension: f64,
    /// Whether the load rests on (touches) a deck.
    pub landed: bool,
    /// Swing from the vertical, rad.
    pub swing: f64,
    /// Velocity of the A-frame tip (world), m/s.
    pub tip_velocity: Vector3<f64>,
    /// Acceleration of the A-frame tip (world), m/s².
    pub tip_acceleration: Vector3<f64>,
    /// Force of the wire on the vessel at the tip (world), N.
    pub reaction: Vector3<f64>,
    /// The tension that would hold the load and its paid-out wire at rest now: their weight
    /// less the buoyancy of the load's wet part, N.
    pub at_rest: f64,
}

/// The statistics of one load (the `loads.<id>` fields of `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HookLoad {
    /// Weight in air m g, N.
    pub static_tension_n: f64,
    /// Largest tension while hanging, N.
    pub max_tension_n: f64,
    /// Smallest tension while hanging, N.
    pub min_tension_n: f64,
    /// max_tension_n / static_tension_n.
    pub daf: f64,
    /// The largest tension over the tension at rest of the same step (the submerged weight of
    /// the load and its wire), over the steps where that is at least a tenth of
    /// `static_tension_n` (0 when none).
    pub daf_submerged_weight: f64,
    /// Number of slack events.
    pub slack_events: usize,
    /// Their start times, s.
    pub slack_times_s: Vec<f64>,
    /// Number of snap events.
    pub snap_events: usize,
    /// Their times (the tension back above the static tension), s.
    pub snap_times_s: Vec<f64>,
    /// Their peak tensions, N.
    pub snap_tensions_n: Vec<f64>,
    /// Largest swing from the vertical, deg.
    pub max_swing_deg: f64,
    /// Largest speed of the A-frame tip, m/s.
    pub max_tip_speed_m_s: f64,
    /// Largest acceleration of the A-frame tip, m/s².
    pub max_tip_accel_m_s2: f64,
    /// Largest horizontal force of the wire on the A-frame (world), N.
    pub max_aframe_horizontal_n: f64,
    /// Largest vertical (downward) force of the wire on the A-frame, N.
    pub max_aframe_vertical_n: f64,
    /// Time the load first rested on a deck, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landed_t_s: Option<f64>,
    /// Steps before this time are not counted, s (0: from the start).
    #[serde(skip)]
    pub start_t_s: f64,
    #[serde(skip)]
    slack: bool,
    #[serde(skip)]
    in_snap: bool,
    #[serde(skip)]
    hung: bool,
    /// A slack event waits for its snap (cleared by the snap, or by a set-down: lifting a
    /// load off a deck is not a snap).
    #[serde(skip)]
    armed: bool,
}

impl HookLoad {
    /// Empty statistics for a load of weight `static_tension` (N) in air.
    pub fn new(static_tension: f64) -> HookLoad {
        HookLoad {
            static_tension_n: static_tension,
            max_tension_n: 0.0,
            min_tension_n: 0.0,
            daf: 0.0,
            daf_submerged_weight: 0.0,
            slack_events: 0,
            slack_times_s: Vec::new(),
            snap_events: 0,
            snap_times_s: Vec::new(),
            snap_tensions_n: Vec::new(),
            max_swing_deg: 0.0,
            max_tip_speed_m_s: 0.0,
            max_tip_accel_m_s2: 0.0,
            max_aframe_horizontal_n: 0.0,
            max_aframe_vertical_n: 0.0,
            landed_t_s: None,
            start_t_s: 0.0,
            slack: false,
            in_snap: false,
            hung: false,
            armed: false,
        }
    }

    /// Adds one step.
    pub fn push(&mut self, s: &HookSample) {
        if s.t < self.start_t_s {
            return;
        }
        let w = self.static_tension_n;
        self.max_tip_speed_m_s = self.max_tip_speed_m_s.max(s.tip_velocity.norm());
        self.max_tip_accel_m_s2 = self.max_tip_accel_m_s2.max(s.tip_acceleration.norm());
        self.max_aframe_horizontal_n = self.max_aframe_horizontal_n.max(s.reaction.xy().norm());
        self.max_aframe_vertical_n = self.max_aframe_vertical_n.max(-s.reaction.z);
        if s.landed {
            self.landed_t_s.get_or_insert(s.t);
            // A load set down is not slack in the sense of a snap hazard.
            self.slack = false;
            self.in_snap = false;
            self.armed = false;
            return;
        }
        self.max_swing_deg = self.max_swing_deg.max(s.swing.to_degrees());
        if self.hung {
            self.max_tension_n = self.max_tension_n.max(s.tension);
            self.min_tension_n = self.min_tension_n.min(s.tension);
        } else {
            self.hung = true;
            self.max_tension_n = s.tension;
            self.min_tension_n = s.tension;
        }
        self.daf = if w > 0.0 { self.max_tension_n / w } else { 0.0 };
        if s.at_rest >= 0.1 * w && s.at_rest > 0.0 {
            self.daf_submerged_weight = self.daf_submerged_weight.max(s.tension / s.at_rest);
        }
        if !self.slack && s.tension < SLACK_FRACTION * w {
            self.slack = true;
            self.armed = true;
            self.slack_events += 1;
            self.slack_times_s.push(s.t);
        } else if self.slack && s.tension > RETAUT_FRACTION * w {
            self.slack = false;
        }
        if self.in_snap {
            if s.tension < w {
                self.in_snap = false;
            } else if let Some(p) = self.snap_tensions_n.last_mut() {
                *p = p.max(s.tension);
            }
        } else if self.armed && !self.slack && s.tension >= w {
            self.armed = false;
            self.in_snap = true;
            self.snap_events += 1;
            self.snap_times_s.push(s.t);
            self.snap_tensions_n.push(s.tension);
        }
    }
}
