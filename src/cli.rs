//! The `keel` command line: argument definitions and the commands, on top of the library.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};

use crate::error::{Error, Result};
use crate::hydrostatics::{equilibrium, floating_condition, gz_curve};
use crate::loading::LoadingCondition;
use crate::motion::jensen::{JensenParams, JensenShip, Response, WaveInput, jensen};
use crate::report::{self, GzReport, HydroReport};
use crate::scaling::{ScaleFactors, scale_spec};
use crate::ship::Ship;
use crate::spec::{self, validate::validate};
use crate::units::RHO_SEA;
use crate::weights::{self, WeightSummary};

/// keel: Vessel.js ship specs → hydrostatics, stability, closed-form motions and simulations.
#[derive(Debug, Parser)]
#[command(name = "keel", version, about)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Floating condition and hydrostatics of a ship (or hydrostatics at an even-keel draft).
    Hydro(HydroArgs),
    /// GZ curve at constant displacement with free trim: CSV, PNG and a summary.
    Gz(GzArgs),
    /// Jensen closed-form responses in a regular wave, or response curves (--sweep).
    ///
    /// Range of the roll model: its excitation comes from an Ikeda-type roll damping fit
    /// through the Haskind relation and decays like exp(b ω^−1.3), so as published it vanishes
    /// in long waves (a 22.5 × 10 m box: roll over wave slope 0.22 at 20 s where a BEM solver
    /// gives 1.01). It holds for encounter frequencies above about 0.5 rad/s (wave periods
    /// below about 13 s and 3 natural roll periods); keel holds the excitation at its
    /// hydrostatic long-wave limit outside that range (--published-roll turns this off).
    #[command(verbatim_doc_comment)]
    Rao(RaoArgs),
    /// Runs a scene headless: time series, summary and plots.
    Run(RunArgs),
    /// Shows a scene in 3D (kiss3d), or renders it to PNG (needs the `viewer` feature).
    View(ViewArgs),
}

/// `keel view`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ViewArgs {
    /// The scene file (JSON).
    pub scene: PathBuf,
    /// Render one frame offscreen to this PNG and exit.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Simulated time of the screenshot, s.
    #[arg(long, default_value_t = 0.0)]
    pub at: f64,
    /// Write one PNG per frame into this folder and exit.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Duration of --record (default 10 s); in a window, close it after this much simulated time
    /// and report the frame rate.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Frames per simulated second of --record.
    #[arg(long, default_value_t = 10.0)]
    pub fps: f64,
    /// A folder with the STL files the specs name (repeatable).
    #[arg(long = "stl-dir")]
    pub stl_dir: Vec<PathBuf>,
    /// Width of the window or picture, pixels.
    #[arg(long, default_value_t = 1024)]
    pub width: u32,
    /// Height of the window or picture, pixels.
    #[arg(long, default_value_t = 640)]
    pub height: u32,
    /// Override a scene value, PATH=VALUE (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

/// `keel run`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RunArgs {
    /// The scene file (JSON).
    pub scene: PathBuf,
    /// Output directory (default `results/<scene name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Duration, s (overrides simulation.duration_s).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Override a scene value, PATH=VALUE (repeatable), e.g. waves.period_s=9.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Lift the work limits (time steps, samples, wave components) on purpose.
    #[arg(long)]
    pub allow_large: bool,
}

/// `keel rao`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RaoArgs {
    /// Ship selection.
    #[command(flatten)]
    pub ship: ShipArgs,
    /// Wave period, s.
    #[arg(long)]
    pub period: Option<f64>,
    /// Wave heading relative to the ship, degrees in [0, 360): 180 = head seas, 90 = waves
    /// travelling towards port.
    #[arg(long, default_value_t = 180.0)]
    pub heading: f64,
    /// Ship speed, knots.
    #[arg(long, default_value_t = 0.0)]
    pub speed_kn: f64,
    /// Wave amplitude, m.
    #[arg(long, default_value_t = 1.0)]
    pub amplitude: f64,
    /// x (ship frame, m) of the point whose vertical motion is reported (default: the CG).
    #[arg(long)]
    pub at_x: Option<f64>,
    /// Even-keel draft, m, replacing the loading condition (with --kg).
    #[arg(long, allow_hyphen_values = true, requires = "kg")]
    pub draft: Option<f64>,
    /// KG, m, with --draft.
    #[arg(long, allow_hyphen_values = true, requires = "draft")]
    pub kg: Option<f64>,
    /// Extra roll damping, percent of critical.
    #[arg(long, default_value_t = 20.0)]
    pub roll_damping_pct: f64,
    /// Jensen's roll exactly as published (and as Vessel.js): k_xx = 0.4 BWL whatever the
    /// inertia, and a roll excitation that vanishes in long waves. By default keel uses the
    /// ship's own roll radius of gyration (the weight model's dry k_xx, or --kxx, or the spec's
    /// kxx) and holds the excitation at its hydrostatic long-wave limit.
    #[arg(long)]
    pub published_roll: bool,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Response curves over period and heading, written to --out.
    #[arg(long)]
    pub sweep: bool,
    /// Output directory of --sweep.
    #[arg(long, default_value = "results/rao")]
    pub out: PathBuf,
    /// Headings of the sweep, degrees.
    #[arg(long, value_delimiter = ',', default_value = "0,45,90,135,180")]
    pub headings: Vec<f64>,
    /// Shortest, longest period and step of the sweep, s.
    #[arg(long, value_delimiter = ',', default_value = "3,25,0.25")]
    pub periods: Vec<f64>,
}

