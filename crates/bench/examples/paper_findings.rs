//! How often the digital twin reproduces the paper's findings: the `paper`
//! study over many seeds (each seed a new cell: robots, plate, sites and
//! measurements all drawn anew).
//!
//! ```text
//! cargo run --release -p framereg-bench --features evaluation --example paper_findings -- 50
//! ```
//!
//! For each seed it counts, on the paper's four cases (three-point on
//! short-hand, long-hand and cop, and the element-wise average): the pairs of
//! R1's cases that differ significantly (KS, α = 0.05; the paper: none);
//! whether R2's Long Hand has the lowest mean error (the paper: yes) and
//! whether it differs significantly from Short Hand (the paper: yes); and
//! the Pearson correlation of R1's Short Hand error with distance (the paper:
//! growing). At the end: each case's mean error over the seeds, and how many
//! seeds found each pair of cases significantly different.

use framereg_bench::evaluation::{StudyConfig, run_builtin};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seeds: u64 = std::env::args().nth(1).map_or(Ok(20), |n| n.parse())?;
    let config = StudyConfig::paper();
    let cases = [
        "short-hand/three-point",
        "long-hand/three-point",
        "cop/three-point",
        "average/elementwise",
    ];
    let (mut r1_none, mut r2_long_best, mut r2_short_long, mut r1_grows, mut r2_grows) =
        (0, 0, 0, 0, 0);
    let robots = ["R1", "R2"];
    let mut mean_sum = [[0.0f64; 4]; 2];
    let mut pair_count = [[[0usize; 4]; 4]; 2];
    println!(
        "seed  R1 significant pairs  R2 best case            R2 short vs long p  R1 r(distance)  R2 r(distance)"
    );
    for seed in 1..=seeds {
        let results = run_builtin("paper", seed, &config)?;
        let significant = results
            .ks
            .iter()
            .filter(|k| {
                k.robot == "R1"
                    && cases.contains(&k.a.as_str())
                    && cases.contains(&k.b.as_str())
                    && k.significant
            })
            .count();
        let r2: Vec<_> = results.results.iter().filter(|r| r.robot == "R2").collect();
        let best = r2
            .iter()
            .min_by(|a, b| a.translation.mean.total_cmp(&b.translation.mean))
            .map(|r| r.key())
            .unwrap_or_default();
        let short_long = results
            .ks_between("R2", cases[0], cases[1])
            .map_or(f64::NAN, |k| k.pvalue);
        let pearson = |robot: &str| {
            results
                .find(robot, "short-hand", "three-point")
                .and_then(|r| r.correlation_with_distance.pearson)
                .unwrap_or(f64::NAN)
        };
        for (r, robot) in robots.iter().enumerate() {
            for (i, a) in cases.iter().enumerate() {
                let (case, method) = a.split_once('/').unwrap_or((a, ""));
                mean_sum[r][i] += results
                    .find(robot, case, method)
                    .map_or(f64::NAN, |x| x.translation.mean);
                for (j, b) in cases.iter().enumerate().skip(i + 1) {
                    let significant = results
                        .ks_between(robot, a, b)
                        .is_some_and(|k| k.significant);
                    pair_count[r][i][j] += usize::from(significant);
                }
            }
        }
        r1_none += usize::from(significant == 0);
        r2_long_best += usize::from(best == cases[1]);
        r2_short_long += usize::from(short_long < 0.05);
        r1_grows += usize::from(pearson("R1") > 0.5);
        r2_grows += usize::from(pearson("R2") > 0.5);
        println!(
            "{seed:>4}  {significant:>20}  {best:<22}  {short_long:>18.4}  {:>14.3}  {:>14.3}",
            pearson("R1"),
            pearson("R2")
        );
    }
    println!(
        "\nof {seeds} seeds: R1 no significant pair {r1_none}; R2 long-hand best {r2_long_best}; \
         R2 short vs long significant {r2_short_long}; R1 error grows with distance (r > 0.5) {r1_grows}; \
         R2 too {r2_grows}"
    );
    for (r, robot) in robots.iter().enumerate() {
        let means: Vec<String> = cases
            .iter()
            .zip(&mean_sum[r])
            .map(|(case, sum)| format!("{case} {:.2}", sum / seeds as f64))
            .collect();
        println!(
            "{robot} mean translation error over the seeds, mm: {}",
            means.join(", ")
        );
        for (i, a) in cases.iter().enumerate() {
            for (j, b) in cases.iter().enumerate().skip(i + 1) {
                println!(
                    "{robot} {a} vs {b}: significant in {} of {seeds}",
                    pair_count[r][i][j]
                );
            }
        }
    }
    Ok(())
}
