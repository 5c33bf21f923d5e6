#!/usr/bin/env python3
"""Draws the figures of Sefusatti, Crocce & Desjacques (2010) from a `bispec suite` results directory.

Reads DIR/combined/z*.h5 (the combined files of SPEC section 9) and, where they exist, the theory
tables beside them (z{z}.theory.txt from `bispec theory bispectrum --from`, z{z}.power_theory.txt
from `bispec theory power`) and the suite's shape-set tables (z{z}.equilateral.txt, ...). Writes one
figure per shape set and one for P(k), laid out as in the paper's figures: one column per redshift
(sorted), and from top to bottom

  bispectrum (equilateral B(k,k,k), isosceles B(2k,2k,k), squeezed B(dk,k,k), against k):
    1. B_G                      Gaussian initial conditions, mean over realizations
    2. B_G / B_tree(no-wiggle)  ratio to the Gaussian tree level with EH98's no-wiggle spectrum
    3. B(+fNL) / B(0)           mean over realizations of the per-realization ratio
    4. B(+fNL) - B(0)           idem for the difference
    5. [B(+fNL) + B(-fNL) - 2B(0)] / 2
  generic sets B(k1, k2, theta): the same with Q_G in the first row, against theta_eff / pi;
  power spectrum: P_G, P_G / P_nowiggle, ratio, difference, even combination, against k_eff.

Points carry the error on the mean (sample standard deviation / sqrt(R), as combined). Theory lines
(short-dashed: tree level; continuous: one loop, when the tables carry one-loop columns;
long-dashed green: Scoccimarro & Couchman 2001) are evaluated at the effective triangles. At tree
level the fNL rows are ratio = 1 + B0/B112, difference = B0 and even = 0 (paper eqs. B0, B112I).
A theory table computed for another fNL than the combined file is rescaled (B0 and the one-loop
terms linear in fNL by the ratio of the fNLs, the trispectrum term B112II by its square).

Usage: plot_suite.py DIR [--output PLOTDIR] [--format png] [--bispec PATH] [--generic1 K1,K2]
                         [--generic2 K1,K2] [--dpi 110] [--quiet]
"""
import argparse
import glob
import math
import os
import re
import subprocess
import sys

PROG = "plot_suite.py"


def fail(message):
    """One line on stderr and a non-zero exit, as every bispec tool does."""
    sys.stderr.write(f"{PROG}: {message}\n")
    sys.exit(1)


def import_dependencies():
    """numpy, h5py and matplotlib (Agg backend), or a one-line message naming the Debian package."""
    missing = []
    modules = {}
    for module, package in (("numpy", "python3-numpy"), ("h5py", "python3-h5py"),
                            ("matplotlib", "python3-matplotlib")):
        try:
            modules[module] = __import__(module)
        except ImportError:
            missing.append((module, package))
    if missing:
        names = ", ".join(m for m, _ in missing)
        packages = " ".join(p for _, p in missing)
        hint = ""
        if sys.executable != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
            # pyenv, conda or a venv earlier in PATH does not see Debian's packages.
            hint = f" (Debian's packages are for /usr/bin/python3; this is {sys.executable})"
        fail(f"{names} missing: install Debian's {packages} (apt-get install {packages}){hint}")
    modules["matplotlib"].use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)
    modules["plt"] = plt
    return modules


# --------------------------------------------------------------------------------------------
# Reading


def read_table(path):
    """A whitespace table with `#` comment lines: returns (header dict, {column: array}).

    The column names come from the last `#` line whose word count equals the number of fields
    (`# columns: a b c` or `# a b c`); `# name: value` lines fill the header dict.
    """
    header, comments, rows = {}, [], []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                text = line.lstrip("#").strip()
                comments.append(text)
                m = re.match(r"^([A-Za-z_][\w.-]*):\s*(.*)$", text)
                if m and m.group(1) != "columns":
                    header[m.group(1)] = m.group(2)
                continue
            rows.append(line.split())
    if not rows:
        return header, {}
    width = len(rows[0])
    names = None
    for text in comments:
        words = text[len("columns:"):].split() if text.startswith("columns:") else text.split()
        if len(words) == width:
            names = words
    if names is None:
        raise ValueError(f"{path}: no `#` line names its {width} columns")
    data = {}
    for c, name in enumerate(names):
        values = []
        for r, row in enumerate(rows):
            if len(row) != width:
                raise ValueError(f"{path}: data row {r + 1} has {len(row)} fields, expected {width}")
            values.append(float(row[c]))
        data[name] = np.array(values)
    return header, data


def header_float(header, name):
    try:
        return float(header[name])
    except (KeyError, ValueError):
        return None


