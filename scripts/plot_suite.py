#!/usr/bin/env python3
"""Draws the figures of Sefusatti, Crocce & Desjacques (2010) from a `bispec suite` results directory.

Reads DIR/combined/z*.h5 (the combined files of `bispec combine`), the shape-set tables `combine`
writes beside them (z{z}.equilateral.txt, z{z}.isosceles.txt, z{z}.squeezed.txt, z{z}.generic1.txt,
...; `bispec shapes --input z{z}.h5` writes them for any combined file) and, where they exist, the
theory tables (z{z}.theory.txt from `bispec theory bispectrum --from`, z{z}.power_theory.txt from
`bispec theory power`). Which triangles make up a set, and in which order, is the program's choice:
this script only reads it. Writes one figure per shape set and one for P(k), laid out as in the
paper's figures: one column per redshift (sorted), and from top to bottom

  bispectrum (equilateral B(k,k,k), isosceles B(2k,2k,k), squeezed B(dk,k,k), against k):
    1. B_G                      Gaussian initial conditions, mean over realizations
    2. B_G / B_tree(no-wiggle)  ratio to the Gaussian tree level with EH98's no-wiggle spectrum
    3. B(+fNL) / B(0)           mean over realizations of the per-realization ratio
    4. B(+fNL) - B(0)           idem for the difference
    5. [B(+fNL) + B(-fNL) - 2B(0)] / 2
  generic sets B(k1, k2, theta): the same with Q_G in the first row, against theta_eff / pi;
  power spectrum: P_G, P_G / P_nowiggle, ratio, difference, even combination, against k_eff.

Points carry the error on the mean (sample standard deviation / sqrt(R), as combined). Every row
shares one y-scale type (log for B_G and P_G when most points are > 0); each panel's y-range covers the
bulk of its points and the theory lines, leaving out only noisy outliers (far from the median, with
an error bar that reaches back towards it), which are drawn as triangles on the edge they pass,
labelled with value and error. Titles say what made the fields (the combined files' attributes
fields_made_by, n_particles, box_size, ngrid). Theory lines (short-dashed: tree level; continuous:
one loop, when the tables carry one-loop columns; long-dashed green: Scoccimarro & Couchman 2001) are
evaluated at the effective triangles, except that in the fNL rows (ratio, difference, even) the
tree-level B0 and B112 are B0_bin and B112_bin, their averages over each bin's fundamental triangles,
when the table has them (`theory bispectrum --bin-average`, which the suite runs). At tree level the
fNL rows are ratio = 1 + B0/B112, difference = B0 and even = 0 (paper eqs. 8, 17). For P, the one-loop expansion (paper eq. 12) has P12 as
its only fNL term, linear in fNL: the even part of P is 0 at that order (drawn, and said so in the
figure); see docs/plots.md for the terms that make the measured one. A theory table computed for
another fNL than the combined file is rescaled (B0 and the one-loop terms linear in fNL by the ratio
of the fNLs, the trispectrum term B112II by its square).

A suite run with rsd = x or all also has z{z}.rsd_x.h5 (or .rsd_all.h5) beside each combined file,
with its theory tables (z{z}.rsd_x.theory.txt: tree-level B0_1, B2_j at the effective triangles for
Gaussian initial conditions; z{z}.rsd_x.power_theory.txt: Kaiser's P0, P2, P4). For it one more
figure, redshift_space: one column per redshift, rows P0 and P2 (against Kaiser's) and the
equilateral B0 = B0_1 and B2 = B2_1 (L2 on the first leg) against the tree level, all for the
Gaussian members with the error on the mean.

Each figure is one function (draw_*_figure) of the redshift list and the options, listed in FIGURES;
titles come from provenance(), so a new figure or a new kind of simulation is one function or one
attribute away.

Usage: plot_suite.py DIR [--output PLOTDIR] [--format png] [--bispec PATH] [--dpi 110]
                      [--figures bispectrum,power,fisher,redshift_space] [--quiet]
"""
import argparse
import glob
import math
import os
import re
import subprocess
import sys
import textwrap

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
                m = re.match(r"^([A-Za-z_][\w.-]*)(?::|\s+=)\s*(.*)$", text)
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
        # The shape of fNL's primordial bispectrum (docs/conventions.md: Initial conditions); absent: local.
        template = self.attrs.get("fnl_template", "local")
        self.template = template.decode() if isinstance(template, bytes) else str(template)
        self.n_real = self.attrs.get("n_realizations")
        self.has_ng = "ratio_mean" in self.b  # not for a Gaussian-only set
        self.has_minus = "even_mean" in self.b
        self.shape_dirs = []  # where compute_shapes() put tables the suite did not write
        self.theory_b = self.theory_p = None
        self.theory_b_path = self.theory_p_path = None
        self.notes = []

    def sibling(self, suffix):
        return os.path.join(os.path.dirname(self.path), f"z{self.tag}.{suffix}")

    def table(self, name):
        """z{tag}.{name}.txt beside the combined file, else the one compute_shapes() wrote."""
        for directory in [os.path.dirname(self.path)] + self.shape_dirs:
            path = os.path.join(directory, f"z{self.tag}.{name}.txt")
            if os.path.exists(path):
                return path
        return self.sibling(f"{name}.txt")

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
# Shape sets: read from the tables `bispec combine` (or `bispec shapes`) wrote


