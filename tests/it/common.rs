//! Helpers shared by the tests: paths, spec builders and checks.

use std::path::PathBuf;

use keel::ship::Ship;
use keel::spec::validate::{load_ship, ship_from_str};

/// Path of a file in the repository.
pub fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Loads a public spec by name (`PX121`, `barge`, …).
pub fn public(name: &str) -> Ship {
    load_ship(&repo(&format!("specs/vesseljs/{name}.json"))).expect("public specs load")
}

/// Names of all public specs.
pub const PUBLIC: [&str; 13] = [
    "Cruise",
    "PX121",
    "PX121_dbb",
    "PX121_sbb",
    "barge",
    "blockCase",
    "bottom-up",
    "feedBarge",
    "gunnerus",
    "mississipiBarge",
    "prismaticHull",
    "top-down",
    "trapezoidPrismHull",
];

/// A spec with the given hull and no decks, bulkheads or objects.
pub fn hull_spec(
    loa: f64,
    boa: f64,
    depth: f64,
    waterlines: &[f64],
    stations: &[f64],
    table: &str,
) -> String {
    format!(
        r#"{{"designState": {{"calculationParameters": {{"LWL_design": {loa}, "Draft_design": {t}, "Cb_design": 1, "speed": 0, "K": 0.032}}}},
        "structure": {{"hull": {{"attributes": {{"LOA": {loa}, "BOA": {boa}, "Depth": {depth}, "APP": 0}},
        "halfBreadths": {{"waterlines": {w:?}, "stations": {s:?}, "table": {table}}}}}, "decks": {{}}, "bulkheads": {{}}}},
        "baseObjects": [], "derivedObjects": []}}"#,
        t = depth / 2.0,
        w = waterlines,
        s = stations,
    )
}

/// A box hull L × B × D with waterlines [0, 0, 1] (flat bottom, vertical sides).
pub fn box_ship(l: f64, b: f64, d: f64) -> Ship {
    let text = hull_spec(
        l,
        b,
        d,
        &[0.0, 0.0, 1.0],
        &[0.0, 1.0],
        "[[0,0],[1,1],[1,1]]",
    );
    ship_from_str(&text, "<box>", "box").expect("box spec is valid")
}

/// The model of a ship at the default mesh refinement (mesh and structural weights).
pub fn model(ship: &Ship) -> keel::ship_model::ShipModel {
    keel::ship_model::ShipModel::new(ship.clone(), keel::ship::DEFAULT_MESH_REFINEMENT)
}