/// Options that select and modify the ship.
#[derive(Debug, Args)]
pub struct ShipArgs {
    /// The Vessel.js ship specification (JSON).
    pub spec: PathBuf,
    /// Fullness of a derived object or of a group, NAME=FRACTION (repeatable; ids win over groups).
    #[arg(long = "fill", value_name = "NAME=FRACTION")]
    pub fill: Vec<String>,
    /// Scale factor on length (x).
    #[arg(long, default_value_t = 1.0)]
    pub scale_length: f64,
    /// Scale factor on beam (y).
    #[arg(long, default_value_t = 1.0)]
    pub scale_beam: f64,
    /// Scale factor on draft and depth (z).
    #[arg(long, default_value_t = 1.0)]
    pub scale_draft: f64,
    /// Water density, kg/m³.
    #[arg(long, default_value_t = RHO_SEA)]
    pub water_density: f64,
    /// Mesh refinement (sub-cells per offsets cell edge) for the floating condition and GZ.
    #[arg(long, default_value_t = crate::ship::DEFAULT_MESH_REFINEMENT)]
    pub refinement: usize,
    /// Roll radius of gyration about G, m (with --kyy and --kzz: the inertia is m k²; else
    /// the spec's `calculationParameters.kxx/kyy/kzz`, else the sum over the weight items).
    #[arg(long)]
    pub kxx: Option<f64>,
    /// Pitch radius of gyration about G, m.
    #[arg(long)]
    pub kyy: Option<f64>,
    /// Yaw radius of gyration about G, m.
    #[arg(long)]
    pub kzz: Option<f64>,
}

/// `keel hydro`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct HydroArgs {
    /// Ship selection.
    #[command(flatten)]
    pub ship: ShipArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Hydrostatics at this even-keel draft (m above the baseline) instead of the floating
    /// condition of the loading.
    #[arg(long, allow_hyphen_values = true)]
    pub draft: Option<f64>,
    /// Also print the weight components (mass and CG of hull, decks, bulkheads and objects).
    #[arg(long)]
    pub weights: bool,
    /// With --draft: heel, degrees (starboard down positive): hydrostatics of the hull mesh at
    /// that pose, the waterplane passing through the draft at amidships on the centreline.
    #[arg(long, allow_hyphen_values = true, requires = "draft")]
    pub heel_deg: Option<f64>,
    /// With --draft: trim angle, degrees (bow down positive), as --heel-deg.
    #[arg(long, allow_hyphen_values = true, requires = "draft")]
    pub trim_deg: Option<f64>,
    /// With --draft: a KG (m) so that GMt and GMl are given.
    #[arg(long, allow_hyphen_values = true)]
    pub kg: Option<f64>,
}

/// `keel gz`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct GzArgs {
    /// Ship selection.
    #[command(flatten)]
    pub ship: ShipArgs,
    /// Output directory for gz.csv, gz.png and gz_summary.json.
    #[arg(long, default_value = "results/gz")]
    pub out: PathBuf,
    /// Largest heel, degrees.
    #[arg(long, default_value_t = 90.0)]
    pub max_heel_deg: f64,
    /// Heel step, degrees.
    #[arg(long, default_value_t = 1.0)]
    pub step_deg: f64,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// A loaded ship with its loading condition and weights.
pub struct Loaded {
    /// The ship.
    pub ship: Ship,
    /// The loading condition.
    pub loading: LoadingCondition,
    /// Its weights.
    pub weights: WeightSummary,
    /// Roll radius of gyration given explicitly (spec `kxx` or `--kxx`), m.
    pub explicit_kxx: Option<f64>,
}

