//! The Vessel.js ship specification as JSON (serde types), and its parsing with JSON-path errors.
//!
//! The types here mirror the file format (model book §1) and are not used by the physics directly:
//! [`validate`] turns a [`ShipSpec`] into a checked [`Ship`](crate::ship::Ship).
//! Unknown fields are accepted, ignored and reported (as warnings naming their paths). Masses are kg, lengths m, speeds knots (as in the files).

pub mod checked;
pub mod field;
pub mod validate;

use std::borrow::Cow;

use serde::Deserialize;

pub use field::{Field, Keyed, StateSpec};
use serde_json::Value;

use crate::error::{Error, Result};

/// A whole ship specification file.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ShipSpec<'a> {
    /// Free-form attributes (ignored by the physics; only their kind is kept).
    #[serde(default, borrow)]
    pub attributes: Field<'a>,
    /// The design loading state.
    #[serde(borrow)]
    pub design_state: DesignStateSpec<'a>,
    /// Hull, decks and bulkheads.
    #[serde(borrow)]
    pub structure: StructureSpec<'a>,
    /// Object templates (tanks, equipment, compartments).
    #[serde(default, borrow)]
    pub base_objects: Vec<BaseObjectSpec<'a>>,
    /// Object instances placed in the ship.
    #[serde(default, borrow)]
    pub derived_objects: Vec<DerivedObjectSpec<'a>>,
    /// JSON paths of fields in the file that keel does not read (filled by [`parse`]), except
    /// Vessel.js's fields that keel knowingly leaves unread
    /// ([`VESSELJS_UNUSED`](validate::VESSELJS_UNUSED)).
    #[serde(skip)]
    pub ignored: Vec<String>,
}

/// `designState`: calculation parameters and object overrides.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DesignStateSpec<'a> {
    /// `LWL_design`, `Draft_design`, `Cb_design`, `speed` (kn), `K`, …; values may be numbers or
    /// empty strings in public specs, so they are read as JSON values and checked later.
    #[serde(default, borrow)]
    pub calculation_parameters: Keyed<'a, Field<'a>>,
    /// Object state overrides.
    #[serde(default, borrow)]
    pub object_overrides: ObjectOverridesSpec<'a>,
}

/// `designState.objectOverrides`: four layers applied in this order.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct ObjectOverridesSpec<'a> {
    /// Applies to every derived object.
    #[serde(default, borrow)]
    pub common: StateSpec<'a>,
    /// Applies to derived objects of a base object id.
    #[serde(default, borrow, rename = "baseByID")]
    pub base_by_id: Keyed<'a, StateSpec<'a>>,
    /// Applies to derived objects whose `affiliations.group` matches.
    #[serde(default, borrow)]
    pub derived_by_group: Keyed<'a, StateSpec<'a>>,
    /// Applies to one derived object.
    #[serde(default, borrow, rename = "derivedByID")]
    pub derived_by_id: Keyed<'a, StateSpec<'a>>,
}

/// `structure`.
#[derive(Debug, Clone, Deserialize)]
pub struct StructureSpec<'a> {
    /// The hull.
    pub hull: HullSpec,
    /// Decks by name.
    #[serde(default, borrow)]
    pub decks: Keyed<'a, DeckSpec>,
    /// Transverse bulkheads by name.
    #[serde(default, borrow)]
    pub bulkheads: Keyed<'a, BulkheadSpec>,
}

/// `structure.hull`.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct HullSpec {
    /// Main dimensions.
    pub attributes: HullAttributesSpec,
    /// The table of offsets.
    pub half_breadths: HalfBreadthsSpec,
}

/// `structure.hull.attributes`.
#[derive(Debug, Clone, Deserialize)]
pub struct HullAttributesSpec {
    /// Length spanned by the stations, m.
    #[serde(rename = "LOA")]
    pub loa: f64,
    /// Breadth overall, m (half-breadths are fractions of BOA/2).
    #[serde(rename = "BOA")]
    pub boa: f64,
    /// Moulded depth, m (waterlines are fractions of it).
    #[serde(rename = "Depth")]
    pub depth: f64,
    /// x of the aft perpendicular, m.
    #[serde(rename = "APP", default)]
    pub app: Option<f64>,
    /// x of the fore perpendicular, m.
    #[serde(rename = "FPP", default)]
    pub fpp: Option<f64>,
    /// Length ratio δ of the first box of Jensen's roll model.
    #[serde(rename = "prismaticLengthRatio", default)]
    pub prismatic_length_ratio: Option<f64>,
}

