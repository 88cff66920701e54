//! Named channels of a run's record and the sinks that receive it.
//!
//! A [`Channel`] has a name (`<id>.<quantity>_<unit>`, the CSV column), a unit and a source
//! (a quantity of a vessel or a load of the world). [`Channels::of_world`] is the registry of
//! a world: the CSV header, the CSV rows ([`Channels::row`]), `summary.json`, the plots and the
//! command line's printout all read it. A new channel is one more [`VesselQuantity`] or
//! [`LoadQuantity`] variant (its suffix, unit and value are defined next to each other here),
//! plus the value in `sim::Sample`.
//!
//! A [`Sink`] receives the channels once, then every row in their order: the CSV writer, the
//! online statistics of the summary and the in-memory time series are sinks, and a new format
//! (or a binding's arrays) is one more.

use crate::error::Result;
use crate::sim::{LoadSample, Sample, SimWorld, VesselSample};

/// A recorded quantity of a vessel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VesselQuantity {
    /// World x of the CG, m.
    X,
    /// World y of the CG, m.
    Y,
    /// Heave from equilibrium, m.
    Heave,
    /// Roll from equilibrium, deg.
    Roll,
    /// Pitch from equilibrium, deg.
    Pitch,
    /// Yaw from the heading, deg.
    Yaw,
}

impl VesselQuantity {
    /// All, in column order.
    pub const ALL: [VesselQuantity; 6] = [
        VesselQuantity::X,
        VesselQuantity::Y,
        VesselQuantity::Heave,
        VesselQuantity::Roll,
        VesselQuantity::Pitch,
        VesselQuantity::Yaw,
    ];

    /// Column suffix (after `<id>.`) and unit.
    pub fn suffix_and_unit(self) -> (&'static str, &'static str) {
        match self {
            VesselQuantity::X => ("x_m", "m"),
            VesselQuantity::Y => ("y_m", "m"),
            VesselQuantity::Heave => ("heave_m", "m"),
            VesselQuantity::Roll => ("roll_deg", "deg"),
            VesselQuantity::Pitch => ("pitch_deg", "deg"),
            VesselQuantity::Yaw => ("yaw_deg", "deg"),
        }
    }

    /// The recorded value (in the channel's unit) of a sample.
    pub fn value(self, v: &VesselSample) -> f64 {
        match self {
            VesselQuantity::X => v.x,
            VesselQuantity::Y => v.y,
            VesselQuantity::Heave => v.heave,
            VesselQuantity::Roll => v.roll.to_degrees(),
            VesselQuantity::Pitch => v.pitch.to_degrees(),
            VesselQuantity::Yaw => v.yaw.to_degrees(),
        }
    }
}

/// A recorded quantity of a load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadQuantity {
    /// World x, m.
    X,
    /// World y, m.
    Y,
    /// World z, m.
    Z,
    /// Swing from the vertical, deg.
    Swing,
    /// Wire tension (instantaneous: the force of the last step), N.
    Tension,
    /// Unstretched wire length, m.
    RopeLength,
    /// Signed swing in the world x–z plane, deg.
    SwingX,
    /// Signed swing in the world y–z plane, deg.
    SwingY,
    /// Wire stretch (negative when slack), m.
    Stretch,
    /// Winch line speed (payout positive), m/s.
    WinchSpeed,
    /// Submerged fraction of the load's volume.
    SubmergedFraction,
}

impl LoadQuantity {
    /// All, in column order.
    pub const ALL: [LoadQuantity; 11] = [
        LoadQuantity::X,
        LoadQuantity::Y,
        LoadQuantity::Z,
        LoadQuantity::Swing,
        LoadQuantity::Tension,
        LoadQuantity::RopeLength,
        LoadQuantity::SwingX,
        LoadQuantity::SwingY,
        LoadQuantity::Stretch,
        LoadQuantity::WinchSpeed,
        LoadQuantity::SubmergedFraction,
    ];

    /// Column suffix (after `<id>.`) and unit.
    pub fn suffix_and_unit(self) -> (&'static str, &'static str) {
        match self {
            LoadQuantity::X => ("x_m", "m"),
            LoadQuantity::Y => ("y_m", "m"),
            LoadQuantity::Z => ("z_m", "m"),
            LoadQuantity::Swing => ("swing_deg", "deg"),
            LoadQuantity::Tension => ("tension_n", "N"),
            LoadQuantity::RopeLength => ("rope_length_m", "m"),
            LoadQuantity::SwingX => ("swing_x_deg", "deg"),
            LoadQuantity::SwingY => ("swing_y_deg", "deg"),
            LoadQuantity::Stretch => ("stretch_m", "m"),
            LoadQuantity::WinchSpeed => ("winch_speed_m_s", "m/s"),
            LoadQuantity::SubmergedFraction => ("submerged_fraction", "fraction"),
        }
    }

