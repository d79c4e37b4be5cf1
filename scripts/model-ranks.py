#!/usr/bin/env python3
"""Models the wall time of a comparison or suite on R MPI ranks from its measured run costs.

    scripts/model-ranks.py DIR [--ranks 1,2,16,64,256] [--overhead 0.002]

DIR is the output folder of a finished `qflow compare` (a suite or one comparison). Every run's
own summary.json (the folders with a result.h5: replicas one by one, not their combination)
gives its wall time; rank 0 of `mpirun qflow compare` hands the runs out longest first, each
rank taking the next when it becomes free (compare/rank_scheduler.h), which this replays:
greedy list scheduling in order of decreasing cost, plus a fixed cost per run for the
scheduler's message round trip and poll interval (--overhead, seconds; measured in README
"Over MPI ranks"). The planning and the report at the end are not included. The model assumes
the runs' wall times do not change with the rank count (one thread per rank, no shared cores).
"""
import argparse
import heapq
import json
import pathlib


def run_costs(directory):
    costs = []
    for summary in pathlib.Path(directory).rglob("summary.json"):
        if not (summary.parent / "result.h5").exists():
            continue  # a variant's combination of its replicas: its cost is theirs
        with open(summary) as f:
            costs.append((json.load(f)["cost"]["wall_s"], str(summary.parent.relative_to(directory))))
    return sorted(costs, reverse=True)


def makespan(costs, ranks, overhead):
    free_at = [0.0] * ranks
    for cost, _ in costs:
        start = heapq.heappop(free_at)
        heapq.heappush(free_at, start + cost + overhead)
    return max(free_at)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory")
    parser.add_argument("--ranks", default="1,2,16,64,256")
    parser.add_argument("--overhead", type=float, default=0.002)
    args = parser.parse_args()
    costs = run_costs(args.directory)
    if not costs:
        raise SystemExit(f"model-ranks: no run folders (summary.json beside result.h5) under {args.directory}")
    total = sum(c for c, _ in costs)
    print(f"{len(costs)} runs, {total:.1f} s of run wall time; longest {costs[0][0]:.1f} s ({costs[0][1]})")
    print(f"{'ranks':>6} {'modelled wall [s]':>18} {'lower bound [s]':>16} {'efficiency':>11}")
    for ranks in (int(r) for r in args.ranks.split(",")):
        wall = makespan(costs, ranks, args.overhead)
        bound = max(total / ranks, costs[0][0])
        print(f"{ranks:>6} {wall:>18.1f} {bound:>16.1f} {total / ranks / wall:>11.2f}")


if __name__ == "__main__":
    main()
