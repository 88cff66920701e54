//! One pass over a JSON text that checks what serde's typed parse lets through: a key repeated
//! in its object (serde keeps the last one without a word) and an array where an object belongs
//! (serde fills a struct from an array by position). It allocates nothing per value: keys are
//! borrowed from the text (copied only when they contain escapes), the current path is a stack
//! of segments, and a path is formatted only for the error. Syntax errors are left to the typed
//! parse, which reports them with line and column.

use std::borrow::Cow;
use std::collections::HashSet;

use serde::de::{DeserializeSeed, Error as _, MapAccess, SeqAccess, Visitor};

use crate::error::{Error, Result};

/// Objects with more keys than this are checked for duplicates with a hash set (linear scans
/// below it, which are faster for the small objects of real files).
const LINEAR_KEYS: usize = 32;

/// Checks `text` for duplicate keys and for non-objects at the paths `objects` names (dotted
/// paths; `*` is any key, a `[*]` suffix any element of an array; objects and null pass), and
/// names the first offending path.
pub fn check_structure(text: &str, file: &str, objects: &[&str]) -> Result<()> {
    let patterns: Vec<Vec<Token>> = objects.iter().map(|p| tokens(p)).collect();
    let mut state = State {
        path: Vec::new(),
        keys: Vec::new(),
        patterns: &patterns,
        max_depth: patterns.iter().map(Vec::len).max().unwrap_or(0),
        found: None,
    };
    let mut de = serde_json::Deserializer::from_str(text);
    // A syntax error (or serde_json's recursion limit) ends the walk; the typed parse reports it.
    let _ = Walk(&mut state).deserialize(&mut de);
    match state.found {
        Some((path, reason)) => Err(Error::Spec {
            file: file.to_string(),
            path,
            reason,
        }),
        None => Ok(()),
    }
}

/// One segment of a JSON path.
enum Seg<'de> {
    Key(Cow<'de, str>),
    Index(usize),
}

/// One token of an object pattern.
#[derive(Debug, Clone, PartialEq)]
enum Token {
    Key(String),
    AnyKey,
    AnyIndex,
}

fn tokens(pattern: &str) -> Vec<Token> {
    let mut out = Vec::new();
    for part in pattern.split('.') {
        let (key, each) = match part.strip_suffix("[*]") {
            Some(k) => (k, true),
            None => (part, false),
        };
        out.push(if key == "*" {
            Token::AnyKey
        } else {
            Token::Key(key.to_string())
        });
        if each {
            out.push(Token::AnyIndex);
        }
    }
    out
}

struct State<'p, 'de> {
    path: Vec<Seg<'de>>,
    /// The keys of every open object, outermost first.
    keys: Vec<Cow<'de, str>>,
    patterns: &'p [Vec<Token>],
    max_depth: usize,
    found: Option<(String, String)>,
}

impl State<'_, '_> {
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
                    s.push('[');
                    s.push_str(&i.to_string());
                    s.push(']');
                }
            }
        }
        s
    }

    /// Whether the current path must hold an object.
    fn must_be_object(&self) -> bool {
        if self.path.is_empty() || self.path.len() > self.max_depth {
            return false;
        }
        self.patterns.iter().any(|p| {
            p.len() == self.path.len()
                && p.iter().zip(&self.path).all(|(t, s)| match (t, s) {
                    (Token::AnyKey, Seg::Key(_)) | (Token::AnyIndex, Seg::Index(_)) => true,
                    (Token::Key(a), Seg::Key(b)) => a == b,
                    _ => false,
                })
        })
    }

    /// Records a non-object where an object belongs; `Err` stops the walk.
    fn scalar<E: serde::de::Error>(&mut self, kind: &str) -> std::result::Result<(), E> {
        if self.must_be_object() {
            self.found = Some((
                self.path_string(),
                format!("expected an object, found {kind}"),
            ));
            return Err(E::custom("structure"));
        }
        Ok(())
    }
}

struct Walk<'s, 'p, 'de>(&'s mut State<'p, 'de>);

impl<'de> DeserializeSeed<'de> for Walk<'_, '_, 'de> {
    type Value = ();
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> std::result::Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Walk<'_, '_, 'de> {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E: serde::de::Error>(self, _: bool) -> std::result::Result<(), E> {
        self.0.scalar("a boolean")
    }
    fn visit_i64<E: serde::de::Error>(self, _: i64) -> std::result::Result<(), E> {
        self.0.scalar("a number")
    }
    fn visit_u64<E: serde::de::Error>(self, _: u64) -> std::result::Result<(), E> {
        self.0.scalar("a number")
    }
    fn visit_f64<E: serde::de::Error>(self, _: f64) -> std::result::Result<(), E> {
        self.0.scalar("a number")
    }
    fn visit_str<E: serde::de::Error>(self, _: &str) -> std::result::Result<(), E> {
        self.0.scalar("a string")
    }
    fn visit_unit<E: serde::de::Error>(self) -> std::result::Result<(), E> {
        Ok(())
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut a: A) -> std::result::Result<(), A::Error> {
        self.0.scalar::<A::Error>("an array")?;
        let mut i = 0;
        loop {
            self.0.path.push(Seg::Index(i));
            let more = a.next_element_seed(Walk(self.0))?;
            self.0.path.pop();
            if more.is_none() {
                return Ok(());
            }
            i += 1;
        }
    }
    fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> std::result::Result<(), A::Error> {
        let start = self.0.keys.len();
        let mut set: Option<HashSet<Cow<'de, str>>> = None;
        while let Some(k) = a.next_key_seed(KeySeed)? {
            let seen = match &mut set {
                Some(s) => !s.insert(k.clone()),
                None => self.0.keys[start..].contains(&k),
            };
            if set.is_none() {
                self.0.keys.push(k.clone());
                if self.0.keys.len() - start > LINEAR_KEYS {
                    set = Some(self.0.keys[start..].iter().cloned().collect());
                }
            }
            self.0.path.push(Seg::Key(k));
            if seen {
                self.0.found = Some((
                    self.0.path_string(),
                    "duplicate key: it appears twice in its object (keep one)".into(),
                ));
                return Err(A::Error::custom("structure"));
            }
            a.next_value_seed(Walk(self.0))?;
            self.0.path.pop();
        }
        self.0.keys.truncate(start);
        Ok(())
    }
}

/// A key, borrowed from the text when it has no escapes.
struct KeySeed;

impl<'de> DeserializeSeed<'de> for KeySeed {
    type Value = Cow<'de, str>;
    fn deserialize<D: serde::Deserializer<'de>>(
        self,
        d: D,
    ) -> std::result::Result<Cow<'de, str>, D::Error> {
        d.deserialize_str(self)
    }
}

impl<'de> Visitor<'de> for KeySeed {
    type Value = Cow<'de, str>;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a key")
    }
    fn visit_borrowed_str<E>(self, v: &'de str) -> std::result::Result<Cow<'de, str>, E> {
        Ok(Cow::Borrowed(v))
    }
    fn visit_str<E>(self, v: &str) -> std::result::Result<Cow<'de, str>, E> {
        Ok(Cow::Owned(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> std::result::Result<Cow<'de, str>, E> {
        Ok(Cow::Owned(v))
    }
}
