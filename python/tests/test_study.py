"""rotordyn.Study against the CLI `rotordyn study` (its CSV): equal to 1e-12 relative; the
partition of the cases does not change the rows; errors of study files."""

import csv
import pickle
import subprocess

import numpy as np
import pytest

import rotordyn
from conftest import REPO

SPECS = {
    "paper_rotor_monte_carlo": (REPO / "examples" / "studies" / "paper_rotor_monte_carlo.toml", 3),
    "monte_carlo": (REPO / "python" / "examples" / "monte_carlo.toml", 12),
}


def cli_table(cli_path, spec, n_cases, out):
    """The CLI's table of cases 0..n_cases as {column: list of str}."""
    subprocess.run([cli_path, "study", spec, "--cases", f"0:{n_cases}", "--out", out,
                    "--quiet"], check=True, capture_output=True)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[j] for r in rows[1:]] for j, name in enumerate(rows[0])}


@pytest.mark.parametrize("name", SPECS)
def test_study_equals_cli(name, cli, same, tmp_path):
    path, n_cases = SPECS[name]
    study = rotordyn.Study.from_file(path)
    py = study.run(0, n_cases)
    rs = cli_table(cli.binary, path, n_cases, tmp_path / "table.csv")
    assert list(py) == list(rs) == ["case", *study.parameter_names, *study.output_names, "error"]
    assert py["case"].dtype == np.int64 and py["case"].tolist() == [int(c) for c in rs["case"]]
    assert py["error"] == rs["error"]
    for column in [*study.parameter_names, *study.output_names]:
        assert py[column].dtype == np.float64
        same(py[column], [float(v) if v else np.nan for v in rs[column]], column)


def test_partitions_and_cases_agree():
    path, _ = SPECS["monte_carlo"]
    study = rotordyn.Study.from_file(path)
    whole = study.run(0, 6, threads=2)
    parts = [study.run(0, 1, threads=1), rotordyn.study_cases(path, 1, 4), study.run(4, 6)]
    for column, values in whole.items():
        joined = [v for p in parts for v in list(p[column])]
        assert list(values) == joined, column
    one = study.case(4)
    assert one["case"] == 4 and one["error"] is None
    assert list(one["values"]) == study.parameter_names
    assert [one["values"][p] for p in study.parameter_names] == [whole[p][4] for p in
                                                                  study.parameter_names]
    assert [one["outputs"][o] for o in study.output_names] == [whole[o][4] for o in
                                                                study.output_names]


def test_study_properties_and_pickle():
    path, _ = SPECS["monte_carlo"]
    study = rotordyn.Study.from_file(path)
    assert study.n_cases == 10_000 and study.name == "paper rotor AMB Monte Carlo"
    assert study.parameter_names == ["kp_factor_a", "kp_factor_b", "kd_factor", "air_gap_factor"]
    assert study.output_names[:2] == ["damped_frequency_1@100", "log_dec_1@100"]
    again = pickle.loads(pickle.dumps(study))
    a, b = again.case(3), study.case(3)
    assert a.pop("compute_time") > 0.0 and b.pop("compute_time") > 0.0
    assert a == b
    assert pickle.loads(pickle.dumps(rotordyn.study_cases)) is rotordyn.study_cases


def test_bad_study_file_names_entry_and_line():
    text = (SPECS["monte_carlo"][0]).read_text().replace("std = 0.05", "std = -0.05", 1)
    with pytest.raises(rotordyn.RotordynError, match=r"parameter\[0\]") as e:
        rotordyn.Study.from_toml(text, REPO / "python" / "examples")
    assert e.value.kind == "study_file" and e.value.line > 0 and e.value.column > 0
    assert e.value.detail.startswith("parameter[0]")


def test_bad_ranges_and_missing_files(tmp_path):
    path, _ = SPECS["monte_carlo"]
    study = rotordyn.Study.from_file(path)
    with pytest.raises(rotordyn.RotordynError, match="study case range"):
        study.run(0, 10_001)
    with pytest.raises(IndexError, match="out of range"):
        study.case(study.n_cases)
    with pytest.raises(rotordyn.RotordynError) as e:
        rotordyn.Study.from_file(tmp_path / "missing.toml")
    assert e.value.kind == "io"
    with pytest.raises(rotordyn.RotordynError) as e:
        rotordyn.Study.from_toml(path.read_text(), tmp_path)  # its model is not there
    assert e.value.kind in {"io", "study_file"}


def test_threads_share_a_study():
    from concurrent.futures import ThreadPoolExecutor

    path, _ = SPECS["monte_carlo"]
    study = rotordyn.Study.from_file(path)
    reference = study.run(0, 4, threads=1)
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda _: study.run(0, 4, threads=1), range(2)))
    for result in results:
        for column, values in reference.items():
            assert list(result[column]) == list(values), column
