#!/usr/bin/env python3
"""bispec's P, P_ell (ell = 0, 2, 4) and cross P against Pylians3 (`Pk_library.Pk`, `Pk_library.XPk`)
on the same mesh, and the time of Pylians' `Pk` against bispec's power-only mode.

Pylians3 is not a dependency of bispec: give a Pylians3 checkout whose MAS_library and Pk_library
extensions are built in place (`python3 setup.py build_ext --inplace`, or an installed Pylians) with
--pylians DIR or PYLIANS3=DIR.

Inputs, made here with numpy (fixed seeds), N^3 in a 1000 Mpc/h box, float32 (Pylians' Pk takes
float32 meshes; bispec gets the same array):
  1. Gaussian fields A and B with a Kaiser-like anisotropy about z, (1 + beta mu^2)^2 P(k)
     (beta_A = 0.5; B = 0.8 A + noise with beta_B = 1, so that P_AB and its P2, P4 are nonzero);
     Pylians with MAS='None', bispec on a mesh measured as given (no deconvolution). Pk of A about
     z and about x (axis 0, bispec los="x": the axis order of the arrays), XPk([A, B]) about z.
  2. Zel'dovich particles from the same kind of field, moved along z by f times their z displacement
     (so P2, P4 are nonzero), CIC-painted with Pylians' MASL.MA into one mesh; delta = n/mean - 1.
     Pylians with MAS='CIC', bispec with mas="cic" on that mesh: both divide every mode by
     prod_d sinc(pi n_d / N)^2. Also bispec painting the same (float32) particles itself
     (mas="cic", shot_noise="none"), against Pylians' MASL.MA + Pk, and against Pylians' Pk of a
     CIC painting of the same particles in double precision (numpy), since MASL.MA paints in float32.

Bins. Pylians puts a mode in the bin int(|n|) (|n| = |k|/k_f, n the integer mode vector), i.e. the
shell [i, i + 1) k_f, drops i = 0 (the DC mode) and runs up to the mesh's corner (sqrt(3) N/2); its
k3D is the mean |k| of the bin. bispec with dk = 1 and kmin = k_f has the shells [1 + b, 2 + b) k_f,
a mode on an edge in the upper shell (the tie rule on integer |n|^2), up to the shell [N/2, N/2 + 1)
holding k_Ny. So bispec shell b is Pylians row b (k3D[b], Pk[b]) for b = 0 ... N/2 - 1; Pylians' rows
beyond (the corners) have no bispec counterpart. Modes: Pylians counts one of each pair (n, -n), bispec
every mode of the mesh, so n_modes = 2 Nmodes3D - s_b, s_b the modes that are their own negative
(every component 0 or N/2): three, at |n| = N/2, in the last shell. There they weigh half as much in
bispec's averages as in Pylians', so the last shell's k, P, P_ell differ by that weighting: it is
printed apart, as measured and with those three modes (from a numpy FFT of the mesh, divided by the
window where one is deconvolved) given Pylians' weight, (M_b X_b + sum_s x_s) / (M_b + 3).

Multipoles. Both use mu = n_los/|n|, L_2 and L_4 of mu^2 (the sign of mu does not enter) and the
(2 ell + 1) factor: P_ell = (2 ell + 1) V <|delta_n|^2 L_ell(mu)>; Pylians' P2 is .Pk[:, 1], P4 .Pk[:, 2].

Timing (--time-n, default 256; 0 skips it): one N^3 float32 Gaussian mesh, alternating REPEAT times:
Pylians' Pk (threads 1 and 2; Pk gives P0, P2, P4 and the 1D and 2D spectra in one loop, its threads
only speed the FFT), bispec.measure(delta=..., bispectrum=False) with the same bins and
multipoles=(0, 2, 4) (threads 1 and 2), and the program `bispec measure --no-bispectrum` on the mesh
written to an HDF5 file (the time of its `done:` line, which includes reading the file, and of the
whole process). Prints every run, the minima and the load average before and after.

    PYLIANS3=DIR PYTHONPATH=build/python /usr/bin/python3 bench/pylians_comparison.py [--n 128]
        [--time-n 256] [--repeat 3] (environment: BISPEC_BIN=build/bin/bispec)
"""
import argparse
import contextlib
import glob
import importlib.util
import io
import os
import re
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

