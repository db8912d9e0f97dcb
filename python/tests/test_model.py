"""Models from files, text and dicts; properties; pickling; the shapes and dtypes of results."""

import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import rotordyn
from conftest import REPO

JEFFCOTT = REPO / "examples" / "models" / "jeffcott_rotor.toml"

#: A Jeffcott rotor written as Python objects, with the model file's schema.
JEFFCOTT_DICT = {
    "name": "Jeffcott rotor",
    "beam_theory": "euler_bernoulli",
    "gravity": np.array([0.0, -9.80665, 0.0]),
    "material": [{"name": "steel", "density": 7850.0, "youngs_modulus": 200e9,
                  "poisson_ratio": 0.3}],
    "shaft": [{"length": 0.5, "outer_diameter": 0.02, "elements": 10, "material": "steel"}],
    "disk": [{"node": 5, "mass": 6.0, "polar_inertia": 0.03, "diametral_inertia": 0.0153125}],
    "linear_bearing": [
        {"node": n, "kxx": 2e6, "kyy": 2e6, "cxx": 200.0, "cyy": 200.0} for n in (0, 10)
    ],
    "constraint": [{"node": 0, "dofs": ["z"]}],
    "description": None,  # left out
}


def test_from_file_and_properties(paper_rotor):
    m = paper_rotor
    assert (m.name, m.n_nodes, m.n_dofs) == ("paper rotor", 16, 80)
    z = m.node_positions
    assert z.dtype == np.float64 and z.shape == (16,)
    assert z[0] == 0.0 and abs(z[-1] - 0.2) < 1e-12 and np.all(np.diff(z) > 0)
    assert m.disk_nodes.tolist() == [7] and m.disk_nodes.dtype == np.int64
    assert m.support_nodes.tolist() == [4, 9]
    assert m.gravity.tolist() == [0.0, -10.0, 0.0]
    assert m.total_mass > 4.8
    assert "16 nodes" in repr(m)


def test_from_toml_equals_from_file():
    a = rotordyn.Model.from_file(JEFFCOTT)
    b = rotordyn.Model.from_toml(JEFFCOTT.read_text())
    assert a.to_toml() == b.to_toml()


def test_from_dict_round_trip(paper_rotor):
    d = paper_rotor.to_dict()
    assert isinstance(d, dict) and len(d["shaft"]) == 6
    again = rotordyn.Model.from_dict(d)
    assert again.to_toml() == paper_rotor.to_toml()
    np.testing.assert_array_equal(again.modal(838.0)["modes"]["eigenvalue"],
                                  paper_rotor.modal(838.0)["modes"]["eigenvalue"])


def test_from_dict_of_python_objects():
    file = rotordyn.Model.from_file(JEFFCOTT)
    built = rotordyn.Model.from_dict(JEFFCOTT_DICT)
    assert built.n_nodes == file.n_nodes == 11
    a, b = built.modal(300.0, modes=4), file.modal(300.0, modes=4)
    np.testing.assert_array_equal(a["modes"]["eigenvalue"], b["modes"]["eigenvalue"])
    np.testing.assert_array_equal(built.statics()["displacements"],
                                  file.statics()["displacements"])


def test_varying_a_parameter_through_the_dict():
    d = rotordyn.Model.from_file(JEFFCOTT).to_dict()
    base = rotordyn.Model.from_dict(d).modal(0.0, modes=1)["modes"]["natural_frequency"][0]
    for bearing in d["linear_bearing"]:
        bearing["kxx"] *= 4.0
        bearing["kyy"] *= 4.0
    stiffer = rotordyn.Model.from_dict(d).modal(0.0, modes=1)["modes"]["natural_frequency"][0]
    assert stiffer > base


def test_pickle(paper_rotor):
    again = pickle.loads(pickle.dumps(paper_rotor))
    assert isinstance(again, rotordyn.Model)
    np.testing.assert_array_equal(again.statics()["displacements"],
                                  paper_rotor.statics()["displacements"])


