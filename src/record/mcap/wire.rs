//! Foxglove's per-sample messages (`foxglove.SceneUpdate`, `foxglove.FrameTransform`)
//! written straight as protobuf into a reused buffer, from borrowed drawing data.
//!
//! Why not the `foxglove` crate's structs and `prost`: per logged sample they cost a tree
//! of owned `Vec`s and `String`s (a trail of 50 `Point3`s, colours, ids) built and freed,
//! and prost's encoder, which recomputes every nested message's length at each level of
//! nesting; profiled, that was about a quarter of the MCAP writer's time for the default
//! whirl command. The bytes are the ones prost writes for the same message (fields in tag
//! order, proto3 defaults left out, lengths as minimal varints): `tests` below check them
//! against prost's encoding of the crate's own structs, and `tests/record_mcap.rs`
//! decodes every message with the official schema and re-encodes it to the same bytes.

/// Wire type of a 64-bit fixed-width field (`double`).
const FIXED64: u8 = 1;
/// Wire type of a length-delimited field (messages, strings).
const LEN: u8 = 2;
/// Wire type of a varint field (`uint32`, `int32`, enums, `bool`).
const VARINT: u8 = 0;

fn key(buf: &mut Vec<u8>, tag: u8, wire_type: u8) {
    // Every tag written here is below 16: the key is one byte.
    buf.push((tag << 3) | wire_type);
}

fn varint(buf: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        buf.push((v as u8) | 0x80);
        v >>= 7;
    }
    buf.push(v as u8);
}

fn varint_len(v: u64) -> usize {
    // 1 byte per 7 bits, at least one.
    (64 - (v | 1).leading_zeros() as usize).div_ceil(7)
}

/// A proto3 `double`: left out when zero (prost compares with `!= 0.0`, so -0.0 is left
/// out too and NaN is written).
fn double(buf: &mut Vec<u8>, tag: u8, v: f64) {
    if v != 0.0 {
        key(buf, tag, FIXED64);
        buf.extend_from_slice(&v.to_le_bytes());
    }
}

fn double_len(v: f64) -> usize {
    if v != 0.0 { 9 } else { 0 }
}

/// A proto3 `uint32`/`int32`/enum with a non-negative value: left out when zero.
fn uint(buf: &mut Vec<u8>, tag: u8, v: u64) {
    if v != 0 {
        key(buf, tag, VARINT);
        varint(buf, v);
    }
}

fn uint_len(v: u64) -> usize {
    if v != 0 { 1 + varint_len(v) } else { 0 }
}

/// A proto3 `string`: left out when empty.
fn string(buf: &mut Vec<u8>, tag: u8, s: &str) {
    if !s.is_empty() {
        key(buf, tag, LEN);
        varint(buf, s.len() as u64);
        buf.extend_from_slice(s.as_bytes());
    }
}

fn string_len(s: &str) -> usize {
    if s.is_empty() {
        0
    } else {
        1 + varint_len(s.len() as u64) + s.len()
    }
}

/// A message that knows its encoded length.
trait Message {
    fn len(&self) -> usize;
    fn write(&self, buf: &mut Vec<u8>);
}

/// A present (optional or repeated) message field: always written, even when empty.
fn field(buf: &mut Vec<u8>, tag: u8, message: &impl Message) {
    key(buf, tag, LEN);
    varint(buf, message.len() as u64);
    message.write(buf);
}

fn field_len(message: &impl Message) -> usize {
    let len = message.len();
    1 + varint_len(len as u64) + len
}

/// `foxglove.Vector3` and `foxglove.Point3` (both x = 1, y = 2, z = 3).
struct Xyz([f64; 3]);

impl Message for Xyz {
    fn len(&self) -> usize {
        self.0.iter().map(|&v| double_len(v)).sum()
    }
    fn write(&self, buf: &mut Vec<u8>) {
        for (tag, &v) in (1..).zip(&self.0) {
            double(buf, tag, v);
        }
    }
}

