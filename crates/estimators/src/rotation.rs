//! The rotation kernel every closed-form estimator shares: the best proper rotation
//! for a 3×3 cross-covariance.
//!
//! Given `H = Σ wᵢ (qᵢ − c_q)(pᵢ − c_p)ᵀ` (target times source transposed, as
//! [`PairMoments::cross_covariance`](framereg_core::PairMoments::cross_covariance)
//! gives it), [`best_rotation`] returns the rotation `R ∈ SO(3)` that maximises
//! `tr(Rᵀ H) = Σ wᵢ (qᵢ − c_q)ᵀ R (pᵢ − c_p)`, which is the least-squares rotation of
//! Kabsch (1976, 1978), Arun, Huang & Blostein (1987) and Umeyama (1991, Eq. 40):
//! with the SVD `H = U Σ Vᵀ`, `R = U diag(1, 1, det(U Vᵀ)) Vᵀ` (the determinant fix
//! of Kabsch 1978 and Umeyama's Lemma and Eq. 39, which turns a reflection into the
//! best *proper* rotation). The same decomposition gives the singular values and the
//! sign of `det(U Vᵀ)` that [`ReflectionReport::from_singular_values`] needs, so
//! nothing is decomposed twice.
//!
//! # Method
//! [`SignedSvd::new`] is a one-sided (Hestenes 1958) Jacobi SVD of the 3×3 `H`,
//! started from a power-iteration estimate of the right singular vectors:
//!
//! 1. Unless its largest entry already lies within `2^±60`, `H` is scaled by a
//!    power of two so that its largest entry lies in [1, 2). (`H` is a weighted
//!    sum: a million pairs spread over a metre reach about 2⁶⁰ in micrometres;
//!    beyond the window the kernel only takes longer.) Testing the range is a
//!    predictable branch, while the scaling puts its reduction, exponent
//!    arithmetic and eighteen products on the critical path. Either
//!    way nothing can overflow or underflow on the way, and a power of two is
//!    exact: the same matrix in another unit gives the same bits — except that
//!    the absolute guard `NEGLIGIBLE` (1e-150) then sits at another fraction of
//!    `σ₁²`, so that a block of singular values below about 4e-50 σ₁ (no
//!    measured data have one) can come out in other bits, and with another
//!    rotation within that block: still backward stable, within about 4e-50 σ₁ of
//!    `H`, and such a block's rotation is not determined by the data anyway (see
//!    *Accuracy*).
//! 2. **Start.** `v₁` is the dominant eigenvector of `G = HᵀH` and `v₃` that of its
//!    adjugate `det(G) G⁻¹` (whose dominant eigenvalue `σ₁²σ₂²` belongs to the
//!    smallest singular value; for a rank-2 `H` it is exactly of rank 1), both by
//!    seven squarings (the 128th power, its columns summed with their signs
//!    aligned), side by side.
//!    `V₀ = [v₁, v₂, v₁ × v₂]` with `v₂ ∝ v₃ × v₁` (normalised independently of `v₁`,
//!    so that the two square roots run side by side). Its first and
//!    last columns are right to about `(σ₂/σ₁)^256` and `(σ₃/σ₂)^256`: to rounding
//!    unless singular values lie within about ten per cent of each other. (The
//!    iteration runs in the frame of a fixed, generic rotation, so that the nearly
//!    diagonal `H` of frames with aligned axes does not drive entries of the powers
//!    into the subnormal range, where x86 arithmetic is a hundred times slower; an
//!    `H` with orthogonal columns skips the start altogether.)
//! 3. **Sweeps.** Plane rotations are applied to the *columns* of `B = H V` (and of
//!    `V`) until every pair of columns is orthogonal to working precision
//!    (`|bᵢ·bⱼ| ≤ 4ε |bᵢ| |bⱼ|`). The Gram matrix `HᵀH` of the start is never used
//!    again: the sweeps recompute `bᵢ·bⱼ` from the current columns, which is what
//!    makes one-sided Jacobi accurate (Demmel & Veselić 1992) — working on `HᵀH`
//!    would square the condition number, and a rank-2 `H` (three points, any
//!    planar set) would lose the small singular values the reflection test reads.
//!    After the start, one sweep usually suffices (a single rotation in the
//!    (2, 3) plane, when `σ₂` and `σ₃` are close), against four sweeps of three
//!    rotations from `V = I`.
//! 4. **Assembly.** The columns are sorted by norm (a swap is a quarter turn, so
//!    `V` stays a rotation), and `U` is completed as a rotation: `u₁ = b₁/|b₁|`,
//!    `u₃ = (b₁ × b₂)/|b₁ × b₂|`, `u₂ = u₃ × u₁` and `σ₂ = |b₁ × b₂|/|b₁|` (both
//!    roots side by side; when `b₂` is negligible, `u₂` from `b₂` orthogonalised
//!    against `b₁`, or any `u₂ ⟂ u₁` for a rank-1 `H`, oriented so that `σ₃ ≥ 0`
//!    with `σ₂ ≥ |σ₃|`: what is left of `b₂` and `b₃` is then rounding, or so
//!    short that its square underflows). The third singular value is *signed*,
//!    `σ₃ = u₃ · b₃`, and carries the sign of `det H`.
//!
//! This signed SVD `H = U diag(σ₁, σ₂, σ₃) Vᵀ` with `U, V ∈ SO(3)` and
//! `σ₁ ≥ σ₂ ≥ |σ₃|` makes the determinant fix implicit: the best proper rotation is
//! simply `R = U Vᵀ`, and `det(U Vᵀ)` of the ordinary SVD is the sign of `σ₃`. Rank
//! deficiency needs no special case: a rank-2 `H` has `σ₃ = 0` (to rounding) and
//! `u₃` comes from the cross product, not from the vanishing column; a rank-1 `H`
//! gets any `u₂` orthogonal to `u₁` (every choice is optimal); `H = 0` gives the
//! identity. A rotation near 180° is nothing special either (it is for quaternion
//! methods, whose scalar part vanishes there).
//!
//! This follows the spirit of McAdams, Selle, Tamstorf, Teran & Sifakis (2011),
//! "Computing the singular value decomposition of 3×3 matrices with minimal
//! branching and elementary floating point operations" (Univ. Wisconsin TR1690) —
//! Jacobi rotations, `U` completed as a rotation so that `σ₃` comes out signed —
//! but in `f64`, one-sided on `H` rather than two-sided on `HᵀH`, with exact
//! rotation angles, and with a power-iteration start (a cheap version of the
//! preconditioning of the Jacobi SVD of Drmač & Veselić 2008) in place of their
//! fixed four sweeps.
//!
//! # Accuracy
//! The rotation is backward stable: it is the exact answer for `H + δH` with
//! `‖δH‖ ≲ 10 ε ‖H‖`, so its error is at most about `10 ε σ₁ / (σ₂ + σ₃)` radians
//! (with `σ₃` signed) — the conditioning of the problem itself, large only when the
//! data barely determine the rotation: nearly collinear points, or a mirror image
//! whose two smallest singular values nearly tie. On noiseless data the truth is
//! recovered to a few ulps; `RᵀR = I` and `det R = 1` to rounding, whatever `H` is.
//! Measured (`tests/accuracy.rs`): over 2·10⁴ random matrices the rotation agrees
//! with nalgebra's SVD-based one within `3.8e-15 · σ₁/(σ₂ + σ₃)` (5.3e-13 at
//! worst, on an ill-conditioned matrix) and the singular values within `1.3e-15 σ₁`;
//! noiseless point clouds give the true rotation within 3.4e-15 rad, and the
//! corners of a nearly cubic box (two singular values tied) within 3.3e-15 rad in
//! every pose; matrices with two singular values tied to within 1e-16 to 1e-6
//! are recomposed within 2.0e-15 σ₁, in at most four sweeps; the orthogonality
//! defect `‖RᵀR − I‖` stays below 3.3e-15.
//!
//! # Speed
//! About 4.5× faster than nalgebra's general `Matrix3::svd` with the determinant
//! fix (`rotation-kernel` against `nalgebra-svd-rotation` in the
//! `kabsch-vs-plain-nalgebra` group of `benches/estimators.rs`; the runs, and
//! where the time goes, are in `BENCHMARKS.md`). What costs is the
//! chain of dependent operations, not their number: the start is seven squarings
//! (two matrices side by side in one vector register), the sweep usually one
//! rotation or none (one square root, then a square root and a division in
//! parallel), reciprocal square roots are taken as `√x · (1/x)` so that the root
//! and the division overlap, and no value on the chain is picked by an index
//! computed from the data (the compiler loads such a pick from memory at the
//! computed address; the column sort's swaps are branches that nearly always go
//! the same way). A matrix whose
//! columns are already orthogonal (diagonal, a signed permutation) skips the start
//! and is decomposed exactly. No allocation.

