"""Per-call overhead of the Python bindings against the Rust computation (not a test).

A case is the modal analysis of the paper rotor at 5 speeds: 5 calls of ``Model.modal``, and
one call of ``Study.case`` of python/examples/monte_carlo.toml (the same 5 speeds).
Each call reports the wall-clock time of the Rust computation, measured in Rust with
``std::time::Instant`` around the library call (``compute_time``); the overhead of a call is
its Python wall time (``time.perf_counter`` around the call: argument parsing, the GIL
release, building the numpy arrays and dicts of the result) minus that Rust time. Many
repetitions; medians.

    python python/benches/overhead.py [--repetitions N]

The ratio depends on the build: a dev build (CI's) makes the Rust side slower and the ratio
smaller than a release build (``pip install ./python``) does.
"""

import argparse
import pathlib
import statistics
import time

import rotordyn

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPEEDS = [100.0, 400.0, 838.0, 1200.0, 1600.0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repetitions", type=int, default=200, help="cases timed (default 200)")
    parser.add_argument("--modes", type=int, default=12, help="modes per analysis (default 12)")
    args = parser.parse_args()
    model = rotordyn.Model.from_file(ROOT / "examples" / "models" / "paper_rotor.toml")
    for w in SPEEDS:  # warm-up: caches, numpy's first arrays
        model.modal(w, modes=args.modes)
    calls, cases = [], []
    for _ in range(args.repetitions):
        case_wall = case_rust = 0.0
        for w in SPEEDS:
            started = time.perf_counter()
            result = model.modal(w, modes=args.modes)
            wall = time.perf_counter() - started
            calls.append((wall, result["compute_time"]))
            case_wall += wall
            case_rust += result["compute_time"]
        cases.append((case_wall, case_rust))

    def report(what, samples):
        wall = statistics.median(w for w, _ in samples)
        rust = statistics.median(r for _, r in samples)
        overhead = statistics.median(w - r for w, r in samples)
        print(f"{what}: Python {wall * 1e3:9.4f} ms, Rust {rust * 1e3:9.4f} ms, overhead "
              f"{overhead * 1e6:8.2f} µs = {100 * overhead / rust:.3f} % of the Rust time")

    print(f"rotordyn {rotordyn.__version__}: modal analysis of the paper rotor "
          f"({args.modes} modes) at {len(SPEEDS)} speeds, {args.repetitions} repetitions, medians")
    report("Model.modal, per call", calls)
    report("Model.modal, per case (5 calls)", cases)

    study = rotordyn.Study.from_file(ROOT / "python" / "examples" / "monte_carlo.toml")
    study.case(0)
    studied = []
    for i in range(args.repetitions):
        started = time.perf_counter()
        result = study.case(i)
        studied.append((time.perf_counter() - started, result["compute_time"]))
    report("Study.case (5 speeds), per case", studied)


if __name__ == "__main__":
    main()
