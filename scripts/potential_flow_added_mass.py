#!/usr/bin/env python3
"""Added-mass coefficient of the cylinder in the basin from potential flow, by a boundary-element method.

    python3 scripts/potential_flow_added_mass.py [--center 0.5 0.15] [--frequency 3] [--panels 2.5e-3]

Derivation. For small oscillations of a rigid body in an inviscid, irrotational fluid, the velocity
potential is φ = U(t) φ₁ for a body velocity U(t) e, with φ₁ the potential of unit velocity:
    ∇²φ₁ = 0 in the water,
    ∂φ₁/∂n_b = e·n_b on the body (n_b out of the body, into the water),
    ∂φ₁/∂n = 0 on the walls and the floor,
    on the free surface the linearised condition −ω² φ + g ∂φ/∂y = 0, i.e. ∂φ₁/∂y = K φ₁ with K = ω²/g
    (K → ∞ gives φ₁ = 0, the high-frequency limit; K = 0 a rigid lid).
The linearised pressure is p = −ρ ∂φ/∂t = −ρ U̇ φ₁, so the force on the body along e is
F = −∮ p e·n_b dΓ = ρ U̇ ∮ φ₁ e·n_b dΓ = −m_a U̇, and Ca = m_a / (ρ π r²) = −∮ φ₁ e·n_b dΓ / (π r²).
(In the closed basin the problem is real: no radiation damping; at 3 Hz the radiated waves are
exp(−2Ks) ≈ 2e-5 small at the submergence s = 0.15 m anyway.)

Method. Green's third identity with G = −ln r / 2π on the boundary of the water (the basin's rectangle and
the circle), c φ(x) = ∫ (G ∂φ/∂n − φ ∂G/∂n_y) dΓ with n out of the water and c = ½, discretised by
straight panels with constant φ and ∂φ/∂n, collocated at the panel midpoints (Gauss quadrature on other
panels, the exact self-integral of G). The unknowns are φ on the body, walls and floor and ∂φ/∂n on the
free surface (with K = ∞) or φ there (finite K). Self-check: an isolated circle gives Ca = 1
(`--check`). Prints Ca along x and y for K = ∞ (φ = 0), for the given frequency, and for a rigid lid.
"""
import argparse
import math
import sys

import numpy as np

GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(8)


def panels_of_polyline(points, closed):
    """Straight panels (start, end) along the points."""
    pts = list(points)
    if closed:
        pts.append(pts[0])
    return [(np.array(pts[k]), np.array(pts[k + 1])) for k in range(len(pts) - 1)]


def segment(a, b, size):
    n = max(1, int(math.ceil(np.linalg.norm(np.subtract(b, a)) / size)))
    return [tuple(np.add(a, (np.subtract(b, a)) * k / n)) for k in range(n)]


def influence(panels, normals):
    """G_ij = ∫_j G(x_i, y) dΓ_y and H_ij = ∫_j ∂G/∂n_y(x_i, y) dΓ_y (n out of the domain)."""
    mids = np.array([(a + b) / 2 for a, b in panels])
    n = len(panels)
    gmat = np.zeros((n, n))
    hmat = np.zeros((n, n))
    for j, (a, b) in enumerate(panels):
        length = np.linalg.norm(b - a)
        ys = a[None, :] + (b - a)[None, :] * ((GAUSS_X[:, None] + 1) / 2)
        w = GAUSS_W * length / 2
        d = ys[None, :, :] - mids[:, None, :]          # y − x, (n, q, 2)
        r2 = np.einsum("iqk,iqk->iq", d, d)
        gmat[:, j] = (-np.log(np.sqrt(r2)) / (2 * math.pi)) @ w
        hmat[:, j] = (-(d @ normals[j]) / (2 * math.pi * r2)) @ w
        gmat[j, j] = -length / (2 * math.pi) * (math.log(length / 2) - 1)
        hmat[j, j] = 0.0
    return gmat, hmat


