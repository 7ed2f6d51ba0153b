//! What the fuzz targets share: bytes decoded into hostile numbers, point pairs
//! and weights, and the property every target asserts: a result is finite, and
//! a rotation is orthonormal with determinant +1 (otherwise the input must have
//! been refused with a typed error; a panic is a failure).

use framereg_core::{Isometry3, Point3, PointPair, UnitQuaternion, Vector3};

/// A cursor over the fuzzer's bytes. Past the end it yields zeros, so that any
/// input decodes.
pub struct Bytes<'a> {
    data: &'a [u8],
    position: usize,
}

/// The special values a number is drawn from (by one byte), besides raw bits.
pub const SPECIAL: [f64; 24] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    5e-324,
    1e-320,
    -1e-310,
    f64::MIN_POSITIVE,
    1e-300,
    -1e-300,
    1e-160,
    1e-150,
    1e-120,
    1e-3,
    1.0,
    -1.0,
    150.0,
    1e9,
    1e120,
    1e150,
    1e160,
    1e300,
    f64::MAX,
];

impl<'a> Bytes<'a> {
    /// The cursor at the start of `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, position: 0 }
    }

    /// Whether every byte was read.
    pub fn is_empty(&self) -> bool {
        self.position >= self.data.len()
    }

    /// The next byte (0 past the end).
    pub fn byte(&mut self) -> u8 {
        let byte = self.data.get(self.position).copied().unwrap_or(0);
        self.position += 1;
        byte
    }

    /// The next two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from(self.byte()) | (u16::from(self.byte()) << 8)
    }

    /// A hostile number: one byte picks a special value, a small integer, or
    /// the raw bits of the next eight bytes.
    pub fn number(&mut self) -> f64 {
        let selector = self.byte();
        match selector {
            0..=95 => SPECIAL[usize::from(selector) % SPECIAL.len()],
            96..=191 => f64::from(selector) - 144.0,
            _ => {
                let mut bits = [0u8; 8];
                bits.iter_mut().for_each(|b| *b = self.byte());
                f64::from_le_bytes(bits)
            }
        }
    }

    /// A mostly finite number: [`number`](Self::number), with NaN and the
    /// infinities only one time in eight.
    pub fn finite_mostly(&mut self) -> f64 {
        let value = self.number();
        if value.is_finite() || self.byte() % 8 == 0 {
            value
        } else {
            1.0
        }
    }

    /// The rest of the bytes as text (invalid UTF-8 replaced).
    pub fn text(&mut self) -> String {
        let rest = self.data.get(self.position..).unwrap_or(&[]);
        self.position = self.data.len();
        String::from_utf8_lossy(rest).into_owned()
    }
}

/// Pairs (0 to 10 000 of them) and optional weights, in one of four layouts
/// chosen by a byte:
/// - every coordinate a hostile [`Bytes::number`] (cycling through the
///   numbers read when the input runs out);
/// - one pair repeated (all-equal points);
/// - a well-spread pattern times a hostile scale, shifted, mapped by a
///   rotation from four hostile numbers, with a few pairs replaced by
///   hostile values (blunders, duplicates);
/// - the pattern, exact (so that the methods' success paths run too).
pub fn pairs_and_weights(bytes: &mut Bytes<'_>) -> (Vec<PointPair>, Option<Vec<f64>>) {
    let layout = bytes.byte() % 4;
    let length = usize::from(bytes.u16()) % 10_001;
    let length = if bytes.byte() % 4 == 0 {
        length
    } else {
        length % 40
    };
    let weighted = bytes.byte() % 3;
    let mut numbers: Vec<f64> = (0..24).map(|_| bytes.number()).collect();
    if numbers.is_empty() {
        numbers.push(0.0);
    }
    let cycle = |i: usize| numbers[i % numbers.len()];
    let pattern = |i: usize| {
        let f = i as f64;
        Point3::new(
            (0.7 * f).sin() * 150.0,
            (1.3 * f).cos() * 120.0,
            (0.4 * f + 1.0).sin() * 90.0,
        )
    };
    let pairs: Vec<PointPair> = match layout {
        0 => (0..length)
            .map(|i| {
                PointPair::from_arrays(
                    [cycle(6 * i), cycle(6 * i + 1), cycle(6 * i + 2)],
                    [cycle(6 * i + 3), cycle(6 * i + 4), cycle(6 * i + 5)],
                )
            })
            .collect(),
        1 => {
            let pair = PointPair::from_arrays(
                [numbers[0], cycle(1), cycle(2)],
                [cycle(3), cycle(4), cycle(5)],
            );
            vec![pair; length]
        }
        _ => {
            let scale = if layout == 3 { 1.0 } else { numbers[0] };
            let quaternion = nalgebra::Quaternion::new(cycle(1), cycle(2), cycle(3), cycle(4));
            let rotation = UnitQuaternion::new_normalize(quaternion);
            let shift = Vector3::new(cycle(5), cycle(6), cycle(7));
            let transform = Isometry3::from_parts(shift.into(), rotation);
            let every = 1 + usize::from(bytes.byte());
            (0..length)
                .map(|i| {
                    let source = pattern(i) * scale;
                    let mut pair = PointPair::new(source, transform * source);
                    if layout == 2 && i % every == every - 1 {
                        pair.target.x = cycle(8 + i);
                        pair.source.y = cycle(9 + i);
                    }
                    pair
                })
                .collect()
        }
    };
    let weights = match weighted {
        0 => None,
        1 => Some(vec![numbers[10 % numbers.len()].abs(); length]),
        _ => Some((0..length).map(|i| cycle(11 + i)).collect()),
    };
    (pairs, weights)
}

/// Panics unless `isometry` is finite with a unit quaternion (to 1e-9) whose
/// rotation matrix is orthonormal with determinant +1 (to 1e-9).
pub fn assert_proper(isometry: &Isometry3, what: &str) {
    let t = isometry.translation.vector;
    assert!(
        t.iter().all(|c| c.is_finite()),
        "{what}: translation {t:?} is not finite"
    );
    let q = isometry.rotation.quaternion();
    assert!(
        q.coords.iter().all(|c| c.is_finite()),
        "{what}: quaternion {q:?} is not finite"
    );
    assert!(
        (q.norm() - 1.0).abs() < 1e-9,
        "{what}: quaternion {q:?} has norm {}",
        q.norm()
    );
    let r = isometry.rotation.to_rotation_matrix().into_inner();
    let defect = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
    assert!(
        defect < 1e-9,
        "{what}: rotation {r} is not orthonormal ({defect:e})"
    );
    let det = r.determinant();
    assert!((det - 1.0).abs() < 1e-9, "{what}: det {det}");
}

/// Panics unless `value` is finite.
pub fn assert_finite(value: f64, what: &str) {
    assert!(value.is_finite(), "{what}: {value} is not finite");
}
