//! [`choose_layout`]: where to put the k registration points so that the error
//! where the robot works is small.
//!
//! Given candidate locations, an isotropic FLE, the number of points `k` (3 to 10)
//! and the region where the robot will work, choose the `k` candidates whose
//! predicted TRE ([`IsotropicLayout`]) over the region is smallest:
//! - [`Objective::Mean`]: the RMS over the region, `√(mean TRE²)`, in O(1) per
//!   layout from the region's moments;
//! - [`Objective::Worst`]: the largest TRE at a region point, O(region) per layout.
//!
//! The search is exhaustive while the number of layouts times the cost of one is
//! within [`EXHAUSTIVE_BUDGET`], and otherwise greedy (the best first triple from a
//! sample, then the best point to add, one at a time) followed by exchange passes
//! (swap a chosen point for an unchosen one while that improves the objective),
//! which finds a local optimum, not always the global one. Both run in parallel
//! with rayon and break ties by the smaller candidate index, so the choice is the
//! same on any number of threads.

use framereg_core::Point3;
use rayon::prelude::*;
use serde::Serialize;

use crate::error::UncertaintyError;
use crate::isotropic_layout::{IsotropicLayout, RegionMoments};

/// Layouts × cost per layout (1 for the mean, the region's size for the worst)
/// up to which the search is exhaustive.
pub const EXHAUSTIVE_BUDGET: f64 = 4e8;

/// What to minimise over the region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// The RMS TRE over the region's points.
    Mean,
    /// The largest TRE at a region point.
    Worst,
}

/// How the layout was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Search {
    /// Every layout was scored.
    Exhaustive,
    /// Greedy construction and exchange passes (a local optimum).
    GreedyExchange,
}

/// The predicted error of a layout over the region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegionError {
    /// RMS of the TRE over the region's points.
    pub mean: f64,
    /// The largest TRE at a region point.
    pub worst: f64,
}

/// A chosen layout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Placement {
    /// The chosen candidates' indices, ascending.
    pub chosen: Vec<usize>,
    /// Their predicted error over the region.
    pub error: RegionError,
    /// How they were found.
    pub search: Search,
    /// Layouts scored.
    pub layouts_scored: u64,
}

/// The predicted error of the layout `points` over `region` (`None` for a
/// degenerate layout).
///
/// ```
/// use framereg_core::Point3;
/// use framereg_uncertainty::region_error;
/// let small = [Point3::new(0.0, 0.0, 0.0), Point3::new(150.0, 0.0, 0.0), Point3::new(0.0, 150.0, 0.0)];
/// let large = small.map(|p| p * 2.0);
/// let region: Vec<Point3> = (0..10).map(|i| Point3::new(400.0 + 50.0 * i as f64, 300.0, 200.0)).collect();
/// let (small, large) = (region_error(&small, 0.5, &region).unwrap(), region_error(&large, 0.5, &region).unwrap());
/// assert!(large.worst < small.worst && large.mean < small.mean);
/// ```
pub fn region_error(points: &[Point3], fle: f64, region: &[Point3]) -> Option<RegionError> {
    let layout = IsotropicLayout::new(points, fle)?;
    let moments = RegionMoments::of(region)?;
    Some(RegionError {
        mean: layout.region_mean_square(&moments).sqrt(),
        worst: worst_mean_square(&layout, region).sqrt(),
    })
}

fn worst_mean_square(layout: &IsotropicLayout, region: &[Point3]) -> f64 {
    region
        .iter()
        .map(|y| layout.mean_square(y))
        .fold(0.0, f64::max)
}

/// The score (a mean square) of the layout of candidate indices `chosen`;
/// infinite when degenerate.
struct Scorer<'a> {
    candidates: &'a [Point3],
    region: &'a [Point3],
    moments: RegionMoments,
    fle: f64,
    objective: Objective,
}

impl Scorer<'_> {
    fn score(&self, chosen: &[usize], scratch: &mut Vec<Point3>) -> f64 {
        scratch.clear();
        scratch.extend(chosen.iter().map(|&i| self.candidates[i]));
        match IsotropicLayout::new(scratch, self.fle) {
            None => f64::INFINITY,
            Some(layout) => match self.objective {
                Objective::Mean => layout.region_mean_square(&self.moments),
                Objective::Worst => worst_mean_square(&layout, self.region),
            },
        }
    }

    fn cost(&self) -> f64 {
        match self.objective {
            Objective::Mean => 1.0,
            Objective::Worst => self.region.len() as f64,
        }
    }
}

