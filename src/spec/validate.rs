//! Checks a [`ShipSpec`] and turns it into a [`Ship`]: SI units, one null rule, every object's
//! design state resolved through the override layers, and named warnings for missing data.
//!
//! Override layers (model book §1.2) are applied in the order `common`, `baseByID`,
//! `derivedByGroup`, `derivedByID`, a later layer winning. Unlike Vessel.js, an override key is
//! authoritative even when the base state lacks it (Vessel.js silently drops such overrides,
//! bug 14), and fullness must lie in [0, 1] (bug 15).

use foldhash::HashMap;
use std::sync::Arc;

use nalgebra::Vector3;

use super::{BaseObjectSpec, BaseRefSpec, Field, ShipSpec, StateSpec};
use crate::error::{Error, Result, shown};
use crate::hull::OffsetGrid;
use crate::hydrostatics::offsets::OffsetHydrostatics;
use crate::ship::{
    Bulkhead, CgRule, Deck, DesignParameters, HullDimensions, ObjectState, Ship, ShipObject,
};
use crate::units::KNOT;

/// The structural coefficient K used when a spec gives none (the value of every public spec).
pub const DEFAULT_K: f64 = 0.032;

/// The least main dimension (LOA, BOA, Depth) of a hull, m: 1 mm, the least draft `--draft`
/// takes.
pub const MIN_DIMENSION: f64 = 1e-3;

struct Ctx<'a> {
    file: &'a str,
    warnings: Vec<String>,
}

impl Ctx<'_> {
    fn err(&self, path: impl Into<String>, reason: impl Into<String>) -> Error {
        Error::spec(self.file, path, reason)
    }

    fn finite(&self, path: impl FnOnce() -> String, v: f64) -> Result<f64> {
        if v.is_finite() && v.abs() <= MAX_SPEC_NUMBER {
            Ok(v)
        } else {
            Err(self.err(
                path(),
                format!(
                    "expected a finite number of magnitude at most {MAX_SPEC_NUMBER:e}, found {}",
                    shown(v)
                ),
            ))
        }
    }

    fn positive(&self, path: impl FnOnce() -> String, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 && v <= MAX_SPEC_NUMBER {
            Ok(v)
        } else {
            Err(self.err(
                path(),
                format!(
                    "expected a positive number up to {MAX_SPEC_NUMBER:e}, found {}",
                    shown(v)
                ),
            ))
        }
    }

    /// A main dimension of the hull (LOA, BOA, Depth): at least [`MIN_DIMENSION`] (a hull of
    /// 1e-300 m was read, and its hydrostatics printed as zeros).
    fn dimension(&self, path: impl FnOnce() -> String, v: f64) -> Result<f64> {
        if v.is_finite() && (MIN_DIMENSION..=MAX_SPEC_NUMBER).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                path(),
                format!(
                    "expected a length from {MIN_DIMENSION} m to {MAX_SPEC_NUMBER:e} m, found {}",
                    shown(v)
                ),
            ))
        }
    }

    fn non_negative(&self, path: impl FnOnce() -> String, v: f64) -> Result<f64> {
        if v.is_finite() && (0.0..=MAX_SPEC_NUMBER).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                path(),
                format!(
                    "expected a non-negative number up to {MAX_SPEC_NUMBER:e}, found {}",
                    shown(v)
                ),
            ))
        }
    }

    fn fullness(&self, path: impl FnOnce() -> String, v: &Field) -> Result<f64> {
        match v.as_f64() {
            Some(f) if (0.0..=1.0).contains(&f) => Ok(f),
            Some(f) => Err(self.err(
                path(),
                format!("fullness must lie in [0, 1], found {}", shown(f)),
            )),
            None => Err(self.err(path(), format!("expected a number in [0, 1], found {v}"))),
        }
    }
}

/// The largest magnitude of any number in a spec (m, kg, kg/m³, …): 1e9 holds every ship
/// (a million-tonne displacement is 1e9 kg) and keeps every product of the hydrostatics and
/// inertia far from overflow.
pub const MAX_SPEC_NUMBER: f64 = 1e9;

/// The largest offsets table (waterlines × stations): 20,000 offsets, far beyond any real
/// table of offsets, keep the mesh and hydrostatics below a second.
pub const MAX_OFFSET_CELLS: usize = 20_000;

/// The largest number of derived objects in a spec.
pub const MAX_OBJECTS: usize = 10_000;

/// Vessel.js fields that keel knowingly does not read (drawing styles, buttock lines, hull
/// features that only the drawing uses, descriptive affiliations and capabilities): ignored
/// without a warning. Every other unknown field gets one.
pub const VESSELJS_UNUSED: [&str; 10] = [
    "header",
    "data",
    "buttockHeights",
    "style",
    "affiliations",
    "capabilities",
    "bulb",
    "transom",
    "cstern",
    "appendices",
];

