"""The paper study of Tang et al. (Section 4), one case at a time.

``run_case(variant, bias_current, speed, ambient)`` runs the crate's
``rotordyn::paper::study::run_case``: the thermal field of the AMB–rotor at the ambient, its
thermal load, the time response at the disk node, the harmonic steady state, the exact closed
loop's stability and the ISO 14839-3 sensitivity peak. It returns the case summary as a dict
(SI units) with the disk-node histories as numpy arrays.
"""

from rotordyn._rotordyn import run_paper_case as run_case

#: The model variants of ``run_case`` (rotordyn::paper::study::Variant).
VARIANTS = ("paper", "consistent", "exact", "nonlinear_thermal")

__all__ = ["run_case", "VARIANTS"]
