//! The same-run ratio timer: how much slower is one piece of code than its
//! baseline, measured so that a busy machine does not move the answer.
//!
//! Criterion times each benchmark on its own, minutes apart; on a shared
//! machine the load in between can move a ratio of two of its estimates by
//! tens of percent. [`RatioTimer`] instead interleaves the two: each round
//! times a batch of calls of `a`, then a batch of `b`, and keeps the fastest
//! time per call of each over all rounds. Interference only ever adds time, so
//! the minimum is the least disturbed estimate, and whatever else the machine
//! is doing slows both sides of the same round alike.
//!
//! The benches print these ratios after their criterion groups (`ratio ...`
//! lines); the README quotes them and `BENCHMARKS.md` keeps their history.

use std::time::Instant;

/// Times two closures against each other in interleaved rounds (see the
/// module docs).
///
/// # Example
///
/// ```
/// use framereg_bench::ratio_timer::RatioTimer;
/// use std::hint::black_box;
///
/// let data: Vec<f64> = (0..10_000).map(f64::from).collect();
/// let timing = RatioTimer::new(5).compare(
///     (10, || {
///         black_box(data.iter().map(|x| x.sqrt()).sum::<f64>());
///     }),
///     (10, || {
///         black_box(data[..100].iter().sum::<f64>());
///     }),
/// );
/// assert!(timing.a_micros > 0.0 && timing.b_micros >= 0.0);
/// println!("{:.1} x", timing.ratio());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RatioTimer {
    rounds: usize,
}

/// The fastest time per call of each side of a [`RatioTimer::compare`], in
/// microseconds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PairedTiming {
    /// The fastest time of one call of `a` over the rounds (µs).
    pub a_micros: f64,
    /// The fastest time of one call of `b` over the rounds (µs).
    pub b_micros: f64,
}

impl RatioTimer {
    /// A timer of `rounds` interleaved rounds. More rounds give the minimum
    /// more chances to find a quiet moment; a few tens are typical.
    ///
    /// # Panics
    ///
    /// If `rounds` is zero (a programming error: nothing would be timed).
    ///
    /// # Example
    ///
    /// ```
    /// use framereg_bench::ratio_timer::RatioTimer;
    ///
    /// let timer = RatioTimer::new(40);
    /// assert_eq!(timer.rounds(), 40);
    /// ```
    pub fn new(rounds: usize) -> Self {
        assert!(rounds > 0, "a ratio timer needs at least one round");
        Self { rounds }
    }

    /// The number of rounds.
    pub fn rounds(&self) -> usize {
        self.rounds
    }

    /// The fastest time per call of `a` and of `b`, each given with its batch
    /// size (calls per timed batch: enough that one batch lasts well above the
    /// clock's resolution). Every round calls `a` `batch_a` times, then `b`
    /// `batch_b` times, in that order.
    ///
    /// # Panics
    ///
    /// If a batch size is zero (a programming error).
    pub fn compare(
        &self,
        (batch_a, mut a): (usize, impl FnMut()),
        (batch_b, mut b): (usize, impl FnMut()),
    ) -> PairedTiming {
        assert!(
            batch_a > 0 && batch_b > 0,
            "a batch needs at least one call, got {batch_a} and {batch_b}"
        );
        let (mut best_a, mut best_b) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..self.rounds {
            best_a = best_a.min(micros_per_call(batch_a, &mut a));
            best_b = best_b.min(micros_per_call(batch_b, &mut b));
        }
        PairedTiming {
            a_micros: best_a,
            b_micros: best_b,
        }
    }
}

impl PairedTiming {
    /// `a`'s time over `b`'s: how many times slower `a` is (infinite when `b`
    /// took no measurable time).
    ///
    /// # Example
    ///
    /// ```
    /// use framereg_bench::ratio_timer::PairedTiming;
    ///
    /// let timing = PairedTiming { a_micros: 30.0, b_micros: 2.0 };
    /// assert_eq!(timing.ratio(), 15.0);
    /// ```
    pub fn ratio(&self) -> f64 {
        self.a_micros / self.b_micros
    }
}

/// The time per call (µs) of one batch of `batch` calls of `f`. Called through
/// `dyn`, so the closure is not inlined into the loop and merged across calls:
/// each call costs what a caller through a function pointer would pay (a few
/// nanoseconds at most), as when this loop was hand-rolled in the benches.
fn micros_per_call(batch: usize, f: &mut dyn FnMut()) -> f64 {
    let start = Instant::now();
    for _ in 0..batch {
        f();
    }
    start.elapsed().as_secs_f64() * 1e6 / batch as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::time::Duration;

    /// Spins until `duration` has passed (sleeping may overshoot a lot, never
    /// undershoot; spinning keeps the lower bound exact too).
    fn spin(duration: Duration) {
        let start = Instant::now();
        while start.elapsed() < duration {
            std::hint::spin_loop();
        }
    }

    #[test]
    fn rounds_interleave_a_batch_of_a_then_a_batch_of_b() {
        let log = RefCell::new(String::new());
        RatioTimer::new(3).compare(
            (2, || log.borrow_mut().push('a')),
            (1, || log.borrow_mut().push('b')),
        );
        assert_eq!(log.into_inner(), "aabaabaab");
    }

    #[test]
    fn each_side_is_at_least_as_long_as_one_call_takes() {
        let timing = RatioTimer::new(5).compare(
            (2, || spin(Duration::from_micros(300))),
            (4, || spin(Duration::from_micros(30))),
        );
        // A call can be slowed by the machine but never sped up.
        assert!(timing.a_micros >= 300.0, "{timing:?}");
        assert!(timing.b_micros >= 30.0, "{timing:?}");
        assert!(timing.a_micros.is_finite() && timing.b_micros.is_finite());
        assert_eq!(timing.ratio(), timing.a_micros / timing.b_micros);
    }

    #[test]
    #[should_panic(expected = "at least one round")]
    fn zero_rounds_is_a_programming_error() {
        let _ = RatioTimer::new(0);
    }

    #[test]
    #[should_panic(expected = "a batch needs at least one call, got 0 and 1")]
    fn an_empty_batch_is_a_programming_error() {
        RatioTimer::new(1).compare((0, || {}), (1, || {}));
    }
}
