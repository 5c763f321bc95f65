#!/usr/bin/env python3
"""Brian2 (C++ standalone) peer of the Rust benchmark protocol, side by side.

Builds in Brian2's C++ standalone mode (one thread, no OpenMP) the network
and protocol of `snn_nav_spiking::probe::benchmark_network_with_gain(100,
200, 1.0, seed, _)` + `run_benchmark_protocol`, runs it, and prints the time
per simulated second and the firing rate of each group.

    scripts/setup-brian2.sh                     # once: .venv-brian2/ (Brian2 2.9.0)
    .venv-brian2/bin/python scripts/brian2_peer.py --seconds 20 --rust

`--rust` then runs, one after the other (never both at once), the Rust peer
`cargo run --offline --release -p snn-nav-spiking --example speed -- lazy
100 200 SECONDS REPEATS` (wall time of `run_benchmark_protocol` after 2 s of
warm-up, median of the repeats) and prints the ratio. The criterion figure:
`cargo bench --offline -p snn-nav-spiking --bench network -- network_1x_100to200/Lazy`.

The model, per 1 ms step t (dimensionless, as in crates/spiking):
  start   DA <- clip(DA + 1, -1, 1) if t % 1000 == 500              (reward)
  groups  per neuron: x <- 0.99 x (trace); I = drive + Isyn + 3 randn(),
          Isyn <- 0; v += 0.5 (0.04 v v + 5 v + 140 - u + I) twice (two
          0.5 ms half steps, same u); u += a (b v - u) with the new v
  thresh  v >= 30
  synapses (20,000, all-to-all, plain loops over the fired neurons' rows and
          columns): post spike j: e_ij += 1 * x_i (LTP); pre spike i:
          e_ij += -1.1 * x_j (LTD) and Isyn_j += 1 * w_ij (read next step)
  resets  v <- -65, u <- u + 8, x <- 1 (traces set after the pairing, so a
          pre and post spike of one step do not pair, as in the Rust)
  end     if t % 5 == 0: w <- clip(w + DA e, 0, 4), e <- 0.95 e (every
          synapse, dense); then DA <- 0.995 DA
Drive: U(6, 16) per sensory neuron, 4 per motor neuron, noise N(0, 3^2) per
neuron per ms. The traces live on the neurons (one per neuron, as in the
Rust): per-synapse event-driven traces (Brian2's usual STDP idiom) would let
the pre pathway see the post trace already set to 1 in the same step.
Differences: the random numbers (numpy's generator for the drive, Brian2's
randn for the noise) differ from the Rust streams, so spike trains agree in
statistics only; no flush of values below 2^-70 (irrelevant: -ffast-math
enables flush-to-zero); Brian2's default gcc flags `-O3 -ffast-math
-fno-finite-math-only -march=native` (the Rust uses IEEE operations only,
fused multiply-adds included, the same bits on every CPU).

Timing: the binary is built and run once, then rerun REPEATS times. Each run
does the warm-up and then the measured run (spike counters on only then).
"run loop" is Brian2's own timer of that run (std::clock, i.e. CPU time of
the process, single-threaded); "binary wall" is the wall time of the whole
`main` process (start-up, 2 s warm-up, run, writing the results), an upper
bound. Compilation is never included. Use an idle machine: run nothing else.

The measured figures are in the README's benchmark table.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seconds", type=float, default=20.0, help="simulated seconds measured (default 20)")
    p.add_argument("--warmup", type=float, default=2.0, help="simulated seconds run first, not measured (default 2)")
    p.add_argument("--repeats", type=int, default=5, help="runs of the built binary (default 5)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--n-sensory", type=int, default=100)
    p.add_argument("--n-motor", type=int, default=200)
    p.add_argument("--no-fast-math", action="store_true", help="compile with -O3 -march=native only")
    p.add_argument("--build-dir", default=os.path.join(ROOT, "target", "brian2-peer"))
    p.add_argument("--rust", action="store_true", help="also run the Rust speed example and print the ratio")
    p.add_argument("--rust-engine", choices=["lazy", "dense"], default="lazy")
    return p.parse_args()


def brian2_run(args):
    import numpy as np
    from brian2 import (Network, NeuronGroup, SpikeMonitor, Synapses, defaultclock, device,
                        ms, prefs, seed, set_device)

    set_device("cpp_standalone", build_on_run=False, directory=args.build_dir)
    prefs.devices.cpp_standalone.openmp_threads = 0  # one thread, no OpenMP
    if args.no_fast_math:
        prefs.codegen.cpp.extra_compile_args_gcc = ["-w", "-O3", "-march=native", "-std=c++11"]
    defaultclock.dt = 1 * ms
    seed(args.seed)
    ns, nm = args.n_sensory, args.n_motor
    consts = dict(a=0.02, b=0.2, c=-65.0, d=8.0, sigma=3.0, td=0.99,
                  a_plus=1.0, a_minus=-1.1, gain=1.0, e_decay=0.95,
                  w_min=0.0, w_max=4.0, da_decay=0.995, da_min=-1.0, da_max=1.0)
    eqs = """v : 1
             u : 1
             x : 1          # STDP trace
             Isyn : 1       # synaptic input for the next step
             I : 1
             drive : 1 (constant)"""
    update = """x = td * x
                I = drive + Isyn + sigma * randn()
                Isyn = 0
                v = v + 0.5 * (0.04 * v * v + 5 * v + 140 - u + I)
                v = v + 0.5 * (0.04 * v * v + 5 * v + 140 - u + I)
                u = u + a * (b * v - u)"""
    groups = {}
    for name, n in (("sensory", ns), ("motor", nm)):
        g = NeuronGroup(n, eqs, threshold="v >= 30", reset="v = c\nu = u + d\nx = 1",
                        namespace=consts, name=name)
        g.run_regularly(update, when="groups", name=name + "_update")
        g.v = -65.0
        g.u = consts["b"] * -65.0
        groups[name] = g
    sens, mot = groups["sensory"], groups["motor"]
    sens.drive = 6.0 + 10.0 * np.random.default_rng(args.seed ^ 0xB0B).random(ns)
    mot.drive = 4.0
    s = Synapses(sens, mot, model="w : 1\nelig : 1\nDA : 1 (shared)",
                 on_pre="elig += a_minus * x_post\nIsyn_post += gain * w",
                 on_post="elig += a_plus * x_pre", namespace=consts, name="s2m")
    s.connect()  # all-to-all
    s.w = 1.0
    s.post.order = -1  # LTP of the post spikes before LTD of the pre spikes
    s.run_regularly("DA = clip(DA + int(t_in_timesteps % 1000 == 500), da_min, da_max)",
                    when="start", name="reward")
    s.run_regularly("w = clip(w + DA * elig, w_min, w_max)\nelig = e_decay * elig",
                    dt=5 * ms, when="end", order=0, name="weights")
    s.run_regularly("DA = da_decay * DA", when="end", order=1, name="da_decay")
    mons = [SpikeMonitor(g, record=False) for g in (sens, mot)]
    net = Network(sens, mot, s, *mons)  # explicit: `run` would not see inside `mons`
    for m in mons:
        m.active = False
    if args.warmup > 0:
        net.run(args.warmup * 1000 * ms)
    for m in mons:
        m.active = True
    net.run(args.seconds * 1000 * ms)

    t0 = time.time()
    device.build(directory=args.build_dir, compile=True, run=True, with_output=False)
    print(f"brian2: built and ran once in {time.time() - t0:.1f} s (compilation included)", file=sys.stderr)
    loop, wall = [], []
    for _ in range(args.repeats):
        device.run(directory=args.build_dir, with_output=False)
        loop.append(device._last_run_time)
        wall.append(device.timers["run_binary"])
    counts = {"sensory": np.asarray(mons[0].count[:]), "motor": np.asarray(mons[1].count[:])}
    return loop, wall, counts, s


def rates(counts, seconds):
    """Hz per group, the groups of NetworkConfig::scaled."""
    ns, nm = len(counts["sensory"]), len(counts["motor"])
    q, h = ns // 4, nm // 2
    bounds = {"tarL": ("sensory", 0, q), "tarR": ("sensory", q, 2 * q),
              "obsL": ("sensory", 2 * q, 3 * q), "obsR": ("sensory", 3 * q, ns),
              "ML": ("motor", 0, h), "MR": ("motor", h, nm)}
    return {g: counts[p][a:b].sum() / (b - a) / seconds for g, (p, a, b) in bounds.items()}


def rust_run(args):
    secs = max(1, round(args.seconds))
    cmd = ["cargo", "run", "--offline", "--release", "-q", "-p", "snn-nav-spiking",
           "--example", "speed", "--", args.rust_engine, str(args.n_sensory),
           str(args.n_motor), str(secs), str(max(args.repeats, 1))]
    print("rust:  " + " ".join(cmd), file=sys.stderr)
    out = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True).stdout
    m = re.search(r"median ([\d.]+), best ([\d.]+) simulated s per wall s; "
                  r"tarL ([\d.]+) Hz, ML ([\d.]+) Hz", out)
    if not m:
        sys.exit(f"brian2_peer.py: cannot parse the speed example's output: {out!r}")
    med, best, tarl, ml = map(float, m.groups())
    return 1000.0 / med, 1000.0 / best, tarl, ml, out.strip()


def main():
    args = parse_args()
    if args.n_sensory % 4 or args.n_motor % 2:
        sys.exit("brian2_peer.py: --n-sensory must be a multiple of 4 and --n-motor even")
    loop, wall, counts, s = brian2_run(args)
    ms_loop = [1000.0 * t / args.seconds for t in loop]
    ms_wall = [1000.0 * t / (args.seconds + args.warmup) for t in wall]
    import numpy as np
    w = np.asarray(s.w[:])
    r = rates(counts, args.seconds)
    n_syn = len(w)
    print(f"network: {args.n_sensory} sensory -> {args.n_motor} motor, {n_syn} synapses; "
          f"{args.warmup:g} s warm-up + {args.seconds:g} s measured, {args.repeats} runs")
    print(f"brian2 run loop:    median {statistics.median(ms_loop):.3f} ms per simulated s "
          f"(best {min(ms_loop):.3f})")
    print(f"brian2 binary wall: median {statistics.median(ms_wall):.3f} ms per simulated s "
          f"(whole process over warm-up + run; best {min(ms_wall):.3f})")
    print("brian2 rates (Hz): " + ", ".join(f"{g} {v:.2f}" for g, v in r.items()))
    print(f"brian2 weights: mean {w.mean():.4f}; {(w == 0).sum()} at 0, {(w == 4).sum()} at 4")
    if args.rust:
        med, best, tarl, ml, line = rust_run(args)
        print(f"rust ({args.rust_engine}): {line}")
        print(f"rust ({args.rust_engine}): median {med:.3f} ms per simulated s (best {best:.3f}); "
              f"tarL {tarl:.2f} Hz, ML {ml:.2f} Hz")
        print(f"ratio brian2 run loop / rust: {statistics.median(ms_loop) / med:.1f}x "
              f"(binary wall / rust: {statistics.median(ms_wall) / med:.1f}x)")


if __name__ == "__main__":
    main()
