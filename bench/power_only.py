#!/usr/bin/env python3
"""The cost of the power spectra alone (`bispec measure --no-bispectrum`, `bispectrum=False`).

1. The demo snapshot of NP^3 particles in a 1000 Mpc/h box on an N^3 mesh (CIC, dk = 3 k_f, as
   bench/run_measure.sh), at RANKS ranks with one thread each: the full run, warm (triangle counts
   and FFTW plans cached by a first run that is not timed), and the power-only run, alternating
   REPEAT times. Prints each run's time from the program's `done:` line, the process's wall time
   and the peak memory per rank.
2. An N^3 Gaussian mesh, one process with THREADS threads: the program on the mesh file with
   --no-bispectrum, bispec.measure(delta=..., bispectrum=False) from numpy, and a plain numpy P(k)
   of the same mesh (numpy.fft.rfftn, the shells of docs/conventions.md: Shells, binned with
   numpy.bincount), alternating; it checks that the numpy P equals bispec's. Pylians3's Pk is
   compared and timed by bench/pylians_comparison.py (Pylians3 is not a dependency).

    PYTHONPATH=build/python /usr/bin/python3 bench/power_only.py [N=256] [NP=256] [REPEAT=3]
    (environment: RANKS=2, THREADS=1, BISPEC_BIN=build/bin/bispec)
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

DONE = re.compile(r"^done: .* in ([0-9.]+) s; peak memory per rank ([0-9.]+ GB)", re.MULTILINE)
BOX = 1000.0


def clean_environment():
    """This process's environment without what its own MPI start (import bispec) set, so that the
    programs it starts, and their mpirun, begin their own MPI run."""
    return {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "PRTE_", "OPAL_"))}


def mpi_flags(ranks):
    """The flags scripts/mpi-flags.bash gives mpirun for `ranks` ranks."""
    script = "source scripts/mpi-flags.bash; mpi_flags_for %d; printf '%%s\\n' \"${mpi_flags[@]}\"" % ranks
    return subprocess.run(["bash", "-c", script], capture_output=True, text=True, check=True).stdout.split()


def program_run(command):
    """(seconds of the program's `done:` line, peak memory per rank, wall seconds of the process)."""
    start = time.perf_counter()
    log = subprocess.run(command, capture_output=True, text=True, check=True, env=clean_environment()).stdout
    wall = time.perf_counter() - start
    done = DONE.search(log)
    return float(done.group(1)), done.group(2), wall


def numpy_power(delta, box, dk=3.0):
    """P_b = V sum |delta_n|^2 / M_b over the shells kmin + b dk <= |n| < kmin + (b + 1) dk in units of
    k_f (kmin = dk/2), every mode of the full mesh counted (rfftn's half, its inner kz planes twice),
    up to the shell holding k_Ny."""
    n = delta.shape[0]
    modes = np.fft.rfftn(delta) / n**3
    power = (modes.real**2 + modes.imag**2).ravel()
    axis = np.fft.fftfreq(n, 1.0 / n)
    half = np.arange(n // 2 + 1)
    n2 = (axis[:, None, None]**2 + axis[None, :, None]**2 + half[None, None, :]**2).ravel()
    weight = np.where((half == 0) | (half == n // 2), 1.0, 2.0)
    weight = np.broadcast_to(weight, (n, n, n // 2 + 1)).ravel()
    kmin = dk / 2
    shells = int(np.floor((n / 2 - kmin) / dk + 1e-9)) + 1
    edges2 = (kmin + dk * np.arange(shells + 1))**2
    b = np.searchsorted(edges2, n2, side="right") - 1
    inside = (b >= 0) & (b < shells) & (n2 > 0)
    counts = np.bincount(b[inside], weights=weight[inside], minlength=shells)
    sums = np.bincount(b[inside], weights=(weight * power)[inside], minlength=shells)
    return box**3 * sums / counts, counts


def snapshot_runs(work, n, np_side, repeat, ranks, program):
    flags = ["mpirun", *mpi_flags(ranks), "-np", str(ranks)]
    subprocess.run([*flags, program, "example", "--particles", str(np_side), "--box", str(BOX), "--output",
                    f"{work}/snap", "--quiet"], check=True, env=clean_environment())
    base = [*flags, program, "measure", "--input", f"{work}/snap.hdf5", "--ngrid", str(n), "--threads", "1",
            "--cache-dir", f"{work}/cache", "--overwrite"]
    full = base + ["--output", f"{work}/full.h5"]
    alone = base + ["--output", f"{work}/alone.h5", "--no-bispectrum"]
    cold = program_run(full)
    print(f"snapshot {np_side}^3 on {n}^3, {ranks} rank(s): first full run (cold cache) {cold[0]:.3f} s, "
          f"peak {cold[1]}")
    runs = {"full": [], "power only": []}
    for _ in range(repeat):
        for name, command in (("full", full), ("power only", alone)):
            runs[name].append(program_run(command))
            print(f"  {name:10s} {runs[name][-1][0]:.3f} s (process {runs[name][-1][2]:.2f} s), "
                  f"peak {runs[name][-1][1]} per rank")
    with h5py.File(f"{work}/full.h5", "r") as f, h5py.File(f"{work}/alone.h5", "r") as g:
        same = np.array_equal(f["power/P"][()], g["power/P"][()])
    for name, values in runs.items():
        print(f"  {name}: min {min(v[0] for v in values):.3f} s, process min {min(v[2] for v in values):.2f} s")
    print(f"  P of the two runs bit-equal: {same}")


def mesh_runs(work, n, repeat, threads, program):
    delta = np.random.default_rng(1).normal(size=(n, n, n))
    with h5py.File(f"{work}/mesh.h5", "w") as f:
        f["delta"] = delta
        f["delta"].attrs["BoxSize"] = BOX
    command = [program, "measure", "--input", f"{work}/mesh.h5", "--output", f"{work}/mesh_p.h5", "--overwrite",
               "--no-bispectrum", "--threads", str(threads)]
    times = {"program --no-bispectrum": [], "bispec.measure(bispectrum=False)": [], "numpy rfftn + bincount": []}
    for _ in range(repeat):
        times["program --no-bispectrum"].append(program_run(command)[0])
        start = time.perf_counter()
        r = bispec.measure(delta=delta, box=BOX, threads=threads, bispectrum=False)
        times["bispec.measure(bispectrum=False)"].append(time.perf_counter() - start)
        start = time.perf_counter()
        p, counts = numpy_power(delta, BOX)
        times["numpy rfftn + bincount"].append(time.perf_counter() - start)
    print(f"Gaussian {n}^3 mesh, one process, {threads} thread(s):")
    for name, values in times.items():
        print(f"  {name:34s} min {min(values):.3f} s  ({', '.join(f'{v:.3f}' for v in values)})")
    agree = np.max(np.abs(p / r.power["P"] - 1))
    print(f"  numpy P against bispec's: max relative difference {agree:.2e}, modes equal: "
          f"{np.array_equal(counts, r.power['n_modes'])}")


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 256
    np_side = int(sys.argv[2]) if len(sys.argv) > 2 else 256
    repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    ranks = int(os.environ.get("RANKS", "2"))
    threads = int(os.environ.get("THREADS", "1"))
    program = os.environ.get("BISPEC_BIN", "build/bin/bispec")
    with tempfile.TemporaryDirectory() as work:
        snapshot_runs(work, n, np_side, repeat, ranks, program)
        mesh_runs(work, n, repeat, threads, program)


if __name__ == "__main__":
    main()
