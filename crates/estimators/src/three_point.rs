//! [`ThreePoint`]: the exact 3-point method of Marvel & Van Wyk (NIST), the method
//! the paper is about.
//!
//! # The method
//! In each frame separately, an intermediate frame `O` is built on the three points
//! `p1, p2, p3` (numbering as in the paper):
//!
//! | Eq. | line | what it does |
//! |---|---|---|
//! | 1 | `v1 = p2 − p1` | the first edge |
//! | 2 | `v2 = p3 − p1` | the second edge |
//! | 3 | `x = v1 / ‖v1‖` | O's x axis points from p1 to p2 |
//! | 4 | `y = (x × v2) / ‖x × v2‖` | O's y axis is the triangle's normal |
//! | 5 | `z = x × y` | completes a right-handed frame (in the plane, away from p3) |
//! | 6 | `R_O = [x y z]` | the axes as columns |
//! | 7 | `H_O = [[R_O, p1], [0 0 0 1]]` | O seen from the frame the points are in |
//! | 8 | `H(N←O)`: Eqs 1–7 on the world (target) points | `target_from_intermediate` |
//! | 9 | `H(R←O)`: Eqs 1–7 on the robot (source) points | `source_from_intermediate` |
//! | 10 | `H(R←O)⁻¹ = [[R_Oᵀ, −R_Oᵀ p1], [0 0 0 1]]` | `intermediate_from_source` |
//! | 11 | `H(N←R) = H(N←O) · H(R←O)⁻¹` | `target_from_source` |
//!
//! Poses are then mapped with the paper's Eqs 12–13
//! ([`Mapping`](framereg_core::Mapping)). The frame `O` is *not* the user frame a
//! teach pendant builds on the same three points (O's y axis is the pendant's z
//! axis); the result of Eq. 11 does not depend on that choice, see
//! [`userframe`](crate::userframe).
//!
//! # What it trusts
//! The construction is a minimal solver, not a least-squares fit, and it treats
//! the three points unequally:
//!
//! - p1 is trusted completely: the result maps the source p1 exactly onto the
//!   target p1, so an error in either measurement of p1 shows undiminished there
//!   (and tilts the axes through Eqs 1–2);
//! - p2 gives only the direction p1→p2: an error δ across that direction tilts the
//!   x axis by about δ/‖p2 − p1‖, one along it changes nothing;
//! - p3 gives only the plane: an error δ out of the plane rolls the frame about x
//!   by about δ/dist(p3, line p1p2), and moving p3 *within* the plane, on the same
//!   side of the line, changes nothing at all.
//!
//! So the residual at p1 is zero, the one at p2 lies along the line p1p2 and the
//! one at p3 lies in the triangle's plane.
//!
//! # More than three pairs
//! [`ThreePoint`] uses three of the pairs, chosen by [`TripleChoice`]: the first
//! three (the paper's method, the default) or the best-conditioned triple. The
//! residuals are still taken over *all* pairs, so the others verify the fit, and
//! the triangle used (its pair indices, and its shape in the source frame) is
//! reported in [`Registration::triangle`](framereg_core::Registration::triangle)
//! (the fit's [`MethodReport::ThreePoint`]).
//! When that triangle is nearly collinear although the whole set is not, a
//! `NearlyCollinear` warning names the frame. Weights only
//! decide which pairs count: a pair of weight 0 is never used; the three used are
//! fitted exactly whatever their weights.
//!
//! # Reflections
//! Three points always lie in a plane, and the mirror image of a planar triangle
//! through its own plane is the same triangle: a reflection (a left-handed frame, a
//! flipped axis) can *not* be detected from three points. The construction always
//! returns a proper rotation. With more than three pairs the estimator also checks
//! whether the best orthogonal fit of all pairs is a reflection
//! ([`ReflectionReport::check`]) and reports it as a warning.
//!
//! # Cost
//! [`three_point_transform`] is the allocation-free kernel: about 400 instructions
//! with five square roots (two per frame, one for the quaternion), about 1/8 of a
//! plain nalgebra Kabsch on 32 pairs (`minimal` and `kabsch-vs-plain-nalgebra` in
//! `benches/estimators.rs`; the runs are in `BENCHMARKS.md`).
//! [`ThreePoint::estimate`] costs about ten times as much on three pairs, because
//! it also validates the input, runs the pre-fit diagnostics on the whole set (two
//! 3×3 eigenvalue problems and the rigid-consistency check), computes a residual
//! per pair, and with more than three pairs an SVD for the reflection check.