class Redshift:
    """One combined file with its theory and shape-set tables."""

    def __init__(self, path):
        self.path = path
        self.tag = re.match(r"^z(.+)\.h5$", os.path.basename(path)).group(1)
        with h5py.File(path, "r") as f:
            self.attrs = {k: (v.item() if hasattr(v, "item") and getattr(v, "size", 2) == 1 else v)
                          for k, v in f.attrs.items()}
            for group in ("bispectrum", "power"):
                if group not in f:
                    raise ValueError(f"{path}: no group '{group}' (not a combined file?)")
            self.b = {k: f["bispectrum"][k][()] for k in f["bispectrum"].keys()}
            self.p = {k: f["power"][k][()] for k in f["power"].keys()}
        for column in ("i1", "i2", "i3", "k1", "k2", "k3", "k1_eff", "k2_eff", "k3_eff", "B_G_mean"):
            if column not in self.b:
                raise ValueError(f"{path}: bispectrum has no column '{column}'")
        self.z = float(self.attrs.get("redshift", self.tag))
        self.fnl = float(self.attrs.get("fnl", 0.0))
        self.n_real = self.attrs.get("n_realizations")
        box = self.attrs.get("box_size")
        dk = self.attrs.get("dk", 3.0)
        centres = np.unique(np.concatenate([self.b["k1"], self.b["k2"], self.b["k3"]]))
        if box:
            self.width = float(dk) * 2 * math.pi / float(box)
        elif len(centres) > 1:
            self.width = float(np.min(np.diff(centres)))
        else:
            self.width = float(centres[0]) if len(centres) else 1.0
        self.theory_b = self.theory_p = None
        self.theory_b_path = self.theory_p_path = None
        self.notes = []

    def sibling(self, suffix):
        return os.path.join(os.path.dirname(self.path), f"z{self.tag}.{suffix}")

    def load_theory(self, directories):
        for d in directories:
            path = os.path.join(d, f"z{self.tag}.theory.txt")
            if self.theory_b is None and os.path.exists(path):
                self.theory_b_path = path
                self.theory_b = read_table(path)
            path = os.path.join(d, f"z{self.tag}.power_theory.txt")
            if self.theory_p is None and os.path.exists(path):
                self.theory_p_path = path
                self.theory_p = read_table(path)

    def fnl_scale(self, header, path):
        """Factor turning the table's fNL-linear terms into this file's fNL (None: impossible)."""
        table_fnl = header_float(header, "fnl")
        if table_fnl is None:
            return 1.0
        if table_fnl == self.fnl:
            return 1.0
        if table_fnl == 0.0:
            self.notes.append(f"{os.path.basename(path)} has fnl 0: no fNL theory (rerun it with "
                              f"--fnl {self.fnl:g})")
            return None
        return self.fnl / table_fnl


# --------------------------------------------------------------------------------------------
# Shape sets


def own_selection(zd, name, generic):
    """Row indices and x values of a shape set, chosen from the bin indices of the combined file."""
    b = zd.b
    i1, i2, i3 = b["i1"].astype(int), b["i2"].astype(int), b["i3"].astype(int)
    tol = 1e-3 * zd.width
    if name == "equilateral":
        rows = np.flatnonzero((i1 == i2) & (i2 == i3))
        return rows, b["k1_eff"][rows]
    if name == "isosceles":  # B(2k, 2k, k): sorted sides (k, 2k, 2k)
        rows = np.flatnonzero((i2 == i3) & (np.abs(b["k2"] - 2 * b["k1"]) < tol))
        return rows, b["k1_eff"][rows]
    if name == "squeezed":  # B(dk, k, k), dk the first bin
        rows = np.flatnonzero((i1 == i1.min()) & (i2 == i3)) if len(i1) else np.array([], int)
        return rows, b["k2_eff"][rows]
    ka, kb = generic[name]
    centres = {}
    for col, idx in (("k1", i1), ("k2", i2), ("k3", i3)):
        for c, i in zip(b[col], idx):
            centres[i] = c
    bins = np.array(sorted(centres))
    cvals = np.array([centres[i] for i in bins])
    if not len(bins):
        return np.array([], int), np.array([])
    a = int(bins[np.argmin(np.abs(cvals - ka))])
    bb = int(bins[np.argmin(np.abs(cvals - kb))])
    if abs(centres[a] - ka) > zd.width or abs(centres[bb] - kb) > zd.width:
        zd.notes.append(f"{name}: no shells near k1 = {ka:g}, k2 = {kb:g} h/Mpc in z{zd.tag}.h5")
        return np.array([], int), np.array([])
    return generic_rows(zd, a, bb)


