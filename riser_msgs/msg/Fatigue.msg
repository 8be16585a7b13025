# Accumulated fatigue damage of the riser (Palmgren-Miner sum with a DNV-RP-C203 S-N curve),
# rainflow-counted from the simulated hot-spot stress at the output stations, durable across
# restarts (an SQLite store per riser), from riser_monitor's simulator node (issue 15).
# Hot-spot stress: SCF (T_e / A +- E w'' D_o / 2) on both sides of the section; each station
# reports the worse side.  depth_m, damage and damage_rate_per_year are parallel arrays of
# equal length (one entry per station).  NaN = not known yet (too little data counted).

std_msgs/Header header            # stamp: data time of the newest stress sample counted

string sn_curve                   # DNV-RP-C203 curve, "<class>[-cp|-fc]" (air / seawater with CP / free corrosion)
float64 stress_concentration_factor   # SCF [-]
float64 design_fatigue_factor     # DFF [-]; allowed damage over the service life = 1 / DFF

float64[] depth_m                 # z of each station, downward from the top [m]
float64[] damage                  # accumulated Miner damage D [-] (closed cycles + open residue as half cycles)
float64[] damage_rate_per_year    # dD/dt over the recent rate window at the current sea state [1/year]; NaN early

uint32 worst_station              # index into depth_m of the largest damage
float64 worst_depth_m             # its depth [m]
float64 max_damage                # its damage [-]
float64 max_damage_rate_per_year  # largest rate over the stations [1/year]; NaN early
float64 remaining_life_years      # min over hot spots of (1/DFF - D) / rate [year]; +inf at zero rate, NaN early, 0 when spent

float64 counted_time_s            # data time counted into the store since it was created [s]
string store_path                 # the SQLite store holding this damage (":memory:" = not kept)
