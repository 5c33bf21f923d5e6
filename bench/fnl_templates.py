"""Analysis of bench/fnl_templates.sh: (B+ - B-)/2 of each template's paired linear fields against
B0 of `bispec theory bispectrum --from` at the effective triangles, and against its B0_bin (--bin-average),
B0 averaged over each bin's fundamental triangles, which this script also sums itself with numpy as a
check of the program's.

Usage: fnl_templates.py WORK SEEDS FNL (the files WORK/{template}_{seed}_{p,m}_bk.h5 and the theory
tables WORK/{template}_theory.h5, WORK/{template}_as_{other}.h5, WORK/power.txt)."""
import sys

import h5py
import numpy as np

TEMPLATES = ("local", "equilateral", "orthogonal")
KMAX = 0.1  # h/Mpc: rows whose largest effective side is below it


def load(path):
    with h5py.File(path, "r") as f:
        attrs = dict(f.attrs)
        return attrs, {k: f["bispectrum"][k][()] for k in f["bispectrum"]}, {k: f["power"][k][()] for k in f["power"]}


def theory_b0(path, column="B0"):
    with h5py.File(path, "r") as f:
        return f["bispectrum"][column][()]


def curvature_terms(template):
    """B_Phi / fNL as (coefficient, exponents of P_phi at the three sides), every term separable:
    local 2 [P1 P2 + 2 perm.] (paper eq. 2), equilateral and orthogonal as in `bispec theory`
    (docs/theory.md: Templates)."""
    pairs = [(1, 1, 0), (1, 0, 1), (0, 1, 1)]
    mixed = [(1 / 3, 2 / 3, 1), (1 / 3, 1, 2 / 3), (2 / 3, 1 / 3, 1), (2 / 3, 1, 1 / 3), (1, 1 / 3, 2 / 3), (1, 2 / 3, 1 / 3)]
    product = [(2 / 3, 2 / 3, 2 / 3)]
    c = {"local": (2, 0, 0), "equilateral": (-6, -12, 6), "orthogonal": (-18, -48, 18)}[template]
    return [(c[0], e) for e in pairs] + [(c[1], e) for e in product] + [(c[2], e) for e in mixed]