/// `structure.hull.halfBreadths`: fractions of Depth, LOA and BOA/2.
#[derive(Debug, Clone, Deserialize)]
pub struct HalfBreadthsSpec {
    /// Waterline heights as fractions of Depth, non-decreasing.
    pub waterlines: Vec<f64>,
    /// Station positions as fractions of LOA, increasing.
    pub stations: Vec<f64>,
    /// `table[j][i]`: half-breadth of waterline j at station i as a fraction of BOA/2; null = no hull.
    pub table: Vec<Vec<Option<f64>>>,
}

/// A deck (equivalent plate).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DeckSpec {
    /// Height of the deck's top face above the baseline, m.
    pub z_floor: f64,
    /// Plate thickness, m.
    pub thickness: f64,
    /// Aft end, m.
    pub x_aft: f64,
    /// Fore end, m.
    pub x_fwd: f64,
    /// Transverse centre, m (port positive).
    #[serde(default)]
    pub y_centre: f64,
    /// Transverse extent, m.
    pub breadth: f64,
    /// Plate material density, kg/m³.
    pub density: f64,
}

/// A transverse bulkhead (equivalent plate).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BulkheadSpec {
    /// x of the aft face, m.
    pub x_aft: f64,
    /// Plate thickness, m.
    pub thickness: f64,
    /// Plate material density, kg/m³.
    pub density: f64,
}

/// A base object (template).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct BaseObjectSpec<'a> {
    /// Identifier.
    #[serde(borrow)]
    pub id: Cow<'a, str>,
    /// Bounding box.
    #[serde(default)]
    pub box_dimensions: Option<BoxDimensionsSpec>,
    /// Weight data.
    pub weight_information: WeightInformationSpec,
    /// Default state (`fullness`, …).
    #[serde(default, borrow)]
    pub base_state: StateSpec<'a>,
    /// STL file name (visual only).
    #[serde(default, borrow, rename = "file3D")]
    pub file_3d: Option<Cow<'a, str>>,
}

/// `boxDimensions`, m.
#[derive(Debug, Clone, Deserialize)]
pub struct BoxDimensionsSpec {
    /// Along x, m.
    pub length: f64,
    /// Along y, m.
    pub breadth: f64,
    /// Along z, m.
    pub height: f64,
}

/// `weightInformation`.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct WeightInformationSpec {
    /// Dry mass, kg.
    pub lightweight: f64,
    /// Content density, kg/m³.
    #[serde(default)]
    pub content_density: Option<f64>,
    /// Tank capacity, m³.
    #[serde(default)]
    pub volume_capacity: Option<f64>,
    /// CG of the whole object against fullness, relative to (xCentre, yCentre, zBase).
    #[serde(default, rename = "fullnessCGMapping")]
    pub fullness_cg_mapping: Option<FullnessCgMappingSpec>,
    /// Fixed relative CG, m.
    #[serde(default)]
    pub cg: Option<[f64; 3]>,
}

/// `fullnessCGMapping`.
#[derive(Debug, Clone, Deserialize)]
pub struct FullnessCgMappingSpec {
    /// Fullness values, ascending.
    pub fullnesses: Vec<f64>,
    /// CG at each fullness, m, relative.
    pub cgs: Vec<[f64; 3]>,
}

/// A derived object (instance).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DerivedObjectSpec<'a> {
    /// Identifier.
    #[serde(borrow)]
    pub id: Cow<'a, str>,
    /// A base object id, or an inline base object.
    #[serde(borrow)]
    pub base_object: BaseRefSpec<'a>,
    /// Placement and state: `xCentre`, `yCentre`, `zBase` (m), optionally `fullness`, `exists`.
    #[serde(default, borrow)]
    pub reference_state: StateSpec<'a>,
    /// `group` is what `derivedByGroup` and `--fill` match.
    #[serde(default, borrow)]
    pub affiliations: AffiliationsSpec<'a>,
    /// Top-level group (used when `affiliations.group` is absent).
    #[serde(default, borrow)]
    pub group: Option<Field<'a>>,
}

