//! Teach-pendant user frames: the frame a robot controller builds from three
//! taught points, and how it relates to the paper's intermediate frame.
//!
//! # The pendant's three-point user frame
//! FANUC (UTILITY → USER FRAME → THREE POINT), ABB (work object by X1, X2, Y1),
//! KUKA (base "3-point"), Universal Robots (plane feature) and Stäubli, Yaskawa
//! all build the same frame `U` from three points taught in the robot's frame:
//!
//! - origin at p1;
//! - +X from p1 toward p2: `X = (p2 − p1)/‖p2 − p1‖`;
//! - the XY plane through p3, with p3 on the +Y side:
//!   `Z = (X × (p3 − p1))/‖X × (p3 − p1)‖`, `Y = Z × X`;
//! - right-handed: `Z = X × Y`.
//!
//! [`reference_from_user_frame`] returns that frame as `reference_from_user` (the
//! pose of `U` in the frame the points were taught in, usually the robot base),
//! which [`Pose`] writes in any vendor convention. Vendor notes: older PolyScope
//! (UR) versions take the plane points in the other order; one third-party
//! description of ABB's `DefFrame` has the origin at the projection of the third
//! point onto the line X1–X2 rather than at X1 (unverified; framereg uses p1).
//!
//! # How it differs from the paper's frame O
//! The paper's construction ([`three_point`](crate::three_point), Eqs 3–6) takes
//! `y = normalize(x × (p3 − p1))`: the triangle's *normal*, which is the pendant's
//! Z axis. So on the same three points
//!
//! | axis | pendant frame U | paper's frame O |
//! |---|---|---|
//! | first | X = toward p2 | x = X |
//! | second | Y = in the plane, toward p3 | y = Z (the normal) |
//! | third | Z = the normal | z = x × y = −Y |
//!
//! that is, O is U rotated by +90° about its X axis:
//! `reference_from_intermediate = reference_from_user · user_from_intermediate`
//! with `user_from_intermediate = Rx(+90°)` ([`user_from_intermediate`]). A user
//! frame entered on a pendant therefore never matches the paper's O.
//!
//! # Why the registration does not care
//! The paper's Eq. 11 uses the intermediate frame twice, once per frame, and the
//! fixed rotation `C = user_from_intermediate` cancels:
//! `H(N←O)·H(R←O)⁻¹ = H(N←U)·C·C⁻¹·H(R←U)⁻¹ = H(N←U)·H(R←U)⁻¹`. Any intermediate
//! frame built the same way in both frames gives the same `world_from_robot`; the
//! tests check both facts numerically.
//!
//! ```
//! use framereg_core::Point3;
//! use framereg_core::pose::{Pose, PoseConvention};
//! use framereg_estimators::userframe::reference_from_user_frame;
//! // A fixture taught on a robot: origin, a point along its edge, a point on its face.
//! let base_from_fixture = reference_from_user_frame(
//!     Point3::new(500.0, 200.0, 0.0),
//!     Point3::new(500.0, 350.0, 0.0), // +X of the fixture is the base's +Y
//!     Point3::new(400.0, 200.0, 0.0),
//! )?;
//! let pose = Pose::from(base_from_fixture);
//! let close = |got: Vec<f64>, want: [f64; 6]| got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-12);
//! assert!(close(pose.to_values(PoseConvention::Fanuc), [500.0, 200.0, 0.0, 0.0, 0.0, 90.0]));
//! assert!(close(pose.to_values(PoseConvention::Kuka), [500.0, 200.0, 0.0, 90.0, 0.0, 0.0]));
//! println!("FANUC UFRAME: {}", pose.format(PoseConvention::Fanuc));
//! # Ok::<(), framereg_core::RegistrationError>(())
//! ```

use std::f64::consts::FRAC_1_SQRT_2;

use nalgebra::Quaternion;

use framereg_core::error::Frame;
use framereg_core::geometry::NEARLY_COLLINEAR_RATIO;
use framereg_core::pose::Pose;
use framereg_core::{Isometry3, Matrix3, Point3, RegistrationError, UnitQuaternion, Warning};

use crate::three_point::{Triangle, isometry_from_parts};

/// The pendant's three-point user frame on `origin` (p1), `on_x_axis` (p2) and
/// `in_xy_plane` (p3, on the +Y side), all taught in one reference frame (the
/// robot base, or the world): `reference_from_user`, see the
/// [module docs](self).
///
/// # Errors
/// With the taught points reported as the [source](Frame::Source) frame (the
/// robot's): [`RegistrationError::NonFinite`] naming the point (index 0–2), and
/// [`RegistrationError::Degenerate`] when they are coincident or collinear (the
/// test of [`three_point_transform`](crate::three_point::three_point_transform)).
///
/// ```
/// use framereg_core::{Point3, Vector3};
/// use framereg_estimators::userframe::reference_from_user_frame;
/// let p1 = Point3::new(100.0, 0.0, 50.0);
/// let base_from_user = reference_from_user_frame(
///     p1,
///     Point3::new(250.0, 0.0, 50.0),
///     Point3::new(180.0, 90.0, 50.0),
/// )?;
/// // p3 lands in the user frame's XY plane, on the +Y side.
/// let p3_in_user = base_from_user.inverse() * Point3::new(180.0, 90.0, 50.0);
/// assert!((p3_in_user - Point3::new(80.0, 90.0, 0.0)).norm() < 1e-12);
/// assert_eq!(base_from_user.translation.vector, p1.coords);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
pub fn reference_from_user_frame(
    origin: Point3,
    on_x_axis: Point3,
    in_xy_plane: Point3,
) -> Result<Isometry3, RegistrationError> {
    let triangle = Triangle::checked(&[origin, on_x_axis, in_xy_plane], Frame::Source)?;
    let x = triangle.v1 / triangle.v1.norm();
    // X × (p3 − p1) is a positive multiple of (p2 − p1) × (p3 − p1).
    let z = triangle.normal / triangle.normal.norm();
    let y = z.cross(&x);
    Ok(isometry_from_parts(
        &Matrix3::from_columns(&[x, y, z]),
        &origin.coords,
    ))
}