use framereg_core::scaling::fit_in_scaled_coordinates;
use serde::{Deserialize, Serialize};

use framereg_core::diagnostics::Warning;
use framereg_core::error::{Degeneracy, Field, Frame};
use framereg_core::geometry::{COINCIDENT_RATIO, COLLINEAR_RATIO, NEARLY_COLLINEAR_RATIO};
use framereg_core::{
    Estimator, Fit, Isometry3, Matrix3, MethodReport, PairMoments, Point3, Problem,
    ReflectionReport, RegistrationError, Translation3, TriangleGeometry, Vector3,
};

/// Up to this many usable pairs, [`TripleChoice::BestConditioned`] scores every
/// triple (O(n³)); above it, it uses the O(n) farthest-point heuristic.
pub const EXHAUSTIVE_TRIPLE_LIMIT: usize = 32;

/// Which three pairs [`ThreePoint`] builds its frames on when it is given more.
///
/// The registry spells the choices `first` and `best` (parameter `triple`).
///
/// # Conditioning
/// The method's axes hang on two lever arms: the x axis on ‖p2 − p1‖ and the roll
/// about it on the distance of p3 from the line p1p2 (an error δ at a point tilts the
/// frame by about δ over its lever arm). The *lever arm* of an ordered triple is the
/// shorter of the two ([`triple_lever_arm`]); `BestConditioned` picks the triple and
/// the order that maximise the smaller lever arm of the two frames. A triple of
/// lever arm `L` determines the rotation to about `δ / L` for point errors δ. The
/// score is a length, so the choice does not depend on the unit.
///
/// Among the three orders of a triangle only the choice of the base p1p2 matters
/// for the score; of the base's two ends, p1 is the one nearer to p3 (so in the
/// paper's right triangle p1 is the right-angle corner), ties going to the
/// smaller index.
///
/// ```
/// use framereg_estimators::TripleChoice;
/// assert_eq!("best".parse::<TripleChoice>()?, TripleChoice::BestConditioned);
/// assert_eq!(TripleChoice::default(), TripleChoice::First);
/// assert_eq!(TripleChoice::BestConditioned.to_string(), "best");
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TripleChoice {
    /// The first three pairs with a non-zero weight, in input order: the paper's
    /// method, where p1, p2 and p3 are the points as the user numbered them.
    #[default]
    #[serde(rename = "first")]
    First,
    /// The triple (and its order) with the largest lever arm. Every triple is
    /// scored up to [`EXHAUSTIVE_TRIPLE_LIMIT`] usable pairs; above that a
    /// farthest-point heuristic picks it in O(n): the pair farthest from the
    /// centroid, the pair farthest from that one, and the pair farthest from the
    /// line through both (distances summed over the two frames), then ordered as
    /// above.
    #[serde(rename = "best", alias = "best-conditioned")]
    BestConditioned,
}

impl TripleChoice {
    /// The registry's name for the choice: `first` or `best`.
    pub const fn name(self) -> &'static str {
        match self {
            TripleChoice::First => "first",
            TripleChoice::BestConditioned => "best",
        }
    }

    /// The indices `[p1, p2, p3]` of the pairs this choice uses in `problem`, or
    /// `None` when fewer than three pairs have a non-zero weight.
    ///
    /// ```
    /// use framereg_core::{PointPair, Problem};
    /// use framereg_estimators::TripleChoice;
    /// // A nearly collinear start, then a well-spread corner.
    /// let points = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [50.0, 1.0, 0.0], [0.0, 100.0, 0.0]];
    /// let pairs: Vec<PointPair> = points.iter().map(|&p| PointPair::from_arrays(p, p)).collect();
    /// let problem = Problem::new(&pairs);
    /// assert_eq!(TripleChoice::First.select(&problem), Some([0, 1, 2]));
    /// assert_eq!(TripleChoice::BestConditioned.select(&problem), Some([0, 1, 3]));
    /// ```
    pub fn select(self, problem: &Problem<'_>) -> Option<[usize; 3]> {
        if self == TripleChoice::First {
            // The paper's choice needs no list of the usable pairs (the Monte
            // Carlo calls this once per trial).
            return first_usable_triple(problem).0;
        }
        let usable: Vec<usize> = (0..problem.len())
            .filter(|&i| problem.weight(i) > 0.0)
            .collect();
        if usable.len() < 3 {
            return None;
        }
        Some(if usable.len() <= EXHAUSTIVE_TRIPLE_LIMIT {
            best_triple_exhaustive(problem, &usable)
        } else {
            farthest_point_triple(problem, &usable)
        })
    }
}