/// Loads, scales, validates and loads a ship as the options say.
pub fn load(args: &ShipArgs) -> Result<Loaded> {
    let file = args.spec.display().to_string();
    let parsed = spec::load(&args.spec)?;
    let factors = ScaleFactors {
        length: args.scale_length,
        beam: args.scale_beam,
        draft: args.scale_draft,
    }
    .checked()?;
    if !(args.water_density.is_finite() && (1.0..=1e5).contains(&args.water_density)) {
        return Err(Error::input(
            "--water-density",
            format!(
                "expected a density from 1 to 1e5 kg/m³, found {}",
                args.water_density
            ),
        ));
    }
    if args.refinement == 0 || args.refinement > 32 {
        return Err(Error::input(
            "--refinement",
            "expected an integer from 1 to 32",
        ));
    }
    let scaled = if factors == ScaleFactors::ONE {
        parsed
    } else {
        scale_spec(&parsed, factors)
    };
    let name = stem(&args.spec);
    let mut ship = validate(&scaled, &file, &name)?;
    if args.refinement != crate::ship::DEFAULT_MESH_REFINEMENT {
        ship = ship.with_mesh_refinement(args.refinement);
    }
    let mut loading = LoadingCondition::design(&ship);
    loading.apply_fills(&ship, &args.fill)?;
    let mut weights = weights::weigh(&ship, &loading);
    let mut explicit_kxx = ship.design.gyration_radii.map(|k| k[0]);
    match (args.kxx, args.kyy, args.kzz) {
        (None, None, None) => {}
        (Some(a), Some(b), Some(c)) => {
            explicit_kxx = Some(a);
            for (v, name) in [(a, "--kxx"), (b, "--kyy"), (c, "--kzz")] {
                finite_in(
                    name,
                    v,
                    v > 0.0 && v <= 1e3,
                    "a radius of gyration from 0 to 1000 m",
                )?;
            }
            weights.set_gyration_radii([a, b, c]);
        }
        _ => {
            return Err(Error::input(
                "--kxx",
                "give all three radii of gyration --kxx, --kyy and --kzz (m) or none",
            ));
        }
    }
    Ok(Loaded {
        ship,
        loading,
        weights,
        explicit_kxx,
    })
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "ship".into())
}

/// Runs `keel hydro` and returns what to print.
pub fn hydro(args: &HydroArgs) -> Result<String> {
    let l = load(&args.ship)?;
    let rho = args.ship.water_density;
    let ship = &l.ship;
    let report = if let Some(t) = args.draft {
        let g = ship.grid();
        if !(t.is_finite() && t >= g.z_bottom() + 1e-3 && t <= g.z_top()) {
            return Err(Error::input(
                format!("{}: --draft", args.ship.spec.display()),
                format!(
                    "expected a draft within the hull, at least 1 mm above its bottom ({} m) and at most the top of its offsets ({} m), found {t}",
                    g.z_bottom(),
                    g.z_top()
                ),
            ));
        }
        let h = ship.offsets.at_draft(t);
        let (x_ap, x_fp) = equilibrium::perpendiculars(ship);
        let mut r = HydroReport::at_draft(&ship.name, &h, rho, x_ap, x_fp, &ship.warnings);
        if args.heel_deg.is_some() || args.trim_deg.is_some() {
            let heel = finite_in("--heel-deg", args.heel_deg.unwrap_or(0.0), true, "degrees")?;
            let trim = finite_in("--trim-deg", args.trim_deg.unwrap_or(0.0), true, "degrees")?;
            if heel.abs() > 180.0 || trim.abs() >= 90.0 {
                return Err(Error::input(
                    "--heel-deg/--trim-deg",
                    "expected |heel| ≤ 180° and |trim| < 90°",
                ));
            }
            let x_mid = 0.5 * (x_ap + x_fp);
            let n = crate::hydrostatics::Waterplane::from_angles(
                heel.to_radians(),
                trim.to_radians(),
                0.0,
            )
            .normal;
            let plane = crate::hydrostatics::Waterplane {
                normal: n,
                offset: n.dot(&nalgebra::Vector3::new(x_mid, 0.0, t)),
            };
            let s = crate::hydrostatics::submerged(ship.mesh(), &plane);
            r.mode = "pose".into();
            r.heel_deg = heel;
            r.trim_deg = trim;
            r.draft_ap_m = plane.z_at(x_ap, 0.0);
            r.draft_fp_m = plane.z_at(x_fp, 0.0);
            r.trim_m = r.draft_ap_m - r.draft_fp_m;
            r.volume_m3 = s.volume;
            r.displacement_kg = rho * s.volume;
            r.kb_m = s.centroid.z;
            r.lcb_m = s.centroid.x;
            r.tcb_m = s.centroid.y;
            r.awp_m2 = s.awp;
            r.lcf_m = s.flotation.x;
            r.i_t_m4 = s.i_t;
            r.i_l_m4 = s.i_l;
            r.bmt_m = if s.volume > 0.0 {
                s.i_t / s.volume
            } else {
                0.0
            };
            r.bml_m = if s.volume > 0.0 {
                s.i_l / s.volume
            } else {
                0.0
            };
            r.wetted_area_m2 = s.wetted_area;
        }
        if let Some(kg) = args.kg {
            if !kg.is_finite() {
                return Err(Error::input("--kg", "expected a finite height in m"));
            }
            r.kg_m = Some(kg);
            r.gmt_m = Some(h.kb + h.bmt - kg);
            r.gml_m = Some(h.kb + h.bml - kg);
        }
        r
    } else {
        if args.kg.is_some() {
            return Err(Error::input("--kg", "only valid together with --draft"));
        }
        let fc = floating_condition(ship, &l.weights, rho)?;
        HydroReport::floating(&ship.name, &fc, &l.weights, rho, &ship.warnings)
    };
    let mut out = if args.json {
        serde_json::to_string_pretty(&report).expect("a report serialises")
    } else {
        report.table()
    };
    if args.weights && !args.json {
        out.push_str(&report::weights_table(&l.weights));
    }
    Ok(out)
}

