//! The wind a vehicle meets: a mean wind, Dryden turbulence frozen in the air mass and sampled
//! along the vehicle's track ([`super::dryden`]), and a discrete 1 − cos gust, summed into the
//! air's velocity over the earth in north-east-down axes (m/s): the plant's `wind.*` inputs.
//!
//! The turbulence axes follow the horizontal track through the air: u along it, v to its right,
//! w down (MIL-HDBK-1797's low-altitude axes, aligned with the relative mean wind). The track
//! is the direction of the last step's horizontal displacement relative to the mean wind;
//! before the vehicle has moved, north (the plant's initial heading).

use super::dryden::{Dryden, DrydenScales};
use super::random::Random;
use serde::{Deserialize, Serialize};

/// Where the turbulence's intensities and scale lengths come from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Turbulence {
    /// Still air besides the mean wind and the gust.
    None,
    /// The low-altitude model ([`DrydenScales::low_altitude`]) at the vehicle's altitude, with
    /// the wind speed at 20 ft `w20` (m/s) that sets the severity.
    LowAltitude {
        /// Wind speed at 20 ft (m/s): 7.7 light, 15.4 moderate, 23.2 severe (15, 30, 45 kt).
        w20: f64,
    },
    /// Given intensities and scale lengths.
    Given(DrydenScales),
}

/// A discrete gust `A/2 (1 − cos(2π s / d))` over the first `d` metres `s` flown through the
/// air after `start`, along a fixed direction (the full-wave 1 − cos shape of the gust-load
/// requirements).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gust {
    /// Time the vehicle enters the gust (s).
    pub start: f64,
    /// Gust length d along the track through the air (m), > 0.
    pub length: f64,
    /// Peak velocity A (m/s); 0: no gust.
    pub amplitude: f64,
    /// Direction the gust's air moves toward, clockwise from north (rad).
    pub azimuth: f64,
    /// Elevation of that direction above the horizon (rad): π/2 is an updraft.
    pub elevation: f64,
}

impl Gust {
    /// The gust's velocity (NED, m/s) after `s` metres of flight through it.
    pub fn velocity(&self, s: f64) -> [f64; 3] {
        if self.amplitude == 0.0 || !(0.0..=self.length).contains(&s) {
            return [0.0; 3];
        }
        let a = 0.5 * self.amplitude * (1.0 - (2.0 * std::f64::consts::PI * s / self.length).cos());
        let (se, ce) = self.elevation.sin_cos();
        let (sa, ca) = self.azimuth.sin_cos();
        [a * ce * ca, a * ce * sa, -a * se]
    }
}

/// Everything that defines a wind history (the Atmosphere FMU's parameters). SI units, rad.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AtmosphereConfig {
    /// Mean wind speed (m/s), uniform.
    pub mean_speed: f64,
    /// Direction the mean wind blows *from*, clockwise from north (rad; the meteorological
    /// convention: a north wind, 0, moves the air south).
    pub mean_from: f64,
    /// The turbulence.
    pub turbulence: Turbulence,
    /// Seed of the turbulence's random series.
    pub seed: u64,
    /// The discrete gust.
    pub gust: Gust,
}

impl Default for AtmosphereConfig {
    /// Calm: no mean wind, no turbulence, no gust (an updraft of 0 m/s at t = 1 s, 10 m long).
    fn default() -> Self {
        Self {
            mean_speed: 0.0,
            mean_from: 0.0,
            turbulence: Turbulence::None,
            seed: 1,
            gust: Gust {
                start: 1.0,
                length: 10.0,
                amplitude: 0.0,
                azimuth: 0.0,
                elevation: std::f64::consts::FRAC_PI_2,
            },
        }
    }
}

/// Where the vehicle is and how fast it flies through the air: what the wind is sampled along.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Track {
    /// Position north, east (m).
    pub north: f64,
    /// Position east (m).
    pub east: f64,
    /// Altitude (m).
    pub altitude: f64,
    /// Airspeed (m/s).
    pub airspeed: f64,
}

/// A wind history being sampled: the configuration and the series' state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Atmosphere {
    config: AtmosphereConfig,
    random: Random,
    dryden: Dryden,
    /// Track azimuth through the air, clockwise from north (rad).
    azimuth: f64,
    /// The vehicle's horizontal position (m) at the last sample, and that sample's time (s).
    last: ([f64; 2], f64),
    /// Time since the start (s).
    time: f64,
    /// Distance flown through the air since the gust's start (m; negative before it).
    into_gust: f64,
    /// The turbulence's scales at the last sample.
    scales: Option<DrydenScales>,
}