import bispec

BOX = 1000.0
DONE = re.compile(r"^done: .* in ([0-9.]+) s", re.MULTILINE)


def load_pylians(root):
    """Pk_library and MAS_library from a Pylians3 checkout (its library/ folder) or an installed
    Pylians. When a package's __init__ stops at an optional import (Pk_library's imports readgadget,
    hence hdf5plugin), the compiled extension is loaded by itself."""
    if root:
        for d in (os.path.join(root, "library"), root):
            if os.path.isdir(os.path.join(d, "Pk_library")):
                sys.path.insert(0, d)
                break
        else:
            sys.exit(f"pylians_comparison: no Pk_library folder in {root} or {root}/library")
    modules = []
    for name in ("Pk_library", "MAS_library"):
        try:
            modules.append(importlib.import_module(name))
            continue
        except ImportError as error:
            reason = error
        found = [f for d in sys.path if d and os.path.isdir(os.path.join(d, name))
                 for f in glob.glob(os.path.join(d, name, name + ".*.so"))]
        if not found:
            sys.exit(f"pylians_comparison: cannot import {name} ({reason}) and no built {name}/{name}.*.so "
                     "(build Pylians3's extensions in place, or give --pylians / PYLIANS3)")
        spec = importlib.util.spec_from_file_location(name, found[0])
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        modules.append(module)
    return modules


def quiet_call(function, *args, **kwargs):
    """A Pylians call without its prints (XPk prints unconditionally)."""
    with contextlib.redirect_stdout(io.StringIO()):
        return function(*args, **kwargs)


def power_shape(k):
    """An arbitrary smooth P(k) in (Mpc/h)^3, k in h/Mpc."""
    return 2.0e4 * (k / 0.02) / (1.0 + (k / 0.02)**2.5)


