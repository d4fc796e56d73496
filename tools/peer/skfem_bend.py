#!/usr/bin/env python3
"""Independent peer of delam's Table 2 bends under linear kinematics, in scikit-fem.

Builds the curved bend of `cases/chang-springer/bend-a{90|120}-rh{1|2|4}-{out|in}.toml`
from its definition (not from delam's mesh), solves small-strain plane-strain elasticity
with perfectly bonded plies (one continuum, shared nodes: no interface elements), and
reports, per newton of end load,

* sigma_r and tau along the ply boundaries (the recovered nodal stresses of the elements
  on both sides, averaged), and the Chang-Springer delamination index
  d = sqrt((<sigma_r>/Y)^2 + (tau/S)^2) at the ply-boundary nodes, evaluated everywhere;
* the Tsai-Hill in-plane index sqrt(F) at the 3 x 3 Gauss points and at the nodes of every
  element, the nodal values extrapolated from the element's own Gauss points by the
  biquadratic Lagrange interpolant through them (delam's rule, src/element/recovery.rs),
  skipping the elements with a node within H of a clamped or loaded node
  (delam's end zones, src/model/end_zones.rs);

and, since the problem is linear, the first-failure loads F = 1 N / index, as F/(W H) in MPa.

Geometry (docs/verification.md section 2.1): base curve = inner surface, a leg of length
L = 4H along +x from the origin, an arc of inner radius R = (R/H) H turning right (clockwise)
by 180 deg - alpha, a second leg of length L; plies stacked outwards, 0.125 mm each;
[0_8] (alpha = 90, H = 1) or [0_3/90_3/0_3] (alpha = 120, H = 1.125). The start section is
fixed in x and y; the end section carries a uniform traction of resultant 1 N (W = 1 mm)
parallel to the clamped leg, +x for outward loading (opens the bend), -x for inward.
Material T300/1034-C (Table 1), plane strain (eps_ww = 0), the ply axes following the arc.
Elements: 9-node Lagrange quadrilaterals (ElementQuad2 on a MeshQuad2 whose nodes sit on
the exact arcs), 3 x 3 Gauss quadrature; refinement K multiplies the elements along the
arc, along each leg and through each ply (K = 1 is delam's shipped density).

Run (about 18 minutes on two shared cores for all cells at K = 1, 2, 4, 8; seconds at K = 1):

    python3 tools/peer/skfem_bend.py --out tests/data/peer/skfem_table2_linear.json --refine 1,2,4,8

Needs scikit-fem (tested with 12.0.2), numpy and scipy. tests/scikit_fem_peer_table2_linear.rs
reads the JSON; it does not need Python.
"""

import argparse
import datetime
import json
import math
import platform
import sys

import numpy as np
import scipy
import scipy.sparse.linalg
import skfem
from skfem import (
    Basis,
    BilinearForm,
    ElementQuad2,
    ElementVector,
    FacetBasis,
    LinearForm,
    MeshQuad,
    MeshQuad2,
    asm,
    condense,
    solve,
)

# T300/1034-C, Table 1 of the paper (MPa), as in cases/chang-springer/*.toml.
E1, E2, E3 = 146800.0, 11400.0, 11400.0
G12, G13, G23 = 6184.0, 6184.0, 4380.0
NU12, NU13, NU23 = 0.3, 0.3, 0.3
XT, XC, YT, YC, S_INPLANE = 1730.0, 1380.0, 66.5, 268.2, 133.7
Y_INTER, S_INTER = 66.5, 133.7
T_PLY = 0.125

CELLS = [
    # name, alpha (deg), R/H, loading
    ("bend-a90-rh1-out", 90, 1, "out"),
    ("bend-a90-rh2-out", 90, 2, "out"),
    ("bend-a90-rh4-out", 90, 4, "out"),
    ("bend-a120-rh1-out", 120, 1, "out"),
    ("bend-a120-rh2-out", 120, 2, "out"),
    ("bend-a120-rh4-out", 120, 4, "out"),
    ("bend-a90-rh1-in", 90, 1, "in"),
    ("bend-a120-rh1-in", 120, 1, "in"),
]


def compliance():
    """3D compliance in material axes, Voigt [11, 22, 33, 23, 13, 12]."""
    s = np.zeros((6, 6))
    s[0, 0], s[1, 1], s[2, 2] = 1 / E1, 1 / E2, 1 / E3
    s[0, 1] = s[1, 0] = -NU12 / E1
    s[0, 2] = s[2, 0] = -NU13 / E1
    s[1, 2] = s[2, 1] = -NU23 / E2
    s[3, 3], s[4, 4], s[5, 5] = 1 / G23, 1 / G13, 1 / G12
    return s