/// `affiliations` of a derived object: keel reads its `group` only (the other keys, such as
/// `Deck` and `SFI`, are descriptive: read, checked as any JSON value, not kept).
#[derive(Debug, Clone, Default)]
pub struct AffiliationsSpec<'a> {
    /// The group name (a string) that `derivedByGroup` and `--fill` match; a `null` group is
    /// `Some(Field::Null)`: no group (the top-level `group` is then not used).
    pub group: Option<Field<'a>>,
}

impl<'de: 'a, 'a> Deserialize<'de> for AffiliationsSpec<'a> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = AffiliationsSpec<'de>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut a: A,
            ) -> std::result::Result<AffiliationsSpec<'de>, A::Error> {
                let mut group = None;
                while let Some(k) = a.next_key_seed(field::CowStr)? {
                    if k == "group" {
                        group = Some(a.next_value::<Field>()?);
                    } else {
                        a.next_value::<field::Any>()?;
                    }
                }
                Ok(AffiliationsSpec { group })
            }
        }
        d.deserialize_map(V)
    }
}

/// A reference to a base object: its id (a string) or the base object itself (an object).
#[derive(Debug, Clone)]
pub enum BaseRefSpec<'a> {
    /// By id.
    Id(Cow<'a, str>),
    /// Inline.
    Inline(Box<BaseObjectSpec<'a>>),
}

impl<'de: 'a, 'a> Deserialize<'de> for BaseRefSpec<'a> {
    // By the JSON kind, without buffering the value (serde's untagged enums copy every value
    // into an intermediate tree and try each variant in turn).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = BaseRefSpec<'de>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a base object id (string) or a base object (object)")
            }
            fn visit_borrowed_str<E: serde::de::Error>(
                self,
                v: &'de str,
            ) -> std::result::Result<BaseRefSpec<'de>, E> {
                Ok(BaseRefSpec::Id(Cow::Borrowed(v)))
            }
            fn visit_str<E: serde::de::Error>(
                self,
                v: &str,
            ) -> std::result::Result<BaseRefSpec<'de>, E> {
                Ok(BaseRefSpec::Id(Cow::Owned(v.to_string())))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                a: A,
            ) -> std::result::Result<BaseRefSpec<'de>, A::Error> {
                BaseObjectSpec::deserialize(serde::de::value::MapAccessDeserializer::new(a))
                    .map(|b| BaseRefSpec::Inline(Box::new(b)))
            }
        }
        d.deserialize_any(V)
    }
}

fn owned(s: Cow<'_, str>) -> Cow<'static, str> {
    Cow::Owned(s.into_owned())
}

fn owned_layer(l: Keyed<'_, Field<'_>>) -> Keyed<'static, Field<'static>> {
    l.into_owned(Field::into_owned)
}

impl ShipSpec<'_> {
    /// The same spec owning all its text (to keep it beyond the text it was parsed from).
    pub fn into_owned(self) -> ShipSpec<'static> {
        let ov = self.design_state.object_overrides;
        ShipSpec {
            attributes: self.attributes.into_owned(),
            design_state: DesignStateSpec {
                calculation_parameters: owned_layer(self.design_state.calculation_parameters),
                object_overrides: ObjectOverridesSpec {
                    common: ov.common.into_owned(),
                    base_by_id: ov.base_by_id.into_owned(StateSpec::into_owned),
                    derived_by_group: ov.derived_by_group.into_owned(StateSpec::into_owned),
                    derived_by_id: ov.derived_by_id.into_owned(StateSpec::into_owned),
                },
            },
            structure: StructureSpec {
                hull: self.structure.hull,
                decks: self.structure.decks.into_owned(|d| d),
                bulkheads: self.structure.bulkheads.into_owned(|b| b),
            },
            base_objects: self
                .base_objects
                .into_iter()
                .map(BaseObjectSpec::into_owned)
                .collect(),
            derived_objects: self
                .derived_objects
                .into_iter()
                .map(|d| DerivedObjectSpec {
                    id: owned(d.id),
                    base_object: match d.base_object {
                        BaseRefSpec::Id(id) => BaseRefSpec::Id(owned(id)),
                        BaseRefSpec::Inline(b) => BaseRefSpec::Inline(Box::new(b.into_owned())),
                    },
                    reference_state: d.reference_state.into_owned(),
                    affiliations: AffiliationsSpec {
                        group: d.affiliations.group.map(Field::into_owned),
                    },
                    group: d.group.map(Field::into_owned),
                })
                .collect(),
            ignored: self.ignored,
        }
    }
}

