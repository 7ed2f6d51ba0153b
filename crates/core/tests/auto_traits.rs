//! Issue 17: the auto traits of every public type of `framereg_core`, checked at
//! compile time. A type that stops being `Send`, `Sync`, `Unpin` or unwind-safe
//! (a `Cell`, an `Rc`, a raw pointer, a `&mut` inside) fails to compile here, and
//! whoever changed it decides whether that was meant. A new public type belongs
//! in this list.

use std::panic::{RefUnwindSafe, UnwindSafe};

/// Compiles only for types with every auto trait the workspace promises.
fn assert_auto_traits<T: Send + Sync + Unpin + UnwindSafe + RefUnwindSafe>() {}

#[test]
fn every_public_type_is_send_sync_unpin_and_unwind_safe() {
    assert_auto_traits::<framereg_core::consistency::CulpritSearch>();
    assert_auto_traits::<framereg_core::consistency::DistanceDisagreement>();
    assert_auto_traits::<framereg_core::consistency::RigidConsistency>();
    assert_auto_traits::<framereg_core::diagnostics::Diagnostics>();
    assert_auto_traits::<framereg_core::diagnostics::PrefitPolicy>();
    assert_auto_traits::<framereg_core::diagnostics::ScaleModel>();
    assert_auto_traits::<framereg_core::diagnostics::Warning>();
    assert_auto_traits::<framereg_core::error::AlsoFar>();
    assert_auto_traits::<framereg_core::error::Degeneracy>();
    assert_auto_traits::<framereg_core::error::Field>();
    assert_auto_traits::<framereg_core::error::Frame>();
    assert_auto_traits::<framereg_core::error::RegistrationError>();
    assert_auto_traits::<framereg_core::far_points::FarPoints>();
    assert_auto_traits::<framereg_core::fit::Fit>();
    assert_auto_traits::<framereg_core::fit::IterationReport>();
    assert_auto_traits::<framereg_core::fit::MethodReport>();
    assert_auto_traits::<framereg_core::fit::Termination>();
    assert_auto_traits::<framereg_core::geometry::PointSetGeometry>();
    assert_auto_traits::<framereg_core::method_info::MethodInfo<()>>();
    assert_auto_traits::<framereg_core::method_info::ParamDeclaration>();
    assert_auto_traits::<framereg_core::method_info::ParamKind>();
    assert_auto_traits::<framereg_core::method_info::ParamSpec>();
    assert_auto_traits::<framereg_core::moments::PairMoments>();
    assert_auto_traits::<framereg_core::pair::PointPair>();
    assert_auto_traits::<framereg_core::pose::PoseConvention>();
    assert_auto_traits::<framereg_core::pose::PoseError>();
    assert_auto_traits::<framereg_core::pose::Pose>();
    assert_auto_traits::<framereg_core::problem::Problem<'static>>();
    assert_auto_traits::<framereg_core::reflection::ReflectionCause>();
    assert_auto_traits::<framereg_core::reflection::ReflectionReport>();
    assert_auto_traits::<framereg_core::registration::Registration>();
    assert_auto_traits::<framereg_core::registration_file::RegistrationFile>();
    assert_auto_traits::<framereg_core::registration_file::RegistrationFileError>();
    assert_auto_traits::<framereg_core::registration_file::RigidTransform>();
    assert_auto_traits::<framereg_core::triangle::TriangleGeometry>();
}