def ply_law(angle):
    """Plane-strain law of a 0 or 90 deg ply in its section axes (s along the ply, n through
    the thickness, w the width): D (3 x 3, [ss, nn, sn]) and the width-stress row
    sigma_ww = Dw . [eps_ss, eps_nn]."""
    c = np.linalg.inv(compliance())
    # material index of the section axes s, n, w and the s-n shear modulus
    if angle == 0:
        i_s, i_n, i_w, g = 0, 2, 1, G13
    elif angle == 90:
        i_s, i_n, i_w, g = 1, 2, 0, G23
    else:
        raise ValueError(angle)
    d = np.array(
        [
            [c[i_s, i_s], c[i_s, i_n], 0.0],
            [c[i_n, i_s], c[i_n, i_n], 0.0],
            [0.0, 0.0, g],
        ]
    )
    dw = np.array([c[i_w, i_s], c[i_w, i_n]])
    return d, dw


def tsai_hill_sqrt(s11, s22):
    """sqrt of Tsai-Hill with tau12 = 0 (plane strain, 0/90 plies: tau_sw = 0)."""
    x = np.where(s11 >= 0, XT, XC)
    y = np.where(s22 >= 0, YT, YC)
    f = (s11 / x) ** 2 - s11 * s22 / x**2 + (s22 / y) ** 2
    return np.sqrt(np.maximum(f, 0.0))


class Bend:
    """The bend's parameter map (s, z) -> (x, y) and ply data."""

    def __init__(self, alpha, rh, loading, refine):
        self.layup = [0] * 8 if alpha == 90 else [0] * 3 + [90] * 3 + [0] * 3
        self.h = T_PLY * len(self.layup)
        self.r = rh * self.h
        self.leg = 4.0 * self.h
        self.turn = math.pi - math.radians(alpha)
        self.n_arc = (32 if rh == 4 else 24) * refine
        self.n_leg = 16 * refine
        self.per_ply = refine
        self.arc_len = self.r * self.turn
        self.length = 2 * self.leg + self.arc_len
        self.centre = np.array([self.leg, -self.r])
        self.sign = 1.0 if loading == "out" else -1.0
        # parallel to the clamped leg, the sense of the outward normal of the end section
        end_dir = -self.turn
        self.load_dir = np.array([self.sign * (1.0 if -math.sin(end_dir) >= 0 else -1.0), 0.0])

    def map(self, s, z):
        """Physical position of base arc length s, height z (arrays)."""
        s = np.asarray(s, dtype=float)
        z = np.asarray(z, dtype=float)
        x = np.empty_like(s)
        y = np.empty_like(s)
        a = s <= self.leg
        x[a], y[a] = s[a], z[a]
        b = (s > self.leg) & (s <= self.leg + self.arc_len)
        phi = (s[b] - self.leg) / self.r
        rad = self.r + z[b]
        x[b] = self.centre[0] + rad * np.sin(phi)
        y[b] = self.centre[1] + rad * np.cos(phi)
        c = s > self.leg + self.arc_len
        t = s[c] - self.leg - self.arc_len
        rad = self.r + z[c]
        th = self.turn
        x[c] = self.centre[0] + rad * math.sin(th) + t * math.cos(th)
        y[c] = self.centre[1] + rad * math.cos(th) - t * math.sin(th)
        return x, y

    def s_nodes(self):
        """Element boundaries along the base curve (uniform in each segment)."""
        return np.concatenate(
            [
                np.linspace(0.0, self.leg, self.n_leg + 1),
                np.linspace(self.leg, self.leg + self.arc_len, self.n_arc + 1)[1:],
                np.linspace(self.leg + self.arc_len, self.length, self.n_leg + 1)[1:],
            ]
        )

    def z_nodes(self):
        return np.linspace(0.0, self.h, len(self.layup) * self.per_ply + 1)


GAUSS = math.sqrt(3.0 / 5.0)


def extrapolation_weights():
    """w[a][i]: the 1D Lagrange interpolant through the Gauss points -g, 0, g evaluated at
    the node coordinates -1, 0, 1 (delam's src/element/recovery.rs)."""
    g = GAUSS

    def at(t):
        return [t * (t - g) / (2 * g * g), (g * g - t * t) / (g * g), t * (t + g) / (2 * g * g)]

    return np.array([at(-1.0), at(0.0), at(1.0)])


