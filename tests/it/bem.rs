//! The BEM database (issue 16): readers against each other and against Capytaine's own numbers,
//! the radiation impulse responses against Ogilvie's relations and a closed form.

use keel::bem::{self, HydroDatabase, irf};
use nalgebra::Vector3;

use crate::common::repo;

fn wamit() -> HydroDatabase {
    let opts = bem::wamit::WamitOptions {
        reference_point: Vector3::new(0.0, 0.0, -1.0),
        ..Default::default()
    };
    bem::wamit::read_with(&repo("specs/bem/box_case_A.1"), &opts).unwrap()
}

#[test]
fn ogilvie_gives_the_database_back_from_the_impulse_responses() {
    let db = wamit();
    db.check().unwrap();
    let k = irf::radiation_irf(&db, 0.01, 60.0);
    let a_inf = db.a_infinite();
    let pairs = [(0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (1, 3), (0, 4)];
    let mut worst = [0.0f64; 7];
    let mut worst_b = [0.0f64; 7];
    for (w, (a, b)) in db.omega.iter().zip(db.added_mass.iter().zip(&db.damping)) {
        if !(0.5..=2.5).contains(w) {
            continue;
        }
        let (ar, br) = irf::ogilvie(&k, &a_inf, *w);
        for (n, &(i, j)) in pairs.iter().enumerate() {
            let amax = db
                .added_mass
                .iter()
                .map(|m| m[(i, j)].abs())
                .fold(0.0, f64::max);
            let bmax = db
                .damping
                .iter()
                .map(|m| m[(i, j)].abs())
                .fold(0.0, f64::max);
            worst[n] = worst[n].max((ar[(i, j)] - a[(i, j)]).abs() / amax);
            worst_b[n] = worst_b[n].max((br[(i, j)] - b[(i, j)]).abs() / bmax);
        }
    }
    println!(
        "A errors {worst:?}\nB errors {worst_b:?}\ntails {:?} {:?}",
        k.pairs, k.tail_exponents
    );
    assert!(worst.iter().all(|e| *e < 0.03), "{worst:?}");
    assert!(worst_b.iter().all(|e| *e < 0.03), "{worst_b:?}");
}

/// Largest difference between two databases, relative to each quantity's largest magnitude.
fn max_rel_diff(a: &HydroDatabase, b: &HydroDatabase) -> f64 {
    assert_eq!(a.omega.len(), b.omega.len());
    let mut worst: f64 = 0.0;
    for (x, y) in a.omega.iter().zip(&b.omega) {
        worst = worst.max((x - y).abs() / x);
    }
    let mats = |d: &HydroDatabase| -> Vec<nalgebra::Matrix6<f64>> {
        let mut v = d.added_mass.clone();
        v.extend(d.damping.iter().cloned());
        v.extend(d.added_mass_zero);
        v.extend(d.added_mass_infinite);
        v.extend(d.stiffness);
        v
    };
    let (ma, mb) = (mats(a), mats(b));
    assert_eq!(ma.len(), mb.len());
    for (p, q) in ma.iter().zip(&mb) {
        let scale = p.amax().max(1e-300);
        worst = worst.max((p - q).amax() / scale);
    }
    let (xa, xb) = (
        a.excitation.as_ref().unwrap(),
        b.excitation.as_ref().unwrap(),
    );
    for (ta, tb) in [
        (&xa.total, &xb.total),
        (
            xa.froude_krylov.as_ref().unwrap(),
            xb.froude_krylov.as_ref().unwrap(),
        ),
        (
            xa.diffraction.as_ref().unwrap(),
            xb.diffraction.as_ref().unwrap(),
        ),
    ] {
        let scale = ta
            .iter()
            .flatten()
            .flatten()
            .map(|c| c.norm())
            .fold(0.0, f64::max);
        for (ra, rb) in ta.iter().zip(tb) {
            for (fa, fb) in ra.iter().zip(rb) {
                for (ca, cb) in fa.iter().zip(fb) {
                    worst = worst.max((ca - cb).norm() / scale);
                }
            }
        }
    }
    worst
}

#[test]
fn the_three_file_forms_give_the_same_database() {
    let nc4 = bem::load(&repo("specs/bem/box_case_A.nc")).unwrap();
    let nc3 = bem::load(&repo("specs/bem/box_case_A_nc3.nc")).unwrap();
    let wam = wamit();
    // The two NetCDF files hold the same float64 numbers.
    assert_eq!(
        nc4,
        HydroDatabase {
            source: nc4.source.clone(),
            ..nc3.clone()
        }
    );
    assert_eq!(nc4.omega.len(), 40);
    assert_eq!(nc4.headings.len(), 5);
    assert!(nc4.added_mass_zero.is_some() && nc4.added_mass_infinite.is_some());
    assert_eq!(nc4.reference_point, Vector3::new(0.0, 0.0, -1.0));
    assert_eq!((nc4.rho, nc4.g, nc4.depth), (1025.0, 9.81, None));
    // Capytaine's values at ω = 0.5 rad/s (index 4 of the finite frequencies), read with
    // xarray: A33 and the sway-roll coupling, and F3 at β = 90° in keel's convention (the
    // conjugate of Capytaine's).
    assert_eq!(nc4.omega[4], 0.5);
    assert_eq!(nc4.added_mass[4][(2, 2)], 1424009.1393561428);
    assert_eq!(nc4.added_mass[4][(1, 3)], -422547.42034287844);
    let f3 = nc4.excitation.as_ref().unwrap().total[4][2][2];
    assert_eq!((f3.re, f3.im), (1795250.9607086761, 103540.66156714526));
    // WAMIT's text keeps about 6 significant digits: 1e-5 of each quantity's largest value.
    let d = max_rel_diff(&nc4, &wam);
    assert!(d < 1e-5, "WAMIT against NetCDF: {d:e}");
}