use framereg_core::{Matrix3, ReflectionReport, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Sweeps after which the Jacobi iteration stops even when not yet converged.
///
/// Convergence is quadratic and, from the power-iteration start, usually takes one
/// sweep (two on random matrices, up to four on matrices with two singular values
/// tied to within 1e-16 to 1e-6: `tests/accuracy.rs`); stopping here still returns
/// a rotation
/// (with `U` and `V` orthogonal to rounding), just a less accurate one.
pub const MAX_SWEEPS: u32 = 16;

/// Two columns count as orthogonal when `|bᵢ·bⱼ| ≤ TOLERANCE · |bᵢ| |bⱼ|` (a few
/// ulps: applying a rotation leaves about `2ε` behind, and a tolerance of `ε`
/// could cycle).
const ORTHOGONALITY_TOLERANCE: f64 = 4.0 * f64::EPSILON;
const ORTHOGONALITY_TOLERANCE_SQUARED: f64 = ORTHOGONALITY_TOLERANCE * ORTHOGONALITY_TOLERANCE;
/// Below this `|tan θ|` (≈ `|γ / (β − α)|`) the series `tan θ = x − x³` is exact to
/// rounding (the next term is `2x⁵`, relatively `2e-20`), and `cos θ = 1 − t²/2`.
const SMALL_ANGLE: f64 = 1e-5;
/// A sweep whose rotations after the first all had `|sin θ|` below this ends the
/// iteration: the next sweep's angles would be of the order of products of these
/// (below 1e-16), changing nothing. (The first rotation of a sweep may be large:
/// the pairs it disturbs are rotated after it.) This saves the sweep that would
/// only check.
const CONVERGED_SINE: f64 = 1e-8;
/// A column product below this is treated as zero: a pair `bᵢ, bⱼ` that is not
/// orthogonal to working precision with `|bᵢ·bⱼ|` below it has a column shorter
/// than 3.4e-68 (below 4e-50 σ₁, as `σ₁ ≥ 2⁻⁶⁰` after the range check), so
/// skipping its rotation perturbs `H` by less than that, and the squares the
/// rotation takes would underflow. (It is absolute, not relative to `σ₁`: a
/// relative guard would let those squares underflow at the small end of the
/// window.)
const NEGLIGIBLE: f64 = 1e-150;
/// `u₂` is taken from `b₂` orthogonalised against `b₁` when what is left has at
/// least this fraction of `|b₂|²` (i.e. 1e-12 of its length, far above the 1e-16
/// of rounding); less is a rank-1 `H`, and any `u₂ ⟂ u₁` is optimal.
const RELIABLE_DIRECTION: f64 = 1e-24;
/// `|b₂|²` above which the cross-product assembly of `U` is used: `|b₁ × b₂|²`
/// then stays a normal number (`|b₁|² = σ₁² ≥ 2⁻¹²⁰` after the range check).
const WELL_SCALED: f64 = 1e-200;
/// Largest entries in `[1 / UNSCALED_RANGE, UNSCALED_RANGE)` are decomposed as
/// they are, others are first scaled into [1, 2) ([`SignedSvd::new`], step 1 of
/// the module docs). Every product the kernel forms then stays far inside the
/// normal range: Gram entries below 2¹³⁰, products of two of them below 2²⁶⁰
/// (the adjugate, `|b₁ × b₂|²`), and nothing that matters below 2⁻¹²⁰ · 1e-150.
const UNSCALED_RANGE: f64 = (1u64 << 60) as f64;
/// Squarings of the power iteration of the start (the 2⁷ = 128th power).
const SQUARINGS: usize = 7;

/// Columns of a 3×3 matrix, `columns[k]` being column `k`.
type Columns = [[f64; 3]; 3];

/// A signed singular value decomposition `H = U diag(σ₁, σ₂, σ₃) Vᵀ` of a 3×3 matrix
/// with `U` and `V` *rotations* (determinant +1) and `σ₁ ≥ σ₂ ≥ |σ₃|`: the sign of
/// `det H` is carried by `σ₃` instead of by a reflection in `U` or `V`.
///
/// This is the form in which the best proper rotation for a cross-covariance is
/// `U Vᵀ` ([`proper_rotation`](Self::proper_rotation)); see the [module
/// docs](self) for the method and its accuracy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SignedSvd {
    /// Left singular vectors as columns; a rotation.
    pub u: Matrix3,
    /// `[σ₁, σ₂, σ₃]` with `σ₁ ≥ σ₂ ≥ |σ₃| ≥ 0` except that `σ₃` has the sign of
    /// `det H`. NaN when `H` was not finite.
    pub signed_singular_values: [f64; 3],
    /// Right singular vectors as columns; a rotation.
    pub v: Matrix3,
    /// Jacobi sweeps used after the start (0 for `H = 0` or a non-finite `H`).
    pub sweeps: u32,
}

