//! The finite check of every result gwsus reports (docs/reliability.md):
//! a walk of a value as serde would serialise it that names the first
//! number that is not finite by its key path (`response[3].mag`). JSON
//! writes a NaN as `null`, so the CLI (`--json` and tables) and the Python
//! bindings refuse such a result with [`check_finite`]'s message instead.

use serde::ser::{self, Serialize};
use std::fmt;

/// The message for the first non-finite number in `v`, or `Ok`.
pub fn check_finite<T: Serialize + ?Sized>(v: &T) -> Result<(), String> {
    check_finite_at(None, v)
}

/// As [`check_finite`], the paths starting at `key` when given.
pub fn check_finite_at<T: Serialize + ?Sized>(key: Option<&str>, v: &T) -> Result<(), String> {
    let mut f = Finder {
        path: key.map(|k| Seg::Key(k.to_string())).into_iter().collect(),
    };
    match v.serialize(&mut f) {
        Ok(()) => Ok(()),
        Err(FindError::NonFinite { path, value }) => Err(format!(
            "the result has a non-finite number ({value}) at {}: the arithmetic cannot be done \
             for these inputs, and gwsus does not report it (docs/reliability.md)",
            if path.is_empty() {
                "the top level".to_string()
            } else {
                path
            }
        )),
        Err(FindError::Other(m)) => Err(format!("cannot write JSON: {m}")),
    }
}

enum Seg {
    Key(String),
    Index(usize),
}

struct Finder {
    path: Vec<Seg>,
}

impl Finder {
    fn path_text(&self) -> String {
        let mut s = String::new();
        for seg in &self.path {
            match seg {
                Seg::Key(k) => {
                    if !s.is_empty() {
                        s.push('.');
                    }
                    s.push_str(k);
                }
                Seg::Index(i) => s.push_str(&format!("[{i}]")),
            }
        }
        s
    }
    fn num(&self, v: f64) -> Result<(), FindError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(FindError::NonFinite {
                path: self.path_text(),
                value: v,
            })
        }
    }
    fn nested<T: Serialize + ?Sized>(&mut self, seg: Seg, v: &T) -> Result<(), FindError> {
        self.path.push(seg);
        let r = v.serialize(&mut *self);
        self.path.pop();
        r
    }
}

#[derive(Debug)]
enum FindError {
    NonFinite { path: String, value: f64 },
    Other(String),
}

impl fmt::Display for FindError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FindError::NonFinite { path, value } => write!(f, "{value} at {path}"),
            FindError::Other(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for FindError {}

impl ser::Error for FindError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        FindError::Other(msg.to_string())
    }
}

/// A map key as text (JSON keys are strings or numbers).
fn key_text<K: Serialize + ?Sized>(k: &K) -> String {
    match toml::Value::try_from(k) {
        Ok(toml::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => "?".to_string(),
    }
}

/// Walks a value as serde would serialise it, only to find non-finite
/// floats.
impl<'a> ser::Serializer for &'a mut Finder {
    type Ok = ();
    type Error = FindError;
    type SerializeSeq = Seq<'a>;
    type SerializeTuple = Seq<'a>;
    type SerializeTupleStruct = Seq<'a>;
    type SerializeTupleVariant = Seq<'a>;
    type SerializeMap = Map<'a>;
    type SerializeStruct = Seq<'a>;
    type SerializeStructVariant = Seq<'a>;

    fn serialize_bool(self, _: bool) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), FindError> {
        self.num(v as f64)
    }
    fn serialize_f64(self, v: f64) -> Result<(), FindError> {
        self.num(v)
    }
    fn serialize_char(self, _: char) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), FindError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<(), FindError> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), FindError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), FindError> {
        self.nested(Seg::Key(variant.to_string()), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Seq<'a>, FindError> {
        Ok(Seq { f: self, i: 0 })
    }
    fn serialize_tuple(self, _: usize) -> Result<Seq<'a>, FindError> {
        Ok(Seq { f: self, i: 0 })
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Seq<'a>, FindError> {
        Ok(Seq { f: self, i: 0 })
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Seq<'a>, FindError> {
        Ok(Seq { f: self, i: 0 })
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Map<'a>, FindError> {
        Ok(Map {
            f: self,
            key: String::new(),
        })
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Seq<'a>, FindError> {
        Ok(Seq { f: self, i: 0 })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Seq<'a>, FindError> {
        Ok(Seq { f: self, i: 0 })
    }
}

/// A sequence, tuple or struct being walked.
struct Seq<'a> {
    f: &'a mut Finder,
    i: usize,
}

impl Seq<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FindError> {
        let i = self.i;
        self.i += 1;
        self.f.nested(Seg::Index(i), v)
    }
}

impl ser::SerializeSeq for Seq<'_> {
    type Ok = ();
    type Error = FindError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FindError> {
        self.element(v)
    }
    fn end(self) -> Result<(), FindError> {
        Ok(())
    }
}

impl ser::SerializeTuple for Seq<'_> {
    type Ok = ();
    type Error = FindError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FindError> {
        self.element(v)
    }
    fn end(self) -> Result<(), FindError> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Seq<'_> {
    type Ok = ();
    type Error = FindError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FindError> {
        self.element(v)
    }
    fn end(self) -> Result<(), FindError> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Seq<'_> {
    type Ok = ();
    type Error = FindError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FindError> {
        self.element(v)
    }
    fn end(self) -> Result<(), FindError> {
        Ok(())
    }
}

impl ser::SerializeStruct for Seq<'_> {
    type Ok = ();
    type Error = FindError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> Result<(), FindError> {
        self.f.nested(Seg::Key(key.to_string()), v)
    }
    fn end(self) -> Result<(), FindError> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Seq<'_> {
    type Ok = ();
    type Error = FindError;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        v: &T,
    ) -> Result<(), FindError> {
        self.f.nested(Seg::Key(key.to_string()), v)
    }
    fn end(self) -> Result<(), FindError> {
        Ok(())
    }
}

/// A map being walked: the key is remembered for the value's path.
struct Map<'a> {
    f: &'a mut Finder,
    key: String,
}

impl ser::SerializeMap for Map<'_> {
    type Ok = ();
    type Error = FindError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), FindError> {
        self.key = key_text(k);
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), FindError> {
        let k = std::mem::take(&mut self.key);
        self.f.nested(Seg::Key(k), v)
    }
    fn end(self) -> Result<(), FindError> {
        Ok(())
    }
}