/// The first three pairs of positive weight (`None` when there are fewer) and
/// how many pairs have a positive weight, in one pass and without allocating.
fn first_usable_triple(problem: &Problem<'_>) -> (Option<[usize; 3]>, usize) {
    let Some(weights) = problem.weights() else {
        let n = problem.len();
        return ((n >= 3).then_some([0, 1, 2]), n);
    };
    let mut first = [0; 3];
    let mut usable = 0;
    for (index, &weight) in weights.iter().enumerate() {
        if weight > 0.0 {
            if usable < 3 {
                first[usable] = index;
            }
            usable += 1;
        }
    }
    ((usable >= 3).then_some(first), usable)
}

impl std::fmt::Display for TripleChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

impl std::str::FromStr for TripleChoice {
    type Err = RegistrationError;

    /// Parses `first` or `best` (also `best-conditioned`), ignoring ASCII case.
    ///
    /// # Errors
    /// [`RegistrationError::InvalidParameter`] for `triple` naming the choices.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        if s.eq_ignore_ascii_case("first") {
            Ok(TripleChoice::First)
        } else if s.eq_ignore_ascii_case("best") || s.eq_ignore_ascii_case("best-conditioned") {
            Ok(TripleChoice::BestConditioned)
        } else {
            Err(RegistrationError::invalid_parameter(
                "triple",
                format!("expected `first` or `best`, got `{s}`"),
            ))
        }
    }
}

/// The paper's exact 3-point registration (see the [module docs](self)).
///
/// ```
/// use framereg_core::metrics::{rotation_error, translation_error};
/// use framereg_core::{Estimator, Isometry3, PointPair, Problem, Vector3};
/// use framereg_estimators::{ThreePoint, TripleChoice};
/// // Seats at known world positions, and where the robot found them.
/// let world_from_robot =
///     Isometry3::new(Vector3::new(600.0, -400.0, 0.0), Vector3::z() * 45f64.to_radians());
/// let seats_in_world = [[0.0, 0.0, 0.0], [150.0, 0.0, 0.0], [0.0, 150.0, 0.0]];
/// let pairs: Vec<PointPair> = seats_in_world
///     .iter()
///     .map(|&seat| {
///         let seat_in_world = seat.into();
///         PointPair::new(world_from_robot.inverse() * seat_in_world, seat_in_world)
///     })
///     .collect();
///
/// let registration = ThreePoint::new().estimate(&Problem::new(&pairs))?;
/// assert!(registration.rms() < 1e-12);
/// let found = registration.target_from_source;
/// assert!(rotation_error(&found, &world_from_robot) < 1e-15);
/// assert!(translation_error(&found, &world_from_robot) < 1e-12);
///
/// let best = ThreePoint::new().with_triple(TripleChoice::BestConditioned);
/// assert_eq!(best.triple(), TripleChoice::BestConditioned);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ThreePoint {
    triple: TripleChoice,
}

impl ThreePoint {
    /// The registry name, `"three-point"`.
    pub const NAME: &'static str = "three-point";

    /// The paper's method: the first three pairs.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::{ThreePoint, TripleChoice};
    /// let method = ThreePoint::new();
    /// assert_eq!(method.name(), "three-point");
    /// assert_eq!(method.min_pairs(), 3);
    /// assert_eq!(method.triple(), TripleChoice::First);
    /// ```
    pub const fn new() -> Self {
        Self {
            triple: TripleChoice::First,
        }
    }

    /// The same method with another way of choosing the three pairs.
    ///
    /// ```
    /// use framereg_estimators::{ThreePoint, TripleChoice};
    /// let method = ThreePoint::new().with_triple(TripleChoice::BestConditioned);
    /// assert_eq!(method.triple(), TripleChoice::BestConditioned);
    /// ```
    #[must_use]
    pub const fn with_triple(mut self, triple: TripleChoice) -> Self {
        self.triple = triple;
        self
    }

    /// How the three pairs are chosen.
    pub const fn triple(&self) -> TripleChoice {
        self.triple
    }
}

impl Estimator for ThreePoint {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn min_pairs(&self) -> usize {
        3
    }