def bin_averaged_b0(attrs, rows, power_table, fnl, templates, kmax):
    """B0 = M1 M2 M3 B_Phi averaged over the fundamental triangles of each row (k < kmax), from
    products of shell fields weighted by M P_phi^a (docs/conventions.md: Estimators, the same sums
    as the estimator's): {template: array over rows (NaN where not computed)}."""
    n, box = int(attrs["ngrid"]), float(attrs["box_size"])
    kf = 2 * np.pi / box
    h, ns, a_phi, k0 = 0.7, 0.96, 7.96e-10, 0.02 / 0.7  # docs/conventions.md: Default cosmology
    k_tab, p_tab = np.loadtxt(power_table, usecols=(0, 1), unpack=True)
    freq = np.fft.fftfreq(n, 1 / n)
    nz = np.arange(n // 2 + 1)
    n2 = freq[:, None, None] ** 2 + freq[None, :, None] ** 2 + nz[None, None, :] ** 2
    k = kf * np.sqrt(n2)
    k[0, 0, 0] = kf
    p_phi = 2 * np.pi ** 2 * a_phi * (k / k0) ** (ns - 1) / k ** 3
    m = np.sqrt(np.exp(np.interp(np.log(k), np.log(k_tab), np.log(p_tab))) / p_phi)
    edges_lo, edges_hi = attrs["_k_lo"] / kf, attrs["_k_hi"] / kf
    need = [b for b in range(len(edges_lo)) if edges_lo[b] * kf < kmax]
    fields = {}
    for b in need:
        shell = (n2 >= edges_lo[b] ** 2) & (n2 < edges_hi[b] ** 2)
        shell[0, 0, 0] = False
        for a in (0, 1 / 3, 2 / 3, 1, None):  # None: unit weights, for the triangle count
            w = np.where(shell, 1.0 if a is None else m * p_phi ** a, 0.0)
            fields[b, a] = np.fft.irfftn(w, s=(n, n, n))
    out = {t: np.full(len(rows["i1"]), np.nan) for t in templates}
    for r, (i, j, l) in enumerate(zip(rows["i1"], rows["i2"], rows["i3"])):
        if not {i, j, l} <= set(need) or rows["ntri"][r] == 0:
            continue
        count = np.sum(fields[i, None] * fields[j, None] * fields[l, None])
        for t in templates:
            total = sum(c * np.sum(fields[i, e[0]] * fields[j, e[1]] * fields[l, e[2]]) for c, e in curvature_terms(t))
            out[t][r] = fnl * total / count
    return out


def main(work, seeds, fnl):
    for template in TEMPLATES:
        half_b, half_p = [], []
        for s in range(1, seeds + 1):
            attrs, bp, pp = load(f"{work}/{template}_{s}_p_bk.h5")
            _, bm, pm = load(f"{work}/{template}_{s}_m_bk.h5")
            pp_rows = pp
            label = attrs["fnl_template"]
            label = label.decode() if isinstance(label, bytes) else str(label)
            assert label == template, f"{template} member labelled {label}"
            half_b.append((bp["B"] - bm["B"]) / 2)
            half_p.append((pp["P"] - pm["P"]) / 2)
            rows = bp
        half_b, half_p = np.array(half_b), np.array(half_p)
        mean = half_b.mean(axis=0)
        err = half_b.std(axis=0, ddof=1) / np.sqrt(seeds)
        use = (rows["ntri"] > 0) & (np.maximum(rows["k1_eff"], np.maximum(rows["k2_eff"], rows["k3_eff"])) < KMAX)
        print(f"-- {template}: {use.sum()} triangle rows with k < {KMAX} h/Mpc")
        if template == TEMPLATES[0]:
            attrs["_k_lo"], attrs["_k_hi"] = pp_rows["k_lo"], pp_rows["k_hi"]
            averaged = bin_averaged_b0(attrs, rows, f"{work}/power.txt", fnl, TEMPLATES, KMAX)
        comparisons = [(other, theory_b0(f"{work}/{template}_as_{other}.h5" if other != template
                                         else f"{work}/{template}_theory.h5"), "") for other in TEMPLATES]
        program = theory_b0(f"{work}/{template}_theory.h5", "B0_bin")
        both = np.isfinite(averaged[template]) & np.isfinite(program) & (program != 0)
        print(f"   B0_bin of the program against this script's numpy sum: largest relative difference "
              f"{np.max(np.abs(program[both] / averaged[template][both] - 1)):.1e} over {both.sum()} rows")
        comparisons.append((template, program, " (B0_bin)"))
        for other, b0, how in comparisons:
            ok = use & np.isfinite(b0) & (b0 != 0)
            ratio, var = mean[ok] / b0[ok], (err[ok] / b0[ok]) ** 2
            w = 1 / var
            a, a_err = np.sum(w * ratio) / np.sum(w), 1 / np.sqrt(np.sum(w))
            chi2 = np.sum(((mean[ok] - b0[ok]) / err[ok]) ** 2) / ok.sum()
            tag = ("own theory" if other == template else f"{other} B0") + how
            print(f"   vs {tag:<16} weighted mean of (B+ - B-)/2 / B0 = {a:.4f} +- {a_err:.4f}, chi2/row = {chi2:.2f}")
            if other != template:
                continue
            i1, i2, i3 = rows["i1"], rows["i2"], rows["i3"]
            sets = {"equilateral": (i1 == i2) & (i2 == i3), "squeezed": (i1 == 0) & (i2 == i3),
                    "isosceles": (i2 == i3) & (2 * (i1 + 1) == i2 + 1)}
            for name, sel in sets.items():
                sel = sel[ok]
                if not sel.any():
                    continue
                ws = w[sel]
                a_set, a_set_err = np.sum(ws * ratio[sel]) / np.sum(ws), 1 / np.sqrt(np.sum(ws))
                dev = np.max(np.abs(ratio[sel] - 1) / np.sqrt(var[sel]))
                print(f"      {name:<11} {sel.sum():2d} rows: weighted ratio {a_set:.4f} +- {a_set_err:.4f} "
                      f"({(a_set - 1) / a_set_err:+.1f} sigma), largest row |d/B0 - 1|/sigma = {dev:.2f}")
            # Shape: B0 on the squeezed row (first bin, two sides at k) over the equilateral row at k.
            for k_bin in (4, 8):
                sq = np.where((i1 == 0) & (i2 == k_bin) & (i3 == k_bin))[0]
                eq = np.where((i1 == k_bin) & (i2 == k_bin) & (i3 == k_bin))[0]
                if len(sq) and len(eq):
                    print(f"      squeezed/equilateral at bin {k_bin}: theory {b0[sq[0]] / b0[eq[0]]:.3f}, "
                          f"measured {mean[sq[0]] / mean[eq[0]]:.3f}")
        p_mean, p_err = half_p.mean(axis=0), half_p.std(axis=0, ddof=1) / np.sqrt(seeds)
        good = p_err > 0
        print(f"   (P+ - P-)/2 against 0 (no term linear in fNL in the linear P): chi2/shell = "
              f"{np.sum((p_mean[good] / p_err[good]) ** 2) / good.sum():.2f} over {good.sum()} shells")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), float(sys.argv[3]))