def generic_rows(zd, a, bb):
    """Rows holding shells a and bb (the third side free), and theta_eff between sides a and bb."""
    b = zd.b
    sides = np.stack([b["i1"], b["i2"], b["i3"]], axis=1).astype(int)
    keff = np.stack([b["k1_eff"], b["k2_eff"], b["k3_eff"]], axis=1)
    rows, theta = [], []
    for r, t in enumerate(sides):
        t = list(t)
        if a not in t:
            continue
        pa = t.index(a)
        rest = [p for p in range(3) if p != pa]
        pb = next((p for p in rest if t[p] == bb), None)
        if pb is None:
            continue
        pc = ({0, 1, 2} - {pa, pb}).pop()
        if {pa, pb} == {0, 1} and "cos12_eff" in b:
            c = b["cos12_eff"][r]  # the paper's effective angle, eq. thetaeff
        else:
            # Not the (1, 2) pair of the sorted row: the angle of the effective triangle.
            c = (keff[r, pc] ** 2 - keff[r, pa] ** 2 - keff[r, pb] ** 2) / (2 * keff[r, pa] * keff[r, pb])
        rows.append(r)
        theta.append(math.acos(max(-1.0, min(1.0, float(c)))))
    return np.array(rows, dtype=int), np.array(theta) / math.pi


def table_selection(zd, name, generic):
    """Rows of the suite's shape-set table z{z}.{name}.txt, if it exists and matches the h5 rows."""
    path = zd.sibling(f"{name}.txt")
    if not os.path.exists(path):
        return None
    try:
        _, t = read_table(path)
    except (ValueError, OSError) as exc:
        zd.notes.append(f"{exc}; shape set chosen from the combined file")
        return None
    if not t:
        return np.array([], int), np.array([])
    b = zd.b
    if all(c in t for c in ("i1", "i2", "i3")):
        key_h5 = list(zip(b["i1"].astype(int), b["i2"].astype(int), b["i3"].astype(int)))
        key_t = list(zip(t["i1"].astype(int), t["i2"].astype(int), t["i3"].astype(int)))
    elif all(c in t for c in ("k1", "k2", "k3")):
        q = lambda x: int(round(x / zd.width * 1e4))
        key_h5 = [(q(x), q(y), q(w)) for x, y, w in zip(b["k1"], b["k2"], b["k3"])]
        key_t = [(q(x), q(y), q(w)) for x, y, w in zip(t["k1"], t["k2"], t["k3"])]
    else:
        zd.notes.append(f"{os.path.basename(path)} names no i1 i2 i3 or k1 k2 k3 columns")
        return None
    index = {k: r for r, k in enumerate(key_h5)}
    try:
        rows = np.array([index[k] for k in key_t], dtype=int)
    except KeyError:
        zd.notes.append(f"{os.path.basename(path)} has rows not in z{zd.tag}.h5; shape set chosen "
                        "from the combined file")
        return None
    if name in generic:
        if "theta_eff" in t:  # radians, from the suite
            return rows, t["theta_eff"] / math.pi
        common = set(map(int, b["i1"][rows])) | set(map(int, b["i2"][rows])) | set(map(int, b["i3"][rows]))
        for r in rows:
            common &= {int(b["i1"][r]), int(b["i2"][r]), int(b["i3"][r])}
        if len(common) >= 1:
            shells = sorted(common)
            a, bb = shells[0], shells[-1]
            own_rows, x = generic_rows(zd, a, bb)
            keep = np.isin(own_rows, rows)
            return own_rows[keep], x[keep]
        return None
    col = "k2_eff" if name == "squeezed" else "k1_eff"
    return rows, b[col][rows]


# --------------------------------------------------------------------------------------------
# Theory at the rows