SET_NAMES = ("equilateral", "isosceles", "squeezed")
SET_TITLES = {"equilateral": "equilateral B(k, k, k)", "isosceles": "isosceles B(2k, 2k, k)",
              "squeezed": "squeezed B(Δk, k, k)"}


class ShapeSetTable:
    """One shape-set table: rows of the combined file (by i1 i2 i3), x values and the header."""

    def __init__(self, zd, name):
        self.name, self.path = name, zd.table(name)
        self.rows, self.x, self.header, self.missing = np.array([], int), np.array([]), {}, None
        if not os.path.exists(self.path):
            self.missing = (f"no table {os.path.basename(self.path)} (`bispec shapes --input "
                            f"{os.path.basename(zd.path)}` writes it)")
            return
        self.header, t = read_table(self.path)
        if not t:
            self.missing = self.header.get("no rows", "no triangles in this set")
            return
        index = {k: r for r, k in enumerate(zip(zd.b["i1"].astype(int), zd.b["i2"].astype(int),
                                                 zd.b["i3"].astype(int)))}
        try:
            self.rows = np.array([index[k] for k in zip(t["i1"].astype(int), t["i2"].astype(int),
                                                         t["i3"].astype(int))], dtype=int)
        except KeyError:
            raise ValueError(f"{self.path}: rows that are not in {zd.path}")
        x_column = self.header.get("x_column", "k1_eff")
        if x_column not in t:
            raise ValueError(f"{self.path}: no column '{x_column}' (its x_column)")
        self.x = t[x_column]

    @property
    def generic(self):
        return self.name.startswith("generic")


def set_names(zlist):
    """Equilateral, isosceles, squeezed, then every genericN any redshift has a table for."""
    generic = set()
    for zd in zlist:
        paths = [p for d in [os.path.dirname(zd.path)] + zd.shape_dirs
                 for p in glob.glob(os.path.join(d, f"z{zd.tag}.generic*.txt"))]
        for path in paths:
            m = re.match(rf"^z{re.escape(zd.tag)}\.(generic\d+)\.txt$", os.path.basename(path))
            if m:
                generic.add(m.group(1))
    return list(SET_NAMES) + sorted(generic, key=lambda n: int(n[len("generic"):]))


# --------------------------------------------------------------------------------------------
# Theory at the rows


def theory_rows(zd, rows):
    """The rows of the bispectrum theory table that hold `rows` of the combined file (matched by
    i1 i2 i3, else by position when the table has as many rows), or None."""
    t = zd.theory_b[1]
    if all(c in t for c in ("i1", "i2", "i3")):
        index = {k: r for r, k in enumerate(zip(t["i1"].astype(int), t["i2"].astype(int), t["i3"].astype(int)))}
        keys = zip(zd.b["i1"][rows].astype(int), zd.b["i2"][rows].astype(int), zd.b["i3"][rows].astype(int))
        try:
            return np.array([index[k] for k in keys], dtype=int)
        except KeyError:
            zd.notes.append(f"{os.path.basename(zd.theory_b_path)} lacks rows of z{zd.tag}.h5")
            return None
    if t and len(next(iter(t.values()))) == len(zd.b["i1"]):
        return rows
    return None


def bispectrum_theory(zd, rows):
    """Theory columns at `rows` of the combined file: dict of arrays (missing pieces absent)."""
    if zd.theory_b is None:
        return {}
    header, t = zd.theory_b
    if "B112" not in t:
        return {}
    trows = theory_rows(zd, rows)
    if trows is None:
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
    # The fNL rows measure B0 and B112 over each bin's triangles, which B0_bin and B112_bin are
    # exactly (the effective triangle's B0 misses it by up to 24% in squeezed bins); the one-loop terms
    # stay at the effective triangle.
    binned = "B0_bin" in t and "B112_bin" in t
    b0_odd = t["B0_bin"][trows] if binned else b0
    out["B112_fnl"] = t["B112_bin"][trows] if binned else out["B112"]
    if scale is not None:
        out["odd_tree"] = b0_odd * scale
        out["even_tree"] = np.zeros(len(trows))
    one_loop_gauss = ("B222", "B123I", "B123II", "B114")
    one_loop_odd = ("B122I", "B122II", "B113I", "B113II")
    if all(c in t for c in one_loop_gauss + one_loop_odd + ("B112II",)):
        out["G_1loop"] = out["B112"] + sum(t[c][trows] for c in one_loop_gauss)
        out["G_1loop_fnl"] = out["B112_fnl"] + sum(t[c][trows] for c in one_loop_gauss)
        if scale is not None:
            out["odd_1loop"] = (b0_odd + sum(t[c][trows] for c in one_loop_odd)) * scale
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


