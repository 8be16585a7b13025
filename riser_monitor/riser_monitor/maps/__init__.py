"""Precomputed maps: netCDF storage with the riser fingerprint (``store``), the catalogue of shipped
maps (``catalogue``), their generators (``stability_maps``, ``equilibrium_maps``) and plots.

numpy/scipy only: never imports rclpy or message packages (a test checks this)."""