def run_cell(name, alpha, rh, loading, refine):
    bend = Bend(alpha, rh, loading, refine)
    sn, zn = bend.s_nodes(), bend.z_nodes()
    param1 = MeshQuad.init_tensor(sn, zn)
    param = MeshQuad2.from_mesh(param1)
    xs, ys = bend.map(param.doflocs[0], param.doflocs[1])
    mesh = MeshQuad2(np.vstack([xs, ys]), param.t)
    element = ElementVector(ElementQuad2())
    basis = Basis(mesh, element, intorder=4)  # 3 x 3 Gauss points on each element
    # Parameter coordinates (s, z) of the quadrature points: the map is the same
    # isoparametric interpolation on the parameter mesh.
    pbasis = Basis(param, element, intorder=4)
    sq, zq = pbasis.mapping.F(basis.quadrature[0])  # (nelems, nqp)
    xq = basis.mapping.F(basis.quadrature[0])
    # ply of each element from its centroid height, and the ply-axis angle phi at each point
    zc = param.doflocs[1][param.t].mean(axis=0)
    ply = np.minimum((zc / T_PLY).astype(int), len(bend.layup) - 1)
    sc = param.doflocs[0][param.t].mean(axis=0)
    in_arc = (sc > bend.leg) & (sc < bend.leg + bend.arc_len)
    in_leg2 = sc >= bend.leg + bend.arc_len
    phi = np.zeros_like(sq)
    # arc: strip direction = clockwise tangent about the centre
    rel = xq - bend.centre[:, None, None]
    phi_arc = np.arctan2(rel[1], rel[0]) - math.pi / 2
    phi[in_arc] = phi_arc[in_arc]
    phi[in_leg2] = -bend.turn
    laws = {a: ply_law(a) for a in (0, 90)}
    angle = np.array([bend.layup[p] for p in ply])
    dloc = np.where(angle[:, None, None, None] == 0, laws[0][0][None, None, :, :], laws[90][0][None, None, :, :])
    # dloc: (nelems, 1, 3, 3) -> broadcast over points
    c, s = np.cos(phi), np.sin(phi)
    # engineering strain transformation eps_local = T eps_global, [xx, yy, xy]
    T = np.array(
        [
            [c * c, s * s, c * s],
            [s * s, c * c, -c * s],
            [-2 * c * s, 2 * c * s, c * c - s * s],
        ]
    )  # (3, 3, nelems, nqp)
    Dl = np.moveaxis(dloc[:, 0], 0, -1)[:, :, :, None]  # (3, 3, nelems, 1)
    Dg = np.einsum("kiep,klep,ljep->ijep", T, np.broadcast_to(Dl, (3, 3) + phi.shape), T)

    @BilinearForm
    def stiffness(u, v, w):
        def strain(q):
            g = q.grad
            return [g[0, 0], g[1, 1], g[0, 1] + g[1, 0]]

        eu, ev = strain(u), strain(v)
        d = w["D"]
        return sum(d[i, j] * eu[j] * ev[i] for i in range(3) for j in range(3))

    K = asm(stiffness, basis, D=Dg)
    # end traction: resultant 1 N over the end section (W = 1 mm)
    end = mesh.facets_satisfying(lambda x: np.isclose(*_end_distance(bend, x), atol=1e-9), boundaries_only=True)
    start = mesh.facets_satisfying(lambda x: np.isclose(x[0], 0.0, atol=1e-9), boundaries_only=True)
    fb = FacetBasis(mesh, element, facets=end, intorder=4)
    traction = bend.load_dir / bend.h

    @LinearForm
    def load(v, w):
        return traction[0] * v[0] + traction[1] * v[1]

    f = asm(load, fb)
    fixed = basis.get_dofs(start).all()
    u = solve(*condense(K, f, D=fixed))
    # the load vector's resultant is the 1 N end force (x components are the even DOFs)
    assert abs(f[0::2].sum() - traction[0] * bend.h) < 1e-12 and abs(f[1::2].sum()) < 1e-12

    # Gauss-point strains and local stresses
    grad = basis.interpolate(u).grad  # (2, 2, nelems, nqp)
    eps = np.array([grad[0, 0], grad[1, 1], grad[0, 1] + grad[1, 0]])
    eloc = np.einsum("ijep,jep->iep", T, eps)
    Dle = np.where(angle[None, None, :] == 0, laws[0][0][:, :, None], laws[90][0][:, :, None])
    Dwe = np.where(angle[None, :] == 0, laws[0][1][:, None], laws[90][1][:, None])
    sig = np.einsum("ije,jep->iep", Dle, eloc)  # [ss, nn, sn]
    sww = np.einsum("ie,iep->ep", Dwe, eloc[:2])
    gp = np.concatenate([sig, sww[None]], axis=0)  # (4, nelems, 9): ss, nn, sn, ww
    # skfem's point order: X[:, 3i + k] = (x_i, y_k), x, y in [0, 1] -> same as delam's
    W = extrapolation_weights()
    ext = np.einsum("ai,bk,ceik->ceab", W, W, gp.reshape(4, -1, 3, 3)).reshape(4, -1, 9)
    # node positions: reference (a/2, b/2), in the same (a, b) order
    ref_nodes = np.array([[a / 2, b / 2] for a in range(3) for b in range(3)]).T
    xn = mesh.mapping().F(ref_nodes)  # (2, nelems, 9)
    sn_, zn_ = param.mapping().F(ref_nodes)
    # in-plane index at Gauss points and nodes
    def th(st):
        s11 = np.where(angle[:, None] == 0, st[0], st[3])
        s22 = np.where(angle[:, None] == 0, st[3], st[0])
        return tsai_hill_sqrt(s11, s22)

    ip_gauss, ip_nodes = th(gp), th(ext)
    # end zones: elements with a node within H of a node of the start or end section
    marked_start = np.abs(sn_) < 1e-9
    marked_end = np.abs(sn_ - bend.length) < 1e-9
    marked = np.unique(np.round(np.concatenate([xn[:, marked_start], xn[:, marked_end]], axis=1).T, 12), axis=0)
    allnodes = xn.reshape(2, -1).T
    near = np.zeros(allnodes.shape[0], dtype=bool)
    for p in marked:
        near |= np.hypot(allnodes[:, 0] - p[0], allnodes[:, 1] - p[1]) < bend.h
    excluded = near.reshape(xn.shape[1:]).any(axis=1)
    ipm = np.maximum(ip_gauss.max(axis=1), ip_nodes.max(axis=1))
    ipm[excluded] = 0.0
    e_ip = int(np.argmax(ipm))
    node_ip = int(np.argmax(ip_nodes[e_ip]))
    # ply-boundary tractions: nodal values of both sides averaged
    keys_s = np.round(sn_ / bend.length * 2**22).astype(np.int64)
    z_idx = np.round(zn_ / T_PLY, 9)
    on_boundary = (np.abs(z_idx - np.round(z_idx)) < 1e-7) & (z_idx > 0.5) & (z_idx < len(bend.layup) - 0.5)
    kb = np.round(z_idx).astype(np.int64)
    sel = on_boundary
    key = keys_s[sel] * 64 + kb[sel]
    uniq, inv = np.unique(key, return_inverse=True)
    cnt = np.bincount(inv)
    snn = np.bincount(inv, ext[1][sel]) / cnt
    tsn = np.bincount(inv, ext[2][sel]) / cnt
    s_at = np.bincount(inv, sn_[sel]) / cnt
    b_at = uniq % 64
    d = np.sqrt((np.maximum(snn, 0) / Y_INTER) ** 2 + (tsn / S_INTER) ** 2)
    k_d = int(np.argmax(d))
    crit = int(b_at[k_d])
    # profile on the critical boundary (ply boundary crit: between plies crit-1 and crit, so
    # delam's interface index crit - 1)
    on = b_at == crit
    order = np.argsort(s_at[on])
    prof_s = s_at[on][order]
    prof_r = snn[on][order]
    prof_t = tsn[on][order]
    xd, yd = bend.map(np.array([s_at[k_d]]), np.array([crit * T_PLY]))
    xi, yi = xn[0, e_ip, node_ip], xn[1, e_ip, node_ip]
    wh = bend.h  # W = 1
    return {
        "refine": refine,
        "elements_arc": bend.n_arc,
        "elements_leg": bend.n_leg,
        "elements_per_ply": bend.per_ply,
        "elements": int(mesh.t.shape[1]),
        "dofs": int(basis.N),
        "delamination_index_per_newton": float(d[k_d]),
        "delamination_load_mpa": float(1.0 / d[k_d] / wh),
        "delamination_at": {
            "interface": crit - 1,
            "s_mm": float(s_at[k_d]),
            "arc_fraction": float((s_at[k_d] - bend.leg) / bend.arc_len),
            "xy": [float(xd[0]), float(yd[0])],
        },
        "in_plane_index_per_newton": float(ipm[e_ip]),
        "in_plane_load_mpa": float(1.0 / ipm[e_ip] / wh),
        "in_plane_at": {
            "ply": int(ply[e_ip]),
            "xy": [float(xi), float(yi)],
            "s_mm": float(sn_[e_ip, node_ip]),
            "z_mm": float(zn_[e_ip, node_ip]),
            "at_node": bool(ip_nodes[e_ip].max() >= ip_gauss[e_ip].max()),
        },
        "_profile": (bend, prof_s, prof_r, prof_t, crit),
    }