/// Runs `keel gz` and returns what to print.
pub fn gz(args: &GzArgs) -> Result<String> {
    if !(args.max_heel_deg > 0.0 && args.max_heel_deg <= 180.0) {
        return Err(Error::input(
            "--max-heel-deg",
            "expected a value in (0, 180]",
        ));
    }
    // At most 18,000 points (0.01° steps to 180°): every input-driven loop has a bound.
    if !(args.step_deg >= 0.01 && args.step_deg <= args.max_heel_deg) {
        return Err(Error::input(
            "--step-deg",
            format!(
                "expected a step from 0.01° to --max-heel-deg ({}°), found {}",
                args.max_heel_deg, args.step_deg
            ),
        ));
    }
    let l = load(&args.ship)?;
    let mut dir = report::output::OutputDir::create(&args.out)?;
    let rho = args.ship.water_density;
    let fc = floating_condition(&l.ship, &l.weights, rho)?;
    let n = (args.max_heel_deg / args.step_deg).round().max(1.0) as usize;
    let curve = gz_curve(
        l.ship.mesh(),
        &l.weights.cg,
        fc.submerged.volume,
        args.max_heel_deg.to_radians(),
        n,
    )?;
    let rep = GzReport::new(&l.ship.name, &curve, fc.gmt, rho * fc.submerged.volume);
    report::write_gz(&mut dir, &rep, &curve)?;
    dir.commit("gz", "ok")?;
    let mut out = if args.json {
        serde_json::to_string_pretty(&rep).expect("a report serialises")
    } else {
        format!(
            "{}: GZ max {:.4} m at {:.1}°, vanishing at {}, area to 30° {:.4} m·rad, to 40° {:.4} m·rad (heel to {})\nwrote {}",
            rep.ship,
            rep.gz_max_m,
            rep.angle_gz_max_deg,
            rep.angle_vanishing_deg
                .map_or("beyond the last angle".to_string(), |a| format!("{a:.1}°")),
            rep.area_30_m_rad,
            rep.area_40_m_rad,
            rep.heel_side,
            args.out.display()
        )
    };
    for w in &l.ship.warnings {
        out.push_str(&format!("\nwarning: {w}"));
    }
    Ok(out)
}

/// Runs a parsed command line.
pub fn run(cli: &Cli) -> Result<String> {
    match &cli.command {
        Command::Hydro(a) => hydro(a),
        Command::Gz(a) => gz(a),
        Command::Rao(a) => rao(a),
        Command::Run(a) => run_scene(a),
        Command::View(a) => view(a),
    }
}

fn finite_in(what: &str, v: f64, ok: bool, expect: &str) -> Result<f64> {
    if v.is_finite() && ok {
        Ok(v)
    } else {
        Err(Error::input(what, format!("expected {expect}, found {v}")))
    }
}

