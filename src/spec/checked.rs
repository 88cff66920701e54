//! A typed JSON parse in one pass that also checks what serde's own typed parse lets through,
//! and says where a problem is.
//!
//! [`from_str`] deserialises any `T` through a thin adapter around serde_json's deserializer.
//! On the way it
//! * refuses a key repeated in its object (serde would keep the last one of a map without a
//!   word, and read an unknown field twice; it refuses a struct's own field given twice
//!   itself), also inside values that are skipped;
//! * reads every struct from a JSON object only (serde would fill a struct from an array by
//!   position, or an empty array as all defaults);
//! * collects the JSON paths of fields `T` does not read (`a.b[2].c`; their contents are
//!   walked, not listed);
//! * on an error names the JSON path of the deepest value that failed, or the line and column
//!   of malformed JSON.
//!
//! It allocates nothing per value: keys are borrowed from the text (copied only when they hold
//! escapes), the current path is a stack of segments, and a path is spelled out only for an
//! ignored field or an error.

use std::borrow::Cow;
use std::collections::HashSet;
use std::fmt;

use serde::de::{
    self, Deserialize, DeserializeSeed, Deserializer, EnumAccess, MapAccess, SeqAccess,
    VariantAccess, Visitor,
};

use crate::error::{Error, Result};

/// Objects with more keys than this are checked for duplicates with a hash set (linear scans
/// below it, which are faster for the small objects of real files).
const LINEAR_KEYS: usize = 32;

/// Parses `text` as a `T`; `file` names it in errors. Returns the value and the JSON paths of
/// the fields that `T` does not read, in the order they appear.
pub fn from_str<'de, T: Deserialize<'de>>(text: &'de str, file: &str) -> Result<(T, Vec<String>)> {
    from_str_quiet(text, file, &[])
}

/// Like [`from_str`], leaving out of the ignored paths the fields named in `quiet` (fields
/// known to be of no use, which need no warning).
pub fn from_str_quiet<'de, T: Deserialize<'de>>(
    text: &'de str,
    file: &str,
    quiet: &'de [&'de str],
) -> Result<(T, Vec<String>)> {
    let mut cx = Ctx {
        quiet,
        ..Ctx::default()
    };
    let mut de = serde_json::Deserializer::from_str(text);
    let parsed = T::deserialize(Wrap {
        de: &mut de,
        cx: &mut cx,
    })
    .and_then(|v| de.end().map(|()| v));
    match parsed {
        Ok(v) => Ok((v, cx.ignored)),
        Err(e) => Err(cx.error(e, text, file)),
    }
}

/// An open object: where its keys start in `Ctx::keys`, and a set of them once there are more
/// than [`LINEAR_KEYS`].
struct Frame<'de> {
    start: usize,
    set: Option<HashSet<Cow<'de, str>>>,
    /// Read as a struct (only its unread keys are recorded).
    is_struct: bool,
}

/// One segment of a JSON path.
enum Seg<'de> {
    Key(Cow<'de, str>),
    Index(usize),
}

/// What the adapter knows while it walks the text.
#[derive(Default)]
struct Ctx<'de> {
    /// The path of the value being read.
    path: Vec<Seg<'de>>,
    /// The keys of every open object, outermost first (see [`Frame`]).
    keys: Vec<Cow<'de, str>>,
    /// The open objects, outermost first.
    frames: Vec<Frame<'de>>,
    /// How many skipped values are open (their contents are walked, not reported).
    skipping: usize,
    /// The key just read, until its value is read.
    key: Option<Cow<'de, str>>,
    /// Names of fields left out of `ignored`.
    quiet: &'de [&'de str],
    ignored: Vec<String>,
    /// The path of a repeated key.
    duplicate: Option<String>,
    /// The path of the deepest value that failed.
    failed_at: Option<String>,
}

impl<'de> Ctx<'de> {
    fn path_string(&self) -> String {
        let mut s = String::new();
        for seg in &self.path {
            match seg {
                Seg::Key(k) => {
                    if !s.is_empty() {
                        s.push('.');
                    }
                    s.push_str(k);
                }
                Seg::Index(i) => {
                    use std::fmt::Write;
                    let _ = write!(s, "[{i}]");
                }
            }
        }
        s
    }

    /// Replaces the innermost path segment (that of the array or object being read).
    #[inline]
    fn set_last(&mut self, seg: Seg<'de>) {
        if let Some(last) = self.path.last_mut() {
            *last = seg;
        }
    }

    /// Whether the value being read is a field named in `quiet`.
    fn is_quiet(&self) -> bool {
        matches!(self.path.last(), Some(Seg::Key(k)) if self.quiet.contains(&k.as_ref()))
    }

