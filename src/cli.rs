//! The `keel` command line: argument definitions and the commands, on top of the library.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};

use crate::error::{Error, Result};
use crate::hydrostatics::{equilibrium, floating_condition, gz_curve};
use crate::loading::LoadingCondition;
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
}

/// `keel hydro`.
#[derive(Debug, Args)]
pub struct HydroArgs {
    /// Ship selection.
    #[command(flatten)]
    pub ship: ShipArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Hydrostatics at this even-keel draft (m above the baseline) instead of the floating
    /// condition of the loading.
    #[arg(long)]
    pub draft: Option<f64>,
    /// Also print the weight components (mass and CG of hull, decks, bulkheads and objects).
    #[arg(long)]
    pub weights: bool,
    /// With --draft: a KG (m) so that GMt and GMl are given.
    #[arg(long)]
    pub kg: Option<f64>,
}

/// `keel gz`.
#[derive(Debug, Args)]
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
    if !(args.water_density.is_finite() && args.water_density > 0.0) {
        return Err(Error::input(
            "--water-density",
            "expected a positive density in kg/m³",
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
    let weights = weights::weigh(&ship, &loading);
    Ok(Loaded {
        ship,
        loading,
        weights,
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
        if !(t.is_finite() && t > g.z_bottom() && t <= g.z_top()) {
            return Err(Error::input(
                format!("{}: --draft", args.ship.spec.display()),
                format!(
                    "expected a draft within the hull, above its bottom ({} m) and at most the top of its offsets ({} m), found {t}",
                    g.z_bottom(),
                    g.z_top()
                ),
            ));
        }
        let h = ship.offsets.at_draft(t);
        let (x_ap, x_fp) = equilibrium::perpendiculars(ship);
        let mut r = HydroReport::at_draft(&ship.name, &h, rho, x_ap, x_fp, &ship.warnings);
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
    if !(args.step_deg > 0.0 && args.step_deg <= args.max_heel_deg) {
        return Err(Error::input(
            "--step-deg",
            "expected a positive step no larger than --max-heel-deg",
        ));
    }
    let l = load(&args.ship)?;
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
    report::write_gz(&args.out, &rep, &curve)?;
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
    }
}
