#!/usr/bin/env python3
"""A 128^3 mesh measured from numpy (bispec.measure(delta=...)) against the program on the same mesh
in a file, alternating, warm (triangle counts and FFTW plans cached first). Prints each run's stages
from the library's log and the minima. The program's time includes reading the mesh file; Python's
includes copying the array into the slab.

    PYTHONPATH=build/python [THREADS=T] /usr/bin/python3 bench/python_vs_program.py [N=128] [REPEAT=7]
"""
import os
import re
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

import bispec

STAGE = re.compile(r"^\[stage\] (.+?)\s+([0-9.]+) s")
DONE = re.compile(r"^done: .* in ([0-9.]+) s")


def parse(log):
    stages = {m.group(1).strip(): float(m.group(2)) for m in map(STAGE.match, log.splitlines()) if m}
    total = [float(m.group(1)) for m in map(DONE.match, log.splitlines()) if m][0]
    return stages, total


def captured_python_run(delta, box, cache, threads):
    """bispec.measure with its log (printed by the C++ library on stdout) captured through a pipe."""
    read, write = os.pipe()
    saved = os.dup(1)
    sys.stdout.flush()
    os.dup2(write, 1)
    try:
        start = time.perf_counter()
        bispec.measure(delta=delta, box=box, cache_dir=cache, quiet=False, threads=threads)
        wall = time.perf_counter() - start
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(write)
    with os.fdopen(read) as f:
        log = f.read()
    return parse(log), wall


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 128
    repeat = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    program = os.environ.get("BISPEC_BIN", "build/bin/bispec")
    box = 1000.0
    threads = int(os.environ.get("THREADS", "0"))  # 0: as the program's default
    delta = np.random.default_rng(1).normal(size=(n, n, n))
    with tempfile.TemporaryDirectory() as work:
        mesh = os.path.join(work, "mesh.h5")
        with h5py.File(mesh, "w") as f:
            f["delta"] = delta
            f["delta"].attrs["BoxSize"] = box
        cache = os.path.join(work, "cache")
        command = [program, "measure", "--input", mesh, "--output", os.path.join(work, "o.h5"), "--overwrite",
                   "--cache-dir", cache,
                   "--threads", str(threads)]
        subprocess.run(command, check=True, capture_output=True)  # warm the cache
        totals = {"program": [], "python": [], "python call": [], "program process": []}
        stage_minima = {"program": {}, "python": {}}

        def keep(who, stages):
            for k, v in stages.items():
                stage_minima[who][k] = min(v, stage_minima[who].get(k, v))
        for r in range(repeat):
            start = time.perf_counter()
            out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
            process = time.perf_counter() - start
            (stages, total) = parse(out)
            totals["program"].append(total)
            totals["program process"].append(process)
            keep("program", stages)
            print(f"program {r}: total {total:.3f} s (process {process:.3f} s) " +
                  ", ".join(f"{k} {v:.3f}" for k, v in stages.items()))
            ((stages, total), wall) = captured_python_run(delta, box, cache, threads)
            totals["python"].append(total)
            totals["python call"].append(wall)
            keep("python", stages)
            print(f"python  {r}: total {total:.3f} s (call {wall:.3f} s) " +
                  ", ".join(f"{k} {v:.3f}" for k, v in stages.items()))
        for who, minima in stage_minima.items():
            print(f"stage minima, {who}: " + ", ".join(f"{k} {v:.3f}" for k, v in minima.items()))
        print("minima: " + ", ".join(f"{k} {min(v):.3f} s" for k, v in totals.items()))
        print(f"python / program (library totals, minima): {min(totals['python']) / min(totals['program']):.3f}; "
              f"python call / program library total: {min(totals['python call']) / min(totals['program']):.3f}")


if __name__ == "__main__":
    main()