def bispectrum_theory(zd, rows):
    """Theory columns at `rows` of the combined file: dict of arrays (missing pieces absent)."""
    if zd.theory_b is None:
        return {}
    header, t = zd.theory_b
    if "B112" not in t:
        return {}
    if all(c in t for c in ("i1", "i2", "i3")):
        index = {k: r for r, k in enumerate(zip(t["i1"].astype(int), t["i2"].astype(int), t["i3"].astype(int)))}
        keys = zip(zd.b["i1"][rows].astype(int), zd.b["i2"][rows].astype(int), zd.b["i3"][rows].astype(int))
        try:
            trows = np.array([index[k] for k in keys], dtype=int)
        except KeyError:
            zd.notes.append(f"{os.path.basename(zd.theory_b_path)} lacks rows of z{zd.tag}.h5")
            return {}
    elif len(t["B112"]) == len(zd.b["i1"]):
        trows = rows
    else:
        return {}
    scale = zd.fnl_scale(header, zd.theory_b_path)
    out = {"B112": t["B112"][trows]}
    b0 = t["B0"][trows] if "B0" in t else np.zeros(len(trows))
    if "B_sc01" in t:
        out["B_sc01"] = t["B_sc01"][trows]
    if "B_tree_nowiggle" in t:
        # B_tree_nowiggle = B0 + B112 with the no-wiggle P when the table's fNL is not 0; the
        # Gaussian reference is its B112 part (B0's wiggles are a per-mille effect on it).
        table_fnl = header_float(header, "fnl") or 0.0
        out["B_ref"] = t["B_tree_nowiggle"][trows] - (b0 if table_fnl != 0 else 0.0)
        out["ref_label"] = "B_tree,nw"
    else:
        out["B_ref"] = out["B112"]
        out["ref_label"] = "B_tree"
        zd.notes.append(f"{os.path.basename(zd.theory_b_path)}: no B_tree_nowiggle column, "
                        "row 2 divides by the tree level with wiggles")
    if scale is not None:
        out["odd_tree"] = b0 * scale
        out["even_tree"] = np.zeros(len(trows))
    one_loop_gauss = ("B222", "B123I", "B123II", "B114")
    one_loop_odd = ("B122I", "B122II", "B113I", "B113II")
    if all(c in t for c in one_loop_gauss + one_loop_odd + ("B112II",)):
        out["G_1loop"] = out["B112"] + sum(t[c][trows] for c in one_loop_gauss)
        if scale is not None:
            out["odd_1loop"] = (b0 + sum(t[c][trows] for c in one_loop_odd)) * scale
            out["even_1loop"] = t["B112II"][trows] * scale ** 2
    return out


def interpolate_power(zd, column, k):
    """Column of the power theory table at k (log-log interpolation), or None."""
    if zd.theory_p is None or column not in zd.theory_p[1]:
        return None
    t = zd.theory_p[1]
    kk, pp = t["k"], t[column]
    good = (kk > 0) & np.isfinite(pp)
    if column in ("P_lin", "P_nowiggle") and np.all(pp[good] > 0):
        return np.exp(np.interp(np.log(k), np.log(kk[good]), np.log(pp[good]), left=np.nan, right=np.nan))
    return np.interp(np.log(k), np.log(kk[good]), pp[good], left=np.nan, right=np.nan)


# --------------------------------------------------------------------------------------------
# Drawing


def fixed_layout(fig):
    """Margins in inches, the same for every figure (tight_layout would take half the run time)."""
    width, height = fig.get_size_inches()
    fig.subplots_adjust(left=0.85 / width, right=1 - 0.15 / width, bottom=0.5 / height,
                        top=1 - 0.75 / height, wspace=0.95 / 3.6, hspace=0.2)


def errorbars(ax, x, y, err, **kw):
    order = np.argsort(x)
    ax.errorbar(x[order], y[order], yerr=None if err is None else err[order], fmt="o", ms=3,
                capsize=1.5, lw=0.8, color="C0", **kw)


def line(ax, x, y, style, **kw):
    if y is None:
        return
    y = np.broadcast_to(y, np.shape(x))
    order = np.argsort(x)
    ax.plot(np.asarray(x)[order], np.asarray(y)[order], style, lw=1.0, **kw)


def set_log_if_positive(ax, *arrays):
    values = np.concatenate([np.ravel(a) for a in arrays if a is not None])
    values = values[np.isfinite(values)]
    if len(values) and np.all(values > 0):
        ax.set_yscale("log")


def column(data, name, rows=None):
    if name not in data:
        return None
    return data[name] if rows is None else data[name][rows]


def note(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=8, color="0.4")


def fnl_label(f):
    return f"{f:+g}" if f else "f"


