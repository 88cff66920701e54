//! Benchmarks of the closed-form models (issue 3): one Jensen response, a full sweep of 89
//! periods × 5 headings, and a 120 s pendulum run on a ship's A-frame. Vessel.js takes about
//! 22 µs per WaveMotion evaluation in Node on this machine.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use keel::motion::dopri::Options;
use keel::motion::jensen::{JensenParams, JensenShip, WaveInput, jensen};
use keel::motion::pendulum::{ShipPivot, simulate};
use keel::motion::timedomain::ClosedFormMotion;
use keel::waves::RegularWave;
use nalgebra::{Vector2, Vector3};

fn px121() -> JensenShip {
    JensenShip {
        lwl: 82.0,
        bwl: 17.63,
        draft: 7.97,
        cb: 0.563,
        cwp: 0.84,
        gmt: 0.87,
        x_g: 44.2,
        delta: Some(0.6),
        kxx: None,
    }
}

fn motion(c: &mut Criterion) {
    let ship = px121();
    let p = JensenParams::default();
    let w = WaveInput {
        omega: 2.0 * std::f64::consts::PI / 11.0,
        amplitude: 1.0,
        heading: 2.5,
        speed: 5.0,
    };
    c.bench_function("jensen/one_response", |b| {
        b.iter(|| jensen(black_box(&ship), black_box(&w), &p).expect("ok"))
    });
    c.bench_function("jensen/sweep_89_periods_5_headings", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for h in [0.0f64, 45.0, 90.0, 135.0, 180.0] {
                for i in 0..89 {
                    let period = 3.0 + 0.25 * i as f64;
                    let w = WaveInput {
                        omega: 2.0 * std::f64::consts::PI / period,
                        amplitude: 1.0,
                        heading: h.to_radians(),
                        speed: 0.0,
                    };
                    acc += jensen(&ship, &w, &p).expect("ok").heave_amp();
                }
            }
            acc
        })
    });
    let wave = RegularWave::new(2.0, 11.0, 2f64.to_radians(), 0.0, None, 9.81);
    let response = jensen(
        &ship,
        &WaveInput {
            omega: wave.omega,
            amplitude: 2.0,
            heading: wave.heading,
            speed: 0.0,
        },
        &p,
    )
    .expect("ok");
    let pivot = ShipPivot {
        motion: ClosedFormMotion {
            wave,
            response,
            position: Vector2::zeros(),
            heading: 0.0,
            speed: 0.0,
        },
        lever: Vector3::new(1.5 - 44.2, 0.0, 12.9 + 8.0 - 8.7 - 1.0),
    };
    c.bench_function("pendulum/aframe_120s_rtol1e-8", |b| {
        b.iter(|| {
            simulate(
                &pivot,
                4.0,
                9.81,
                [0.0; 4],
                0.0,
                120.0,
                &Options::standard(1e-8, 1e-10),
            )
            .expect("ok")
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(2));
    targets = motion
}
criterion_main!(benches);