impl SignedSvd {
    /// Decomposes `matrix`. Never panics: `H = 0` gives `U = V = I` and zero
    /// singular values, and a matrix with a non-finite entry gives `U = V = I` and
    /// NaN singular values.
    ///
    /// ```
    /// use framereg_core::{Matrix3, Rotation3, Vector3};
    /// use framereg_estimators::rotation::SignedSvd;
    /// // A mirror image: H = R · diag(3, 2, -1).
    /// let rotation = Rotation3::from_scaled_axis(Vector3::new(0.3, -0.2, 1.1));
    /// let h = rotation.matrix() * Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, -1.0));
    /// let svd = SignedSvd::new(&h);
    /// let [s1, s2, s3] = svd.signed_singular_values;
    /// assert!((s1 - 3.0).abs() < 1e-14 && (s2 - 2.0).abs() < 1e-14 && (s3 + 1.0).abs() < 1e-14);
    /// assert!((svd.recompose() - h).norm() < 1e-14);
    /// assert!((svd.u.determinant() - 1.0).abs() < 1e-14);
    /// assert!((svd.v.determinant() - 1.0).abs() < 1e-14);
    /// ```
    pub fn new(matrix: &Matrix3) -> Self {
        Self::decompose(matrix)
    }

    /// [`new`](Self::new), inlined into [`best_rotation`] (and that into the fits)
    /// so that the factors go straight into `U Vᵀ` instead of through a returned
    /// struct in memory. Such a hand-over costs more than its loads: when the
    /// reader loads 16 bytes that the writer stored as two 8-byte halves, the
    /// store cannot be forwarded and the load waits for the cache (on the
    /// 32-pair kernel, the cross-covariance handed to an out-of-line
    /// `best_rotation` and the rotation handed back to the fit cost about a
    /// seventh of its time: `BENCHMARKS.md`).
    #[inline(always)]
    fn decompose(matrix: &Matrix3) -> Self {
        let identity = Self {
            u: Matrix3::identity(),
            signed_singular_values: [0.0; 3],
            v: Matrix3::identity(),
            sweeps: 0,
        };
        let x = matrix.as_slice();
        // Pairwise reductions (short dependency chains): `x · 0` is NaN exactly for
        // a non-finite entry, and the largest magnitude.
        let finite = {
            let z = |k: usize| x[k] * 0.0;
            (((z(0) + z(1)) + (z(2) + z(3))) + ((z(4) + z(5)) + (z(6) + z(7))) + z(8)) == 0.0
        };
        if !finite {
            return Self {
                signed_singular_values: [f64::NAN; 3],
                ..identity
            };
        }
        let largest = {
            let m = |a: f64, b: f64| if a > b { a } else { b };
            let y = |k: usize| x[k].abs();
            m(
                m(m(y(0), y(1)), m(y(2), y(3))),
                m(m(y(4), y(5)), m(m(y(6), y(7)), y(8))),
            )
        };
        if largest == 0.0 {
            return identity;
        }
        // Two copies of the loop on purpose: one multiplied by factors chosen at run
        // time would keep the reduction for `largest` on the critical path.
        let mut h: Columns = [[0.0; 3]; 3];
        let exponent = if (1.0 / UNSCALED_RANGE..UNSCALED_RANGE).contains(&largest) {
            for c in 0..3 {
                for r in 0..3 {
                    h[c][r] = x[3 * c + r];
                }
            }
            0
        } else {
            // Two factors, each a normal number: their product may not be.
            let (exponent, [first, second]) = normalising_power_of_two(largest);
            for c in 0..3 {
                for r in 0..3 {
                    h[c][r] = x[3 * c + r] * first * second;
                }
            }
            exponent
        };

        // Start from V₀ close to the right singular vectors; B = H V₀.
        let (mut v, mut b) = start(&h);

        // One-sided Jacobi sweeps: (B, V) ← (B, V) G(i, j, θ). The pair (2, 3) comes
        // first: when σ₂ and σ₃ nearly tie, it is the one the start left furthest
        // from orthogonal.
        let mut sweeps = 0;
        while sweeps < MAX_SWEEPS {
            sweeps += 1;
            orthogonalise_columns::<1, 2>(&mut b, &mut v);
            let later =
                orthogonalise_columns::<0, 1>(&mut b, &mut v)
                    .max(orthogonalise_columns::<0, 2>(&mut b, &mut v));
            if later <= CONVERGED_SINE {
                break;
            }
        }
        let norms = sort_columns_by_norm(&mut b, &mut v);

        // U = [u₁, u₂, u₁ × u₂] and the signed singular values. Reciprocal square
        // roots as √n · (1/n), so that the root and the division run in parallel.
        let (n0, squared_length) = (norms[0], norms[1]);
        let w = cross(&b[0], &b[1]);
        let nw = dot(&w, &w);
        let (u1, u2, u3, sigma1, sigma2) =
            if squared_length > WELL_SCALED && nw > 0.25 * (n0 * squared_length) {
                // The usual case, `b₂` well away from the direction of `b₁` (after the
                // sweeps, orthogonal to it): `u₃ = (b₁ × b₂) / |b₁ × b₂|` and
                // `σ₂ = |b₁ × b₂| / |b₁|`, both roots and both divisions side by side.
                let (root0, inverse_n0) = (n0.sqrt(), 1.0 / n0);
                let (root_w, inverse_nw) = (nw.sqrt(), 1.0 / nw);
                let inverse_sigma1 = root0 * inverse_n0;
                let u1 = scale(&b[0], inverse_sigma1);
                let u3 = scale(&w, root_w * inverse_nw);
                (u1, cross(&u3, &u1), u3, root0, root_w * inverse_sigma1)
            } else {
                let n01 = dot(&b[0], &b[1]);
                let inverse_n0 = 1.0 / n0;
                let sigma1 = n0.sqrt();
                let u1 = scale(&b[0], sigma1 * inverse_n0);
                let along = n01 * inverse_n0;
                let mut orthogonal = [
                    b[1][0] - along * b[0][0],
                    b[1][1] - along * b[0][1],
                    b[1][2] - along * b[0][2],
                ];
                let mut n1 = dot(&orthogonal, &orthogonal);
                if n1 < 0.25 * squared_length {
                    // `b₂` was far from orthogonal to `b₁`: only when it is negligibly
                    // short (the sweeps leave such a pair alone, its rotation would change
                    // nothing). The first pass then left rounding along `u₁`; a second one
                    // removes it ("twice is enough").
                    let again = dot(&u1, &orthogonal);
                    for r in 0..3 {
                        orthogonal[r] -= again * u1[r];
                    }
                    n1 = dot(&orthogonal, &orthogonal);
                }
                let sigma2 = n1.sqrt();
                // A direction computed with an error of about ε |b₂| is trusted when it
                // is well above that; otherwise σ₂ ≈ 0 (rank 1) and any u₂ ⟂ u₁ is
                // optimal.
                if sigma2 > NEGLIGIBLE && n1 > RELIABLE_DIRECTION * squared_length {
                    let u2 = scale(&orthogonal, sigma2 * (1.0 / n1));
                    (u1, u2, cross(&u1, &u2), sigma1, sigma2)
                } else {
                    // Any u₂ ⟂ u₁, so the sign of u₃ · b₃ means nothing (b₂ and b₃ are
                    // at the level of rounding, or so short that their squares
                    // underflowed and σ₂ came out 0): turn (u₂, u₃) by a half turn
                    // about u₁ if need be so that no reflection is claimed, and keep
                    // σ₂ ≥ |σ₃|.
                    let u2 = any_unit_orthogonal_to(&u1);
                    let u3 = cross(&u1, &u2);
                    let along_u3 = dot(&u3, &b[2]);
                    let (u2, u3) = if along_u3 < 0.0 {
                        (scale(&u2, -1.0), scale(&u3, -1.0))
                    } else {
                        (u2, u3)
                    };
                    (u1, u2, u3, sigma1, sigma2.max(along_u3.abs()))
                }
            };
        let sigma3 = dot(&u3, &b[2]);
        // V is a rotation to rounding; make its third column exactly v₁ × v₂, as U's.
        v[2] = cross(&v[0], &v[1]);

        let unscale = exp2i(exponent / 2) * exp2i(exponent - exponent / 2);
        Self {
            u: matrix_from_columns(&[u1, u2, u3]),
            signed_singular_values: [sigma1 * unscale, sigma2 * unscale, sigma3 * unscale],
            v: matrix_from_columns(&v),
            sweeps,
        }
    }