    fn unit_free(&self) -> bool {
        true
    }

    /// The cheap fit: validates the problem, picks the triple, checks that it is
    /// a proper triangle in both frames and solves Eqs 1–11 on it. With more
    /// than three usable pairs it also reports whether a least-squares fit of
    /// all of them wants a reflection (a mirrored frame). The pre-fit
    /// diagnostics and the residuals over all pairs are `estimate`'s.
    ///
    /// # Errors
    /// Those of [`Problem::validate`], [`RegistrationError::TooFewPairs`] when
    /// fewer than three pairs have positive weight, and
    /// [`RegistrationError::Degenerate`] naming the frame and the triple's pairs
    /// when the chosen triple is coincident or collinear even though the whole set
    /// is not.
    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        fit_in_scaled_coordinates(problem, self.min_pairs(), true, |problem| {
            problem.validate(self.min_pairs())?;
            let pairs = problem.pairs();
            let (first, usable) = first_usable_triple(problem);
            let indices = match self.triple {
                TripleChoice::First => first,
                other => other.select(problem),
            }
            .ok_or(RegistrationError::TooFewPairs {
                required: 3,
                got: usable,
            })?;
            let source = indices.map(|i| pairs[i].source);
            let target = indices.map(|i| pairs[i].target);
            let solution = solve(source, target).map_err(|error| match error {
                RegistrationError::Degenerate {
                    frame, kind, ratio, ..
                } => RegistrationError::Degenerate {
                    frame,
                    kind,
                    ratio,
                    triple: Some(indices),
                },
                other => other,
            })?;

            // Built in place: the builder methods move the whole `Fit` each time,
            // a copy that was a sixth of this fit's instructions.
            let mut fit = Fit::new(solution.target_from_source, 1.0);
            fit.report = MethodReport::ThreePoint(TriangleGeometry::of(indices, source));
            // The whole set may be well spread while the triple is not: say so (once:
            // the rich estimate drops this when the pre-fit checks already warned).
            for (frame, triangle) in [
                (Frame::Source, &solution.source),
                (Frame::Target, &solution.target),
            ] {
                if triangle.may_be_nearly_collinear() {
                    let ratio = triangle.collinearity_ratio();
                    if ratio < NEARLY_COLLINEAR_RATIO {
                        fit.warnings.push(Warning::NearlyCollinear { frame, ratio });
                    }
                }
            }
            // The pairs beyond the triple only verify it; a least-squares fit of all
            // of them that wants a reflection points at a mirrored frame.
            if usable > 3 {
                let moments = PairMoments::accumulate(pairs, problem.weights());
                fit = fit
                    .with_reflection(ReflectionReport::check(&moments.cross_covariance()))
                    .with_moments(moments);
            }
            Ok(fit)
        })
    }
}

/// The paper's 3-point solve on one triple: `target_from_source = H(N←R)` from
/// three source points (the robot's p1, p2, p3) and the same three points in the
/// target frame (the world's), Eqs 1–11 of the [module docs](self).
///
/// This is the allocation-free kernel [`ThreePoint`] uses (and what a consensus
/// method would call per sample); it maps `source[k]` to `target[k]` exactly for
/// `k = 0`, along the ray p1→p2 for `k = 1` and into the plane for `k = 2`.
///
/// # Errors
/// - [`RegistrationError::NonFinite`] naming the point (`index` 0–2) when a
///   coordinate is NaN or infinite;
/// - [`RegistrationError::Degenerate`] naming the frame (source first) when its
///   triangle is coincident or collinear. The test is the one
///   [`Diagnostics::prefit`](framereg_core::Diagnostics::prefit) applies to a whole
///   point set, here on the three points: σ₂/σ₁ of the centred triangle below
///   [`COLLINEAR_RATIO`], or its RMS spread below [`COINCIDENT_RATIO`] of its
///   distance from the origin;
/// - [`RegistrationError::OutOfRange`] naming the frame when its edges lie
///   outside [`SUPPORTED_SPREAD`](framereg_core::scaling::SUPPORTED_SPREAD)
///   (about 1e-154 to 1e154). Inside it the solve is exact at any size: the
///   edges are scaled by a power of two first.
///
/// ```
/// use framereg_core::{Isometry3, Point3, Vector3};
/// use framereg_estimators::three_point::three_point_transform;
/// let world_from_robot = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
/// let robot = [Point3::origin(), Point3::new(300.0, 0.0, 0.0), Point3::new(0.0, 300.0, 0.0)];
/// let world = robot.map(|p| world_from_robot * p);
/// let estimate = three_point_transform(robot, world)?;
/// assert!((estimate.to_homogeneous() - world_from_robot.to_homogeneous()).norm() < 1e-12);
///
/// let collinear = [Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0)];
/// assert!(three_point_transform(collinear, world).is_err());
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
pub fn three_point_transform(
    source: [Point3; 3],
    target: [Point3; 3],
) -> Result<Isometry3, RegistrationError> {
    solve(source, target).map(|solution| solution.target_from_source)
}

