//! Each acquisition error model has the distribution its docs claim, checked
//! by sampling with tolerances of a few standard errors.

use framereg_core::{Isometry3, Point3, UnitQuaternion, Vector3};
use framereg_sim::acquisition::cop::CopPlate;
use framereg_sim::acquisition::docking::SeatDocking;
use framereg_sim::acquisition::mocap::MotionCapture;
use framereg_sim::acquisition::pendant::PendantTranscription;
use framereg_sim::acquisition::spiral::SpiralSearch;
use framereg_sim::acquisition::stream::PoseStream;
use framereg_sim::sampling::uniform;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 20_000;

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

fn std(values: &[f64]) -> f64 {
    let m = mean(values);
    (values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (values.len() - 1) as f64).sqrt()
}

#[test]
fn docking_is_uniform_in_the_clearance_disc_with_a_one_sided_bias() {
    let docking = SeatDocking::new(0.2, 0.1, 10.0).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let draws: Vec<Isometry3> = (0..N).map(|_| docking.sample(&mut rng)).collect();
    let radii: Vec<f64> = draws
        .iter()
        .map(|d| d.translation.x.hypot(d.translation.y))
        .collect();
    assert!(radii.iter().all(|&r| r <= 0.2));
    // Uniform in area: mean radius 2c/3, and a quarter inside c/2.
    assert!((mean(&radii) - 0.4 / 3.0).abs() < 0.002, "{}", mean(&radii));
    let inner = radii.iter().filter(|&&r| r < 0.1).count() as f64 / N as f64;
    assert!((inner - 0.25).abs() < 0.012, "{inner}");
    // Axial: uniform in [−b, 0] (short of the bottom), mean −b/2.
    let axial: Vec<f64> = draws.iter().map(|d| d.translation.z).collect();
    assert!(axial.iter().all(|&z| (-0.1..=0.0).contains(&z)));
    assert!((mean(&axial) + 0.05).abs() < 0.001, "{}", mean(&axial));
    assert!((std(&axial) - 0.1 / 12f64.sqrt()).abs() < 0.001);
    // Tilt: uniform in [0, c/L] about an axis in the seat plane.
    let tilts: Vec<f64> = draws.iter().map(|d| d.rotation.angle()).collect();
    assert!(tilts.iter().all(|&t| t <= 0.02 + 1e-12));
    assert!((mean(&tilts) - 0.01).abs() < 0.0002, "{}", mean(&tilts));
    for d in &draws[..100] {
        if let Some(axis) = d.rotation.axis() {
            assert!(axis.z.abs() < 1e-9);
        }
    }
}

#[test]
fn the_push_reports_the_tip_beyond_the_seat_along_the_horizontal_travel() {
    let docking = SeatDocking::new(0.2, 0.1, 10.0)
        .unwrap()
        .with_push_bias(0.8)
        .unwrap();
    // The same draws as `sample`, plus 0.8 mm along the travel's in-plane part.
    let travel = Vector3::new(30.0, -40.0, 25.0);
    for seed in 0..50 {
        let plain = docking.sample(&mut ChaCha8Rng::seed_from_u64(seed));
        let pushed = docking.sample_travelling(&travel, &mut ChaCha8Rng::seed_from_u64(seed));
        let shift = pushed.translation.vector - plain.translation.vector;
        assert!(
            (shift - Vector3::new(0.48, -0.64, 0.0)).norm() < 1e-12,
            "{shift}"
        );
        assert_eq!(pushed.rotation, plain.rotation);
    }
    // Straight down the seat's axis: no push across it.
    let along_axis = docking.sample_travelling(
        &Vector3::new(0.0, 0.0, -5.0),
        &mut ChaCha8Rng::seed_from_u64(3),
    );
    assert_eq!(
        along_axis,
        docking.sample(&mut ChaCha8Rng::seed_from_u64(3))
    );
    // Without a push bias the travel changes nothing.
    let still = SeatDocking::new(0.2, 0.1, 10.0).unwrap();
    assert_eq!(
        still.sample_travelling(&travel, &mut ChaCha8Rng::seed_from_u64(4)),
        still.sample(&mut ChaCha8Rng::seed_from_u64(4))
    );
}

