"""Nonlinear dynamics (paper section 4): the finite-difference simulator of eq. (20)-(21), dynamic
equilibrium detection and the regime classifier."""
