//! The checked ship: hull, structure, objects and design parameters in SI units, built from a
//! [`ShipSpec`](crate::spec::ShipSpec) by [`validate`](crate::spec::validate::validate). A plain
//! value: what is derived from it (mesh, structural weights) lives in
//! [`ShipModel`](crate::ship_model::ShipModel).

use nalgebra::Vector3;

use crate::hull::OffsetGrid;
use crate::hydrostatics::offsets::OffsetHydrostatics;

/// Default mesh refinement of the hull mesh of hydrostatics and GZ (sub-cells per offsets cell
/// edge), and the refinement of the shell that carries the hull steel's inertia.
pub const DEFAULT_MESH_REFINEMENT: usize = 2;

/// The largest mesh refinement accepted anywhere (command line and scenes); the triangle and
/// work limits of scenes (`scene::limits`) bound the cost of a run separately.
pub const MAX_MESH_REFINEMENT: usize = 32;

/// Hull dimensions from `structure.hull.attributes`, m.
#[derive(Debug, Clone, PartialEq)]
pub struct HullDimensions {
    /// Length spanned by the stations, m.
    pub loa: f64,
    /// Breadth overall, m.
    pub boa: f64,
    /// Moulded depth, m.
    pub depth: f64,
    /// x of the aft perpendicular, m, if the spec gives it.
    pub app: Option<f64>,
    /// x of the fore perpendicular, m, if the spec gives it.
    pub fpp: Option<f64>,
    /// Jensen's roll-model length ratio δ, if given.
    pub prismatic_length_ratio: Option<f64>,
}

/// Design parameters for the parametric hull weight (`designState.calculationParameters`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignParameters {
    /// Design waterline length L, m.
    pub lwl: f64,
    /// Design draft T, m.
    pub draft: f64,
    /// Design block coefficient.
    pub cb: f64,
    /// Design speed, m/s.
    pub speed: f64,
    /// Watson–Gilfillan structural coefficient K, t/m^2.72 (0: no hull-steel estimate).
    pub k: f64,
    /// Radii of gyration about G (kxx, kyy, kzz), m, from `calculationParameters.kxx`, `kyy`,
    /// `kzz`: when given, the inertia is m k² about the principal axes of the ship frame
    /// (instead of the sum over boxes, plates and the hull shell).
    pub gyration_radii: Option<[f64; 3]>,
}

/// A deck as an equivalent plate.
#[derive(Debug, Clone, PartialEq)]
pub struct Deck {
    /// Name.
    pub name: String,
    /// Height of the top face, m.
    pub z_floor: f64,
    /// Thickness, m.
    pub thickness: f64,
    /// Aft end, m.
    pub x_aft: f64,
    /// Fore end, m.
    pub x_fwd: f64,
    /// Transverse centre, m.
    pub y_centre: f64,
    /// Transverse extent, m.
    pub breadth: f64,
    /// Material density, kg/m³.
    pub density: f64,
}

impl Deck {
    /// The plate in plan, (x, y) in m: the hull's waterline at the deck's mid-thickness height
    /// (the sides continued vertically above the offsets) clipped to the deck's rectangle;
    /// empty where the rectangle misses the hull.
    pub fn plate(&self, grid: &OffsetGrid) -> Vec<[f64; 2]> {
        let b = grid.waterline_extended(self.z_floor + self.thickness / 2.0);
        let mut poly: Vec<[f64; 2]> = (0..grid.x.len()).map(|i| [grid.x[i], b[i]]).collect();
        poly.extend((0..grid.x.len()).rev().map(|i| [grid.x[i], -b[i]]));
        let half = self.breadth / 2.0;
        crate::polygon::clip_rect(
            &poly,
            self.x_aft,
            self.x_fwd,
            self.y_centre - half,
            self.y_centre + half,
        )
    }
}