impl Atmosphere {
    /// The wind history of `config`, at t = 0 with the vehicle at `track`; the turbulence
    /// starts from its stationary distribution.
    pub fn new(config: AtmosphereConfig, track: &Track) -> Result<Self, String> {
        check(&config)?;
        let mut random = Random::new(config.seed);
        let scales = scales_of(&config.turbulence, track.altitude);
        let dryden = match &scales {
            Some(_) => Dryden::new(&mut random),
            None => Dryden::default(),
        };
        Ok(Self {
            config,
            random,
            dryden,
            azimuth: 0.0,
            last: ([track.north, track.east], 0.0),
            time: 0.0,
            into_gust: -1.0,
            scales,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &AtmosphereConfig {
        &self.config
    }

    /// The mean wind's velocity over the earth (NED, m/s).
    pub fn mean_wind(&self) -> [f64; 3] {
        let (s, c) = self.config.mean_from.sin_cos();
        [
            -self.config.mean_speed * c,
            -self.config.mean_speed * s,
            0.0,
        ]
    }

    /// The turbulence's part of the wind now (NED, m/s).
    pub fn turbulence(&self) -> [f64; 3] {
        let Some(scales) = &self.scales else {
            return [0.0; 3];
        };
        let [u, v, w] = self.dryden.velocity(scales);
        let (s, c) = self.azimuth.sin_cos();
        // u along the track, v to its right (clockwise by 90°), w down.
        [u * c - v * s, u * s + v * c, w]
    }

    /// The wind now: mean, turbulence and gust (NED, m/s).
    pub fn wind(&self) -> [f64; 3] {
        let (m, t) = (self.mean_wind(), self.turbulence());
        let g = self.config.gust.velocity(self.into_gust);
        std::array::from_fn(|i| m[i] + t[i] + g[i])
    }

    /// Advances by `h` seconds with the vehicle at `track` now (its position and airspeed at
    /// the step's start, as a co-simulation master passes them): `airspeed · h` metres along
    /// the turbulence, in the direction of the horizontal displacement relative to the mean
    /// wind since the last sample. A refused step changes nothing.
    pub fn advance(&mut self, h: f64, track: &Track) -> Result<(), String> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("step {h} s: must be positive and finite"));
        }
        if ![track.north, track.east, track.altitude, track.airspeed]
            .iter()
            .all(|x| x.is_finite())
            || track.airspeed < 0.0
        {
            return Err(format!(
                "vehicle position ({}, {}, {}) m and airspeed {} m/s: must be finite, the \
                 airspeed not negative",
                track.north, track.east, track.altitude, track.airspeed
            ));
        }
        let mean = self.mean_wind();
        let ([n0, e0], t_last) = self.last;
        let elapsed = self.time - t_last;
        let through_air = [
            track.north - n0 - mean[0] * elapsed,
            track.east - e0 - mean[1] * elapsed,
        ];
        if through_air[0].hypot(through_air[1]) > 1e-9 {
            self.azimuth = through_air[1].atan2(through_air[0]);
        }
        self.last = ([track.north, track.east], self.time);
        let ds = track.airspeed * h;
        self.scales = scales_of(&self.config.turbulence, track.altitude);
        if let Some(scales) = &self.scales {
            self.dryden.advance(ds, scales, &mut self.random);
        }
        let t0 = self.time;
        self.time += h;
        let gust = &self.config.gust;
        if self.time >= gust.start {
            // The part of the step inside the gust's time.
            let inside = (self.time - gust.start.max(t0)).min(h);
            self.into_gust = self.into_gust.max(0.0) + track.airspeed * inside;
        }
        Ok(())
    }
}

/// The turbulence's scales at `altitude`, or `None` without turbulence.
fn scales_of(t: &Turbulence, altitude: f64) -> Option<DrydenScales> {
    match *t {
        Turbulence::None => None,
        Turbulence::LowAltitude { w20: 0.0 } => None,
        Turbulence::LowAltitude { w20 } => Some(DrydenScales::low_altitude(altitude, w20)),
        Turbulence::Given(s) => Some(s),
    }
}