    /// The singular values `σ₁ ≥ σ₂ ≥ σ₃ ≥ 0` (the magnitudes).
    ///
    /// ```
    /// use framereg_core::{Matrix3, Vector3};
    /// use framereg_estimators::rotation::SignedSvd;
    /// let svd = SignedSvd::new(&Matrix3::from_diagonal(&Vector3::new(1.0, -4.0, 2.0)));
    /// assert_eq!(svd.singular_values(), [4.0, 2.0, 1.0]);
    /// ```
    #[inline(always)]
    pub fn singular_values(&self) -> [f64; 3] {
        let [s1, s2, s3] = self.signed_singular_values;
        [s1, s2, s3.abs()]
    }

    /// The sign of `det(U Vᵀ)` in the ordinary SVD, i.e. of `det H`: −1 when the
    /// best orthogonal fit is a reflection, +1 otherwise (also when `σ₃ = 0`).
    #[inline(always)]
    pub fn determinant_sign(&self) -> f64 {
        if self.signed_singular_values[2] < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// The best proper rotation `U Vᵀ`: the rotation maximising `tr(Rᵀ H)`.
    #[inline(always)]
    pub fn proper_rotation(&self) -> Rotation3 {
        Rotation3::from_matrix_unchecked(self.u * self.v.transpose())
    }

    /// `U diag(σ) Vᵀ`: the decomposed matrix, to rounding.
    pub fn recompose(&self) -> Matrix3 {
        self.u
            * Matrix3::from_diagonal(&Vector3::from(self.signed_singular_values))
            * self.v.transpose()
    }
}

/// The best proper rotation for a cross-covariance, with the figures of the
/// decomposition that found it (what [`best_rotation`] returns).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotationFit {
    /// The rotation `R ∈ SO(3)` maximising `tr(Rᵀ H)`.
    pub rotation: Rotation3,
    /// Singular values `σ₁ ≥ σ₂ ≥ σ₃ ≥ 0` of `H`.
    pub singular_values: [f64; 3],
    /// Sign of `det(U Vᵀ)` of the ordinary SVD `H = U Σ Vᵀ`: −1 when the best
    /// orthogonal matrix `U Vᵀ` is a reflection (and `rotation` is the best proper
    /// rotation `U diag(1, 1, −1) Vᵀ` instead), +1 otherwise.
    pub determinant_sign: f64,
}

impl RotationFit {
    /// The rotation and figures from a signed SVD of `H`.
    ///
    /// ```
    /// use framereg_core::Matrix3;
    /// use framereg_estimators::rotation::{RotationFit, SignedSvd};
    /// let fit = RotationFit::from_svd(&SignedSvd::new(&Matrix3::identity()));
    /// assert_eq!(fit.rotation.matrix(), &Matrix3::identity());
    /// assert_eq!(fit.determinant_sign, 1.0);
    /// ```
    #[inline(always)]
    pub fn from_svd(svd: &SignedSvd) -> Self {
        Self {
            rotation: svd.proper_rotation(),
            singular_values: svd.singular_values(),
            determinant_sign: svd.determinant_sign(),
        }
    }

    /// The maximum of `tr(Rᵀ H)` over SO(3), `σ₁ + σ₂ + det(U Vᵀ) σ₃`: Umeyama's
    /// (1991) `tr(DS)` of Eq. 42 (for the un-normalised `H`), and the largest
    /// eigenvalue of Horn's (1987) quaternion matrix.
    ///
    /// ```
    /// use framereg_core::{Matrix3, Vector3};
    /// use framereg_estimators::rotation::best_rotation;
    /// let fit = best_rotation(&Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, -1.0)));
    /// assert!((fit.optimal_trace() - 4.0).abs() < 1e-14);
    /// ```
    pub fn optimal_trace(&self) -> f64 {
        let [s1, s2, s3] = self.singular_values;
        s1 + s2 + self.determinant_sign * s3
    }

    /// The rotation as a unit quaternion (what [`Isometry3`](framereg_core::Isometry3)
    /// stores), with a non-negative scalar part
    /// ([`quaternion_of_rotation`](framereg_core::quaternion_of_rotation)).
    #[inline(always)]
    pub fn quaternion(&self) -> UnitQuaternion {
        framereg_core::quaternion_of_rotation(self.rotation.matrix())
    }

