//! How a pair file names what a warning is about: the pair by index, name and
//! line, a frame by its columns, lengths by the file's unit. The core's
//! [`Warning::render`](framereg::core::Warning::render) writes the words; this
//! file only supplies the names ([`FileNames`]).

use framereg::core::warning_text::PairNamer;
use framereg::core::{Frame, LengthUnit};

use super::csv_input::{PAIR_COLUMNS, PairsFile};

/// The columns of a frame's coordinates, e.g. `src_x,src_y,src_z`.
pub fn frame_columns(frame: Frame) -> String {
    let columns = match frame {
        Frame::Source => &PAIR_COLUMNS[..3],
        Frame::Target => &PAIR_COLUMNS[3..],
    };
    columns.join(",")
}

/// A pair file's names for a warning's pairs, frames and lengths: what the
/// core's [`Warning::render`](framereg::core::Warning::render) needs to speak
/// in the file's terms ("pair 4 \"seat_3\" (line 7)", "columns
/// src_x,src_y,src_z", "mm").
#[derive(Debug, Clone, Copy)]
pub struct FileNames<'a> {
    /// The pairs as read.
    pub input: &'a PairsFile,
    /// The unit of the lengths (the `--unit` flag or the file's `# unit:`).
    pub unit: Option<LengthUnit>,
}

impl PairNamer for FileNames<'_> {
    fn pair(&self, index: usize) -> String {
        self.input.describe_pair(index)
    }

    fn frame_columns(&self, frame: Frame) -> Option<String> {
        Some(frame_columns(frame))
    }

    fn unit(&self) -> Option<LengthUnit> {
        self.unit
    }
}
