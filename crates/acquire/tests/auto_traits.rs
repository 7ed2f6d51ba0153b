//! Issue 17: the auto traits of every public type of `framereg_acquire`, checked at
//! compile time. A type that stops being `Send`, `Sync`, `Unpin` or unwind-safe
//! (a `Cell`, an `Rc`, a raw pointer, a `&mut` inside) fails to compile here, and
//! whoever changed it decides whether that was meant. A new public type belongs
//! in this list.

use std::panic::{RefUnwindSafe, UnwindSafe};

/// Compiles only for types with every auto trait the workspace promises.
fn assert_auto_traits<T: Send + Sync + Unpin + UnwindSafe + RefUnwindSafe>() {}

#[test]
fn every_public_type_is_send_sync_unpin_and_unwind_safe() {
    assert_auto_traits::<framereg_acquire::associate::Association>();
    assert_auto_traits::<framereg_acquire::associate::AssociationMethod>();
    assert_auto_traits::<framereg_acquire::associate::AssociationParams>();
    assert_auto_traits::<framereg_acquire::associate::AssociationSummary>();
    assert_auto_traits::<framereg_acquire::associate::DropReason>();
    assert_auto_traits::<framereg_acquire::associate::DroppedSample>();
    assert_auto_traits::<framereg_acquire::associate::Match>();
    assert_auto_traits::<framereg_acquire::associate::TimeMatching>();
    assert_auto_traits::<framereg_acquire::contact::ContactDetection>();
    assert_auto_traits::<framereg_acquire::contact::ContactSegment>();
    assert_auto_traits::<framereg_acquire::contact::CopFit>();
    assert_auto_traits::<framereg_acquire::contact::PointFrame>();
    assert_auto_traits::<framereg_acquire::contact::Rejections>();
    assert_auto_traits::<framereg_acquire::cop::Cop>();
    assert_auto_traits::<framereg_acquire::cop::CopMethod>();
    assert_auto_traits::<framereg_acquire::cop::CopSolver>();
    assert_auto_traits::<framereg_acquire::cop::ForceSense>();
    assert_auto_traits::<framereg_acquire::error::AcquireError>();
    assert_auto_traits::<framereg_acquire::error::ParseError>();
    assert_auto_traits::<framereg_acquire::error::ParseErrorKind>();
    assert_auto_traits::<framereg_acquire::error::Stream>();
    assert_auto_traits::<framereg_acquire::measured::MeasuredPair>();
    assert_auto_traits::<framereg_acquire::mounting::SensorMounting>();
    assert_auto_traits::<framereg_acquire::noise::SensorNoise>();
    assert_auto_traits::<framereg_acquire::plane::ContactPlane>();
    assert_auto_traits::<framereg_acquire::repeated::CovarianceSource>();
    assert_auto_traits::<framereg_acquire::repeated::RejectedReading>();
    assert_auto_traits::<framereg_acquire::repeated::RepeatedPair>();
    assert_auto_traits::<framereg_acquire::repeated::RepeatedReading>();
    assert_auto_traits::<framereg_acquire::repeated::RobustMean>();
    assert_auto_traits::<framereg_acquire::stream::Gap>();
    assert_auto_traits::<framereg_acquire::stream::StreamCheck>();
    assert_auto_traits::<framereg_acquire::stream::StreamReport>();
    assert_auto_traits::<framereg_acquire::stream::StreamWarning>();
    assert_auto_traits::<framereg_acquire::tool_pose::Entry<()>>();
    assert_auto_traits::<framereg_acquire::tool_pose::PairedBy>();
    assert_auto_traits::<framereg_acquire::tool_pose::RobotPoses>();
    assert_auto_traits::<framereg_acquire::tool_pose::ToolPair>();
    assert_auto_traits::<framereg_acquire::tool_pose::ToolPairs>();
    assert_auto_traits::<framereg_acquire::tool_pose::WorldPoints>();
    assert_auto_traits::<framereg_acquire::trajectory::Trajectory>();
    assert_auto_traits::<framereg_acquire::trajectory::TrajectoryFormat>();
    assert_auto_traits::<framereg_acquire::wrench::Wrench>();
    assert_auto_traits::<framereg_acquire::wrench::WrenchSample>();
}