    /// Records `key` in the innermost open object; whether the object had it already.
    // The key is kept as it is (a `Cow` borrowed from the text is copied for free).
    #[allow(clippy::ptr_arg)]
    #[inline]
    fn repeated(&mut self, key: &Cow<'de, str>) -> bool {
        let Some(frame) = self.frames.last_mut() else {
            return false;
        };
        if let Some(set) = &mut frame.set {
            return !set.insert(key.clone());
        }
        let keys = &mut self.keys;
        if keys[frame.start..].contains(key) {
            return true;
        }
        keys.push(key.clone());
        if keys.len() - frame.start > LINEAR_KEYS {
            frame.set = Some(keys.drain(frame.start..).collect());
        }
        false
    }

    fn note_failure(&mut self) {
        if self.failed_at.is_none() {
            self.failed_at = Some(self.path_string());
        }
    }

    /// The error for a failed parse: a repeated key, malformed JSON (line and column), or a
    /// value of the wrong kind (its path).
    fn error(self, e: serde_json::Error, text: &str, file: &str) -> Error {
        let at = |p: Option<String>| match p {
            Some(p) if !p.is_empty() => p,
            _ => "(top level)".to_string(),
        };
        if let Some(path) = self.duplicate {
            return Error::Spec {
                file: file.to_string(),
                path,
                reason: "duplicate key: it appears twice in its object (keep one)".into(),
            };
        }
        let syntax = matches!(
            e.classify(),
            serde_json::error::Category::Syntax | serde_json::error::Category::Eof
        );
        if syntax {
            // serde reports some type errors (a number where a string enum belongs) as syntax
            // errors: when the text is valid JSON, it is the value at the path that is wrong.
            if let Ok(doc) = serde_json::from_str::<serde_json::Value>(text) {
                let path = at(self.failed_at);
                return Error::Spec {
                    file: file.to_string(),
                    reason: super::fit_reason(
                        Some(&doc),
                        &path,
                        &e.to_string(),
                        "a value of the wrong type here (see the documented form, e.g. a string)",
                    ),
                    path,
                };
            }
            return Error::Json {
                file: file.to_string(),
                line: e.line(),
                column: e.column(),
                reason: super::strip_position_text(&e.to_string()),
            };
        }
        Error::Spec {
            file: file.to_string(),
            path: at(self.failed_at),
            reason: super::strip_position_text(&e.to_string()),
        }
    }
}

/// The deserializer of one value.
struct Wrap<'a, 'de, D> {
    de: D,
    cx: &'a mut Ctx<'de>,
}

/// A visitor that wraps what its visitor is handed.
struct Visit<'a, 'de, V> {
    inner: V,
    cx: &'a mut Ctx<'de>,
    shape: Shape,
}

/// What a visitor was asked for.
#[derive(Clone, Copy, PartialEq)]
enum Shape {
    /// Whatever the text holds.
    Any,
    /// An object read as a map: its keys are checked for repeats here.
    Map,
    /// An object read as a struct: serde itself refuses a field given twice (and a repeated
    /// unknown field is ignored twice), so its keys need no check.
    Struct,
}

fn visit<'b, 'de, V>(cx: &'b mut Ctx<'de>, inner: V) -> Visit<'b, 'de, V> {
    Visit {
        inner,
        cx,
        shape: Shape::Any,
    }
}

macro_rules! forward_plain {
    ($($method:ident),*) => {$(
        #[inline]
        fn $method<V: Visitor<'de>>(self, visitor: V) -> std::result::Result<V::Value, D::Error> {
            self.de.$method(visit(self.cx, visitor))
        }
    )*};
}