/// Validates a parsed spec. `file` names it in errors and warnings; `name` is the ship's name.
pub fn validate(spec: &ShipSpec, file: &str, name: &str) -> Result<Ship> {
    let mut cx = Ctx {
        file,
        warnings: Vec::new(),
    };
    let dims = hull_dimensions(&cx, spec)?;
    let grid = offsets_grid(&cx, spec, &dims)?;
    let offsets = OffsetHydrostatics::new(grid);
    let design = design_parameters(&mut cx, spec, &offsets)?;
    let decks = decks(&mut cx, spec)?;
    let bulkheads = bulkheads(&cx, spec)?;
    let g = offsets.grid();
    let bounds = (
        g.x.first().copied().unwrap_or(0.0),
        g.x.last().copied().unwrap_or(dims.loa),
        dims.boa / 2.0,
        dims.depth,
    );
    let objects = objects(&mut cx, spec, bounds)?;
    for d in &decks {
        // A deck given a plate that misses the hull is most likely misplaced.
        let given = d.breadth > 0.0 && d.x_fwd > d.x_aft && d.thickness * d.density > 0.0;
        if given && crate::polygon::area_properties(&d.plate(g)).area == 0.0 {
            let zc = d.z_floor + d.thickness / 2.0;
            let wide = g.waterline_extended(zc).into_iter().fold(0.0, f64::max);
            cx.warnings.push(format!(
                "{file}: structure.decks.{}: the deck (x {} to {} m, y {} ± {} m) misses the hull, which spans x {} to {} m and y ± {} m at the deck's mid-thickness (z {} m): it weighs nothing",
                d.name,
                shown(d.x_aft),
                shown(d.x_fwd),
                shown(d.y_centre),
                shown(d.breadth / 2.0),
                shown(bounds.0),
                shown(bounds.1),
                shown(wide),
                shown(zc)
            ));
        }
    }
    let top = dims.depth.min(g.z_top());
    for b in &bulkheads {
        let area = crate::polygon::area_properties(&b.plate(g, top)).area;
        if b.thickness * b.density > 0.0 && area == 0.0 {
            cx.warnings.push(format!(
                "{file}: structure.bulkheads.{}: the hull's section at the bulkhead's mid-thickness (x {} m) has no area (the hull spans x {} to {} m): it weighs nothing",
                b.name,
                shown(b.x_aft + b.thickness / 2.0),
                shown(bounds.0),
                shown(bounds.1)
            ));
        }
    }
    for path in &spec.ignored {
        let last = path.rsplit('.').next().unwrap_or(path);
        if !VESSELJS_UNUSED.contains(&last) {
            cx.warnings
                .push(format!("{file}: {path}: not a field keel reads; ignored"));
        }
    }
    Ok(Ship {
        name: name.to_string(),
        dims,
        offsets,
        design,
        decks,
        bulkheads,
        objects,
        warnings: cx.warnings,
    })
}

fn hull_dimensions(cx: &Ctx, spec: &ShipSpec) -> Result<HullDimensions> {
    let a = &spec.structure.hull.attributes;
    let p = "structure.hull.attributes";
    let opt = |name: &str, v: Option<f64>| -> Result<Option<f64>> {
        v.map(|v| cx.finite(|| format!("{p}.{name}"), v))
            .transpose()
    };
    let plr = opt("prismaticLengthRatio", a.prismatic_length_ratio)?;
    if let Some(d) = plr
        && !(0.0..=1.0).contains(&d)
    {
        return Err(cx.err(
            format!("{p}.prismaticLengthRatio"),
            format!("expected a value in [0, 1], found {d}"),
        ));
    }
    let loa = cx.dimension(|| format!("{p}.LOA"), a.loa)?;
    // The perpendiculars lie on the hull's length (x from the aft end of the offsets).
    let perpendicular = |name: &str, v: Option<f64>| -> Result<Option<f64>> {
        match opt(name, v)? {
            Some(x) if !(0.0..=loa).contains(&x) => Err(cx.err(
                format!("{p}.{name}"),
                format!(
                    "expected an x from 0 to LOA = {} m (from the aft end of the offsets), found {}",
                    shown(loa),
                    shown(x)
                ),
            )),
            x => Ok(x),
        }
    };
    let app = perpendicular("APP", a.app)?;
    let fpp = perpendicular("FPP", a.fpp)?;
    if let (Some(ap), Some(fp)) = (app, fpp)
        && ap >= fp
    {
        return Err(Error::spec(
            cx.file,
            format!("{p}.APP"),
            format!(
                "the aft perpendicular ({ap} m) must lie aft of the fore perpendicular FPP ({fp} m)"
            ),
        ));
    }
    Ok(HullDimensions {
        loa,
        boa: cx.dimension(|| format!("{p}.BOA"), a.boa)?,
        depth: cx.dimension(|| format!("{p}.Depth"), a.depth)?,
        app,
        fpp,
        prismatic_length_ratio: plr,
    })
}

