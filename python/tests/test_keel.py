"""keel from Python against the command line and the library (issue 12)."""

import csv
import json
import os
import subprocess

import numpy as np
import pytest

import keel

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PX121 = os.path.join(ROOT, "specs", "vesseljs", "PX121.json")
KEEL = os.environ.get("KEEL_BIN", os.path.join(ROOT, "target", "release", "keel"))


def cli(*args):
    out = subprocess.run([KEEL, *args], capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_numbers_equal_the_command_lines_json():
    ship = keel.load_ship(PX121)
    # Both come from the same report: equal to the last digit of the JSON.
    assert ship.floating_condition() == json.loads(cli("hydro", PX121, "--json"))
    assert ship.hydrostatics(5.0, heel_deg=3.0) == json.loads(
        cli("hydro", PX121, "--draft", "5", "--heel-deg", "3", "--json"))
    assert keel.rao(ship, 8.0, 150.0) == json.loads(
        cli("rao", PX121, "--period", "8", "--heading", "150", "--json"))
    gz = ship.gz(max_heel_deg=40, step_deg=2)
    assert gz["heel_deg"][0] == 0.0 and gz["heel_deg"][-1] == pytest.approx(40.0)
    assert gz["gz_m"].shape == gz["heel_deg"].shape
    w = ship.weights()
    assert w["mass_kg"] == pytest.approx(ship.floating_condition()["displacement_kg"], rel=1e-3) \
        if "displacement_kg" in ship.floating_condition() else w["mass_kg"] > 0


def test_a_runs_arrays_equal_timeseries_csv(tmp_path):
    scene = os.path.join(ROOT, "scenes", "aframe_lift.json")
    out = tmp_path / "run"
    cli("run", scene, "--duration", "5", "--out", str(out), "--quiet")
    result = keel.run(keel.Scene.from_file(scene), duration_s=5)
    with open(out / "timeseries.csv") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert [n for n, _ in result.channels] == header
    # timeseries.csv holds 6 decimals.
    np.testing.assert_allclose(result.data, data, rtol=0, atol=5e-7 * np.maximum(1, np.abs(data)).max())
    assert result.summary["loads"]["load"]["static_tension_n"] == pytest.approx(5000 * 9.81)
    assert result["load.tension_n"].shape == result.time.shape
    df = result.to_pandas()
    assert list(df.columns) == header


def test_a_python_controller_changes_the_result():
    scene = keel.Scene.from_file(os.path.join(ROOT, "scenes", "aframe_lift.json")).set(
        "environment.waves", None)
    free = keel.Simulation(scene)
    driven = keel.Simulation(scene)
    for _ in range(500):
        free.step()
        # A controller: pay out to 6 m once the run is under way.
        if driven.t >= 1.0:
            driven.set_rope_length("load", 6.0)
        driven.step()
    assert free.loads()[0]["rope_length_m"] == pytest.approx(4.0)
    paid = driven.loads()[0]["rope_length_m"]
    assert 4.5 < paid <= 6.0 + 1e-9
    # The load is lower by the paid-out length.
    dz = free.state()["load.z_m"] - driven.state()["load.z_m"]
    assert dz == pytest.approx(paid - 4.0, abs=0.05)


def test_waves_set_from_python_move_the_ship():
    scene = keel.Scene.from_file(os.path.join(ROOT, "scenes", "barge_free_decay.json")).set(
        "vessels.0.initial", {"heave_m": 0, "roll_deg": 0, "pitch_deg": 0})
    sim = keel.Simulation(scene)
    sim.step(200)
    calm = abs(sim.state()["barge.heave_m"])
    sim.set_waves(0.5, period_s=6.0, heading_deg=90)
    heave = []
    for _ in range(1000):
        sim.step()
        heave.append(sim.state()["barge.heave_m"])
    # Still water keeps it at rest; a 0.5 m beam wave heaves it by a sizeable fraction of that.
    assert calm < 1e-3
    assert 0.1 < (max(heave) - min(heave)) / 2 < 1.0
    with pytest.raises(keel.InputError):
        sim.set_waves(0.5, period_s=-1)


def test_errors_are_exceptions_with_their_fields(tmp_path):
    bad = tmp_path / "bad.json"
    spec = json.load(open(PX121))
    spec["structure"]["hull"]["attributes"]["LOA"] = "long"
    bad.write_text(json.dumps(spec))
    with pytest.raises(keel.InputError) as e:
        keel.load_ship(bad)
    assert e.value.file == str(bad) and "LOA" in e.value.path
    with pytest.raises(keel.InputError) as e:
        keel.Scene.from_file(os.path.join(ROOT, "scenes", "aframe_lift.json")).set("simulation.dt_s", -1)
    assert e.value.path == "simulation.dt_s"
    # A run that diverges: far too little mass for the hull's buoyancy.
    scene = keel.Scene.from_file(os.path.join(ROOT, "scenes", "barge_free_decay.json")).set(
        "vessels.0.damping", {"heave_ratio": 0, "roll_ratio": 0, "pitch_ratio": 0}).set(
        "simulation.engine.max_speed_m_s", 0.01)
    with pytest.raises(keel.SimulationError) as e:
        keel.run(scene, duration_s=20)
    assert e.value.time_s is not None and e.value.time_s > 0
    assert e.value.body and e.value.body.startswith("vessel")


def test_a_sweep_on_a_dask_cluster_equals_the_local_run():
    distributed = pytest.importorskip("dask.distributed")
    path = os.path.join(ROOT, "tests", "data", "sweep", "heave_sweep.json")
    local = keel.sweep(path, jobs=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = keel.sweep(path, client=client)
    assert local.equals(remote)
    assert len(local) == 18 and "heave_pass" in local.columns
