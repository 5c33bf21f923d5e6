#!/usr/bin/env python3
"""The multipoles' shot noise and Gaussian variances (docs/conventions.md: Redshift space) checked on
Gaussian fields with Kaiser's anisotropy, P(k, mu) = A (1 + f mu^2)^2 with a flat A, made here with numpy:

1. Variance: R meshes of the field (no particles, no shot noise) measured with
   --multipoles 0,2 --los z; the scatter of P0, P2, B0_1 and B2_j over the R meshes against the mean
   of their *_var_gauss columns (median and mean over the rows of the ratio).
2. Shot noise: S Poisson samples of the same kind of field on a finer mesh with thicker shells, where
   the shot terms stand out of the noise (n_bar P ~ 0.5, cell rms ~ 0.25; each cell's count drawn from
   Poisson(n_bar V_cell (1 + delta)), positions uniform in the cell), measured with the shot noise
   subtracted. A Gaussian field has no bispectrum, so what is left of the shot-noise template in the
   subtracted B0_1 and B2_j (its fitted amplitude, weighted by B*_var_gauss) must be 0, and in the raw
   B + B*_shot 1, within the error from the scatter over the samples.

Prints Markdown tables. Uses the Python module (build it first):

    PYTHONPATH=build/python /usr/bin/python3 bench/rsd_gaussian_checks.py [N=32] [R=200] [S=24]
"""
import sys

import numpy as np

import bispec

N = int(sys.argv[1]) if len(sys.argv) > 1 else 32
R = int(sys.argv[2]) if len(sys.argv) > 2 else 200
S = int(sys.argv[3]) if len(sys.argv) > 3 else 24
BOX, F = 500.0, 0.7  # Mpc/h, growth rate
AMPLITUDE = 120.0  # (Mpc/h)^3, the variance check's meshes
SHOT_N, SHOT_DK, SHOT_AMPLITUDE, NBAR = 2 * N, 2, 30.0, 0.017  # the shot check's; n_bar in (h/Mpc)^3
OPTIONS = dict(multipoles="0,2", los="z", cache_dir="none", quiet=True, threads=1)


def gaussian_field(rng, n=N, amplitude=AMPLITUDE):
    """delta(x) on N^3 with <|delta_k|^2> = P(k, mu)/V (docs/conventions.md: Units and Fourier convention)."""
    white = rng.standard_normal((n, n, n))
    k = np.fft.fftfreq(n) * n
    kz = np.fft.rfftfreq(n) * n
    kx, ky, kzz = np.meshgrid(k, k, kz, indexing="ij")
    k2 = kx**2 + ky**2 + kzz**2
    mu2 = np.divide(kzz**2, k2, out=np.zeros_like(k2), where=k2 > 0)
    power = amplitude * (1 + F * mu2) ** 2
    power[0, 0, 0] = 0
    # numpy's rfftn is n^3 delta_k; white noise's has variance n^3.
    modes = np.fft.rfftn(white) * np.sqrt(n**3 * power / BOX**3)
    return np.fft.irfftn(modes, s=(n, n, n))


def poisson_sample(delta, rng):
    n = delta.shape[0]
    cell = BOX / n
    counts = rng.poisson(NBAR * cell**3 * np.clip(1 + delta, 0, None))
    cells = np.repeat(np.arange(n**3), counts.ravel())
    ijk = np.stack(np.unravel_index(cells, (n, n, n)), axis=1)
    return (ijk + rng.uniform(size=ijk.shape)) * cell


def columns(result, group, names):
    return {n: np.asarray(result.__getattribute__(group)[n]) for n in names}


def ratio_row(name, values, variances):
    scatter = np.var(values, axis=0, ddof=1)
    predicted = np.mean(variances, axis=0)
    keep = predicted > 0
    r = scatter[keep] / predicted[keep]
    error = np.sqrt(2 / (len(values) - 1))
    return f"| {name} | {np.median(r):.3f} | {np.mean(r):.3f} | {r.size} | {error:.3f} |"


def variance_check(rng):
    p_names = ["P0", "P2"]
    b_names = ["B0_1", "B2_1", "B2_2", "B2_3"]
    values = {n: [] for n in p_names + b_names}
    variances = {n: [] for n in p_names + b_names}
    for _ in range(R):
        r = bispec.measure(delta=gaussian_field(rng), box=BOX, dk=1, **OPTIONS)
        for n in p_names:
            keep = np.asarray(r.power["n_modes"]) > 0
            values[n].append(np.asarray(r.power[n])[keep])
            variances[n].append(np.asarray(r.power[n + "_var_gauss"])[keep])
        for n in b_names:
            values[n].append(np.asarray(r.bispectrum[n]))
            variances[n].append(np.asarray(r.bispectrum[n + "_var_gauss"]))
    print(f"Variance: {R} Gaussian meshes {N}^3 in {BOX:g} Mpc/h, f = {F}, shells of 1 k_f\n")
    print("| column | median scatter/var_gauss | mean | rows | expected spread of one row |")
    print("|---|---|---|---|---|")
    for n in p_names + b_names:
        print(ratio_row(n, np.array(values[n]), np.array(variances[n])))


def shot_check(rng):
    names = ["B0_1", "B2_1", "B2_2", "B2_3"]
    # Per sample and column: the amplitude A of the shot-noise template in the data, a fit
    # A = sum_t X_t s_t / v_t / sum_t s_t^2 / v_t over the triangles t (s the sample's B*_shot, v its
    # B*_var_gauss), for the subtracted X = B (0 if the subtraction is right) and the raw X = B + s (1).
    amplitude = {n: {"subtracted": [], "raw": []} for n in names}
    ratio = {n: [] for n in names}
    particles = 0
    for _ in range(S):
        pos = poisson_sample(gaussian_field(rng, SHOT_N, SHOT_AMPLITUDE), rng)
        particles += len(pos)
        r = bispec.measure(positions=pos, box=BOX, ngrid=SHOT_N, dk=SHOT_DK, mas="cic", interlace=True,
                           shot_noise="poisson", **OPTIONS)
        for n in names:
            b, shot = np.asarray(r.bispectrum[n]), np.asarray(r.bispectrum[n + "_shot"])
            var = np.asarray(r.bispectrum[n + "_var_gauss"])
            norm = np.sum(shot**2 / var)
            amplitude[n]["subtracted"].append(np.sum(b * shot / var) / norm)
            amplitude[n]["raw"].append(np.sum((b + shot) * shot / var) / norm)
            ratio[n].append(np.median(np.abs(shot) / np.sqrt(var)))
    print(f"\nShot noise: {S} Poisson samples ({particles / S:.0f} particles each, n_bar = {NBAR} (h/Mpc)^3) "
          f"of Gaussian fields {SHOT_N}^3 in {BOX:g} Mpc/h, f = {F}, shells of {SHOT_DK} k_f\n")
    print("| column | shot-noise amplitude left after the subtraction | in the raw sum | median |shot|/sigma, "
          "one sample |")
    print("|---|---|---|---|")
    for n in names:
        cells = []
        for kind in ("subtracted", "raw"):
            a = np.array(amplitude[n][kind])
            cells.append(f"{a.mean():+.3f} ± {a.std(ddof=1) / np.sqrt(len(a)):.3f}")
        print(f"| {n} | {cells[0]} | {cells[1]} | {np.median(ratio[n]):.3f} |")


def main():
    rng = np.random.default_rng(2026)
    variance_check(rng)
    shot_check(rng)


if __name__ == "__main__":
    main()