/// Refuses a configuration that cannot make a wind, naming the quantity.
fn check(c: &AtmosphereConfig) -> Result<(), String> {
    let finite = |name: &str, x: f64| {
        if x.is_finite() {
            Ok(())
        } else {
            Err(format!("{name} = {x}: must be finite"))
        }
    };
    finite("mean wind speed", c.mean_speed)?;
    finite("mean wind direction", c.mean_from)?;
    if c.mean_speed < 0.0 {
        return Err(format!(
            "mean wind speed {} m/s: must not be negative",
            c.mean_speed
        ));
    }
    let g = &c.gust;
    for (name, x) in [
        ("gust start", g.start),
        ("gust amplitude", g.amplitude),
        ("gust azimuth", g.azimuth),
        ("gust elevation", g.elevation),
    ] {
        finite(name, x)?;
    }
    if !(g.length > 0.0 && g.length.is_finite()) {
        return Err(format!("gust length {} m: must be positive", g.length));
    }
    match c.turbulence {
        Turbulence::LowAltitude { w20 } if !(w20 >= 0.0 && w20.is_finite()) => Err(format!(
            "wind speed at 20 ft {w20} m/s for the turbulence's severity: must not be negative"
        )),
        Turbulence::Given(s) => {
            for i in 0..3 {
                let (sigma, l) = (s.sigma[i], s.length[i]);
                if !(sigma >= 0.0 && sigma.is_finite() && l > 0.0 && l.is_finite()) {
                    return Err(format!(
                        "turbulence component {}: intensity {sigma} m/s must not be negative, \
                         scale length {l} m must be positive",
                        ["u", "v", "w"][i]
                    ));
                }
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(north: f64) -> Track {
        Track {
            north,
            east: 0.0,
            altitude: 30.0,
            airspeed: 10.0,
        }
    }

    /// A north wind of 3 m/s moves the air south; an updraft gust peaks at A in the middle of
    /// its length and is gone after it.
    #[test]
    fn mean_wind_and_gust_point_where_they_say() {
        let config = AtmosphereConfig {
            mean_speed: 3.0,
            gust: Gust {
                start: 0.0,
                length: 4.0,
                amplitude: 2.0,
                ..AtmosphereConfig::default().gust
            },
            ..AtmosphereConfig::default()
        };
        let mut a = Atmosphere::new(config, &track(0.0)).unwrap();
        assert_eq!(a.mean_wind(), [-3.0, -0.0, 0.0]);
        // 10 m/s through the air: mid-gust after 0.2 s, out after 0.4 s.
        let mut north = 0.0;
        for _ in 0..20 {
            north += (10.0 - 3.0) * 0.01;
            a.advance(0.01, &track(north)).unwrap();
        }
        let w = a.wind();
        assert!(
            (w[2] + 2.0).abs() < 1e-9 && (w[0] + 3.0).abs() < 1e-9,
            "{w:?}"
        );
        for _ in 0..21 {
            north += 0.07;
            a.advance(0.01, &track(north)).unwrap();
        }
        assert_eq!(a.wind(), [-3.0, -0.0, 0.0]);
    }

    /// The turbulence's longitudinal component lies along the track through the air: flying
    /// east, it is the east component of the wind, with the u spectrum's variance.
    #[test]
    fn turbulence_follows_the_track() {
        let config = AtmosphereConfig {
            turbulence: Turbulence::Given(DrydenScales {
                sigma: [1.0, 0.0, 0.0],
                length: [5.0, 5.0, 5.0],
            }),
            ..AtmosphereConfig::default()
        };
        let mut a = Atmosphere::new(config, &track(0.0)).unwrap();
        let (mut east, mut sq, n) = (0.0, 0.0, 1_000_000);
        for _ in 0..n {
            east += 0.1;
            a.advance(
                0.01,
                &Track {
                    east,
                    north: 0.0,
                    ..track(0.0)
                },
            )
            .unwrap();
            let w = a.wind();
            assert!(w[0].abs() < 1e-12 && w[2] == 0.0, "{w:?}");
            sq += w[1] * w[1] / n as f64;
        }
        // 100 km over L = 5 m, 10⁴ independent stretches of 2L: the variance's standard
        // error 1.4 %; 5 % is 3.5 of them.
        assert!((sq - 1.0).abs() < 0.05, "{sq}");
    }

    #[test]
    fn bad_configurations_are_refused_with_the_quantity() {
        let bad = AtmosphereConfig {
            gust: Gust {
                length: 0.0,
                ..AtmosphereConfig::default().gust
            },
            ..AtmosphereConfig::default()
        };
        let e = Atmosphere::new(bad, &track(0.0)).unwrap_err();
        assert!(e.contains("gust length"), "{e}");
        let mut a = Atmosphere::new(AtmosphereConfig::default(), &track(0.0)).unwrap();
        let before = a.clone();
        assert!(a
            .advance(
                0.01,
                &Track {
                    airspeed: f64::NAN,
                    ..track(0.0)
                }
            )
            .is_err());
        assert_eq!(a, before, "a refused step changes nothing");
    }
}