/// The Jensen inputs of a ship: its floating condition, or an even-keel draft with a KG.
pub fn jensen_ship(
    l: &Loaded,
    draft: Option<f64>,
    kg: Option<f64>,
    rho: f64,
) -> Result<(JensenShip, f64)> {
    let ship = &l.ship;
    let delta = ship.dims.prismatic_length_ratio;
    if let (Some(t), Some(kg)) = (draft, kg) {
        let g = ship.grid();
        finite_in(
            "--draft",
            t,
            t >= g.z_bottom() + 1e-3 && t <= g.z_top(),
            "a draft within the hull, at least 1 mm above its bottom",
        )?;
        let depth = ship.dims.depth;
        finite_in(
            "--kg",
            kg,
            kg >= -depth && kg <= 10.0 * depth + 100.0,
            "a KG from one depth below the base to 10 depths + 100 m above it",
        )?;
        let h = ship.offsets.at_draft(t);
        return Ok((
            JensenShip {
                lwl: h.lwl,
                bwl: h.bwl,
                draft: t,
                cb: h.cb,
                cwp: h.cwp,
                gmt: h.kb + h.bmt - kg,
                x_g: h.lcb,
                delta,
                kxx: l.explicit_kxx,
            },
            rho * h.volume,
        ));
    }
    let fc = floating_condition(ship, &l.weights, rho)?;
    let h = &fc.even_keel;
    Ok((
        JensenShip {
            lwl: h.lwl,
            bwl: h.bwl,
            draft: fc.draft_mean,
            cb: h.cb,
            cwp: h.cwp,
            gmt: fc.gmt,
            x_g: fc.cog.x,
            delta,
            kxx: (l.weights.mass > 0.0 && l.weights.inertia[(0, 0)] > 0.0)
                .then(|| l.weights.gyration_radii()[0]),
        },
        fc.mass,
    ))
}

/// The `keel rao --json` contract.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RaoReport {
    /// Ship name.
    pub ship: String,
    /// Wave period, s.
    pub period_s: f64,
    /// Relative heading, degrees.
    pub heading_deg: f64,
    /// Speed, knots.
    pub speed_kn: f64,
    /// Wave amplitude, m.
    pub amplitude_m: f64,
    /// Point of the vertical motion, m.
    pub at_x_m: f64,
    /// Encounter frequency, rad/s.
    pub encounter_freq_rad_s: f64,
    /// Wave number, rad/m.
    pub wave_number_rad_m: f64,
    /// Heave amplitude, m.
    pub heave_amp_m: f64,
    /// Heave phase relative to the wave at the CG, rad.
    pub heave_phase_rad: f64,
    /// Pitch amplitude (bow down), rad.
    pub pitch_amp_rad: f64,
    /// Pitch phase, rad.
    pub pitch_phase_rad: f64,
    /// Roll amplitude (port up), rad.
    pub roll_amp_rad: f64,
    /// Roll phase, rad.
    pub roll_phase_rad: f64,
    /// Vertical motion amplitude at at_x, m.
    pub vertical_amp_m: f64,
    /// Vertical acceleration amplitude at at_x, m/s².
    pub vertical_acc_m_s2: f64,
    /// Wave bending moment amplitude, N·m.
    pub bending_moment_nm: f64,
    /// Natural roll period of the model, s.
    pub roll_period_s: f64,
    /// Inputs taken from the ship: LWL, BWL, draft, Cb, Cwp, GMt, x_G.
    pub ship_inputs: std::collections::BTreeMap<String, f64>,
    /// Fallbacks used.
    pub notes: Vec<String>,
}

/// The wave and point of one `keel rao` evaluation.
struct RaoCase {
    period: f64,
    heading: f64,
    speed_kn: f64,
    amp: f64,
    at_x: f64,
}

fn rao_report(name: &str, js: &JensenShip, r: &Response, c: &RaoCase) -> RaoReport {
    let RaoCase {
        period,
        heading,
        speed_kn,
        amp,
        at_x,
    } = *c;
    let v = r.vertical(at_x, js.x_g);
    let we = r.omega_e.abs();
    let inputs = [
        ("lwl_m", js.lwl),
        ("bwl_m", js.bwl),
        ("draft_m", js.draft),
        ("cb", js.cb),
        ("cwp", js.cwp),
        ("gmt_m", js.gmt),
        ("x_g_m", js.x_g),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), *v))
    .collect();
    RaoReport {
        ship: name.to_string(),
        period_s: period,
        heading_deg: heading,
        speed_kn,
        amplitude_m: amp,
        at_x_m: at_x,
        encounter_freq_rad_s: r.omega_e,
        wave_number_rad_m: r.k,
        heave_amp_m: r.heave_amp(),
        heave_phase_rad: r.heave.arg(),
        pitch_amp_rad: r.pitch_amp(),
        pitch_phase_rad: r.pitch.arg(),
        roll_amp_rad: r.roll_amp(),
        roll_phase_rad: r.roll.arg(),
        vertical_amp_m: v.norm(),
        vertical_acc_m_s2: we * we * v.norm(),
        bending_moment_nm: r.bending_moment,
        roll_period_s: r.roll_period,
        ship_inputs: inputs,
        notes: r.notes.clone(),
    }
}