def fixed_layout(fig, bottom=0.5):
    """Margins in inches, the same for every figure (tight_layout would take half the run time); the
    top one leaves room for the title's lines (title())."""
    width, height = fig.get_size_inches()
    top = 0.45 + 0.2 * getattr(fig, "bispec_title_lines", 2)
    fig.subplots_adjust(left=1.0 / width, right=1 - 0.15 / width, bottom=bottom / height,
                        top=1 - top / height, wspace=1.2 / 3.6, hspace=0.22)
    fig.align_ylabels()


def column(data, name, rows=None):
    if name not in data:
        return None
    return data[name] if rows is None else data[name][rows]


def note(ax, text, y=0.5):
    ax.text(0.5, y, text, transform=ax.transAxes, ha="center", va="center", fontsize=7, color="0.35",
            wrap=True)


def fnl_label(f):
    return f"{f:+g}" if f else "f"


def cube_label(n):
    """128³ for a perfect cube, else the number."""
    n = int(n)
    side = int(round(n ** (1 / 3)))
    for s_ in (side - 1, side, side + 1):
        if s_ > 0 and s_ ** 3 == n:
            return f"{s_}³"
    return f"{n}"


def provenance(zd):
    """What made the fields, from the combined file's attributes (bispec combine carries them)."""
    a = zd.attrs
    made_by = a.get("fields_made_by")
    if isinstance(made_by, bytes):
        made_by = made_by.decode()
    parts = [str(made_by) if made_by else "fields made by: not recorded"]
    # The suite's own text already names the particles and the box ("..., 128^3 particles in
    # 1600 Mpc/h"); a user's --fields-made-by text may not.
    said = str(made_by or "")
    n_particles = a.get("n_particles")
    if n_particles and "particles" not in said:
        parts.append(f"{cube_label(n_particles)} particles")
    if a.get("box_size") and "Mpc/h" not in said:
        parts.append(f"L = {float(a['box_size']):g} Mpc/h")
    if a.get("ngrid"):
        parts.append(f"{cube_label(int(a['ngrid']) ** 3)} mesh")
    return ", ".join(parts)


def suite_label(zlist):
    """Realizations and fNL values of the suite, for titles."""
    zd = zlist[0]
    f = abs(zd.fnl)
    if not zd.has_ng:
        fnls = "fNL = 0 only"
    else:
        fnls = f"{zd.template} fNL = 0, +{f:g}" + (f", −{f:g}" if zd.has_minus else "")
    return f"mean of {zd.n_real} realizations, {fnls}"


class Panel:
    """One axes' points and lines, drawn once its row has chosen the y-scale and range."""

    def __init__(self, ax):
        self.ax, self.points, self.lines, self.hlines, self.texts = ax, [], [], [], []

    def errorbars(self, x, y, err, **kw):
        if y is None:
            return
        x, y = np.asarray(x, float), np.asarray(y, float)
        err = None if err is None else np.asarray(err, float)
        self.points.append((x, y, err, kw))

    def line(self, x, y, style, **kw):
        if y is None:
            return
        y = np.broadcast_to(np.asarray(y, float), np.shape(x))
        self.lines.append((np.asarray(x, float), y, style, kw))

    def hline(self, value):
        self.hlines.append(value)

    def note(self, text, y=0.5):
        self.texts.append((text, y))

    def point_values(self):
        return np.concatenate([y for _, y, _, _ in self.points]) if self.points else np.array([])


def noisy_points(y, err, log):
    """Points far from the bulk whose own error bar reaches back towards it: they carry little
    information and should not set the range. Far: more than 5 robust deviations (1.4826 MAD) from
    the median; noisy: the error is at least a third of that distance. A far point with a small error
    (a real trend) is kept. In log, the test runs on log10 of the positive values."""
    y = np.asarray(y, float)
    e = np.zeros_like(y) if err is None else np.where(np.isfinite(err), np.asarray(err, float), 0.0)
    good = np.isfinite(y) & ((y > 0) if log else True)
    noisy = ~good
    if good.sum() < 3:
        return noisy
    v = np.log10(np.where(good, y, 1.0)) if log else y
    ev = e / (np.where(good, y, 1.0) * math.log(10)) if log else e
    median = np.median(v[good])
    scale = max(1.4826 * np.median(np.abs(v[good] - median)), 1e-12 * max(abs(median), 1e-300))
    distance = np.abs(v - median)
    return noisy | (good & (distance > 5 * scale) & (ev >= distance / 3))