def test_modal_shapes_and_dtypes(paper_rotor):
    r = paper_rotor.modal(838.0, modes=6)
    modes = r["modes"]
    assert modes["eigenvalue"].dtype == np.complex128 and modes["eigenvalue"].shape == (6,)
    assert modes["shape"].dtype == np.complex128 and modes["shape"].shape == (6, 80)
    for key in ["damped_frequency", "natural_frequency", "damping_ratio", "log_dec",
                "whirl_ratio", "support_frequency", "residual"]:
        assert modes[key].dtype == np.float64 and modes[key].shape == (6,), key
    assert modes["whirl"][0] in {"forward", "backward", "mixed"}
    assert r["overdamped"].dtype == np.float64
    assert isinstance(r["stability"]["stable"], bool)
    assert r["compute_time"] > 0.0


def test_campbell_shapes(paper_rotor):
    r = paper_rotor.campbell([0.0, 500.0, 1000.0], modes=3, orders=(1.0,))
    assert r["branches"]["damped_frequency"].shape == (3, 3)
    assert r["stable"].dtype == np.bool_ and r["stable"].shape == (3,)
    cs = r["critical_speeds"]
    assert cs["branch"].dtype == np.int64 and cs["refined"].dtype == np.bool_
    assert len(cs["whirl"]) == len(cs["speed"])


def test_statics_shapes(paper_rotor):
    r = paper_rotor.statics()
    assert r["displacements"].shape == (16, 5) and r["support_forces"].shape == (2, 2)
    # The magnetic bearings carry the weight.
    assert abs(r["support_forces"][:, 1].sum() - 10.0 * paper_rotor.total_mass) < 1e-9


def test_unbalance_shapes(paper_rotor):
    r = paper_rotor.unbalance(np.linspace(100, 1000, 5))
    assert r["x"].dtype == np.complex128 and r["x"].shape == (5, 16)
    assert r["orbit"]["major"].shape == (5, 16) and r["report"] is None
    r = paper_rotor.unbalance([100.0, 500.0, 900.0], nodes=[7], probes=[[7, 45.0]])
    assert r["x"].shape == (3, 1)
    probe = r["report"]["probes"][0]
    assert probe["reading"].dtype == np.complex128 and probe["amplitude"].shape == (3,)


def test_transient_shapes(paper_rotor):
    r = paper_rotor.transient(838.0, 2, nodes=[7, 4], steps_per_rev=64, dynamics="frozen",
                              decimation=2)
    n = r["sample_count"]
    assert r["times"].shape == (n,) and r["x"].shape == (2, n) and r["y"].shape == (2, n)
    assert r["nodes"].tolist() == [7, 4] and r["orbit"]["centre"].shape == (2, 2)
    assert r["spectrum"]["x"]["amplitude_1x"].shape == (2,)
    assert r["discarded_revolutions"] == 1.0


def test_threads_give_the_same_results(paper_rotor):
    """The GIL is released in Rust: concurrent calls on one model are safe and equal."""
    speeds = [0.0, 300.0, 600.0, 900.0]
    with ThreadPoolExecutor(2) as pool:
        threaded = list(pool.map(lambda w: paper_rotor.modal(w)["modes"]["eigenvalue"], speeds))
    for w, eigenvalues in zip(speeds, threaded):
        np.testing.assert_array_equal(eigenvalues, paper_rotor.modal(w)["modes"]["eigenvalue"])


def test_version():
    assert rotordyn.__version__ == "0.1.0"
    assert issubclass(rotordyn.RotordynError, ValueError)


@pytest.mark.parametrize("variant", rotordyn.paper.VARIANTS)
def test_paper_variants_are_known(variant):
    with pytest.raises(rotordyn.RotordynError) as e:
        rotordyn.paper.run_case(variant, 3.0, 838.0, 100.0, revolutions=0.0)
    assert e.value.kind != "argument"  # the variant is known; the revolutions are not valid
