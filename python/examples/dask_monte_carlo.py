"""A 10 000-case Monte Carlo study of the paper rotor's magnetic bearings on a Dask cluster.

The study is python/examples/monte_carlo.toml, a study file of the crate (docs/studies.md):
the proportional gain kp of each AMB, their derivative gain kd and their air gap scattered
around the nominal values, and per case the damped modes of the exact closed loop at 5 speeds
(frequencies and log decrements). Case i depends only on the file's seed and i, so any
partition of the cases into tasks gives the rows of the whole study.

The cases are mapped in batches over a `dask.distributed` cluster with the bindings' per-task
function ``rotordyn.study_cases(spec, start, stop)``: a LocalCluster on this machine by
default, or the scheduler at --scheduler (docs/cluster.md: SLURM, Kubernetes; the workers need
rotordyn installed and the study file and its model at the same path). The rows are gathered
into a pandas DataFrame in case order and written as CSV (the columns of `rotordyn study`).

    python python/examples/dask_monte_carlo.py [--cases 10000] [--batch 100] [--workers 2]
        [--scheduler tcp://HOST:8786] [--spec FILE] [--out target/monte_carlo.csv]
"""

import argparse
import pathlib
import time

import pandas as pd

import rotordyn

HERE = pathlib.Path(__file__).resolve().parent
SPEC = HERE / "monte_carlo.toml"


def batches(n_cases, batch):
    """The (start, stop) ranges of `batch` cases that cover cases 0..n_cases."""
    return [(start, min(start + batch, n_cases)) for start in range(0, n_cases, batch)]


def run_on(client, spec, n_cases, batch=100):
    """Cases 0..n_cases of the study file `spec` mapped over the Dask cluster of `client`,
    `batch` cases per task, as one DataFrame in case order."""
    ranges = batches(n_cases, batch)
    futures = client.map(rotordyn.study_cases, [str(spec)] * len(ranges),
                         [a for a, _ in ranges], [b for _, b in ranges], pure=False)
    parts = client.gather(futures)
    return pd.concat([pd.DataFrame(p) for p in parts], ignore_index=True)


def run_local(spec, n_cases):
    """The same cases in this process, on every core, without Dask (the test's reference)."""
    return pd.DataFrame(rotordyn.Study.from_file(spec).run(0, n_cases))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", type=pathlib.Path, default=SPEC,
                        help="study file (python/examples/monte_carlo.toml)")
    parser.add_argument("--cases", type=int, default=10_000,
                        help="run cases 0..CASES of the study (10000, all of the default's)")
    parser.add_argument("--batch", type=int, default=100, help="cases per Dask task (100)")
    parser.add_argument("--workers", type=int, default=2,
                        help="worker processes of the LocalCluster (2)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler instead of a "
                        "LocalCluster, e.g. tcp://10.0.0.1:8786")
    parser.add_argument("--out", type=pathlib.Path,
                        default=HERE.parents[1] / "target" / "monte_carlo.csv",
                        help="CSV file of the table (target/monte_carlo.csv)")
    args = parser.parse_args()

    from dask.distributed import Client, LocalCluster

    study = rotordyn.Study.from_file(args.spec)  # checks the file before any task is sent
    n_cases = min(args.cases, study.n_cases)
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1))
    print(f"{study}: cases 0..{n_cases} on {client}")
    started = time.perf_counter()
    df = run_on(client, args.spec.resolve(), n_cases, batch=args.batch)
    elapsed = time.perf_counter() - started
    client.close()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(args.out, index=False)
    failed = (df["error"] != "").sum()
    print(f"{len(df)} cases ({failed} failed) in {elapsed:.1f} s "
          f"({len(df) / elapsed:.1f} cases/s), written to {args.out}")
    for column in ["damped_frequency_1@838", "log_dec_1@838"]:
        values = df[column]
        print(f"  {column}: mean {values.mean():.4g}, std {values.std():.3g}, "
              f"5-95 % {values.quantile(0.05):.4g} .. {values.quantile(0.95):.4g}")


if __name__ == "__main__":
    main()