/// A transverse bulkhead as an equivalent plate.
#[derive(Debug, Clone, PartialEq)]
pub struct Bulkhead {
    /// Name.
    pub name: String,
    /// x of the aft face, m.
    pub x_aft: f64,
    /// Thickness, m.
    pub thickness: f64,
    /// Material density, kg/m³.
    pub density: f64,
}

impl Bulkhead {
    /// The plate in the y–z plane, (y, z) in m: the hull's section at the bulkhead's
    /// mid-thickness, port side up and starboard side down, cut at `top` (the depth or the top
    /// of the offsets, the lower); of no area where the bulkhead lies outside the hull's length
    /// or at a pointed end.
    pub fn plate(&self, grid: &OffsetGrid, top: f64) -> Vec<[f64; 2]> {
        let col = grid.section(self.x_aft + self.thickness / 2.0);
        let mut port: Vec<[f64; 2]> = Vec::new();
        for j in 0..grid.z.len() {
            if grid.z[j] <= top {
                port.push([col[j], grid.z[j]]);
            } else {
                let (z0, z1) = (grid.z[j - 1], grid.z[j]);
                let t = if z1 > z0 { (top - z0) / (z1 - z0) } else { 0.0 };
                port.push([col[j - 1] + t * (col[j] - col[j - 1]), top]);
                break;
            }
        }
        let mut poly = port.clone();
        poly.extend(port.iter().rev().map(|p| [-p[0], p[1]]));
        poly
    }
}

/// Where an object's centre of gravity comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum CgRule {
    /// CG relative to (xCentre, yCentre, zBase) as a piecewise-linear function of fullness:
    /// (fullness, relative CG in m), fullness ascending.
    /// Shared by the objects of one base object.
    Mapping(std::sync::Arc<[(f64, Vector3<f64>)]>),
    /// A fixed relative CG, m.
    Fixed(Vector3<f64>),
}

/// The state of one object in a loading condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectState {
    /// Box centre in x, box centre in y, box bottom in z, m (ship frame).
    pub position: Vector3<f64>,
    /// Filled fraction of the capacity, in [0, 1].
    pub fullness: f64,
    /// Whether the object is on board.
    pub exists: bool,
}

/// A derived object together with its base object's data.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipObject {
    /// Derived object id.
    pub id: String,
    /// Base object id (shared by the objects of one base object).
    pub base_id: std::sync::Arc<str>,
    /// `affiliations.group` (or the top-level `group`).
    pub group: Option<String>,
    /// Box dimensions (length, breadth, height), m.
    pub box_dims: Option<Vector3<f64>>,
    /// Dry mass, kg.
    pub lightweight: f64,
    /// Content density, kg/m³.
    pub content_density: f64,
    /// Capacity, m³.
    pub volume_capacity: f64,
    /// CG rule.
    pub cg: CgRule,
    /// STL file named by the base object (visual only; shared by its objects).
    pub file_3d: Option<std::sync::Arc<str>>,
    /// State in the design loading condition (after all overrides).
    pub design_state: ObjectState,
}

/// A checked ship, ready for hydrostatics and weights.
#[derive(Debug, Clone)]
pub struct Ship {
    /// Name (file stem).
    pub name: String,
    /// Main dimensions.
    pub dims: HullDimensions,
    /// Offsets in metres and their cumulative integrals.
    pub offsets: OffsetHydrostatics,
    /// Design parameters (with documented fallbacks applied).
    pub design: DesignParameters,
    /// Decks.
    pub decks: Vec<Deck>,
    /// Bulkheads.
    pub bulkheads: Vec<Bulkhead>,
    /// Objects (derived objects with their base data).
    pub objects: Vec<ShipObject>,
    /// Named warnings about missing or contradictory data, with JSON paths.
    pub warnings: Vec<String>,
}

impl Ship {
    /// The offsets grid, m.
    pub fn grid(&self) -> &OffsetGrid {
        self.offsets.grid()
    }
}