def robust_range(panel, log):
    """The bulk: the values of the points that are not noisy_points(), and the theory lines, with a
    margin. Error bars do not widen it; a long one runs off the edge."""
    kept = []
    for _, y, err, _ in panel.points:
        kept.append(y[~noisy_points(y, err, log)])
    for _, y, _, _ in panel.lines:
        kept.append(y)
    values = np.concatenate(kept) if kept else np.array([])
    values = values[np.isfinite(values) & ((values > 0) if log else True)]
    if not len(values):
        return None
    f = np.log10 if log else (lambda v: v)
    a, b = float(np.min(f(values))), float(np.max(f(values)))
    span = b - a if b > a else (abs(a) * 0.1 if a else 1.0)
    a, b = a - 0.1 * span, b + 0.1 * span
    return (10 ** a, 10 ** b) if log else (a, b)


def render_row(panels, log_row):
    """Draws a row: one y-scale for all its panels (log when asked and most points are > 0), each
    panel's range from its bulk, and the points outside it as triangles on the edge."""
    values = np.concatenate([p.point_values() for p in panels] or [np.array([])])
    values = values[np.isfinite(values)]
    log = bool(log_row and len(values) and np.mean(values > 0) >= 0.75)
    for p in panels:
        ax = p.ax
        if log:
            ax.set_yscale("log")
        limits = robust_range(p, log)
        for v in p.hlines:
            ax.axhline(v, color="0.7", lw=0.6, zorder=0)
        for x, y, style, kw in p.lines:
            order = np.argsort(x)
            ax.plot(x[order], y[order], style, lw=1.0, **kw)
        for x, y, err, kw in p.points:
            order = np.argsort(x)
            x, y = x[order], y[order]
            err = None if err is None else err[order]
            ax.errorbar(x, y, yerr=err, fmt="o", ms=3, capsize=1.5, lw=0.8, color="C0", **kw)
            if limits is None:
                continue
            low, high = limits
            for xi, yi, ei in zip(x, y, err if err is not None else [None] * len(x)):
                if not np.isfinite(yi):
                    continue
                below = yi < low or (log and yi <= 0)
                if not (below or yi > high):
                    continue
                edge = low if below else high
                # A triangle on the edge the point passes, and its value, so nothing is hidden.
                ax.plot([xi], [edge], "v" if below else "^", color="C3", ms=6, clip_on=False, zorder=5)
                text = f"{yi:.2g}" + (f"±{ei:.1g}" if ei is not None and np.isfinite(ei) else "")
                ax.annotate(text, (xi, edge), xytext=(4, 4 if below else -4), textcoords="offset points",
                            fontsize=6, color="C3", va="bottom" if below else "top")
        if limits is not None:
            ax.set_ylim(*limits)
        if not log:
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
        for text, y in p.texts:
            note(ax, text, y)


def figure_width(n_cols):
    """Inches across a figure of n_cols redshift columns."""
    return 3.8 * n_cols + 1.0


def wrapped(lines, width, fontsize):
    """`lines` broken to fit `width` inches of text at `fontsize` points (about 0.55 em a character),
    so that a figure of one redshift column does not clip its title or captions."""
    chars = max(30, int(width * 72 / (0.55 * fontsize)))
    out = []
    for line in lines:
        out.extend(textwrap.wrap(line, chars) or [""])
    return out


def title(fig, *lines):
    """The figure's title, each line wrapped to the figure's width; fixed_layout leaves it room."""
    text = wrapped(lines, fig.get_size_inches()[0], 10)
    fig.suptitle("\n".join(text), fontsize=10)
    fig.bispec_title_lines = len(text)


def new_figure(n_cols, n_rows=5, caption_lines=0):
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(figure_width(n_cols), 2.0 * n_rows + 1.0 + 0.16 * caption_lines),
                             sharex="col", squeeze=False)
    return fig, axes


def caption(fig, lines):
    """Text under the panels (one string per line), for what a reader must know to read them."""
    if lines:
        fig.text(0.01, 0.005, "\n".join(lines), fontsize=7, color="0.25", va="bottom", ha="left")


def legend(fig, axes):
    handles, labels = [], []
    for a in axes[0]:
        h, l = a.get_legend_handles_labels()
        for hh, ll in zip(h, l):
            if ll not in labels:
                handles.append(hh)
                labels.append(ll)
    if handles:
        axes[0][0].legend(handles, labels, fontsize=7, frameon=False)


def generic_q_theory(zd, panel, b, rows, x, th):
    """Row 1 of a generic set: Q_G = B_G / (P1 P2 + P1 P3 + P2 P3) with the linear P."""
    k1, k2, k3 = (b[k][rows] for k in ("k1_eff", "k2_eff", "k3_eff"))
    p1, p2, p3 = (interpolate_power(zd, "P_lin", k) for k in (k1, k2, k3))
    if not th or p1 is None:
        return
    den = p1 * p2 + p1 * p3 + p2 * p3
    panel.line(x, th["B112"] / den, "k--", label="tree level")
    if "B_sc01" in th:
        panel.line(x, th["B_sc01"] / den, "g-.", dashes=(8, 3), label="SC01")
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
            panel.line(x, th["G_1loop"] / den - th["B112"] * dden / den ** 2, "k-", label="one loop")