def draw_bispectrum_figure(name, zlist, selections, generic, args):
    n_cols, n_rows = len(zlist), 5
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(3.6 * n_cols + 0.8, 2.0 * n_rows + 0.8),
                             sharex="col", squeeze=False)
    is_generic = name in generic
    titles = {"equilateral": "equilateral B(k, k, k)", "isosceles": "isosceles B(2k, 2k, k)",
              "squeezed": "squeezed B(Δk, k, k)"}
    if is_generic:
        ka, kb = generic[name]
        titles[name] = f"generic B(k1, k2, θ), k1 ≈ {ka:g}, k2 ≈ {kb:g} h/Mpc"
    f0 = zlist[0].fnl
    fig.suptitle(f"{titles[name]}: mean over {zlist[0].n_real} realizations, fNL = 0, ±{abs(f0):g}",
                 fontsize=10)
    for c, zd in enumerate(zlist):
        rows, x = selections[zd.tag]
        ax = axes[:, c]
        ax[0].set_title(f"z = {zd.z:g}", fontsize=10)
        if len(rows) == 0:
            for a in ax:
                note(a, "no triangles of this set")
            continue
        b = zd.b
        th = bispectrum_theory(zd, rows)
        fs = fnl_label(zd.fnl)
        # Row 1: B_G, or Q_G for the generic sets (paper figs. qbsmA, qbsmB).
        if is_generic:
            y, e = column(b, "Q_G_mean", rows), column(b, "Q_G_err", rows)
            if y is None:
                note(ax[0], "no Q_G_mean in the file")
            else:
                errorbars(ax[0], x, y, e, label="measured")
                k1, k2, k3 = (b[k][rows] for k in ("k1_eff", "k2_eff", "k3_eff"))
                p1, p2, p3 = (interpolate_power(zd, "P_lin", k) for k in (k1, k2, k3))
                if th and p1 is not None:
                    den = p1 * p2 + p1 * p3 + p2 * p3
                    line(ax[0], x, th["B112"] / den, "k--", label="tree level")
                    if "B_sc01" in th:
                        line(ax[0], x, th["B_sc01"] / den, "g-.", dashes=(8, 3), label="SC01")
                    if "G_1loop" in th:
                        # Gaussian one-loop Q with the expanded denominator (Sefusatti 2009; docs/theory.md):
                        # Q = (B112 + B_loop,G)/S - B112 S'/S^2, S' from P22 + P13 at each side.
                        d1, d2, d3 = (None if interpolate_power(zd, "P22", k) is None else
                                      interpolate_power(zd, "P22", k) + interpolate_power(zd, "P13", k)
                                      for k in (k1, k2, k3))
                        if d1 is None:
                            zd.notes.append("one-loop Q needs P22, P13 in the power theory table: not drawn")
                        else:
                            dden = p1 * d2 + d1 * p2 + p1 * d3 + d1 * p3 + p2 * d3 + d2 * p3
                            line(ax[0], x, th["G_1loop"] / den - th["B112"] * dden / den ** 2, "k-",
                                 label="one loop")
            ax[0].set_ylabel("Q_G")
        else:
            y, e = b["B_G_mean"][rows], column(b, "B_G_err", rows)
            errorbars(ax[0], x, y, e, label="measured")
            if th:
                line(ax[0], x, th["B112"], "k--", label="tree level")
                if "G_1loop" in th:
                    line(ax[0], x, th["G_1loop"], "k-", label="one loop")
                if "B_sc01" in th:
                    line(ax[0], x, th["B_sc01"], "g--", dashes=(8, 3), label="SC01")
            set_log_if_positive(ax[0], y)
            ax[0].set_ylabel("B_G [(Mpc/h)⁶]")
        # Row 2: B_G over the Gaussian no-wiggle tree level.
        if th:
            ref = th["B_ref"]
            errorbars(ax[1], x, b["B_G_mean"][rows] / ref, None if column(b, "B_G_err") is None
                      else b["B_G_err"][rows] / np.abs(ref))
            line(ax[1], x, th["B112"] / ref, "k--")
            if "G_1loop" in th:
                line(ax[1], x, th["G_1loop"] / ref, "k-")
            if "B_sc01" in th:
                line(ax[1], x, th["B_sc01"] / ref, "g--", dashes=(8, 3))
            ax[1].set_ylabel(f"B_G / {th['ref_label']}")
        else:
            note(ax[1], "no theory table")
            ax[1].set_ylabel("B_G / B_tree,nw")
        # Rows 3-5: the fNL combinations, per realization then averaged (SPEC section 9).
        for r, (key, label) in enumerate((("ratio", f"B({fs}) / B(0)"), ("diff", f"B({fs}) − B(0)"),
                                          ("even", "[B(+f) + B(−f) − 2B(0)] / 2")), start=2):
            y, e = column(b, f"{key}_mean", rows), column(b, f"{key}_err", rows)
            ax[r].set_ylabel(label, fontsize=8)
            if y is None:
                note(ax[r], "no −fNL members" if key == "even" else f"no {key}_mean in the file")
                continue
            errorbars(ax[r], x, y, e)
            ax[r].axhline(1.0 if key == "ratio" else 0.0, color="0.7", lw=0.6, zorder=0)
            if not th or "odd_tree" not in th:
                continue
            # One loop: B(+f) - B(0) = odd + even (B112II is even in fNL), B(0) = G_1loop.
            if key == "ratio":
                line(ax[r], x, 1 + th["odd_tree"] / th["B112"], "k--")
                if "odd_1loop" in th:
                    line(ax[r], x, 1 + (th["odd_1loop"] + th["even_1loop"]) / th["G_1loop"], "k-")
            elif key == "diff":
                line(ax[r], x, th["odd_tree"], "k--")
                if "odd_1loop" in th:
                    line(ax[r], x, th["odd_1loop"] + th["even_1loop"], "k-")
            else:
                line(ax[r], x, th["even_tree"], "k--")
                if "even_1loop" in th:
                    line(ax[r], x, th["even_1loop"], "k-")
        ax[-1].set_xlabel("θ_eff / π" if is_generic else "k [h/Mpc]")
    handles, labels = [], []
    for a in axes[0]:
        h, l = a.get_legend_handles_labels()
        for hh, ll in zip(h, l):
            if ll not in labels:
                handles.append(hh)
                labels.append(ll)
    if handles:
        axes[0][0].legend(handles, labels, fontsize=7, frameon=False)
    fixed_layout(fig)
    path = os.path.join(args.output, f"bispectrum_{name}.{args.format}")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


