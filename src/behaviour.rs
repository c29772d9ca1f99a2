//! Behaviour descriptors and fitness from one evaluation's samples (docs/experiment.md,
//! "Behaviour and fitness"): turn rate, adjusted forward speed through the centre of
//! curvature, SE_R, the penalty and the fitness. Pure functions of the samples; no
//! simulation here.

use nalgebra::{Matrix2, Vector2};
use serde::Serialize;

/// One sample of the body reference point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct Sample {
    pub x_m: f64,
    pub y_m: f64,
    /// Heading ψ (yaw of the torso, ZYX), unwrapped across the evaluation's samples.
    pub yaw_rad: f64,
    pub pitch_rad: f64,
    pub height_m: f64,
}

/// How b_T = Σ Δψᵢ / Δt reads its Δt (docs/experiment.md, "Behaviour and fitness", an open
/// point of the paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TurnRateReading {
    /// Δt is the whole sampled time N·Δt: the physical average turn rate (the default of
    /// docs/experiment.md, "Behaviour and fitness").
    #[default]
    Average,
    /// Δt is the sample interval, as in b_F = RΘ/Δt: N = 16 × the average rate.
    Literal,
}

impl TurnRateReading {
    pub const NAMES: [&'static str; 2] = ["average", "literal"];

    pub fn name(self) -> &'static str {
        match self {
            TurnRateReading::Average => "average",
            TurnRateReading::Literal => "literal",
        }
    }
}

impl std::str::FromStr for TurnRateReading {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "average" => Ok(TurnRateReading::Average),
            "literal" => Ok(TurnRateReading::Literal),
            _ => Err(format!(
                "unknown turn-rate reading {s:?} (known: average, literal)"
            )),
        }
    }
}

/// Parameters of the descriptors that the configuration may change.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct BehaviourConfig {
    /// Δt between samples, s.
    pub sample_interval_s: f64,
    /// Samples per control period: the first and last period's samples are averaged.
    pub samples_per_period: usize,
    /// Above this turn radius (m) the centre of curvature is taken to be at infinity and
    /// the straight-line formulas apply.
    pub straight_radius_m: f64,
    /// Weight of SE_R in the penalty.
    pub se_r_weight: f64,
    /// Height scale h₀ of the height term 10^(−h̄/h₀), m.
    pub height_scale_m: f64,
    /// Fitness = max(0, −fitness_scale · log10(penalty)).
    pub fitness_scale: f64,
    /// The Δt of b_T.
    pub turn_rate_reading: TurnRateReading,
}

impl Default for BehaviourConfig {
    fn default() -> Self {
        BehaviourConfig {
            sample_interval_s: 0.25,
            samples_per_period: 4,
            straight_radius_m: 1e5,
            se_r_weight: 10.0,
            height_scale_m: 0.05,
            fitness_scale: 5.0,
            turn_rate_reading: TurnRateReading::Average,
        }
    }
}

/// What one evaluation's samples say about the gait.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Behaviour {
    /// b_T, rad/s (positive: counter-clockwise).
    pub turn_rate: f64,
    /// b_F, m/s (positive: moving the way the robot faces).
    pub forward_speed: f64,
    /// Turn radius R, m (infinite on a straight line).
    pub radius: f64,
    /// Standard error of the radius, m.
    pub se_r: f64,
    pub mean_abs_pitch: f64,
    pub mean_height: f64,
    pub penalty: f64,
    pub fitness: f64,
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    sum / n as f64
}

/// Average position and heading over a run of samples.
fn average(samples: &[Sample]) -> (Vector2<f64>, f64) {
    let x = mean(samples.iter().map(|s| s.x_m));
    let y = mean(samples.iter().map(|s| s.y_m));
    let psi = mean(samples.iter().map(|s| s.yaw_rad));
    (Vector2::new(x, y), psi)
}

/// Unit vector to the left of heading ψ (the normal of the motion).
fn left_normal(psi: f64) -> Vector2<f64> {
    Vector2::new(-psi.sin(), psi.cos())
}