fn offsets_grid(cx: &Ctx, spec: &ShipSpec, dims: &HullDimensions) -> Result<OffsetGrid> {
    let hb = &spec.structure.hull.half_breadths;
    let p = "structure.hull.halfBreadths";
    let (m, n) = (hb.waterlines.len(), hb.stations.len());
    if m * n > MAX_OFFSET_CELLS {
        return Err(cx.err(
            format!("{p}.table"),
            format!(
                "{m} waterlines × {n} stations is more than the limit of {MAX_OFFSET_CELLS} offsets"
            ),
        ));
    }
    if m < 2 {
        return Err(cx.err(
            format!("{p}.waterlines"),
            format!("expected at least 2 waterlines, found {m}"),
        ));
    }
    if n < 2 {
        return Err(cx.err(
            format!("{p}.stations"),
            format!("expected at least 2 stations, found {n}"),
        ));
    }
    for (j, w) in hb.waterlines.iter().enumerate() {
        cx.finite(|| format!("{p}.waterlines[{j}]"), *w)?;
        if j > 0 && *w < hb.waterlines[j - 1] {
            return Err(cx.err(
                format!("{p}.waterlines[{j}]"),
                format!(
                    "waterlines must not decrease, found {w} after {}",
                    hb.waterlines[j - 1]
                ),
            ));
        }
    }
    if hb.waterlines[m - 1] <= hb.waterlines[0] {
        return Err(cx.err(format!("{p}.waterlines"), "the waterlines span no height"));
    }
    // Offsets are fractions: stations of LOA (0 aft to 1 forward), waterlines of the depth
    // from the baseline (above 1 where the hull rises above the depth), half-breadths of
    // BOA/2. Beyond these by more than 5 % the table contradicts the main dimensions.
    const SLACK: f64 = 0.05;
    if let Some(j) = hb.waterlines.iter().position(|w| *w < -SLACK) {
        return Err(cx.err(
            format!("{p}.waterlines[{j}]"),
            format!(
                "expected a fraction of the depth above the baseline (0 or more), found {}",
                hb.waterlines[j]
            ),
        ));
    }
    for (i, s) in hb.stations.iter().enumerate() {
        cx.finite(|| format!("{p}.stations[{i}]"), *s)?;
        if !(-SLACK..=1.0 + SLACK).contains(s) {
            return Err(cx.err(
                format!("{p}.stations[{i}]"),
                format!("expected a fraction of LOA from 0 (aft) to 1 (forward), found {s}"),
            ));
        }
        if i > 0 && *s <= hb.stations[i - 1] {
            return Err(cx.err(
                format!("{p}.stations[{i}]"),
                format!(
                    "stations must increase, found {s} after {}",
                    hb.stations[i - 1]
                ),
            ));
        }
    }
    if hb.table.len() != m {
        return Err(cx.err(
            format!("{p}.table"),
            format!(
                "expected {m} rows (one per waterline), found {}",
                hb.table.len()
            ),
        ));
    }
    let mut h = Vec::with_capacity(m);
    let mut any = false;
    for (j, row) in hb.table.iter().enumerate() {
        if row.len() != n {
            return Err(cx.err(
                format!("{p}.table[{j}]"),
                format!("expected {n} values (one per station), found {}", row.len()),
            ));
        }
        let mut out = Vec::with_capacity(n);
        for (i, v) in row.iter().enumerate() {
            let v = match v {
                None => 0.0,
                Some(v) => cx.non_negative(|| format!("{p}.table[{j}][{i}]"), *v)?,
            };
            if v > 1.0 + SLACK {
                return Err(cx.err(
                    format!("{p}.table[{j}][{i}]"),
                    format!(
                        "expected a fraction of half the beam (BOA/2) from 0 to 1, found {v}: wider than the hull's BOA"
                    ),
                ));
            }
            // (A half-breadth below a hundredth of a millimetre counts as none: a table of
            // 1e-320 was read as a hull of no volume.)
            any |= v * dims.boa / 2.0 >= 1e-2 * MIN_DIMENSION;
            out.push(v * dims.boa / 2.0);
        }
        h.push(out);
    }
    if !any {
        return Err(cx.err(
            format!("{p}.table"),
            "every half-breadth is zero, null or below 0.01 mm: there is no hull",
        ));
    }
    let top_valid = (0..n)
        .map(|i| {
            (0..m)
                .rev()
                .find(|&j| hb.table[j][i].is_some())
                .unwrap_or(0)
        })
        .collect();
    Ok(OffsetGrid {
        top_valid,
        x: hb.stations.iter().map(|s| s * dims.loa).collect(),
        z: hb.waterlines.iter().map(|w| w * dims.depth).collect(),
        h,
    })
}