macro_rules! forward_scalar {
    ($($method:ident),*) => {$(
        #[inline]
        fn $method<V: Visitor<'de>>(self, visitor: V) -> std::result::Result<V::Value, D::Error> {
            self.de.$method(visitor)
        }
    )*};
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for Wrap<'_, 'de, D> {
    type Error = D::Error;

    forward_plain!(deserialize_any, deserialize_option, deserialize_seq);

    // A scalar holds no object: its visitor needs no wrapping.
    forward_scalar!(
        deserialize_bool,
        deserialize_i8,
        deserialize_i16,
        deserialize_i32,
        deserialize_i64,
        deserialize_i128,
        deserialize_u8,
        deserialize_u16,
        deserialize_u32,
        deserialize_u64,
        deserialize_u128,
        deserialize_f32,
        deserialize_f64,
        deserialize_char,
        deserialize_str,
        deserialize_string,
        deserialize_bytes,
        deserialize_byte_buf,
        deserialize_unit,
        deserialize_identifier
    );

    #[inline]
    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de
            .deserialize_unit_struct(name, visit(self.cx, visitor))
    }

    #[inline]
    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de
            .deserialize_newtype_struct(name, visit(self.cx, visitor))
    }

    #[inline]
    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_tuple(len, visit(self.cx, visitor))
    }

    #[inline]
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        len: usize,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de
            .deserialize_tuple_struct(name, len, visit(self.cx, visitor))
    }

    #[inline]
    fn deserialize_map<V: Visitor<'de>>(
        self,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_map(Visit {
            inner: visitor,
            cx: self.cx,
            shape: Shape::Map,
        })
    }

    /// A struct is read from an object only.
    #[inline]
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_map(Visit {
            inner: visitor,
            cx: self.cx,
            shape: Shape::Struct,
        })
    }

    #[inline]
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de
            .deserialize_enum(name, variants, visit(self.cx, visitor))
    }

    /// A field the target does not read: its path is recorded (not those of its contents),
    /// it may not be given twice in its object, and its contents are walked like any value
    /// (repeated keys, numbers out of range and nesting too deep are refused as elsewhere).
    /// A quiet field (known to be of no use, such as Vessel.js's drawing styles) is skipped
    /// by serde_json unread: only its syntax is checked.
    fn deserialize_ignored_any<V: Visitor<'de>>(
        self,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        if self.cx.skipping == 0 {
            let key = match self.cx.path.last() {
                Some(Seg::Key(k)) => Some(k.clone()),
                _ => None,
            };
            if let Some(k) = key
                && self.cx.frames.last().is_some_and(|f| f.is_struct)
                && self.cx.repeated(&k)
            {
                self.cx.duplicate = Some(self.cx.path_string());
                return Err(de::Error::custom("duplicate key"));
            }
            if self.cx.is_quiet() {
                return self.de.deserialize_ignored_any(visitor);
            }
            self.cx.ignored.push(self.cx.path_string());
        }
        self.cx.skipping += 1;
        let r = self.de.deserialize_any(visit(&mut *self.cx, visitor));
        self.cx.skipping -= 1;
        r
    }

    #[inline]
    fn is_human_readable(&self) -> bool {
        self.de.is_human_readable()
    }
}

/// A seed whose value is read through [`Wrap`].
struct Seed<'a, 'de, S> {
    inner: S,
    cx: &'a mut Ctx<'de>,
}

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for Seed<'_, 'de, S> {
    type Value = S::Value;
    #[inline]
    fn deserialize<D: Deserializer<'de>>(self, de: D) -> std::result::Result<S::Value, D::Error> {
        self.inner.deserialize(Wrap { de, cx: self.cx })
    }
}

macro_rules! forward_visits {
    ($($method:ident($ty:ty)),*) => {$(
        #[inline]
        fn $method<E: de::Error>(self, v: $ty) -> std::result::Result<Self::Value, E> {
            self.inner.$method(v)
        }
    )*};
}

impl<'de, V: Visitor<'de>> Visitor<'de> for Visit<'_, 'de, V> {
    type Value = V::Value;

    #[inline]
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        if self.shape != Shape::Any {
            f.write_str("a JSON object")
        } else {
            self.inner.expecting(f)
        }
    }

    forward_visits!(
        visit_bool(bool),
        visit_i8(i8),
        visit_i16(i16),
        visit_i32(i32),
        visit_i64(i64),
        visit_i128(i128),
        visit_u8(u8),
        visit_u16(u16),
        visit_u32(u32),
        visit_u64(u64),
        visit_u128(u128),
        visit_f32(f32),
        visit_f64(f64),
        visit_char(char),
        visit_str(&str),
        visit_borrowed_str(&'de str),
        visit_string(String),
        visit_bytes(&[u8]),
        visit_borrowed_bytes(&'de [u8]),
        visit_byte_buf(Vec<u8>)
    );

    #[inline]
    fn visit_none<E: de::Error>(self) -> std::result::Result<V::Value, E> {
        self.inner.visit_none()
    }

    #[inline]
    fn visit_unit<E: de::Error>(self) -> std::result::Result<V::Value, E> {
        self.inner.visit_unit()
    }

    #[inline]
    fn visit_some<D: Deserializer<'de>>(self, de: D) -> std::result::Result<V::Value, D::Error> {
        self.inner.visit_some(Wrap { de, cx: self.cx })
    }

    #[inline]
    fn visit_newtype_struct<D: Deserializer<'de>>(
        self,
        de: D,
    ) -> std::result::Result<V::Value, D::Error> {
        self.inner.visit_newtype_struct(Wrap { de, cx: self.cx })
    }

    #[inline]
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> std::result::Result<V::Value, A::Error> {
        // One path segment for the whole array, set to each element's index in turn.
        self.cx.path.push(Seg::Index(0));
        let mut s = Seq {
            seq,
            cx: self.cx,
            index: 0,
        };
        let r = self.inner.visit_seq(&mut s);
        s.cx.path.pop();
        r
    }

    #[inline]
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> std::result::Result<V::Value, A::Error> {
        // One path segment for the whole object, set to each key in turn.
        self.cx.path.push(Seg::Index(0));
        self.cx.frames.push(Frame {
            start: self.cx.keys.len(),
            set: None,
            is_struct: self.shape == Shape::Struct,
        });
        let mut m = Map {
            map,
            cx: self.cx,
            check: self.shape != Shape::Struct,
            keyed: false,
        };
        let r = self.inner.visit_map(&mut m);
        // Refused between a key and its value (a struct's field given twice): the key is the
        // place. Refused after the last entry (a missing field): the object is, which the
        // caller records.
        if r.is_err() && m.keyed {
            m.cx.note_failure();
        }
        if let Some(f) = m.cx.frames.pop() {
            m.cx.keys.truncate(f.start);
        }
        m.cx.path.pop();
        r
    }

    #[inline]
    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> std::result::Result<V::Value, A::Error> {
        self.inner.visit_enum(Enum { data, cx: self.cx })
    }
}

