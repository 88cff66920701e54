//! The lift line's force models on their own (issue 11): the elastic wire and the wave-zone
//! forces, against closed forms.

use approx::assert_relative_eq;
use keel::forces::wave_zone::{LoadHydro, submerged_fraction, terminal_velocity, wave_zone_force};
use keel::forces::wire::{DEFAULT_EA_PER_WEIGHT, ElasticWire};
use nalgebra::Vector3;

#[test]
fn the_wire_is_a_spring_that_only_pulls() {
    let w = ElasticWire {
        ea_n: 1e8,
        damping_n_s_m: 1e4,
        mass_kg_m: 0.0,
    };
    // EA s / L: 1e8 · 0.01 / 10 = 1e5 N, plus c·rate.
    assert_relative_eq!(w.tension(10.0, 10.01, 0.0), 1e5, max_relative = 1e-12);
    assert_relative_eq!(w.tension(10.0, 10.01, 0.5), 1e5 + 5e3, max_relative = 1e-12);
    // Slack, and a dashpot that would push: zero.
    assert_eq!(w.tension(10.0, 9.99, 0.0), 0.0);
    assert_eq!(w.tension(10.0, 10.0001, -100.0), 0.0);
    // Static stretch of a hanging load W: W L / EA.
    let weight = 20_000.0 * 9.81;
    let s = weight * 10.0 / w.ea_n;
    assert_relative_eq!(w.tension(10.0, 10.0 + s, 0.0), weight, max_relative = 1e-12);
    // Axial period 2π √(m/k) and the damping of a given ratio.
    let k = w.ea_n / 10.0;
    assert_relative_eq!(
        w.axial_period(20_000.0, 10.0),
        2.0 * std::f64::consts::PI * (20_000.0 / k).sqrt(),
        max_relative = 1e-12
    );
    let d = w.with_damping_ratio(0.05, 20_000.0, 10.0);
    assert_relative_eq!(
        d.damping_n_s_m,
        0.1 * (k * 20_000.0).sqrt(),
        max_relative = 1e-12
    );
}

#[test]
fn the_default_wire_has_the_documented_rope_stiffness() {
    // 5 × the weight as minimum breaking load on 0.8 · 1770 MPa of metal, E = 100 GPa.
    assert_relative_eq!(DEFAULT_EA_PER_WEIGHT, 353.1, max_relative = 1e-3);
    let w = ElasticWire::for_load(5000.0 * 9.81);
    // The axial period does not depend on the mass: 2π √(L / (353 g)) = 0.2135 s at 4 m.
    assert_relative_eq!(w.axial_period(5000.0, 4.0), 0.2135, max_relative = 1e-3);
}

fn cube() -> LoadHydro {
    // A 4 × 4 × 3 m subsea module.
    LoadHydro {
        volume_m3: 48.0,
        height_m: 3.0,
        drag_coefficient: [1.0; 3],
        area_m2: [12.0, 12.0, 16.0],
        added_mass_coefficient: [0.6, 0.6, 0.8],
    }
}

#[test]
fn a_load_in_the_wave_zone_feels_buoyancy_drag_and_wave_inertia() {
    let h = cube();
    let (rho, g) = (1025.0, 9.81);
    // Half immersed in calm water at rest: buoyancy ρ g V/2, nothing else.
    let f = submerged_fraction(0.0, 3.0, 0.0);
    assert_relative_eq!(f, 0.5);
    let z = Vector3::zeros();
    let force = wave_zone_force(&h, f, rho, g, &z, &z, &z);
    assert_relative_eq!(force.z, rho * g * 24.0, max_relative = 1e-12);
    assert_eq!((force.x, force.y), (0.0, 0.0));
    // In air: nothing; fully submerged: the whole volume.
    assert_eq!(submerged_fraction(5.0, 3.0, 0.0), 0.0);
    assert_eq!(submerged_fraction(-5.0, 3.0, 0.0), 1.0);
    assert_eq!(wave_zone_force(&h, 0.0, rho, g, &z, &z, &z), z);
    // Sinking at the terminal speed, drag and buoyancy balance the weight.
    let m = 50_000.0;
    let vt = terminal_velocity(&h, m, rho, g);
    assert_relative_eq!(
        vt,
        (2.0 * (m - rho * 48.0) * g / (rho * 1.0 * 16.0)).sqrt(),
        max_relative = 1e-12
    );
    let f = wave_zone_force(&h, 1.0, rho, g, &z, &z, &Vector3::new(0.0, 0.0, -vt));
    assert_relative_eq!(f.z, m * g, max_relative = 1e-12);
    // A wave acceleration pushes with (1 + Ca) ρ V a.
    let a = Vector3::new(0.3, 0.0, 0.0);
    let f = wave_zone_force(&h, 1.0, rho, g, &z, &a, &z);
    assert_relative_eq!(f.x, 1.6 * rho * 48.0 * 0.3, max_relative = 1e-12);
    // Drag opposes the motion relative to the water.
    let f = wave_zone_force(&h, 1.0, rho, g, &z, &z, &Vector3::new(1.0, 0.0, 0.0));
    assert_relative_eq!(f.x, -0.5 * rho * 12.0, max_relative = 1e-12);
    // A floating load does not sink.
    assert_eq!(terminal_velocity(&h, 40_000.0, rho, g), 0.0);
}