#[test]
fn the_plates_placement_error_moves_every_press_rigidly_with_the_stated_spread() {
    let sensor = Isometry3::new(Vector3::new(250.0, -250.0, 0.0), Vector3::z() * 0.3);
    let plate = CopPlate::new(sensor, 12.0, 0.0, 20.0, 0.0, 0.0)
        .unwrap()
        .with_placement(0.5, 0.2)
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let (mut shifts, mut turns) = (Vec::new(), Vec::new());
    for _ in 0..N {
        let built = plate.build(&mut rng);
        // In the sensor's nominal frame: shifted in its plane, turned about
        // its normal, never lifted or tilted.
        let error = sensor.inverse() * built.true_world_from_sensor;
        assert!(error.translation.z.abs() < 1e-9);
        let axis_tilt = (error.rotation * Vector3::z() - Vector3::z()).norm();
        assert!(axis_tilt < 1e-12, "{axis_tilt}");
        shifts.push(error.translation.x);
        shifts.push(error.translation.y);
        turns.push(error.rotation.euler_angles().2.to_degrees());
    }
    assert!((std(&shifts) - 0.5).abs() < 0.01 && mean(&shifts).abs() < 0.01);
    assert!((std(&turns) - 0.2).abs() < 0.004 && mean(&turns).abs() < 0.004);
    // Noise-free presses: the solver finds the true contact in the true
    // sensor frame, and reports it through the nominal one.
    let built = plate.build(&mut rng);
    for (x, y) in [(-100.0, -100.0), (100.0, -100.0), (-100.0, 100.0)] {
        let press = built.press(x, y, &mut rng).unwrap();
        assert!((press.true_point_in_world - built.contact_in_world(x, y)).norm() < 1e-9);
        let reported = sensor * Point3::new(x, y, 12.0);
        assert!((press.measured_point_in_world - reported).norm() < 1e-9);
    }
    // Without a tolerance the plate is where the drawing puts it, and the
    // thickness draw is the first one either way.
    let exact = CopPlate::new(sensor, 12.0, 0.1, 20.0, 0.0, 0.0).unwrap();
    let built = exact.build(&mut ChaCha8Rng::seed_from_u64(5));
    assert_eq!(built.true_world_from_sensor, sensor);
    let toleranced = exact.with_placement(0.5, 0.2).unwrap();
    assert_eq!(
        toleranced
            .build(&mut ChaCha8Rng::seed_from_u64(5))
            .true_thickness_mm,
        built.true_thickness_mm
    );
    assert!(exact.with_placement(-0.5, 0.2).is_err());
}

#[test]
fn pendant_rounding_is_uniform_within_half_a_step() {
    let pendant = PendantTranscription::POLYSCOPE;
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut position_errors = Vec::new();
    let mut angle_errors = Vec::new();
    for _ in 0..5000 {
        let truth = Isometry3::from_parts(
            Vector3::new(
                uniform(&mut rng, -900.0, 900.0),
                uniform(&mut rng, -900.0, 900.0),
                uniform(&mut rng, 0.0, 900.0),
            )
            .into(),
            UnitQuaternion::from_scaled_axis(Vector3::new(
                uniform(&mut rng, -1.5, 1.5),
                uniform(&mut rng, -1.5, 1.5),
                uniform(&mut rng, -1.5, 1.5),
            )),
        );
        let copied = pendant.transcribe(&truth);
        let dp = copied.translation.vector - truth.translation.vector;
        position_errors.extend(dp.iter().copied());
        let dr = copied.rotation.scaled_axis() - truth.rotation.scaled_axis();
        angle_errors.extend(dr.iter().map(|v| v.to_degrees()));
    }
    assert!(position_errors.iter().all(|e| e.abs() <= 0.005 + 1e-9));
    assert!(angle_errors.iter().all(|e| e.abs() <= 0.005 + 1e-9));
    // σ = q/√12 = 2.887 µm; the mean is zero.
    assert!(
        (std(&position_errors) - 0.01 / 12f64.sqrt()).abs() < 0.0001,
        "{}",
        std(&position_errors)
    );
    assert!((std(&angle_errors) - 0.01 / 12f64.sqrt()).abs() < 0.0001);
    assert!(mean(&position_errors).abs() < 0.0001);
}

