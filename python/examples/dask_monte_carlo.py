"""A Monte Carlo study of the paper rotor's magnetic bearings on a Dask cluster.

Each case draws the proportional gain kp of both AMB controllers and their air gaps from normal
distributions (kp ~ N(0.6, 5 %), δ0 ~ N(0.3 mm, 2 %), independently per bearing) and runs the
damped modal analysis of the exact closed loop at 5 speeds; a row of the table holds the case's
parameters and, per speed, the lowest mode's damped frequency and damping ratio and the largest
real part of all eigenvalues. Case i depends only on the seed and i (numpy's generator seeded
with (seed, i)), so any partition of the cases into tasks gives the same rows.

The cases are mapped in batches over a `dask.distributed` cluster: a LocalCluster on this
machine by default, or the scheduler at --scheduler (docs/cluster.md: SLURM, Kubernetes). The
rows are gathered into a pandas DataFrame in case order and written as CSV.

    python python/examples/dask_monte_carlo.py [--cases 10000] [--batch 50] [--workers 2]
        [--scheduler tcp://HOST:8786] [--seed 2026] [--out target/monte_carlo.csv]
"""

import argparse
import functools
import pathlib
import time

import numpy as np
import pandas as pd

import rotordyn

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODEL = ROOT / "examples" / "models" / "paper_rotor.toml"
#: Spin speeds of every case [rad/s].
SPEEDS = (0.0, 400.0, 838.0, 1200.0, 1600.0)
#: Means and relative standard deviations of the varied parameters.
KP, KP_SPREAD = 0.6, 0.05
AIR_GAP, AIR_GAP_SPREAD = 3e-4, 0.02


@functools.lru_cache(maxsize=4)
def _base(model_text):
    """The base model as a dict (parsed once per worker process)."""
    return rotordyn.Model.from_toml(model_text).to_dict()


def sample(seed, i):
    """The parameters of case i: kp and the air gap of each of the two bearings."""
    rng = np.random.default_rng([seed, i])
    kp = KP * (1.0 + KP_SPREAD * rng.standard_normal(2))
    gap = AIR_GAP * (1.0 + AIR_GAP_SPREAD * rng.standard_normal(2))
    return {"kp_0": kp[0], "kp_1": kp[1], "air_gap_0": gap[0], "air_gap_1": gap[1]}


def run_case(model_text, seed, i):
    """Case i as a row (a dict); a case the crate rejects keeps its error, NaN outputs."""
    params = sample(seed, i)
    row = {"case": i, **params, "error": ""}
    d = _base(model_text)
    bearings = [dict(b, controller=dict(b["controller"]), actuator=dict(b["actuator"]))
                for b in d["magnetic_bearing"]]
    for k, b in enumerate(bearings):
        b["controller"]["kp"] = params[f"kp_{k}"]
        b["actuator"]["air_gap"] = params[f"air_gap_{k}"]
    try:
        model = rotordyn.Model.from_dict({**d, "magnetic_bearing": bearings})
        for w in SPEEDS:
            modal = model.modal(w, modes=4)
            row[f"frequency_{w:g}"] = modal["modes"]["damped_frequency"][0]
            row[f"damping_ratio_{w:g}"] = modal["modes"]["damping_ratio"][0]
            row[f"max_real_part_{w:g}"] = modal["stability"]["max_real_part"]
    except rotordyn.RotordynError as e:
        row["error"] = str(e)
    return row


def run_batch(model_text, seed, start, stop):
    """Cases start..stop (stop excluded) as rows: one Dask task."""
    return [run_case(model_text, seed, i) for i in range(start, stop)]


def table(rows):
    """The rows as a DataFrame in case order, the outputs NaN where a case failed."""
    return pd.DataFrame(rows).sort_values("case", ignore_index=True)


def run_local(text, n_cases, seed=2026, batch=50):
    """The study of the model `text` in this process, without Dask (the test's reference)."""
    return table(r for start in range(0, n_cases, batch)
                 for r in run_batch(text, seed, start, min(start + batch, n_cases)))


def run_on(client, text, n_cases, seed=2026, batch=50):
    """The study of the model `text` mapped over the Dask cluster of `client`, `batch` cases
    per task."""
    starts = list(range(0, n_cases, batch))
    stops = [min(s + batch, n_cases) for s in starts]
    futures = client.map(run_batch, [text] * len(starts), [seed] * len(starts), starts, stops,
                         pure=False)
    return table(row for rows in client.gather(futures) for row in rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10_000, help="number of cases (10000)")
    parser.add_argument("--batch", type=int, default=50, help="cases per Dask task (50)")
    parser.add_argument("--seed", type=int, default=2026, help="random seed (2026)")
    parser.add_argument("--workers", type=int, default=2,
                        help="worker processes of the LocalCluster (2)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler instead of a "
                        "LocalCluster, e.g. tcp://10.0.0.1:8786")
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "target" / "monte_carlo.csv",
                        help="CSV file of the table (target/monte_carlo.csv)")
    args = parser.parse_args()

    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1,
                                     processes=True))
    print("dashboard:", client.dashboard_link)
    started = time.perf_counter()
    df = run_on(client, MODEL.read_text(), args.cases, seed=args.seed, batch=args.batch)
    elapsed = time.perf_counter() - started
    client.close()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(args.out, index=False)
    failed = (df["error"] != "").sum()
    print(f"{len(df)} cases ({failed} failed) in {elapsed:.1f} s "
          f"({len(df) / elapsed:.1f} cases/s), written to {args.out}")
    stable = df["max_real_part_838"] < 0
    print(f"stable at 838 rad/s: {stable.mean():.1%} of the cases; lowest mode at 838 rad/s "
          f"{df['frequency_838'].mean():.2f} ± {df['frequency_838'].std():.2f} rad/s")


if __name__ == "__main__":
    main()