/// `H_O` of Eq. 7: the paper's intermediate frame O on three points, as seen from
/// the frame the points are in (`frame_from_intermediate`), or `None` when the
/// triangle is degenerate or not finite (see [`three_point_transform`]).
///
/// ```
/// use framereg_core::{Point3, Vector3};
/// use framereg_estimators::three_point::intermediate_frame;
/// let points = [Point3::new(10.0, 0.0, 0.0), Point3::new(160.0, 0.0, 0.0), Point3::new(10.0, 150.0, 0.0)];
/// let frame_from_intermediate = intermediate_frame(points).unwrap();
/// // x toward p2, y along the triangle's normal, z = x × y (here −Y).
/// let axes = frame_from_intermediate.rotation.to_rotation_matrix();
/// assert!((axes.matrix().column(1) - Vector3::z()).norm() < 1e-15);
/// assert!((axes.matrix().column(2) + Vector3::y()).norm() < 1e-15);
/// assert_eq!(frame_from_intermediate.translation.vector, Vector3::new(10.0, 0.0, 0.0));
/// ```
pub fn intermediate_frame(points: [Point3; 3]) -> Option<Isometry3> {
    let triangle = Triangle::checked(&points, Frame::Source).ok()?;
    // Eq. 7: H_O = [[R_O, p1], [0 0 0 1]].
    let origin = points[0].coords;
    Some(isometry_from_parts(&triangle.intermediate_axes(), &origin))
}

/// The lever arm of the ordered triple `[p1, p2, p3]`: the smaller of ‖p2 − p1‖
/// and the distance of p3 from the line p1p2 (the caller's unit; 0 when degenerate).
/// The rotation of the 3-point method is determined to about δ / lever arm for
/// point errors δ; [`TripleChoice::BestConditioned`] maximises it. In the reported
/// [`TriangleGeometry`] it is `min(side_lengths[0], p3_distance_from_line)`.
///
/// ```
/// use framereg_core::Point3;
/// use framereg_estimators::three_point::triple_lever_arm;
/// let right = [Point3::origin(), Point3::new(150.0, 0.0, 0.0), Point3::new(0.0, 150.0, 0.0)];
/// assert_eq!(triple_lever_arm(&right), 150.0);
/// let flat = [Point3::origin(), Point3::new(150.0, 0.0, 0.0), Point3::new(75.0, 2.0, 0.0)];
/// assert_eq!(triple_lever_arm(&flat), 2.0);
/// ```
pub fn triple_lever_arm(points: &[Point3; 3]) -> f64 {
    let [p1, p2, p3] = points;
    let base = (p2 - p1).norm();
    if base <= 0.0 || !base.is_finite() {
        return 0.0;
    }
    let height = (p2 - p1).cross(&(p3 - p1)).norm() / base;
    base.min(height)
}

/// What [`solve`] hands back: the transform and, for the warnings, each frame's
/// triangle.
struct Solution {
    target_from_source: Isometry3,
    source: Triangle,
    target: Triangle,
}

#[inline(always)]
fn solve(source: [Point3; 3], target: [Point3; 3]) -> Result<Solution, RegistrationError> {
    // Eq. 9: H(R←O) from the robot (source) points.
    let source_triangle = Triangle::checked(&source, Frame::Source)?;
    // Eq. 8: H(N←O) from the world (target) points.
    let target_triangle = Triangle::checked(&target, Frame::Target)?;
    let (source_axes, target_axes) = (
        source_triangle.intermediate_axes(),
        target_triangle.intermediate_axes(),
    );
    // Eq. 10: H(R←O)⁻¹ = [[R_Oᵀ, −R_Oᵀ p1], [0, 1]]; Eq. 11: H(N←R) = H(N←O) · H(R←O)⁻¹,
    // whose rotation block is R_N R_Rᵀ and translation p1_N − R_N R_Rᵀ p1_R.
    let rotation = product_with_transpose(&target_axes, &source_axes);
    let translation = target[0].coords - rotation * source[0].coords;
    Ok(Solution {
        target_from_source: isometry_from_parts(&rotation, &translation),
        source: source_triangle,
        target: target_triangle,
    })
}