B_UNIT, P_UNIT = "[(Mpc/h)⁶]", "[(Mpc/h)³]"


def draw_bispectrum_figure(name, zlist, args):
    """The paper's figure for one shape set: rows B_G (Q_G), B_G / B_tree,nw, ratio, diff, even."""
    tables = {zd.tag: ShapeSetTable(zd, name) for zd in zlist}
    if all(len(t.rows) == 0 for t in tables.values()):
        return None
    first = next(t for t in tables.values() if len(t.rows))
    is_generic = first.generic
    captions = []
    if is_generic:
        ka, kb = (header_float(first.header, k) for k in ("generic_k1", "generic_k2"))
        heading = ("generic B(k1, k2, θ)" + (f", k1 = {ka:g}, k2 = {kb:g} h/Mpc" if ka and kb else ""))
        whys = []
        for zd in zlist:
            why = tables[zd.tag].header.get("theta_range")
            if why and why not in whys:
                whys.append(why)
        captions = wrapped([f"θ range: {why}" for why in whys], figure_width(len(zlist)), 7)
    else:
        heading = SET_TITLES.get(name, name)
    fig, axes = new_figure(len(zlist), caption_lines=len(captions))
    title(fig, f"{heading}: {suite_label(zlist)}", provenance(zlist[0]))
    panels = [[Panel(axes[r][c]) for c in range(len(zlist))] for r in range(5)]
    for c, zd in enumerate(zlist):
        table = tables[zd.tag]
        rows, x = table.rows, table.x
        ax = axes[:, c]
        ax[0].set_title(f"z = {zd.z:g}", fontsize=10)
        ax[-1].set_xlabel("θ_eff / π" if is_generic else "k [h/Mpc]")
        if len(rows) == 0:
            for r in range(5):
                panels[r][c].note(table.missing or "no triangles of this set")
            continue
        b = zd.b
        th = bispectrum_theory(zd, rows)
        fs = fnl_label(zd.fnl)
        # Row 1: B_G, or Q_G for the generic sets (paper figs. qbsmA, qbsmB).
        if is_generic:
            panels[0][c].errorbars(x, column(b, "Q_G_mean", rows), column(b, "Q_G_err", rows), label="measured")
            generic_q_theory(zd, panels[0][c], b, rows, x, th)
            ax[0].set_ylabel("Q_G")
        else:
            panels[0][c].errorbars(x, b["B_G_mean"][rows], column(b, "B_G_err", rows), label="measured")
            if th:
                panels[0][c].line(x, th["B112"], "k--", label="tree level")
                if "G_1loop" in th:
                    panels[0][c].line(x, th["G_1loop"], "k-", label="one loop")
                if "B_sc01" in th:
                    panels[0][c].line(x, th["B_sc01"], "g--", dashes=(8, 3), label="SC01")
            ax[0].set_ylabel(f"B_G {B_UNIT}")
        # Row 2: B_G over the Gaussian no-wiggle tree level.
        if th:
            ref = th["B_ref"]
            err = column(b, "B_G_err", rows)
            panels[1][c].errorbars(x, b["B_G_mean"][rows] / ref, None if err is None else err / np.abs(ref))
            panels[1][c].line(x, th["B112"] / ref, "k--")
            if "G_1loop" in th:
                panels[1][c].line(x, th["G_1loop"] / ref, "k-")
            if "B_sc01" in th:
                panels[1][c].line(x, th["B_sc01"] / ref, "g--", dashes=(8, 3))
            panels[1][c].hline(1.0)
            ax[1].set_ylabel(f"B_G / {th['ref_label']}")
        else:
            panels[1][c].note("no theory table")
            ax[1].set_ylabel("B_G / B_tree,nw")
        # Rows 3-5: the fNL combinations, per realization then averaged (docs/conventions.md: Realization suites).
        for r, (key, label) in enumerate((("ratio", f"B({fs}) / B(0)"), ("diff", f"B({fs}) − B(0)\n{B_UNIT}"),
                                          ("even", f"[B(+f) + B(−f) − 2B(0)] / 2\n{B_UNIT}")), start=2):
            y, e = column(b, f"{key}_mean", rows), column(b, f"{key}_err", rows)
            ax[r].set_ylabel(label, fontsize=8)
            panel = panels[r][c]
            if y is None:
                panel.note("no −fNL members" if key == "even" else "Gaussian-only set: no fNL members")
                continue
            panel.errorbars(x, y, e)
            panel.hline(1.0 if key == "ratio" else 0.0)
            if not th or "odd_tree" not in th:
                continue
            # One loop: B(+f) - B(0) = odd + even (B112II is even in fNL), B(0) = G_1loop.
            if key == "ratio":
                panel.line(x, 1 + th["odd_tree"] / th["B112_fnl"], "k--")
                if "odd_1loop" in th:
                    panel.line(x, 1 + (th["odd_1loop"] + th["even_1loop"]) / th["G_1loop_fnl"], "k-")
            elif key == "diff":
                panel.line(x, th["odd_tree"], "k--")
                if "odd_1loop" in th:
                    panel.line(x, th["odd_1loop"] + th["even_1loop"], "k-")
            else:
                panel.line(x, th["even_tree"], "k--")
                if "even_1loop" in th:
                    panel.line(x, th["even_1loop"], "k-")
    for r in range(5):
        render_row(panels[r], log_row=(r == 0 and not is_generic))
    legend(fig, axes)
    fixed_layout(fig, bottom=0.5 + 0.16 * len(captions))
    caption(fig, captions)
    path = os.path.join(args.output, f"bispectrum_{name}.{args.format}")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