impl BaseObjectSpec<'_> {
    /// The same base object owning its text.
    pub fn into_owned(self) -> BaseObjectSpec<'static> {
        BaseObjectSpec {
            id: owned(self.id),
            box_dimensions: self.box_dimensions,
            weight_information: self.weight_information,
            base_state: self.base_state.into_owned(),
            file_3d: self.file_3d.map(owned),
        }
    }
}

/// Parses a ship specification from JSON text; `file` names the source in errors. Fields keel
/// does not know are collected in [`ShipSpec::ignored`] (their JSON paths) so that validation
/// can warn about them.
pub fn parse<'a>(text: &'a str, file: &str) -> Result<ShipSpec<'a>> {
    if text.trim().is_empty() {
        return Err(empty_file(file));
    }
    // One pass: the typed parse that also refuses repeated keys and arrays where objects
    // belong, and collects the ignored fields.
    let (mut spec, ignored) =
        checked::from_str_quiet::<ShipSpec>(text, file, &validate::VESSELJS_UNUSED)?;
    spec.ignored = ignored;
    Ok(spec)
}

/// Like [`parse_json`], also returning the JSON paths of the fields that were ignored (see
/// [`checked`]).
pub fn parse_json_ignored<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &str,
) -> Result<(T, Vec<String>)> {
    if text.trim().is_empty() {
        return Err(empty_file(file));
    }
    checked::from_str(text, file)
}

/// The name keel gives a ship or scene read from `path`: its file stem (`ship` when it has
/// none).
pub fn file_stem(path: &std::path::Path) -> String {
    path.file_stem()
        .map_or_else(|| "ship".into(), |s| s.to_string_lossy().to_string())
}

/// Reads and parses a ship specification file.
pub fn load(path: &std::path::Path) -> Result<ShipSpec<'static>> {
    let text = read_text(path)?;
    parse(&text, &path.display().to_string()).map(ShipSpec::into_owned)
}

/// The largest input file read, bytes.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads a text file with an [`Error::Io`] naming it (a UTF-8 byte-order mark is dropped;
/// bytes that are not UTF-8 are an error naming the file).
pub fn read_text(path: &std::path::Path) -> Result<String> {
    // Only regular files up to 64 MiB (a FIFO or /dev/zero would block or fill memory).
    if let Ok(meta) = std::fs::metadata(path) {
        let refuse = |why: String| Error::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, why),
        };
        if !meta.is_file() {
            return Err(refuse("not a regular file".into()));
        }
        if meta.len() > MAX_INPUT_BYTES {
            return Err(refuse(format!(
                "{} bytes is larger than the limit of {MAX_INPUT_BYTES} bytes for an input file",
                meta.len()
            )));
        }
    }
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Checks that every path matching one of `patterns` holds an object (or null), naming the
/// first that does not.
pub fn require_objects(v: &Value, patterns: &[&str], file: &str) -> Result<()> {
    fn walk(v: &Value, parts: &[&str], path: String, file: &str) -> Result<()> {
        let Some((head, rest)) = parts.split_first() else {
            return match v {
                Value::Object(_) | Value::Null => Ok(()),
                other => Err(Error::Spec {
                    file: file.to_string(),
                    path,
                    reason: format!("expected an object, found {}", kind(other)),
                }),
            };
        };
        let join = |k: &str| {
            if path.is_empty() {
                k.to_string()
            } else {
                format!("{path}.{k}")
            }
        };
        let (key, each) = match head.strip_suffix("[*]") {
            Some(k) => (k, true),
            None => (*head, false),
        };
        let children: Vec<(String, &Value)> = match (key, v) {
            ("*", Value::Object(o)) => o.iter().map(|(k, x)| (join(k), x)).collect(),
            (k, Value::Object(o)) => o.get(k).map(|x| (join(k), x)).into_iter().collect(),
            _ => Vec::new(),
        };
        for (p, child) in children {
            if each {
                if let Value::Array(a) = child {
                    for (i, x) in a.iter().enumerate() {
                        walk(x, rest, format!("{p}[{i}]"), file)?;
                    }
                }
            } else {
                walk(child, rest, p, file)?;
            }
        }
        Ok(())
    }
    fn kind(v: &Value) -> &'static str {
        match v {
            Value::Array(_) => "an array",
            Value::String(_) => "a string",
            Value::Number(_) => "a number",
            Value::Bool(_) => "a boolean",
            _ => "null",
        }
    }
    for pat in patterns {
        let parts: Vec<&str> = pat.split('.').collect();
        walk(v, &parts, String::new(), file)?;
    }
    Ok(())
}