def draw_power_figure(zlist, args):
    n_cols, n_rows = len(zlist), 5
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(3.6 * n_cols + 0.8, 2.0 * n_rows + 0.8),
                             sharex="col", squeeze=False)
    fig.suptitle(f"P(k): mean over {zlist[0].n_real} realizations, fNL = 0, ±{abs(zlist[0].fnl):g}",
                 fontsize=10)
    for c, zd in enumerate(zlist):
        p = zd.p
        ax = axes[:, c]
        ax[0].set_title(f"z = {zd.z:g}", fontsize=10)
        k = column(p, "k_eff")
        if k is None:
            k = column(p, "k_center")
        y = column(p, "P_G_mean")
        if k is None or y is None or len(k) == 0:
            for a in ax:
                note(a, "no power spectrum in the file")
            continue
        fs = fnl_label(zd.fnl)
        errorbars(ax[0], k, y, column(p, "P_G_err"), label="measured")
        set_log_if_positive(ax[0], y)
        ax[0].set_ylabel("P_G [(Mpc/h)³]")
        p_lin, p_nw = interpolate_power(zd, "P_lin", k), interpolate_power(zd, "P_nowiggle", k)
        scale = None
        one_loop = zd.theory_p is not None and all(c_ in zd.theory_p[1] for c_ in ("P22", "P13", "P12"))
        if zd.theory_p is not None:
            scale = zd.fnl_scale(zd.theory_p[0], zd.theory_p_path)
        p_g1 = p12 = None
        if one_loop:
            p_g1 = p_lin + interpolate_power(zd, "P22", k) + interpolate_power(zd, "P13", k)
            p12 = None if scale is None else interpolate_power(zd, "P12", k) * scale
        line(ax[0], k, p_lin, "k--", label="linear")
        line(ax[0], k, p_g1, "k-", label="one loop")
        if p_nw is not None:
            err = column(p, "P_G_err")
            errorbars(ax[1], k, y / p_nw, None if err is None else err / p_nw)
            line(ax[1], k, p_lin / p_nw, "k--")
            line(ax[1], k, None if p_g1 is None else p_g1 / p_nw, "k-")
        else:
            note(ax[1], "no power theory table")
        ax[1].set_ylabel("P_G / P_nw")
        for r, (key, label) in enumerate((("ratio", f"P({fs}) / P(0)"), ("diff", f"P({fs}) − P(0)"),
                                          ("even", "[P(+f) + P(−f) − 2P(0)] / 2")), start=2):
            yy, e = column(p, f"{key}_mean"), column(p, f"{key}_err")
            ax[r].set_ylabel(label, fontsize=8)
            if yy is None:
                note(ax[r], "no −fNL members" if key == "even" else f"no {key}_mean in the file")
                continue
            errorbars(ax[r], k, yy, e)
            ax[r].axhline(1.0 if key == "ratio" else 0.0, color="0.7", lw=0.6, zorder=0)
            if zd.theory_p is None:
                continue
            # P does not depend on fNL at tree level; P12 is its one-loop fNL term (paper eq. Pexp).
            line(ax[r], k, 1.0 if key == "ratio" else 0.0, "k--")
            if p12 is not None:
                if key == "ratio":
                    line(ax[r], k, 1 + p12 / p_g1, "k-")
                elif key == "diff":
                    line(ax[r], k, p12, "k-")
        ax[-1].set_xlabel("k [h/Mpc]")
    h, l = axes[0][0].get_legend_handles_labels()
    if h:
        axes[0][0].legend(h, l, fontsize=7, frameon=False)
    fixed_layout(fig)
    path = os.path.join(args.output, f"power.{args.format}")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


