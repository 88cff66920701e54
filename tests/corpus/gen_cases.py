#!/usr/bin/env python3
"""Writes tests/corpus/cases.json, the bad-input regression corpus.

cases.json is the data the tests read (tests/it/corpus.rs and tests/corpus/try_cases.py);
this script only makes it easier to keep. Edit the lists below and run
`python3 tests/corpus/gen_cases.py` (or edit cases.json by hand and stop using this script).

Every case states the CORRECT behaviour: the exit code keel should give and the substrings its
message must contain (the JSON path of the field or the option's name), whether or not
keel does that today. See tests/corpus/README.md for the format.
"""

import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))

BARGE = "specs/vesseljs/barge.json"
PX121 = "specs/vesseljs/PX121.json"
DECAY = "scenes/barge_free_decay.json"
REGULAR = "scenes/psv_regular_waves.json"
IRREGULAR = "scenes/psv_irregular_seas.json"
AFRAME = "scenes/aframe_lift.json"
MULTI = "scenes/multibody_regular_waves.json"

RUN = ["run", "{file}", "--out", "{out}", "--quiet"]
SPEC_BARGE = "{repo}/" + BARGE
SPEC_PX121 = "{repo}/" + PX121
SCENE_DECAY = "{repo}/" + DECAY

cases = []


def E(path, value):
    return {"path": path, "value": value}


def D(path):
    return {"path": path, "delete": True}


def add(case):
    assert case["name"] not in {c["name"] for c in cases}, case["name"]
    cases.append(case)


def spec(name, edits, contains, exit=2, args=None, base=BARGE, **extra):
    c = {"name": name, "kind": "spec", "base": base}
    if edits is not None:
        c["edits"] = edits
    c.update(extra)
    c["args"] = args or ["hydro", "{file}"]
    c["exit"] = exit
    c["contains"] = contains
    add(c)


# Scene cases run a short simulation unless they are about the time settings: a bad input that
# keel accepts today should not take minutes to be reported.
# edits=None: the base file's text is used as it is (with the text operations in `extra`).
def scene(name, base, edits, contains, exit=2, args=None, **extra):
    c = {"name": name, "kind": "scene", "base": base}
    if edits is not None:
        edits = list(edits)
        if not any(e["path"][:1] == ["simulation"] for e in edits):
            edits.append(E(["simulation", "duration_s"], 2))
        c["edits"] = edits
    c.update(extra)
    c["args"] = args or RUN
    c["exit"] = exit
    c["contains"] = contains
    add(c)


def cli(name, args, contains, exit=2, **extra):
    c = {"name": name, "kind": "cli"}
    c.update(extra)
    c["args"] = args
    c["exit"] = exit
    c["contains"] = contains
    add(c)


# ---------------------------------------------------------------------------------------------
# Specs: wrong types
H = ["structure", "hull"]
A = H + ["attributes"]
HB = H + ["halfBreadths"]
CP = ["designState", "calculationParameters"]
OV = ["designState", "objectOverrides"]
DECK = ["structure", "decks", "BallastTop"]
BH = ["structure", "bulkheads", "AB"]
B0 = ["baseObjects", 0]
W0 = B0 + ["weightInformation"]
D0 = ["derivedObjects", 0]

spec("spec_loa_string", [E(A + ["LOA"], "22.5")], ["structure.hull.attributes.LOA"])
spec("spec_object_overrides_array", [E(OV, [])], ["designState.objectOverrides"])
spec("spec_affiliations_group_number", [E(D0 + ["affiliations", "group"], 3)],
     ["derivedObjects[0].affiliations.group"])
spec("spec_top_level_group_number",
     [D(D0 + ["affiliations"]), E(D0 + ["group"], 3)], ["derivedObjects[0].group"])
spec("spec_k_string", [E(CP + ["K"], "abc")], ["designState.calculationParameters.K"])
spec("spec_k_array", [E(CP + ["K"], [0.032])], ["designState.calculationParameters.K"])
spec("spec_k_bool", [E(CP + ["K"], True)], ["designState.calculationParameters.K"])
spec("spec_calculation_parameters_array", [E(CP, [1, 2])],
     ["designState.calculationParameters"])
spec("spec_waterlines_string", [E(HB + ["waterlines"], "0,0,1")],
     ["structure.hull.halfBreadths.waterlines"])
spec("spec_table_cell_string", [E(HB + ["table", 1, 0], "1")],
     ["structure.hull.halfBreadths.table[1][0]"])
spec("spec_deck_zfloor_string", [E(DECK + ["zFloor"], "0.4")],
     ["structure.decks.BallastTop.zFloor"])
spec("spec_bulkhead_thickness_bool", [E(BH + ["thickness"], True)],
     ["structure.bulkheads.AB.thickness"])
spec("spec_decks_array", [E(["structure", "decks"], [])], ["structure.decks"])
spec("spec_lightweight_string", [E(W0 + ["lightweight"], "10000")],
     ["baseObjects[0].weightInformation.lightweight"])
