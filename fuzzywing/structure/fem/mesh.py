"""Mesh generator: the top-half idealization of the wing box from a :class:`Layout`.

The structural grid is tensor-product in (span fraction eta, chord fraction xi): the spanwise
stations are the rib and skin-region stations, the chordwise ones the spar stations; each
interval is split into equal parts, ``BASE_SUBDIVISIONS`` of them at level 0 and ``2**level``
times as many at ``level``. A top-cover node sits at every grid point,
at ``(x, y) = (x_le(y) + xi c(y), eta b)``, a height ``z = h(y)/2`` above the mid-plane. Every
grid cell is split into two constant-strain triangles. Along the spar and rib lines a row of
shear panels runs from the top cover down to the mid-plane, with a cap (bar) on top and a post
(vertical bar) at every web node; each web node has a mid-plane node below it.

Degrees of freedom (before constraints): u, v, w of every top node, w of every mid-plane node
(mid-plane symmetry: the in-plane motion of the mid-plane is zero in bending). A membrane cover
gives almost no stiffness to the w of a top node that has no web below it (a node inside a bay),
so that w is not a degree of freedom: it varies linearly in the chord fraction between the two
spars at that station, which reproduces every field linear in the chord fraction, and so every
rigid-body motion. (A transfinite, Coons, interpolation from the whole bay boundary was tried:
it has 60 % more nonzeros and converges more slowly.) This is the constraint matrix ``T``
(``d_full = T q``). The root (eta = 0) is clamped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from fuzzywing.exceptions import DomainError
from fuzzywing.structure.fem.geometry import Layout

__all__ = ["DOF_U", "DOF_V", "DOF_W", "DOF_WMID", "Mesh", "generate_mesh"]

DOF_U, DOF_V, DOF_W, DOF_WMID = 0, 1, 2, 3
#: Highest refinement level accepted (level 4 of Example 2 is ~200,000 DOFs).
MAX_LEVEL = 4
#: Parts per spanwise (rib bay) and chordwise (spar bay) interval at level 0; level L splits each
#: into ``2**L`` times as many. Chosen from a study of the Example 2 wing (docs/example2.md): the
#: flutter Mach number converges slowest in the spanwise direction, the frequencies in the
#: chordwise one.
BASE_SUBDIVISIONS = (3, 4)


def _subdivide(stations: np.ndarray, n: int) -> np.ndarray:
    parts = [np.linspace(a, b, n + 1)[:-1]
             for a, b in zip(stations[:-1], stations[1:], strict=True)]
    return np.concatenate([*parts, stations[-1:]])


@dataclass(frozen=True, eq=False)
class Mesh:
    """The FE idealization: nodes, elements, DOF map and constraint matrix (SI units).

    Attributes
    ----------
    layout : Layout
        What was meshed.
    level : int
        Refinement level; each structural interval is split into ``BASE_SUBDIVISIONS`` parts
        times ``2**level`` (spanwise, chordwise).
    eta, xi : numpy.ndarray
        Spanwise (fraction of semispan) and chordwise (fraction of chord) grid stations.
    x, y, z : numpy.ndarray
        Top-node coordinates [m] (``z`` = half the structural depth).
    triangles : numpy.ndarray
        (n_tri, 3) top-node indices, counter-clockwise in the x-y plane seen from above.
    tri_region : numpy.ndarray
        Skin region (0-based) of each triangle.
    webs : numpy.ndarray
        (n_web, 2) top-node indices of each shear panel's top edge (also the caps).
    web_is_spar : numpy.ndarray
        True for spar webs, False for rib webs.
    mid_of_top : numpy.ndarray
        Index of the mid-plane node below each top node, -1 where there is none.
    top_of_mid : numpy.ndarray
        Top node above each mid-plane node (the posts).
    post_share : numpy.ndarray
        Post area of each mid-plane node's post per unit bar area x6 (smeared posts).
    post_web_length : numpy.ndarray
        Length of web strip each post stands for [m]: the post also carries the web's own
        vertical direct stiffness, area = web thickness x this length.
    rib_rows, spar_cols : numpy.ndarray
        Indices into ``eta`` of the grid rows on a rib, and into ``xi`` of the grid columns
        on a spar: the lines along which the webs run.
    T : scipy.sparse.csr_matrix
        (n_full, n_dof) constraint matrix: full DOF vector = ``T @ q``.
    dof_kind, dof_node : numpy.ndarray
        Kind (DOF_U, DOF_V, DOF_W, DOF_WMID) and node (top or mid index) of each free DOF.

    """

    layout: Layout
    level: int
    eta: np.ndarray
    xi: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    triangles: np.ndarray
    tri_region: np.ndarray
    webs: np.ndarray
    web_is_spar: np.ndarray
    mid_of_top: np.ndarray
    top_of_mid: np.ndarray
    T: sp.csr_matrix
    dof_kind: np.ndarray
    dof_node: np.ndarray
    post_share: np.ndarray = field(repr=False)
    post_web_length: np.ndarray = field(repr=False)
    rib_rows: np.ndarray = field(repr=False)
    spar_cols: np.ndarray = field(repr=False)

    @property
    def n_top(self) -> int:
        """Number of top-cover nodes."""
        return self.x.size

    @property
    def n_mid(self) -> int:
        """Number of mid-plane nodes."""
        return self.top_of_mid.size

    @property
    def n_full(self) -> int:
        """Unconstrained DOF count: 3 per top node plus 1 per mid-plane node."""
        return 3 * self.n_top + self.n_mid

    @property
    def n_dof(self) -> int:
        """Free DOF count (after the root clamp and the bay constraints)."""
        return self.dof_kind.size

    @property
    def n_elements(self) -> dict[str, int]:
        """Element counts by kind."""
        return {"triangles": len(self.triangles), "shear_panels": len(self.webs),
                "caps": len(self.webs), "posts": self.n_mid}

    @property
    def transverse_dofs(self) -> np.ndarray:
        """Indices of the free transverse (w) DOFs, top and mid-plane."""
        return np.flatnonzero((self.dof_kind == DOF_W) | (self.dof_kind == DOF_WMID))

    def full_index(self, kind: int, node: np.ndarray) -> np.ndarray:
        """Full-vector DOF index of ``kind`` at top (or mid, for DOF_WMID) nodes ``node``."""
        node = np.asarray(node)
        if kind == DOF_WMID:
            return 3 * self.n_top + node
        return 3 * node + kind

    def grid_index(self, k: int, l: int) -> int:  # noqa: E741 - row/column of the grid
        """Top-node index of grid point (span row ``k``, chord column ``l``)."""
        return k * self.xi.size + l

    def w_rows(self) -> sp.csr_matrix:
        """(n_top, n_dof) map from free DOFs to the vertical displacement of each top node."""
        return self.T[self.full_index(DOF_W, np.arange(self.n_top))]


def generate_mesh(layout: Layout, level: int = 1, *,
                  subdivisions: tuple[int, int] | None = None) -> Mesh:
    """Mesh ``layout`` at refinement ``level`` (``2**level`` times the level-0 parts).

    ``subdivisions = (n_span, n_chord)``, when given, overrides the parts per spanwise and per
    chordwise interval (for studies of the mesh; ``level`` is then only recorded).

    Raises
    ------
    DomainError
        If ``level`` is not an integer in ``[0, MAX_LEVEL]``.

    """
    if isinstance(level, bool) or not isinstance(level, (int, np.integer)) or not (
            0 <= level <= MAX_LEVEL):
        raise DomainError(f"refinement level must be an integer in [0, {MAX_LEVEL}], found "
                          f"{level!r}", quantity="refinement")
    n, n_chord = (b * 2 ** int(level) for b in BASE_SUBDIVISIONS)
    if subdivisions is not None:
        n, n_chord = (int(v) for v in subdivisions)
        if n < 1 or n_chord < 1:
            raise DomainError(f"subdivisions must be positive, found {subdivisions}",
                              quantity="refinement")
    pf = layout.planform
    b = pf.semispan
    span_st = np.unique(np.concatenate([layout.rib_fractions, layout.skin_region_fractions]))
    eta = _subdivide(span_st, n)
    xi = _subdivide(layout.spar_fractions, n_chord)
    nk, nl = eta.size, xi.size
    rib_rows = np.flatnonzero(np.isin(np.round(eta, 12), np.round(layout.rib_fractions, 12)))
    spar_cols = np.flatnonzero(np.isin(np.round(xi, 12), np.round(layout.spar_fractions, 12)))

    yy = np.repeat(eta * b, nl)
    xx = (pf.x_le(eta * b)[:, None] + xi[None, :] * pf.chord(eta * b)[:, None]).ravel()
    zz = np.repeat(0.5 * layout.depth(eta * b), nl)

    node = np.arange(nk * nl).reshape(nk, nl)
    # Two triangles per cell, counter-clockwise seen from above (x aft, y outboard, z up means
    # the x-y frame is left-handed seen from above; orientation is fixed by the area sign below).
    a, b_, c, d = node[:-1, :-1], node[:-1, 1:], node[1:, 1:], node[1:, :-1]
    # checkerboard of the two diagonals (a "union-jack" pattern): no preferred direction, which
    # converges markedly faster than one diagonal everywhere on this skewed, tapered grid
    flipc = ((np.arange(nk - 1)[:, None] + np.arange(nl - 1)[None, :]) % 2).astype(bool)
    t1 = np.where(flipc[..., None], np.stack([a, b_, d], -1), np.stack([a, b_, c], -1))
    t2 = np.where(flipc[..., None], np.stack([b_, c, d], -1), np.stack([a, c, d], -1))
    tri = np.concatenate([t1.reshape(-1, 3), t2.reshape(-1, 3)])
    x0, y0 = xx[tri], yy[tri]
    area2 = ((x0[:, 1] - x0[:, 0]) * (y0[:, 2] - y0[:, 0])
             - (x0[:, 2] - x0[:, 0]) * (y0[:, 1] - y0[:, 0]))
    if np.any(np.abs(area2) <= 1e-12 * np.max(np.abs(area2))):
        raise DomainError("degenerate mesh: a triangle has zero area (zero chord at a station?)",
                          quantity="planform")
    flip = area2 < 0
    tri[flip] = tri[flip][:, [0, 2, 1]]
    eta_c = eta[tri // nl].mean(axis=1)
    region = np.clip(np.searchsorted(layout.skin_region_fractions, eta_c, side="right") - 1,
                     0, layout.n_regions - 1)

    # webs: along spar columns (spanwise segments) and rib rows (chordwise segments)
    spar_w = np.stack([node[:-1, spar_cols], node[1:, spar_cols]], -1).reshape(-1, 2)
    rib_w = np.stack([node[rib_rows, :-1], node[rib_rows, 1:]], -1).reshape(-1, 2)
    webs = np.concatenate([spar_w, rib_w])
    web_is_spar = np.r_[np.ones(len(spar_w), bool), np.zeros(len(rib_w), bool)]
    on_web = np.zeros((nk, nl), bool)
    on_web[:, spar_cols] = True
    on_web[rib_rows, :] = True
    top_of_mid = np.flatnonzero(on_web.ravel())
    mid_of_top = np.full(nk * nl, -1)
    mid_of_top[top_of_mid] = np.arange(top_of_mid.size)
    # Posts are smeared along the webs: each level-0 web segment (between adjacent spar and rib
    # stations) carries a post area x6 shared half to each end; a refined segment, one of m, gives
    # 1/(2m) of it to each end. The structure is then the same at every level.
    post_share = np.zeros(top_of_mid.size)
    for seg, m in ((spar_w, n), (rib_w, n_chord)):
        np.add.at(post_share, mid_of_top[seg.ravel()], 0.5 / m)
    # A shear panel has no direct stiffness; the web's own vertical direct stiffness is given
    # to the posts as the web strip each node stands for: half of each adjacent web's length.
    seg_len = np.hypot(xx[webs[:, 1]] - xx[webs[:, 0]], yy[webs[:, 1]] - yy[webs[:, 0]])
    post_web_length = np.zeros(top_of_mid.size)
    np.add.at(post_web_length, mid_of_top[webs.ravel()], np.repeat(0.5 * seg_len, 2))

    n_top, n_mid = nk * nl, top_of_mid.size
    n_full = 3 * n_top + n_mid
    root = (np.arange(n_top) // nl) == 0
    # free DOFs: u, v of every non-root top node; w of non-root web nodes (top and mid)
    kinds, nodes, fulls = [], [], []
    free_top = np.flatnonzero(~root)
    for kind in (DOF_U, DOF_V):
        kinds.append(np.full(free_top.size, kind))
        nodes.append(free_top)
        fulls.append(3 * free_top + kind)
    w_top = np.flatnonzero(~root & on_web.ravel())
    kinds.append(np.full(w_top.size, DOF_W))
    nodes.append(w_top)
    fulls.append(3 * w_top + DOF_W)
    w_mid = np.flatnonzero(~root[top_of_mid])
    kinds.append(np.full(w_mid.size, DOF_WMID))
    nodes.append(w_mid)
    fulls.append(3 * n_top + w_mid)
    dof_kind = np.concatenate(kinds)
    dof_node = np.concatenate(nodes)
    dof_full = np.concatenate(fulls)
    order = np.argsort(dof_full, kind="stable")  # keep DOFs in full-vector order (banded)
    dof_kind, dof_node, dof_full = dof_kind[order], dof_node[order], dof_full[order]
    q_of_full = np.full(n_full, -1)
    q_of_full[dof_full] = np.arange(dof_full.size)

    rows = [dof_full]
    cols = [np.arange(dof_full.size)]
    vals = [np.ones(dof_full.size)]
    # interior w of each bay: linear in the chord fraction between the two spars at that station
    lb = np.searchsorted(spar_cols, np.arange(nl), side="right") - 1
    interior = np.argwhere(~on_web)
    for k, l in interior:  # noqa: E741
        l0, l1 = spar_cols[lb[l]], spar_cols[lb[l] + 1]
        s = (xi[l] - xi[l0]) / (xi[l1] - xi[l0])
        terms = ((k, l0, 1 - s), (k, l1, s))
        for kk, ll, wgt in terms:
            q = q_of_full[3 * node[kk, ll] + DOF_W]
            if q >= 0 and wgt != 0.0:
                rows.append(np.array([3 * node[k, l] + DOF_W]))
                cols.append(np.array([q]))
                vals.append(np.array([wgt]))
    T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n_full, dof_full.size))
    return Mesh(layout=layout, level=int(level), eta=eta, xi=xi, x=xx, y=yy, z=zz,
                triangles=tri, tri_region=region, webs=webs, web_is_spar=web_is_spar,
                mid_of_top=mid_of_top, top_of_mid=top_of_mid, T=T, dof_kind=dof_kind,
                dof_node=dof_node, post_share=post_share,
                post_web_length=post_web_length, rib_rows=rib_rows, spar_cols=spar_cols)