    /// The reflection report for this fit: `Some` when the best orthogonal fit was
    /// a reflection and the data are not exactly planar
    /// ([`ReflectionReport::from_singular_values`]).
    ///
    /// ```
    /// use framereg_core::{Matrix3, ReflectionCause, Vector3};
    /// use framereg_estimators::rotation::best_rotation;
    /// let mirror = best_rotation(&Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, -1.5)));
    /// assert_eq!(mirror.reflection().unwrap().cause, ReflectionCause::MirrorImage);
    /// // Exactly planar (rank 2): a reflection fits no better, nothing to report.
    /// let planar = best_rotation(&Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, 0.0)));
    /// assert!(planar.reflection().is_none());
    /// ```
    pub fn reflection(&self) -> Option<ReflectionReport> {
        ReflectionReport::from_singular_values(self.singular_values, self.determinant_sign)
    }
}

/// The best proper rotation for the cross-covariance `H`: the `R ∈ SO(3)` maximising
/// `tr(Rᵀ H)`, i.e. `U diag(1, 1, det(U Vᵀ)) Vᵀ` for the SVD `H = U Σ Vᵀ` (Kabsch
/// 1976/1978; Arun, Huang & Blostein 1987; Umeyama 1991 Eq. 40), with the singular
/// values and the sign of `det(U Vᵀ)`.
///
/// Allocation-free and total: `H = 0` gives the identity; a non-finite `H` gives
/// the identity with NaN singular values.
///
/// ```
/// use framereg_core::{metrics::{orthogonality_defect, rotation_angle}, Matrix3, Rotation3,
///     UnitQuaternion, Vector3};
/// use framereg_estimators::rotation::best_rotation;
/// let truth = Rotation3::from_scaled_axis(Vector3::new(0.5, -1.0, 2.0));
/// // Noiseless data: H = R · S with S the (symmetric) source scatter.
/// let scatter = Matrix3::new(5.0, 1.0, 0.5, 1.0, 3.0, -0.2, 0.5, -0.2, 1.0);
/// let fit = best_rotation(&(truth.matrix() * scatter));
/// let error = UnitQuaternion::from_rotation_matrix(&(fit.rotation.inverse() * truth));
/// assert!(rotation_angle(&error) < 1e-15);
/// assert!(orthogonality_defect(fit.rotation.matrix()) < 1e-15);
/// assert_eq!(fit.determinant_sign, 1.0);
/// ```
#[inline(always)]
pub fn best_rotation(cross_covariance: &Matrix3) -> RotationFit {
    RotationFit::from_svd(&SignedSvd::decompose(cross_covariance))
}

/// Makes columns `I < J` of `B` orthogonal by a plane rotation (one Jacobi step),
/// applied to `V` too, leaving the longer of the two in column `I`. Returns
/// `|sin θ|` of the Jacobi angle (0 when the columns already were orthogonal), or
/// 1 when the columns changed places (see below).
///
/// With `α = |bᵢ|²`, `β = |bⱼ|²`, `γ = bᵢ·bⱼ`, the rotation
/// `bᵢ ← c bᵢ − s bⱼ`, `bⱼ ← s bᵢ + c bⱼ` zeroes `bᵢ·bⱼ` when `t = tan θ` is the
/// smaller root of `t² + 2ζ t − 1 = 0`, `ζ = (β − α)/(2γ)` (Rutishauser's choice,
/// `|θ| ≤ π/4`, which keeps the longer column the longer one). When `β > α` a
/// quarter turn `(bᵢ, bⱼ) ← (bⱼ, −bᵢ)` is folded in, `(c, s) ← (s, −c)`, so that
/// the columns come out sorted. The sweep reads convergence from the returned
/// sine, and a swap must not pass for convergence, however small the Jacobi
/// angle: it moves a column into a pair that this sweep has already rotated
/// with the other column, so that pair is unchecked. (It did pass, until a
/// review found it: with two singular values within 1e-13 of each other, half
/// of the random matrices stopped with columns 1e-3 from orthogonal, and the
/// noiseless corners of a 100 × 100 × 99 box in one random pose in seven gave a
/// rotation up to 8e-5 rad off.)
#[inline(always)]
fn orthogonalise_columns<const I: usize, const J: usize>(b: &mut Columns, v: &mut Columns) -> f64 {
    let alpha = dot(&b[I], &b[I]);
    let beta = dot(&b[J], &b[J]);
    let gamma = dot(&b[I], &b[J]);
    let difference = beta - alpha;
    // Nothing to do when the columns are orthogonal to working precision, or when
    // the angle, ≈ |γ / (β − α)|, is below an ulp (the rotation would change
    // nothing but the rounding). Everything here is finite: the input was checked
    // and normalised.
    if gamma * gamma <= ORTHOGONALITY_TOLERANCE_SQUARED * alpha * beta
        || gamma.abs() <= f64::EPSILON * difference.abs()
        || gamma.abs() < NEGLIGIBLE
    {
        return 0.0;
    }
    let (c, s) = if gamma.abs() < SMALL_ANGLE * difference.abs() {
        // t = x − x³ + O(x⁵), x = γ / (β − α).
        let x = gamma / difference;
        let t = x * (1.0 - x * x);
        let c = 1.0 - 0.5 * t * t;
        (c, t * c)
    } else {
        // t = 2γ sgn(β − α) / (|β − α| + r), r = √((β − α)² + 4γ²), and
        // 1 + t² = 2r / k with k = |β − α| + r, so that c = k / √(2rk) and
        // s = 2γ sgn / √(2rk): one square root, then a root and a division in
        // parallel.
        let r = (difference * difference + 4.0 * gamma * gamma).sqrt();
        let k = difference.abs() + r;
        let m = 2.0 * r * k;
        let inverse_root = m.sqrt() * (1.0 / m);
        let signed_gamma = if difference < 0.0 { -gamma } else { gamma };
        (k * inverse_root, 2.0 * signed_gamma * inverse_root)
    };
    let swapped = difference > 0.0;
    let jacobi_sine = if swapped { 1.0 } else { s.abs() };
    let (c, s) = if swapped { (s, -c) } else { (c, s) };
    for columns in [&mut *b, &mut *v] {
        for row in 0..3 {
            let (x, y) = (columns[I][row], columns[J][row]);
            columns[I][row] = c * x - s * y;
            columns[J][row] = s * x + c * y;
        }
    }
    jacobi_sine
}

/// Two `f64` side by side: entry `k` of the Gram matrix's power and of the
/// adjugate's, squared together.
type Pair = [f64; 2];

#[inline(always)]
fn add2(a: Pair, b: Pair) -> Pair {
    [a[0] + b[0], a[1] + b[1]]
}