spec("spec_box_length_string", [E(B0 + ["boxDimensions", "length"], "10.25")],
     ["baseObjects[0].boxDimensions.length"])
spec("spec_cgs_two_values", [E(W0 + ["fullnessCGMapping", "cgs", 0], [0, 0])],
     ["baseObjects[0].weightInformation.fullnessCGMapping.cgs[0]"])
spec("spec_base_state_array", [E(B0 + ["baseState"], [])], ["baseObjects[0].baseState"])
spec("spec_xcentre_string", [E(D0 + ["referenceState", "xCentre"], "16.875")],
     ["derivedObjects[0].referenceState.xCentre"])
spec("spec_exists_string", [E(D0 + ["referenceState", "exists"], "yes")],
     ["derivedObjects[0].referenceState.exists"])
spec("spec_group_fullness_string",
     [E(OV + ["derivedByGroup", "ballast tanks", "fullness"], "full")],
     ["designState.objectOverrides.derivedByGroup.ballast tanks.fullness"])
spec("spec_derived_objects_object", [E(["derivedObjects"], {})], ["derivedObjects"])
spec("spec_derived_id_number", [E(D0 + ["id"], 5)], ["derivedObjects[0].id"])
spec("spec_base_object_ref_number", [E(D0 + ["baseObject"], 7)],
     ["derivedObjects[0].baseObject"])

# Specs: numbers out of range (JSON has no NaN: "NaN-like" is overflow to infinity)
spec("spec_loa_overflow", None, ["structure.hull.attributes.LOA"],
     replace=[['"LOA": 22.5', '"LOA": 1e400']])
spec("spec_loa_zero", [E(A + ["LOA"], 0)], ["structure.hull.attributes.LOA"])
spec("spec_loa_huge", [E(A + ["LOA"], 1e300)], ["structure.hull.attributes.LOA"])
spec("spec_boa_negative", [E(A + ["BOA"], -10)], ["structure.hull.attributes.BOA"])
spec("spec_boa_huge", [E(A + ["BOA"], 1e300)], ["structure.hull.attributes.BOA"])
spec("spec_depth_zero", [E(A + ["Depth"], 0)], ["structure.hull.attributes.Depth"])
spec("spec_depth_huge", [E(A + ["Depth"], 1e300)], ["structure.hull.attributes.Depth"])
spec("spec_app_equals_fpp", [E(A + ["FPP"], 0)], ["structure.hull.attributes.APP"])
spec("spec_app_after_fpp", [E(A + ["APP"], 20), E(A + ["FPP"], 5)],
     ["structure.hull.attributes.APP"])
spec("spec_app_huge", [E(A + ["APP"], 1e300)], ["structure.hull.attributes.APP"])
spec("spec_prismatic_ratio_negative", [E(A + ["prismaticLengthRatio"], -0.5)],
     ["structure.hull.attributes.prismaticLengthRatio"])
spec("spec_offset_huge", [E(HB + ["table", 1, 0], 1e300)],
     ["structure.hull.halfBreadths.table[1][0]"])
spec("spec_waterline_huge", [E(HB + ["waterlines"], [0, 0, 1e300])],
     ["structure.hull.halfBreadths.waterlines[2]"])
spec("spec_station_huge_negative", [E(HB + ["stations"], [-1e300, 1])],
     ["structure.hull.halfBreadths.stations[0]"])
spec("spec_deck_thickness_negative", [E(DECK + ["thickness"], -0.01)],
     ["structure.decks.BallastTop.thickness"])
spec("spec_deck_density_huge", [E(DECK + ["density"], 1e300)],
     ["structure.decks.BallastTop.density"])
spec("spec_deck_breadth_huge", [E(DECK + ["breadth"], 1e300)],
     ["structure.decks.BallastTop.breadth"])
spec("spec_deck_xfwd_huge", [E(DECK + ["xFwd"], 1e300)],
     ["structure.decks.BallastTop.xFwd"])
spec("spec_bulkhead_density_negative", [E(BH + ["density"], -7850)],
     ["structure.bulkheads.AB.density"])
spec("spec_bulkhead_thickness_huge", [E(BH + ["thickness"], 1e300)],
     ["structure.bulkheads.AB.thickness"])
spec("spec_bulkhead_xaft_huge", [E(BH + ["xAft"], 1e300)],
     ["structure.bulkheads.AB.xAft"])
spec("spec_lightweight_huge", [E(W0 + ["lightweight"], 1e300)],
     ["baseObjects[0].weightInformation.lightweight"])
spec("spec_content_density_negative", [E(W0 + ["contentDensity"], -850)],
     ["baseObjects[0].weightInformation.contentDensity"])
spec("spec_volume_capacity_huge", [E(W0 + ["volumeCapacity"], 1e300)],
     ["baseObjects[0].weightInformation.volumeCapacity"])
spec("spec_box_height_huge", [E(B0 + ["boxDimensions", "height"], 1e300)],
     ["baseObjects[0].boxDimensions.height"])
