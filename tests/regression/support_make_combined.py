#!/usr/bin/env python3
"""Writes a synthetic suite results directory for testing scripts/plot_suite.py.

Produces DIR/combined/z{z}.h5 in the layout of `bispec combine` (docs/conventions.md: Realization
suites) and, optionally, the theory tables (z{z}.theory.txt, z{z}.power_theory.txt) the suite writes
beside them. The shape-set tables are left to `bispec shapes`, as the program decides what a set is. The numbers come from a toy model computed here (a smooth linear P with a power-law
growth, tree-level F2 bispectrum, a local-fNL-like B0 ~ fNL P^(3/2), Gaussian noise of the size of
the Gaussian error on the mean), not from bispec: the point is realistic shapes and signs for the
plots, and a layout a plotting script can be checked against, without running a suite.

Usage: support_make_combined.py DIR [--redshifts 0,1,2] [--box 1600] [--ngrid 64] [--dk 3]
       [--realizations 8] [--fnl 100] [--no-minus] [--no-theory] [--seed 1]
"""
import argparse
import math
import os
import sys

try:
    import h5py
    import numpy as np
except ImportError as exc:  # pragma: no cover - environment problem, reported in one line
    sys.exit(f"support_make_combined.py: {exc.name} is missing (Debian: python3-h5py, python3-numpy)")


def toy_linear_power(k, z):
    """A smooth, CDM-like P_lin(k, z) in (Mpc/h)^3 with growth 1/(1+z) (toy, not EH98)."""
    k0 = 0.02
    shape = 2.0e4 * (k / k0) / (1.0 + (k / k0) ** 1.5) ** 2.2
    wiggles = 1.0 + 0.05 * np.sin(k * 105.0) * np.exp(-((k / 0.25) ** 2))
    return shape / (1.0 + z) ** 2, shape * wiggles / (1.0 + z) ** 2


def f2_kernel(ka, kb, kc):
    """Tree-level F2 for the pair (ka, kb), cos from the closing side kc (docs/conventions.md: Triangles)."""
    mu = (kc ** 2 - ka ** 2 - kb ** 2) / (2.0 * ka * kb)
    return 5.0 / 7.0 + 0.5 * mu * (ka / kb + kb / ka) + 2.0 / 7.0 * mu ** 2


def tree_bispectrum(k1, k2, k3, p):
    p1, p2, p3 = p(k1), p(k2), p(k3)
    return 2.0 * (f2_kernel(k1, k2, k3) * p1 * p2 + f2_kernel(k1, k3, k2) * p1 * p3
                  + f2_kernel(k2, k3, k1) * p2 * p3)


def toy_b0(k1, k2, k3, p, fnl):
    """Local-shape primordial term ~ fNL sum P_i P_j (M_k/M_i M_j) with M ~ k^2 (toy)."""
    m = lambda k: (k / 0.05) ** 2 / (1.0 + (k / 0.1) ** 2)
    total = 0.0
    for a, b, c in ((k1, k2, k3), (k1, k3, k2), (k2, k3, k1)):
        total = total + p(a) * p(b) * m(c) / (m(a) * m(b))
    return 2e-5 * fnl * total