/// Radius, its standard error and the signed speed along the heading, docs/experiment.md,
/// "Behaviour and fitness".
fn curvature(samples: &[Sample], cfg: &BehaviourConfig) -> (f64, f64, f64) {
    let n = samples.len() - 1;
    let k = cfg.samples_per_period.min(n);
    let (pa, psi_a) = average(&samples[..=k]);
    let (pb, psi_b) = average(&samples[n - k..]);
    let (na, nb) = (left_normal(psi_a), left_normal(psi_b));
    let points: Vec<Vector2<f64>> = samples.iter().map(|s| Vector2::new(s.x_m, s.y_m)).collect();

    // C = pa + sa·na = pb + sb·nb: solve [na −nb]·(sa, sb) = pb − pa. Parallel normals
    // (a singular matrix) put C at infinity.
    let solution = Matrix2::from_columns(&[na, -nb])
        .lu()
        .solve(&(pb - pa))
        .filter(|s| s.iter().all(|v| v.is_finite()));
    let (sa, sb) = solution.map_or((f64::INFINITY, f64::INFINITY), |s| (s.x, s.y));
    let side = 0.5 * (sa + sb);
    if side.is_finite() && side.abs() <= cfg.straight_radius_m {
        let c = pa + na * sa;
        let dist: Vec<f64> = points.iter().map(|p| (p - c).norm()).collect();
        let r = mean(dist.iter().copied());
        let se_r = (dist.iter().map(|d| (d - r).powi(2)).sum::<f64>() / n as f64).sqrt();
        let theta = mean(points.windows(2).map(|w| {
            let (u, v) = (w[0] - c, w[1] - c);
            u.perp(&v).atan2(u.dot(&v))
        }));
        // Moving counter-clockwise about a centre on the robot's left is moving forwards.
        let forward = r * theta * side.signum() / cfg.sample_interval_s;
        (r, se_r, forward)
    } else {
        // C at infinity: the limit of the circle formulas. The arc becomes the displacement
        // along the mean heading, and |x_i − C| − R becomes each sample's signed offset
        // along the normal, less the mean offset.
        let psi = 0.5 * (psi_a + psi_b);
        let heading = Vector2::new(psi.cos(), psi.sin());
        let normal = left_normal(psi);
        let forward = (points[n] - points[0]).dot(&heading) / (n as f64 * cfg.sample_interval_s);
        let offsets: Vec<f64> = points.iter().map(|p| p.dot(&normal)).collect();
        let m = mean(offsets.iter().copied());
        let se_r = (offsets.iter().map(|o| (o - m).powi(2)).sum::<f64>() / n as f64).sqrt();
        (f64::INFINITY, se_r, forward)
    }
}

/// Descriptors and fitness of one evaluation from its samples x_0 … x_N (N ≥ 2).
pub(crate) fn describe(samples: &[Sample], cfg: &BehaviourConfig) -> Behaviour {
    assert!(
        samples.len() >= 3,
        "an evaluation has at least three samples"
    );
    let n = samples.len() - 1;
    let elapsed_s = match cfg.turn_rate_reading {
        TurnRateReading::Average => n as f64 * cfg.sample_interval_s,
        TurnRateReading::Literal => cfg.sample_interval_s,
    };
    let turn_rate = (samples[n].yaw_rad - samples[0].yaw_rad) / elapsed_s;
    let (radius, se_r, forward_speed) = curvature(samples, cfg);
    let mean_abs_pitch = mean(samples.iter().map(|s| s.pitch_rad.abs()));
    let mean_height = mean(samples.iter().map(|s| s.height_m));
    let penalty =
        cfg.se_r_weight * se_r + mean_abs_pitch + 10f64.powf(-mean_height / cfg.height_scale_m);
    let fitness = (-cfg.fitness_scale * penalty.log10()).max(0.0);
    Behaviour {
        turn_rate,
        forward_speed,
        radius,
        se_r,
        mean_abs_pitch,
        mean_height,
        penalty,
        fitness,
    }
}

