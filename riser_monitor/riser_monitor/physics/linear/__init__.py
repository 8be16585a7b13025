"""Linear stability of the straight riser: modes (eq. 6-8), static buckling (eq. 15-19) and the
Galerkin-Floquet analysis of parametric resonance (eq. 9-14)."""