/// `C(n, k)` as a float (no overflow).
fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The better of two (score, layout) pairs: lower score, then the
/// lexicographically smaller layout.
fn better(a: (f64, Vec<usize>), b: (f64, Vec<usize>)) -> (f64, Vec<usize>) {
    match a.0.total_cmp(&b.0) {
        std::cmp::Ordering::Less => a,
        std::cmp::Ordering::Greater => b,
        std::cmp::Ordering::Equal => {
            if a.1 <= b.1 {
                a
            } else {
                b
            }
        }
    }
}

/// Chooses `k` of `candidates` for the smallest predicted error over `region`
/// (see the module docs).
///
/// # Errors
/// [`UncertaintyError::InvalidPlacement`] for `k` outside 3..=10, fewer candidates
/// than `k`, an empty region, a non-finite point or FLE, or when every layout is
/// degenerate (all candidates on a line).
///
/// ```
/// use framereg_core::Point3;
/// use framereg_uncertainty::{Objective, choose_layout};
/// let candidates: Vec<Point3> = (0..6).flat_map(|i| (0..6).map(move |j| Point3::new(100.0 * i as f64, 100.0 * j as f64, 0.0))).collect();
/// let region = [Point3::new(250.0, 250.0, 100.0)];
/// let placement = choose_layout(&candidates, 3, 0.5, &region, Objective::Worst)?;
/// assert_eq!(placement.chosen.len(), 3);
/// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
/// ```
pub fn choose_layout(
    candidates: &[Point3],
    k: usize,
    fle: f64,
    region: &[Point3],
    objective: Objective,
) -> Result<Placement, UncertaintyError> {
    choose_layout_within(candidates, k, fle, region, objective, EXHAUSTIVE_BUDGET)
}

/// [`choose_layout`] with another exhaustive budget (layouts × cost per layout):
/// 0 always runs greedy plus exchange, `f64::INFINITY` always the exhaustive
/// search.
///
/// # Errors
/// As [`choose_layout`].
pub fn choose_layout_within(
    candidates: &[Point3],
    k: usize,
    fle: f64,
    region: &[Point3],
    objective: Objective,
    budget: f64,
) -> Result<Placement, UncertaintyError> {
    let invalid = |reason: String| Err(UncertaintyError::InvalidPlacement { reason });
    if !(3..=10).contains(&k) {
        return invalid(format!("k = {k}: choose 3 to 10 points"));
    }
    if candidates.len() < k {
        return invalid(format!("{} candidates for k = {k}", candidates.len()));
    }
    if !(fle.is_finite() && fle > 0.0) {
        return invalid(format!("the FLE {fle} must be a positive number"));
    }
    if let Some(i) = candidates
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        return invalid(format!("candidate {i} is not finite"));
    }
    if let Some(i) = region.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return invalid(format!("region point {i} is not finite"));
    }
    let Some(moments) = RegionMoments::of(region) else {
        return invalid("the region has no points".to_string());
    };
    let scorer = Scorer {
        candidates,
        region,
        moments,
        fle,
        objective,
    };
    let n = candidates.len();
    let layouts = binomial(n, k);
    let (best, search, scored) = if layouts * scorer.cost() <= budget {
        let best = exhaustive(&scorer, n, k);
        (best, Search::Exhaustive, layouts as u64)
    } else {
        let (best, scored) = greedy_exchange(&scorer, n, k);
        (best, Search::GreedyExchange, scored)
    };
    let (score, mut chosen) = best;
    if !score.is_finite() {
        return invalid("every layout is degenerate (the candidates lie on a line)".to_string());
    }
    chosen.sort_unstable();
    let points: Vec<Point3> = chosen.iter().map(|&i| candidates[i]).collect();
    let error = region_error(&points, fle, region).ok_or(UncertaintyError::Degenerate)?;
    Ok(Placement {
        chosen,
        error,
        search,
        layouts_scored: scored,
    })
}

/// Every `k`-subset, in parallel over the first index.
fn exhaustive(scorer: &Scorer<'_>, n: usize, k: usize) -> (f64, Vec<usize>) {
    (0..=n - k)
        .into_par_iter()
        .map(|first| {
            let mut chosen = Vec::with_capacity(k);
            chosen.push(first);
            let mut scratch = Vec::with_capacity(k);
            let mut best = (f64::INFINITY, Vec::new());
            extend(scorer, n, k, &mut chosen, &mut scratch, &mut best);
            best
        })
        .reduce(|| (f64::INFINITY, Vec::new()), better)
}