/// The identity `foxglove.Quaternion` (only w = 1 is not a default).
struct Identity;

impl Message for Identity {
    fn len(&self) -> usize {
        9
    }
    fn write(&self, buf: &mut Vec<u8>) {
        double(buf, 4, 1.0);
    }
}

/// `foxglove.Color` of an RGBA8 colour, each channel v / 255.
struct Rgba([u8; 4]);

impl Rgba {
    fn channels(&self) -> [f64; 4] {
        self.0.map(|v| f64::from(v) / 255.0)
    }
}

impl Message for Rgba {
    fn len(&self) -> usize {
        self.0.iter().map(|&v| if v != 0 { 9 } else { 0 }).sum()
    }
    fn write(&self, buf: &mut Vec<u8>) {
        for (tag, v) in (1..).zip(self.channels()) {
            double(buf, tag, v);
        }
    }
}

/// `foxglove.Timestamp` (sec = 1, nsec = 2, both uint32).
#[derive(Clone, Copy)]
pub struct Stamp {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds, < 10⁹.
    pub nsec: u32,
}

impl Message for Stamp {
    fn len(&self) -> usize {
        uint_len(self.sec.into()) + uint_len(self.nsec.into())
    }
    fn write(&self, buf: &mut Vec<u8>) {
        uint(buf, 1, self.sec.into());
        uint(buf, 2, self.nsec.into());
    }
}

/// The zero `foxglove.Duration` (an entity's lifetime: shown until replaced).
struct Forever;

impl Message for Forever {
    fn len(&self) -> usize {
        0
    }
    fn write(&self, _: &mut Vec<u8>) {}
}

/// `foxglove.Pose` at `position` with the identity orientation.
struct PoseAt([f64; 3]);

impl Message for PoseAt {
    fn len(&self) -> usize {
        field_len(&Xyz(self.0)) + field_len(&Identity)
    }
    fn write(&self, buf: &mut Vec<u8>) {
        field(buf, 1, &Xyz(self.0));
        field(buf, 2, &Identity);
    }
}

/// `foxglove.SpherePrimitive`: a sphere of `radius` at `centre`.
pub struct Sphere {
    /// Centre, m.
    pub centre: [f64; 3],
    /// Radius, m (the primitive's size is the diameter on each axis).
    pub radius: f64,
    /// RGBA8.
    pub color: [u8; 4],
}

impl Sphere {
    fn size(&self) -> Xyz {
        let d = 2.0 * self.radius;
        Xyz([d, d, d])
    }
}

impl Message for Sphere {
    fn len(&self) -> usize {
        field_len(&PoseAt(self.centre)) + field_len(&self.size()) + field_len(&Rgba(self.color))
    }
    fn write(&self, buf: &mut Vec<u8>) {
        field(buf, 1, &PoseAt(self.centre));
        field(buf, 2, &self.size());
        field(buf, 3, &Rgba(self.color));
    }
}

/// `foxglove.LinePrimitive` in the entity's frame (pose at the origin), not scale
/// invariant, no indices.
pub struct Line<'a> {
    /// `line_primitive::Type` as its number (strip 0, loop 1, list 2).
    pub kind: i32,
    /// Points, m.
    pub points: &'a [[f64; 3]],
    /// Thickness, m.
    pub thickness: f64,
    /// RGBA8 of the whole line.
    pub color: [u8; 4],
    /// RGBA8 per point, or empty.
    pub colors: &'a [[u8; 4]],
}

impl Message for Line<'_> {
    fn len(&self) -> usize {
        uint_len(self.kind as u64)
            + field_len(&PoseAt([0.0; 3]))
            + double_len(self.thickness)
            + self
                .points
                .iter()
                .map(|&p| field_len(&Xyz(p)))
                .sum::<usize>()
            + field_len(&Rgba(self.color))
            + self
                .colors
                .iter()
                .map(|&c| field_len(&Rgba(c)))
                .sum::<usize>()
    }
    fn write(&self, buf: &mut Vec<u8>) {
        uint(buf, 1, self.kind as u64);
        field(buf, 2, &PoseAt([0.0; 3]));
        double(buf, 3, self.thickness);
        for &p in self.points {
            field(buf, 5, &Xyz(p));
        }
        field(buf, 6, &Rgba(self.color));
        for &c in self.colors {
            field(buf, 7, &Rgba(c));
        }
    }
}