/// `a bᵀ` for 3×3 matrices, written out: nalgebra's general product is not
/// inlined here, and its operands and result pass through memory
/// (`three_point_transform` took about 15 % longer with it).
#[inline(always)]
fn product_with_transpose(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    Matrix3::from_fn(|row, column| {
        a[(row, 0)] * b[(column, 0)] + a[(row, 1)] * b[(column, 1)] + a[(row, 2)] * b[(column, 2)]
    })
}

/// A triangle p1 p2 p3 that passed the degeneracy test: its edges (Eqs 1–2) and
/// normal, and the two figures of its centred scatter. Shared by the paper's frame
/// O and the pendant's user frame ([`userframe`](crate::userframe)).
///
/// The test is the one [`PointSetGeometry`](framereg_core::PointSetGeometry) applies
/// to a whole point set, in closed form for three points: the centred scatter of a
/// triangle has trace `T = (‖v1‖² + ‖v2‖² + ‖v3‖²)/3` and, in its plane, eigenvalue
/// product `P = λ₁λ₂ = ‖v1 × v2‖²/3` (four thirds of the squared area), so its RMS
/// spread is `√(T/3)` and `σ₂/σ₁ = √(λ₂/λ₁) = √P/λ₁` with `λ₁ = (T + √(T² − 4P))/2`:
/// no eigen-solver needed.
pub(crate) struct Triangle {
    /// `v1 = p2 − p1` (Eq. 1).
    pub(crate) v1: Vector3,
    /// `v1 × v2` with `v2 = p3 − p1` (Eq. 2): twice the area, along the normal on
    /// the side from which p1 → p2 → p3 runs counter-clockwise.
    pub(crate) normal: Vector3,
    /// `T`, the trace of the centred scatter.
    trace: f64,
    /// `P = λ₁λ₂`, the product of its non-zero eigenvalues.
    product: f64,
}

impl Triangle {
    /// The triangle of `points` in `frame`, or the error naming the frame.
    #[inline(always)]
    pub(crate) fn checked(points: &[Point3; 3], frame: Frame) -> Result<Self, RegistrationError> {
        // `c · 0` is 0 for every finite `c` and NaN otherwise: one test for nine values.
        let probe: f64 = points.iter().flat_map(|p| p.iter()).map(|c| c * 0.0).sum();
        if probe != 0.0 {
            let index = points
                .iter()
                .position(|p| !p.iter().all(|c| c.is_finite()))
                .unwrap_or(0);
            let field = match frame {
                Frame::Source => Field::Source,
                Frame::Target => Field::Target,
            };
            return Err(RegistrationError::NonFinite { index, field });
        }
        let [p1, p2, p3] = points;
        // The figures below are fourth powers of the edges (`‖v1 × v2‖²`): edges
        // beyond about 1e±75 would underflow or overflow them, so they are taken
        // on edges scaled by a power of two into a comfortable range
        // ([`comfortable_scale`](framereg_core::scaling::comfortable_scale)); the test is scale-free and so are the axes.
        // Inside that range the scale is exactly 1: nothing changes.
        let scale = framereg_core::scaling::comfortable_scale(&[p2 - p1, p3 - p1]);
        let v1 = (p2 - p1) * scale; // Eq. 1
        let v2 = (p3 - p1) * scale; // Eq. 2
        let v3 = (p3 - p2) * scale;
        let normal = v1.cross(&v2);
        let triangle = Self {
            v1,
            normal,
            trace: (v1.norm_squared() + v2.norm_squared() + v3.norm_squared()) / 3.0,
            product: normal.norm_squared() / 3.0,
        };
        let degenerate = |kind, ratio| RegistrationError::Degenerate {
            frame,
            kind,
            ratio,
            triple: None,
        };

        // Coincident: RMS spread ≤ COINCIDENT_RATIO · distance of the centroid from
        // the origin, compared squared.
        let spread_squared = triangle.trace / 3.0;
        let distance_squared =
            ((p1.coords * scale + p2.coords * scale + p3.coords * scale) / 3.0).norm_squared();
        if spread_squared == 0.0 {
            return Err(degenerate(Degeneracy::Coincident, 0.0));
        }
        if spread_squared <= COINCIDENT_RATIO * COINCIDENT_RATIO * distance_squared {
            let ratio = (spread_squared / distance_squared).sqrt();
            return Err(degenerate(Degeneracy::Coincident, ratio));
        }
        // Outside the supported spreads (framereg_core::scaling::SUPPORTED_SPREAD)
        // the answer is the typed error, as for a whole point set.
        let extent = [p2 - p1, p3 - p1]
            .iter()
            .flat_map(|edge| edge.iter())
            .fold(0.0_f64, |largest, c| largest.max(c.abs()));
        if !framereg_core::scaling::SUPPORTED_SPREAD.contains(&extent) {
            return Err(RegistrationError::OutOfRange { frame, extent });
        }
        // Collinear: σ₂/σ₁ < COLLINEAR_RATIO. As λ₁ ≤ T, σ₂/σ₁ ≥ √P/T, so most
        // triangles pass without the square roots. Sums that overflowed (coordinates
        // beyond 1e150) make the figures infinite or NaN and fail here too.
        let bound = COLLINEAR_RATIO * triangle.trace;
        let clearly_proper = triangle.product >= bound * bound && triangle.product.is_finite();
        if !clearly_proper {
            let ratio = triangle.collinearity_ratio();
            let proper = ratio >= COLLINEAR_RATIO; // false for NaN
            if !proper {
                return Err(degenerate(Degeneracy::Collinear, ratio));
            }
        }
        Ok(triangle)
    }