#[test]
fn stream_ages_have_the_documented_mean_and_stale_fraction() {
    let stream = PoseStream::new(0.004, 125.0, 0.1).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let ages: Vec<f64> = (0..N).map(|_| stream.sample_age(&mut rng)).collect();
    let period = 1.0 / 125.0;
    assert!(ages.iter().all(|&a| a >= 0.004 && a < 0.004 + 2.0 * period));
    // Mean 4 ms + 0.6 × 8 ms = 8.8 ms; standard error ≈ 0.03 ms.
    assert!(
        (mean(&ages) - stream.mean_age_s()).abs() < 1.2e-4,
        "{}",
        mean(&ages)
    );
    let stale = ages.iter().filter(|&&a| a >= 0.004 + period).count() as f64 / N as f64;
    assert!((stale - 0.1).abs() < 0.008, "{stale}");
    // A moving tool lags by v · age; a static one does not.
    let p = Point3::new(1.0, 2.0, 3.0);
    assert_eq!(stream.read_position(&p, &Vector3::zeros(), &mut rng), p);
    let lag = p - stream.read_position(&p, &Vector3::new(100.0, 0.0, 0.0), &mut rng);
    assert!(lag.x > 0.4 && lag.x < 100.0 * (0.004 + 2.0 * period));
}

#[test]
fn motion_capture_errors_have_the_stated_rms() {
    let mocap = MotionCapture::PAPER;
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let truth = Isometry3::new(
        Vector3::new(700.0, -200.0, 50.0),
        Vector3::new(3.1, 0.0, 0.2),
    );
    let mut squared_position = Vec::new();
    let mut squared_angle = Vec::new();
    let mut x_errors = Vec::new();
    for _ in 0..N {
        let measured = mocap.measure(&truth, &mut rng);
        let dp = measured.translation.vector - truth.translation.vector;
        x_errors.push(dp.x);
        squared_position.push(dp.norm_squared());
        squared_angle.push(
            (measured.rotation * truth.rotation.inverse())
                .angle()
                .to_degrees()
                .powi(2),
        );
    }
    // E|dp|² = 0.25 mm²; its standard error is ≈ 0.25·√(2/3)/√N ≈ 0.0014.
    assert!(
        (mean(&squared_position) - 0.25).abs() < 0.007,
        "{}",
        mean(&squared_position)
    );
    assert!(
        (mean(&squared_angle) - 0.25).abs() < 0.007,
        "{}",
        mean(&squared_angle)
    );
    assert!((std(&x_errors) - 0.5 / 3f64.sqrt()).abs() < 0.005);
    assert!(mean(&x_errors).abs() < 0.006);
}

#[test]
fn spiral_search_stops_on_the_rim() {
    let search = SpiralSearch::new(3.0, 1.0, 15.0, 0.05).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let errors: Vec<f64> = (0..500).map(|_| search.search(&mut rng).norm()).collect();
    assert!(errors.iter().all(|&e| e <= 3.0));
    // Starting outside the target (96 % of starts) the search stops within a
    // step of the rim: the bias is the radius, not zero.
    let on_rim = errors.iter().filter(|&&e| e > 2.9).count() as f64 / errors.len() as f64;
    assert!(on_rim > 0.93, "{on_rim}");
    assert!(mean(&errors) > 2.8);
    // A start inside the target is its own answer.
    let inside = SpiralSearch::new(3.0, 1.0, 1.0, 0.02).unwrap();
    let errors: Vec<f64> = (0..2000).map(|_| inside.search(&mut rng).norm()).collect();
    assert!(
        (mean(&errors) - 2.0 / 3.0).abs() < 0.03,
        "{}",
        mean(&errors)
    );
}