/// The elements of an array, each with its index on the path.
struct Seq<'a, 'de, A> {
    seq: A,
    cx: &'a mut Ctx<'de>,
    index: usize,
}

impl<'de, A: SeqAccess<'de>> SeqAccess<'de> for Seq<'_, 'de, A> {
    type Error = A::Error;

    #[inline]
    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> std::result::Result<Option<T::Value>, A::Error> {
        self.cx.set_last(Seg::Index(self.index));
        let r = self.seq.next_element_seed(Seed {
            inner: seed,
            cx: &mut *self.cx,
        });
        if r.is_err() {
            self.cx.note_failure();
        }
        self.index += 1;
        r
    }

    #[inline]
    fn size_hint(&self) -> Option<usize> {
        self.seq.size_hint()
    }
}

/// The entries of an object: each key is checked against the object's earlier keys and is on
/// the path while its value is read.
struct Map<'a, 'de, A> {
    map: A,
    cx: &'a mut Ctx<'de>,
    /// Whether keys are checked for repeats as they are read (for a struct, only the keys it
    /// does not read are, when they are skipped: serde refuses a field of its own given twice).
    check: bool,
    /// Whether a key has been read and its value not yet.
    keyed: bool,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Map<'_, 'de, A> {
    type Error = A::Error;

    #[inline]
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> std::result::Result<Option<K::Value>, A::Error> {
        self.cx.key = None;
        let r = self.map.next_key_seed(KeySeed {
            inner: seed,
            cx: &mut *self.cx,
        });
        let key = match r {
            Ok(Some(k)) => k,
            Ok(None) => {
                self.keyed = false;
                return Ok(None);
            }
            Err(e) => {
                self.cx.note_failure();
                return Err(e);
            }
        };
        let name = self.cx.key.take();
        let repeated = self.check && name.as_ref().is_some_and(|n| self.cx.repeated(n));
        self.cx
            .set_last(Seg::Key(name.unwrap_or(Cow::Borrowed("?"))));
        if repeated {
            self.cx.duplicate = Some(self.cx.path_string());
            return Err(de::Error::custom("duplicate key"));
        }
        self.keyed = true;
        Ok(Some(key))
    }

    #[inline]
    fn next_value_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> std::result::Result<T::Value, A::Error> {
        self.keyed = false;
        let r = self.map.next_value_seed(Seed {
            inner: seed,
            cx: &mut *self.cx,
        });
        if r.is_err() {
            self.cx.note_failure();
        }
        r
    }

    #[inline]
    fn size_hint(&self) -> Option<usize> {
        self.map.size_hint()
    }
}

/// The seed of a key: the key's text is kept in `cx.key`.
struct KeySeed<'a, 'de, S> {
    inner: S,
    cx: &'a mut Ctx<'de>,
}

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for KeySeed<'_, 'de, S> {
    type Value = S::Value;
    #[inline]
    fn deserialize<D: Deserializer<'de>>(self, de: D) -> std::result::Result<S::Value, D::Error> {
        self.inner.deserialize(KeyDe { de, cx: self.cx })
    }
}

/// The deserializer of a key.
struct KeyDe<'a, 'de, D> {
    de: D,
    cx: &'a mut Ctx<'de>,
}

