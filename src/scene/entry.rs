//! An entry of a scene file: the fields of a component and the file's own
//! beside them, in one struct: a light's placement (`position`,
//! `direction`, a sun's `cascades`) beside its component's fields,
//! `Point(position: (0, 4, 0), color: (1, 1, 1), intensity: 0.8)`; a
//! material's map paths, alpha mode and colour indices beside
//! [`PhongMaterial`](crate::PhongMaterial)'s values.
//!
//! The component's own serde derive is the file's list of its fields, so a
//! field added to a light or to the material is in the files with no line
//! here. Serde's `flatten` would write the two as a RON map (`{"color":
//! ..}`, not the format) and lose `deny_unknown_fields`; instead, reading
//! hands the component's deserializer the file's map with the entry's own
//! keys taken out, and writing puts the component's fields into the entry's
//! struct.

use core::fmt;

use bevy::reflect::{TypeInfo, Typed};
use serde::{
    Deserialize, Deserializer, Serialize, Serializer,
    de::{
        self, DeserializeOwned, DeserializeSeed, IntoDeserializer, MapAccess, Visitor,
        value::MapAccessDeserializer,
    },
    ser::{self, Impossible, SerializeStruct},
};

/// An entry of a scene file: the file's own fields and a component.
pub(super) trait FileEntry: Default {
    /// The component, whose serde derive lists its fields.
    type Component: Serialize + DeserializeOwned + Typed;
    /// The struct's name, for the serializer.
    const NAME: &'static str;
    /// The entry's own keys, in the order they are written.
    const OWN: &'static [&'static str];
    /// Whether the entry's own fields are written before the component's
    /// (a light's placement) or after them (a material's maps).
    const OWN_FIRST: bool;

    /// The component.
    fn component(&self) -> &Self::Component;
    /// The component, to be filled in.
    fn component_mut(&mut self) -> &mut Self::Component;
    /// Reads the value of `key`, one of [`OWN`](Self::OWN).
    fn read_own<'de, A: MapAccess<'de>>(&mut self, key: &str, map: &mut A) -> Result<(), A::Error>;
    /// Writes the entry's own fields (`skip_field` for one left out).
    fn write_own<S: SerializeStruct>(&self, out: &mut S) -> Result<(), S::Error>;
}

/// Writes `entry` as one struct: its own fields and its component's.
pub(super) fn serialize<E: FileEntry, S: Serializer>(entry: &E, s: S) -> Result<S::Ok, S::Error> {
    let component_fields = match E::Component::type_info() {
        TypeInfo::Struct(info) => info.field_len(),
        _ => 0,
    };
    let mut out = s.serialize_struct(E::NAME, E::OWN.len() + component_fields)?;
    if E::OWN_FIRST {
        entry.write_own(&mut out)?;
    }
    entry.component().serialize(FieldsInto(&mut out))?;
    if !E::OWN_FIRST {
        entry.write_own(&mut out)?;
    }
    out.end()
}

/// Reads an entry written by [`serialize`] (or by hand, in any order).
pub(super) fn deserialize<'de, E: FileEntry, D: Deserializer<'de>>(d: D) -> Result<E, D::Error> {
    d.deserialize_struct(E::NAME, E::OWN, EntryVisitor(core::marker::PhantomData))
}

struct EntryVisitor<E>(core::marker::PhantomData<E>);

impl<'de, E: FileEntry> Visitor<'de> for EntryVisitor<E> {
    type Value = E;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "the fields of {}", E::NAME)
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<E, A::Error> {
        let mut entry = E::default();
        let component = E::Component::deserialize(MapAccessDeserializer::new(WithoutOwn {
            map,
            entry: &mut entry,
            seen: Vec::new(),
        }))?;
        *entry.component_mut() = component;
        Ok(entry)
    }
}

/// The file's map as the component's deserializer sees it: the entry's own
/// keys are read into `entry` on the way and left out.
struct WithoutOwn<'a, A, E> {
    map: A,
    entry: &'a mut E,
    seen: Vec<&'static str>,
}

