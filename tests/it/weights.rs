//! Weights against the model book's checks W1–W3 and Vessel.js's recorded barge numbers.

use approx::assert_relative_eq;
use keel::loading::LoadingCondition;
use keel::weights::hull_steel;

use crate::common::public;

#[test]
fn w1_parsons_hull_weight_with_kupras_l_over_b() {
    let ship = public("barge");
    let (m, cg) = hull_steel(&ship);
    // Mass and LCG agree with Vessel.js (78 173.43 kg, 9.19159 m); KG uses L/B, 1.02806 m, where
    // Vessel.js's L/D gives 1.16306 m (model book bug 10).
    assert_relative_eq!(m, 78_173.43, max_relative = 1e-7);
    assert_relative_eq!(cg.x, 9.191_59, max_relative = 1e-6);
    assert_relative_eq!(cg.z, 1.028_06, max_relative = 1e-5);
}

#[test]
fn w2_barge_total() {
    let ship = public("barge");
    let w = crate::common::model(&ship).weigh(&LoadingCondition::design(&ship));
    assert_relative_eq!(w.mass, 199_548.43, max_relative = 1e-7);
    assert_relative_eq!(w.cg.x, 10.443_67, max_relative = 1e-6);
    // Vessel.js KG 0.70598 m, lowered by the hull's KG change weighted by its mass share.
    let want_z = 0.705_98 - (1.163_06 - 1.028_06) * 78_173.43 / 199_548.43;
    assert_relative_eq!(w.cg.z, want_z, max_relative = 1e-5);
    // Lightship and deadweight as Vessel.js records them (127 798.43 kg and 71 750 kg).
    assert_relative_eq!(w.lightship, 127_798.425_670_745, max_relative = 1e-9);
    assert_relative_eq!(w.deadweight, 71_750.0, max_relative = 1e-9);
}

#[test]
fn w3_barge_draft_and_gm() {
    let ship = public("barge");
    let w = crate::common::model(&ship).weigh(&LoadingCondition::design(&ship));
    let t = ship.offsets.draft_for_volume(w.mass / 1025.0).unwrap();
    assert_relative_eq!(t, 0.865_251, max_relative = 1e-6);
    let h = ship.offsets.at_draft(t);
    // GMt = KB + BMt − KG; Vessel.js 9.357769 with KG 0.705978.
    assert_relative_eq!(h.kb + h.bmt - 0.705_978, 9.357_769, max_relative = 1e-6);
}

#[test]
fn fill_by_group_and_id_changes_the_weight() {
    let ship = public("barge");
    let mut l = LoadingCondition::design(&ship);
    l.apply_fills(&ship, &["ballast tanks=0.5".into(), "Tank1=1".into()])
        .unwrap();
    let w = crate::common::model(&ship).weigh(&l);
    let want = 127_798.425_670_745 + 2.0 * 0.5 * 1025.0 * 35.0 + 850.0 * 145.0;
    assert_relative_eq!(w.mass, want, max_relative = 1e-9);
    assert!(l.apply_fills(&ship, &["nothing=0.5".into()]).is_err());
    assert!(l.apply_fills(&ship, &["Tank1=1.5".into()]).is_err());
}

