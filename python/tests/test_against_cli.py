"""The bindings against an independent Rust path, the CLI `rotordyn` (its JSON), on every
shipped model (examples/models/*.toml): every number equal to 1e-12 relative."""

import numpy as np
import pytest

import rotordyn
from conftest import MODELS

#: A running speed per model [rad/s] and the transient's support dynamics (the AMB rotors'
#: exact closed loop is unstable, errata E14: the paper's frozen coefficients there).
SETTINGS = {
    "jeffcott_rotor": (300.0, "exact"),
    "overhung_rotor": (1000.0, "frozen"),
    "paper_rotor": (838.0, "frozen"),
    "simply_supported_shaft": (300.0, "exact"),
}


@pytest.fixture(params=MODELS, ids=lambda p: p.stem, scope="module")
def case(request):
    path = request.param
    return path, rotordyn.Model.from_file(path), *SETTINGS[path.stem]


def test_static(case, cli, same):
    path, model, _, _ = case
    py, rs = model.statics(), cli("static", path)
    assert py["support_model"] == rs["support_model"] == "consistent"
    same(py["total_mass"], rs["total_mass"], "total_mass")
    same(py["gravity"], rs["gravity"], "gravity")
    nodes = rs["nodes"]
    same(py["z"], [n["z"] for n in nodes], "z")
    keys = ["x", "y", "axial", "theta_x", "theta_y"]
    same(py["displacements"], [[n[k] for k in keys] for n in nodes], "displacements")
    forces = rs["support_forces"]
    same(py["support_forces"], np.reshape([[f["fx"], f["fy"]] for f in forces], (-1, 2)),
         "support_forces")
    assert list(py["support_nodes"]) == [f["node"] for f in forces]
    assert list(py["sensor_nodes"]) == [f["sensor_node"] for f in forces]
    reactions = rs["constraint_reactions"]
    assert list(py["constraint_reactions"]["node"]) == [r["node"] for r in reactions]
    assert py["constraint_reactions"]["dof"] == [r["dof"] for r in reactions]
    same(py["constraint_reactions"]["value"], [r["value"] for r in reactions], "reactions")
    same(py["condition"], rs["condition"], "condition")


def test_static_frozen(cli, same, paper_rotor):
    path = MODELS[[p.stem for p in MODELS].index("paper_rotor")]
    py, rs = paper_rotor.statics(frozen_at=838.0), cli("static", path, "--frozen-at", 838)
    assert py["support_model"] == "frozen_at" and py["frozen_at"] == rs["frozen_at"] == 838.0
    same(py["displacements"][:, 1], [n["y"] for n in rs["nodes"]], "frozen sag")


def compare_modes(py, rs, what, same):
    assert len(py["damped_frequency"]) == len(rs)
    for key in ["damped_frequency", "natural_frequency", "damping_ratio", "log_dec",
                "whirl_ratio", "support_frequency", "residual"]:
        same(py[key], [m[key] for m in rs], f"{what}.{key}")
    assert py["whirl"] == [m["whirl"] for m in rs]


@pytest.mark.parametrize("policy", ["exact", "running-speed"])
def test_modal(case, cli, same, policy):
    path, model, speed, _ = case
    py = model.modal(speed, modes=6, policy=policy)
    rs = cli("modal", path, "--speed", speed, "--modes", 6, "--policy", policy)
    assert (py["speed"], py["policy"], py["solver"]) == (rs["speed"], rs["policy"], rs["solver"])
    compare_modes(py["modes"], rs["modes"], "modes", same)
    compare_modes(py["heavily_damped"], rs["heavily_damped"], "heavily_damped", same)
    same(py["overdamped"], rs["overdamped"], "overdamped")
    stability = rs["stability"]
    for key in ["stable", "least_damped", "complete", "reliable"]:
        assert py["stability"][key] == stability[key], key
    for key in ["max_real_part", "residual"]:
        same(py["stability"][key], stability[key], f"stability.{key}")
    # The Rust eigenvalue is what the frequencies are made of.
    same(py["modes"]["eigenvalue"].imag, py["modes"]["damped_frequency"], "Im λ")


def test_campbell(case, cli, same):
    path, model, _, _ = case
    speeds = np.linspace(0.0, 3000.0, 4)
    py = model.campbell(speeds, modes=2, orders=[1, 2])
    rs = cli("campbell", path, "--speeds", "0:3000:4", "--modes", 2, "--order", 1, "--order", 2)
    same(py["speeds"], rs["speeds"], "speeds")
    same(py["orders"], rs["orders"], "orders")
    branches = rs["branches"]
    assert py["branches"]["whirl"] == [b["whirl"] for b in branches]
    assert py["branches"]["whirl_per_speed"] == [b["whirl_per_speed"] for b in branches]
    for key in ["damped_frequency", "log_dec", "damping_ratio", "whirl_ratio"]:
        same(py["branches"][key], [b[key] for b in branches], f"branches.{key}")
    critical = rs["critical_speeds"]
    pc = py["critical_speeds"]
    assert list(pc["branch"]) == [c["branch"] for c in critical]
    assert pc["whirl"] == [c["whirl"] for c in critical]
    assert list(pc["refined"]) == [c["refined"] for c in critical]
    for key in ["order", "speed", "frequency", "whirl_ratio", "accuracy"]:
        same(pc[key], [c[key] for c in critical], f"critical_speeds.{key}")
    assert py["stability_threshold"] == rs["stability_threshold"]
    assert list(py["stable"]) == rs["stable"]
    same(py["max_real_part"], rs["max_real_part"], "max_real_part")