spec("spec_box_breadth_negative", [E(B0 + ["boxDimensions", "breadth"], -9)],
     ["baseObjects[0].boxDimensions.breadth"])
spec("spec_cg_mapping_huge", [E(W0 + ["fullnessCGMapping", "cgs", 0, 2], 1e300)],
     ["baseObjects[0].weightInformation.fullnessCGMapping.cgs[0][2]"])
spec("spec_cg_mapping_fullness_above_one",
     [E(W0 + ["fullnessCGMapping", "fullnesses"], [0, 0.25, 0.5, 0.75, 2])],
     ["baseObjects[0].weightInformation.fullnessCGMapping.fullnesses[4]"])
spec("spec_cg_mapping_fullness_negative",
     [E(W0 + ["fullnessCGMapping", "fullnesses"], [-1, 0.25, 0.5, 0.75, 1])],
     ["baseObjects[0].weightInformation.fullnessCGMapping.fullnesses[0]"])
spec("spec_cg_mapping_length_mismatch",
     [E(W0 + ["fullnessCGMapping", "fullnesses"], [0, 0.5, 1])],
     ["baseObjects[0].weightInformation.fullnessCGMapping"])
spec("spec_xcentre_huge", [E(D0 + ["referenceState", "xCentre"], 1e300)],
     ["derivedObjects[0].referenceState.xCentre"])
spec("spec_zbase_far_below", [E(D0 + ["referenceState", "zBase"], -1e6)],
     ["derivedObjects[0].referenceState.zBase"])
spec("spec_reference_fullness_above_one", [E(D0 + ["referenceState", "fullness"], 1.5)],
     ["derivedObjects[0].referenceState.fullness"])
spec("spec_base_state_fullness_negative_overridden",
     [E(["baseObjects", 1, "baseState", "fullness"], -1)],
     ["baseObjects[1].baseState.fullness"])
spec("spec_by_id_fullness_negative",
     [E(OV + ["derivedByID"], {"Tank1": {"fullness": -0.1}})],
     ["designState.objectOverrides.derivedByID.Tank1.fullness"])
spec("spec_k_negative", [E(CP + ["K"], -0.032)], ["designState.calculationParameters.K"])
spec("spec_k_huge", [E(CP + ["K"], 1e300)], ["designState.calculationParameters.K"])
spec("spec_draft_design_zero", [E(CP + ["Draft_design"], 0)],
     ["designState.calculationParameters.Draft_design"])
spec("spec_draft_design_string", [E(CP + ["Draft_design"], "two")],
     ["designState.calculationParameters.Draft_design"])
spec("spec_cb_zero", [E(CP + ["Cb_design"], 0)], ["designState.calculationParameters.Cb_design"])
spec("spec_speed_negative", [E(CP + ["speed"], -12)], ["designState.calculationParameters.speed"])
spec("spec_speed_huge", [E(CP + ["speed"], 1e300)], ["designState.calculationParameters.speed"])
spec("spec_lwl_design_huge", [E(CP + ["LWL_design"], 1e300)],
     ["designState.calculationParameters.LWL_design"])
spec("spec_kxx_negative", [E(CP + ["kxx"], -3), E(CP + ["kyy"], 5), E(CP + ["kzz"], 5)],
     ["designState.calculationParameters.kxx"])
spec("spec_kyy_huge", [E(CP + ["kxx"], 3), E(CP + ["kyy"], 1e300), E(CP + ["kzz"], 5)],
     ["designState.calculationParameters.kyy"])

# Specs: files that are not a spec
spec("spec_truncated", None, ["malformed JSON", "line"], truncate=1500)
spec("spec_empty_file", None, ["input.json", "empty"], raw="")
spec("spec_whitespace_only", None, ["input.json", "empty"], raw=" \n\t\n")
spec("spec_utf8_bom", None, ["floating condition"], exit=0, prefix_hex="efbbbf")
spec("spec_utf16_le", None, ["input.json", "UTF-8"], raw_hex="fffe7b000a007d00")
spec("spec_non_utf8_in_string", None, ["input.json", "UTF-8"],
     insert_hex=[['"id": "Tank1', "ff"]])
spec("spec_latin1_bytes", None, ["input.json", "UTF-8"], raw_hex="7b22a9223a20317d")
spec("spec_duplicate_loa", None, ["structure.hull.attributes", "LOA"],
     replace=[['"LOA": 22.5,', '"LOA": 22.5, "LOA": 30,']])
spec("spec_duplicate_k", None, ["designState.calculationParameters.K", "duplicate"],
     replace=[['"K" : 0.032,', '"K" : 0.032, "K": 0.5,']])
spec("spec_duplicate_deck", None, ["structure.decks.BallastTop", "duplicate"],
     replace=[['"BallastTop": {',
               '"BallastTop": {"zFloor": 1, "thickness": 0.01, "xAft": 0, "xFwd": 22.5, "breadth": 10, "density": 7850}, "BallastTop": {']])
spec("spec_duplicate_group_override", None,
     ["designState.objectOverrides.derivedByGroup.ballast tanks", "duplicate"],
     replace=[['"ballast tanks": {', '"ballast tanks": {"fullness": 0}, "ballast tanks": {']])
