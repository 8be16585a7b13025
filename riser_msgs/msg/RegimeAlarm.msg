# Operator alarm for one riser: the combined verdict of heave estimate, stability maps and
# simulation, from riser_monitor's alarm node (with hysteresis).

uint8 LEVEL_OK=0
uint8 LEVEL_WARN=1
uint8 LEVEL_ALARM=2
uint8 LEVEL_CRITICAL=3
uint8 LEVEL_STALE=4               # no fresh or trustworthy heave input

uint8 REGIME_STABLE=0
uint8 REGIME_PARAMETRIC_RESONANCE=1
uint8 REGIME_SUBCRITICAL_LOCAL_BUCKLING=2
uint8 REGIME_SUPERCRITICAL_LOCAL_BUCKLING=3
uint8 REGIME_STATIC_BUCKLING=4
uint8 REGIME_UNKNOWN=5

std_msgs/Header header

uint8 level                       # LEVEL_*
uint8 regime                      # REGIME_*
string regime_label               # e.g. "subcritical_local_buckling"

float64 amplitude_m               # heave amplitude the verdict is for [m]
float64 frequency_rad_s           # heave frequency the verdict is for [rad/s]
float64 max_bending_stress_pa     # governing bending stress (simulated or predicted) [Pa]
float64 yield_stress_pa           # yield stress used [Pa]
float64 stress_utilization        # max_bending_stress_pa / yield_stress_pa [-]
float64 max_multiplier            # largest Floquet multiplier at the heave point [-]

float64 level_since_s             # seconds this level has been held [s]
string reason                     # human-readable reason for the level
