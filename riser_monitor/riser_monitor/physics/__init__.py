"""Pure numpy/scipy physics core of the riser monitor (Kuiper, Brugmans & Metrikine 2008).

Never imports rclpy or message packages (a test checks this).
"""
from .model.params import RiserParams, params_with_overrides

__all__ = ["RiserParams", "params_with_overrides"]
