#!/usr/bin/env python3
"""Models the SPH fluid's step over R MPI ranks (strong and weak scaling, R = 1 to 1024) from
what bench/bench_sph_ranks measured on 2 ranks.

    mpirun -n 2 build/bench/bench_sph_ranks > bench.txt
    scripts/model-sph-ranks.py bench.txt [--out DIR] [--latency S] [--bandwidth B/S]
                               [--sample-every N] [--strong-particles M]

bench.txt holds the benchmark's JSON lines (one per dimension). The model of one step on R
ranks of n = M/R particles each (particles/bricks.h, particles/fluid/decomposition.h):

  compute    n / c                      c: the measured particle-steps/s of one core alone
  halo       2 h L + G v 8 / B          two exchanges a step to the h ranks of the halo (latency
                                         L each), G ghosts of v values (8 bytes) at bandwidth B;
                                         and the rebuild's decision, an allreduce: 2 L log2 R
  rebuilds   (2 (R - 1) L + G (1 + 2D) 8 / B + p n) / k
                                         every k steps: two all-to-alls (their counts from every
                                         rank), the ghost push, and the packing and sorting of the
                                         brick's particles (p per particle, from the measured
                                         rebuild share at R = 2)
  samples    s_M / S                    an observation every S steps gathers the whole state on
                                         the leader (s_M: the measured observation at M, scaled
                                         with M, not with R)

G and h follow the bricks: the least-halo layout of R over the n_c cells per side (the same
rule as particles/bricks.cpp), a brick of b_a = n_c / P_a cells along each axis cut in two or
more, halo cells prod_a (b_a + 2) - prod_a b_a over the cut axes, G = halo cells times the
particles per cell, scaled by the ratio of measured to modelled ghosts at R = 2 (the
Lees–Edwards boundary's shifted rows); h = prod_a min(P_a, 3) - 1. The cut-off keeps 50
neighbours: r_c = (50 / (V_D M))^(1/D), n_c = floor(1 / (1.1 r_c)). Assumed: one rank per core,
L and B those of the measurement (ranks on one machine: shared memory) unless given, no
overlap of communication with computation, the compute cost per particle independent of n
(true down to the ~1,000 particles a brick of a cell or two holds, where ghosts dominate).
Writes model.dat and model.gp (gnuplot) to --out and, with gnuplot installed, model.svg.
"""
import argparse
import json
import math
import pathlib
import shutil
import subprocess


def layout(dimension, cells, ranks):
    """P_x, P_y, P_z of particles/bricks.cpp: the least sum, ties to more cuts along x, then y."""
    best = None
    for px in range(1, min(ranks, cells) + 1):
        if ranks % px:
            continue
        rest = ranks // px
        for py in range(1, min(rest, cells) + 1):
            pz = rest // py
            if rest % py or pz > cells or (dimension == 2 and pz != 1):
                continue
            key = (px + py + pz, -px, -py)
            if best is None or key < best[0]:
                best = (key, (px, py, pz))
    return None if best is None else best[1]


def geometry(dimension, particles, ranks):
    """Halo cells per brick, halo ranks and particles per cell, or None where R cannot cut the cells."""
    ball = math.pi if dimension == 2 else 4.0 / 3.0 * math.pi
    cutoff = (50.0 / (ball * particles)) ** (1.0 / dimension)
    cells = max(3, int(1.0 / (1.1 * cutoff)))
    per_axis = layout(dimension, cells, ranks)
    if per_axis is None:
        return None
    brick = [cells / p for p in per_axis[:dimension]]
    inner = math.prod(brick)
    outer = math.prod(b + 2 if p > 1 else b for b, p in zip(brick, per_axis))
    neighbours = math.prod(min(p, 3) for p in per_axis[:dimension]) - 1
    return outer - inner, neighbours, particles / cells**dimension, per_axis


