//! One error model per way of getting registration points (PAPER.md, "Where the
//! points come from"). Every model is a plain struct of documented parameters
//! with units, built by a checked constructor, and draws from a caller's
//! seeded [`rand::Rng`].
//!
//! | model | parameters | what it returns |
//! |---|---|---|
//! | [`docking::SeatDocking`] | radial clearance, seating bias, engagement length, push along the travel (mm) | the tool's pose relative to the seat |
//! | [`pendant::PendantTranscription`] | display steps (mm, degrees) | the pose as a human copies it off the pendant |
//! | [`stream::PoseStream`] | latency (s), rate (Hz), stale-sample probability | the age of the sample a reader gets |
//! | [`cop::CopPlate`] | plate pose and its placement tolerance (mm, degrees), thickness and its tolerance (mm), press force (N), sensor noise (N, N·mm) | the contact point framereg-acquire's solver finds |
//! | [`mocap::MotionCapture`] | accuracy (mm, degrees) | a measured pose |
//! | [`tracker::LaserTracker`] | point MPE (mm + mm per m of range), orientation MPE (degrees) | a measured pose, its error growing with range |
//! | [`spiral::SpiralSearch`] | target radius, spiral pitch, start uncertainty (mm) | where the search stops |

pub mod cop;
pub mod docking;
pub mod mocap;
pub mod pendant;
pub mod spiral;
pub mod stream;
pub mod tracker;