/// Reads an optional number from `calculationParameters`; empty strings and null count as
/// missing (public specs use ""), other strings are errors.
fn param(cx: &Ctx, spec: &ShipSpec, key: &str) -> Result<Option<f64>> {
    let path = || format!("designState.calculationParameters.{key}");
    match spec.design_state.calculation_parameters.get(key) {
        None => Ok(None),
        Some(v) if v.is_unset() => Ok(None),
        Some(Field::Number(x)) => Ok(Some(cx.finite(path, *x)?)),
        Some(v) => Err(cx.err(path(), format!("expected a number, found {v}"))),
    }
}

fn design_parameters(
    cx: &mut Ctx,
    spec: &ShipSpec,
    offsets: &OffsetHydrostatics,
) -> Result<DesignParameters> {
    let p = "designState.calculationParameters";
    let draft = match param(cx, spec, "Draft_design")? {
        Some(t) => t,
        None => {
            return Err(cx.err(
                format!("{p}.Draft_design"),
                "missing: the design draft is required",
            ));
        }
    };
    let top = offsets.grid().z_top();
    if !(draft > offsets.grid().z_bottom() && draft <= top) {
        return Err(cx.err(
            format!("{p}.Draft_design"),
            format!("expected a draft within the hull (above the bottom, at most {top} m), found {draft}"),
        ));
    }
    let at_design = offsets.at_draft(draft);
    let lwl = match param(cx, spec, "LWL_design")? {
        Some(l) => cx.positive(|| format!("{p}.LWL_design"), l)?,
        None => {
            cx.warnings.push(format!(
                "{}: {p}.LWL_design missing: using the waterline length at the design draft, {:.3} m",
                cx.file, at_design.lwl
            ));
            at_design.lwl
        }
    };
    let cb = match param(cx, spec, "Cb_design")? {
        Some(c) if c > 0.0 && c <= 1.0 => c,
        Some(c) => {
            return Err(cx.err(
                format!("{p}.Cb_design"),
                format!("expected a value in (0, 1], found {c}"),
            ));
        }
        None => {
            cx.warnings.push(format!(
                "{}: {p}.Cb_design missing: using the block coefficient at the design draft, {:.4}",
                cx.file, at_design.cb
            ));
            at_design.cb
        }
    };
    let speed_kn = match param(cx, spec, "speed")? {
        Some(v) => cx.non_negative(|| format!("{p}.speed"), v)?,
        None => {
            cx.warnings
                .push(format!("{}: {p}.speed missing: using 0 kn", cx.file));
            0.0
        }
    };
    let k = match param(cx, spec, "K")? {
        // K = 0 is a ship without a hull-steel estimate (every weight given as an object).
        Some(k) => cx.non_negative(|| format!("{p}.K"), k)?,
        None => {
            cx.warnings.push(format!(
                "{}: {p}.K missing: using K = {DEFAULT_K} for the hull steel weight",
                cx.file
            ));
            DEFAULT_K
        }
    };
    let mut radii = [None; 3];
    for (r, key) in radii.iter_mut().zip(["kxx", "kyy", "kzz"]) {
        if let Some(v) = param(cx, spec, key)? {
            *r = Some(cx.positive(|| format!("{p}.{key}"), v)?);
        }
    }
    let gyration_radii = match radii {
        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
        [None, None, None] => None,
        _ => {
            return Err(Error::spec(
                cx.file,
                format!("{p}.kxx"),
                "give all three radii of gyration kxx, kyy and kzz (m) or none",
            ));
        }
    };
    Ok(DesignParameters {
        lwl,
        draft,
        cb,
        speed: speed_kn * KNOT,
        k,
        gyration_radii,
    })
}

fn decks(cx: &mut Ctx, spec: &ShipSpec) -> Result<Vec<Deck>> {
    let mut out = Vec::new();
    for (name, d) in spec.structure.decks.iter() {
        let p = format!("structure.decks.{name}");
        let (mut x_aft, mut x_fwd) = (
            cx.finite(|| format!("{p}.xAft"), d.x_aft)?,
            cx.finite(|| format!("{p}.xFwd"), d.x_fwd)?,
        );
        if x_aft > x_fwd {
            cx.warnings.push(format!(
                "{}: {p}: xAft ({x_aft}) > xFwd ({x_fwd}): the two are swapped",
                cx.file
            ));
            std::mem::swap(&mut x_aft, &mut x_fwd);
        }
        out.push(Deck {
            name: name.to_string(),
            z_floor: cx.finite(|| format!("{p}.zFloor"), d.z_floor)?,
            thickness: cx.non_negative(|| format!("{p}.thickness"), d.thickness)?,
            x_aft,
            x_fwd,
            y_centre: cx.finite(|| format!("{p}.yCentre"), d.y_centre)?,
            breadth: cx.non_negative(|| format!("{p}.breadth"), d.breadth)?,
            density: cx.non_negative(|| format!("{p}.density"), d.density)?,
        });
    }
    Ok(out)
}