def mode_grid(n):
    kf = 2 * np.pi / BOX
    axis = np.fft.fftfreq(n, 1.0 / n)
    half = np.arange(n // 2 + 1)
    nx, ny, nz = np.meshgrid(axis, axis, half, indexing="ij")
    n2 = nx**2 + ny**2 + nz**2
    return kf, nx, ny, nz, n2


def gaussian_modes(n, seed):
    """rfftn of white noise of unit variance per cell."""
    return np.fft.rfftn(np.random.default_rng(seed).normal(size=(n, n, n)))


def field(modes, n, beta, los_component):
    """delta(x) with power (1 + beta mu^2)^2 power_shape(k) about the axis of los_component."""
    kf, _, _, _, n2 = mode_grid(n)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = kf * np.sqrt(n2)
        mu2 = np.where(n2 > 0, los_component**2 / n2, 0.0)
        amplitude = np.where(n2 > 0, np.sqrt(power_shape(k) * n**3 / BOX**3) * (1 + beta * mu2), 0.0)
    return np.fft.irfftn(modes * amplitude, s=(n, n, n)).astype(np.float32)


def zeldovich_particles(n, seed, f=0.6):
    """One particle per cell, moved from the lattice by the Zel'dovich displacement of a Gaussian
    field (power_shape), then along z by f times its z displacement."""
    kf, nx, ny, nz, n2 = mode_grid(n)
    modes = gaussian_modes(n, seed)
    with np.errstate(divide="ignore", invalid="ignore"):
        amplitude = np.where(n2 > 0, np.sqrt(0.3 * power_shape(kf * np.sqrt(n2)) * n**3 / BOX**3), 0.0)
        potential = np.where(n2 > 0, modes * amplitude / (kf**2 * n2), 0.0)
    cell = BOX / n
    q = (np.indices((n, n, n)).reshape(3, -1).T + 0.5) * cell
    psi = [np.fft.irfftn(1j * kf * c * potential, s=(n, n, n)).ravel() for c in (nx, ny, nz)]
    pos = q + np.stack(psi, axis=1)
    pos[:, 2] += f * psi[2]
    return np.mod(pos, BOX).astype(np.float32)


def cic_float64(pos, n):
    """The CIC number counts of pos on nodes iH in double precision (numpy)."""
    u = pos.astype(np.float64) / (BOX / n)
    cell = np.floor(u).astype(np.int64)
    frac = u - cell
    mesh = np.zeros(n**3)
    for corner in np.ndindex(2, 2, 2):
        w = np.prod([frac[:, d] if c else 1 - frac[:, d] for d, c in enumerate(corner)], axis=0)
        index = (((cell[:, 0] + corner[0]) % n) * n + (cell[:, 1] + corner[1]) % n) * n + (cell[:, 2] + corner[2]) % n
        mesh += np.bincount(index, weights=w, minlength=n**3)
    return mesh.reshape(n, n, n)


def self_conjugate(n, shells):
    """Per shell [1 + b, 2 + b) k_f: the modes that are their own negative (components 0 or N/2)."""
    s = np.zeros(shells, dtype=np.int64)
    for c in np.array(np.meshgrid([0, n // 2], [0, n // 2], [0, n // 2])).reshape(3, -1).T:
        r = np.sqrt(float(np.sum(c**2)))
        if 1 <= r < shells + 1:
            s[int(r) - 1] += 1
    return s


def self_conjugate_sums(meshes, n, p, los):
    """At |n| = N/2 the three modes (N/2, 0, 0), (0, N/2, 0), (0, 0, N/2), each its own negative: their
    |n|, and V Re(x y*) (2 ell + 1) L_ell(mu) for ell = 0, 2, 4 of the meshes x, y (one mesh: x = y),
    x and y their rfftn / N^3 divided by the window sinc^p of each axis (p = 0: none)."""
    x, y = (np.fft.rfftn(m.astype(np.float64)) / n**3 for m in (meshes * 2)[:2])
    window = np.sinc(0.5)**(2 * p)  # one axis at n_d = N/2, the others at 0; for x and y both
    legendre = {0: lambda mu: 1.0, 2: lambda mu: (3 * mu**2 - 1) / 2, 4: lambda mu: (35 * mu**4 - 30 * mu**2 + 3) / 8}
    sums = {"k": 3 * (n // 2) * 2 * np.pi / BOX, 0: 0.0, 2: 0.0, 4: 0.0}
    for axis in range(3):
        index = [0, 0, 0]
        index[axis] = n // 2
        value = BOX**3 * np.real(x[tuple(index)] * np.conj(y[tuple(index)])) / window
        for ell in (0, 2, 4):
            sums[ell] += (2 * ell + 1) * value * legendre[ell](1.0 if axis == los else 0.0)
    return sums


def bispec_power(delta, **options):
    return bispec.measure(delta=delta, box=BOX, dk=1.0, kmin=2 * np.pi / BOX, multipoles=(0, 2, 4),
                          bispectrum=False, **options)


class Table:
    """Max relative differences of bispec's columns against Pylians' rows, the shells below k_Ny
    and the last shell apart."""

    def __init__(self):
        self.rows = []

    def compare(self, label, table, k3d, pk, nmodes, n, sc):
        """sc: self_conjugate_sums of the mesh, to weigh bispec's last shell as Pylians does."""
        shells = len(table["n_modes"])
        assert shells == n // 2, (shells, n)
        counts_ok = np.array_equal(np.asarray(table["n_modes"], dtype=np.int64),
                                   2 * np.rint(nmodes[:shells]).astype(np.int64) - self_conjugate(n, shells))
        print(f"{label}: {shells} shells, n_modes = 2 Nmodes3D - s_b in every shell: {counts_ok}")
        columns = [("k", "k", table["k_eff"], k3d[:shells])]
        for ell in (0, 2, 4):
            columns.append((f"P{ell}", ell, table[f"P{ell}"], pk[:shells, ell // 2]))
        p0 = np.asarray(table["P0"])
        m, s = float(table["n_modes"][-1]), 3
        for name, key, mine, theirs in columns:
            mine, theirs = np.array(mine, dtype=np.float64), np.asarray(theirs)
            rel = np.abs(mine / theirs - 1)
            of_p0 = np.abs(mine - theirs) / np.abs(p0)
            reweighted = (m * mine[-1] + sc[key]) / (m + s)
            last = abs(reweighted / theirs[-1] - 1)
            print(f"  {name:3s} max |bispec/Pylians - 1| {np.max(rel[:-1]):.2e} (shell {np.argmax(rel[:-1])}), "
                  f"max |diff|/P0 {np.max(of_p0[:-1]):.2e}; k_Ny shell {rel[-1]:.2e} as measured, "
                  f"{last:.2e} with Pylians' weights")
            self.rows.append((label, name, np.max(rel[:-1]), np.max(of_p0[:-1]), rel[-1], last))
        return counts_ok

    def summary(self):
        print("\nsummary (shells below k_Ny; the k_Ny shell apart):")
        print(f"  {'case':50s} {'col':3s} {'max rel':>9s} {'max/P0':>9s} {'k_Ny':>9s} {'reweighed':>9s}")
        for label, name, rel, of_p0, last, reweighted in self.rows:
            print(f"  {label:50s} {name:3s} {rel:9.2e} {of_p0:9.2e} {last:9.2e} {reweighted:9.2e}")


def comparison(PKL, MASL, n):
    kf, nx, _, nz, _ = mode_grid(n)
    modes = gaussian_modes(n, 11)
    a = field(modes, n, 0.5, nz)
    b = (0.8 * field(modes, n, 1.0, nz) + 0.5 * field(gaussian_modes(n, 12), n, 1.0, nz)).astype(np.float32)
    t = Table()
    ok = True

    theirs = quiet_call(PKL.Pk, a, BOX, 2, "None", 1, False)
    r = bispec_power(a, los="z")
    ok &= t.compare("Gaussian A, MAS None, los z", r.power, theirs.k3D, theirs.Pk, theirs.Nmodes3D, n,
                    self_conjugate_sums([a], n, 0, 2))

    ax = field(modes, n, 0.5, nx)
    theirs = quiet_call(PKL.Pk, ax, BOX, 0, "None", 1, False)
    r = bispec_power(ax, los="x")
    ok &= t.compare("Gaussian A about x, MAS None, axis 0 / los x", r.power, theirs.k3D, theirs.Pk,
                    theirs.Nmodes3D, n, self_conjugate_sums([ax], n, 0, 0))

    theirs = quiet_call(PKL.XPk, [a, b], BOX, 2, ["None", "None"], 1)
    r = bispec_power([a, b], los="z")
    g = r.groups
    ok &= t.compare("XPk: P_AA, MAS None, los z", g["power_AA"], theirs.k3D, theirs.Pk[:, :, 0],
                    theirs.Nmodes3D, n, self_conjugate_sums([a], n, 0, 2))
    ok &= t.compare("XPk: P_BB", g["power_BB"], theirs.k3D, theirs.Pk[:, :, 1], theirs.Nmodes3D, n,
                    self_conjugate_sums([b], n, 0, 2))
    ok &= t.compare("XPk: cross P_AB", g["power_AB"], theirs.k3D, theirs.XPk[:, :, 0], theirs.Nmodes3D, n,
                    self_conjugate_sums([a, b], n, 0, 2))

    pos = zeldovich_particles(n, 21)
    number = np.zeros((n, n, n), dtype=np.float32)
    MASL.MA(pos, number, BOX, "CIC")
    delta = (number / np.mean(number, dtype=np.float64) - 1.0).astype(np.float32)
    theirs = quiet_call(PKL.Pk, delta, BOX, 2, "CIC", 1, False)
    r = bispec_power(delta, los="z", mas="cic")
    sc = self_conjugate_sums([delta], n, 2, 2)
    ok &= t.compare("CIC mesh (MASL.MA), MAS CIC / mas=cic, los z", r.power, theirs.k3D, theirs.Pk,
                    theirs.Nmodes3D, n, sc)
    r = bispec.measure(positions=pos.astype(np.float64), box=BOX, ngrid=n, mas="cic", shot_noise="none",
                       dk=1.0, kmin=kf, multipoles=(0, 2, 4), los="z", bispectrum=False)
    ok &= t.compare("bispec paints the particles (CIC) itself", r.power, theirs.k3D, theirs.Pk,
                    theirs.Nmodes3D, n, sc)
    number = cic_float64(pos, n)
    delta64 = number / np.mean(number) - 1.0
    print(f"  Pylians' float32 CIC against a float64 one of the same particles: max |delta difference| "
          f"{np.max(np.abs(delta64 - delta)):.1e}")
    theirs = quiet_call(PKL.Pk, delta64.astype(np.float32), BOX, 2, "CIC", 1, False)
    ok &= t.compare("bispec paints itself; Pylians Pk of a float64 CIC", r.power, theirs.k3D, theirs.Pk,
                    theirs.Nmodes3D, n, self_conjugate_sums([delta64], n, 2, 2))
    t.summary()
    print(f"mode counts as stated in every case: {bool(ok)}")


def clean_environment():
    """This process's environment without what its own MPI start (import bispec) set."""
    return {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "PRTE_", "OPAL_"))}


def none(_):
    """A call's result dropped: run() times the call itself."""
    return None


def timing(PKL, n, repeat, program):
    kf = 2 * np.pi / BOX
    delta = np.random.default_rng(1).normal(size=(n, n, n)).astype(np.float32)
    load = os.getloadavg()
    with tempfile.TemporaryDirectory() as work:
        with h5py.File(f"{work}/mesh.h5", "w") as f:
            f["delta"] = delta
            f["delta"].attrs["BoxSize"] = BOX
        times = {}

        def run(name, function):
            start = time.perf_counter()
            seconds = function()
            wall = time.perf_counter() - start
            times.setdefault(name, []).append(seconds if seconds is not None else wall)
            if seconds is not None:
                times.setdefault(name + " (process)", []).append(wall)

        def program_run(threads):
            command = [program, "measure", "--input", f"{work}/mesh.h5", "--output", f"{work}/p.h5",
                       "--overwrite", "--no-bispectrum", "--dk", "1", "--kmin", repr(kf), "--multipoles",
                       "0,2,4", "--los", "z", "--threads", str(threads)]
            log = subprocess.run(command, capture_output=True, text=True, check=True,
                                 env=clean_environment()).stdout
            return float(DONE.search(log).group(1))

        for _ in range(repeat):
            for threads in (1, 2):
                run(f"Pylians Pk, {threads} thread(s)",
                    lambda: none(quiet_call(PKL.Pk, delta, BOX, 2, "None", threads, False)))
                run(f"bispec.measure(bispectrum=False), {threads} thread(s)",
                    lambda: none(bispec_power(delta, los="z", threads=threads)))
                run(f"program --no-bispectrum, {threads} thread(s)", lambda: program_run(threads))
    print(f"\n{n}^3 float32 Gaussian mesh, one process, {repeat} alternated runs; load average before "
          f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, after {' '.join(f'{x:.2f}' for x in os.getloadavg())}:")
    for name, values in times.items():
        print(f"  {name:52s} min {min(values):.3f} s  ({', '.join(f'{v:.3f}' for v in values)})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--pylians", default=os.environ.get("PYLIANS3"),
                        help="a Pylians3 checkout with its extensions built (default: $PYLIANS3)")
    parser.add_argument("--n", type=int, default=128, help="mesh of the comparison (default 128)")
    parser.add_argument("--time-n", type=int, default=256, help="mesh of the timing (default 256; 0: none)")
    parser.add_argument("--repeat", type=int, default=3, help="alternated timing runs (default 3)")
    args = parser.parse_args()
    PKL, MASL = load_pylians(args.pylians)
    comparison(PKL, MASL, args.n)
    if args.time_n:
        timing(PKL, args.time_n, args.repeat, os.environ.get("BISPEC_BIN", "build/bin/bispec"))


if __name__ == "__main__":
    main()