# Why the even part of P has a zero line (docs/plots.md says more).
P_EVEN_NOTE = ("even part of P: the one-loop P (paper eq. 12) has one fNL term, P12, linear in fNL, so the "
               "prediction at that order is 0 (dashed). The measured signal, growing as D² at low k, is the "
               "fNL² part of the initial power, 2 fNL² M² ∫P_φ P_φ of Φ = φ + fNL(φ² − ⟨φ²⟩), plus two-loop "
               "trispectrum terms: neither is computed by bispec theory.")


def draw_power_figure(zlist, args):
    """The paper's P(k) figure: rows P_G, P_G / P_nw, ratio, diff, even."""
    captions = wrapped([P_EVEN_NOTE], figure_width(len(zlist)), 7) if zlist[0].has_minus else []
    fig, axes = new_figure(len(zlist), caption_lines=len(captions))
    title(fig, f"P(k): {suite_label(zlist)}", provenance(zlist[0]))
    panels = [[Panel(axes[r][c]) for c in range(len(zlist))] for r in range(5)]
    for c, zd in enumerate(zlist):
        p = zd.p
        ax = axes[:, c]
        ax[0].set_title(f"z = {zd.z:g}", fontsize=10)
        ax[-1].set_xlabel("k [h/Mpc]")
        k = column(p, "k_eff")
        if k is None:
            k = column(p, "k_center")
        y = column(p, "P_G_mean")
        if k is None or y is None or len(k) == 0:
            for r in range(5):
                panels[r][c].note("no power spectrum in the file")
            continue
        fs = fnl_label(zd.fnl)
        panels[0][c].errorbars(k, y, column(p, "P_G_err"), label="measured")
        ax[0].set_ylabel(f"P_G {P_UNIT}")
        p_lin, p_nw = interpolate_power(zd, "P_lin", k), interpolate_power(zd, "P_nowiggle", k)
        scale = None
        one_loop = zd.theory_p is not None and all(c_ in zd.theory_p[1] for c_ in ("P22", "P13", "P12"))
        if zd.theory_p is not None:
            scale = zd.fnl_scale(zd.theory_p[0], zd.theory_p_path)
        p_g1 = p12 = None
        if one_loop:
            p_g1 = p_lin + interpolate_power(zd, "P22", k) + interpolate_power(zd, "P13", k)
            p12 = None if scale is None else interpolate_power(zd, "P12", k) * scale
        panels[0][c].line(k, p_lin, "k--", label="linear")
        panels[0][c].line(k, p_g1, "k-", label="one loop")
        if p_nw is not None:
            err = column(p, "P_G_err")
            panels[1][c].errorbars(k, y / p_nw, None if err is None else err / p_nw)
            panels[1][c].line(k, p_lin / p_nw, "k--")
            panels[1][c].line(k, None if p_g1 is None else p_g1 / p_nw, "k-")
            panels[1][c].hline(1.0)
        else:
            panels[1][c].note("no power theory table")
        ax[1].set_ylabel("P_G / P_nw")
        for r, (key, label) in enumerate((("ratio", f"P({fs}) / P(0)"), ("diff", f"P({fs}) − P(0)\n{P_UNIT}"),
                                          ("even", f"[P(+f) + P(−f) − 2P(0)] / 2\n{P_UNIT}")), start=2):
            yy, e = column(p, f"{key}_mean"), column(p, f"{key}_err")
            ax[r].set_ylabel(label, fontsize=8)
            panel = panels[r][c]
            if yy is None:
                panel.note("no −fNL members" if key == "even" else "Gaussian-only set: no fNL members")
                continue
            panel.errorbars(k, yy, e)
            panel.hline(1.0 if key == "ratio" else 0.0)
            if zd.theory_p is None:
                continue
            # P does not depend on fNL at tree level; P12 is its one-loop fNL term (paper eq. 13),
            # odd in fNL, so the even part is 0 to that order.
            panel.line(k, 1.0 if key == "ratio" else 0.0, "k--")
            if p12 is not None:
                if key == "ratio":
                    panel.line(k, 1 + p12 / p_g1, "k-")
                elif key == "diff":
                    panel.line(k, p12, "k-")
                else:
                    panel.line(k, 0.0, "k-")
    for r in range(5):
        render_row(panels[r], log_row=(r == 0))
    legend(fig, axes)
    fixed_layout(fig, bottom=0.5 + 0.16 * len(captions))
    caption(fig, captions)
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
    title(fig, f"σ(fNL) of the {zlist[0].template} template for one realization: Fisher forecast from "
          f"{zlist[0].n_real} realizations, fNL = 0, ±{abs(zlist[0].fnl):g}")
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