fn bulkheads(cx: &Ctx, spec: &ShipSpec) -> Result<Vec<Bulkhead>> {
    spec.structure
        .bulkheads
        .iter()
        .map(|(name, b)| {
            let p = format!("structure.bulkheads.{name}");
            Ok(Bulkhead {
                name: name.to_string(),
                x_aft: cx.finite(|| format!("{p}.xAft"), b.x_aft)?,
                thickness: cx.non_negative(|| format!("{p}.thickness"), b.thickness)?,
                density: cx.non_negative(|| format!("{p}.density"), b.density)?,
            })
        })
        .collect()
}

/// A base object after checking, with the path it came from.
struct Base<'a> {
    spec: &'a BaseObjectSpec<'a>,
    /// The id and STL file name as the ship's objects keep them (one copy per base object).
    id: Arc<str>,
    file_3d: Option<Arc<str>>,
    path: BasePath,
    cg: CgRule,
    box_dims: Option<Vector3<f64>>,
}

/// Where a base object is: `baseObjects[k]`, or inline as `derivedObjects[k].baseObject`
/// (spelled out only when a message needs it).
#[derive(Clone, Copy)]
enum BasePath {
    Listed(usize),
    Inline(usize),
}

impl std::fmt::Display for BasePath {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            BasePath::Listed(k) => write!(f, "baseObjects[{k}]"),
            BasePath::Inline(k) => write!(f, "derivedObjects[{k}].baseObject"),
        }
    }
}

fn check_base<'a>(cx: &mut Ctx, b: &'a BaseObjectSpec<'a>, path: BasePath) -> Result<Base<'a>> {
    check_layer(cx, &b.base_state, || format!("{path}.baseState"))?;
    let w = &b.weight_information;
    let wp = WeightPath(path);
    cx.non_negative(|| format!("{wp}.lightweight"), w.lightweight)?;
    if let Some(v) = w.content_density {
        cx.non_negative(|| format!("{wp}.contentDensity"), v)?;
    }
    if let Some(v) = w.volume_capacity {
        cx.non_negative(|| format!("{wp}.volumeCapacity"), v)?;
    }
    let box_dims = match &b.box_dimensions {
        None => None,
        Some(d) => Some(Vector3::new(
            cx.non_negative(|| format!("{path}.boxDimensions.length"), d.length)?,
            cx.non_negative(|| format!("{path}.boxDimensions.breadth"), d.breadth)?,
            cx.non_negative(|| format!("{path}.boxDimensions.height"), d.height)?,
        )),
    };
    // A tank: its free surface needs its box, and its capacity fits in it.
    let capacity = w.volume_capacity.unwrap_or(0.0);
    if capacity > 0.0 && w.content_density.unwrap_or(0.0) > 0.0 {
        match box_dims {
            Some(d) if d.x > 0.0 && d.y > 0.0 => {
                let room = d.x * d.y * d.z;
                // 1 %: the specs round their boxes' sides (feedBarge's tanks hold 0.4 % more
                // than their rounded boxes).
                if capacity > room * 1.01 {
                    cx.warnings.push(format!(
                        "{}: {wp}.volumeCapacity: {} m³ is more than its box holds ({room:.4} m³): its content's mass is the capacity's, its free surface the box's",
                        cx.file,
                        shown(capacity),
                    ));
                }
            }
            _ => cx.warnings.push(format!(
                "{}: {path}: a tank (volumeCapacity {} m³) without a box (boxDimensions of some length and breadth): the free surface of its liquid is not counted when it is partly filled",
                cx.file,
                shown(capacity)
            )),
        }
    }
    let cg = if let Some(m) = &w.fullness_cg_mapping {
        let mp = MappingPath(path);
        if m.fullnesses.is_empty() && m.cgs.len() == 1 {
            // Gunnerus has such mappings: one CG and no fullness; it can only mean a fixed CG.
            let c = m.cgs[0];
            for (a, v) in c.iter().enumerate() {
                cx.finite(|| format!("{mp}.cgs[0][{a}]"), *v)?;
            }
            cx.warnings.push(format!(
                "{}: {mp}: no fullnesses and one cg: used as a fixed CG",
                cx.file
            ));
            return Ok(Base {
                spec: b,
                id: Arc::from(b.id.as_ref()),
                file_3d: b.file_3d.as_deref().map(Arc::from),
                path,
                cg: CgRule::Fixed(Vector3::new(c[0], c[1], c[2])),
                box_dims,
            });
        }
        if m.fullnesses.is_empty() || m.fullnesses.len() != m.cgs.len() {
            return Err(cx.err(
                mp.to_string(),
                format!(
                    "expected as many cgs as fullnesses (at least one), found {} and {}",
                    m.cgs.len(),
                    m.fullnesses.len()
                ),
            ));
        }
        for (k, (f, c)) in m.fullnesses.iter().zip(&m.cgs).enumerate() {
            let fp = || format!("{mp}.fullnesses[{k}]");
            cx.finite(fp, *f)?;
            if !(0.0..=1.0).contains(f) {
                return Err(cx.err(fp(), format!("a fullness lies in [0, 1], found {f}")));
            }
            if k > 0 && *f <= m.fullnesses[k - 1] {
                return Err(cx.err(fp(), "fullnesses must increase"));
            }
            for (a, v) in c.iter().enumerate() {
                cx.finite(|| format!("{mp}.cgs[{k}][{a}]"), *v)?;
            }
        }
        // Outside its fullnesses the CG is the nearest end's: say so when a loading can fall
        // there (every shipped mapping runs from 0 to 1).
        let (lo, hi) = (m.fullnesses[0], m.fullnesses[m.fullnesses.len() - 1]);
        if lo > 0.0 || hi < 1.0 {
            cx.warnings.push(format!(
                "{}: {mp}.fullnesses: covers fullness {} to {} only: outside that the CG is the nearest end's ({} below, {} above)",
                cx.file,
                shown(lo),
                shown(hi),
                shown(lo),
                shown(hi)
            ));
        }
        // Checked: collected straight into the shared list (one allocation).
        CgRule::Mapping(
            m.fullnesses
                .iter()
                .zip(&m.cgs)
                .map(|(f, c)| (*f, Vector3::new(c[0], c[1], c[2])))
                .collect(),
        )
    } else if let Some(c) = w.cg {
        for (a, v) in c.iter().enumerate() {
            cx.finite(|| format!("{wp}.cg[{a}]"), *v)?;
        }
        CgRule::Fixed(Vector3::new(c[0], c[1], c[2]))
    } else {
        CgRule::Fixed(Vector3::new(0.0, 0.0, box_dims.map_or(0.0, |d| d.z / 2.0)))
    };
    Ok(Base {
        spec: b,
        id: Arc::from(b.id.as_ref()),
        file_3d: b.file_3d.as_deref().map(Arc::from),
        path,
        cg,
        box_dims,
    })
}