def write_table(path, columns, rows, header=()):
    with open(path, "w") as out:
        for name, value in header:
            out.write(f"# {name}: {value}\n")
        out.write("# columns: " + " ".join(columns) + "\n")
        for row in rows:
            out.write(" ".join(f"{v:.8g}" for v in row) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir")
    parser.add_argument("--redshifts", default="0,1,2")
    parser.add_argument("--box", type=float, default=1600.0)
    parser.add_argument("--ngrid", type=int, default=64)
    parser.add_argument("--dk", type=float, default=3.0)
    parser.add_argument("--realizations", type=int, default=8)
    parser.add_argument("--fnl", type=float, default=100.0)
    parser.add_argument("--no-minus", action="store_true", help="no -fNL members: no even_* columns")
    parser.add_argument("--no-theory", action="store_true")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    rng = np.random.default_rng(args.seed)
    kf = 2.0 * math.pi / args.box
    width = args.dk * kf
    kmin = width / 2.0
    n_power = int(math.floor((math.pi * args.ngrid / args.box - kmin) / width))
    n_bispec = int(math.floor((args.ngrid * kf / 3.0 - kmin) / width + 1e-9))
    centres = kmin + (np.arange(n_power) + 0.5) * width
    combined = os.path.join(args.dir, "combined")
    os.makedirs(combined, exist_ok=True)
    R = args.realizations
    fnl = args.fnl

    triangles = [(i, j, l) for i in range(n_bispec) for j in range(i, n_bispec)
                 for l in range(j, n_bispec) if centres[l] <= centres[i] + centres[j] + 1e-12]
    if not triangles:
        sys.exit("support_make_combined.py: grid too small for any triangle")
    i1, i2, i3 = (np.array(c) for c in zip(*triangles))
    k1, k2, k3 = centres[i1], centres[i2], centres[i3]
    # Effective sides: slightly above the centres (more modes at larger q), as the paper explains.
    k1e, k2e, k3e = (k * (1.0 + 0.02 * width / k) for k in (k1, k2, k3))
    # Flat (k3 = k1 + k2) shell triples get an effective triangle that closes.
    k3e = np.minimum(k3e, 0.999 * (k1e + k2e))
    cos12 = (k3e ** 2 - k1e ** 2 - k2e ** 2) / (2.0 * k1e * k2e)
    ntri = np.maximum(1, np.round(8 * math.pi ** 2 * k1 * k2 * k3 * width ** 3 / kf ** 6)).astype(np.int64)
    s_b = np.where((i1 == i2) & (i2 == i3), 6.0, np.where((i1 == i2) | (i2 == i3), 2.0, 1.0))

    for zs in args.redshifts.split(","):
        z = float(zs)
        tag = f"{z:g}"
        p_nw = lambda k: toy_linear_power(k, z)[0]
        p_lin = lambda k: toy_linear_power(k, z)[1]
        # A mild non-linear boost so that data and tree level differ as in the paper.
        p_nl = lambda k: p_lin(k) * (1.0 + (k / (0.25 * (1 + z))) ** 2)
        # Power spectrum.
        k_eff = centres * (1.0 + 0.01 * width / centres)
        n_modes = np.round(4 * math.pi * centres ** 2 * width / kf ** 3).astype(np.int64)
        p_g = p_nl(k_eff)
        p_err = p_g * np.sqrt(2.0 / n_modes / R)
        p12 = 1e-4 * fnl * p_lin(k_eff) * (k_eff / 0.1)
        power = {
            "k_center": centres, "k_eff": k_eff, "n_modes": n_modes,
            "P_G_mean": p_g + rng.normal(0, p_err), "P_G_err": p_err,
            "P_NG_mean": p_g + p12 + rng.normal(0, p_err), "P_NG_err": p_err,
            "ratio_mean": 1 + p12 / p_g + rng.normal(0, 0.1 * np.abs(p12 / p_g) + 1e-5),
            "ratio_err": 0.1 * np.abs(p12 / p_g) + 1e-5,
            "diff_mean": p12 + rng.normal(0, 0.1 * np.abs(p12)), "diff_err": 0.1 * np.abs(p12),
        }
        if not args.no_minus:
            even = 1e-4 * p_g
            power["even_mean"] = even + rng.normal(0, 0.3 * even)
            power["even_err"] = 0.3 * even
        # Bispectrum.
        b_tree = tree_bispectrum(k1e, k2e, k3e, p_lin)
        b_g = tree_bispectrum(k1e, k2e, k3e, p_nl)
        b0 = toy_b0(k1e, k2e, k3e, p_lin, fnl)
        # Error on the mean from the Gaussian variance (docs/conventions.md: Estimators) with a toy B/P^2 ~ 1.
        b_err = np.sqrt(s_b * p_nl(k1) * p_nl(k2) * p_nl(k3) / ntri / R) * np.sqrt(p_nl(k1))
        b_err = np.maximum(b_err, 1e-3 * np.abs(b_g))
        q_den = p_nl(k1e) * p_nl(k2e) + p_nl(k1e) * p_nl(k3e) + p_nl(k2e) * p_nl(k3e)
        diff_err = 0.05 * np.abs(b0) + 1e-3 * np.abs(b_g) * 0.1
        bispectrum = {
            "i1": i1, "i2": i2, "i3": i3, "k1": k1, "k2": k2, "k3": k3,
            "k1_eff": k1e, "k2_eff": k2e, "k3_eff": k3e, "cos12_eff": cos12, "ntri": ntri,
            "B_G_mean": b_g + rng.normal(0, b_err), "B_G_err": b_err,
            "B_NG_mean": b_g + b0 + rng.normal(0, b_err), "B_NG_err": b_err,
            "Q_G_mean": (b_g + rng.normal(0, b_err)) / q_den, "Q_G_err": b_err / q_den,
            "ratio_mean": 1 + b0 / b_g + rng.normal(0, diff_err / np.abs(b_g)),
            "ratio_err": diff_err / np.abs(b_g),
            "diff_mean": b0 + rng.normal(0, diff_err), "diff_err": diff_err,
        }
        if not args.no_minus:
            even = 2e-3 * b0 ** 2 / b_g
            bispectrum["even_mean"] = even + rng.normal(0, 0.3 * np.abs(even))
            bispectrum["even_err"] = 0.3 * np.abs(even)

        path = os.path.join(combined, f"z{tag}.h5")
        with h5py.File(path, "w") as f:
            f.attrs["n_realizations"] = R
            f.attrs["fnl"] = fnl
            f.attrs["redshift"] = z
            f.attrs["seeds"] = np.arange(1, R + 1)
            f.attrs["box_size"] = args.box
            f.attrs["ngrid"] = args.ngrid
            f.attrs["dk"] = args.dk
            f.attrs["kmin"] = kmin
            f.attrs["kmax"] = kmin + n_bispec * width
            # The rest of what `bispec combine` writes, so that `bispec shapes` reads the file.
            f.attrs["n_particles"] = np.uint64(args.ngrid ** 3)
            f.attrs["fields_made_by"] = "synthetic"
            f.attrs["mas"] = "cic"
            f.attrs["interlacing"] = 1
            f.attrs["version"] = "synthetic"
            f.attrs["inputs"] = ""
            power["k_lo"] = centres - width / 2
            power["k_hi"] = centres + width / 2
            for name, group in (("power", power), ("bispectrum", bispectrum)):
                g = f.create_group(name)
                for column, values in group.items():
                    g.create_dataset(column, data=values)

        if not args.no_theory:
            b112_nw = tree_bispectrum(k1e, k2e, k3e, p_nw)
            rows = zip(i1, i2, i3, k1e, k2e, k3e, b0, b_tree, b0 + b_tree,
                       0.8 * b_g, b0 + b112_nw)
            write_table(os.path.join(combined, f"z{tag}.theory.txt"),
                        "i1 i2 i3 k1 k2 k3 B0 B112 B_tree B_sc01 B_tree_nowiggle".split(), rows,
                        [("z", tag), ("fnl", f"{fnl:g}"), ("from", path)])
            k = np.geomspace(1e-3, 1.0, 120)
            pl = p_lin(k)
            p22 = pl * (k / (0.3 * (1 + z))) ** 2
            p13 = -0.5 * p22
            p12t = 1e-4 * fnl * pl * (k / 0.1)
            write_table(os.path.join(combined, f"z{tag}.power_theory.txt"),
                        "k P_lin P_nowiggle P22 P13 P12 P_1loop".split(),
                        zip(k, pl, p_nw(k), p22, p13, p12t, pl + p22 + p13 + p12t),
                        [("z", tag), ("fnl", f"{fnl:g}")])



if __name__ == "__main__":
    main()