def redshift_space_files(zd):
    """The redshift-space combined file beside zd's (z{tag}.rsd_x.h5 or z{tag}.rsd_all.h5 of a suite
    run with rsd = x or all) as a Redshift with its theory tables, or None."""
    paths = sorted(glob.glob(os.path.join(os.path.dirname(zd.path), f"z{glob.escape(zd.tag)}.rsd_*.h5")))
    if not paths:
        return None
    rz = Redshift(paths[0])
    rz.load_theory([os.path.dirname(rz.path)])
    return rz


def draw_redshift_space_figure(zlist, args):
    """The redshift-space multipoles of the Gaussian members against linear and tree-level theory,
    one column per redshift: P0 and P2 against Kaiser's, and B0 = B0_1 and B2 = B2_1 (L2 on the
    first leg; the legs are alike for these triangles) of the equilateral set against the tree-level
    multipoles at the effective triangles (z*.rsd_*.theory.txt). None without redshift-space files."""
    rlist = [(zd, redshift_space_files(zd)) for zd in zlist]
    if all(rz is None for _, rz in rlist):
        return None
    first = next(rz for _, rz in rlist if rz is not None)
    los = first.attrs.get("los", "?")
    los = los.decode() if isinstance(los, bytes) else str(los)
    along = "the mean over the lines of sight x, y, z" if los == "all" else f"line of sight {los}"
    fig, axes = new_figure(len(zlist), n_rows=4)
    title(fig, f"redshift space, {along}: Gaussian members, {suite_label(zlist)}", provenance(first))
    panels = [[Panel(axes[r][c]) for c in range(len(zlist))] for r in range(4)]
    labels = (f"P0 {P_UNIT}", f"P2 {P_UNIT}", f"B0 equilateral {B_UNIT}", f"B2 (leg 1) equilateral\n{B_UNIT}")
    for c, (zd, rz) in enumerate(rlist):
        ax = axes[:, c]
        ax[0].set_title(f"z = {zd.z:g}", fontsize=10)
        ax[-1].set_xlabel("k [h/Mpc]")
        for r, label in enumerate(labels):
            ax[r].set_ylabel(label, fontsize=8)
        if rz is None:
            for r in range(4):
                panels[r][c].note("no redshift-space file at this z")
            continue
        k = column(rz.p, "k_eff")
        for r, name in enumerate(("P0", "P2")):
            y = column(rz.p, f"{name}_G_mean")
            if k is None or y is None:
                panels[r][c].note(f"no {name} in {os.path.basename(rz.path)}")
                continue
            panels[r][c].errorbars(k, y, column(rz.p, f"{name}_G_err"), label="measured")
            kaiser = interpolate_power(rz, name, k)
            if kaiser is None:
                panels[r][c].note("no Kaiser table (z*.rsd_*.power_theory.txt)", y=0.15)
            panels[r][c].line(k, kaiser, "k--", label="Kaiser (linear)")
        table = ShapeSetTable(rz, "equilateral")
        rows, x = table.rows, table.x
        trows = theory_rows(rz, rows) if rz.theory_b is not None and len(rows) else None
        for r, name in ((2, "B0_1"), (3, "B2_1")):
            y = column(rz.b, f"{name}_G_mean", rows)
            if not len(rows) or y is None:
                panels[r][c].note(table.missing or f"no {name} in {os.path.basename(rz.path)}")
                continue
            panels[r][c].errorbars(x, y, column(rz.b, f"{name}_G_err", rows))
            if trows is None or name not in rz.theory_b[1]:
                panels[r][c].note("no redshift-space theory table (z*.rsd_*.theory.txt)", y=0.15)
                continue
            panels[r][c].line(x, rz.theory_b[1][name][trows], "k:", label="tree level")
        zd.notes.extend(rz.notes)
    for r in range(4):
        render_row(panels[r], log_row=True)
    legend(fig, axes)
    for r in (2, 3):
        h, l = axes[r][0].get_legend_handles_labels()
        if h:
            axes[r][0].legend(h, l, fontsize=7, frameon=False)
    fixed_layout(fig)
    path = os.path.join(args.output, f"redshift_space.{args.format}")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


def bispectrum_figures(zlist, args):
    """One figure per shape set the tables hold."""
    written = []
    for name in set_names(zlist):
        path = draw_bispectrum_figure(name, zlist, args)
        if path is None:
            if not args.quiet:
                print(f"{PROG}: no {name} triangles at any redshift: no figure")
            continue
        written.append(path)
    return written