macro_rules! forward_key {
    ($($method:ident),*) => {$(
        #[inline]
        fn $method<V: Visitor<'de>>(self, visitor: V) -> std::result::Result<V::Value, D::Error> {
            self.de.$method(KeyVisit { inner: visitor, cx: self.cx })
        }
    )*};
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for KeyDe<'_, 'de, D> {
    type Error = D::Error;

    forward_key!(
        deserialize_any,
        deserialize_bool,
        deserialize_i8,
        deserialize_i16,
        deserialize_i32,
        deserialize_i64,
        deserialize_i128,
        deserialize_u8,
        deserialize_u16,
        deserialize_u32,
        deserialize_u64,
        deserialize_u128,
        deserialize_f32,
        deserialize_f64,
        deserialize_char,
        deserialize_str,
        deserialize_string,
        deserialize_bytes,
        deserialize_byte_buf,
        deserialize_option,
        deserialize_unit,
        deserialize_seq,
        deserialize_map,
        deserialize_identifier,
        deserialize_ignored_any
    );

    #[inline]
    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_unit_struct(
            name,
            KeyVisit {
                inner: visitor,
                cx: self.cx,
            },
        )
    }

    #[inline]
    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_newtype_struct(
            name,
            KeyVisit {
                inner: visitor,
                cx: self.cx,
            },
        )
    }

    #[inline]
    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_tuple(
            len,
            KeyVisit {
                inner: visitor,
                cx: self.cx,
            },
        )
    }

    #[inline]
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        len: usize,
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_tuple_struct(
            name,
            len,
            KeyVisit {
                inner: visitor,
                cx: self.cx,
            },
        )
    }

    #[inline]
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_struct(
            name,
            fields,
            KeyVisit {
                inner: visitor,
                cx: self.cx,
            },
        )
    }

    #[inline]
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> std::result::Result<V::Value, D::Error> {
        self.de.deserialize_enum(
            name,
            variants,
            KeyVisit {
                inner: visitor,
                cx: self.cx,
            },
        )
    }

    #[inline]
    fn is_human_readable(&self) -> bool {
        self.de.is_human_readable()
    }
}

/// The visitor of a key: notes the key's text, then hands it on.
struct KeyVisit<'a, 'de, V> {
    inner: V,
    cx: &'a mut Ctx<'de>,
}

macro_rules! key_from_display {
    ($($method:ident($ty:ty)),*) => {$(
        #[inline]
        fn $method<E: de::Error>(self, v: $ty) -> std::result::Result<Self::Value, E> {
            self.cx.key = Some(Cow::Owned(v.to_string()));
            self.inner.$method(v)
        }
    )*};
}

impl<'de, V: Visitor<'de>> Visitor<'de> for KeyVisit<'_, 'de, V> {
    type Value = V::Value;

    #[inline]
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        self.inner.expecting(f)
    }

    #[inline]
    fn visit_borrowed_str<E: de::Error>(self, v: &'de str) -> std::result::Result<V::Value, E> {
        self.cx.key = Some(Cow::Borrowed(v));
        self.inner.visit_borrowed_str(v)
    }

    #[inline]
    fn visit_string<E: de::Error>(self, v: String) -> std::result::Result<V::Value, E> {
        self.cx.key = Some(Cow::Owned(v.clone()));
        self.inner.visit_string(v)
    }

    key_from_display!(
        visit_str(&str),
        visit_bool(bool),
        visit_i8(i8),
        visit_i16(i16),
        visit_i32(i32),
        visit_i64(i64),
        visit_i128(i128),
        visit_u8(u8),
        visit_u16(u16),
        visit_u32(u32),
        visit_u64(u64),
        visit_u128(u128),
        visit_f32(f32),
        visit_f64(f64),
        visit_char(char)
    );

    #[inline]
    fn visit_bytes<E: de::Error>(self, v: &[u8]) -> std::result::Result<V::Value, E> {
        self.cx.key = Some(Cow::Owned(String::from_utf8_lossy(v).into_owned()));
        self.inner.visit_bytes(v)
    }

    #[inline]
    fn visit_borrowed_bytes<E: de::Error>(self, v: &'de [u8]) -> std::result::Result<V::Value, E> {
        self.cx.key = Some(String::from_utf8_lossy(v));
        self.inner.visit_borrowed_bytes(v)
    }

    #[inline]
    fn visit_byte_buf<E: de::Error>(self, v: Vec<u8>) -> std::result::Result<V::Value, E> {
        self.cx.key = Some(Cow::Owned(String::from_utf8_lossy(&v).into_owned()));
        self.inner.visit_byte_buf(v)
    }

    #[inline]
    fn visit_none<E: de::Error>(self) -> std::result::Result<V::Value, E> {
        self.inner.visit_none()
    }

    #[inline]
    fn visit_unit<E: de::Error>(self) -> std::result::Result<V::Value, E> {
        self.inner.visit_unit()
    }

    #[inline]
    fn visit_some<D: Deserializer<'de>>(self, de: D) -> std::result::Result<V::Value, D::Error> {
        self.inner.visit_some(KeyDe { de, cx: self.cx })
    }

    #[inline]
    fn visit_newtype_struct<D: Deserializer<'de>>(
        self,
        de: D,
    ) -> std::result::Result<V::Value, D::Error> {
        self.inner.visit_newtype_struct(KeyDe { de, cx: self.cx })
    }

    #[inline]
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> std::result::Result<V::Value, A::Error> {
        self.inner.visit_seq(seq)
    }

    #[inline]
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> std::result::Result<V::Value, A::Error> {
        self.inner.visit_map(map)
    }

    #[inline]
    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> std::result::Result<V::Value, A::Error> {
        self.inner.visit_enum(data)
    }
}