#[inline(always)]
fn mul2(a: Pair, b: Pair) -> Pair {
    [a[0] * b[0], a[1] * b[1]]
}

/// [`SQUARINGS`] squarings of two symmetric matrices at once, given by their upper
/// triangles (00, 01, 02, 11, 12, 22) lane by lane. Not inlined: on its own the
/// vectoriser keeps one matrix per lane, and each squaring is then a chain of one
/// multiplication and two additions with no shuffles.
#[inline(never)]
fn square_repeatedly(mut m: [Pair; 6]) -> [Pair; 6] {
    for _ in 0..SQUARINGS {
        let [a, b, c, d, e, f] = m;
        m = [
            add2(add2(mul2(a, a), mul2(b, b)), mul2(c, c)),
            add2(add2(mul2(a, b), mul2(b, d)), mul2(c, e)),
            add2(add2(mul2(a, c), mul2(b, e)), mul2(c, f)),
            add2(add2(mul2(b, b), mul2(d, d)), mul2(e, e)),
            add2(add2(mul2(b, c), mul2(d, e)), mul2(e, f)),
            add2(add2(mul2(c, c), mul2(e, e)), mul2(f, f)),
        ];
    }
    m
}

/// The dominant direction of a symmetric positive semi-definite power
/// `P ≈ λ v vᵀ` (upper triangle 00, 01, 02, 11, 12, 22), unnormalised: its
/// columns `pⱼ = λ vⱼ v` added with their signs aligned,
/// `x = p₀ ± p₁ ± p₂ = ±λ (|v₀| + |v₁| + |v₂|) v`, never shorter than `λ`.
///
/// `p₁` takes the sign of `P₀₁ = λ v₀ v₁` and `p₂` that of the running sum's
/// third entry, `λ (v₀ ± v₁) v₂`. A sign is unreliable only when its product
/// is at the level of rounding: then the column it sets is negligible beside
/// the sum (`v₀` tiny: `p₀` and the sign of `p₁` hardly matter) or the sum is
/// negligible beside the column, and nothing long can cancel. This replaces
/// picking the largest column: which column that is changes from one matrix to
/// the next, and the pick (compare, select, reload from memory) sat on the
/// critical path, about 5 % of the 32-pair rigid fit; the flips are bit
/// operations, the sums two vector additions.
#[inline(always)]
fn dominant_direction([a, b, c, d, e, f]: [f64; 6]) -> [f64; 3] {
    let aligned = |column: [f64; 3], sign_of: f64| {
        let sign = sign_of.to_bits() & SIGN_BIT;
        column.map(|entry| f64::from_bits(entry.to_bits() ^ sign))
    };
    let partial = add3(&[a, b, c], &aligned([b, d, e], b));
    add3(&partial, &aligned([c, e, f], partial[2]))
}

/// The sign bit of an `f64`.
const SIGN_BIT: u64 = 1 << 63;

#[inline(always)]
fn add3(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `3 Q` for the fixed rotation `Q = ⅓ [[−2, −1, 2], [2, −2, 1], [1, 2, 2]]` (the
/// quaternion (1, 1, 1, 3)/√12; every entry of magnitude at least ⅓, and small
/// integers, so that multiplying by it is exact but for one rounding per sum).
const GENERIC_TURN: Columns = [[-2.0, 2.0, 1.0], [-1.0, -2.0, 2.0], [2.0, 1.0, 2.0]];

/// The start of the sweeps: `V₀` (a rotation close to the right singular vectors
/// of `H`, the columns `h`) and `B₀ = H V₀`.
///
/// The power iteration of [`start_basis`] runs on `H̃ = H Q` for the fixed rotation
/// `Q` of [`GENERIC_TURN`], and `V₀ = Q Ṽ₀`. In the frame of `Q` the singular
/// vectors of the common, *special* inputs — frames with aligned axes, quarter and
/// half turns, which give an `H` that is nearly diagonal or a signed permutation —
/// have no small components, so no entry of the powers decays on its own into the
/// subnormal range (which would make that arithmetic a hundred times slower on
/// x86). `B₀ = H̃ Ṽ₀ / 3` comes straight from `H̃`, so `Q` costs one 3×3 product on
/// the critical path.
#[inline(always)]
fn start(h: &Columns) -> (Columns, Columns) {
    // Columns already orthogonal (a diagonal H, a signed permutation): V₀ = I, and
    // the decomposition is exact.
    let orthogonal = |i: usize, j: usize| {
        let gamma = dot(&h[i], &h[j]);
        gamma * gamma <= ORTHOGONALITY_TOLERANCE_SQUARED * dot(&h[i], &h[i]) * dot(&h[j], &h[j])
    };
    if orthogonal(0, 1) && orthogonal(0, 2) && orthogonal(1, 2) {
        return ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], *h);
    }
    let turned = [
        combine(h, &GENERIC_TURN[0]),
        combine(h, &GENERIC_TURN[1]),
        combine(h, &GENERIC_TURN[2]),
    ];
    let (basis, lengths) = start_basis(&turned);
    let factor = lengths.map(|inverse_length| inverse_length * (1.0 / 3.0));
    let v = [
        scale(&combine(&GENERIC_TURN, &basis[0]), factor[0]),
        scale(&combine(&GENERIC_TURN, &basis[1]), factor[1]),
        scale(&combine(&GENERIC_TURN, &basis[2]), factor[2]),
    ];
    let b = [
        scale(&combine(&turned, &basis[0]), factor[0]),
        scale(&combine(&turned, &basis[1]), factor[1]),
        scale(&combine(&turned, &basis[2]), factor[2]),
    ];
    (v, b)
}