spec("spec_duplicate_reference_state_key", None,
     ["derivedObjects[0].referenceState.zBase", "duplicate"],
     replace=[['"xCentre": 16.875,\n        "yCentre": 0,\n        "zBase": 0.4',
               '"xCentre": 16.875,\n        "yCentre": 0,\n        "zBase": 0.4, "zBase": 9']])
spec("spec_duplicate_top_level", None, ["derivedObjects"],
     replace=[['"derivedObjects": [', '"derivedObjects": [], "derivedObjects": [']])
spec("spec_trailing_garbage", None, ["malformed JSON", "line"], suffix="}")
spec("spec_top_level_array", None, ["input.json"], raw="[]")
spec("spec_top_level_null", None, ["input.json"], raw="null")
spec("spec_missing_design_state", [D(["designState"])], ["designState"])
spec("spec_missing_half_breadths", [D(HB)], ["structure.hull", "halfBreadths"])
spec("spec_missing_lightweight", [D(W0 + ["lightweight"])],
     ["baseObjects[0].weightInformation", "lightweight"])
spec("spec_missing_derived_id", [D(D0 + ["id"])], ["derivedObjects[0]", "id"])

# Specs: degenerate geometry
spec("spec_all_half_breadths_zero", [E(HB + ["table"], [[0, 0], [0, 0], [0, 0]])],
     ["structure.hull.halfBreadths.table"])
spec("spec_all_half_breadths_null", [E(HB + ["table"], [[None, None], [None, None], [None, None]])],
     ["structure.hull.halfBreadths.table"])
spec("spec_single_station", [E(HB + ["stations"], [0]), E(HB + ["table"], [[0], [1], [1]])],
     ["structure.hull.halfBreadths.stations"])
spec("spec_single_waterline", [E(HB + ["waterlines"], [0]), E(HB + ["table"], [[1, 1]])],
     ["structure.hull.halfBreadths.waterlines"])
spec("spec_flat_waterlines", [E(HB + ["waterlines"], [0, 0, 0])],
     ["structure.hull.halfBreadths.waterlines"])
spec("spec_empty_table_rows", [E(HB + ["table"], [[], [], []])],
     ["structure.hull.halfBreadths.table[0]"])
# A degenerate spec through the other commands as well
spec("spec_app_after_fpp_rao", [E(A + ["APP"], 20), E(A + ["FPP"], 5)],
     ["structure.hull.attributes.APP"], args=["rao", "{file}", "--period", "8"])
spec("spec_deck_density_huge_gz", [E(DECK + ["density"], 1e300)],
     ["structure.decks.BallastTop.density"], args=["gz", "{file}", "--out", "{out}"])

# ---------------------------------------------------------------------------------------------
# Scenes: wrong types, also inside the tagged enums
WV = ["environment", "waves"]
V0 = ["vessels", 0]
Q0 = ["equipment", 0]
L0 = Q0 + ["load"]

scene("scene_regular_amplitude_string", REGULAR, [E(WV + ["amplitude_m"], "big")],
      ["environment.waves.amplitude_m"])
scene("scene_regular_period_array", REGULAR, [E(WV + ["period_s"], [9])],
      ["environment.waves.period_s"])
scene("scene_regular_unknown_field", REGULAR, [E(WV + ["amplitude"], 1)],
      ["environment.waves", "amplitude"])
scene("scene_waves_unknown_type", REGULAR, [E(WV + ["type"], "tsunami")],
      ["environment.waves", "tsunami"])
scene("scene_jonswap_hs_string", IRREGULAR, [E(WV + ["hs_m"], "2.5")],
      ["environment.waves.hs_m"])
scene("scene_jonswap_components_negative", IRREGULAR, [E(WV + ["components"], -1)],
      ["environment.waves.components"])
scene("scene_jonswap_components_fraction", IRREGULAR, [E(WV + ["components"], 40.5)],
      ["environment.waves.components"])
scene("scene_aframe_mass_string", AFRAME, [E(L0 + ["mass_kg"], "5t")],
      ["equipment[0].load.mass_kg"])
scene("scene_aframe_tip_two_values", AFRAME, [E(Q0 + ["tip_m"], [1.5, 0])],
      ["equipment[0].tip_m"])
scene("scene_aframe_unknown_type", AFRAME, [E(Q0 + ["type"], "crane")],
      ["equipment[0]", "crane"])
scene("scene_winch_length_string", AFRAME, [E(Q0 + ["winch", 1, "rope_length_m"], "4")],
      ["equipment[0].winch[1].rope_length_m"])
scene("scene_vessel_heading_string", DECAY, [E(V0 + ["heading_deg"], "north")],
      ["vessels[0].heading_deg"])
scene("scene_vessel_unknown_key", DECAY, [E(V0 + ["dampng"], {"heave_ratio": 0.05})],
      ["vessels[0]", "dampng"])