/// Depth-first over the subsets extending `chosen` with larger indices.
fn extend(
    scorer: &Scorer<'_>,
    n: usize,
    k: usize,
    chosen: &mut Vec<usize>,
    scratch: &mut Vec<Point3>,
    best: &mut (f64, Vec<usize>),
) {
    if chosen.len() == k {
        let score = scorer.score(chosen, scratch);
        if score < best.0 || (score == best.0 && (best.1.is_empty() || *chosen < best.1)) {
            *best = (score, chosen.clone());
        }
        return;
    }
    let start = chosen.last().map_or(0, |&last| last + 1);
    let remaining = k - chosen.len();
    for next in start..=n - remaining {
        chosen.push(next);
        extend(scorer, n, k, chosen, scratch, best);
        chosen.pop();
    }
}

/// Greedy construction then exchange passes.
fn greedy_exchange(scorer: &Scorer<'_>, n: usize, k: usize) -> ((f64, Vec<usize>), u64) {
    let mut scored = 0_u64;
    // The first triple: exhaustive over an evenly spaced sample of at most 60
    // candidates (34 220 triples).
    let stride = n.div_ceil(60).max(1);
    let sample: Vec<usize> = (0..n).step_by(stride).collect();
    let mut best_triple = (f64::INFINITY, Vec::new());
    let sampled: Vec<Point3> = sample.iter().map(|&i| scorer.candidates[i]).collect();
    let sub = Scorer {
        candidates: &sampled,
        region: scorer.region,
        moments: scorer.moments,
        fle: scorer.fle,
        objective: scorer.objective,
    };
    if sample.len() >= 3 {
        let (score, local) = exhaustive(&sub, sample.len(), 3);
        scored += binomial(sample.len(), 3) as u64;
        best_triple = (score, local.iter().map(|&i| sample[i]).collect());
    }
    let mut chosen = best_triple.1;
    if chosen.len() < 3 {
        chosen = vec![0, n / 2, n - 1];
    }
    // Add the best point, one at a time.
    while chosen.len() < k {
        let (score, next) = best_addition(scorer, &chosen, n);
        scored += (n - chosen.len()) as u64;
        if !score.is_finite() {
            break;
        }
        chosen.push(next);
    }
    let mut current = scorer.score(&chosen, &mut Vec::new());
    // Exchange passes.
    for _ in 0..50 {
        let mut improved = false;
        for slot in 0..chosen.len() {
            let (score, replacement) = best_swap(scorer, &chosen, slot, n);
            scored += (n - chosen.len()) as u64;
            if score < current {
                chosen[slot] = replacement;
                current = score;
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
    ((current, chosen), scored)
}

/// The best candidate to add to `chosen`.
fn best_addition(scorer: &Scorer<'_>, chosen: &[usize], n: usize) -> (f64, usize) {
    (0..n)
        .into_par_iter()
        .filter(|i| !chosen.contains(i))
        .map_init(
            || (Vec::new(), Vec::new()),
            |(layout, scratch): &mut (Vec<usize>, Vec<Point3>), i| {
                layout.clear();
                layout.extend_from_slice(chosen);
                layout.push(i);
                (scorer.score(layout, scratch), i)
            },
        )
        .reduce(|| (f64::INFINITY, usize::MAX), min_by_score)
}

/// The best replacement of `chosen[slot]`.
fn best_swap(scorer: &Scorer<'_>, chosen: &[usize], slot: usize, n: usize) -> (f64, usize) {
    (0..n)
        .into_par_iter()
        .filter(|i| !chosen.contains(i))
        .map_init(
            || (Vec::new(), Vec::new()),
            |(layout, scratch): &mut (Vec<usize>, Vec<Point3>), i| {
                layout.clear();
                layout.extend_from_slice(chosen);
                layout[slot] = i;
                (scorer.score(layout, scratch), i)
            },
        )
        .reduce(|| (f64::INFINITY, usize::MAX), min_by_score)
}

fn min_by_score(a: (f64, usize), b: (f64, usize)) -> (f64, usize) {
    match a.0.total_cmp(&b.0) {
        std::cmp::Ordering::Less => a,
        std::cmp::Ordering::Greater => b,
        std::cmp::Ordering::Equal => {
            if a.1 <= b.1 {
                a
            } else {
                b
            }
        }
    }
}

/// The paper's naive layout: an isosceles right triangle with legs of `leg`,
/// the right angle at the origin of the candidates' frame, in its XY plane
/// (Marvel & Van Wyk's "Short Hand", 150 mm, and "Long Hand", 300 mm).
///
/// ```
/// use framereg_uncertainty::paper_triangle;
/// let seats = paper_triangle(300.0);
/// assert_eq!(seats[1].x, 300.0);
/// ```
pub fn paper_triangle(leg: f64) -> [Point3; 3] {
    [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(leg, 0.0, 0.0),
        Point3::new(0.0, leg, 0.0),
    ]
}