def _end_distance(bend, x):
    """(signed distance of x from the end section's line along the leg, 0)."""
    th = bend.turn
    d = np.array([math.cos(th), -math.sin(th)])
    p0 = bend.centre + bend.r * np.array([math.sin(th), math.cos(th)]) + bend.leg * d
    return (x[0] - p0[0]) * d[0] + (x[1] - p0[1]) * d[1], 0.0


def stations(bend):
    """Profile stations: mid-legs and the arc at fractions 0, 1/8, ..., 1."""
    arc = [bend.leg + f / 8 * bend.arc_len for f in range(9)]
    return [bend.leg / 2] + arc + [bend.length - bend.leg / 2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--refine", default="1,2,4,8", help="comma-separated K values (the test expects 1,2,4,8)")
    ap.add_argument("--cells", default="all")
    args = ap.parse_args()
    ks = [int(k) for k in args.refine.split(",")]
    cells = CELLS if args.cells == "all" else [c for c in CELLS if c[0] in args.cells.split(",")]
    out = {
        "provenance": {
            "script": "tools/peer/skfem_bend.py",
            "command": "python3 tools/peer/skfem_bend.py --out " + args.out + " --refine " + args.refine,
            "scikit-fem": skfem.__version__,
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "python": platform.python_version(),
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%MZ"),
            "element": "ElementQuad2 (9-node Lagrange) on MeshQuad2, nodes on the exact arcs, 3 x 3 Gauss",
            "model": "linear elasticity, plane strain, perfectly bonded plies (shared nodes), "
            "T300/1034-C, clamp fixed in x and y, end traction of 1 N resultant (W = 1 mm)",
            "units": "N, mm, MPa; loads as F/(W H) in MPa; profiles in MPa per newton",
            "reference": "the finest refinement K; refine multiplies delam's shipped density "
            "(elements along the arc, each leg and through each ply)",
        },
        "cells": [],
    }
    for name, alpha, rh, loading in cells:
        meshes = []
        for k in ks:
            r = run_cell(name, alpha, rh, loading, k)
            print(
                f"{name} K={k}: D {r['delamination_load_mpa']:.4f} MPa (interface "
                f"{r['delamination_at']['interface']}, arc {r['delamination_at']['arc_fraction']:.3f}), "
                f"I {r['in_plane_load_mpa']:.4f} MPa (ply {r['in_plane_at']['ply']}, "
                f"s {r['in_plane_at']['s_mm']:.3f}, z {r['in_plane_at']['z_mm']:.3f}), {r['dofs']} dofs",
                file=sys.stderr,
            )
            meshes.append(r)
        finest = meshes[-1]
        bend, ps, pr, pt, crit = finest["_profile"]
        prof = []
        for st in stations(bend):
            j = int(np.argmin(np.abs(ps - st)))
            assert abs(ps[j] - st) < 1e-9, (ps[j], st)
            x, y = bend.map(np.array([st]), np.array([crit * T_PLY]))
            prof.append(
                {
                    "s_mm": float(st),
                    "xy": [float(x[0]), float(y[0])],
                    "sigma_r_per_newton": float(pr[j]),
                    "tau_per_newton": float(pt[j]),
                }
            )
        for m in meshes:
            del m["_profile"]
        out["cells"].append(
            {
                "name": name,
                "alpha_deg": alpha,
                "r_over_h": rh,
                "loading": "outward" if loading == "out" else "inward",
                "thickness_mm": bend.h,
                "meshes": meshes,
                "profile": {"interface": crit - 1, "refine": finest["refine"], "stations": prof},
            }
        )
    with open(args.out, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
