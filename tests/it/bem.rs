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
fn wamit_files_with_fortran_d_exponents_read_as_with_e() {
    // The same database written with double-precision exponents (1.234D+02, as Fortran's D
    // format writes them) reads to the same numbers, bit for bit.
    let dir = tempfile::tempdir().unwrap();
    let mut changed = 0;
    for ext in ["1", "3", "3fk", "3sc", "hst"] {
        let text = std::fs::read_to_string(repo(&format!("specs/bem/box_case_A.{ext}"))).unwrap();
        let d = text.replace("e+", "D+").replace("e-", "d-");
        changed += (d != text) as usize;
        std::fs::write(dir.path().join(format!("box_case_A.{ext}")), d).unwrap();
    }
    assert!(changed >= 4, "the files had no E exponents to rewrite");
    let opts = bem::wamit::WamitOptions {
        reference_point: Vector3::new(0.0, 0.0, -1.0),
        ..Default::default()
    };
    let d = bem::wamit::read_with(&dir.path().join("box_case_A.1"), &opts).unwrap();
    let e = wamit();
    assert_eq!(d.omega, e.omega);
    assert_eq!(d.added_mass, e.added_mass);
    assert_eq!(d.damping, e.damping);
    assert_eq!(d.excitation, e.excitation);
    // A -0 on file (here the yaw stiffness, 0 for a free body) prints as 0 in the summary.
    let hst = dir.path().join("box_case_A.hst");
    let text = std::fs::read_to_string(&hst).unwrap();
    let zero = text.lines().find(|l| l.starts_with("    6     6")).unwrap();
    std::fs::write(&hst, text.replace(zero, "    6     6 -0.000000D+00")).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_keel"))
        .arg("bem")
        .arg(dir.path().join("box_case_A.1"))
        .output()
        .unwrap();
    let shown = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        shown.contains("C diagonal") && !shown.contains("-0.0000e0"),
        "{shown}"
    );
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

#[test]
fn the_impulse_response_of_a_known_damping_matches_its_closed_form() {
    // B(ω) = ω e^{−ω} has K(t) = (2/π)(1 − t²)/(1 + t²)², sampled like a BEM grid (0.02 rad/s
    // to 12 rad/s, where B has fallen to 2e-4 of its peak).
    let omega: Vec<f64> = (1..=600).map(|k| 0.02 * k as f64).collect();
    let zero = nalgebra::Matrix6::zeros();
    let damping = omega
        .iter()
        .map(|w| {
            let mut b = zero;
            b[(2, 2)] = w * (-w).exp();
            b
        })
        .collect();
    let db = HydroDatabase {
        source: "<synthetic>".into(),
        added_mass: vec![zero; omega.len()],
        omega,
        damping,
        added_mass_zero: None,
        added_mass_infinite: Some(zero),
        headings: Vec::new(),
        excitation: None,
        stiffness: None,
        inertia: None,
        rho: 1025.0,
        g: 9.81,
        depth: None,
        reference_point: Vector3::zeros(),
        warnings: Vec::new(),
    };
    db.check().unwrap();
    let k = irf::radiation_irf(&db, 0.01, 60.0);
    assert_eq!(k.pairs, vec![(2, 2)]);
    let exact = |t: f64| 2.0 / std::f64::consts::PI * (1.0 - t * t) / (1.0 + t * t).powi(2);
    let mut worst: f64 = 0.0;
    // Up to 45 s, before the taper of the last quarter of the memory.
    for (n, m) in k.k.iter().enumerate().take(4500) {
        let t = n as f64 * 0.01;
        worst = worst.max((m[(2, 2)] - exact(t)).abs());
    }
    // Linear interpolation on a 0.02 rad/s grid: an error of h²/8 · max|B''| ≈ 1e-4.
    assert!(worst < 1e-3 * exact(0.0), "{worst:e}");
}

use keel::runner::{build_world, simulate, summarise};

/// The case A box of the shipped decay scene with `sets` applied.
fn box_scene(sets: &[String]) -> keel::scene::Scene {
    keel::scene::load(&repo("scenes/bem_box_free_decay.json"), sets).unwrap()
}

/// Times of the upward zero crossings of a channel after `from` (s).
fn crossings(ts: &keel::runner::TimeSeries, name: &str, from: f64) -> Vec<f64> {
    let t = ts.column("t_s").unwrap();
    let x = ts.column(name).unwrap();
    (1..t.len())
        .filter(|&i| t[i] > from && x[i - 1] < 0.0 && x[i] >= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]))
        .collect()
}