def draw_fisher_figure(zlist, args):
    """sigma(fNL) against kmax for P, B and P+B, one panel per redshift, from the forecast tables
    z*.fisher.txt that `bispec suite` (bispec fisher) writes beside the combined files. None when
    no redshift has one."""
    tables = {}
    for zd in zlist:
        path = zd.sibling("fisher.txt")
        if os.path.isfile(path):
            covariance = "?"
            with open(path) as f:
                for text in f:
                    if text.startswith("#") and text.rstrip().endswith(" covariance"):
                        covariance = text.rsplit(",", 1)[-1].replace("covariance", "").strip()
            tables[zd.tag] = (np.loadtxt(path, ndmin=2), covariance)
    if not tables:
        return None
    fig, axes = plt.subplots(1, len(zlist), figsize=(3.6 * len(zlist) + 0.8, 3.4), sharey=True, squeeze=False)
    fig.suptitle(f"σ(fNL) of one realization: Fisher forecast from {zlist[0].n_real} realizations, "
                 f"fNL = 0, ±{abs(zlist[0].fnl):g}", fontsize=10)
    for ax, zd in zip(axes[0], zlist):
        ax.set_title(f"z = {zd.z:g}", fontsize=10)
        ax.set_xlabel("kmax [h/Mpc]")
        if zd.tag not in tables:
            note(ax, "no forecast table (bispec fisher)")
            continue
        data, covariance = tables[zd.tag]
        for col, label, style in ((1, "P", "C0o-"), (2, "B", "C1s-"), (3, "P + B", "k^-")):
            finite = np.isfinite(data[:, col])
            if finite.any():
                ax.plot(data[finite, 0], data[finite, col], style, ms=3, lw=1, label=label)
        ax.set_yscale("log")
        ax.text(0.95, 0.95, f"{covariance} covariance", transform=ax.transAxes, ha="right", va="top",
                fontsize=8, color="0.4")
    axes[0][0].set_ylabel("σ(fNL)")
    h, l = axes[0][0].get_legend_handles_labels()
    if h:
        axes[0][0].legend(h, l, fontsize=7, frameon=False, loc="lower left")
    fixed_layout(fig)
    path = os.path.join(args.output, f"fisher.{args.format}")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------------------------


def parse_pair(text):
    try:
        a, b = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected K1,K2 in h/Mpc, got '{text}'")
    return a, b


def compute_theory(zd, bispec, directory, quiet):
    """Runs `bispec theory` for a redshift whose tables are missing or have another fNL."""
    needs_b = zd.theory_b is None or header_float(zd.theory_b[0], "fnl") not in (None, zd.fnl)
    needs_p = zd.theory_p is None or header_float(zd.theory_p[0], "fnl") not in (None, zd.fnl)
    if not (needs_b or needs_p):
        return
    os.makedirs(directory, exist_ok=True)
    log = os.path.join(directory, f"z{zd.tag}.theory.log")
    with open(log, "w") as out:
        if needs_b:
            target = os.path.join(directory, f"z{zd.tag}.theory.txt")
            cmd = [bispec, "theory", "bispectrum", "--from", zd.path, "--fnl", f"{zd.fnl:g}",
                   "--output", target, "--overwrite"]
            if subprocess.call(cmd, stdout=out, stderr=out) == 0:
                zd.theory_b, zd.theory_b_path = read_table(target), target
            else:
                zd.notes.append(f"`{' '.join(cmd)}` failed (see {log})")
        if needs_p:
            k = column(zd.p, "k_eff")
            if k is None or not len(k):
                return
            target = os.path.join(directory, f"z{zd.tag}.power_theory.txt")
            base = [bispec, "theory", "power", "--z", f"{zd.z:g}", "--kmin", f"{0.9 * np.min(k):.6g}",
                    "--kmax", f"{1.1 * np.max(k):.6g}", "--nk", "200", "--fnl", f"{zd.fnl:g}",
                    "--output", target, "--overwrite"]
            # One loop where the program has it, else the linear spectra.
            for cmd in (base + ["--one-loop"], base):
                if subprocess.call(cmd, stdout=out, stderr=out) == 0:
                    zd.theory_p, zd.theory_p_path = read_table(target), target
                    break
            else:
                zd.notes.append(f"`bispec theory power` failed (see {log})")
    if not quiet:
        print(f"{PROG}: theory for z = {zd.z:g} computed into {directory}")