/// Warnings about the three taught points of [`reference_from_user_frame`]:
/// [`Warning::NearlyCollinear`] (source frame) when p3 is nearly on the line
/// p1p2 (σ₂/σ₁ of the centred triangle under
/// [`NEARLY_COLLINEAR_RATIO`],
/// the test `register --method three-point` applies to its triangle). The Y
/// and Z axes then hang on p3's small offset from the line: moving p3 by that
/// offset across the line turns the frame by 180° about X. Empty for a
/// well-spread triangle, and for points the frame cannot be built from (that
/// is [`reference_from_user_frame`]'s error).
///
/// ```
/// use framereg_core::{Point3, Warning};
/// use framereg_estimators::userframe::user_frame_warnings;
/// let (p1, p2) = (Point3::new(0.0, 0.0, 0.0), Point3::new(100.0, 0.0, 0.0));
/// assert!(user_frame_warnings(p1, p2, Point3::new(30.0, 80.0, 0.0)).is_empty());
/// let warnings = user_frame_warnings(p1, p2, Point3::new(30.0, 0.002, 0.0)); // 2 µm off
/// assert!(matches!(warnings[..], [Warning::NearlyCollinear { .. }]));
/// ```
pub fn user_frame_warnings(origin: Point3, on_x_axis: Point3, in_xy_plane: Point3) -> Vec<Warning> {
    match Triangle::checked(&[origin, on_x_axis, in_xy_plane], Frame::Source) {
        Ok(triangle) if triangle.collinearity_ratio() < NEARLY_COLLINEAR_RATIO => {
            vec![Warning::NearlyCollinear {
                frame: Frame::Source,
                ratio: triangle.collinearity_ratio(),
            }]
        }
        _ => Vec::new(),
    }
}

/// The fixed rotation from the paper's intermediate frame O to the pendant's user
/// frame U on the same three points: `Rx(+90°)`, exactly (quaternion
/// `(√½, √½, 0, 0)`), so that
/// `reference_from_intermediate = reference_from_user · user_from_intermediate()`.
///
/// ```
/// use framereg_core::{Point3, Vector3};
/// use framereg_estimators::three_point::intermediate_frame;
/// use framereg_estimators::userframe::{reference_from_user_frame, user_from_intermediate};
/// let points = [Point3::new(1.0, 2.0, 3.0), Point3::new(40.0, 5.0, 6.0), Point3::new(7.0, 80.0, 9.0)];
/// let reference_from_user = reference_from_user_frame(points[0], points[1], points[2])?;
/// let reference_from_intermediate = intermediate_frame(points).unwrap();
/// let rebuilt = reference_from_user * user_from_intermediate();
/// assert!(rebuilt.rotation.angle_to(&reference_from_intermediate.rotation) < 1e-15);
/// assert!((user_from_intermediate() * Vector3::y() - Vector3::z()).norm() < 1e-15);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
pub fn user_from_intermediate() -> Isometry3 {
    let quarter_turn_about_x =
        UnitQuaternion::new_unchecked(Quaternion::new(FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0, 0.0));
    Isometry3::from_parts(Default::default(), quarter_turn_about_x)
}

/// The user frame to enter on a robot's pendant so that its programs run in world
/// coordinates, from a registration `world_from_robot` (`H(N←R)`): the world
/// frame's pose in the robot's base frame, `robot_from_world = H(N←R)⁻¹`, ready to
/// be written in the robot's convention with [`Pose::format`].
///
/// ```
/// use framereg_core::{Isometry3, Vector3};
/// use framereg_core::pose::PoseConvention;
/// use framereg_estimators::userframe::user_frame_for_world;
/// // The paper's R2: base rotated 45° about Z, shifted in X and Y.
/// let world_from_robot =
///     Isometry3::new(Vector3::new(600.0, -400.0, 0.0), Vector3::z() * 45f64.to_radians());
/// let user_frame = user_frame_for_world(&world_from_robot);
/// let values = user_frame.to_values(PoseConvention::Fanuc);
/// assert!((values[5] + 45.0).abs() < 1e-12); // R = −45°
/// ```
pub fn user_frame_for_world(world_from_robot: &Isometry3) -> Pose {
    Pose::from(world_from_robot.inverse())
}
