//! The two loose shapes of a ship specification, borrowed from the text: a [`Field`] (a value
//! that may be a number, a string, a boolean or null, checked later) and [`Keyed`] (an object
//! read as named entries, such as decks or the state values of an override layer).

use std::borrow::Cow;
use std::fmt;

use serde::Deserialize;
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, Visitor};

/// One JSON value whose kind is checked after parsing. Strings are borrowed from the text
/// (copied only when they hold escapes); arrays and objects are only named, not kept.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Field<'a> {
    /// `null` (or absent).
    #[default]
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// Any number.
    Number(f64),
    /// A string.
    Str(Cow<'a, str>),
    /// An array (its contents are not kept).
    Array,
    /// An object (its contents are not kept).
    Object,
}

impl Field<'_> {
    /// The number, if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Field::Number(x) => Some(*x),
            _ => None,
        }
    }

    /// The string, if it is one.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Field::Str(s) => Some(s),
            _ => None,
        }
    }

    /// Whether it is `null`.
    pub fn is_null(&self) -> bool {
        matches!(self, Field::Null)
    }

    /// Whether it is unset the way public specs leave values unset: `null` or a blank string.
    pub fn is_unset(&self) -> bool {
        match self {
            Field::Null => true,
            Field::Str(s) => s.trim().is_empty(),
            _ => false,
        }
    }

    /// The same value owning its text.
    pub fn into_owned(self) -> Field<'static> {
        match self {
            Field::Null => Field::Null,
            Field::Bool(b) => Field::Bool(b),
            Field::Number(x) => Field::Number(x),
            Field::Str(s) => Field::Str(Cow::Owned(s.into_owned())),
            Field::Array => Field::Array,
            Field::Object => Field::Object,
        }
    }
}

/// As JSON for scalars (`3`, `0.5`, `"full"`, `true`, `null`); arrays and objects by kind.
impl fmt::Display for Field<'_> {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Field::Null => f.write_str("null"),
            Field::Bool(b) => write!(f, "{b}"),
            Field::Number(x) if x.fract() == 0.0 && x.abs() < 1e15 => write!(f, "{x:.0}"),
            Field::Number(x) => match serde_json::Number::from_f64(*x) {
                Some(n) => write!(f, "{n}"),
                None => write!(f, "{x}"),
            },
            Field::Str(s) => write!(f, "{:?}", s.as_ref()),
            Field::Array => f.write_str("an array"),
            Field::Object => f.write_str("an object"),
        }
    }
}

impl<'de: 'a, 'a> Deserialize<'de> for Field<'a> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Field<'de>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("any JSON value")
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<Field<'de>, E> {
                Ok(Field::Bool(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Field<'de>, E> {
                Ok(Field::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Field<'de>, E> {
                Ok(Field::Number(v as f64))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Field<'de>, E> {
                Ok(Field::Number(v))
            }
            fn visit_borrowed_str<E: de::Error>(self, v: &'de str) -> Result<Field<'de>, E> {
                Ok(Field::Str(Cow::Borrowed(v)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Field<'de>, E> {
                Ok(Field::Str(Cow::Owned(v.to_string())))
            }
            fn visit_string<E: de::Error>(self, v: String) -> Result<Field<'de>, E> {
                Ok(Field::Str(Cow::Owned(v)))
            }
            fn visit_unit<E: de::Error>(self) -> Result<Field<'de>, E> {
                Ok(Field::Null)
            }
            fn visit_none<E: de::Error>(self) -> Result<Field<'de>, E> {
                Ok(Field::Null)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Field<'de>, D::Error> {
                Field::deserialize(d)
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut a: A) -> Result<Field<'de>, A::Error> {
                while a.next_element::<Any>()?.is_some() {}
                Ok(Field::Array)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Field<'de>, A::Error> {
                while a.next_entry::<Any, Any>()?.is_some() {}
                Ok(Field::Object)
            }
        }
        d.deserialize_any(V)
    }
}

/// Any JSON value, read through and dropped. Unlike serde's `IgnoredAny` it is read, not
/// skipped: [`checked`](super::checked) checks its contents as any value's and does not list
/// it among the fields left unread.
pub(crate) struct Any;