def main():
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Draws the paper's figures (P and the five bispectrum shape sets, columns "
                    "z = 0, 1, 2, rows: B or Q, B/B_tree_nowiggle, ratio, difference, even "
                    "combination) from a `bispec suite` results directory.",
        epilog="Reads DIR/combined/z*.h5 and the theory (z*.theory.txt, z*.power_theory.txt) and "
               "shape-set (z*.equilateral.txt, ...) tables beside them, and draws the sigma(fNL) forecasts "
               "(z*.fisher.txt, from bispec fisher) as fisher.png. Needs Debian's "
               "python3-numpy, python3-h5py and python3-matplotlib.")
    parser.add_argument("dir", metavar="DIR", help="suite results directory (or its combined/ folder)")
    parser.add_argument("--output", metavar="PLOTDIR", help="where the figures go (default DIR/plots)")
    parser.add_argument("--format", default="png", help="file format matplotlib writes: png, pdf, svg ... (default png)")
    parser.add_argument("--dpi", type=float, default=110, help="resolution of raster formats (default 110)")
    parser.add_argument("--bispec", metavar="PATH",
                        help="compute missing theory tables (or ones for another fNL) with this program "
                             "into PLOTDIR/theory/")
    parser.add_argument("--generic1", type=parse_pair, default=(0.094, 1.5 * 0.094), metavar="K1,K2",
                        help="sides of the first generic set when the suite wrote no table (default 0.094,0.141)")
    parser.add_argument("--generic2", type=parse_pair, default=(0.14, 0.15), metavar="K1,K2",
                        help="sides of the second generic set (default 0.14,0.15)")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    args = parser.parse_args()

    global np, h5py, plt
    modules = import_dependencies()
    np, h5py, plt = modules["numpy"], modules["h5py"], modules["plt"]

    if not os.path.isdir(args.dir):
        fail(f"{args.dir}: no such directory")
    combined = os.path.join(args.dir, "combined")
    if os.path.isdir(combined):
        root = args.dir
    else:  # DIR is the combined folder itself, or any folder of combined files
        combined = args.dir
        absolute = os.path.abspath(args.dir)
        root = os.path.dirname(absolute) if os.path.basename(absolute) == "combined" else args.dir
    paths = [p for p in glob.glob(os.path.join(combined, "z*.h5"))
             if re.match(r"^z[-+0-9.eE]+\.h5$", os.path.basename(p))]
    if not paths:
        fail(f"{args.dir}: no combined files {os.path.join(args.dir, 'combined', 'z*.h5')} "
             "(run `bispec suite --combine-only` first)")
    args.output = args.output or os.path.join(root, "plots")
    zlist = []
    for path in paths:
        try:
            zlist.append(Redshift(path))
        except (OSError, ValueError, KeyError) as exc:
            message = str(exc).splitlines()[0] if str(exc) else repr(exc)
            fail(message if message.startswith(path) else f"{path}: {message}")
    zlist.sort(key=lambda zd: zd.z)
    fnls = {zd.fnl for zd in zlist}
    if len(fnls) > 1:
        fail(f"{combined}: the combined files have different fnl ({', '.join(f'{f:g}' for f in sorted(fnls))})")
    for zd in zlist:
        try:
            zd.load_theory([combined, os.path.join(args.output, "theory")])
        except (OSError, ValueError) as exc:
            fail(str(exc))
        if args.bispec:
            compute_theory(zd, args.bispec, os.path.join(args.output, "theory"), args.quiet)

    os.makedirs(args.output, exist_ok=True)
    generic = {"generic1": args.generic1, "generic2": args.generic2}
    written = []
    for name in ("equilateral", "isosceles", "squeezed", "generic1", "generic2"):
        selections = {}
        for zd in zlist:
            chosen = table_selection(zd, name, generic)
            selections[zd.tag] = chosen if chosen is not None else own_selection(zd, name, generic)
        if all(len(rows) == 0 for rows, _ in selections.values()):
            if not args.quiet:
                print(f"{PROG}: no {name} triangles at any redshift: no figure")
            continue
        written.append(draw_bispectrum_figure(name, zlist, selections, generic, args))
    written.append(draw_power_figure(zlist, args))
    fisher = draw_fisher_figure(zlist, args)
    if fisher is not None:
        written.append(fisher)
    if not args.quiet:
        seen = set()
        for zd in zlist:
            for n in zd.notes:
                if n not in seen:
                    seen.add(n)
                    print(f"{PROG}: note: {n}")
        for path in written:
            print(f"{PROG}: wrote {path}")


if __name__ == "__main__":
    main()
