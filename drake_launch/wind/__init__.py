"""Wind on the module: the `Wind` LeafSystem (pressure drag on the module's dry faces)."""

from drake_launch.wind.system import Wind

__all__ = ["Wind"]