/// A right-handed orthogonal basis close to the right singular vectors of `H`
/// (the columns `h`), the start of the Jacobi sweeps, with the reciprocal lengths
/// of its columns: `[v₁, v₂, v₃]` is the basis times the reciprocal lengths.
///
/// The columns are returned unnormalised so that the caller's products with them
/// run while the square roots of their lengths are still being taken (about 3 %
/// of the 32-pair fit off the critical path); it scales the products instead.
///
/// `v₁` is the dominant eigenvector of `G = HᵀH` and `v₃` the dominant eigenvector
/// of its adjugate `adj G = det(G) G⁻¹` (eigenvalues `λ₂λ₃, λ₁λ₃, λ₁λ₂`, so its
/// dominant one belongs to the *smallest* singular value, and for a rank-2 `H`
/// it is exactly of rank 1), both by power iteration: the 128th power by seven
/// squarings, its direction by [`dominant_direction`]. The two iterations run side by side. Each
/// matrix is first scaled to unit trace so that the 128th power neither
/// overflows nor underflows (see below). `v₂ = (y × x)/|y × x|` for the two powers'
/// dominant directions `x` and `y` (the direction of `y` orthogonalised against
/// `x`, crossed with `x`), and `v₃ ∝ x × (y × x)`.
///
/// Squaring `HᵀH` loses accuracy, but this only saves sweeps: the sweeps that
/// follow work on `H V₀` itself.
#[inline(always)]
fn start_basis(h: &Columns) -> (Columns, [f64; 3]) {
    // Upper triangles of symmetric matrices: 00, 01, 02, 11, 12, 22.
    let gram = [
        dot(&h[0], &h[0]),
        dot(&h[0], &h[1]),
        dot(&h[0], &h[2]),
        dot(&h[1], &h[1]),
        dot(&h[1], &h[2]),
        dot(&h[2], &h[2]),
    ];
    let [a, b, c, d, e, f] = gram;
    let adjugate = [
        d * f - e * e,
        c * e - b * f,
        b * e - c * d,
        a * f - c * c,
        b * c - a * e,
        a * d - b * b,
    ];
    // Scaled to unit trace: the largest eigenvalue is then in [1/3, 1], and its
    // 128th power in [8e-62, 1]. A reciprocal, not a power of two: a start need
    // not be exact, and the division is shorter on the critical path than the
    // exponent arithmetic. A trace so small that its reciprocal overflows (a
    // subnormal one, as for the adjugate of diag(1, 1e-160, 1e-160)) gives a
    // non-finite power, which the completion below handles.
    let scale_of = |m: &[f64; 6]| {
        let trace = m[0] + m[3] + m[5];
        if trace > 0.0 && trace.is_finite() {
            1.0 / trace
        } else {
            0.0
        }
    };
    let (gram_scale, adjugate_scale) = (scale_of(&gram), scale_of(&adjugate));
    let mut lanes = [[0.0; 2]; 6];
    for k in 0..6 {
        lanes[k] = [gram[k] * gram_scale, adjugate[k] * adjugate_scale];
    }
    let lanes = square_repeatedly(lanes);
    // The dominant direction of each power (not normalised) and its squared norm.
    let direction_of_lane = |lane: usize| {
        let column = dominant_direction(lanes.map(|entry| entry[lane]));
        (column, dot(&column, &column))
    };
    let ((x, nx), (y, ny)) = (direction_of_lane(0), direction_of_lane(1));
    if !(nx > 0.0 && nx.is_finite()) {
        return (
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            [1.0; 3],
        );
    }
    // v₂ ∝ w = y × x (y orthogonalised against x, crossed with x) and v₃ ∝ x × w:
    // the three lengths come from two roots and two divisions in parallel, not one
    // after the other. `|y × x|² > |x|² |y|² / 4` is `y` at least 30° from `x`;
    // with the scaling above the products stay normal.
    let w = cross(&y, &x);
    let nw = dot(&w, &w);
    if ny > 0.0 && ny.is_finite() && nw > 0.25 * (nx * ny) {
        let (inverse_x, inverse_w) = (nx.sqrt() * (1.0 / nx), nw.sqrt() * (1.0 / nw));
        return (
            [x, w, cross(&x, &w)],
            [inverse_x, inverse_w, inverse_x * inverse_w],
        );
    }
    // y (nearly) along x happens only when the adjugate vanishes (rank 1) or the
    // start is meaningless anyway: then any completion.
    let v1 = scale(&x, nx.sqrt() * (1.0 / nx));
    let v3 = any_unit_orthogonal_to(&v1);
    ([v1, cross(&v3, &v1), v3], [1.0; 3])
}

/// Sorts the columns of `B` by decreasing norm, applying the same permutation to
/// `V`; each swap negates one column so that `det V` stays +1 (a quarter turn) and
/// `B = H V` still holds. Returns the sorted squared norms.
#[inline(always)]
fn sort_columns_by_norm(b: &mut Columns, v: &mut Columns) -> [f64; 3] {
    let mut norms = [dot(&b[0], &b[0]), dot(&b[1], &b[1]), dot(&b[2], &b[2])];
    let mut order = |i: usize, j: usize| {
        if norms[i] < norms[j] {
            norms.swap(i, j);
            for matrix in [&mut *b, &mut *v] {
                let moved = matrix[i];
                matrix[i] = matrix[j];
                matrix[j] = [-moved[0], -moved[1], -moved[2]];
            }
        }
    };
    order(0, 1);
    order(1, 2);
    order(0, 1);
    norms
}

