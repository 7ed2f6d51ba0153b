//! Issue 17: the auto traits of every public type of `framereg_sim`, checked at
//! compile time. A type that stops being `Send`, `Sync`, `Unpin` or unwind-safe
//! (a `Cell`, an `Rc`, a raw pointer, a `&mut` inside) fails to compile here, and
//! whoever changed it decides whether that was meant. A new public type belongs
//! in this list.

use std::panic::{RefUnwindSafe, UnwindSafe};

/// Compiles only for types with every auto trait the workspace promises.
fn assert_auto_traits<T: Send + Sync + Unpin + UnwindSafe + RefUnwindSafe>() {}

#[test]
fn every_public_type_is_send_sync_unpin_and_unwind_safe() {
    assert_auto_traits::<framereg_sim::acquisition::cop::BuiltPlate>();
    assert_auto_traits::<framereg_sim::acquisition::cop::CopPlate>();
    assert_auto_traits::<framereg_sim::acquisition::cop::CopPress>();
    assert_auto_traits::<framereg_sim::acquisition::docking::SeatDocking>();
    assert_auto_traits::<framereg_sim::acquisition::mocap::MotionCapture>();
    assert_auto_traits::<framereg_sim::acquisition::pendant::PendantTranscription>();
    assert_auto_traits::<framereg_sim::acquisition::spiral::SpiralSearch>();
    assert_auto_traits::<framereg_sim::acquisition::stream::PoseStream>();
    assert_auto_traits::<framereg_sim::acquisition::tracker::LaserTracker>();
    assert_auto_traits::<framereg_sim::arm::DhJoint>();
    assert_auto_traits::<framereg_sim::arm::SerialArm>();
    assert_auto_traits::<framereg_sim::cell::Guided>();
    assert_auto_traits::<framereg_sim::cell::SimulatedRobot>();
    assert_auto_traits::<framereg_sim::error::SimError>();
    assert_auto_traits::<framereg_sim::evaluate::CaseSummary>();
    assert_auto_traits::<framereg_sim::evaluate::SiteError>();
    assert_auto_traits::<framereg_sim::ik::IkSolver>();
    assert_auto_traits::<framereg_sim::layout::CellLayout>();
    assert_auto_traits::<framereg_sim::layout::RobotPlacement>();
    assert_auto_traits::<framereg_sim::layout::SeatCase>();
    assert_auto_traits::<framereg_sim::layout::SiteRegion>();
    assert_auto_traits::<framereg_sim::paper::PaperCell>();
    assert_auto_traits::<framereg_sim::scenario::LabelledPair>();
    assert_auto_traits::<framereg_sim::scenario::RegistrationCase>();
    assert_auto_traits::<framereg_sim::scenario::RobotRecord>();
    assert_auto_traits::<framereg_sim::scenario::Scenario>();
    assert_auto_traits::<framereg_sim::scenario::SiteRecord>();
    assert_auto_traits::<framereg_sim::scenario::VerificationRecord>();
    assert_auto_traits::<framereg_sim::scenarios::ScenarioInfo>();
    assert_auto_traits::<framereg_sim::true_robot::ErrorBudget>();
    assert_auto_traits::<framereg_sim::true_robot::ErrorScales>();
    assert_auto_traits::<framereg_sim::true_robot::TrueRobot>();
}