    /// Whether σ₂/σ₁ may lie below [`NEARLY_COLLINEAR_RATIO`]: false when the
    /// bound σ₂/σ₁ ≥ √P/T (as λ₁ ≤ T) already clears it, compared squared with a
    /// margin of 10⁻⁶ for rounding, so that a well-shaped triangle costs no square
    /// root. When true, [`collinearity_ratio`](Self::collinearity_ratio) decides.
    #[inline(always)]
    pub(crate) fn may_be_nearly_collinear(&self) -> bool {
        let bound = NEARLY_COLLINEAR_RATIO * (1.0 + 1e-6) * self.trace;
        !(self.product >= bound * bound && self.product.is_finite())
    }

    /// σ₂/σ₁ of the centred triangle.
    pub(crate) fn collinearity_ratio(&self) -> f64 {
        let discriminant = (self.trace * self.trace - 4.0 * self.product).max(0.0);
        let largest = 0.5 * (self.trace + discriminant.sqrt());
        self.product.sqrt() / largest
    }

    /// `R_O` of the paper's intermediate frame (Eqs 3–6).
    #[inline(always)]
    fn intermediate_axes(&self) -> Matrix3 {
        let x = self.v1 * self.v1.norm().recip(); // Eq. 3
        // Eq. 4: (x × v2)/‖x × v2‖ = (v1 × v2)/‖v1 × v2‖, as x is a positive multiple
        // of v1; the normal is already at hand from the degeneracy test.
        let y = self.normal * self.normal.norm().recip();
        let z = x.cross(&y); // Eq. 5
        Matrix3::from_columns(&[x, y, z]) // Eq. 6
    }
}

/// An isometry from an orthonormal rotation block and a translation (Shepperd's
/// matrix-to-quaternion conversion, [`framereg_core::quaternion_of_rotation`]; unit to rounding
/// for an orthonormal block).
#[inline(always)]
pub(crate) fn isometry_from_parts(rotation: &Matrix3, translation: &Vector3) -> Isometry3 {
    Isometry3::from_parts(
        Translation3::from(*translation),
        framereg_core::quaternion_of_rotation(rotation),
    )
}

/// Lever arms `min(‖base‖, 2A/‖base‖)` of a triangle's three bases, in the order
/// (a, b | c), (a, c | b), (b, c | a); all 0 when the triangle is degenerate.
fn base_lever_arms(a: &Point3, b: &Point3, c: &Point3) -> [f64; 3] {
    let twice_area = (b - a).cross(&(c - a)).norm();
    [(b - a).norm(), (c - a).norm(), (c - b).norm()].map(|base| {
        if base > 0.0 {
            base.min(twice_area / base)
        } else {
            0.0
        }
    })
}