def basin_panels(center, radius, width, depth, size, body_panels, basin=True):
    """Panels of the water's boundary: the circle (clockwise) and, with `basin`, the rectangle
    (counter-clockwise: floor, right wall, free surface, left wall); their kinds ("body", "wall",
    "surface"), the outward normals of the water and the lengths."""
    theta = np.linspace(0, 2 * math.pi, body_panels, endpoint=False)
    # The body traversed clockwise, so that the right-hand normal (out of the water) points into the body.
    circle = [(center[0] + radius * math.cos(-t), center[1] + radius * math.sin(-t)) for t in theta]
    panels = panels_of_polyline(circle, closed=True)
    kinds = ["body"] * len(panels)
    if basin:
        for (a, b, kind) in [((0, 0), (width, 0), "wall"), ((width, 0), (width, depth), "wall"),
                             ((width, depth), (0, depth), "surface"), ((0, depth), (0, 0), "wall")]:
            pts = segment(a, b, size) + [b]
            for p in panels_of_polyline(pts, closed=False):
                panels.append(p)
                kinds.append(kind)
    # Outward normal of the water: the right-hand normal of each panel for a counter-clockwise outer
    # boundary and a clockwise body.
    normals = np.array([[(b - a)[1], -(b - a)[0]] / np.linalg.norm(b - a) for a, b in panels])
    lengths = np.array([np.linalg.norm(b - a) for a, b in panels])
    return panels, np.array(kinds), normals, lengths


def add_basin_arguments(ap):
    """The geometry and panel options shared with potential_flow_transient.py."""
    ap.add_argument("--center", type=float, nargs=2, default=[0.5, 0.15])
    ap.add_argument("--radius", type=float, default=0.055)
    ap.add_argument("--width", type=float, default=1.0)
    ap.add_argument("--depth", type=float, default=0.3)
    ap.add_argument("--panels", type=float, default=2.5e-3, help="panel size on the basin, m")
    ap.add_argument("--body-panels", type=int, default=256)


def added_mass(center, radius, width, depth, size, body_panels, k_surface, check=False):
    """(Ca_x, Ca_y). k_surface = inf: φ = 0 on the free surface; a number: ∂φ/∂y = K φ there."""
    panels, kinds, normals, lengths = basin_panels(center, radius, width, depth, size, body_panels,
                                                   basin=not check)
    gmat, hmat = influence(panels, normals)
    n = len(panels)
    surface = kinds == "surface"
    body_sel = kinds == "body"
    result = []
    for axis in (0, 1):
        e = np.zeros(2)
        e[axis] = 1.0
        # Known ∂φ/∂n (out of the water): −e·n_b = e·n on the body (n = −n_b), 0 on walls.
        q = np.where(body_sel, normals @ e, 0.0)
        # ½ φ + H φ − G q = 0, unknowns φ (non-surface and, for finite K, surface) or q (surface, K = ∞).
        a = 0.5 * np.eye(n) + hmat
        rhs = gmat @ q
        if math.isinf(k_surface):
            # φ = 0 on the surface, q unknown there: move −G q_s to the left.
            a[:, surface] = -gmat[:, surface]
        else:
            # q = K φ on the surface (n = +y there).
            a[:, surface] -= k_surface * gmat[:, surface]
        x = np.linalg.solve(a, rhs)
        phi = np.where(surface, 0.0 if math.isinf(k_surface) else x, x)
        n_b = -normals[body_sel]
        integral = np.sum(phi[body_sel] * (n_b @ e) * lengths[body_sel])
        result.append(-integral / (math.pi * radius**2))
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_basin_arguments(ap)
    ap.add_argument("--frequency", type=float, default=3.0)
    ap.add_argument("--check", action="store_true", help="isolated circle (Ca must be 1)")
    args = ap.parse_args()
    if args.check:
        ca = added_mass(args.center, args.radius, 0, 0, 0, args.body_panels, math.inf, check=True)
        print(f"isolated circle, {args.body_panels} panels: Ca_x = {ca[0]:.5f}, Ca_y = {ca[1]:.5f} (exact 1)")
        return 0 if all(abs(c - 1) < 2e-3 for c in ca) else 1
    k = (2 * math.pi * args.frequency) ** 2 / 9.81
    print(f"cylinder r = {args.radius} m at {tuple(args.center)} in a {args.width} m × {args.depth} m basin; "
          f"panels {args.panels * 1e3:g} mm on the basin, {args.body_panels} on the body")
    for label, kk in [("free surface φ = 0 (high frequency)", math.inf),
                      (f"linear free surface at {args.frequency:g} Hz (K = {k:.1f} 1/m)", k),
                      ("rigid lid (low frequency)", 0.0)]:
        ca = added_mass(args.center, args.radius, args.width, args.depth, args.panels, args.body_panels, kk)
        print(f"{label}: Ca_x = {ca[0]:.4f}, Ca_y = {ca[1]:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