/// Unwraps a heading sequence so that consecutive values differ by less than π.
pub(crate) fn unwrap_angle(previous: f64, current: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let mut d = (current - previous) % tau;
    if d > std::f64::consts::PI {
        d -= tau;
    } else if d < -std::f64::consts::PI {
        d += tau;
    }
    previous + d
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use proptest::prelude::*;

    const N: usize = 16;
    const DT: f64 = 0.25;

    /// Samples of a body moving at signed speed `v` along its heading while turning at `omega`,
    /// with a sideways wobble of amplitude `wobble` (m) at 1 Hz.
    fn arc(v: f64, omega: f64, psi0: f64, wobble: f64) -> Vec<Sample> {
        (0..=N)
            .map(|i| {
                let t = i as f64 * DT;
                let psi = psi0 + omega * t;
                let (mut x, mut y) = if omega == 0.0 {
                    (v * t * psi0.cos(), v * t * psi0.sin())
                } else {
                    let r = v / omega;
                    (r * (psi.sin() - psi0.sin()), -r * (psi.cos() - psi0.cos()))
                };
                let side = wobble * (std::f64::consts::TAU * t + 0.3).sin();
                x -= side * psi.sin();
                y += side * psi.cos();
                Sample {
                    x_m: x + 1.0,
                    y_m: y - 2.0,
                    yaw_rad: psi,
                    pitch_rad: 0.0,
                    height_m: 0.1,
                }
            })
            .collect()
    }

    fn cfg() -> BehaviourConfig {
        BehaviourConfig::default()
    }

    #[test]
    fn circles_forwards_and_backwards_both_ways() {
        for (v, omega) in [(0.2, 0.5), (0.2, -0.5), (-0.2, 0.5), (-0.2, -0.5)] {
            let b = describe(&arc(v, omega, 0.7, 0.0), &cfg());
            assert_abs_diff_eq!(b.turn_rate, omega, epsilon = 1e-12);
            assert_abs_diff_eq!(b.forward_speed, v, epsilon = 1e-9);
            assert_abs_diff_eq!(b.radius, (v / omega).abs(), epsilon = 1e-9);
            assert_abs_diff_eq!(b.se_r, 0.0, epsilon = 1e-9);
        }
    }

    #[test]
    fn straight_lines_forwards_and_backwards() {
        for v in [0.3, -0.3] {
            let b = describe(&arc(v, 0.0, -1.1, 0.0), &cfg());
            assert_eq!(b.turn_rate, 0.0);
            assert!(b.radius.is_infinite());
            assert_abs_diff_eq!(b.forward_speed, v, epsilon = 1e-12);
            assert_abs_diff_eq!(b.se_r, 0.0, epsilon = 1e-12);
        }
    }

    #[test]
    fn the_literal_reading_divides_by_one_sample_interval() {
        // 1.2 rad/s for 4 s is 4.8 rad; read literally, 4.8 rad / 0.25 s = 19.2 rad/s.
        let literal = BehaviourConfig {
            turn_rate_reading: TurnRateReading::Literal,
            ..cfg()
        };
        let average = describe(&arc(0.2, 1.2, 0.3, 0.0), &cfg());
        let b = describe(&arc(0.2, 1.2, 0.3, 0.0), &literal);
        assert_abs_diff_eq!(b.turn_rate, 19.2, epsilon = 1e-9);
        assert_abs_diff_eq!(average.turn_rate, 1.2, epsilon = 1e-12);
        assert_eq!(b.forward_speed, average.forward_speed);
        assert_eq!(b.fitness, average.fitness);
        assert_eq!("literal".parse(), Ok(TurnRateReading::Literal));
        assert!("sum".parse::<TurnRateReading>().is_err());
    }

    #[test]
    fn turning_on_the_spot_has_no_forward_speed() {
        let b = describe(&arc(0.0, 1.2, 0.0, 0.0), &cfg());
        assert_abs_diff_eq!(b.turn_rate, 1.2, epsilon = 1e-12);
        assert_abs_diff_eq!(b.forward_speed, 0.0, epsilon = 1e-12);
        assert_abs_diff_eq!(b.radius, 0.0, epsilon = 1e-12);
    }

    #[test]
    fn sideways_drift_raises_se_r_not_forward_speed() {
        let mut last = 0.0;
        for u in [0.05, 0.1, 0.2] {
            // Facing +x, sliding along +y.
            let s: Vec<Sample> = (0..=N)
                .map(|i| Sample {
                    x_m: 0.0,
                    y_m: u * i as f64 * DT,
                    yaw_rad: 0.0,
                    pitch_rad: 0.0,
                    height_m: 0.1,
                })
                .collect();
            let b = describe(&s, &cfg());
            assert_abs_diff_eq!(b.forward_speed, 0.0, epsilon = 1e-12);
            // Offsets u·t, t = 0 … 4 s: their spread, with the 1/N of docs/experiment.md,
            // "Behaviour and fitness".
            let offsets: Vec<f64> = (0..=N).map(|i| u * i as f64 * DT).collect();
            let m = offsets.iter().sum::<f64>() / 17.0;
            let want = (offsets.iter().map(|o| (o - m).powi(2)).sum::<f64>() / 16.0).sqrt();
            assert_abs_diff_eq!(b.se_r, want, epsilon = 1e-12);
            assert!(b.se_r > last);
            last = b.se_r;
        }
    }

    #[test]
    fn penalty_and_fitness_follow_spec_formula() {
        let mut s = arc(0.1, 0.0, 0.0, 0.0);
        for (i, x) in s.iter_mut().enumerate() {
            x.pitch_rad = if i % 2 == 0 { 0.1 } else { -0.1 };
            x.height_m = 0.1;
        }
        let b = describe(&s, &cfg());
        let penalty = 0.1 + 10f64.powf(-2.0);
        assert_abs_diff_eq!(b.penalty, penalty, epsilon = 1e-12);
        assert_abs_diff_eq!(b.fitness, -5.0 * penalty.log10(), epsilon = 1e-12);
        // A penalty above 1 gives fitness 0, not a negative number.
        for x in &mut s {
            x.pitch_rad = 2.0;
        }
        assert_eq!(describe(&s, &cfg()).fitness, 0.0);
    }

    #[test]
    fn unwrap_keeps_steps_below_pi() {
        assert_abs_diff_eq!(
            unwrap_angle(3.1, -3.1),
            3.1 + (std::f64::consts::TAU - 6.2),
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(
            unwrap_angle(-3.1, 3.1),
            -3.1 - (std::f64::consts::TAU - 6.2),
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(
            unwrap_angle(10.0, 10.5 - std::f64::consts::TAU * 3.0),
            10.5,
            epsilon = 1e-9
        );
    }

    proptest! {
        /// The circle and straight-line formulas agree as the radius grows, so the switch-over
        /// radius can sit anywhere in this range without a jump.
        #[test]
        fn straight_line_switch_over_is_continuous(
            log_r in 3.0f64..6.0, v in prop::sample::select(vec![-0.4f64, -0.1, 0.1, 0.4]),
            psi0 in -3.0f64..3.0, wobble in 0.0f64..0.02,
        ) {
            let omega = v.abs() / 10f64.powf(log_r) * v.signum();
            let s = arc(v, omega, psi0, wobble);
            let circle = describe(&s, &BehaviourConfig { straight_radius_m: f64::INFINITY, ..cfg() });
            let straight = describe(&s, &BehaviourConfig { straight_radius_m: 0.0, ..cfg() });
            prop_assert!(circle.radius.is_finite() && straight.radius.is_infinite());
            // Differences shrink like path length / radius (path ≤ 1.6 m).
            let tol = 10.0 * 1.6 / 10f64.powf(log_r);
            prop_assert!((circle.forward_speed - straight.forward_speed).abs() <= tol * v.abs().max(0.1),
                "forward {} vs {}", circle.forward_speed, straight.forward_speed);
            prop_assert!((circle.se_r - straight.se_r).abs() <= tol * 0.1 + 1e-9,
                "se_r {} vs {}", circle.se_r, straight.se_r);
        }
    }
}