scene("scene_damping_value_string", DECAY, [E(V0 + ["damping", "heave_ratio"], "5%")],
      ["vessels[0].damping.heave_ratio"])
scene("scene_dt_nan_via_set", DECAY, [], ["simulation.dt_s"],
      args=RUN + ["--set", "simulation.dt_s=NaN"])

# Scenes: time settings
SIM = ["simulation"]
scene("scene_dt_negative", DECAY, [E(SIM + ["dt_s"], -0.01)], ["simulation.dt_s"])
scene("scene_dt_zero", DECAY, [E(SIM + ["dt_s"], 0)], ["simulation.dt_s"])
# ": simulation.dt_s" and not just the name: "output.sample_dt_s: must not be smaller than
# simulation.dt_s" names it too, but as the reason of another field's error.
scene("scene_dt_huge", DECAY, [E(SIM + ["dt_s"], 1e300)], [": simulation.dt_s"])
scene("scene_dt_tiny", DECAY, [E(SIM + ["dt_s"], 1e-300)], ["simulation.dt_s"])
scene("scene_duration_1e12", DECAY, [E(SIM + ["duration_s"], 1e12)], ["simulation.duration_s"])
scene("scene_duration_negative", DECAY, [E(SIM + ["duration_s"], -60)], ["simulation.duration_s"])
scene("scene_duration_huge", DECAY, [E(SIM + ["duration_s"], 1e300)], ["simulation.duration_s"])
scene("scene_sample_dt_zero", DECAY, [E(["output", "sample_dt_s"], 0)], ["output.sample_dt_s"])
scene("scene_sample_dt_negative", DECAY, [E(["output", "sample_dt_s"], -0.05)],
      ["output.sample_dt_s"])
scene("scene_sample_dt_huge", DECAY, [E(["output", "sample_dt_s"], 1e300)],
      ["output.sample_dt_s"])
scene("scene_sample_dt_below_dt", DECAY, [E(["output", "sample_dt_s"], 0.001)],
      ["output.sample_dt_s"])

# Scenes: waves
scene("scene_jonswap_gamma_33", IRREGULAR, [E(WV + ["gamma"], 33)], ["environment.waves.gamma"])
scene("scene_jonswap_gamma_100", IRREGULAR, [E(WV + ["gamma"], 100)], ["environment.waves.gamma"])
scene("scene_jonswap_gamma_zero", IRREGULAR, [E(WV + ["gamma"], 0)], ["environment.waves.gamma"])
scene("scene_jonswap_gamma_negative", IRREGULAR, [E(WV + ["gamma"], -1)],
      ["environment.waves.gamma"])
scene("scene_regular_breaking", REGULAR, [E(WV + ["amplitude_m"], 10), E(WV + ["period_s"], 9)],
      ["environment.waves.amplitude_m"])
scene("scene_jonswap_breaking", IRREGULAR, [E(WV + ["hs_m"], 20), E(WV + ["tp_s"], 6)],
      ["environment.waves.hs_m"])
scene("scene_regular_amplitude_huge", REGULAR, [E(WV + ["amplitude_m"], 1e300)],
      ["environment.waves.amplitude_m"])
scene("scene_depth_shallower_than_draft", REGULAR, [E(["environment", "depth_m"], 3)],
      ["environment.depth_m"])
scene("scene_depth_zero", REGULAR, [E(["environment", "depth_m"], 0)], ["environment.depth_m"])
scene("scene_regular_period_below_20_dt", REGULAR,
      [E(WV + ["amplitude_m"], 1e-4), E(WV + ["period_s"], 0.1)], ["environment.waves.period_s"])
scene("scene_jonswap_tp_below_20_dt", IRREGULAR,
      [E(WV + ["hs_m"], 1e-4), E(WV + ["tp_s"], 0.1), E(WV + ["components"], 5)],
      ["environment.waves.tp_s"])
scene("scene_jonswap_components_10000", IRREGULAR, [E(WV + ["components"], 10000)],
      ["environment.waves.components"])
scene("scene_jonswap_components_zero", IRREGULAR, [E(WV + ["components"], 0)],
      ["environment.waves.components"])
scene("scene_jonswap_spreading_negative", IRREGULAR, [E(WV + ["spreading_s"], -10)],
      ["environment.waves.spreading_s"])
scene("scene_gravity_huge", DECAY, [E(["environment", "gravity_m_s2"], 1e300)],
      ["environment.gravity_m_s2"])
scene("scene_water_density_huge", DECAY, [E(["environment", "water_density_kg_m3"], 1e300)],
      ["environment.water_density_kg_m3"])

# Scenes: vessels
scene("scene_damping_ratio_negative", DECAY, [E(V0 + ["damping", "heave_ratio"], -0.05)],
      ["vessels[0].damping.heave_ratio"])
scene("scene_damping_roll_ratio_huge", DECAY, [E(V0 + ["damping", "roll_ratio"], 1e300)],
      ["vessels[0].damping.roll_ratio"])
scene("scene_damping_coefficient_negative", DECAY, [E(V0 + ["damping"], {"heave_n_s_m": -5})],
      ["vessels[0].damping.heave_n_s_m"])
