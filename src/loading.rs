//! Loading conditions: the fullness and presence of every object, starting from the design
//! state and overridden per derived object or per group (`--fill NAME=FRACTION`).

use crate::error::{Error, Result};
use crate::ship::{ObjectState, Ship};

/// The state of every object of a ship, in the order of [`Ship::objects`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoadingCondition {
    /// One state per object.
    pub states: Vec<ObjectState>,
}

impl LoadingCondition {
    /// The design loading condition of the spec.
    pub fn design(ship: &Ship) -> Self {
        LoadingCondition {
            states: ship.objects.iter().map(|o| o.design_state).collect(),
        }
    }

    /// Sets the fullness of every object whose group is `name`, or of the object whose id is
    /// `name` (an id takes precedence over a group of the same name).
    pub fn fill(&mut self, ship: &Ship, name: &str, fullness: f64) -> Result<()> {
        if !(0.0..=1.0).contains(&fullness) {
            return Err(Error::input(
                format!("--fill {name}"),
                format!("fullness must lie in [0, 1], found {fullness}"),
            ));
        }
        let by_id: Vec<usize> = (0..ship.objects.len())
            .filter(|&k| ship.objects[k].id == name)
            .collect();
        let hits = if by_id.is_empty() {
            (0..ship.objects.len())
                .filter(|&k| ship.objects[k].group.as_deref() == Some(name))
                .collect()
        } else {
            by_id
        };
        if hits.is_empty() {
            let mut groups: Vec<&str> = ship
                .objects
                .iter()
                .filter_map(|o| o.group.as_deref())
                .collect();
            groups.sort();
            groups.dedup();
            return Err(Error::input(
                format!("--fill {name}"),
                format!(
                    "no derived object or group of that name (groups: {})",
                    groups.join(", ")
                ),
            ));
        }
        // A fill that can change nothing (no content: no capacity or no density; and a CG
        // that does not move with fullness) is a mistake in the name, not a loading.
        let inert = |k: &usize| {
            let o = &ship.objects[*k];
            o.content_density * o.volume_capacity == 0.0
                && matches!(o.cg, crate::ship::CgRule::Fixed(_))
        };
        if hits.iter().all(inert) {
            let o = &ship.objects[hits[0]];
            return Err(Error::input(
                format!("--fill {name}"),
                format!(
                    "{} no content to fill (volume capacity {} m³, content density {} kg/m³) and a CG that does not move with fullness: the fill would change nothing",
                    if hits.len() == 1 {
                        format!("object {} has", o.id)
                    } else {
                        format!("none of the {} objects of the group has", hits.len())
                    },
                    o.volume_capacity,
                    o.content_density
                ),
            ));
        }
        for k in hits {
            self.states[k].fullness = fullness;
        }
        Ok(())
    }

    /// Applies fills (name, fullness): the groups' first, then the ids', each kind in the order
    /// given, so that an object's own fill wins over its group's whatever the order (names as
    /// in [`LoadingCondition::fill`]; a later fill of the same name wins).
    pub fn fill_all(&mut self, ship: &Ship, fills: &[(String, f64)]) -> Result<()> {
        let is_id = |name: &str| ship.objects.iter().any(|o| o.id == name);
        for ids in [false, true] {
            for (name, f) in fills.iter().filter(|(n, _)| is_id(n) == ids) {
                self.fill(ship, name, *f)?;
            }
        }
        Ok(())
    }

    /// Applies `NAME=FRACTION` strings as [`LoadingCondition::fill_all`] does.
    pub fn apply_fills(&mut self, ship: &Ship, fills: &[String]) -> Result<()> {
        let parsed: Vec<(String, f64)> =
            fills.iter().map(|f| parse_fill(f)).collect::<Result<_>>()?;
        self.fill_all(ship, &parsed)
    }
}

/// A `NAME=FRACTION` string (`--fill`) as its name and fraction (the range is checked by
/// [`LoadingCondition::fill`]).
pub fn parse_fill(f: &str) -> Result<(String, f64)> {
    let (name, value) = f
        .rsplit_once('=')
        .ok_or_else(|| Error::input(format!("--fill {f}"), "expected NAME=FRACTION"))?;
    let v: f64 = value.trim().parse().map_err(|_| {
        Error::input(
            format!("--fill {f}"),
            format!("expected a number, found \"{value}\""),
        )
    })?;
    Ok((name.trim().to_string(), v))
}