/// `….weightInformation` of a base object.
#[derive(Clone, Copy)]
struct WeightPath(BasePath);

impl std::fmt::Display for WeightPath {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{}.weightInformation", self.0)
    }
}

/// `….weightInformation.fullnessCGMapping` of a base object.
#[derive(Clone, Copy)]
struct MappingPath(BasePath);

impl std::fmt::Display for MappingPath {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "{}.weightInformation.fullnessCGMapping", self.0)
    }
}

/// The state values of an object: each key (by its index in [`StateSpec::KEYS`]) with its
/// value and the number of the layer it came from (see `layer_path`).
#[derive(Default)]
struct Layered<'a>([Option<(&'a Field<'a>, u8)>; 5]);

impl<'a> Layered<'a> {
    fn get(&self, key: usize) -> Option<(&'a Field<'a>, u8)> {
        self.0[key]
    }
}

/// Overlays one layer of state values. Empty strings (how public specs leave a value unset) and
/// nulls are skipped and listed in `empty` (layer, key) for a warning.
fn overlay<'a>(
    state: &mut Layered<'a>,
    empty: &mut Vec<(u8, &'static str)>,
    layer: &'a StateSpec<'a>,
    k: u8,
) {
    for (i, key, v) in layer.iter() {
        if v.is_unset() {
            empty.push((k, key));
            continue;
        }
        state.0[i] = Some((v, k));
    }
}