scene("scene_damping_roll_coefficient_negative", DECAY,
      [E(V0 + ["damping"], {"roll_n_m_s_rad": -1e6})], ["vessels[0].damping.roll_n_m_s_rad"])
scene("scene_quadratic_damping_negative", DECAY,
      [E(V0 + ["quadratic_damping"], {"heave_n_s2_m2": -1000})],
      ["vessels[0].quadratic_damping.heave_n_s2_m2"])
scene("scene_added_mass_negative", DECAY, [E(V0 + ["added_mass", "heave_kg"], -461250)],
      ["vessels[0].added_mass.heave_kg"])
scene("scene_added_mass_huge", DECAY, [E(V0 + ["added_mass", "heave_kg"], 1e300)],
      ["vessels[0].added_mass.heave_kg"])
scene("scene_gyration_radius_negative", DECAY, [E(V0 + ["gyration_radii_m"], [-3.5, 5.625, 5.625])],
      ["vessels[0].gyration_radii_m"])
scene("scene_gyration_radius_zero", DECAY, [E(V0 + ["gyration_radii_m"], [3.5, 0, 5.625])],
      ["vessels[0].gyration_radii_m"])
scene("scene_gyration_radius_huge", DECAY, [E(V0 + ["gyration_radii_m"], [1e300, 5.625, 5.625])],
      ["vessels[0].gyration_radii_m"])
scene("scene_hull_1000_km_above_sea", DECAY, [E(V0 + ["initial", "heave_m"], 1e6)],
      ["vessels[0].initial.heave_m"])
scene("scene_initial_roll_huge", DECAY, [E(V0 + ["initial", "roll_deg"], 1e300)],
      ["vessels[0].initial.roll_deg"])
scene("scene_mass_zero", DECAY, [E(V0 + ["mass_kg"], 0)], ["vessels[0].mass_kg"])
scene("scene_cg_huge", DECAY, [E(V0 + ["cg_m"], [11.25, 0, 1e300])], ["vessels[0].cg_m"])
scene("scene_scale_zero", DECAY, [E(V0 + ["scale"], {"length": 0})], ["vessels[0].scale.length"])
scene("scene_scale_huge", DECAY, [E(V0 + ["scale"], {"beam": 1e300})], ["vessels[0].scale.beam"])
scene("scene_fill_above_one", DECAY, [E(V0 + ["fill"], {"ballast tanks": 2})],
      ["vessels[0].fill.ballast tanks"])
scene("scene_fill_unknown_group", DECAY, [E(V0 + ["fill"], {"nosuch": 0.5})],
      ["vessels[0].fill.nosuch"])
scene("scene_mesh_refinement_zero", DECAY, [E(V0 + ["mesh_refinement"], 0)],
      ["vessels[0].mesh_refinement"])
scene("scene_mesh_refinement_10000", DECAY, [E(V0 + ["mesh_refinement"], 10000)],
      ["vessels[0].mesh_refinement"])
scene("scene_hydrostatics_unknown", DECAY, [E(V0 + ["hydrostatics"], "nonlinear")],
      ["vessels[0].hydrostatics"])
scene("scene_spec_missing_file", DECAY, [E(V0 + ["spec"], "no_such_spec.json")],
      ["vessels[0].spec"])
scene("scene_spec_is_a_directory", DECAY, [E(V0 + ["spec"], "{repo}/specs")],
      ["vessels[0].spec"])
scene("scene_closed_form_in_irregular_sea", IRREGULAR, [E(V0 + ["excitation"], "closed_form")],
      ["vessels[0].excitation"])

# Scenes: ids and names (they become file names and CSV column prefixes)
scene("scene_vessel_id_slash", DECAY, [E(V0 + ["id"], "a/b")], ["vessels[0].id"])
scene("scene_vessel_id_dotdot", DECAY, [E(V0 + ["id"], "..")], ["vessels[0].id"])
scene("scene_vessel_id_parent_path", DECAY, [E(V0 + ["id"], "../barge")], ["vessels[0].id"])
scene("scene_vessel_id_empty", DECAY, [E(V0 + ["id"], "")], ["vessels[0].id"])
scene("scene_vessel_id_duplicate", MULTI, [E(["vessels", 2, "id"], "psv")], ["vessels[2].id"])
scene("scene_load_id_duplicate", AFRAME,
      [E(["equipment", 1], {"type": "a_frame", "vessel": "psv", "tip_m": [10, 0, 19.9],
                            "load": {"id": "load", "mass_kg": 1000, "radius_m": 0.3,
                                     "rope_length_m": 4}})],
      ["equipment[1].load.id"])
scene("scene_load_id_equals_vessel_id", AFRAME, [E(L0 + ["id"], "psv")], ["equipment[0].load.id"])
scene("scene_load_id_slash", AFRAME, [E(L0 + ["id"], "x/y")], ["equipment[0].load.id"])
scene("scene_load_id_empty", AFRAME, [E(L0 + ["id"], "")], ["equipment[0].load.id"])
scene("scene_name_dotdot", DECAY, [E(["name"], "../x")], ["name"])
scene("scene_name_dotdot_default_out", DECAY, [E(["name"], "../x")], ["name"],
      args=["run", "{file}", "--quiet"])
