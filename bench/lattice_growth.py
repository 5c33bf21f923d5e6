#!/usr/bin/env python3
"""Linear growth of a displaced simple-cubic lattice under exact Newtonian pair forces, against the fluid.

A tree code (or any code with the exact, lightly softened 1/r^2 force) started from a lattice does not
evolve the fluid: each mode q of the displacement field grows with the eigenvalues eps of the lattice's
dynamical matrix (the particle linear theory of Marcos, Baertschiger, Joyce, Gabrielli & Sylos Labini
2006, Phys. Rev. D 73, 103507), in Fourier space and in units of 4 pi G rho:

    D(q) = sum_G g(q + G) (q + G)(q + G)^T / |q + G|^2  -  sum_{G != 0} g(G) G G^T / |G|^2,

G the reciprocal lattice vectors 2 pi n / ell, g the Fourier transform of the softening (a Gaussian of the
softening length here: its details move D(q) only at q ~ 1/softening). The fluid limit is D = q^ q^T (one
longitudinal eigenvalue 1). A mode with eigenvalue eps follows, in ln a,

    x'' + (2 + dln E/dln a) x' = (3/2) Omega_m(a) eps x,

started as the fluid's growing mode at the initial a (x = 1, x' = 1). The density of mode q is q.u, so the
tree code's delta over the fluid's is sum_i (q^.e_i)^2 x(eps_i) / x(1) over the eigenvectors e_i. This is
the prediction that bench/nbody_comparison.sh prints beside the measured P of a tree code over a PM code.

Usage: lattice_growth.py --particles N --box L --softening S --a-start A [--omega-m OM] [--k K1,K2,...]
                         [--a-out A1,A2,...] [--directions 200]
"""
import argparse

import numpy as np


def dynamical_matrix(q, softening, nmax=24):
    """D(q)/(4 pi G rho) for a lattice of spacing 1; q and softening in units of the spacing."""
    n = np.arange(-nmax, nmax + 1)
    G = 2 * np.pi * np.stack(np.meshgrid(n, n, n, indexing="ij"), -1).reshape(-1, 3)
    window = lambda k2: np.exp(-k2 * softening**2 / 2)
    K = q[None, :] + G
    K2 = (K**2).sum(1)
    D = np.einsum("i,ij,ik->jk", window(K2) / K2, K, K)
    G0 = G[(G**2).sum(1) > 0]
    G2 = (G0**2).sum(1)
    return D - np.einsum("i,ij,ik->jk", window(G2) / G2, G0, G0)


def mode_growth(eps, a_start, a_out, omega_m, steps=6000):
    """x(a)/x(a_start) of modes with eigenvalues eps (array), started on the fluid's growing mode."""
    eps = np.asarray(eps, float)
    lna = np.linspace(np.log(a_start), np.log(max(a_out)), steps)
    h = lna[1] - lna[0]
    x, v, out = np.ones_like(eps), np.ones_like(eps), {}

    def accel(la, x, v):
        a = np.exp(la)
        om_a = omega_m / a**3 / (omega_m / a**3 + 1 - omega_m)
        return -(2 - 1.5 * om_a) * v + 1.5 * om_a * eps * x

    for i in range(steps - 1):
        la = lna[i]
        k1x, k1v = v, accel(la, x, v)
        k2x, k2v = v + h / 2 * k1v, accel(la + h / 2, x + h / 2 * k1x, v + h / 2 * k1v)
        k3x, k3v = v + h / 2 * k2v, accel(la + h / 2, x + h / 2 * k2x, v + h / 2 * k2v)
        k4x, k4v = v + h * k3v, accel(la + h, x + h * k3x, v + h * k3v)
        x = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        for a in a_out:
            if a not in out and np.exp(lna[i + 1]) >= a * (1 - 1e-12):
                out[a] = x.copy()
    return out


def tree_over_fluid(particles, box, softening, a_start, ks, a_out, omega_m=0.279, directions=200, seed=1):
    """Rows (k, k/k_Ny, mean delta_tree/delta_fluid per a_out, its standard error) over random directions."""
    ell = box / particles
    eps_grid = np.linspace(-1, 3, 801)
    table = mode_growth(eps_grid, a_start, a_out, omega_m)
    fluid = {a: np.interp(1.0, eps_grid, table[a]) for a in a_out}
    rng = np.random.default_rng(seed)
    rows = []
    for k in ks:
        q = k * ell
        values = []
        for _ in range(directions):
            direction = rng.normal(size=3)
            direction /= np.linalg.norm(direction)
            eps, vectors = np.linalg.eigh(dynamical_matrix(q * direction, softening / ell))
            weight = (vectors.T @ direction) ** 2
            values.append([np.sum(weight * np.interp(eps, eps_grid, table[a])) / fluid[a] for a in a_out])
        values = np.array(values)
        rows.append((k, q / np.pi, values.mean(0), values.std(0) / np.sqrt(directions)))
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--particles", type=int, required=True, help="lattice particles per side")
    p.add_argument("--box", type=float, required=True, help="Mpc/h")
    p.add_argument("--softening", type=float, required=True, help="comoving softening length, Mpc/h")
    p.add_argument("--a-start", type=float, required=True)
    p.add_argument("--omega-m", type=float, default=0.279)
    p.add_argument("--k", default="0.1,0.2,0.3,0.4,0.5", help="h/Mpc")
    p.add_argument("--a-out", default="0.3333333333,0.5,1")
    p.add_argument("--directions", type=int, default=200)
    args = p.parse_args()
    ks = [float(v) for v in args.k.split(",")]
    a_out = [float(v) for v in args.a_out.split(",")]
    print(f"# {args.particles}^3 lattice in {args.box} Mpc/h, softening {args.softening} Mpc/h, from a = {args.a_start}:"
          f" delta_tree/delta_fluid (mean over {args.directions} directions; P goes as its square)")
    print("# k k/k_Ny " + " ".join(f"a={a:.4g}" for a in a_out))
    for k, k_ny, mean, err in tree_over_fluid(args.particles, args.box, args.softening, args.a_start, ks, a_out,
                                              args.omega_m, args.directions):
        print(f"{k:.4f} {k_ny:.3f} " + " ".join(f"{m:.4f}({e:.4f})" for m, e in zip(mean, err)))


if __name__ == "__main__":
    main()