impl<'de, A: MapAccess<'de>, E: FileEntry> MapAccess<'de> for WithoutOwn<'_, A, E> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        while let Some(key) = self.map.next_key_seed(FieldName)? {
            let Some(&own) = E::OWN.iter().find(|&&p| p == key) else {
                return seed.deserialize(key.into_deserializer()).map(Some);
            };
            if self.seen.contains(&own) {
                return Err(de::Error::duplicate_field(own));
            }
            self.seen.push(own);
            self.entry.read_own(own, &mut self.map)?;
        }
        Ok(None)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

/// Writes `key` where `value` is given, skips it where it is `None` (for
/// [`FileEntry::write_own`]).
pub(super) fn serialize_if_some<S: SerializeStruct, T: Serialize>(
    out: &mut S,
    key: &'static str,
    value: &Option<T>,
) -> Result<(), S::Error> {
    match value {
        Some(_) => out.serialize_field(key, value),
        None => out.skip_field(key),
    }
}

/// A struct field's name, as the format reads identifiers.
struct FieldName;

impl<'de> DeserializeSeed<'de> for FieldName {
    type Value = String;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<String, D::Error> {
        d.deserialize_identifier(self)
    }
}

impl Visitor<'_> for FieldName {
    type Value = String;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a field name")
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<String, E> {
        Ok(name.to_owned())
    }
}

/// A serializer that takes a struct's fields into another struct being
/// written; anything but a struct is refused.
struct FieldsInto<'a, S>(&'a mut S);

impl<S: SerializeStruct> SerializeStruct for FieldsInto<'_, S> {
    type Ok = ();
    type Error = S::Error;

    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), S::Error> {
        self.0.serialize_field(key, value)
    }

    fn skip_field(&mut self, key: &'static str) -> Result<(), S::Error> {
        self.0.skip_field(key)
    }

    fn end(self) -> Result<(), S::Error> {
        Ok(())
    }
}

/// The error of a component that is not a struct (none is).
fn not_a_struct<E: ser::Error>() -> E {
    E::custom("a component is written as a struct")
}

/// The `Serializer` methods [`FieldsInto`] refuses.
macro_rules! refuse {
    ($($method:ident($($arg:ty),*) -> $ret:ty;)*) => {
        $(fn $method(self, $(_: $arg),*) -> Result<$ret, S::Error> {
            Err(not_a_struct())
        })*
    };
}

impl<'a, S: SerializeStruct> Serializer for FieldsInto<'a, S> {
    type Ok = ();
    type Error = S::Error;
    type SerializeSeq = Impossible<(), S::Error>;
    type SerializeTuple = Impossible<(), S::Error>;
    type SerializeTupleStruct = Impossible<(), S::Error>;
    type SerializeTupleVariant = Impossible<(), S::Error>;
    type SerializeMap = Impossible<(), S::Error>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), S::Error>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, S::Error> {
        Ok(self)
    }

    refuse! {
        serialize_bool(bool) -> ();
        serialize_i8(i8) -> ();
        serialize_i16(i16) -> ();
        serialize_i32(i32) -> ();
        serialize_i64(i64) -> ();
        serialize_u8(u8) -> ();
        serialize_u16(u16) -> ();
        serialize_u32(u32) -> ();
        serialize_u64(u64) -> ();
        serialize_f32(f32) -> ();
        serialize_f64(f64) -> ();
        serialize_char(char) -> ();
        serialize_str(&str) -> ();
        serialize_bytes(&[u8]) -> ();
        serialize_none() -> ();
        serialize_unit() -> ();
        serialize_unit_struct(&'static str) -> ();
        serialize_unit_variant(&'static str, u32, &'static str) -> ();
        serialize_seq(Option<usize>) -> Self::SerializeSeq;
        serialize_tuple(usize) -> Self::SerializeTuple;
        serialize_tuple_struct(&'static str, usize) -> Self::SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> Self::SerializeTupleVariant;
        serialize_map(Option<usize>) -> Self::SerializeMap;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> Self::SerializeStructVariant;
    }

    fn serialize_some<T: Serialize + ?Sized>(self, _: &T) -> Result<(), S::Error> {
        Err(not_a_struct())
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: &T,
    ) -> Result<(), S::Error> {
        Err(not_a_struct())
    }

    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), S::Error> {
        Err(not_a_struct())
    }
}
