//! Issue 17: the auto traits of every public type of `framereg_estimators`, checked at
//! compile time. A type that stops being `Send`, `Sync`, `Unpin` or unwind-safe
//! (a `Cell`, an `Rc`, a raw pointer, a `&mut` inside) fails to compile here, and
//! whoever changed it decides whether that was meant. A new public type belongs
//! in this list.

use std::panic::{RefUnwindSafe, UnwindSafe};

/// Compiles only for types with every auto trait the workspace promises.
fn assert_auto_traits<T: Send + Sync + Unpin + UnwindSafe + RefUnwindSafe>() {}

/// The methods that hold a solver or an estimator as a trait object
/// (`Arc<dyn WeightedSolver>`, `Arc<dyn MinimalSolver>`, `Box<dyn Estimator>`):
/// `Send + Sync + Unpin`, which is what sharing them between threads needs, but
/// not unwind-safe, because the traits do not require it of their
/// implementations. Catching a panic across one of them needs
/// `AssertUnwindSafe`.
fn assert_thread_safe<T: Send + Sync + Unpin>() {}

#[test]
fn the_methods_holding_trait_objects_are_send_sync_and_unpin() {
    assert_thread_safe::<framereg_estimators::robust::gnc::Gnc>();
    assert_thread_safe::<framereg_estimators::robust::irls::Irls>();
    assert_thread_safe::<framereg_estimators::robust::ransac::Ransac>();
    assert_thread_safe::<framereg_estimators::robust::clique::Clique>();
    assert_thread_safe::<framereg_estimators::solver::EstimatorSolver>();
}

#[test]
fn every_public_type_is_send_sync_unpin_and_unwind_safe() {
    assert_auto_traits::<framereg_estimators::horn::Horn>();
    assert_auto_traits::<framereg_estimators::kabsch::Kabsch>();
    assert_auto_traits::<framereg_estimators::kabsch::RigidFit>();
    assert_auto_traits::<framereg_estimators::parallel::CrossMoments>();
    assert_auto_traits::<framereg_estimators::parallel::Parallelism>();
    assert_auto_traits::<framereg_estimators::registry::EstimatorDetails>();
    assert_auto_traits::<framereg_estimators::robust::gnc::GncParams>();
    assert_auto_traits::<framereg_estimators::robust::gnc::Surrogate>();
    assert_auto_traits::<framereg_estimators::robust::irls::IrlsParams>();
    assert_auto_traits::<framereg_estimators::robust::irls::Scale>();
    assert_auto_traits::<framereg_estimators::robust::kernels::Kernel>();
    assert_auto_traits::<framereg_estimators::robust::clique::CliqueParams>();
    assert_auto_traits::<framereg_estimators::robust::prune::Prune>();
    assert_auto_traits::<framereg_estimators::robust::prune::NoiseBound>();
    assert_auto_traits::<framereg_estimators::robust::prune::CliquePruning>();
    assert_auto_traits::<framereg_estimators::robust::prune::Pruned>();
    assert_auto_traits::<framereg_estimators::robust::consistency_graph::PairBounds<'static>>();
    assert_auto_traits::<framereg_estimators::robust::consistency_graph::Representation>();
    assert_auto_traits::<framereg_estimators::robust::consistency_graph::ConsistencyGraph>();
    assert_auto_traits::<framereg_estimators::robust::consistency_graph::Neighbours<'static>>();
    assert_auto_traits::<framereg_estimators::robust::max_clique::CliqueResult>();
    assert_auto_traits::<framereg_estimators::robust::scale::DataScale>();
    #[cfg(feature = "convex")]
    assert_auto_traits::<framereg_estimators::robust::l1::L1>();
    #[cfg(feature = "convex")]
    assert_auto_traits::<framereg_estimators::robust::minimax::Minimax>();
    assert_auto_traits::<framereg_estimators::robust::ransac::MinimalMethod>();
    assert_auto_traits::<framereg_estimators::robust::ransac::RansacParams>();
    assert_auto_traits::<framereg_estimators::robust::sampler::SplitMix64>();
    assert_auto_traits::<framereg_estimators::robust::sampler::Xoshiro256StarStar>();
    assert_auto_traits::<framereg_estimators::robust::scoring::MsacScore>();
    #[cfg(feature = "convex")]
    assert_auto_traits::<framereg_estimators::robust::socp::SocpParams>();
    assert_auto_traits::<framereg_estimators::rotation::RotationFit>();
    assert_auto_traits::<framereg_estimators::rotation::SignedSvd>();
    assert_auto_traits::<framereg_estimators::solver::Hypothesis>();
    assert_auto_traits::<framereg_estimators::solver::PreparedPairs<'static>>();
    assert_auto_traits::<framereg_estimators::three_point::ThreePoint>();
    assert_auto_traits::<framereg_estimators::three_point::TripleChoice>();
    assert_auto_traits::<framereg_estimators::umeyama::SimilarityFit>();
    assert_auto_traits::<framereg_estimators::umeyama::Umeyama>();
}
