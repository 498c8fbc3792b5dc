"""The finite-element wing of the paper's Example 2 (a Concorde-like supersonic transport wing).

Constant-strain triangles for the top cover, shear panels for the spar and rib webs down to the
mid-plane, pin-jointed bars for caps and posts; only the top half is idealized (mid-plane
symmetry), the root is clamped. :func:`build` is the ``"fem"`` entry of
:data:`fuzzywing.structure.MODELS`.
"""

from fuzzywing.structure.fem.assembly import Assembly, assemble
from fuzzywing.structure.fem.geometry import Layout, Planform, layout_from_problem
from fuzzywing.structure.fem.mesh import Mesh, generate_mesh
from fuzzywing.structure.fem.modal import Serep, choose_masters, eigen, serep
from fuzzywing.structure.fem.wing import FEWing, build, cached_assembly

__all__ = [
    "Assembly",
    "FEWing",
    "Layout",
    "Mesh",
    "Planform",
    "Serep",
    "assemble",
    "build",
    "cached_assembly",
    "choose_masters",
    "eigen",
    "generate_mesh",
    "layout_from_problem",
    "serep",
]