/// Runs `keel rao`.
pub fn rao(args: &RaoArgs) -> Result<String> {
    let heading = finite_in(
        "--heading",
        args.heading,
        (0.0..360.0).contains(&args.heading),
        "degrees in [0, 360)",
    )?;
    // Ranges where the closed forms give finite numbers (and ships exist): 0–60 kn, wave
    // periods 0.5–1000 s, amplitudes up to 100 m.
    let speed_kn = finite_in(
        "--speed-kn",
        args.speed_kn,
        (0.0..=60.0).contains(&args.speed_kn),
        "a speed from 0 to 60 kn",
    )?;
    let amp = finite_in(
        "--amplitude",
        args.amplitude,
        (0.0..=100.0).contains(&args.amplitude),
        "an amplitude from 0 to 100 m",
    )?;
    let damping = finite_in(
        "--roll-damping-pct",
        args.roll_damping_pct,
        (0.0..=1000.0).contains(&args.roll_damping_pct),
        "a percentage from 0 to 1000",
    )?;
    if let Some(x) = args.at_x {
        finite_in(
            "--at-x",
            x,
            x.abs() <= 1e4,
            "an x within ±10 km (ship frame, m)",
        )?;
    }
    let period = match (args.period, args.sweep) {
        (Some(p), _) => Some(finite_in(
            "--period",
            p,
            (0.5..=1000.0).contains(&p),
            "a period from 0.5 to 1000 s",
        )?),
        (None, true) => None,
        (None, false) => return Err(Error::input("--period", "required (or use --sweep)")),
    };
    let l = load(&args.ship)?;
    let rho = args.ship.water_density;
    let (mut js, _) = jensen_ship(&l, args.draft, args.kg, rho)?;
    if args.published_roll {
        js.kxx = None;
    }
    let params = JensenParams {
        roll_damping_pct: damping,
        rho,
        g: crate::units::G,
        long_wave_roll_limit: !args.published_roll,
    };
    let at_x = args.at_x.unwrap_or(js.x_g);
    let one = |period: f64, heading: f64| -> Result<RaoReport> {
        let w = WaveInput {
            omega: 2.0 * std::f64::consts::PI / period,
            amplitude: amp,
            heading: heading.to_radians(),
            speed: speed_kn * crate::units::KNOT,
        };
        let r = jensen(&js, &w, &params)?;
        let case = RaoCase {
            period,
            heading,
            speed_kn,
            amp,
            at_x,
        };
        Ok(rao_report(&l.ship.name, &js, &r, &case))
    };
    if !args.sweep {
        let rep = one(period.expect("checked above"), heading)?;
        return Ok(if args.json {
            serde_json::to_string_pretty(&rep).expect("a report serialises")
        } else {
            format!(
                "{}: T = {} s, heading {}°, {} kn, amplitude {} m\n  encounter frequency {:.4} rad/s, k {:.5} rad/m\n  heave {:.4} m, pitch {:.5} rad ({:.3}°), roll {:.5} rad ({:.3}°)\n  vertical motion at x = {:.2} m: {:.4} m, acceleration {:.4} m/s²\n  wave bending moment {:.4} MN·m\n{}",
                rep.ship,
                rep.period_s,
                rep.heading_deg,
                rep.speed_kn,
                rep.amplitude_m,
                rep.encounter_freq_rad_s,
                rep.wave_number_rad_m,
                rep.heave_amp_m,
                rep.pitch_amp_rad,
                rep.pitch_amp_rad.to_degrees(),
                rep.roll_amp_rad,
                rep.roll_amp_rad.to_degrees(),
                rep.at_x_m,
                rep.vertical_amp_m,
                rep.vertical_acc_m_s2,
                rep.bending_moment_nm / 1e6,
                rep.notes
                    .iter()
                    .map(|n| format!("  note: {n}\n"))
                    .collect::<String>()
            )
        });
    }
    let [p0, p1, dp] = args.periods[..] else {
        return Err(Error::input(
            "--periods",
            "expected three numbers: shortest,longest,step",
        ));
    };
    if !(p0 >= 0.5 && p1 > p0 && p1 <= 1000.0 && dp > 0.0 && (p1 - p0) / dp < 1e5) {
        return Err(Error::input(
            "--periods",
            "expected 0.5 ≤ shortest < longest ≤ 1000 s and a positive step (at most 1e5 periods)",
        ));
    }
    if args.headings.len() > 360 || args.headings.len() * (n_periods(p0, p1, dp)) > 100_000 {
        return Err(Error::input(
            "--headings",
            format!(
                "{} headings × {} periods is more than 360 headings or 100,000 responses",
                args.headings.len(),
                n_periods(p0, p1, dp)
            ),
        ));
    }
    for h in &args.headings {
        finite_in(
            "--headings",
            *h,
            (0.0..360.0).contains(h),
            "degrees in [0, 360)",
        )?;
    }
    let n = ((p1 - p0) / dp).round() as usize;
    let periods: Vec<f64> = (0..=n).map(|i| p0 + i as f64 * dp).collect();
    let mut rows = Vec::new();
    let mut curves: Vec<[Vec<(f64, f64)>; 3]> = Vec::new();
    for &h in &args.headings {
        let mut c: [Vec<(f64, f64)>; 3] = Default::default();
        for &p in &periods {
            let r = one(p, h)?;
            rows.push(vec![
                p,
                h,
                2.0 * std::f64::consts::PI / p,
                r.encounter_freq_rad_s,
                r.heave_amp_m,
                r.pitch_amp_rad,
                r.roll_amp_rad,
                r.vertical_amp_m,
                r.bending_moment_nm,
            ]);
            c[0].push((p, r.heave_amp_m / amp.max(1e-12)));
            c[1].push((p, r.pitch_amp_rad.to_degrees() / amp.max(1e-12)));
            c[2].push((p, r.roll_amp_rad.to_degrees() / amp.max(1e-12)));
        }
        curves.push(c);
    }
    let mut dir = report::output::OutputDir::create(&args.out)?;
    report::write_csv(
        &dir.file("rao.csv")?,
        &[
            "period_s",
            "heading_deg",
            "omega_rad_s",
            "encounter_freq_rad_s",
            "heave_amp_m",
            "pitch_amp_rad",
            "roll_amp_rad",
            "vertical_amp_m",
            "bending_moment_nm",
        ],
        &rows,
    )?;
    let labels: Vec<String> = args.headings.iter().map(|h| format!("{h}°")).collect();
    for (j, (file, what)) in [
        ("heave.png", "heave [m/m]"),
        ("pitch.png", "pitch [deg/m]"),
        ("roll.png", "roll [deg/m]"),
    ]
    .iter()
    .enumerate()
    {
        let series: Vec<(&str, Vec<(f64, f64)>)> = labels
            .iter()
            .zip(&curves)
            .map(|(lab, c)| (lab.as_str(), c[j].clone()))
            .collect();
        report::plot::line_plot(
            &dir.file(file)?,
            &format!(
                "{}: {} at {} kn (Jensen et al. 2004)",
                l.ship.name, what, speed_kn
            ),
            "wave period [s]",
            what,
            &series,
        )?;
    }
    dir.commit("rao --sweep", "ok")?;
    Ok(format!(
        "{}: {} periods × {} headings written to {}",
        l.ship.name,
        periods.len(),
        args.headings.len(),
        args.out.display()
    ))
}

