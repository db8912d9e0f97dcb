"""rotordyn.paper.run_case against the Rust paper::study::run_case (the example paper_case)."""

import numpy as np
import pytest

import rotordyn

#: Shortened time responses keep the cases cheap: (revolutions, discard, steps per revolution).
SETTINGS = (8.0, 4.0, 256, 0.01)


@pytest.mark.parametrize("variant", ["paper", "exact"])
def test_run_case_equals_rust(paper_case, same, variant):
    revolutions, discard, steps, xi = SETTINGS
    py = rotordyn.paper.run_case(variant, 3.0, 838.0, 100.0, revolutions=revolutions,
                                 discard=discard, steps_per_revolution=steps, damping_ratio=xi)
    rs = paper_case(variant, 3.0, 838.0, 100.0, revolutions, discard, steps, xi)
    number = {k: np.array(v, dtype=float) for k, v in rs.items()
              if k not in ("least_damped.class", "sensitivity_zone")}
    for key in ["peak_to_peak", "orbit_centre", "dominant_frequency", "amplitude_1x",
                "ratio_1x", "harmonic_amplitude", "static_displacement"]:
        assert py[key].shape == (2,) and py[key].dtype == np.float64
        same(py[key], number[key], key)
    for key in ["exact_max_real_part", "sensitivity_peak", "sensitivity_peak_frequency",
                "max_rotor_temperature", "mean_rotor_temperature", "disk_thermal_moment"]:
        same(py[key], number[key][0], key)
    least = py["least_damped"]
    re, im = number["least_damped.eigenvalue"]
    same(least["eigenvalue"], complex(re, im), "least_damped.eigenvalue")
    same(least["damping_ratio"], number["least_damped.damping_ratio"][0], "ζ")
    assert least["class"] == " ".join(rs["least_damped.class"])
    assert str(py["sensitivity_zone"]) == rs["sensitivity_zone"][0]
    for key in ["times", "x", "y"]:
        same(py["history"][key], number[f"history.{key}"], f"history.{key}")
    if variant == "exact":
        same(py["frozen_peak_to_peak"], number["frozen_peak_to_peak"], "frozen_peak_to_peak")
        assert py["frozen"]["x"].shape == py["history"]["x"].shape
        assert py["sampled"] is not None and py["sampled_growth"] > 0.0
    else:
        assert py["frozen"] is None and py["frozen_peak_to_peak"] is None
    assert (py["variant"], py["bias_current"], py["speed"], py["ambient"]) == (
        variant, 3.0, 838.0, 100.0)
    assert isinstance(py["warnings"], list) and py["run_time"] > 0.0