/// An enum's variant tag and contents; the contents are read through [`Wrap`].
struct Enum<'a, 'de, A> {
    data: A,
    cx: &'a mut Ctx<'de>,
}

impl<'a, 'de, A: EnumAccess<'de>> EnumAccess<'de> for Enum<'a, 'de, A> {
    type Error = A::Error;
    type Variant = Variant<'a, 'de, A::Variant>;

    #[inline]
    fn variant_seed<S: DeserializeSeed<'de>>(
        self,
        seed: S,
    ) -> std::result::Result<(S::Value, Self::Variant), A::Error> {
        let (tag, variant) = self.data.variant_seed(seed)?;
        Ok((
            tag,
            Variant {
                variant,
                cx: self.cx,
            },
        ))
    }
}

struct Variant<'a, 'de, A> {
    variant: A,
    cx: &'a mut Ctx<'de>,
}

impl<'de, A: VariantAccess<'de>> VariantAccess<'de> for Variant<'_, 'de, A> {
    type Error = A::Error;

    #[inline]
    fn unit_variant(self) -> std::result::Result<(), A::Error> {
        self.variant.unit_variant()
    }

    #[inline]
    fn newtype_variant_seed<S: DeserializeSeed<'de>>(
        self,
        seed: S,
    ) -> std::result::Result<S::Value, A::Error> {
        self.variant.newtype_variant_seed(Seed {
            inner: seed,
            cx: self.cx,
        })
    }

    #[inline]
    fn tuple_variant<V: Visitor<'de>>(
        self,
        len: usize,
        visitor: V,
    ) -> std::result::Result<V::Value, A::Error> {
        self.variant.tuple_variant(len, visit(self.cx, visitor))
    }

    #[inline]
    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> std::result::Result<V::Value, A::Error> {
        self.variant.struct_variant(
            fields,
            Visit {
                inner: visitor,
                cx: self.cx,
                shape: Shape::Struct,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use serde::Deserialize;

    use super::from_str_quiet;
    use crate::error::Error;
    use crate::spec::{Field, Keyed};

    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct Outer<'a> {
        #[serde(default)]
        a: Option<Inner>,
        #[serde(default, borrow)]
        m: Keyed<'a, Field<'a>>,
        #[serde(default)]
        v: Option<serde_json::Value>,
        #[serde(default)]
        list: Vec<Inner>,
    }

    #[derive(Debug, Deserialize)]
    #[allow(dead_code)]
    struct Inner {
        #[serde(default)]
        x: f64,
        #[serde(default)]
        tags: BTreeMap<String, f64>,
    }

    fn parse(text: &str) -> Result<(Outer<'_>, Vec<String>), Error> {
        from_str_quiet::<Outer>(text, "t.json", &["style"])
    }

    /// The path and reason of a spec error (panics on anything else).
    fn spec_error(text: &str) -> (String, String) {
        match parse(text) {
            Err(Error::Spec { path, reason, .. }) => (path, reason),
            other => panic!("expected a spec error for {text}, got {other:?}"),
        }
    }

    #[test]
    fn ignored_fields_are_listed_by_path_except_quiet_ones() {
        let text = r#"{"a": {"x": 1, "y": {"deep": [1, 2]}}, "list": [{"x": 2}, {"z": 3, "style": {"q": 1}}],
            "style": {"color": "red"}, "top": null}"#;
        let (o, ignored) = parse(text).unwrap();
        assert_eq!(ignored, ["a.y", "list[1].z", "top"]);
        assert_eq!(o.list.len(), 2);
    }

    #[test]
    fn a_repeated_key_is_refused_where_serde_would_keep_the_last() {
        // In a map of fields, in a map of numbers, in a JSON value and in a skipped value.
        for (text, path) in [
            (r#"{"m": {"k": 1, "k": 2}}"#, "m.k"),
            (
                r#"{"list": [{}, {"tags": {"t": 1, "t": 2}}]}"#,
                "list[1].tags.t",
            ),
            (r#"{"v": {"p": {"q": 1, "q": 1}}}"#, "v.p.q"),
            (r#"{"skipped": {"q": 1, "q": 1}}"#, "skipped.q"),
            (r#"{"skipped": [[{"q": 1, "q": 1}]]}"#, "skipped[0][0].q"),
            // A key the struct does not read, given twice.
            (r#"{"zz": 1, "a": {}, "zz": 2}"#, "zz"),
            (r#"{"style": 1, "style": 2}"#, "style"),
            // Inside a value kept only by its kind.
            (r#"{"m": {"k": {"p": 1, "p": 2}}}"#, "m.k.p"),
            // A key spelled with an escape is the same key.
            (r#"{"m": {"k": 1, "\u006b": 2}}"#, "m.k"),
        ] {
            let (p, reason) = spec_error(text);
            assert_eq!(p, path, "{text}");
            assert!(reason.contains("duplicate"), "{reason}");
        }
        // An object of more keys than are scanned linearly.
        let mut many: Vec<String> = (0..40).map(|i| format!("\"k{i}\": {i}")).collect();
        many.push("\"k7\": 0".into());
        let text = format!("{{\"m\": {{{}}}}}", many.join(", "));
        assert_eq!(spec_error(&text).0, "m.k7");
        // A struct's own field given twice is refused by serde; the path names it.
        let (p, reason) = spec_error(r#"{"a": {"x": 1, "x": 2}}"#);
        assert_eq!(p, "a.x");
        assert!(reason.contains("duplicate field `x`"), "{reason}");
    }

    #[test]
    fn a_struct_is_read_from_an_object_only() {
        // serde_json alone fills a struct from an array by position.
        assert!(serde_json::from_str::<Outer>(r#"{"a": [3]}"#).is_ok());
        let (p, reason) = spec_error(r#"{"a": [3]}"#);
        assert_eq!(p, "a");
        assert!(reason.contains("expected a JSON object"), "{reason}");
        let (p, _) = spec_error(r#"{"list": [{"x": 1}, []]}"#);
        assert_eq!(p, "list[1]");
    }

    #[test]
    fn a_wrong_value_is_named_by_its_deepest_path_and_bad_json_by_line() {
        // A missing field is the object's.
        #[derive(Debug, Deserialize)]
        #[allow(dead_code)]
        struct Need {
            need: f64,
        }
        match from_str_quiet::<Need>(r#"{"other": 1}"#, "t.json", &[]) {
            Err(Error::Spec { path, reason, .. }) => {
                assert_eq!(path, "(top level)");
                assert!(reason.contains("missing field `need`"), "{reason}");
            }
            other => panic!("expected a spec error, got {other:?}"),
        }
        let (p, reason) = spec_error(r#"{"list": [{"x": 1}, {"tags": {"a": 1, "b": "two"}}]}"#);
        assert_eq!(p, "list[1].tags.b");
        assert!(reason.contains("invalid type"), "{reason}");
        assert_eq!(spec_error(r#"{"a": {"x": true}}"#).0, "a.x");
        match parse("{\"a\": {\"x\": 1},\n \"m\": {\"k\" 1}}") {
            Err(Error::Json { line, .. }) => assert_eq!(line, 2),
            other => panic!("expected a JSON error, got {other:?}"),
        }
        match parse(r#"{"a": {"x": 1}} trailing"#) {
            Err(Error::Json { .. }) => {}
            other => panic!("expected a JSON error, got {other:?}"),
        }
    }

    #[test]
    fn fields_are_borrowed_sorted_and_kept_by_kind() {
        let text = r#"{"m": {"z": "plain", "b": "esc\"aped", "n": 2.5, "t": true, "o": {"q": []}, "a": [1], "u": null}}"#;
        let (o, _) = parse(text).unwrap();
        assert_eq!(
            o.m.keys().collect::<Vec<_>>(),
            ["a", "b", "n", "o", "t", "u", "z"]
        );
        assert!(matches!(
            o.m.get("z"),
            Some(Field::Str(std::borrow::Cow::Borrowed("plain")))
        ));
        assert_eq!(o.m.get("b").and_then(Field::as_str), Some("esc\"aped"));
        assert_eq!(o.m.get("n").and_then(Field::as_f64), Some(2.5));
        assert_eq!(o.m.get("o"), Some(&Field::Object));
        assert_eq!(o.m.get("a"), Some(&Field::Array));
        assert!(o.m.get("u").is_some_and(Field::is_unset));
        assert_eq!(o.m.get("missing"), None);
        assert_eq!(format!("{}", o.m.get("b").unwrap()), "\"esc\\\"aped\"");
        assert_eq!(format!("{}", Field::Number(1e300)), "1e+300");
        assert_eq!(format!("{}", Field::Number(3.0)), "3");
    }

    #[test]
    fn a_state_key_keel_does_not_read_is_reported() {
        // A misspelt key of a reference state (Vessel.js would carry it along unread).
        let (ignored, ship) = barge_with("\"zBase\": 0.4", "\"zBase\": 0.4, \"zbase\": 9").unwrap();
        assert!(
            ignored
                .iter()
                .any(|p| p.ends_with("].referenceState.zbase")),
            "{ignored:?}"
        );
        assert!(
            ship.warnings
                .iter()
                .any(|w| w.contains("referenceState.zbase: not a field keel reads")),
            "{:?}",
            ship.warnings
        );
    }

    /// barge.json with its first `from` replaced by `to`, parsed and validated: the paths of
    /// the fields keel does not read, and the ship.
    fn barge_with(from: &str, to: &str) -> crate::error::Result<(Vec<String>, crate::ship::Ship)> {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/vesseljs/barge.json");
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.contains(from), "{from}");
        let text = text.replacen(from, to, 1);
        let spec = crate::spec::parse(&text, path)?;
        let ship = crate::spec::validate::validate(&spec, path, "barge")?;
        Ok((spec.ignored, ship))
    }

    #[test]
    fn values_kept_by_kind_are_read_through_not_listed() {
        // Free-form attributes: their contents are no fields keel skips.
        let (ignored, _) = barge_with(
            r#""attributes": {},"#,
            r#""attributes": {"note": [1, {"a": 2}]},"#,
        )
        .unwrap();
        assert!(ignored.is_empty(), "{ignored:?}");
        // … but are checked as any JSON value.
        for to in [
            r#""attributes": {"a": {"b": 1, "b": 2}},"#,
            r#""attributes": {"x": 1e400},"#,
        ] {
            assert!(barge_with(r#""attributes": {},"#, to).is_err(), "{to}");
        }
        let deep = format!(r#""attributes": {}{}, "#, "[".repeat(200), "]".repeat(200));
        assert!(barge_with(r#""attributes": {},"#, &deep).is_err());
        // So are fields keel does not read.
        let deep = format!(
            r#""attributes": {{}}, "unread": {}{},"#,
            "[".repeat(200),
            "]".repeat(200)
        );
        assert!(barge_with(r#""attributes": {},"#, &deep).is_err());
    }

    #[test]
    fn a_null_group_in_affiliations_is_no_group() {
        // The top-level group is only for objects whose affiliations give none.
        let (_, ship) = barge_with("\"group\": \"cargo tanks\",", "\"group\": null,").unwrap();
        let (_, top) = barge_with(
            "\"group\": \"cargo tanks\",",
            "\"group\": null, \"x\": 0}, \"group\": \"cargo tanks\", \"y\": {",
        )
        .unwrap();
        assert_eq!(ship.objects[0].group, None);
        assert_eq!(top.objects[0].group, None);
        let (_, top) = barge_with(
            "\"group\": \"cargo tanks\",",
            "\"x\": 0}, \"group\": \"cargo tanks\", \"y\": {",
        )
        .unwrap();
        assert_eq!(top.objects[0].group.as_deref(), Some("cargo tanks"));
    }

    #[test]
    fn a_deck_named_like_a_quiet_field_keeps_its_warnings() {
        let (ignored, _) = barge_with(
            "\"BallastTop\": {",
            "\"style\": {\"zFloor\": 0.4, \"thickness\": 0.01, \"xAft\": 0, \"xFwd\": 1, \"breadth\": 1, \"density\": 1, \"colour\": 1}, \"BallastTop\": {",
        )
        .unwrap();
        assert_eq!(ignored, ["structure.decks.style.colour"]);
    }

    #[test]
    fn an_owned_spec_equals_the_borrowed_one() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/specs/vesseljs/PX121.json");
        let text = std::fs::read_to_string(path).unwrap();
        let spec = crate::spec::parse(&text, path).unwrap();
        let borrowed = format!("{spec:?}");
        let owned = spec.into_owned();
        drop(text);
        assert_eq!(format!("{owned:?}"), borrowed);
        assert_eq!(owned.derived_objects.len(), 150);
    }
}
