"""A PD controller for rhonn_mj, from outside the package (its README.md)."""

from pd_controller.pd import CompiledPDController, PDConfig, PDController, PDNumbaConfig

__all__ = ["PDConfig", "PDController", "PDNumbaConfig", "CompiledPDController"]
