#!/usr/bin/env python3
"""Many candidate grasps on many machines: a grasp planner's candidates (seeded, 2 to 6 contacts
on a sphere, each contact hard, soft or frictionless, one wrench per grasp) evaluated with Dask
`distributed`, in chunks, each chunk one `graspforce.Batch.solve` call inside a worker.

Each worker holds its own `Batch`: the client scatters one to every worker (a batch pickles by
its inputs, so each worker builds its own handle and thread pool) and every chunk a worker runs
uses that one. Every grasp is solved cold, so the results do not depend on the chunking, the
workers or their threads: they equal, bit for bit, one `Batch.solve` over all grasps in one
process (`evaluate_locally`).

    pip install "./python[dask]"
    python3 examples/dask_candidates.py                              # 2 local worker processes
    python3 examples/dask_candidates.py --scheduler tcp://scheduler:8786 --grasps 1000000

With `--scheduler`, the example connects to a running cluster (`Client("tcp://scheduler:8786")`;
every worker needs graspforce installed, numpy and distributed, and no Rust toolchain) instead of
starting a `LocalCluster`. `--threads` sets each worker's batch threads (0: one per CPU of the
worker's machine, for one worker process per machine).
"""

import argparse
import contextlib
import dataclasses
import sys
import time
from typing import List, Optional, Sequence

import numpy as np

import graspforce as gf

# Each contact's model: hard, soft (a torsion of 2 to 20 mm, a fingertip's patch on a sphere of
# radius 5 cm) or frictionless, in these proportions.
KIND_SHARES = (0.4, 0.4, 0.2)
RADIUS = 0.05


@dataclasses.dataclass
class Candidates:
    """g grasps of n contacts in all, as `Batch.solve` takes them."""

    offsets: np.ndarray  # g + 1
    wrenches: np.ndarray  # g x 6
    positions: np.ndarray  # n x 3
    normals: np.ndarray  # n x 3
    friction: np.ndarray  # n
    models: List[gf.Model]  # n

    @property
    def num_grasps(self) -> int:
        return len(self.wrenches)

    def chunk(self, first: int, last: int) -> tuple:
        """Grasps `first .. last` (offsets starting at 0) as the arguments of `solve_chunk` after
        the batch: plain arrays and models, which workers unpickle without this file."""
        a, b = int(self.offsets[first]), int(self.offsets[last])
        return (
            self.offsets[first : last + 1] - a,
            self.wrenches[first:last],
            self.positions[a:b],
            self.normals[a:b],
            self.friction[a:b],
            self.models[a:b],
        )


def candidates(count: int, seed: int) -> Candidates:
    """`count` seeded grasps: 2 to 6 contacts on a sphere (normals inward, friction 0.3 to 1),
    mixed models, a random wrench each (forces of about 1, torques of about 0.02)."""
    rng = np.random.default_rng(seed)
    sizes = rng.integers(2, 7, count)
    offsets = np.concatenate([[0], np.cumsum(sizes)])
    n = int(offsets[-1])
    directions = rng.normal(size=(n, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    kinds = rng.choice(3, n, p=KIND_SHARES)
    torsions = rng.uniform(0.002, 0.02, n)
    hard, palm = gf.Model.hard(), gf.Model.frictionless()
    models = [hard if k == 0 else gf.Model.soft(float(t)) if k == 1 else palm for k, t in zip(kinds, torsions)]
    wrenches = rng.normal(size=(count, 6)) * [1, 1, 1, 0.02, 0.02, 0.02]
    return Candidates(offsets, wrenches, RADIUS * directions, -directions, rng.uniform(0.3, 1.0, n), models)


@dataclasses.dataclass
class Results:
    """Per grasp: its status and force norm; the forces of all grasps, flat, grasp i's at
    `forces[force_offsets[i]:force_offsets[i + 1]]` (NaN where none are held)."""

    statuses: np.ndarray
    force_norms: np.ndarray
    forces: np.ndarray
    force_offsets: np.ndarray

    @staticmethod
    def joined(parts: Sequence["Results"]) -> "Results":
        """The results of consecutive chunks as one."""
        starts = np.cumsum([0] + [len(p.forces) for p in parts[:-1]])
        offsets = [parts[0].force_offsets[:1]] + [p.force_offsets[1:] + s for p, s in zip(parts, starts)]
        return Results(
            np.concatenate([p.statuses for p in parts]),
            np.concatenate([p.force_norms for p in parts]),
            np.concatenate([p.forces for p in parts]),
            np.concatenate(offsets),
        )


def solve_chunk(batch: gf.Batch, offsets, wrenches, positions, normals, friction, models) -> tuple:
    """One chunk on the worker's batch (a task): the fields of its `Results`, as plain arrays."""
    result = batch.solve(offsets, wrenches, positions, normals, None, friction, models)
    norms = np.array([r.force_norm for r in result.reports])
    return result.statuses, norms, result.forces, result.force_offsets


def evaluate(client, grasps: Candidates, chunk: int, threads: int = 1, options: Optional[gf.Options] = None) -> Results:
    """Every grasp on the cluster of `client`, `chunk` grasps per task, on one `Batch(threads,
    options)` per worker."""
    # Workers have graspforce but not this file. Run as a script, its functions travel with the
    # tasks (distributed pickles `__main__`'s by value); imported as a module, the client sends
    # the file to every worker's directory (on its path), where tasks naming its functions
    # import it when they unpickle.
    if __name__ != "__main__":
        client.upload_file(__file__, load=False)
    batch = client.scatter(gf.Batch(threads, options), broadcast=True)
    bounds = list(range(0, grasps.num_grasps, chunk)) + [grasps.num_grasps]
    futures = [
        client.submit(solve_chunk, batch, *grasps.chunk(a, b), pure=False) for a, b in zip(bounds[:-1], bounds[1:])
    ]
    return Results.joined([Results(*part) for part in client.gather(futures)])


def evaluate_locally(grasps: Candidates, threads: int = 1, options: Optional[gf.Options] = None) -> Results:
    """Every grasp in this process, in one `Batch.solve` call."""
    with gf.Batch(threads, options) as batch:
        return Results(*solve_chunk(batch, *grasps.chunk(0, grasps.num_grasps)))


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--grasps", type=int, default=100_000)
    parser.add_argument("--chunk", type=int, default=5_000, help="grasps per task (one Batch.solve call)")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--threads", type=int, default=1, help="each worker's batch threads (0: one per CPU)")
    parser.add_argument("--scheduler", help="address of a running scheduler, e.g. tcp://scheduler:8786")
    args = parser.parse_args(argv)

    from distributed import Client, LocalCluster

    grasps = candidates(args.grasps, args.seed)
    options = gf.options(max_normal_force=10.0)
    with contextlib.ExitStack() as stack:
        if args.scheduler:
            client = stack.enter_context(Client(args.scheduler))
        else:
            cluster = stack.enter_context(LocalCluster(n_workers=2, threads_per_worker=1, processes=True))
            client = stack.enter_context(Client(cluster))
        workers = len(client.scheduler_info()["workers"])
        start = time.perf_counter()
        results = evaluate(client, grasps, args.chunk, args.threads, options)
        elapsed = time.perf_counter() - start
    held = results.statuses == gf.Status.OK
    print(
        f"{grasps.num_grasps} grasps in {elapsed:.2f} s on {workers} workers: "
        f"{held.sum()} held (median force norm {np.median(results.force_norms[held]):.3f}), "
        f"{(results.statuses == gf.Status.INFEASIBLE).sum()} infeasible"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