/// `foxglove.SceneEntity` in `frame_id`, lifetime zero, not frame-locked, with spheres or
/// lines.
pub struct Entity<'a> {
    /// When.
    pub timestamp: Stamp,
    /// The frame it is drawn in.
    pub frame_id: &'a str,
    /// Its id (replaces the entity of the same id).
    pub id: &'a str,
    /// Its spheres.
    pub spheres: &'a [Sphere],
    /// Its lines.
    pub lines: &'a [Line<'a>],
}

impl Message for Entity<'_> {
    fn len(&self) -> usize {
        field_len(&self.timestamp)
            + string_len(self.frame_id)
            + string_len(self.id)
            + field_len(&Forever)
            + self.spheres.iter().map(field_len).sum::<usize>()
            + self.lines.iter().map(field_len).sum::<usize>()
    }
    fn write(&self, buf: &mut Vec<u8>) {
        field(buf, 1, &self.timestamp);
        string(buf, 2, self.frame_id);
        string(buf, 3, self.id);
        field(buf, 4, &Forever);
        for sphere in self.spheres {
            field(buf, 9, sphere);
        }
        for line in self.lines {
            field(buf, 11, line);
        }
    }
}

/// A `foxglove.SceneUpdate` of `entities` (no deletions), appended to `buf`.
pub fn scene_update(buf: &mut Vec<u8>, entities: &[Entity]) {
    for entity in entities {
        field(buf, 2, entity);
    }
}

/// A `foxglove.FrameTransform` from `parent` to `child` by `translation`, without
/// rotation, appended to `buf`.
pub fn frame_transform(
    buf: &mut Vec<u8>,
    timestamp: Stamp,
    parent: &str,
    child: &str,
    translation: [f64; 3],
) {
    field(buf, 1, &timestamp);
    string(buf, 2, parent);
    string(buf, 3, child);
    field(buf, 4, &Xyz(translation));
    field(buf, 5, &Identity);
}

#[cfg(test)]
mod tests {
    use super::*;
    use foxglove::Encode;
    use foxglove::messages::{
        Color, Duration, FrameTransform, LinePrimitive, Point3, Pose, Quaternion, SceneEntity,
        SceneUpdate, SpherePrimitive, Timestamp, Vector3,
    };

    fn prost_bytes(message: &impl Encode) -> Vec<u8> {
        let mut buf = Vec::new();
        message.encode(&mut buf).unwrap();
        buf
    }

    fn vector(p: [f64; 3]) -> Vector3 {
        Vector3 {
            x: p[0],
            y: p[1],
            z: p[2],
        }
    }

    fn color(c: [u8; 4]) -> Color {
        let [r, g, b, a] = Rgba(c).channels();
        Color { r, g, b, a }
    }