/// The best base of the triangle of pairs `(i, j, k)` in both frames: its lever arm
/// and the triple ordered `[p1, p2, p3]`.
fn best_order(problem: &Problem<'_>, (i, j, k): (usize, usize, usize)) -> (f64, [usize; 3]) {
    let pairs = problem.pairs();
    let (a, b, c) = (&pairs[i], &pairs[j], &pairs[k]);
    let source = base_lever_arms(&a.source, &b.source, &c.source);
    let target = base_lever_arms(&a.target, &b.target, &c.target);
    let bases = [(i, j, k), (i, k, j), (j, k, i)];
    let mut best = (f64::NEG_INFINITY, [i, j, k]);
    for (slot, &(first, second, apex)) in bases.iter().enumerate() {
        let lever_arm = source[slot].min(target[slot]);
        if lever_arm > best.0 {
            best = (lever_arm, order_base(problem, first, second, apex));
        }
    }
    best
}

/// `[p1, p2, p3]` for a chosen base: p1 is the base end nearer to the apex p3
/// (summed over both frames), the smaller index on a tie.
fn order_base(problem: &Problem<'_>, first: usize, second: usize, apex: usize) -> [usize; 3] {
    let pairs = problem.pairs();
    let distance = |end: usize| {
        (pairs[end].source - pairs[apex].source).norm_squared()
            + (pairs[end].target - pairs[apex].target).norm_squared()
    };
    let (low, high) = (first.min(second), first.max(second));
    if distance(high) < distance(low) {
        [high, low, apex]
    } else {
        [low, high, apex]
    }
}

/// Scores every triple of `usable` pairs: O(n³).
fn best_triple_exhaustive(problem: &Problem<'_>, usable: &[usize]) -> [usize; 3] {
    let mut best = (f64::NEG_INFINITY, [usable[0], usable[1], usable[2]]);
    for (a, &i) in usable.iter().enumerate() {
        for (b, &j) in usable.iter().enumerate().skip(a + 1) {
            for &k in &usable[b + 1..] {
                let candidate = best_order(problem, (i, j, k));
                if candidate.0 > best.0 {
                    best = candidate;
                }
            }
        }
    }
    best.1
}

/// The farthest-point heuristic for many pairs: O(n).
fn farthest_point_triple(problem: &Problem<'_>, usable: &[usize]) -> [usize; 3] {
    let pairs = problem.pairs();
    let count = usable.len() as f64;
    let (source_sum, target_sum) = usable
        .iter()
        .fold((Vector3::zeros(), Vector3::zeros()), |(s, t), &i| {
            (s + pairs[i].source.coords, t + pairs[i].target.coords)
        });
    let (source_centroid, target_centroid) = (
        Point3::from(source_sum / count),
        Point3::from(target_sum / count),
    );
    // The index maximising `score` among the usable pairs not in `taken`.
    let argmax = |taken: &[usize], score: &dyn Fn(usize) -> f64| {
        let mut best = (usize::MAX, f64::NEG_INFINITY);
        for &i in usable.iter().filter(|i| !taken.contains(i)) {
            let value = score(i);
            if best.0 == usize::MAX || value > best.1 {
                best = (i, value);
            }
        }
        best.0
    };
    let a = argmax(&[], &|i| {
        (pairs[i].source - source_centroid).norm_squared()
            + (pairs[i].target - target_centroid).norm_squared()
    });
    let b = argmax(&[a], &|i| {
        (pairs[i].source - pairs[a].source).norm_squared()
            + (pairs[i].target - pairs[a].target).norm_squared()
    });
    let (source_base, target_base) = (
        pairs[b].source - pairs[a].source,
        pairs[b].target - pairs[a].target,
    );
    let c = argmax(&[a, b], &|i| {
        source_base
            .cross(&(pairs[i].source - pairs[a].source))
            .norm_squared()
            / source_base.norm_squared().max(f64::MIN_POSITIVE)
            + target_base
                .cross(&(pairs[i].target - pairs[a].target))
                .norm_squared()
                / target_base.norm_squared().max(f64::MIN_POSITIVE)
    });
    let (low, mid, high) = sort3(a, b, c);
    best_order(problem, (low, mid, high)).1
}

/// Three indices in ascending order.
fn sort3(a: usize, b: usize, c: usize) -> (usize, usize, usize) {
    let mut v = [a, b, c];
    v.sort_unstable();
    (v[0], v[1], v[2])
}