/// Number of periods in a sweep from p0 to p1 by dp.
fn n_periods(p0: f64, p1: f64, dp: f64) -> usize {
    ((p1 - p0) / dp).round() as usize + 1
}

/// The flag a signal handler sets to stop a run cleanly (the binary installs the handler for
/// Ctrl-C and SIGTERM; a run in the library checks the flag every step).
pub fn interrupt_flag() -> &'static std::sync::atomic::AtomicBool {
    static FLAG: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    &FLAG
}

/// Runs `keel run`.
pub fn run_scene(args: &RunArgs) -> Result<String> {
    let mut sets = args.set.clone();
    if let Some(d) = args.duration {
        finite_in("--duration", d, d > 0.0, "a positive duration in s")?;
        sets.push(format!("simulation.duration_s={d}"));
    }
    if args.allow_large {
        sets.push("simulation.allow_large=true".into());
    }
    let scene = crate::scene::load(&args.scene, &sets)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| crate::runner::default_out(&scene));
    // The output folder is checked and staged before any work.
    let mut dir = report::output::OutputDir::create(&out)?;
    let mut world = crate::runner::build_world(&scene)?;
    let sim = scene.spec.simulation;
    let start = std::time::Instant::now();
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(1000),
        indicatif::ProgressDrawTarget::hidden(),
    );
    let mut shown = false;
    let header = crate::runner::header(&world);
    let mut csv = crate::runner::TimeseriesWriter::create(&dir.file("timeseries.csv")?, &header)?;
    // The record goes to disk and into bounded online statistics, nothing else.
    let mut stats = crate::runner::record_stats(&world, header.clone(), sim.duration_s);
    let (rows, err) = crate::runner::simulate_streaming(
        &mut world,
        sim.duration_s,
        scene.spec.output.sample_dt_s,
        |f| {
            if !args.quiet && !shown && start.elapsed().as_secs_f64() > 1.0 {
                bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
                shown = true;
            }
            bar.set_position((f * 1000.0) as u64);
        },
        |row| {
            csv.write(row)?;
            stats.push(row);
            Ok(())
        },
        Some(crate::cli::interrupt_flag()),
    );
    bar.finish_and_clear();
    csv.flush()?;
    // An output failure while streaming ends the run with that error and no record.
    if let Some(e @ Error::Output { .. }) = err {
        return Err(e);
    }
    let status = match &err {
        None => "ok".to_string(),
        Some(Error::Interrupted(t)) => format!("interrupted at t = {t:.3} s"),
        Some(e) => format!("error: {e}"),
    };
    let summary =
        crate::runner::write_summary_and_plots(&mut dir, &scene, &world, &stats, &status)?;
    dir.commit("run", &status)?;
    match err {
        None => {}
        Some(Error::Interrupted(t)) => {
            return Err(Error::Interrupted(t));
        }
        Some(e) => {
            return Err(Error::Simulation(format!(
                "{e} (the record up to then is in {})",
                out.display()
            )));
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let mut text = format!(
        "{}: {:.1} s simulated in {:.2} s ({:.0}× real time), {} samples written to {}",
        scene.spec.name,
        summary.duration_s,
        wall,
        summary.duration_s / wall.max(1e-9),
        rows,
        out.display()
    );
    for (id, v) in &summary.vessels {
        for (mode, m) in &v.modes {
            let unit = if mode == "heave" { " m" } else { "°" };
            let what = match (m.amplitude, m.phase_deg) {
                (Some(a), Some(p)) => format!("steady amplitude {a:.4}{unit}, phase {p:.1}°"),
                (Some(a), None) => format!("significant amplitude {a:.4}{unit}"),
                _ => format!(
                    "period {}, damping ratio {}",
                    m.period_s.map_or("-".into(), |p| format!("{p:.3} s")),
                    m.damping_ratio.map_or("-".into(), |z| format!("{z:.4}"))
                ),
            };
            let model = m
                .model_period_s
                .map_or("none".into(), |p| format!("{p:.3} s"));
            text.push_str(&format!("\n  {id} {mode}: {what} (model period {model})"));
        }
    }
    for w in &world.warnings {
        text.push_str(&format!("\nwarning: {w}"));
    }
    Ok(text)
}

/// Runs `keel view`.
pub fn view(args: &ViewArgs) -> Result<String> {
    finite_in("--at", args.at, args.at >= 0.0, "a time ≥ 0 s")?;
    if let Some(d) = args.duration {
        finite_in("--duration", d, d > 0.0, "a positive duration in s")?;
    }
    finite_in(
        "--fps",
        args.fps,
        args.fps > 0.0 && args.fps <= 120.0,
        "1 to 120 frames per second",
    )?;
    if args.width < 16 || args.height < 16 || args.width > 8192 || args.height > 8192 {
        return Err(Error::input(
            "--width/--height",
            "expected 16 to 8192 pixels",
        ));
    }
    view_impl(args)
}

#[cfg(feature = "viewer")]
fn view_impl(args: &ViewArgs) -> Result<String> {
    let opts = crate::viewer::ViewOptions {
        screenshot: args.screenshot.clone(),
        at: args.at,
        record: args.record.clone(),
        duration: args.duration,
        fps: args.fps,
        stl_dirs: args.stl_dir.clone(),
        size: (args.width, args.height),
        sets: args.set.clone(),
    };
    crate::viewer::view(&args.scene, &opts)
}

#[cfg(not(feature = "viewer"))]
fn view_impl(_args: &ViewArgs) -> Result<String> {
    Err(Error::input(
        "keel view",
        "this keel was built without the viewer: cargo run --release --features viewer -- view SCENE",
    ))
}
