"""Which finite-difference scheme the monitor runs (kept free of numba so that command-line
parsers can name the choices without compiling anything).

``DEFAULT_SCHEME``: what the live simulator, ``analysis simulate``, ``dynamic_equilibrium``,
the equilibrium, sea and damage map generators and the linearized FD cells of the Floquet charts
(``linear/fd_floquet.py``) run unless told otherwise: fourth-order differences in space, Verlet
in time (``fourth_order.py``; issue 12, docs/physics-nonlinear.md sections 3b and 9).
``"verlet"``, the paper's second-order differences, stays selectable as the reference.
"""
DEFAULT_SCHEME = "verlet4"
#: The schemes a user picks from (the ``*_python`` / ``*_reference`` kernels are for the tests).
PUBLIC_SCHEMES = ("verlet4", "verlet", "graded", "implicit")
#: The schemes the monitoring chain runs (``MonitorConfig.scheme``): the uniform-grid ones, whose
#: curvature stencils the fatigue stage reads; the graded grid's are not.
MONITOR_SCHEMES = ("verlet4", "verlet")