/// A unit vector orthogonal to the unit vector `u` (for a rank-1 `H`, where any is
/// optimal): `u` crossed with the coordinate axis it is least aligned with.
#[inline(always)]
fn any_unit_orthogonal_to(u: &[f64; 3]) -> [f64; 3] {
    let (ax, ay, az) = (u[0].abs(), u[1].abs(), u[2].abs());
    let axis = if ax <= ay && ax <= az {
        [1.0, 0.0, 0.0]
    } else if ay <= az {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let w = cross(u, &axis);
    scale(&w, 1.0 / dot(&w, &w).sqrt())
}

/// `(e, [2^a, 2^b])` with `2^a · 2^b = 2^−e` and `largest · 2^−e ∈ [1, 2)`; the
/// factor is split in two so that each part is a normal `f64` even for subnormal
/// or huge `largest` (positive and finite).
#[inline(always)]
fn normalising_power_of_two(largest: f64) -> (i32, [f64; 2]) {
    let bits = largest.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let exponent = if biased == 0 {
        // Subnormal: the exponent of its leading bit.
        let mantissa = bits & ((1u64 << 52) - 1);
        -1022 - (mantissa.leading_zeros() as i32 - 11)
    } else {
        biased - 1023
    };
    let first = -exponent / 2;
    (exponent, [exp2i(first), exp2i(-exponent - first)])
}

/// `2^k` for `k` in the normal range `[-1022, 1023]`, exactly.
#[inline(always)]
fn exp2i(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

#[inline(always)]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn scale(a: &[f64; 3], factor: f64) -> [f64; 3] {
    [a[0] * factor, a[1] * factor, a[2] * factor]
}

#[inline(always)]
fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `Σₘ columns[m] · weights[m]`: the matrix (given by its columns) times a vector.
#[inline(always)]
fn combine(columns: &Columns, weights: &[f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for r in 0..3 {
        out[r] =
            columns[0][r] * weights[0] + columns[1][r] * weights[1] + columns[2][r] * weights[2];
    }
    out
}

#[inline(always)]
fn matrix_from_columns(c: &Columns) -> Matrix3 {
    Matrix3::new(
        c[0][0], c[1][0], c[2][0], c[0][1], c[1][1], c[2][1], c[0][2], c[1][2], c[2][2],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_of_two_normalisation_covers_the_range() {
        for &x in &[
            1.0,
            1.5,
            2.0,
            3.0,
            1e-300,
            5e-324,
            1e-310,
            1e300,
            f64::MAX,
            0.75,
        ] {
            let (e, [a, b]) = normalising_power_of_two(x);
            let scaled = x * a * b;
            assert!((1.0..2.0).contains(&scaled), "{x}: {scaled}");
            assert_eq!(scaled * exp2i(e / 2) * exp2i(e - e / 2), x);
        }
    }

    #[test]
    fn scaled_and_unscaled_paths_give_the_same_bits() {
        // Each matrix at 2^k for k on both sides of the 2^±60 window: inside it the
        // matrix is decomposed as it is, outside it is first scaled into [1, 2).
        // Powers of two are exact, so every copy gives the same rotation factors
        // and the same singular values up to the power of two.
        let generic = Matrix3::new(1.75, -0.3, 0.2, 0.4, 1.1, -0.9, -0.25, 0.6, 0.8);
        let mirror = generic * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let (a, b) = (Vector3::new(0.3, -1.2, 0.7), Vector3::new(0.9, 0.4, -0.5));
        let rank_two = Matrix3::from_columns(&[a, b, a * 0.5 - b * 0.25]);
        let rank_one = a * b.transpose();
        let nearly_diagonal = Matrix3::new(3.0, 1e-9, 0.0, -2e-9, 2.0, 1e-12, 0.0, 0.0, -1.0);
        let mut paths = [0usize; 2];
        for h in [generic, mirror, rank_two, rank_one, nearly_diagonal] {
            let reference = SignedSvd::new(&h);
            let largest = h.abs().max();
            for k in -66..=66 {
                let factor = 2f64.powi(k);
                let inside = (1.0 / UNSCALED_RANGE..UNSCALED_RANGE).contains(&(largest * factor));
                paths[usize::from(inside)] += 1;
                let svd = SignedSvd::new(&(h * factor));
                assert_eq!(svd.u, reference.u, "{h} at 2^{k}");
                assert_eq!(svd.v, reference.v, "{h} at 2^{k}");
                let expected = reference.signed_singular_values.map(|sigma| sigma * factor);
                assert_eq!(svd.signed_singular_values, expected, "{h} at 2^{k}");
            }
        }
        assert!(paths[0] >= 40 && paths[1] >= 500, "{paths:?}");
    }

    #[test]
    fn a_block_below_the_guard_stays_backward_stable_in_any_unit() {
        // A block of singular values 1e-60 σ₁: here the absolute guard can skip a
        // rotation in one unit and not in another (module docs, step 1), so only
        // backward stability is promised: every entry but the dominant one
        // reproduced to 4e-50 σ₁, that one to the rounding of σ₁ (10 ε σ₁), with
        // rotations for U and V.
        let block = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1e-60, 0.5e-60, 0.0, -0.25e-60, 0.75e-60);
        for k in -62..=62 {
            let h = block * 2f64.powi(k);
            let svd = SignedSvd::new(&h);
            let sigma1 = svd.signed_singular_values[0];
            let error = (svd.recompose() - h).abs();
            assert!(error.max() <= 10.0 * f64::EPSILON * sigma1, "2^{k}");
            // The block and the entries coupling it to the rest: nothing of σ₁
            // leaks in.
            let mut off_dominant = error;
            off_dominant[(0, 0)] = 0.0;
            assert!(
                off_dominant.max() <= 4e-50 * sigma1,
                "2^{k}: {off_dominant:e}"
            );
            for factor in [svd.u, svd.v] {
                assert!((factor.transpose() * factor - Matrix3::identity()).norm() < 1e-15);
                assert!((factor.determinant() - 1.0).abs() < 1e-15);
            }
            let [s1, s2, s3] = svd.signed_singular_values;
            assert!(s1 >= s2 && s2 >= s3.abs(), "2^{k}: {s1} {s2} {s3}");
        }
    }

    #[test]
    fn singular_values_stay_ordered_when_the_small_ones_underflow() {
        // Columns (1, 0.1, 0), (0, t, 0), (0, 0.3 t, t) with t so small that t² is
        // zero: an arbitrary u₂ was taken, and σ₃ = u₃ · b₃ used to come out as
        // -t with σ₂ = 0, a reflection that is not there (det H > 0).
        for t in [1e-140, 1e-150, 1e-160, 1e-170] {
            for k in [-60, 0, 59] {
                let h = Matrix3::new(1.0, 0.0, 0.0, 0.1, t, 0.3 * t, 0.0, 0.0, t) * 2f64.powi(k);
                let svd = SignedSvd::new(&h);
                let [s1, s2, s3] = svd.signed_singular_values;
                assert!(s1 >= s2 && s2 >= s3.abs(), "t = {t}, 2^{k}: {s1} {s2} {s3}");
                assert!(
                    s3 >= 0.0,
                    "t = {t}, 2^{k}: a reflection claimed for det H > 0"
                );
                assert!(
                    (svd.recompose() - h).abs().max() <= 1e-15 * s1,
                    "t = {t}, 2^{k}"
                );
            }
        }
    }

    #[test]
    fn zero_and_non_finite() {
        let zero = SignedSvd::new(&Matrix3::zeros());
        assert_eq!(zero.proper_rotation(), Rotation3::identity());
        assert_eq!(zero.singular_values(), [0.0; 3]);
        let mut bad = Matrix3::identity();
        bad[(1, 2)] = f64::NAN;
        let nan = SignedSvd::new(&bad);
        assert_eq!(nan.proper_rotation(), Rotation3::identity());
        assert!(nan.singular_values().iter().all(|s| s.is_nan()));
        bad[(1, 2)] = f64::INFINITY;
        assert!(SignedSvd::new(&bad).singular_values()[0].is_nan());
        bad[(1, 2)] = f64::NEG_INFINITY;
        assert!(SignedSvd::new(&bad).singular_values()[0].is_nan());
    }

    #[test]
    fn start_is_a_rotation_even_for_degenerate_input() {
        for h in [
            [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]],
            [[1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [-1.0, -1.0, -1.0]],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ] {
            let (basis, lengths) = start_basis(&h);
            let v = matrix_from_columns(&[0, 1, 2].map(|k| scale(&basis[k], lengths[k])));
            assert!(
                (v.transpose() * v - Matrix3::identity()).norm() < 1e-15,
                "{v}"
            );
            assert!((v.determinant() - 1.0).abs() < 1e-15);
        }
    }
}
