#!/usr/bin/env python3
"""The cost of painting once and measuring the mesh again (bispec.paint, measure(mesh=)).

NP uniform random particles in a 1000 Mpc/h box on an N^3 mesh, TSC, interlaced, one process (or
every rank of an mpirun job, each with its share): measure(positions=) and measure(mesh=) of a mesh
painted once, the power spectra alone and the full run (dk = 3 k_f, no triangle cache, so that
both compute the same counts), alternating REPEAT times; prints the minima, the time of paint, and
checks that both give the same P and B to the bit.

    PYTHONPATH=build/python /usr/bin/python3 bench/paint_reuse.py [NP=2000000] [N=128] [REPEAT=3]
"""
import sys
import time

import numpy as np

import bispec


def main():
    n_particles = int(sys.argv[1]) if len(sys.argv) > 1 else 2000000
    ngrid = int(sys.argv[2]) if len(sys.argv) > 2 else 128
    repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    try:
        from mpi4py import MPI
        comm = MPI.COMM_WORLD
    except ImportError:
        comm = None
    rank, size = (comm.Get_rank(), comm.Get_size()) if comm else (0, 1)
    positions = np.random.default_rng(1).uniform(0, 1000.0, size=(n_particles, 3))[rank::size]
    painting = dict(mas="tsc", interlace=True)
    runs = {
        "paint": lambda: bispec.paint(positions, 1000.0, ngrid, comm=comm, **painting),
    }
    mesh = runs["paint"]()
    for label, options in (("power only", dict(bispectrum=False)), ("full", dict(dk=3, cache_dir="none"))):
        runs[f"positions, {label}"] = (lambda o=options: bispec.measure(
            positions=positions, box=1000.0, ngrid=ngrid, comm=comm, **painting, **o))
        runs[f"mesh, {label}"] = lambda o=options: bispec.measure(mesh=mesh, comm=comm, **o)
    best, results = {}, {}
    for _ in range(repeat):
        for name, run in runs.items():
            start = time.perf_counter()
            results[name] = run()
            best[name] = min(best.get(name, np.inf), time.perf_counter() - start)
    for label, group, column in (("power only", "power", "P"), ("full", "bispectrum", "B")):
        same = (results[f"positions, {label}"].groups[group][column].tobytes()
                == results[f"mesh, {label}"].groups[group][column].tobytes())
        if rank == 0:
            print(f"{label}: measure(positions=) {best[f'positions, {label}']:.3f} s, "
                  f"measure(mesh=) {best[f'mesh, {label}']:.3f} s, same {column}: {same}")
    if rank == 0:
        print(f"paint: {best['paint']:.3f} s ({n_particles} particles, {ngrid}^3, {size} rank(s))")


if __name__ == "__main__":
    main()
