//! The `airride.Signals` protobuf message: its schema, built from the recorders' signal table,
//! and a hand-written encoder (every field is a `double`, always written, so a message has a
//! fixed layout and encoding needs no allocation).

use airride_record::{CORNER_SIGNALS, VEHICLE_SIGNALS};
use airride_sim::{Corner, StepRecord};
use foxglove::prost_types::field_descriptor_proto::{Label, Type};
use foxglove::prost_types::{
    DescriptorProto, FieldDescriptorProto, FileDescriptorProto, FileDescriptorSet,
};
use prost::Message as _;

/// The schema's full name.
pub const SIGNALS_SCHEMA_NAME: &str = "airride.Signals";
const CORNER_MESSAGE: &str = "CornerSignals";

/// Wire type of a `double` (fixed 64 bits).
const WIRE_FIXED64: u32 = 1;
/// Wire type of an embedded message.
const WIRE_LENGTH_DELIMITED: u32 = 2;

fn field(name: &str, number: usize, ty: Type, type_name: Option<String>) -> FieldDescriptorProto {
    FieldDescriptorProto {
        name: Some(name.to_owned()),
        number: Some(number as i32),
        label: Some(Label::Optional as i32),
        r#type: Some(ty as i32),
        type_name,
        json_name: Some(name.to_owned()),
        ..FieldDescriptorProto::default()
    }
}

/// Field number of the first corner message in `Signals`.
fn first_corner_field() -> usize {
    VEHICLE_SIGNALS.len() + 1
}

/// The serialized `FileDescriptorSet` of `airride.Signals` (MCAP's protobuf schema data).
pub fn signals_file_descriptor_set() -> Vec<u8> {
    let mut signals = DescriptorProto {
        name: Some("Signals".to_owned()),
        ..DescriptorProto::default()
    };
    for (i, s) in VEHICLE_SIGNALS.iter().enumerate() {
        signals.field.push(field(s.name, i + 1, Type::Double, None));
    }
    for (k, c) in Corner::ALL.iter().enumerate() {
        signals.field.push(field(
            c.key(),
            first_corner_field() + k,
            Type::Message,
            Some(format!(".airride.{CORNER_MESSAGE}")),
        ));
    }
    let corner = DescriptorProto {
        name: Some(CORNER_MESSAGE.to_owned()),
        field: CORNER_SIGNALS
            .iter()
            .enumerate()
            .map(|(i, s)| field(s.name, i + 1, Type::Double, None))
            .collect(),
        ..DescriptorProto::default()
    };
    FileDescriptorSet {
        file: vec![FileDescriptorProto {
            name: Some("airride/signals.proto".to_owned()),
            package: Some("airride".to_owned()),
            message_type: vec![signals, corner],
            syntax: Some("proto3".to_owned()),
            ..FileDescriptorProto::default()
        }],
    }
    .encode_to_vec()
}

fn put_varint(mut v: u64, buf: &mut Vec<u8>) {
    while v >= 0x80 {
        buf.push((v as u8) | 0x80);
        v >>= 7;
    }
    buf.push(v as u8);
}

fn varint_len(v: u64) -> usize {
    (64 - (v | 1).leading_zeros() as usize).div_ceil(7)
}

fn key(number: usize, wire: u32) -> u64 {
    ((number as u64) << 3) | u64::from(wire)
}

fn put_double(number: usize, v: f64, buf: &mut Vec<u8>) {
    put_varint(key(number, WIRE_FIXED64), buf);
    buf.extend_from_slice(&v.to_le_bytes());
}

/// Appends one `airride.Signals` message for `record` to `buf`.
pub(crate) fn encode(record: &StepRecord, buf: &mut Vec<u8>) {
    for (i, s) in VEHICLE_SIGNALS.iter().enumerate() {
        put_double(i + 1, (s.get)(record), buf);
    }
    let corner_len: usize = (1..=CORNER_SIGNALS.len())
        .map(|n| varint_len(key(n, WIRE_FIXED64)) + 8)
        .sum();
    for (k, &c) in Corner::ALL.iter().enumerate() {
        put_varint(key(first_corner_field() + k, WIRE_LENGTH_DELIMITED), buf);
        put_varint(corner_len as u64, buf);
        for (i, s) in CORNER_SIGNALS.iter().enumerate() {
            put_double(i + 1, (s.get)(&record.corners[c]), buf);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varint_lengths() {
        for v in [0_u64, 1, 127, 128, 16_383, 16_384, u64::MAX] {
            let mut buf = Vec::new();
            put_varint(v, &mut buf);
            assert_eq!(buf.len(), varint_len(v), "{v}");
        }
    }

    #[test]
    fn the_descriptor_names_every_signal() {
        let set = FileDescriptorSet::decode(signals_file_descriptor_set().as_slice()).unwrap();
        let file = &set.file[0];
        let signals = &file.message_type[0];
        assert_eq!(signals.field.len(), VEHICLE_SIGNALS.len() + 4);
        assert_eq!(signals.field[7].name(), "roll_rad");
        assert_eq!(file.message_type[1].field.len(), CORNER_SIGNALS.len());
    }
}