fn mean_period(c: &[f64]) -> f64 {
    (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
}

#[test]
fn free_decay_of_the_box_with_its_database_has_the_bem_periods() {
    let db = bem::load(&repo("specs/bem/box_case_A.nc")).unwrap();
    let m = db.inertia.unwrap();
    let c = db.stiffness.unwrap();
    let n = db.natural_periods(&m, &c);
    let cases = [
        (
            "roll",
            r#"{"roll_deg": 3}"#,
            "box.roll_deg",
            3usize,
            n[1].unwrap(),
        ),
        (
            "pitch",
            r#"{"pitch_deg": 1}"#,
            "box.pitch_deg",
            4,
            n[2].unwrap(),
        ),
    ];
    for radiation in ["convolution", "state_space"] {
        for (mode, initial, channel, j, tn) in cases {
            let sc = box_scene(&[
                format!("vessels.0.initial={initial}"),
                format!("vessels.0.hydrodynamics.radiation={radiation}"),
            ]);
            let mut w = build_world(&sc).unwrap();
            let (ts, err) = simulate(&mut w, 30.0, 0.02, |_| {});
            assert!(err.is_none(), "{err:?}");
            let wn = 2.0 * std::f64::consts::PI / tn;
            let (a, b) = db.at(wn);
            let zeta = b[(j, j)] / (2.0 * (c[(j, j)] * (m[(j, j)] + a[(j, j)])).sqrt());
            let expected = tn / (1.0 - zeta * zeta).sqrt();
            let got = mean_period(&crossings(&ts, channel, 0.0));
            // The issue's bound: 2 %. (Roll couples with sway through A24 and B24.)
            assert!(
                (got / expected - 1.0).abs() < 0.02,
                "{radiation} {mode}: {got:.3} s against {expected:.3} s (T_n {tn:.3} s, ζ {zeta:.3})"
            );
        }
        // Heave: the Cummins solution of this box decays at 4.38 s, 5.6 % short of
        // T_n/√(1 − ζ²) = 4.64 s, because A33(ω) falls by a third across the band a 14 %
        // damped decay spans; an independent integration of the same equation
        // (tests/data/capytaine/cummins_heave_decay.py: spline and trapezoid transforms,
        // semi-implicit Euler) gives maxima 4.45, 4.39, 4.37, 4.36 s apart. Within 1 %.
        let sc = box_scene(&[
            r#"vessels.0.initial={"heave_m": 0.2}"#.to_string(),
            format!("vessels.0.hydrodynamics.radiation={radiation}"),
        ]);
        let mut w = build_world(&sc).unwrap();
        let (ts, err) = simulate(&mut w, 25.0, 0.02, |_| {});
        assert!(err.is_none(), "{err:?}");
        let got = mean_period(&crossings(&ts, "box.heave_m", 2.0));
        assert!(
            (got / 4.38 - 1.0).abs() < 0.01,
            "{radiation} heave: {got:.3} s"
        );
    }
}

/// Steady amplitude per metre of wave (m/m, rad/m) of a mode in a regular wave of frequency ω
/// and heading β (deg), from the engine.
fn engine_rao(radiation: &str, omega: f64, beta: f64, mode: &str, roll_damping: f64) -> f64 {
    engine_rao_with(radiation, omega, beta, mode, roll_damping, &[])
}

/// [`engine_rao`] with more scene settings.
fn engine_rao_with(
    radiation: &str,
    omega: f64,
    beta: f64,
    mode: &str,
    roll_damping: f64,
    more: &[&str],
) -> f64 {
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut sets = vec![
        "vessels.0.initial={}".to_string(),
        format!(
            r#"environment.waves={{"type": "regular", "amplitude_m": 0.1, "period_s": {period}, "heading_deg": {beta}}}"#
        ),
        format!("vessels.0.hydrodynamics.radiation={radiation}"),
        format!(r#"vessels.0.damping={{"roll_n_m_s_rad": {roll_damping}}}"#),
    ];
    sets.extend(more.iter().map(|s| s.to_string()));
    let sc = box_scene(&sets);
    let mut w = build_world(&sc).unwrap();
    // 40 s for the start to die out, then the fit window of ten periods.
    let duration = 40.0 + 10.0 * period;
    let (ts, err) = simulate(&mut w, duration, 0.02, |_| {});
    assert!(err.is_none(), "{err:?}");
    let s = summarise(&sc, &w, &ts, "ok");
    let a = s.vessels["box"].modes[mode].amplitude_per_wave_m.unwrap();
    if mode == "heave" { a } else { a.to_radians() }
}

/// Capytaine's regular-wave responses of the case A box (kxx 0.35 B, kyy 0.25 L).
struct CaseARaos(serde_json::Value);

impl CaseARaos {
    fn load() -> Self {
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(repo("tests/data/capytaine/box_case_A.json")).unwrap(),
        )
        .unwrap();
        CaseARaos(json["rao"]["kxx035B_kyy025L"].clone())
    }

    /// The roll damping added for 10 % of critical, N·m·s/rad.
    fn b44(&self) -> f64 {
        self.0["B44_added_for_10pct_Nms_per_rad"].as_f64().unwrap()
    }

    /// The amplitude of `mode` in `variant` at heading `beta` (degrees, as the file names it)
    /// and ω `w` (one of the file's frequencies).
    fn amplitude(&self, variant: &str, beta: &str, mode: &str, w: f64) -> f64 {
        let grid: Vec<f64> =
            serde_json::from_value(self.0["no_extra_damping"]["omega_rad_s"].clone()).unwrap();
        let k = grid.iter().position(|g| (g - w).abs() < 1e-9).unwrap();
        self.0[variant]["by_heading"][beta][mode]["amplitude"][k]
            .as_f64()
            .unwrap()
    }
}

/// The failures `check` finds in `jobs`, the jobs split between two threads.
fn failures_on_two_threads<J: Sync>(
    jobs: &[J],
    check: impl Fn(&J) -> Option<String> + Sync,
) -> Vec<String> {
    let half = jobs.len() / 2;
    std::thread::scope(|s| {
        let first = s.spawn(|| jobs[..half].iter().filter_map(&check).collect::<Vec<_>>());
        let mut out: Vec<String> = jobs[half..].iter().filter_map(&check).collect();
        out.extend(first.join().unwrap());
        out
    })
}

/// (radiation, ω, (mode, heading, Capytaine's variant, extra roll damping)).
type Job<'a> = (&'a str, f64, (&'a str, f64, &'a str, f64));

#[test]
fn regular_wave_responses_match_capytaine_raos() {
    let raos = CaseARaos::load();
    let b44 = raos.b44();
    let omegas = [0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0];
    // (mode, heading, Capytaine's variant, extra roll damping)
    let cases = [
        ("heave", 90.0, "no_extra_damping", 0.0),
        ("roll", 90.0, "roll_damping_10pct_critical", b44),
        ("pitch", 180.0, "no_extra_damping", 0.0),
    ];
    let mut jobs: Vec<Job> = Vec::new();
    for r in ["convolution", "state_space"] {
        for w in omegas {
            for c in cases {
                jobs.push((r, w, c));
            }
        }
    }
    let check = |&(r, w, (mode, beta, variant, b)): &Job| {
        let got = engine_rao(r, w, beta, mode, b);
        let want = raos.amplitude(variant, &format!("{beta}"), mode, w);
        let err = (got / want - 1.0).abs();
        println!("{r} {mode} ω {w}: {:+.2} %", 100.0 * (got / want - 1.0));
        // The issue's bound: 5 %.
        (err >= 0.05).then(|| {
            format!(
                "{r} {mode} β {beta}° ω {w}: {got:.5} against {want:.5} ({:.1} %)",
                100.0 * err
            )
        })
    };
    let results = failures_on_two_threads(&jobs, check);
    assert!(results.is_empty(), "{}", results.join("\n"));
}