/// Refuses a JSON document in which an object has the same key twice (serde_json would keep
/// the last silently), naming the key's path; malformed JSON is refused with its line and
/// column.
pub fn check_duplicate_keys(text: &str, file: &str) -> Result<()> {
    checked::from_str::<field::Any>(text, file).map(|_| ())
}

/// Deserialises any JSON document, reporting syntax errors with line and column and type errors
/// with the JSON path of the offending field.
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    if text.trim().is_empty() {
        return Err(empty_file(file));
    }
    check_duplicate_keys(text, file)?;
    // Through the checked adapter, which also refuses an array where an object belongs (serde
    // fills a struct from an array by position); on failure, serde's own error is said with
    // path tracking below when serde has one, else the adapter's.
    let refused = match checked::from_str::<T>(text, file) {
        Ok((v, _)) => return Ok(v),
        Err(e) => e,
    };
    let de = &mut serde_json::Deserializer::from_str(text);
    let parsed: std::result::Result<T, _> = serde_path_to_error::deserialize(&mut *de);
    // serde trying to fill a struct from an array by position: the adapter says it better.
    if let Err(e) = &parsed
        && e.inner().to_string().contains("expected struct")
    {
        return Err(refused);
    }
    let _serde_took_it: T = parsed.map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let syntax = matches!(
            inner.classify(),
            serde_json::error::Category::Syntax | serde_json::error::Category::Eof
        );
        // serde reports some type errors (a number where a string enum belongs) as syntax
        // errors: when the text is valid JSON, it is the value at the path that is wrong.
        if syntax && let Ok(doc) = serde_json::from_str::<Value>(text) {
            return Error::Spec {
                file: file.to_string(),
                reason: fit_reason(
                    Some(&doc),
                    &path,
                    &inner.to_string(),
                    "a value of the wrong type here (see the documented form, e.g. a string)",
                ),
                path: if path == "." {
                    "(top level)".into()
                } else {
                    path
                },
            };
        }
        if syntax {
            // Malformed JSON: line and column say more than a path.
            return Error::Json {
                file: file.to_string(),
                line: inner.line(),
                column: inner.column(),
                reason: strip_position(&inner.to_string()),
            };
        }
        Error::Spec {
            file: file.to_string(),
            path: if path == "." {
                "(top level)".into()
            } else {
                path
            },
            reason: strip_position(&inner.to_string()),
        }
    })?;
    de.end().map_err(|e| Error::Json {
        file: file.to_string(),
        line: e.line(),
        column: e.column(),
        reason: strip_position(&e.to_string()),
    })?;
    // serde takes it: only the adapter's checks refuse it.
    Err(refused)
}

/// The value at a JSON path as keel spells it (`a.b[2].c`; `(top level)` or empty for the root),
/// where the path can be followed.
pub fn value_at<'v>(doc: &'v Value, path: &str) -> Option<&'v Value> {
    let mut v = doc;
    if path.is_empty() || path == "(top level)" || path == "." {
        return Some(v);
    }
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            v = v.get(key)?;
        }
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']')?;
            v = v.get(r[..end].parse::<usize>().ok()?)?;
            rest = &r[end + 1..];
        }
    }
    Some(v)
}

/// A clearer reason than serde's for a value that does not fit its field: serde says
/// "trailing characters" for a fixed-size array given too many values, which is said as
/// such; otherwise `fallback`. `doc` is the document, `path` the field's, `serde_reason`
/// serde's message.
pub fn fit_reason(doc: Option<&Value>, path: &str, serde_reason: &str, fallback: &str) -> String {
    match doc.and_then(|d| value_at(d, path)) {
        Some(Value::Array(a)) if serde_reason.starts_with("trailing characters") => format!(
            "{} values, more than this field takes (see the documented form, e.g. [x, y] or [x, y, z])",
            a.len()
        ),
        _ => fallback.to_string(),
    }
}

/// The error for a file with nothing but white space.
fn empty_file(file: &str) -> Error {
    Error::Spec {
        file: file.to_string(),
        path: "(top level)".into(),
        reason: "the file is empty: expected a JSON object".into(),
    }
}

/// A serde message without its " at line L column C" suffix.
pub fn strip_position_text(msg: &str) -> String {
    strip_position(msg)
}

fn strip_position(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}
