//! A light as a scene file writes it: where it is (`position`, `direction`,
//! a sun's `cascades`) and its component's fields side by side in one
//! struct, `Point(position: (0, 4, 0), color: (1, 1, 1), intensity: 0.8)`.
//!
//! The component's own serde derive is the file's list of the light's
//! fields, so a field added to a light component is in the files with no
//! line here. Serde's `flatten` would write the two as a RON map (`{"color":
//! ..}`, not the format) and lose `deny_unknown_fields`; instead, reading
//! hands the component's deserializer the file's map with the placement's
//! keys taken out, and writing puts the component's fields into the entry's
//! own struct.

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

/// A light entry of a scene file: a placement and a light component.
pub(super) trait LightEntry: Default {
    /// The light component, whose serde derive lists the light's fields.
    type Light: Serialize + DeserializeOwned + Typed;
    /// The struct's name, for the serializer.
    const NAME: &'static str;
    /// The placement's keys, in the order they are written.
    const PLACEMENT: &'static [&'static str];

    /// The light.
    fn light(&self) -> &Self::Light;
    /// The light, to be filled in.
    fn light_mut(&mut self) -> &mut Self::Light;
    /// Reads the value of `key`, one of [`PLACEMENT`](Self::PLACEMENT).
    fn read_placement<'de, A: MapAccess<'de>>(
        &mut self,
        key: &str,
        map: &mut A,
    ) -> Result<(), A::Error>;
    /// Writes the placement's fields.
    fn write_placement<S: SerializeStruct>(&self, out: &mut S) -> Result<(), S::Error>;
}

/// Writes `entry` as one struct: its placement, then its light's fields.
pub(super) fn serialize<E: LightEntry, S: Serializer>(entry: &E, s: S) -> Result<S::Ok, S::Error> {
    let light_fields = match E::Light::type_info() {
        TypeInfo::Struct(info) => info.field_len(),
        _ => 0,
    };
    let mut out = s.serialize_struct(E::NAME, E::PLACEMENT.len() + light_fields)?;
    entry.write_placement(&mut out)?;
    entry.light().serialize(FieldsInto(&mut out))?;
    out.end()
}

/// Reads an entry written by [`serialize`] (or by hand, in any order).
pub(super) fn deserialize<'de, E: LightEntry, D: Deserializer<'de>>(d: D) -> Result<E, D::Error> {
    d.deserialize_struct(
        E::NAME,
        E::PLACEMENT,
        EntryVisitor(core::marker::PhantomData),
    )
}

struct EntryVisitor<E>(core::marker::PhantomData<E>);

impl<'de, E: LightEntry> Visitor<'de> for EntryVisitor<E> {
    type Value = E;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "a light's fields")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<E, A::Error> {
        let mut entry = E::default();
        let light = E::Light::deserialize(MapAccessDeserializer::new(WithoutPlacement {
            map,
            entry: &mut entry,
            seen: Vec::new(),
        }))?;
        *entry.light_mut() = light;
        Ok(entry)
    }
}

/// The file's map as the light component's deserializer sees it: the
/// placement's keys are read into `entry` on the way and left out.
struct WithoutPlacement<'a, A, E> {
    map: A,
    entry: &'a mut E,
    seen: Vec<&'static str>,
}

impl<'de, A: MapAccess<'de>, E: LightEntry> MapAccess<'de> for WithoutPlacement<'_, A, E> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        while let Some(key) = self.map.next_key_seed(FieldName)? {
            let Some(&placement) = E::PLACEMENT.iter().find(|&&p| p == key) else {
                return seed.deserialize(key.into_deserializer()).map(Some);
            };
            if self.seen.contains(&placement) {
                return Err(de::Error::duplicate_field(placement));
            }
            self.seen.push(placement);
            self.entry.read_placement(placement, &mut self.map)?;
        }
        Ok(None)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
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

/// The error of a light component that is not a struct (none is).
fn not_a_struct<E: ser::Error>() -> E {
    E::custom("a light component is written as a struct")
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