def test_unbalance(case, cli, same):
    path, model, _, _ = case
    speeds = np.linspace(100.0, 3000.0, 30)
    if "unbalance" not in model.to_dict():
        with pytest.raises(rotordyn.RotordynError, match=r"no \[\[unbalance\]\]"):
            model.unbalance(speeds)
        return
    disk = int(model.disk_nodes[0])
    nodes = sorted({disk, *model.support_nodes.tolist()})
    probes = [(disk, 0.0), (disk, 90.0)]
    py = model.unbalance(speeds, nodes=nodes, probes=probes, operating=(1000.0, 1500.0))
    args = ["unbalance", path, "--speeds", "100:3000:30", "--operating", "1000:1500"]
    args += [a for n in nodes for a in ("--node", n)]
    args += [a for node, angle in probes for a in ("--probe", f"{node}:{angle}")]
    rs = cli(*args)
    same(py["speeds"], rs["speeds"], "speeds")
    assert list(py["unbalances"]["node"]) == [u["node"] for u in rs["unbalances"]]
    same(py["unbalances"]["magnitude"], [u["magnitude"] for u in rs["unbalances"]], "magnitude")
    if rs["damping"] is None:
        assert py["damping"] is None
    else:
        for key in ["eta", "beta"]:
            same(py["damping"][key], rs["damping"][key], f"damping.{key}")
        assert py["damping"]["basis"] == rs["damping"]["basis"]
    assert list(py["nodes"]) == [n["node"] for n in rs["nodes"]]
    for k, node in enumerate(rs["nodes"]):
        for d in ["x", "y"]:
            same(np.abs(py[d][:, k]), node[d]["amplitude"], f"{d}.amplitude")
            same(np.angle(py[d][:, k]), node[d]["phase"], f"{d}.phase")
        for key in ["major", "minor", "orientation", "forward_radius", "backward_radius"]:
            same(py["orbit"][key][:, k], node["orbit"][key], f"orbit.{key}")
        assert [w[k] for w in py["orbit"]["whirl"]] == node["orbit"]["whirl"]
    report = rs["report"]
    same(py["report"]["operating_range"], report["operating_range"], "operating_range")
    for p, r in zip(py["report"]["probes"], report["probes"], strict=True):
        assert p["node"] == r["node"]
        for key in ["angle", "amplitude", "peak_to_peak", "phase_lag"]:
            same(p[key], r[key], f"probe.{key}")
        assert len(p["peaks"]) == len(r["peaks"])
        for a, b in zip(p["peaks"], r["peaks"]):
            for key in ["speed", "amplitude", "peak_to_peak", "phase_lag"]:
                same(a[key], b[key], f"peak.{key}")
            for side in ["lower_half_power", "upper_half_power"]:
                assert a[side]["status"] == b[side]["status"]
                same(np.nan if a[side]["speed"] is None else a[side]["speed"],
                     np.nan if b[side]["speed"] is None else b[side]["speed"], side)
            assert (a["amplification_factor"] is None) == (b["amplification_factor"] is None)
            if a["amplification_factor"] is not None:
                same(a["amplification_factor"], b["amplification_factor"], "AF")
            if b["separation_margin"] is not None:
                for key in ["reference_speed", "actual_percent"]:
                    same(a["separation_margin"][key], b["separation_margin"][key], key)
                for key in ["side", "required", "pass"]:
                    assert a["separation_margin"][key] == b["separation_margin"][key]


def test_transient(case, cli, same):
    path, model, speed, dynamics = case
    nodes = list(range(0, model.n_nodes, 3))
    py = model.transient(speed, 4, nodes=nodes, dynamics=dynamics, steps_per_rev=256)
    args = ["transient", path, "--speed", speed, "--revolutions", 4, "--dynamics", dynamics,
            "--steps-per-rev", 256, "--samples"]
    rs = cli(*args, *[a for n in nodes for a in ("--node", n)])
    for key in ["time_step", "sample_interval", "revolutions", "discarded_revolutions",
                "frequency_resolution"]:
        same(py[key], rs[key], key)
    for key in ["steps_per_revolution", "decimation", "dynamics", "static", "start",
                "sample_count"]:
        assert py[key] == rs[key], key
    same(py["times"], rs["times"], "times")
    assert list(py["nodes"]) == [n["node"] for n in rs["nodes"]]
    for k, node in enumerate(rs["nodes"]):
        same(py["x"][k], node["samples"]["x"], "x")
        same(py["y"][k], node["samples"]["y"], "y")
        same(py["static_displacement"][k], node["static_displacement"], "static")
        same(py["orbit"]["centre"][k], node["orbit"]["centre"], "centre")
        same(py["orbit"]["peak_to_peak"][k], node["orbit"]["peak_to_peak"], "peak_to_peak")
        same(py["orbit"]["max_radius"][k], node["orbit"]["max_radius"], "max_radius")
        for d in ["x", "y"]:
            s, r = py["spectrum"][d], node[d]
            dominant = r["dominant"] or {}
            same(s["dominant_frequency"][k], dominant.get("frequency", np.nan), "dominant")
            same(s["interpolated_frequency"][k], dominant.get("interpolated_frequency", np.nan),
                 "interpolated")
            same(s["dominant_amplitude"][k], dominant.get("amplitude", np.nan), "amplitude")
            same(s["amplitude_1x"][k], np.nan if r["amplitude_1x"] is None
                 else r["amplitude_1x"], "amplitude_1x")
            same(s["ratio_1x"][k], np.nan if r["ratio_1x"] is None else r["ratio_1x"], "ratio")