#[test]
fn a_fill_that_can_change_nothing_is_refused() {
    // Found by hostile testing: `--fill DryBulk3=0.9` on PX121 was taken without a word, but
    // its base object has no capacity, no content density and a fixed CG: the loading did
    // not change. A tank (capacity and density) and an object whose CG moves with fullness
    // are filled as before.
    let ship = public("PX121");
    let mut l = LoadingCondition::design(&ship);
    let e = l
        .apply_fills(&ship, &["DryBulk3=0.9".into()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("--fill DryBulk3") && e.contains("would change nothing"),
        "{e}"
    );
    assert_eq!(l, LoadingCondition::design(&ship));
    let tank = ship
        .objects
        .iter()
        .find(|o| o.content_density * o.volume_capacity > 0.0)
        .unwrap();
    let before = crate::common::model(&ship).weigh(&l).mass;
    l.apply_fills(&ship, &[format!("{}=1", tank.id)]).unwrap();
    assert!(crate::common::model(&ship).weigh(&l).mass != before);
}

#[test]
fn an_objects_own_fill_wins_over_its_groups_in_either_order() {
    // Tank3 is one of the barge's two "ballast tanks" (35 m³ each, filled with 1025 kg/m³).
    let ship = public("barge");
    let mass = |fills: &[&str]| {
        let mut l = LoadingCondition::design(&ship);
        let fills: Vec<String> = fills.iter().map(|f| f.to_string()).collect();
        l.apply_fills(&ship, &fills).unwrap();
        crate::common::model(&ship).weigh(&l).mass
    };
    let id_last = mass(&["ballast tanks=0.5", "Tank3=0"]);
    let id_first = mass(&["Tank3=0", "ballast tanks=0.5"]);
    // The same loading as naming the two tanks: Tank3 empty, Tank4 half full.
    assert_eq!(id_first, id_last);
    assert_relative_eq!(
        id_first,
        mass(&["Tank4=0.5", "Tank3=0"]),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        mass(&["ballast tanks=0.5"]) - id_first,
        0.5 * 1025.0 * 35.0,
        max_relative = 1e-9
    );
    // Through the options a command or a scene loads with.
    let opts = keel::ship_model::ShipOptions {
        fills: vec![("Tank3".into(), 0.0), ("ballast tanks".into(), 0.5)],
        ..Default::default()
    };
    let l = opts.loading(&ship).unwrap();
    assert_eq!(crate::common::model(&ship).weigh(&l).mass, id_first);
}

#[test]
fn inertia_is_symmetric_positive_and_plausible() {
    let ship = public("PX121");
    let w = crate::common::model(&ship).weigh(&LoadingCondition::design(&ship));
    let i = w.inertia;
    assert!((i - i.transpose()).abs().max() < 1e-6 * i.abs().max());
    let k = w.radii_of_gyration();
    // Typical ships: k_xx ≈ 0.35–0.45 B, k_yy ≈ k_zz ≈ 0.25–0.3 L (model book §8.2).
    assert!(k.x > 0.25 * 18.0 && k.x < 0.5 * 18.0, "k_xx {}", k.x);
    assert!(k.y > 0.18 * 82.0 && k.y < 0.35 * 82.0, "k_yy {}", k.y);
}

#[test]
fn quick_mass_and_cg_equal_the_full_weigh() {
    for name in ["PX121", "barge", "gunnerus"] {
        let ship = public(name);
        let l = LoadingCondition::design(&ship);
        let w = crate::common::model(&ship).weigh(&l);
        let (m, cg) = crate::common::model(&ship).mass_and_cg(&l);
        // The same sums in another order: round-off only.
        assert_relative_eq!(m, w.mass, max_relative = 1e-12);
        assert!((cg - w.cg).norm() < 1e-9 * (1.0 + w.cg.norm()));
    }
}

#[test]
fn free_surface_moments_of_partly_filled_box_tanks() {
    // Barge ballast tanks (boxes 10.25 × 9 m, ρ_c 1025) half full: Σ ρ_c l b³/12 over two tanks
    // (Biran; model book §3.5); full or empty tanks have no free surface.
    let ship = public("barge");
    let mut l = LoadingCondition::design(&ship);
    l.apply_fills(&ship, &["ballast tanks=0.5".into()]).unwrap();
    let w = crate::common::model(&ship).weigh(&l);
    let want = 2.0 * 1025.0 * 10.25 * 9f64.powi(3) / 12.0;
    assert_relative_eq!(w.free_surface_t, want, max_relative = 1e-12);
    assert_relative_eq!(
        w.free_surface_l,
        2.0 * 1025.0 * 9.0 * 10.25f64.powi(3) / 12.0,
        max_relative = 1e-12
    );
    let full = crate::common::model(&ship).weigh(&LoadingCondition::design(&ship));
    assert_eq!(full.free_surface_t, 0.0);
}

#[test]
fn scaling_scales_the_specs_radii_of_gyration() {
    // The barge with radii of gyration in its calculation parameters: they were left as they
    // were, so a ship scaled 2× had a quarter of its roll inertia.
    use keel::scaling::{ScaleFactors, scale_spec};
    let path = crate::common::repo("specs/vesseljs/barge.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let p = &mut v["designState"]["calculationParameters"];
    (p["kxx"], p["kyy"], p["kzz"]) = (4.0.into(), 6.0.into(), 6.5.into());
    let text = v.to_string();
    let base = keel::spec::parse(&text, "barge_k.json").unwrap();
    for (s, want) in [
        // Geometrically similar: every radius doubles.
        (
            ScaleFactors {
                length: 2.0,
                beam: 2.0,
                draft: 2.0,
            },
            [8.0, 12.0, 13.0],
        ),
        // k_xx ∝ B, k_yy and k_zz ∝ L.
        (
            ScaleFactors {
                length: 1.2,
                beam: 0.9,
                draft: 1.1,
            },
            [3.6, 7.2, 7.8],
        ),
    ] {
        let ship =
            keel::spec::validate::validate(&scale_spec(&base, s), "barge_k", "barge_k").unwrap();
        let k = ship.design.gyration_radii.unwrap();
        for (got, want) in k.iter().zip(want) {
            assert_relative_eq!(*got, want, max_relative = 1e-12);
        }
    }
}

#[test]
fn scaling_scales_capacities_lightweights_and_plates() {
    use keel::scaling::{ScaleFactors, scale_spec};
    let base = keel::spec::load(&crate::common::repo("specs/vesseljs/barge.json")).unwrap();
    let s = ScaleFactors {
        length: 1.2,
        beam: 0.9,
        draft: 1.1,
    };
    let a = keel::spec::validate::validate(&base, "barge", "barge").unwrap();
    let b = keel::spec::validate::validate(&scale_spec(&base, s), "barge", "barge").unwrap();
    let vol = s.length * s.beam * s.draft;
    for (oa, ob) in a.objects.iter().zip(&b.objects) {
        assert_relative_eq!(
            ob.volume_capacity,
            oa.volume_capacity * vol,
            max_relative = 1e-12
        );
        assert_relative_eq!(ob.lightweight, oa.lightweight * vol, max_relative = 1e-12);
        assert_relative_eq!(
            ob.design_state.position.x,
            oa.design_state.position.x * s.length,
            max_relative = 1e-12
        );
    }
    // The deck plate keeps its thickness: its mass scales with its area, sL·sB.
    let deck = |w: &keel::weights::WeightSummary| {
        w.components
            .iter()
            .find(|c| c.name.starts_with("deck:"))
            .unwrap()
            .mass
    };
    let (wa, wb) = (
        crate::common::model(&a).weigh(&LoadingCondition::design(&a)),
        crate::common::model(&b).weigh(&LoadingCondition::design(&b)),
    );
    assert_relative_eq!(
        deck(&wb),
        deck(&wa) * s.length * s.beam,
        max_relative = 1e-9
    );
    // The design parameters follow, so the Parsons hull uses the scaled L and T.
    assert_relative_eq!(b.design.lwl, a.design.lwl * s.length, max_relative = 1e-12);
    assert_relative_eq!(
        b.design.draft,
        a.design.draft * s.draft,
        max_relative = 1e-12
    );
}