    const IDENTITY: Quaternion = Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };

    fn pose(p: [f64; 3]) -> Pose {
        Pose {
            position: Some(vector(p)),
            orientation: Some(IDENTITY),
        }
    }

    #[test]
    fn varint_lengths_are_minimal() {
        for v in [0u64, 1, 127, 128, 16_383, 16_384, u32::MAX.into(), u64::MAX] {
            let mut buf = Vec::new();
            varint(&mut buf, v);
            assert_eq!(buf.len(), varint_len(v), "{v}");
            assert_eq!(buf.len(), prost::encoding::encoded_len_varint(v), "{v}");
        }
    }

    #[test]
    fn scene_updates_are_the_bytes_prost_writes() {
        // Zeros (left out), -0.0 (left out), NaN (written), a long line (two-byte
        // lengths), a zero time and a time past 2^7 s.
        let points: Vec<[f64; 3]> = (0..60)
            .map(|i| [i as f64 * 1e-3, -0.0, if i % 3 == 0 { 0.0 } else { 0.5 }])
            .collect();
        let colors: Vec<[u8; 4]> = (0..60u8).map(|i| [255, i, 0, 110]).collect();
        for (sec, nsec) in [(0, 0), (0, 5_000_000), (200, 0), (3, 999_999_999)] {
            let stamp = Stamp { sec, nsec };
            let spheres = [
                Sphere {
                    centre: [0.01, f64::NAN, 0.0],
                    radius: 0.002,
                    color: [40, 90, 200, 255],
                },
                Sphere {
                    centre: [0.0; 3],
                    radius: 0.0,
                    color: [0; 4],
                },
            ];
            let lines = [
                Line {
                    kind: 0,
                    points: &points,
                    thickness: 0.0003,
                    color: [80, 160, 255, 160],
                    colors: &[],
                },
                Line {
                    kind: 2,
                    points: &points[..4],
                    thickness: 0.0,
                    color: [40, 90, 200, 255],
                    colors: &colors[..4],
                },
            ];
            let entities = [
                Entity {
                    timestamp: stamp,
                    frame_id: "world",
                    id: "engine/body",
                    spheres: &spheres,
                    lines: &[],
                },
                Entity {
                    timestamp: stamp,
                    frame_id: "world",
                    id: "engine/trail",
                    spheres: &[],
                    lines: &lines,
                },
            ];
            let mut ours = Vec::new();
            scene_update(&mut ours, &entities);

            let timestamp = Some(Timestamp::new(sec, nsec));
            let reference = SceneUpdate {
                deletions: Vec::new(),
                entities: vec![
                    SceneEntity {
                        timestamp,
                        frame_id: "world".into(),
                        id: "engine/body".into(),
                        lifetime: Some(Duration::new(0, 0)),
                        spheres: spheres
                            .iter()
                            .map(|s| SpherePrimitive {
                                pose: Some(pose(s.centre)),
                                size: Some(vector([2.0 * s.radius; 3])),
                                color: Some(color(s.color)),
                            })
                            .collect(),
                        ..Default::default()
                    },
                    SceneEntity {
                        timestamp,
                        frame_id: "world".into(),
                        id: "engine/trail".into(),
                        lifetime: Some(Duration::new(0, 0)),
                        lines: lines
                            .iter()
                            .map(|l| LinePrimitive {
                                r#type: l.kind,
                                pose: Some(pose([0.0; 3])),
                                thickness: l.thickness,
                                scale_invariant: false,
                                points: l
                                    .points
                                    .iter()
                                    .map(|p| Point3 {
                                        x: p[0],
                                        y: p[1],
                                        z: p[2],
                                    })
                                    .collect(),
                                color: Some(color(l.color)),
                                colors: l.colors.iter().map(|&c| color(c)).collect(),
                                indices: Vec::new(),
                            })
                            .collect(),
                        ..Default::default()
                    },
                ],
            };
            assert_eq!(ours, prost_bytes(&reference), "t = {sec} s {nsec} ns");
        }
    }

    #[test]
    fn frame_transforms_are_the_bytes_prost_writes() {
        for (sec, nsec, at) in [
            (0, 0, [0.0, 0.0, 0.0]),
            (12, 345, [0.01, -0.0, -0.02]),
            (1, 0, [f64::NAN, 1.0, 0.0]),
        ] {
            let mut ours = Vec::new();
            frame_transform(&mut ours, Stamp { sec, nsec }, "world", "ode_body", at);
            let reference = FrameTransform {
                timestamp: Some(Timestamp::new(sec, nsec)),
                parent_frame_id: "world".into(),
                child_frame_id: "ode_body".into(),
                translation: Some(vector(at)),
                rotation: Some(IDENTITY),
            };
            assert_eq!(ours, prost_bytes(&reference));
        }
    }
}