#[test]
fn oblique_seas_with_the_databases_restoring_match_capytaine_raos() {
    // The restoring of the database's stiffness ("bem") in bow-quartering seas, where the hull
    // yaws a little as it rolls and pitches: its pitch moment once went on acting about the
    // pitch axis of the start and leaked into roll (a 60 × 12 m box rolled 1.1 to 2.5 times
    // Capytaine's answer at 135°; with the mesh's restoring, 0.96 to 1.01).
    let raos = CaseARaos::load();
    let b44 = raos.b44();
    let jobs: Vec<(f64, &str)> = [0.8, 1.2, 1.6]
        .into_iter()
        .flat_map(|w| [(w, "roll"), (w, "pitch")])
        .collect();
    let check = |&(w, mode): &(f64, &str)| {
        let want = raos.amplitude("roll_damping_10pct_critical", "135", mode, w);
        let got = engine_rao_with(
            "convolution",
            w,
            135.0,
            mode,
            b44,
            &[r#"vessels.0.hydrostatics="bem""#],
        );
        let err = (got / want - 1.0).abs();
        println!(
            "bem restoring {mode} β 135° ω {w}: {:+.2} %",
            100.0 * (got / want - 1.0)
        );
        // The issue's bound for regular-wave responses against Capytaine: 5 %.
        (err >= 0.05).then(|| format!("{mode} ω {w}: {got:.5} against {want:.5}"))
    };
    let results = failures_on_two_threads(&jobs, check);
    assert!(results.is_empty(), "{}", results.join("\n"));
}

#[test]
fn the_constant_model_is_the_constant_coefficient_engine() {
    // Radiation "constant" at the heave natural frequency (its default) against the same box
    // with no database and that A33(ω_n), B33(ω_n) given as scene constants: the heave
    // decays coincide (the box's heave is uncoupled).
    let sc = box_scene(&[
        r#"vessels.0.initial={"heave_m": 0.2}"#.to_string(),
        "vessels.0.hydrodynamics.radiation=constant".to_string(),
    ]);
    let mut w = build_world(&sc).unwrap();
    let m = w.vessel_models().next().unwrap().clone();
    let keel::vessel::Radiation::Constant { omega, damping } = &m.hydro.as_ref().unwrap().radiation
    else {
        panic!("constant model expected");
    };
    let db = bem::load(&repo("specs/bem/box_case_A.nc")).unwrap();
    let (a, b) = db.at(*omega);
    assert_eq!(m.added_mass[2], a[(2, 2)]);
    assert_eq!(damping[(2, 2)], b[(2, 2)]);
    // ω_n solves ω² (M + A33(ω)) = C33.
    let c33 = db.stiffness.unwrap()[(2, 2)];
    assert!((omega * omega * (461250.0 + a[(2, 2)]) / c33 - 1.0).abs() < 1e-6);
    let (ts, err) = simulate(&mut w, 20.0, 0.02, |_| {});
    assert!(err.is_none(), "{err:?}");
    let plain = box_scene(&[
        r#"vessels.0.initial={"heave_m": 0.2}"#.to_string(),
        "vessels.0.hydrodynamics=null".to_string(),
        format!(r#"vessels.0.added_mass={{"heave_kg": {}}}"#, a[(2, 2)]),
        format!(r#"vessels.0.damping={{"heave_n_s_m": {}}}"#, b[(2, 2)]),
    ]);
    let mut w2 = build_world(&plain).unwrap();
    let (ts2, err) = simulate(&mut w2, 20.0, 0.02, |_| {});
    assert!(err.is_none(), "{err:?}");
    let (z1, z2) = (
        ts.column("box.heave_m").unwrap(),
        ts2.column("box.heave_m").unwrap(),
    );
    let worst = z1
        .iter()
        .zip(&z2)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    // f32 states of two engines with differently ordered sums: 1e-4 of the 0.2 m release.
    assert!(worst < 2e-5, "{worst:e} m");
    // And the decay period is the constant-coefficient one.
    let zeta = b[(2, 2)] / (2.0 * (c33 * (461250.0 + a[(2, 2)])).sqrt());
    let td = 2.0 * std::f64::consts::PI / omega / (1.0 - zeta * zeta).sqrt();
    let got = mean_period(&crossings(&ts, "box.heave_m", 0.0));
    assert!((got / td - 1.0).abs() < 0.01, "{got} against {td}");
}

fn keel_cli(args: &[&str]) -> (i32, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_keel"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn a_coarse_meshs_asymmetry_is_warned_and_its_noise_is_not_fitted() {
    // Found with Capytaine on a 60 × 12 m box: its sway–roll damping about the CG, B24 and
    // B42, came out a factor of 10 apart (21 % of √(B22 B44)), and keel refused the database.
    // A coupling that much apart is now used as given, with a warning naming the worst pair.
    let dir = tempfile::tempdir().unwrap();
    let src = repo("specs/bem");
    let copy_set = |name: &str, f: &dyn Fn(&str) -> String| -> std::path::PathBuf {
        for ext in ["1", "3", "3fk", "3sc", "hst"] {
            let t = std::fs::read_to_string(src.join(format!("box_case_A.{ext}"))).unwrap();
            let t = if ext == "1" { f(&t) } else { t };
            std::fs::write(dir.path().join(format!("{name}.{ext}")), t).unwrap();
        }
        dir.path().join(format!("{name}.1"))
    };
    // Each line of the .1 file: period, i, j, A (and B at a finite frequency), 1-based DOFs.
    let each = |t: &str, g: &dyn Fn(&[&str]) -> Option<String>| -> String {
        t.lines()
            .map(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                g(&f).unwrap_or_else(|| l.to_string())
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    // A(0)'s roll–sway coupling −363 as −563 (WAMIT's units): 23 % of √(A22 A44) from its
    // mirror.
    let coarse = copy_set("coarse", &|t| {
        t.replacen("-3.631557e+02", "-5.631557e+02", 1)
    });
    let (code, err) = keel_cli(&["bem", coarse.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("coarse.1: added_mass: not symmetric")
            && err.contains("at omega=0: [1][3] = -5.772346e5 and [3][1] = -3.719293e5")
            && err.contains("22.7 % of √|M_ii M_jj|")
            && err.contains("used as given"),
        "{err}"
    );
    // A limit the solver could not evaluate (Capytaine writes A(0) as NaN in water of finite
    // depth): not used, with a warning; the rest is read. And what a WAMIT set does not say
    // (depth, reference point) is said.
    let limit = copy_set("limit", &|t| {
        each(t, &|f| {
            (f.len() == 4 && f[0] == "-1.000000e+00")
                .then(|| format!("{} {} {} nan", f[0], f[1], f[2]))
        })
    });
    let (code, err) = keel_cli(&["bem", limit.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("limit.1: the added mass at ω = 0 is not a number")
            && err.contains("not used")
            && !err.contains("water depth")
            && err.contains("does not state its reference point"),
        "{err}"
    );
    let (code, err) = keel_cli(&["bem", limit.to_str().unwrap(), "--reference-point", "0,0,0"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("reference point"), "{err}");
    // NaN at a finite frequency is still refused.
    let nan_at_finite = copy_set("nanfinite", &|t| t.replacen("1.033197e+01", "nan", 1));
    let (code, err) = keel_cli(&["bem", nan_at_finite.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("nanfinite.1") && err.contains("line"), "{err}");
    // A negative heave added mass at one frequency: used as given, and said.
    let negative = copy_set("negative", &|t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let k = lines
            .iter()
            .position(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                f.len() == 5
                    && f[0].parse::<f64>().is_ok_and(|p| p > 0.0)
                    && f[1] == "3"
                    && f[2] == "3"
            })
            .expect("a heave row at a finite period");
        let f: Vec<String> = lines[k].split_whitespace().map(str::to_string).collect();
        lines[k] = format!("{} {} {} -{} {}", f[0], f[1], f[2], f[3], f[4]);
        lines.join("\n") + "\n"
    });
    let (code, err) = keel_cli(&["bem", negative.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("negative.1: added_mass: the heave diagonal [2][2] is negative at 1 of"),
        "{err}"
    );
    // As shipped: no such warning.
    let (code, err) = keel_cli(&["bem", src.join("box_case_A.1").to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("not symmetric"), "{err}");
    assert!(!err.contains("is negative"), "{err}");
    // A body with no yaw damping (a vertical cylinder): a BEM solver gives it as noise, here
    // 1e-12 N·m·s and 1e-13 for its couplings, 1e-16 of the pitch damping. Its impulse
    // responses are not fitted as if they were real (they were: 20 pairs, 82 % error).
    let quiet = copy_set("quiet", &|t| {
        each(t, &|f| {
            let per: f64 = f.first()?.parse().ok()?;
            if f.len() != 5 || per <= 0.0 || (f[1] != "6" && f[2] != "6") {
                return None;
            }
            // (Its added mass too, the diagonal a negative noise.)
            let (a, b) = if f[1] == f[2] {
                ("-1e-12", "1e-12")
            } else {
                ("1e-13", "1e-13")
            };
            Some(format!("{} {} {} {a} {b}", f[0], f[1], f[2]))
        })
    });
    let irf = |db: &std::path::Path, out: &str| -> (i32, String, String) {
        let out = dir.path().join(out);
        let (code, err) = keel_cli(&[
            "bem",
            db.to_str().unwrap(),
            "--irf",
            "--out",
            out.to_str().unwrap(),
        ]);
        let head = std::fs::read_to_string(out.join("irf.csv"))
            .unwrap_or_default()
            .lines()
            .next()
            .unwrap_or("")
            .to_string();
        (code, err, head)
    };
    let (code, err, head) = irf(&quiet, "quiet_irf");
    assert_eq!(code, 0, "{err}");
    // Noise is not warned of as a negative added mass.
    assert!(!err.contains("is negative"), "{err}");
    // The pairs of the box as shipped but yaw's (K_6_6).
    assert_eq!(
        head, "t_s,K_1_1,K_1_5,K_2_2,K_2_4,K_3_3,K_4_2,K_4_4,K_5_1,K_5_5",
        "{err}"
    );
}

#[test]
fn a_wamit_sets_rounded_top_frequency_and_its_headings_in_degrees() {
    // WAMIT writes periods to six digits: 2 rad/s comes back as 1.99999978, and `--omega 2`
    // was refused as above the database. Within 1e-6 of the top is the top.
    let one = repo("specs/bem/box_case_A.1");
    let text = std::fs::read_to_string(&one).unwrap();
    let least = text
        .lines()
        .filter_map(|l| l.split_whitespace().next()?.parse::<f64>().ok())
        .filter(|&p| p > 0.0)
        .fold(f64::INFINITY, f64::min);
    let top = 2.0 * std::f64::consts::PI / least;
    let ask = |w: f64| keel_cli(&["bem", one.to_str().unwrap(), "--omega", &format!("{w}")]);
    let (code, err) = ask(top * (1.0 + 5e-7));
    assert_eq!(code, 0, "{err}");
    let (code, err) = ask(top * (1.0 + 1e-4));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--omega") && err.contains("highest frequency"),
        "{err}"
    );
    // A heading beyond ±360° in a .3 file is named there, at its line, in degrees (it was
    // named in the .1 file, in radians).
    let dir = tempfile::tempdir().unwrap();
    for ext in ["1", "3", "3fk", "3sc", "hst"] {
        let mut t = std::fs::read_to_string(repo(&format!("specs/bem/box_case_A.{ext}"))).unwrap();
        if ext == "3" {
            let first = t.lines().next().unwrap().to_string();
            let f: Vec<&str> = first.split_whitespace().collect();
            let bad = format!("{} 400.0 {}", f[0], f[2..].join(" "));
            t = t.replacen(&first, &bad, 1);
        }
        std::fs::write(dir.path().join(format!("head.{ext}")), t).unwrap();
    }
    let (code, err) = keel_cli(&["bem", dir.path().join("head.1").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("head.3: line 1") && err.contains("found 400°"),
        "{err}"
    );
}

#[test]
fn the_state_space_fit_keeps_the_area_under_each_impulse_response() {
    // ∫K dt is the damping at low frequency, B(0) (zero in deep water). Prony's residues left
    // it at 1–4 % of each kernel's peak times a second, of either sign: for a 60 × 12 m box
    // the yaw kernel's −2.1e7 N·m·s cancelled most of the drift damping, and the hull yawed
    // 7° in oblique waves where the convolution of the same kernel yawed 0.5°.
    let db = bem::load(&repo("specs/bem/box_case_A.nc")).unwrap();
    let dt = 0.01;
    let irf = keel::bem::irf::radiation_irf(&db, dt, 60.0);
    let sys = keel::bem::state_space::RadiationSystem::fit(&irf);
    assert_eq!(sys.pairs.len(), irf.pairs.len());
    for p in &sys.pairs {
        let k: Vec<f64> = irf.k.iter().map(|m| m[(p.i, p.j)]).collect();
        let area: f64 = k.windows(2).map(|w| 0.5 * (w[0] + w[1]) * dt).sum();
        let fitted: f64 = p
            .poles
            .iter()
            .zip(&p.residues)
            .map(|(l, c)| (-c / l).re)
            .sum();
        let peak = k.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // The constraint holds to 1e-4 of the peak times a second (it was 1e-2 to 4e-2).
        assert!(
            (fitted - area).abs() < 1e-4 * peak,
            "K_{}_{}: fitted area {fitted:e} against {area:e} (peak {peak:e})",
            p.i + 1,
            p.j + 1
        );
        // And the fit is still a fit: the relative RMS error the runs report, below 5 %.
        assert!(
            p.error < 0.05,
            "K_{}_{}: error {}",
            p.i + 1,
            p.j + 1,
            p.error
        );
    }
}

#[test]
fn bad_databases_exit_2_naming_the_file_and_the_variable() {
    let dir = tempfile::tempdir().unwrap();
    let src = repo("specs/bem");
    let copy_set = |name: &str| -> std::path::PathBuf {
        for ext in ["1", "3", "3fk", "3sc", "hst"] {
            std::fs::copy(
                src.join(format!("box_case_A.{ext}")),
                dir.path().join(format!("{name}.{ext}")),
            )
            .unwrap();
        }
        dir.path().join(format!("{name}.1"))
    };
    let edit = |p: &std::path::Path, f: &dyn Fn(String) -> String| {
        let t = std::fs::read_to_string(p).unwrap();
        std::fs::write(p, f(t)).unwrap();
    };
    // A truncated NetCDF-4 file and one of random bytes after a NetCDF magic.
    let nc = std::fs::read(src.join("box_case_A.nc")).unwrap();
    let trunc = dir.path().join("trunc.nc");
    std::fs::write(&trunc, &nc[..nc.len() / 3]).unwrap();
    let junk = dir.path().join("junk.nc");
    std::fs::write(&junk, b"CDF\x01not a netcdf file at all").unwrap();
    // WAMIT: a word where a number belongs, an asymmetric matrix, a repeated period, a .3
    // period that is not in the .1.
    let word = copy_set("word");
    edit(&word, &|t| t.replacen("8.178075e+01", "eighty", 1));
    // (A roll–sway coupling of A(0) mistyped, −363 as +3632: they differ by more than
    // √(A22 A44) = 882, the most a coupling of a positive matrix can be.)
    let asym = copy_set("asym");
    edit(&asym, &|t| t.replacen("-3.631557e+02", "3.631557e+03", 1));
    let twice = copy_set("twice");
    edit(&twice, &|t| {
        let first: Vec<&str> = t.lines().take(36).collect();
        format!("{t}{}\n", first.join("\n"))
    });
    let period = copy_set("period");
    edit(&period.with_extension("3"), &|t| {
        t.replacen("2.094395e+00", "2.094999e+00", 1)
    });
    // Beyond any hull, negative damping, a period of −2, an empty ".nc", a folder.
    let huge = copy_set("huge");
    edit(&huge, &|t| t.replacen("8.178075e+01", "8.178075e+300", 1));
    let negb = copy_set("negb");
    edit(&negb, &|t| {
        t.lines()
            .map(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                if f.len() == 5 && f[0].parse::<f64>().unwrap() > 0.0 && f[1] == "3" && f[2] == "3"
                {
                    format!("{} {} {} {} -{}", f[0], f[1], f[2], f[3], f[4])
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    let minus2 = copy_set("minus2");
    edit(&minus2, &|t| {
        t.replacen("-1.000000e+00", "-2.000000e+00", 1)
    });
    let empty = dir.path().join("empty.nc");
    std::fs::write(&empty, b"").unwrap();
    let folder = dir.path().join("folder.nc");
    std::fs::create_dir(&folder).unwrap();
    let cases: [(&std::path::Path, &[&str]); 11] = [
        (&huge, &["huge.1", "added_mass[omega=0]", "beyond"]),
        (&negb, &["negb.1", "radiation_damping", "negative"]),
        (&minus2, &["minus2.1", "line 1", "PER"]),
        (&empty, &["empty.nc", "not a NetCDF file"]),
        (&folder, &["folder.nc", "regular file"]),
        (&trunc, &["trunc.nc"]),
        (&junk, &["junk.nc"]),
        (&word, &["word.1", "line 1"]),
        (
            &asym,
            &["asym.1", "added_mass[omega=0]", "not symmetric", "[1][3]"],
        ),
        (&twice, &["twice.1", "line 1513", "period -1"]),
        (&period, &["period.3", "line 1", "not a period"]),
    ];
    for (path, want) in cases {
        let (code, err) = keel_cli(&["bem", path.to_str().unwrap()]);
        assert_eq!(code, 2, "{}: {err}", path.display());
        for w in want {
            assert!(
                err.contains(w),
                "{}: expected {w:?} in {err}",
                path.display()
            );
        }
    }
    // Added mass given beside a database is refused (the database's is used).
    let (code, err) = keel_cli(&[
        "run",
        repo("scenes/bem_box_free_decay.json").to_str().unwrap(),
        "--set",
        r#"vessels.0.added_mass={"heave_kg": 1e6}"#,
        "--out",
        dir.path().join("out").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("vessels[0].added_mass.heave_kg"), "{err}");
    // A scene naming a database that is not there names the scene field.
    let (code, err) = keel_cli(&[
        "run",
        repo("scenes/bem_box_free_decay.json").to_str().unwrap(),
        "--set",
        "vessels.0.hydrodynamics.database=nowhere.nc",
        "--out",
        dir.path().join("out").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("vessels[0].hydrodynamics.database"), "{err}");
}

#[test]
fn the_hull_mesh_exported_for_a_bem_solver_floats_at_its_waterline() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("mesh");
    let spec = repo("specs/vesseljs/blockCase.json");
    let (code, err) = keel_cli(&[
        "hydro",
        spec.to_str().unwrap(),
        "--mesh-out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let mut f = std::fs::File::open(out.join("hull.stl")).unwrap();
    let stl = stl_io::read_stl(&mut f).unwrap();
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("mesh.json")).unwrap()).unwrap();
    // The part below z = 0 of the exported mesh displaces the ship's mass (blockCase floats
    // upright with 0.13° of trim, so the level cut at the mean draft differs from the floating
    // waterplane only by that trim: within 1 % of the volume).
    let mesh = keel::hull::HullMesh {
        vertices: stl
            .vertices
            .iter()
            .map(|v| nalgebra::Vector3::new(v.0[0] as f64, v.0[1] as f64, v.0[2] as f64))
            .collect(),
        triangles: stl
            .faces
            .iter()
            .map(|f| f.vertices.map(|k| k as u32))
            .collect(),
    };
    let plane = keel::hydrostatics::Waterplane {
        normal: nalgebra::Vector3::z(),
        offset: 0.0,
    };
    let s = keel::hydrostatics::submerged(&mesh, &plane);
    let mass = info["mass_kg"].as_f64().unwrap();
    assert!(info["trim_deg"].as_f64().unwrap().abs() < 1.0);
    assert!(
        (1025.0 * s.volume / mass - 1.0).abs() < 0.01,
        "{} m³ for {mass} kg",
        s.volume
    );
}

#[test]
fn a_frequency_above_the_database_is_refused_or_said() {
    // `keel bem --omega 50` printed the values at the database's highest frequency (3 rad/s)
    // labelled "at ω = 50" (found by hostile testing): refused with exit 2 naming --omega.
    let db = repo("specs/bem/box_case_A.nc");
    let top = bem::load(&db).unwrap().omega.last().copied().unwrap();
    let (code, err) = keel_cli(&["bem", db.to_str().unwrap(), "--omega", "50"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--omega") && err.contains("highest frequency"),
        "{err}"
    );
    let inside = format!("{}", 0.5 * top);
    let (code, err) = keel_cli(&["bem", db.to_str().unwrap(), "--omega", &inside]);
    assert_eq!(code, 0, "{err}");
    // A scene says when its constant model's frequency lies above the database.
    let scene = keel::scene::load(
        &repo("scenes/bem_box_free_decay.json"),
        &[
            "vessels.0.hydrodynamics.radiation=\"constant\"".into(),
            format!("vessels.0.hydrodynamics.omega_rad_s={}", 2.0 * top),
        ],
    )
    .unwrap();
    let w = keel::runner::build_world(&scene).unwrap().warnings;
    assert!(w.iter().any(|w| w.contains("highest frequency")), "{w:?}");
}

#[test]
fn a_database_with_no_body_inertia_or_a_far_reference_is_refused() {
    // A NaN or negative mass in inertia_matrix, or a rotation centre 1e300 m away, was taken
    // (the natural periods became null; found by hostile testing).
    let good = bem::load(&repo("specs/bem/box_case_A.nc")).unwrap();
    assert!(good.check().is_ok());
    for (k, v) in [(2, f64::NAN), (0, -1.0), (4, 0.0)] {
        let mut db = good.clone();
        db.inertia.as_mut().unwrap()[(k, k)] = v;
        let e = db.check().unwrap_err();
        assert!(e.to_string().contains("inertia_matrix"), "{e}");
    }
    let mut db = good.clone();
    db.reference_point.z = 1e300;
    assert!(
        db.check()
            .unwrap_err()
            .to_string()
            .contains("rotation_center")
    );
}

/// `bytes` with every occurrence of `from` replaced by `to` (of the same length).
fn patched(bytes: &[u8], from: &[u8], to: &[u8]) -> Vec<u8> {
    assert_eq!(from.len(), to.len());
    let mut out = bytes.to_vec();
    let mut found = false;
    let mut i = 0;
    while i + from.len() <= out.len() {
        if &out[i..i + from.len()] == from {
            out[i..i + from.len()].copy_from_slice(to);
            found = true;
            i += from.len();
        } else {
            i += 1;
        }
    }
    assert!(found, "{:?} not in the file", String::from_utf8_lossy(from));
    out
}

#[test]
fn a_damaged_or_incomplete_database_is_refused_or_said() {
    // Found by hostile testing: a NetCDF-3 file cut by 10 bytes was read without a word (the
    // variables stored last lost their data), a cut NetCDF-4 file said only "missing
    // variable", a database without rotation_center or water_depth was taken about the origin
    // or in deep water silently, a non-zero forward speed was not looked at, and WAMIT .3 and
    // .hst files kept the last of a repeated entry (a cut .hst gave zero roll stiffness).
    let dir = tempfile::tempdir().unwrap();
    let src = repo("specs/bem");
    let nc3 = std::fs::read(src.join("box_case_A_nc3.nc")).unwrap();
    let nc4 = std::fs::read(src.join("box_case_A.nc")).unwrap();
    let write = |name: &str, bytes: &[u8]| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    };
    let mut refused = Vec::new();
    for cut in [10, 1000] {
        refused.push((
            write(&format!("cut{cut}.nc"), &nc3[..nc3.len() - cut]),
            "truncated",
        ));
        refused.push((
            write(&format!("cut{cut}_4.nc"), &nc4[..nc4.len() - cut]),
            "truncated",
        ));
    }
    // forward_speed (a scalar double, big-endian in NetCDF-3) set to 1.5 m/s.
    let offset = netcdf_reader::NcFile::from_bytes(&nc3)
        .unwrap()
        .variable("forward_speed")
        .unwrap()
        .data_offset as usize;
    let mut moving = nc3.clone();
    moving[offset..offset + 8].copy_from_slice(&1.5f64.to_be_bytes());
    refused.push((write("moving.nc", &moving), "forward_speed"));
    // WAMIT: a repeated .3 line, a repeated .hst entry, a .hst without its roll entry.
    let copy_set = |name: &str, edit: &dyn Fn(&str, String) -> String| {
        for ext in ["1", "3", "3fk", "3sc", "hst"] {
            let t = std::fs::read_to_string(src.join(format!("box_case_A.{ext}"))).unwrap();
            std::fs::write(dir.path().join(format!("{name}.{ext}")), edit(ext, t)).unwrap();
        }
        dir.path().join(format!("{name}.1"))
    };
    let repeat_first = |t: String| format!("{t}{}\n", t.lines().next().unwrap());
    refused.push((
        copy_set("twice3", &|ext, t| {
            if ext == "3" { repeat_first(t) } else { t }
        }),
        "given twice",
    ));
    refused.push((
        copy_set("twicehst", &|ext, t| {
            if ext == "hst" { repeat_first(t) } else { t }
        }),
        "given twice",
    ));
    let no_roll = |t: String| {
        t.lines()
            .filter(|l| l.split_whitespace().take(2).collect::<Vec<_>>() != ["4", "4"])
            .map(|l| format!("{l}\n"))
            .collect::<String>()
    };
    refused.push((
        copy_set("noroll", &|ext, t| {
            if ext == "hst" { no_roll(t) } else { t }
        }),
        "no entry 4 4",
    ));
    // A .3 whose modulus or phase is not the complex number of its real and imaginary parts
    // (read) has been damaged; found by hostile testing (it was read without a word).
    let cols = |name: &str, col: usize, value: &str| {
        copy_set(name, &|ext, t| {
            if ext == "3" {
                let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
                let mut f: Vec<String> = lines[0].split_whitespace().map(str::to_string).collect();
                f[col] = value.to_string();
                lines[0] = f.join(" ");
                lines.join("\n") + "\n"
            } else {
                t
            }
        })
    };
    refused.push((
        cols("badre", 5, "-1.211160e+01"),
        "not the real and imaginary parts",
    ));
    refused.push((
        cols("badphase", 4, "124.360"),
        "not the real and imaginary parts",
    ));
    refused.push((
        cols("negmod", 3, "-1.968766e+01"),
        "not the real and imaginary parts",
    ));
    // Found by hostile testing: an empty .3 was read as excitation without a heading, and a
    // run then panicked on its first wave; two rows run together said "missing modes".
    refused.push((
        copy_set("empty3", &|ext, t| {
            if ext == "3" { "\n\n".into() } else { t }
        }),
        "no excitation rows",
    ));
    refused.push((
        copy_set("joined3", &|ext, t| {
            if ext == "3" {
                t.replacen('\n', " ", 1)
            } else {
                t
            }
        }),
        "line 1: expected 7 finite numbers",
    ));
    // Read as they are (the same database): lines ending in CR alone; the .3-type files at
    // four significant digits with the phase in whole degrees; a .3sc of zeros written as −0
    // (atan2 gave 180° there, and the phase check refused them).
    let four = |t: String| {
        t.lines()
            .map(|l| {
                let f: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                format!(
                    "{:e} {} {} {:.3e} {:.0} {:.3e} {:.3e}\n",
                    f[0], f[1], f[2], f[3], f[4], f[5], f[6]
                )
            })
            .collect::<String>()
    };
    let zeros = |t: String| {
        t.lines()
            .map(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                format!("{} {} {} 0 -0.000 -0 0\n", f[0], f[1], f[2])
            })
            .collect::<String>()
    };
    let reference = bem::load(&copy_set("same", &|_, t| t)).unwrap();
    for (name, edited) in [
        (
            "cr",
            copy_set("cr", &|ext, t| {
                if ext == "3" { t.replace('\n', "\r") } else { t }
            }),
        ),
        (
            // Line ends CR LF, LF and CR in turn in one file (a lone CR joined two rows).
            "mixed",
            copy_set("mixed", &|ext, t| {
                if ext == "3" {
                    let ends = ["\r\n", "\n", "\r"];
                    t.lines()
                        .enumerate()
                        .map(|(i, l)| format!("{l}{}", ends[i % 3]))
                        .collect()
                } else {
                    t
                }
            }),
        ),
        (
            "four",
            copy_set("four", &|ext, t| {
                if ext.starts_with('3') { four(t) } else { t }
            }),
        ),
        (
            "zeros",
            copy_set("zeros", &|ext, t| if ext == "3sc" { zeros(t) } else { t }),
        ),
    ] {
        let db = bem::load(&edited).unwrap_or_else(|e| panic!("{name}: {e}"));
        let x = db.excitation.as_ref().unwrap();
        let r = reference.excitation.as_ref().unwrap();
        // The total and its parts (Froude–Krylov, diffraction): the zeros' diffraction is
        // zero, the rest the reference's. Four digits: within their rounding (5e-4 of each
        // value, the largest 20 N); else the same numbers.
        let parts = |t: &bem::ExcitationTable| {
            [
                t.total.clone(),
                t.froude_krylov.clone().unwrap(),
                t.diffraction.clone().unwrap(),
            ]
        };
        for (k, (xs, rs)) in parts(x).iter().zip(&parts(r)).enumerate() {
            let values = |t: &Vec<Vec<bem::Excitation6>>| {
                t.iter().flatten().flatten().copied().collect::<Vec<_>>()
            };
            let (xv, rv) = (values(xs), values(rs));
            let big = rv.iter().map(|c| c.norm()).fold(0.0, f64::max);
            let tol = if name == "four" { 1e-3 * big } else { 0.0 };
            for (a, b) in xv.iter().zip(&rv) {
                let want = if name == "zeros" && k == 2 {
                    0.0 * b
                } else {
                    *b
                };
                assert!(
                    (a - want).norm() <= tol,
                    "{name} part {k}: {a} against {want}"
                );
            }
        }
    }
    // Found by hostile testing: an empty .1 was blamed on the .3's first period; a line in a
    // message kept its control characters (an ESC recoloured the terminal) and its length.
    refused.push((
        copy_set("empty1", &|ext, t| {
            if ext == "1" { String::new() } else { t }
        }),
        "empty1.1: PER: expected rows at two or more finite periods",
    ));
    let noisy = copy_set("noisy", &|ext, t| {
        if ext == "hst" {
            format!("1 1 \x1b[31m{}\n{t}", "9 ".repeat(100_000))
        } else {
            t
        }
    });
    let (code, err) = keel_cli(&["bem", noisy.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("noisy.hst: line 1") && err.contains("\\u{1b}[31m"),
        "{err}"
    );
    assert!(!err.contains('\x1b') && err.len() < 400, "{err}");
    // A missing .nc is said to be missing (it was a missing `NAME.nc.1`).
    let (code, err) = keel_cli(&["bem", dir.path().join("gone.nc").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("gone.nc:") && !err.contains("gone.nc.1"),
        "{err}"
    );
    // A scene names the file of the set that cannot be read (the .3 was blamed on the .1).
    let dir3 = copy_set("dir3", &|_, t| t);
    std::fs::remove_file(dir.path().join("dir3.3")).unwrap();
    std::fs::create_dir(dir.path().join("dir3.3")).unwrap();
    let set = format!(
        "vessels.0.hydrodynamics.database={:?}",
        dir3.to_str().unwrap()
    );
    let scene = repo("scenes/bem_box_irregular_seas.json");
    let out = dir.path().join("run_dir3");
    let (code, err) = keel_cli(&[
        "run",
        scene.to_str().unwrap(),
        "--set",
        &set,
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "1",
        "--quiet",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("dir3.3: not a regular file"), "{err}");
    // A scene's WAMIT-only fields beside a NetCDF database are said to be ignored (the
    // command line refuses the flags; a scene that sets them harmlessly still runs).
    let (code, err) = keel_cli(&[
        "run",
        repo("scenes/bem_box_free_decay.json").to_str().unwrap(),
        "--set",
        "vessels.0.hydrodynamics.ulen_m=2",
        "--out",
        dir.path().join("run_ulen").to_str().unwrap(),
        "--duration",
        "0.5",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("hydrodynamics.ulen_m is for a WAMIT set and is ignored"),
        "{err}"
    );
    // A .1 cut inside its last number (no final line end) still reads, and says so.
    let cut1 = copy_set("cut1", &|ext, t| {
        if ext == "1" {
            t.trim_end()[..t.trim_end().len() - 4].to_string()
        } else {
            t
        }
    });
    let (code, err) = keel_cli(&["bem", cut1.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("cut1.1") && err.contains("does not end with a line end"),
        "{err}"
    );
    for (path, want) in &refused {
        let (code, err) = keel_cli(&["bem", path.to_str().unwrap()]);
        // The file named: the .nc, or the WAMIT set's file at fault (its stem).
        let name = path.file_stem().unwrap().to_str().unwrap();
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(name) && err.contains(want), "{name}: {err}");
    }
    // What the file does not say is said: about the origin, in deep water.
    let bare = patched(
        &patched(&nc3, b"rotation_center", b"rotation_centeX"),
        b"water_depth",
        b"water_deptX",
    );
    let bare = write("bare.nc", &bare);
    let db = bem::load(&bare).unwrap();
    assert_eq!((db.reference_point, db.depth), (Vector3::zeros(), None));
    let (code, err) = keel_cli(&["bem", bare.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for want in [
        "warning: ",
        "no rotation_center",
        "no water_depth",
        "bare.nc",
    ] {
        assert!(err.contains(want), "expected {want:?} in {err}");
    }
    // The shipped files are complete and say both.
    for f in ["box_case_A.nc", "box_case_A_nc3.nc"] {
        assert!(bem::load(&src.join(f)).unwrap().warnings.is_empty(), "{f}");
    }
}

#[test]
fn a_second_infinite_frequency_and_a_scene_with_a_damaged_database_are_named() {
    // Found by hostile testing: an ω = ∞ row in mid-grid replaced A(∞) and one frequency went
    // missing without a word; a scene's damaged database was named without the scene's field.
    let dir = tempfile::tempdir().unwrap();
    let src = repo("specs/bem");
    let nc3 = std::fs::read(src.join("box_case_A_nc3.nc")).unwrap();
    let omega = netcdf_reader::NcFile::from_bytes(&nc3)
        .unwrap()
        .variable("omega")
        .unwrap()
        .data_offset as usize;
    let mut two = nc3.clone();
    let at = omega + 8 * 5;
    two[at..at + 8].copy_from_slice(&f64::INFINITY.to_be_bytes());
    // (The file's own ω = ∞ row, its last of 42, is then the second.)
    let p = dir.path().join("two_inf.nc");
    std::fs::write(&p, &two).unwrap();
    let (code, err) = keel_cli(&["bem", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("omega[41]") && err.contains("a second ω = ∞ row"),
        "{err}"
    );
    // A scene naming a truncated copy: the scene's field and the database's reason.
    let cut = dir.path().join("cut.nc");
    std::fs::write(&cut, &nc3[..nc3.len() - 10]).unwrap();
    let (code, err) = keel_cli(&[
        "run",
        repo("scenes/bem_box_free_decay.json").to_str().unwrap(),
        "--set",
        &format!("vessels.0.hydrodynamics.database={}", cut.display()),
        "--out",
        dir.path().join("out").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("vessels[0].hydrodynamics.database") && err.contains("truncated"),
        "{err}"
    );
}
