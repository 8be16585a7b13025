"""The riser model of the paper: parameters (Table 1), effective tension T_e(z, t) (eq. 2) and its
registry of tension models (inextensible, extensible), and the regime vocabulary."""