impl<'de> Deserialize<'de> for Any {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(AnyVisitor)
    }
}

struct AnyVisitor;

impl<'de> Visitor<'de> for AnyVisitor {
    type Value = Any;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E: de::Error>(self, _: bool) -> Result<Any, E> {
        Ok(Any)
    }
    fn visit_i64<E: de::Error>(self, _: i64) -> Result<Any, E> {
        Ok(Any)
    }
    fn visit_u64<E: de::Error>(self, _: u64) -> Result<Any, E> {
        Ok(Any)
    }
    fn visit_f64<E: de::Error>(self, _: f64) -> Result<Any, E> {
        Ok(Any)
    }
    fn visit_str<E: de::Error>(self, _: &str) -> Result<Any, E> {
        Ok(Any)
    }
    fn visit_unit<E: de::Error>(self) -> Result<Any, E> {
        Ok(Any)
    }
    fn visit_none<E: de::Error>(self) -> Result<Any, E> {
        Ok(Any)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Any, D::Error> {
        Any::deserialize(d)
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, mut a: A) -> Result<Any, A::Error> {
        while a.next_element::<Any>()?.is_some() {}
        Ok(Any)
    }
    fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Any, A::Error> {
        while a.next_entry::<Any, Any>()?.is_some() {}
        Ok(Any)
    }
}

/// A string borrowed from the text when it has no escapes.
pub(crate) struct CowStr;

impl<'de> DeserializeSeed<'de> for CowStr {
    type Value = Cow<'de, str>;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Cow<'de, str>, D::Error> {
        d.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for CowStr {
    type Value = Cow<'de, str>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a string")
    }
    fn visit_borrowed_str<E: de::Error>(self, v: &'de str) -> Result<Cow<'de, str>, E> {
        Ok(Cow::Borrowed(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Cow<'de, str>, E> {
        Ok(Cow::Owned(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Cow<'de, str>, E> {
        Ok(Cow::Owned(v))
    }
}

/// A JSON object read as named entries, sorted by name (the order a `BTreeMap` would give;
/// a name appears once, as the parse refuses repeated keys).
#[derive(Debug, Clone, PartialEq)]
pub struct Keyed<'a, T>(pub Vec<(Cow<'a, str>, T)>);

impl<T> Default for Keyed<'_, T> {
    fn default() -> Self {
        Keyed(Vec::new())
    }
}

impl<'a, T> Keyed<'a, T> {
    /// Builds one from entries in any order (a later entry of a repeated name wins).
    pub fn from_entries(entries: impl IntoIterator<Item = (Cow<'a, str>, T)>) -> Self {
        let mut v: Vec<(Cow<'a, str>, T)> = entries.into_iter().collect();
        // A stable sort keeps repeated names in their order; the last of each run is kept.
        if !v.is_sorted_by(|a, b| a.0 < b.0) {
            v.sort_by(|a, b| a.0.cmp(&b.0));
            v.dedup_by(|later, kept| {
                let same = later.0 == kept.0;
                if same {
                    std::mem::swap(&mut later.1, &mut kept.1);
                }
                same
            });
        }
        Keyed(v)
    }

    /// The value of `name`.
    pub fn get(&self, name: &str) -> Option<&T> {
        self.index_of(name).map(|i| &self.0[i].1)
    }

    /// Where `name` stands in name order.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.0.binary_search_by(|(k, _)| k.as_ref().cmp(name)).ok()
    }

    /// The value of `name`, to change.
    pub fn get_mut(&mut self, name: &str) -> Option<&mut T> {
        match self.0.binary_search_by(|(k, _)| k.as_ref().cmp(name)) {
            Ok(i) => Some(&mut self.0[i].1),
            Err(_) => None,
        }
    }

    /// Whether there are no entries.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The number of entries.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// The entries in name order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &T)> {
        self.0.iter().map(|(k, v)| (k.as_ref(), v))
    }

    /// The names in order.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|(k, _)| k.as_ref())
    }

    /// The values in name order, to change.
    pub fn values_mut(&mut self) -> impl Iterator<Item = &mut T> {
        self.0.iter_mut().map(|(_, v)| v)
    }

    /// The same entries with names and values owning their text.
    pub fn into_owned<U>(self, mut f: impl FnMut(T) -> U) -> Keyed<'static, U> {
        Keyed(
            self.0
                .into_iter()
                .map(|(k, v)| (Cow::Owned(k.into_owned()), f(v)))
                .collect(),
        )
    }
}

impl<'de: 'a, 'a, T: Deserialize<'de>> Deserialize<'de> for Keyed<'a, T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Keyed<'de, T>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Keyed<'de, T>, A::Error> {
                let mut v = Vec::with_capacity(a.size_hint().unwrap_or(0).min(64));
                while let Some(k) = a.next_key_seed(CowStr)? {
                    v.push((k, a.next_value::<T>()?));
                }
                Ok(Keyed::from_entries(v))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

/// The state values keel reads from a base state, a reference state or an override layer, in
/// the order they are checked: `exists`, `fullness`, `xCentre`, `yCentre`, `zBase` (other keys
/// are ignored and reported like any unknown field). A value given as `null` is kept as
/// [`Field::Null`] (public specs leave values unset that way, or as `""`).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct StateSpec<'a> {
    /// Whether the object is on board (a boolean).
    #[serde(default, borrow, deserialize_with = "present")]
    pub exists: Option<Field<'a>>,
    /// Filled fraction, in [0, 1].
    #[serde(default, borrow, deserialize_with = "present")]
    pub fullness: Option<Field<'a>>,
    /// Box centre in x, m.
    #[serde(default, borrow, rename = "xCentre", deserialize_with = "present")]
    pub x_centre: Option<Field<'a>>,
    /// Box centre in y, m.
    #[serde(default, borrow, rename = "yCentre", deserialize_with = "present")]
    pub y_centre: Option<Field<'a>>,
    /// Box bottom in z, m.
    #[serde(default, borrow, rename = "zBase", deserialize_with = "present")]
    pub z_base: Option<Field<'a>>,
}

/// A value that is present, `null` included.
fn present<'de: 'a, 'a, D: Deserializer<'de>>(d: D) -> Result<Option<Field<'a>>, D::Error> {
    Field::deserialize(d).map(Some)
}

impl<'a> StateSpec<'a> {
    /// The keys, in the order of [`StateSpec::values`].
    pub const KEYS: [&'static str; 5] = ["exists", "fullness", "xCentre", "yCentre", "zBase"];
    /// Index of `exists` in [`StateSpec::KEYS`].
    pub const EXISTS: usize = 0;
    /// Index of `fullness`.
    pub const FULLNESS: usize = 1;
    /// Index of `xCentre`.
    pub const X_CENTRE: usize = 2;
    /// Index of `yCentre`.
    pub const Y_CENTRE: usize = 3;
    /// Index of `zBase`.
    pub const Z_BASE: usize = 4;

    /// The values by index (see [`StateSpec::KEYS`]).
    pub fn values(&self) -> [Option<&Field<'a>>; 5] {
        [
            self.exists.as_ref(),
            self.fullness.as_ref(),
            self.x_centre.as_ref(),
            self.y_centre.as_ref(),
            self.z_base.as_ref(),
        ]
    }

    /// The given values with their keys, in the order of [`StateSpec::KEYS`].
    pub fn iter(&self) -> impl Iterator<Item = (usize, &'static str, &Field<'a>)> {
        self.values()
            .into_iter()
            .enumerate()
            .filter_map(|(i, v)| v.map(|v| (i, Self::KEYS[i], v)))
    }

    /// The same state owning its text.
    pub fn into_owned(self) -> StateSpec<'static> {
        let own = |v: Option<Field<'a>>| v.map(Field::into_owned);
        StateSpec {
            exists: own(self.exists),
            fullness: own(self.fullness),
            x_centre: own(self.x_centre),
            y_centre: own(self.y_centre),
            z_base: own(self.z_base),
        }
    }
}
