//! The paper's published figures (Marvel & Van Wyk, Table I), to print beside
//! a reproduction.

/// One row of Table I: mean and standard deviation over the 32 sites.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishedRow {
    /// `"R1"` or `"R2"`.
    pub robot: &'static str,
    /// The case, as the harness names it (`"short-hand"`, `"long-hand"`,
    /// `"cop"`, `"average"`).
    pub case: &'static str,
    /// Translation error mean, mm.
    pub translation_mean_mm: f64,
    /// Translation error standard deviation, mm.
    pub translation_std_mm: f64,
    /// Orientation error mean, degrees.
    pub rotation_mean_deg: f64,
    /// Orientation error standard deviation, degrees.
    pub rotation_std_deg: f64,
}

const fn row(robot: &'static str, case: &'static str, t: [f64; 2], r: [f64; 2]) -> PublishedRow {
    PublishedRow {
        robot,
        case,
        translation_mean_mm: t[0],
        translation_std_mm: t[1],
        rotation_mean_deg: r[0],
        rotation_std_deg: r[1],
    }
}

/// Table I of the paper, in its order (R1 and R2 per case).
pub const TABLE_I: [PublishedRow; 8] = [
    row("R1", "short-hand", [8.824, 4.851], [1.566, 0.797]),
    row("R2", "short-hand", [4.639, 1.226], [0.893, 0.585]),
    row("R1", "long-hand", [11.478, 6.242], [1.684, 0.992]),
    row("R2", "long-hand", [2.711, 0.943], [0.744, 0.443]),
    row("R1", "cop", [9.771, 5.274], [1.568, 0.878]),
    row("R2", "cop", [3.011, 1.105], [0.773, 0.448]),
    row("R1", "average", [10.000, 4.822], [1.515, 0.895]),
    row("R2", "average", [3.198, 1.064], [0.786, 0.492]),
];

/// The published row of `robot` and `case`, if the paper has one.
///
/// ```
/// let row = framereg_bench::evaluation::paper_table::published("R2", "long-hand").unwrap();
/// assert_eq!(row.translation_mean_mm, 2.711);
/// ```
pub fn published(robot: &str, case: &str) -> Option<PublishedRow> {
    TABLE_I
        .iter()
        .find(|row| row.robot == robot && row.case == case)
        .copied()
}

/// One verification seat of Tables II–III: the Long Hand registration's
/// self-reported errors at the seat, per robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishedSeat {
    /// The seat, 1-based, in the paper's order.
    pub seat: usize,
    /// Its distance from the world origin, mm.
    pub distance_mm: f64,
    /// R1: translation error (mm) and rotation error (degrees).
    pub r1: [f64; 2],
    /// R2: translation error (mm) and rotation error (degrees).
    pub r2: [f64; 2],
}

/// Tables II–III of the paper (the Long Hand registrations).
pub const TABLES_II_III: [PublishedSeat; 6] = [
    PublishedSeat {
        seat: 1,
        distance_mm: 403.24,
        r1: [2.27, 0.82],
        r2: [0.57, 0.25],
    },
    PublishedSeat {
        seat: 2,
        distance_mm: 778.68,
        r1: [4.56, 0.86],
        r2: [1.40, 0.97],
    },
    PublishedSeat {
        seat: 3,
        distance_mm: 1241.26,
        r1: [15.89, 0.61],
        r2: [3.13, 0.48],
    },
    PublishedSeat {
        seat: 4,
        distance_mm: 1249.54,
        r1: [24.11, 0.39],
        r2: [2.83, 0.37],
    },
    PublishedSeat {
        seat: 5,
        distance_mm: 795.75,
        r1: [16.30, 0.55],
        r2: [1.40, 0.90],
    },
    PublishedSeat {
        seat: 6,
        distance_mm: 428.05,
        r1: [9.09, 0.87],
        r2: [1.03, 0.91],
    },
];

/// The published Long Hand errors of `robot` (`"R1"`, `"R2"`) at seat `seat`:
/// translation (mm) and rotation (degrees).
///
/// ```
/// let [t, r] = framereg_bench::evaluation::paper_table::published_seat("R1", 4).unwrap();
/// assert_eq!((t, r), (24.11, 0.39));
/// ```
pub fn published_seat(robot: &str, seat: usize) -> Option<[f64; 2]> {
    let row = TABLES_II_III.iter().find(|row| row.seat == seat)?;
    match robot {
        "R1" => Some(row.r1),
        "R2" => Some(row.r2),
        _ => None,
    }
}