    /// The recorded value (in the channel's unit) of a sample.
    pub fn value(self, l: &LoadSample) -> f64 {
        match self {
            LoadQuantity::X => l.position.x,
            LoadQuantity::Y => l.position.y,
            LoadQuantity::Z => l.position.z,
            LoadQuantity::Swing => l.swing.to_degrees(),
            LoadQuantity::Tension => l.tension,
            LoadQuantity::RopeLength => l.rope_length,
            LoadQuantity::SwingX => l.swing_x.to_degrees(),
            LoadQuantity::SwingY => l.swing_y.to_degrees(),
            LoadQuantity::Stretch => l.stretch,
            LoadQuantity::WinchSpeed => l.winch_speed,
            LoadQuantity::SubmergedFraction => l.submerged_fraction,
        }
    }
}

/// Where a channel's values come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Source {
    /// Simulated time, s.
    Time,
    /// A quantity of vessel `index`.
    Vessel {
        /// Index of the vessel in the world.
        index: usize,
        /// The quantity.
        quantity: VesselQuantity,
    },
    /// A quantity of load `index`.
    Load {
        /// Index of the load in the world.
        index: usize,
        /// The quantity.
        quantity: LoadQuantity,
    },
}

/// One recorded channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Column name (`t_s`, `<id>.<suffix>`).
    pub name: String,
    /// Unit (`s`, `m`, `deg`, `N`).
    pub unit: &'static str,
    /// What it records.
    pub source: Source,
}

impl Channel {
    /// The channel's value in a sample.
    pub fn value(&self, s: &Sample) -> f64 {
        match self.source {
            Source::Time => s.t,
            Source::Vessel { index, quantity } => quantity.value(&s.vessels[index]),
            Source::Load { index, quantity } => quantity.value(&s.loads[index]),
        }
    }
}

/// The channels of a world, in column order: time, then every vessel's quantities, then every
/// load's.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Channels {
    /// The channels.
    pub list: Vec<Channel>,
}

impl Channels {
    /// The registry for vessels and loads with these ids.
    pub fn new(vessel_ids: &[&str], load_ids: &[&str]) -> Channels {
        let mut list = vec![Channel {
            name: "t_s".into(),
            unit: "s",
            source: Source::Time,
        }];
        for (index, id) in vessel_ids.iter().enumerate() {
            for quantity in VesselQuantity::ALL {
                let (suffix, unit) = quantity.suffix_and_unit();
                list.push(Channel {
                    name: format!("{id}.{suffix}"),
                    unit,
                    source: Source::Vessel { index, quantity },
                });
            }
        }
        for (index, id) in load_ids.iter().enumerate() {
            for quantity in LoadQuantity::ALL {
                let (suffix, unit) = quantity.suffix_and_unit();
                list.push(Channel {
                    name: format!("{id}.{suffix}"),
                    unit,
                    source: Source::Load { index, quantity },
                });
            }
        }
        Channels { list }
    }

    /// The registry of a world.
    pub fn of_world(world: &SimWorld) -> Channels {
        let v: Vec<&str> = world.vessel_models().map(|m| m.id.as_str()).collect();
        let l: Vec<&str> = world.load_models().map(|m| m.id.as_str()).collect();
        Channels::new(&v, &l)
    }

    /// Column names, in order.
    pub fn names(&self) -> Vec<String> {
        self.list.iter().map(|c| c.name.clone()).collect()
    }

    /// Number of channels.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The row of a sample, in column order.
    pub fn row(&self, s: &Sample) -> Vec<f64> {
        self.list.iter().map(|c| c.value(s)).collect()
    }

    /// Column index of a source.
    pub fn index_of(&self, source: Source) -> Option<usize> {
        self.list.iter().position(|c| c.source == source)
    }

    /// Column index of vessel `index`'s quantity.
    pub fn vessel(&self, index: usize, quantity: VesselQuantity) -> Option<usize> {
        self.index_of(Source::Vessel { index, quantity })
    }

    /// Column index of load `index`'s quantity.
    pub fn load(&self, index: usize, quantity: LoadQuantity) -> Option<usize> {
        self.index_of(Source::Load { index, quantity })
    }

    /// Column index of a name.
    pub fn by_name(&self, name: &str) -> Option<usize> {
        self.list.iter().position(|c| c.name == name)
    }
}

/// A receiver of a run's record: the channels once, then every row (values in the channels'
/// order and units), then the end.
pub trait Sink {
    /// Called once before the first row; the default does nothing.
    fn begin(&mut self, _channels: &Channels) -> Result<()> {
        Ok(())
    }

    /// One row (finite values only: a run stops before it would hand on a non-finite one).
    fn row(&mut self, row: &[f64]) -> Result<()>;

    /// Called once after the last row (also when the run stopped early); the default does
    /// nothing.
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}

/// A sink from a closure over rows.
pub struct RowFn<F: FnMut(&[f64]) -> Result<()>>(pub F);

impl<F: FnMut(&[f64]) -> Result<()>> Sink for RowFn<F> {
    fn row(&mut self, row: &[f64]) -> Result<()> {
        (self.0)(row)
    }
}