scene("scene_name_absolute", DECAY, [E(["name"], "/abs/path")], ["name"])
scene("scene_name_absolute_default_out", DECAY, [E(["name"], "{tmp}/abs/path")], ["name"],
      args=["run", "{file}", "--quiet"])
scene("scene_name_empty", DECAY, [E(["name"], "")], ["name"])

# Scenes: equipment
scene("scene_aframe_unknown_vessel", AFRAME, [E(Q0 + ["vessel"], "nosuch")],
      ["equipment[0].vessel"])
scene("scene_rope_1_km", AFRAME,
      [E(L0 + ["rope_length_m"], 1000), E(Q0 + ["winch"], [])],
      ["equipment[0].load.rope_length_m"])
scene("scene_rope_negative", AFRAME, [E(L0 + ["rope_length_m"], -4)],
      ["equipment[0].load.rope_length_m"])
scene("scene_winch_1_km", AFRAME, [E(Q0 + ["winch", 2, "rope_length_m"], 1000)],
      ["equipment[0].winch[2].rope_length_m"])
scene("scene_winch_negative_length", AFRAME, [E(Q0 + ["winch", 2, "rope_length_m"], -10)],
      ["equipment[0].winch[2].rope_length_m"])
scene("scene_winch_time_decreasing", AFRAME, [E(Q0 + ["winch", 2, "t_s"], 10)],
      ["equipment[0].winch[2].t_s"])
scene("scene_winch_time_repeated", AFRAME, [E(Q0 + ["winch", 1, "t_s"], 0)],
      ["equipment[0].winch[1].t_s"])
scene("scene_load_mass_huge", AFRAME, [E(L0 + ["mass_kg"], 1e300)], ["equipment[0].load.mass_kg"])
scene("scene_load_radius_huge", AFRAME, [E(L0 + ["radius_m"], 1e300)],
      ["equipment[0].load.radius_m"])
scene("scene_load_size_negative", AFRAME, [E(L0 + ["size_m"], [1, -1, 1])],
      ["equipment[0].load.size_m[1]"])

# Scenes: files that are not a scene
scene("scene_truncated", DECAY, None, ["malformed JSON", "line"], truncate=400)
scene("scene_empty_file", DECAY, None, ["input.json", "empty"], raw="")
scene("scene_utf8_bom", DECAY, None, ["samples written"], exit=0, prefix_hex="efbbbf",
      args=RUN + ["--duration", "1"])
scene("scene_non_utf8", DECAY, None, ["input.json", "UTF-8"], raw_hex="7b226e616d65223a2022ff227d")
scene("scene_duplicate_damping_key", DECAY, None, ["vessels[0].damping.heave_ratio", "duplicate"],
      replace=[['"damping": { "heave_ratio": 0.05,', '"damping": { "heave_ratio": 0.5, "heave_ratio": 0.05,']])
scene("scene_duplicate_dt", DECAY, None, ["simulation", "dt_s"],
      replace=[['"simulation": { "dt_s": 0.01,', '"simulation": { "dt_s": 0.5, "dt_s": 0.01,']])
scene("scene_duplicate_fill_key", DECAY, None, ["vessels[0].fill.ballast tanks", "duplicate"],
      replace=[['"heading_deg": 0,', '"heading_deg": 0, "fill": {"ballast tanks": 1, "ballast tanks": 0},']])

# ---------------------------------------------------------------------------------------------
# Command lines
cli("cli_gz_step_1e-300", ["gz", SPEC_BARGE, "--step-deg", "1e-300", "--out", "{out}"], ["--step-deg"])
cli("cli_gz_step_1e-9", ["gz", SPEC_BARGE, "--step-deg", "1e-9", "--out", "{out}"], ["--step-deg"])
cli("cli_gz_step_nan", ["gz", SPEC_BARGE, "--step-deg", "nan", "--out", "{out}"], ["--step-deg"])
cli("cli_gz_max_heel_huge", ["gz", SPEC_BARGE, "--max-heel-deg", "1e300", "--out", "{out}"],
    ["--max-heel-deg"])
cli("cli_rao_period_1e-300", ["rao", SPEC_PX121, "--period", "1e-300"], ["--period"])
cli("cli_rao_period_huge", ["rao", SPEC_PX121, "--period", "1e300"], ["--period"])
cli("cli_rao_period_negative", ["rao", SPEC_PX121, "--period", "-1"], ["--period"])
cli("cli_rao_speed_huge", ["rao", SPEC_PX121, "--period", "8", "--speed-kn", "1e300"], ["--speed-kn"])
cli("cli_rao_draft_minus_inf", ["rao", SPEC_PX121, "--period", "8", "--draft", "-inf", "--kg", "5"],
    ["--draft"])