/// Checks the state keys of one override layer: positions are numbers, `fullness` lies in
/// [0, 1], `exists` is a boolean (empty strings and null are "not given", as in the layering).
fn check_layer(cx: &Ctx, layer: &StateSpec, path: impl Fn() -> String) -> Result<()> {
    for (_, k, v) in layer.iter() {
        let given = !v.is_null() && v.as_str() != Some("");
        if !given {
            continue;
        }
        let number = v
            .as_f64()
            .is_some_and(|x| x.is_finite() && x.abs() <= MAX_SPEC_NUMBER);
        match k {
            "xCentre" | "yCentre" | "zBase" if !number => {
                return Err(cx.err(
                    format!("{}.{k}", path()),
                    format!("expected a number, found {v}"),
                ));
            }
            "fullness" => {
                cx.fullness(|| format!("{}.{k}", path()), v)?;
            }
            "exists" if !matches!(v, Field::Bool(_)) => {
                return Err(cx.err(
                    format!("{}.{k}", path()),
                    format!("expected true or false, found {v}"),
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

fn objects(cx: &mut Ctx, spec: &ShipSpec, bounds: (f64, f64, f64, f64)) -> Result<Vec<ShipObject>> {
    let mut bases: HashMap<&str, Base> =
        HashMap::with_capacity_and_hasher(spec.base_objects.len(), Default::default());
    for (k, b) in spec.base_objects.iter().enumerate() {
        let base = check_base(cx, b, BasePath::Listed(k))?;
        if bases.insert(&b.id, base).is_some() {
            cx.warnings.push(format!(
                "{}: baseObjects[{k}].id: duplicate id \"{}\": the later one is used",
                cx.file, b.id
            ));
        }
    }
    let ov = &spec.design_state.object_overrides;
    let op = "designState.objectOverrides";
    // Every layer is checked on its own, also where a later layer shadows it.
    check_layer(cx, &ov.common, || format!("{op}.common"))?;
    for (name, layers) in [
        ("baseByID", &ov.base_by_id),
        ("derivedByGroup", &ov.derived_by_group),
        ("derivedByID", &ov.derived_by_id),
    ] {
        for (k, l) in layers.iter() {
            check_layer(cx, l, || format!("{op}.{name}.{k}"))?;
        }
    }
    for (k, d) in spec.derived_objects.iter().enumerate() {
        check_layer(cx, &d.reference_state, || {
            format!("derivedObjects[{k}].referenceState")
        })?;
    }
    if spec.derived_objects.len() > MAX_OBJECTS {
        return Err(cx.err(
            "derivedObjects",
            format!(
                "{} objects is more than the limit of {MAX_OBJECTS}",
                spec.derived_objects.len()
            ),
        ));
    }
    // The warnings of unused derivedByID overrides go here, once every id is known.
    let unused_at = cx.warnings.len();
    // Objects by id; of a repeated id, the later object replaces the earlier (which leaves a
    // hole in `out`).
    let mut out: Vec<Option<ShipObject>> = Vec::with_capacity(spec.derived_objects.len());
    let mut placed: HashMap<&str, usize> =
        HashMap::with_capacity_and_hasher(spec.derived_objects.len(), Default::default());
    // Reused from object to object.
    let mut empty: Vec<(u8, &str)> = Vec::new();
    // Which baseByID and derivedByGroup overrides some object takes.
    let mut base_used = vec![false; ov.base_by_id.len()];
    let mut group_used = vec![false; ov.derived_by_group.len()];
    for (k, d) in spec.derived_objects.iter().enumerate() {
        let p = DerivedPath(k);
        let inline;
        let base = match &d.base_object {
            BaseRefSpec::Id(id) => bases.get(id.as_ref()).ok_or_else(|| {
                cx.err(
                    format!("{p}.baseObject"),
                    format!("unknown base object \"{id}\""),
                )
            })?,
            BaseRefSpec::Inline(b) => {
                inline = check_base(cx, b, BasePath::Inline(k))?;
                &inline
            }
        };
        let group = match (d.affiliations.group.as_ref(), d.group.as_ref()) {
            (Some(Field::Str(s)), _) | (None, Some(Field::Str(s))) => Some(s.to_string()),
            (None, None) | (Some(Field::Null), _) | (None, Some(Field::Null)) => None,
            (Some(v), _) => {
                return Err(Error::spec(
                    cx.file,
                    format!("{p}.affiliations.group"),
                    format!("expected a group name (a string), found {v}"),
                ));
            }
            (None, Some(v)) => {
                return Err(Error::spec(
                    cx.file,
                    format!("{p}.group"),
                    format!("expected a group name (a string), found {v}"),
                ));
            }
        };
        // Layers are numbered; their JSON paths are only spelled out for an error message.
        let layer_path = |k: u8| -> String {
            match k {
                0 => format!("{}.baseState", base.path),
                1 => format!("{p}.referenceState"),
                2 => format!("{op}.common"),
                3 => format!("{op}.baseByID.{}", base.spec.id),
                4 => format!("{op}.derivedByGroup.{}", group.as_deref().unwrap_or("")),
                _ => format!("{op}.derivedByID.{}", d.id),
            }
        };
        let mut state = Layered::default();
        empty.clear();
        overlay(&mut state, &mut empty, &base.spec.base_state, 0);
        overlay(&mut state, &mut empty, &d.reference_state, 1);
        overlay(&mut state, &mut empty, &ov.common, 2);
        if let Some(i) = ov.base_by_id.index_of(&base.spec.id) {
            overlay(&mut state, &mut empty, &ov.base_by_id.0[i].1, 3);
            base_used[i] = true;
        }
        if let Some(g) = &group
            && let Some(i) = ov.derived_by_group.index_of(g)
        {
            overlay(&mut state, &mut empty, &ov.derived_by_group.0[i].1, 4);
            group_used[i] = true;
        }
        if let Some(l) = ov.derived_by_id.get(&d.id) {
            overlay(&mut state, &mut empty, l, 5);
        }
        for &(k, key) in &empty {
            let w = format!("{}: {}.{key}: empty value ignored", cx.file, layer_path(k));
            if !cx.warnings.contains(&w) {
                cx.warnings.push(w);
            }
        }
        let num = |i: usize| -> Result<f64> {
            let key = StateSpec::KEYS[i];
            match state.get(i) {
                Some((v, path)) => v
                    .as_f64()
                    .filter(|x| x.is_finite() && x.abs() <= MAX_SPEC_NUMBER)
                    .ok_or_else(|| {
                        cx.err(
                            format!("{}.{key}", layer_path(path)),
                            format!("expected a number, found {v}"),
                        )
                    }),
                None => Err(cx.err(
                    format!("{p}.referenceState.{key}"),
                    "missing: an object needs xCentre, yCentre and zBase",
                )),
            }
        };
        let position = Vector3::new(
            num(StateSpec::X_CENTRE)?,
            num(StateSpec::Y_CENTRE)?,
            num(StateSpec::Z_BASE)?,
        );
        // An object must lie near the hull: within one length of the offsets fore and aft,
        // one beam to either side, from one depth below the base to 100 m above the deck.
        let (x0, x1, half, depth) = bounds;
        let len = x1 - x0;
        for (i, v, lo, hi) in [
            (StateSpec::X_CENTRE, position.x, x0 - len, x1 + len),
            (StateSpec::Y_CENTRE, position.y, -2.0 * half, 2.0 * half),
            (StateSpec::Z_BASE, position.z, -depth, depth + 100.0),
        ] {
            if !(lo..=hi).contains(&v) {
                let key = StateSpec::KEYS[i];
                let layer = state.get(i).map_or(1, |(_, l)| l);
                return Err(cx.err(
                    format!("{}.{key}", layer_path(layer)),
                    format!("{v} m lies far outside the hull (expected {lo:.1} to {hi:.1} m)"),
                ));
            }
        }
        let fullness = match state.get(StateSpec::FULLNESS) {
            Some((v, path)) => cx.fullness(|| format!("{}.fullness", layer_path(path)), v)?,
            None => 0.0,
        };
        let exists = match state.get(StateSpec::EXISTS) {
            None => true,
            Some((Field::Bool(b), _)) => *b,
            Some((v, path)) => {
                return Err(cx.err(
                    format!("{}.exists", layer_path(path)),
                    format!("expected true or false, found {v}"),
                ));
            }
        };
        if let Some(dims) = base.box_dims {
            let off = |c: &Vector3<f64>| {
                c.x.abs() > dims.x / 2.0 + 1e-6
                    || c.y.abs() > dims.y / 2.0 + 1e-6
                    || c.z < -1e-6
                    || c.z > dims.z + 1e-6
            };
            let outside = match &base.cg {
                CgRule::Fixed(c) => off(c),
                CgRule::Mapping(pts) => pts.iter().any(|p| off(&p.1)),
            };
            if outside {
                cx.warnings.push(format!(
                    "{}: {}.weightInformation: the CG relative to (xCentre, yCentre, zBase) lies outside the object's box, as if given in absolute coordinates (used as relative, as Vessel.js does)",
                    cx.file, base.path
                ));
            }
        }
        let w = &base.spec.weight_information;
        if let Some(prev) = placed.insert(d.id.as_ref(), out.len()) {
            cx.warnings.push(format!(
                "{}: {p}.id: duplicate id \"{}\": the later one is used",
                cx.file, d.id
            ));
            out[prev] = None;
        }
        out.push(Some(ShipObject {
            id: d.id.to_string(),
            base_id: base.id.clone(),
            group,
            box_dims: base.box_dims,
            lightweight: w.lightweight,
            content_density: w.content_density.unwrap_or(0.0),
            volume_capacity: w.volume_capacity.unwrap_or(0.0),
            cg: base.cg.clone(),
            file_3d: base.file_3d.clone(),
            design_state: ObjectState {
                position,
                fullness,
                exists,
            },
        }));
    }
    let mut unused: Vec<String> = Vec::new();
    for (layers, used, name, what) in [
        (
            &ov.base_by_id,
            &base_used,
            "baseByID",
            "no derived object uses this base object",
        ),
        (
            &ov.derived_by_group,
            &group_used,
            "derivedByGroup",
            "no derived object has this group",
        ),
    ] {
        for ((key, _), used) in layers.iter().zip(used) {
            if !used {
                unused.push(format!(
                    "{}: {op}.{name}.{key}: {what}; the override is unused",
                    cx.file
                ));
            }
        }
    }
    unused.extend(
        ov.derived_by_id
            .keys()
            .filter(|id| !placed.contains_key(id))
            .map(|id| {
                format!(
                    "{}: {op}.derivedByID.{id}: no derived object has this id; the override is unused",
                    cx.file
                )
            }),
    );
    cx.warnings.splice(unused_at..unused_at, unused);
    Ok(out.into_iter().flatten().collect())
}

/// `derivedObjects[k]`, spelled out only when a message needs it.
#[derive(Clone, Copy)]
struct DerivedPath(usize);

impl std::fmt::Display for DerivedPath {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "derivedObjects[{}]", self.0)
    }
}

/// Parses, validates and names a ship from JSON text.
pub fn ship_from_str(text: &str, file: &str, name: &str) -> Result<Ship> {
    let spec = super::parse(text, file)?;
    validate(&spec, file, name)
}

/// Loads and validates a ship specification file.
pub fn load_ship(path: &std::path::Path) -> Result<Ship> {
    let text = super::read_text(path)?;
    ship_from_str(&text, &path.display().to_string(), &super::file_stem(path))
}
