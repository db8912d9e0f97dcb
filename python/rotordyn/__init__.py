"""rotordyn: rotordynamics of rotors on active magnetic bearings under thermal loads.

Python bindings of the Rust crate rotordyn (docs/python.md). SI units throughout (m, kg, N,
rad/s, s); degrees of freedom per node [x, y, z, θx, θy]; spin about +z.

- :class:`Model`: a rotor model from a model file (``Model.from_file``), TOML text
  (``Model.from_toml``) or a dict with the model file's schema (``Model.from_dict``), with the
  analyses ``statics``, ``modal``, ``campbell``, ``unbalance`` and ``transient``;
- :class:`Study`: a parameter study from a study file (grids, lists, seeded Monte Carlo), its
  cases run in Rust on every core; :func:`study_cases` runs a range of a study file's cases in
  one call, the per-task function of a process pool or a Dask cluster;
- :mod:`rotordyn.paper`: one case of the paper's Section 4 study (``run_case``);
- :class:`RotordynError`: the one exception, a ``ValueError`` carrying the crate's message.
"""

from rotordyn._rotordyn import Model, RotordynError, Study, __version__, study_cases
from rotordyn import paper

__all__ = ["Model", "RotordynError", "Study", "__version__", "paper", "study_cases"]
