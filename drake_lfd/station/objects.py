"""The five objects of the thesis (Table 3.2): sizes and masses, and their SDF files.

Sizes are the object's extent along the stack's depth (x_K), across it (y_K) and its
height, as it lies on the stack. `tests/station/test_models.py` checks the SDF files agree.
"""

from dataclasses import dataclass

from drake_lfd.paths import MODELS_DIR


@dataclass(frozen=True)
class ObjectSpec:
    name: str
    depth: float   # along the stack's depth x_K, m
    width: float   # across the stack y_K, m
    height: float  # m
    mass: float    # kg

    @property
    def sdf_path(self):
        return MODELS_DIR / "objects" / f"{self.name}.sdf"


OBJECT_SPECS = {
    spec.name: spec
    for spec in (
        ObjectSpec("book", 0.12, 0.19, 0.03, 0.395),
        ObjectSpec("notebook", 0.09, 0.14, 0.02, 0.140),
        ObjectSpec("clamp", 0.09, 0.12, 0.02, 0.052),
        ObjectSpec("plate", 0.18, 0.18, 0.012, 0.046),
        ObjectSpec("wooden_block", 0.06, 0.14, 0.05, 0.225),
    )
}