class Model:
    def __init__(self, m, latency, bandwidth, sample_every):
        self.d = m["dimension"]
        split, alone, exchange = m["split"], m["alone"], m["exchange"]
        self.c = alone["per_core"]
        self.latency = latency if latency else exchange["latency_s"]
        measured_bandwidth = 8.0 * exchange["message_values"] / max(1e-12, exchange["message_s"] - exchange["latency_s"])
        self.bandwidth = bandwidth if bandwidth else measured_bandwidth
        self.values = split["values_per_ghost"]
        self.k = split["steps_per_rebuild"]
        self.sample_every = sample_every
        halo_cells, _, per_cell, _ = geometry(self.d, split["particles"], m["ranks"])
        self.ghost_scale = split["ghosts"] / (halo_cells * per_cell)
        n = split["particles"] / m["ranks"]
        rebuild_s = split["rebuild_share"] * split["wall_per_step"] * self.k
        comm = 2 * (m["ranks"] - 1) * self.latency + split["ghosts"] * (1 + 2 * self.d) * 8 / self.bandwidth
        self.pack = max(0.0, rebuild_s - comm) / n
        self.sample_per_particle = split["sample_s"] / split["particles"]  # gathered on the leader
        self.alone_sample_per_particle = alone["sample_s"] / alone["particles"]  # one process: no gather

    def step(self, particles, ranks):
        """Seconds per step: compute, halo, rebuilds, samples; None where the ranks cannot cut the box."""
        n = particles / ranks
        if ranks == 1:
            return n / self.c, 0.0, 0.0, self.alone_sample_per_particle * particles / self.sample_every
        g = geometry(self.d, particles, ranks)
        if g is None:
            return None
        halo_cells, h, per_cell, _ = g
        ghosts = self.ghost_scale * halo_cells * per_cell
        halo = 2 * h * self.latency + ghosts * self.values * 8 / self.bandwidth + 2 * self.latency * math.log2(ranks)
        rebuild = (2 * (ranks - 1) * self.latency + ghosts * (1 + 2 * self.d) * 8 / self.bandwidth + self.pack * n) / self.k
        samples = self.sample_per_particle * particles / self.sample_every
        return n / self.c, halo, rebuild, samples


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bench", help="the output of mpirun -n 2 bench_sph_ranks")
    parser.add_argument("--out", default=".", help="folder for model.dat, model.gp, model.svg")
    parser.add_argument("--latency", type=float, default=0.0, help="seconds per message (default: measured)")
    parser.add_argument("--bandwidth", type=float, default=0.0, help="bytes per second (default: measured)")
    parser.add_argument("--sample-every", type=int, default=40, help="steps between observations (sph-shear: 40)")
    parser.add_argument("--strong-particles", type=float, default=1e6, help="M of the strong-scaling model")
    args = parser.parse_args()
    measured = [json.loads(line) for line in open(args.bench) if line.startswith("{")]
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ranks = [2**k for k in range(11)]
    rows = []
    for m in measured:
        model = Model(m, args.latency, args.bandwidth, args.sample_every)
        weak_n = m["alone"]["particles"]
        print(f"{model.d}D: c = {model.c:.3g} particle-steps/s per core, L = {1e6 * model.latency:.2f} us, "
              f"B = {model.bandwidth / 1e9:.2f} GB/s, a rebuild every {model.k:.1f} steps, "
              f"{model.values} values per ghost, ghosts x {model.ghost_scale:.2f} of the cells' count")
        print("    R   weak: eff. (no samples)   strong M = %.0e: speed-up eff. (no samples)" % args.strong_particles)
        for r in ranks:
            weak = model.step(weak_n * r, r)
            strong = model.step(args.strong_particles, r)
            one = model.step(args.strong_particles, 1)
            cells = []
            for t, base in ((weak, weak_n / model.c), (strong, None)):
                if t is None:
                    cells += [math.nan, math.nan]
                    continue
                total, no_samples = sum(t), sum(t[:3])
                if base is not None:
                    cells += [base / total, base / no_samples]
                else:
                    cells += [sum(one) / total / r, sum(one[:3]) / no_samples / r]
            rows.append((model.d, r, *cells))
            print(f"{r:5d}   {cells[0]:.3f} ({cells[1]:.3f})             {cells[2] * r:8.1f} {cells[2]:.3f} ({cells[3]:.3f})")
    with open(out / "model.dat", "w") as f:
        f.write("# D R weak_efficiency weak_efficiency_without_samples strong_efficiency strong_efficiency_without_samples\n")
        for d in sorted({row[0] for row in rows}):
            for row in rows:
                if row[0] == d:
                    f.write(" ".join(str(x) for x in row) + "\n")
            f.write("\n\n")
    curves = []
    for b, m in enumerate(measured):
        d, n = m["dimension"], m["alone"]["particles"]
        curves += [f'"model.dat" index {b} using 2:3 with linespoints title "{d}D weak, {n:.0f} per rank"',
                   f'"model.dat" index {b} using 2:4 with lines dt 2 title "{d}D weak, without observations"',
                   f'"model.dat" index {b} using 2:5 with linespoints title "{d}D strong, M = {args.strong_particles:.0e}"',
                   f'"model.dat" index {b} using 2:6 with lines dt 3 title "{d}D strong, without observations"']
    with open(out / "model.gp", "w") as f:
        f.write(f"""set terminal svg size 900,500 font "sans,12" noenhanced
set output "model.svg"
set logscale x 2
set xlabel "ranks R"
set ylabel "parallel efficiency"
set yrange [0:1.1]
set key outside right
set title "SPH over ranks, modelled from bench_sph_ranks at R = 2 (observations every {args.sample_every} steps)"
plot """ + ", \\\n     ".join(curves) + "\n")
    if shutil.which("gnuplot"):
        subprocess.run(["gnuplot", "model.gp"], cwd=out, check=True)
        print(f"wrote {out / 'model.svg'}")


if __name__ == "__main__":
    main()