def written_if_any(draw):
    """A figure function that may have nothing to draw (returns None) as one returning a list."""
    return lambda zlist, args: [path for path in [draw(zlist, args)] if path is not None]


# Every figure, by the name --figures takes: a function of (redshift list, options) returning the
# paths it wrote.
FIGURES = {"bispectrum": bispectrum_figures, "power": lambda zlist, args: [draw_power_figure(zlist, args)],
           "fisher": written_if_any(draw_fisher_figure), "redshift_space": written_if_any(draw_redshift_space_figure)}


# --------------------------------------------------------------------------------------------


def compute_shapes(zd, bispec, directory, quiet):
    """Runs `bispec shapes` for a combined file that has no shape-set tables beside it."""
    if os.path.exists(zd.sibling("equilateral.txt")):
        return
    os.makedirs(directory, exist_ok=True)
    log = os.path.join(directory, f"z{zd.tag}.shapes.log")
    cmd = [bispec, "shapes", "--input", zd.path, "--output", os.path.join(directory, f"z{zd.tag}"), "--overwrite"]
    with open(log, "w") as out:
        if subprocess.call(cmd, stdout=out, stderr=out) != 0:
            zd.notes.append(f"`{' '.join(cmd)}` failed (see {log})")
            return
    zd.shape_dirs.append(directory)
    if not quiet:
        print(f"{PROG}: shape-set tables for z = {zd.z:g} written into {directory} by bispec shapes")


def compute_theory(zd, bispec, directory, quiet):
    """Runs `bispec theory` for a redshift whose tables are missing or have another fNL."""
    def other(table):  # another fNL or template than the suite's (tables without a template are local)
        return (header_float(table[0], "fnl") not in (None, zd.fnl)
                or table[0].get("template", "local") != zd.template)
    needs_b = zd.theory_b is None or other(zd.theory_b)
    needs_p = zd.theory_p is None or other(zd.theory_p)
    if not (needs_b or needs_p):
        return
    os.makedirs(directory, exist_ok=True)
    log = os.path.join(directory, f"z{zd.tag}.theory.log")
    with open(log, "w") as out:
        if needs_b:
            target = os.path.join(directory, f"z{zd.tag}.theory.txt")
            cmd = [bispec, "theory", "bispectrum", "--from", zd.path, "--fnl", f"{zd.fnl:g}",
                   "--template", zd.template, "--output", target, "--overwrite"]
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
                    "--template", zd.template, "--output", target, "--overwrite"]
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
        epilog="Reads DIR/combined/z*.h5 and the shape-set (z*.equilateral.txt, ..., written by "
               "`bispec combine` or `bispec shapes`) and theory (z*.theory.txt, z*.power_theory.txt) "
               "tables beside them, and draws the sigma(fNL) forecasts (z*.fisher.txt, from "
               "`bispec fisher`) as fisher.png. Needs numpy, h5py and matplotlib (Debian: python3-numpy, "
               "python3-h5py, python3-matplotlib).")
    parser.add_argument("dir", metavar="DIR", help="suite results directory (or its combined/ folder)")
    parser.add_argument("--output", metavar="PLOTDIR", help="where the figures go (default DIR/plots)")
    parser.add_argument("--format", default="png", help="file format matplotlib writes: png, pdf, svg ... (default png)")
    parser.add_argument("--dpi", type=float, default=110, help="resolution of raster formats (default 110)")
    parser.add_argument("--bispec", metavar="PATH",
                        help="compute missing shape-set tables (bispec shapes, into PLOTDIR/shapes/) and "
                             "theory tables (or ones for another fNL; into PLOTDIR/theory/) with this program")
    parser.add_argument("--figures", default=",".join(FIGURES), metavar="NAMES",
                        help="comma-separated figures to draw, of " + ", ".join(FIGURES) + " (default all; "
                             "redshift_space only when the suite had rsd = x or all)")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    args = parser.parse_args()
    figures = [name.strip() for name in args.figures.split(",") if name.strip()]
    unknown = [name for name in figures if name not in FIGURES]
    if unknown or not figures:
        fail(f"--figures: '{args.figures}' is not a list of {', '.join(FIGURES)}")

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
    templates = {zd.template for zd in zlist}
    if len(templates) > 1:
        fail(f"{combined}: the combined files have different fnl_template ({', '.join(sorted(templates))})")
    for zd in zlist:
        try:
            zd.load_theory([combined, os.path.join(args.output, "theory")])
        except (OSError, ValueError) as exc:
            fail(str(exc))
        if args.bispec:
            compute_shapes(zd, args.bispec, os.path.join(args.output, "shapes"), args.quiet)
            compute_theory(zd, args.bispec, os.path.join(args.output, "theory"), args.quiet)

    os.makedirs(args.output, exist_ok=True)
    written = []
    try:
        for name in figures:
            written.extend(FIGURES[name](zlist, args))
    except (OSError, ValueError) as exc:
        fail(str(exc).splitlines()[0])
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