#[test]
fn cop_points_carry_the_sensor_noise_and_the_thickness_error() {
    let sensor = Isometry3::new(Vector3::new(800.0, -250.0, 0.0), Vector3::z() * 0.3);
    // 20 N·mm moment noise at a 20 N press: 1 mm per axis along the plate.
    let plate = CopPlate::new(sensor, 12.0, 0.0, 20.0, 0.0, 20.0).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let built = plate.build(&mut rng);
    assert_eq!(built.true_thickness_mm, 12.0);
    let mut dx = Vec::new();
    let mut dz = Vec::new();
    for _ in 0..N {
        let press = built.press(40.0, -30.0, &mut rng).unwrap();
        let local = sensor.inverse() * press.measured_point_in_world;
        let truth = sensor.inverse() * press.true_point_in_world;
        dx.push(local.x - truth.x);
        dz.push(local.z - truth.z);
    }
    assert!((std(&dx) - 1.0).abs() < 0.02, "{}", std(&dx));
    assert!(mean(&dx).abs() < 0.02);
    assert!(dz.iter().all(|z| z.abs() < 1e-9));

    // A plate 0.3 mm thicker than nominal: square presses land 0.3 mm low and
    // nowhere else wrong.
    let plate = CopPlate::new(sensor, 12.0, 1.0, 20.0, 0.0, 0.0).unwrap();
    let built = plate.build(&mut ChaCha8Rng::seed_from_u64(17));
    let delta = built.true_thickness_mm - 12.0;
    assert!(delta.abs() > 0.01);
    let press = built.press(40.0, -30.0, &mut rng).unwrap();
    let error = sensor.inverse() * press.measured_point_in_world
        - sensor.inverse() * press.true_point_in_world;
    assert!(
        (error - Vector3::new(0.0, 0.0, -delta)).norm() < 1e-9,
        "{error}"
    );

    // Thickness draws have the stated spread.
    let thickness: Vec<f64> = (0..N)
        .map(|_| plate.build(&mut rng).true_thickness_mm)
        .collect();
    assert!((std(&thickness) - 1.0).abs() < 0.02 && (mean(&thickness) - 12.0).abs() < 0.02);
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let error = SeatDocking::new(f64::NAN, 0.1, 10.0).unwrap_err();
    assert!(error.to_string().contains("radial_clearance_mm"), "{error}");
    assert!(
        PoseStream::new(0.0, 0.0, 0.0)
            .unwrap_err()
            .to_string()
            .contains("rate_hz")
    );
    assert!(MotionCapture::new(-0.5, 0.5).is_err());
    assert!(PendantTranscription::new(0.0, 0.01).is_err());
    assert!(CopPlate::new(Isometry3::identity(), 12.0, 0.0, -20.0, 0.0, 0.0).is_err());
    assert!(SpiralSearch::new(3.0, 1.0, 10.0, 5.0).is_err());
}

#[test]
fn laser_tracker_errors_are_half_the_mpe_and_grow_with_range() {
    use framereg_sim::acquisition::tracker::LaserTracker;
    let tracker = LaserTracker::AT960;
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let rms_at = |range_mm: f64, rng: &mut ChaCha8Rng| {
        let truth = Isometry3::new(
            Vector3::new(range_mm, 0.0, 0.0),
            Vector3::new(3.1, 0.0, 0.0),
        );
        let squared: Vec<f64> = (0..N)
            .map(|_| {
                (tracker.measure(&truth, rng).translation.vector - truth.translation.vector)
                    .norm_squared()
            })
            .collect();
        mean(&squared).sqrt()
    };
    // At 2 m: MPE 0.027 mm, typical (RMS) 0.0135 mm; at 10 m: 0.0375 mm.
    let near = rms_at(2000.0, &mut rng);
    let far = rms_at(10_000.0, &mut rng);
    assert!((near - 0.0135).abs() < 0.0135 * 0.02, "{near}");
    assert!((far - 0.0375).abs() < 0.0375 * 0.02, "{far}");
    assert!(LaserTracker::new(-0.015, 0.006, 0.01).is_err());
}