cli("cli_rao_draft_equals_minus_inf",
    ["rao", SPEC_PX121, "--period", "8", "--draft=-inf", "--kg", "5"], ["--draft"])
cli("cli_rao_heading_nan", ["rao", SPEC_PX121, "--period", "8", "--heading", "nan"], ["--heading"])
cli("cli_rao_amplitude_huge", ["rao", SPEC_PX121, "--period", "8", "--amplitude", "1e300"],
    ["--amplitude"])
cli("cli_rao_kg_nan", ["rao", SPEC_PX121, "--period", "8", "--draft", "6", "--kg", "nan"], ["--kg"])
cli("cli_rao_sweep_tiny_periods",
    ["rao", SPEC_PX121, "--sweep", "--periods", "1e-300,2e-300,1e-301", "--out", "{out}"],
    ["--periods"])
cli("cli_hydro_draft_huge", ["hydro", SPEC_BARGE, "--draft", "1e300"], ["--draft"])
cli("cli_hydro_water_density_zero", ["hydro", SPEC_BARGE, "--water-density", "0"], ["--water-density"])
cli("cli_hydro_water_density_huge", ["hydro", SPEC_BARGE, "--water-density", "1e300"],
    ["--water-density"])
cli("cli_hydro_scale_length_negative", ["hydro", SPEC_BARGE, "--scale-length", "-1"],
    ["--scale-length"])
cli("cli_hydro_scale_beam_huge", ["hydro", SPEC_BARGE, "--scale-beam", "1e300"], ["--scale-beam"])
cli("cli_hydro_refinement_zero", ["hydro", SPEC_BARGE, "--refinement", "0"], ["--refinement"])
cli("cli_hydro_fill_above_one", ["hydro", SPEC_BARGE, "--fill", "Tank1=2"], ["--fill Tank1"])
cli("cli_hydro_fill_unknown", ["hydro", SPEC_BARGE, "--fill", "nosuch=0.5"], ["--fill nosuch"])
cli("cli_hydro_fill_nan", ["hydro", SPEC_BARGE, "--fill", "Tank1=nan"], ["--fill Tank1"])
cli("cli_hydro_kxx_huge", ["hydro", SPEC_BARGE, "--kxx", "1e300", "--kyy", "5", "--kzz", "5"],
    ["--kxx"])
cli("cli_hydro_heel_huge", ["hydro", SPEC_BARGE, "--draft", "2", "--heel-deg", "1e300"],
    ["--heel-deg"])
cli("cli_hydro_missing_spec", ["hydro", "{tmp}/no_such_spec.json"], ["no_such_spec.json"])
# --duration is applied as simulation.duration_s: naming that field and the way out is enough.
cli("cli_run_duration_1e12", ["run", SCENE_DECAY, "--duration", "1e12", "--out", "{out}", "--quiet"],
    ["duration_s", "--allow-large"])
cli("cli_run_set_duration_1e12",
    ["run", SCENE_DECAY, "--set", "simulation.duration_s=1e12", "--out", "{out}", "--quiet"],
    ["simulation.duration_s"])
cli("cli_run_set_dt_tiny",
    ["run", SCENE_DECAY, "--set", "simulation.dt_s=1e-300", "--out", "{out}", "--quiet"],
    ["simulation.dt_s"])
cli("cli_run_set_unknown_path", ["run", SCENE_DECAY, "--set", "nosuch.path=3", "--out", "{out}", "--quiet"],
    ["nosuch.path"])
cli("cli_run_set_dt_abc", ["run", SCENE_DECAY, "--set", "simulation.dt_s=abc", "--out", "{out}", "--quiet"],
    ["simulation.dt_s"])
cli("cli_run_set_index_out_of_range",
    ["run", SCENE_DECAY, "--set", "vessels.5.id=x", "--out", "{out}", "--quiet"], ["vessels.5.id"])
cli("cli_run_out_is_a_file", ["run", SCENE_DECAY, "--duration", "1", "--out", "{tmp}/not_a_dir.txt", "--quiet"],
    ["--out", "not_a_dir.txt"], files={"not_a_dir.txt": "a regular file\n"})
cli("cli_gz_out_is_a_file", ["gz", SPEC_BARGE, "--out", "{tmp}/not_a_dir.txt"],
    ["--out", "not_a_dir.txt"], files={"not_a_dir.txt": "a regular file\n"})
cli("cli_rao_sweep_out_is_a_file", ["rao", SPEC_PX121, "--sweep", "--out", "{tmp}/not_a_dir.txt"],
    ["--out", "not_a_dir.txt"], files={"not_a_dir.txt": "a regular file\n"})


def main():
    path = os.path.join(HERE, "cases.json")
    with open(path, "w", encoding="utf-8") as f:
        f.write("[\n")
        for k, c in enumerate(cases):
            f.write("  " + json.dumps(c, ensure_ascii=True, allow_nan=False))
            f.write(",\n" if k + 1 < len(cases) else "\n")
        f.write("]\n")
    print(f"{len(cases)} cases written to {path}")


if __name__ == "__main__":
    main()
