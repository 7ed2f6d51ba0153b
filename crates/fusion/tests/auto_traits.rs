//! Issue 17: the auto traits of every public type of `framereg_fusion`, checked at
//! compile time. A type that stops being `Send`, `Sync`, `Unpin` or unwind-safe
//! (a `Cell`, an `Rc`, a raw pointer, a `&mut` inside) fails to compile here, and
//! whoever changed it decides whether that was meant. A new public type belongs
//! in this list.

use std::panic::{RefUnwindSafe, UnwindSafe};

/// Compiles only for types with every auto trait the workspace promises.
fn assert_auto_traits<T: Send + Sync + Unpin + UnwindSafe + RefUnwindSafe>() {}

#[test]
fn every_public_type_is_send_sync_unpin_and_unwind_safe() {
    assert_auto_traits::<framereg_fusion::average::BiInvariant>();
    assert_auto_traits::<framereg_fusion::average::Chordal>();
    assert_auto_traits::<framereg_fusion::average::ChordalFit>();
    assert_auto_traits::<framereg_fusion::average::CovarianceFusion>();
    assert_auto_traits::<framereg_fusion::average::AffineMap>();
    assert_auto_traits::<framereg_fusion::average::ElementWise>();
    assert_auto_traits::<framereg_fusion::average::ElementWiseReport>();
    assert_auto_traits::<framereg_fusion::average::Karcher>();
    assert_auto_traits::<framereg_fusion::average::Markley>();
    assert_auto_traits::<framereg_fusion::average::GeodesicMedian>();
    assert_auto_traits::<framereg_fusion::average::AveragerDetails>();
    assert_auto_traits::<framereg_fusion::average::Average>();
    assert_auto_traits::<framereg_fusion::average::Convergence>();
    assert_auto_traits::<framereg_fusion::average::Sample>();
    assert_auto_traits::<framereg_fusion::average::Spread>();
    assert_auto_traits::<framereg_fusion::average::Workspace>();
    assert_auto_traits::<framereg_fusion::average::WorkspaceMean>();
    assert_auto_traits::<framereg_fusion::error::FusionError>();
    assert_auto_traits::<framereg_fusion::field::ErrorFieldModel<()>>();
    assert_auto_traits::<framereg_fusion::field::gp::GaussianProcess>();
    assert_auto_traits::<framereg_fusion::field::gp::GpConfig>();
    assert_auto_traits::<framereg_fusion::field::gp::GpHyperparameters>();
    assert_auto_traits::<framereg_fusion::field::gp::HyperparameterSearch>();
    assert_auto_traits::<framereg_fusion::field::gp::Hyperparameters>();
    assert_auto_traits::<framereg_fusion::field::gp::Objective>();
    assert_auto_traits::<framereg_fusion::field::KernelKind>();
    assert_auto_traits::<framereg_fusion::field::Polyharmonic>();
    assert_auto_traits::<framereg_fusion::field::rbf::RbfConfig>();
    assert_auto_traits::<framereg_fusion::field::rbf::Smoothing>();
    assert_auto_traits::<framereg_fusion::field::rbf::SmoothingSelection>();
    assert_auto_traits::<framereg_fusion::field::rbf::ThinPlateSpline>();
    assert_auto_traits::<framereg_fusion::local::blend::Anchor>();
    assert_auto_traits::<framereg_fusion::local::blend::AnchoredMaps>();
    assert_auto_traits::<framereg_fusion::local::blend::QueryMode>();
    assert_auto_traits::<framereg_fusion::local::Bandwidth>();
    assert_auto_traits::<framereg_fusion::local::LocalConfig>();
    assert_auto_traits::<framereg_fusion::local::LocalRegistrations>();
    assert_auto_traits::<framereg_fusion::local::ZoneCount>();
    assert_auto_traits::<framereg_fusion::local::seats::Seat>();
    assert_auto_traits::<framereg_fusion::local::seats::SeatAnchor>();
    assert_auto_traits::<framereg_fusion::local::seats::SeatConfig>();
    assert_auto_traits::<framereg_fusion::local::seats::SeatCorrections>();
    assert_auto_traits::<framereg_fusion::local::seats::SeatError>();
    assert_auto_traits::<framereg_fusion::local::select::Selection>();
    assert_auto_traits::<framereg_fusion::local::select::ZoneScore>();
    assert_auto_traits::<framereg_fusion::local::SmallZones>();
    assert_auto_traits::<framereg_fusion::local::Zone>();
    assert_auto_traits::<framereg_fusion::model::FusionModel>();
    assert_auto_traits::<framereg_fusion::projection::Projection>();
    assert_auto_traits::<framereg_fusion::warning::Warning>();
}
