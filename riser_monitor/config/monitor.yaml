# riser_monitor: parameters of the monitor suite (installed to share/riser_monitor/config/).
# The riser is paper Table 1 (Kuiper, Brugmans & Metrikine 2008) with A1 = 13.5e3 and
# k = L W_a / a_c (eq. 17; riser.compensator_stiffness_n_m <= 0 selects that).  SI units.
# One "/**" section (every node, any namespace, so `-r __ns:=/riser_a` keeps working): each
# node takes the names it declares.  No per-node sections on purpose: rclpy lets a per-node
# section of a file beat a command-line `-p`, and `-p name:=value` must always win.
# No executable loads this file by itself (they run on their coded defaults without one):
# ./riser run and the launch files pass it (--params-file); what you give after it wins.
# Every chain setting here is one dataclass field (riser_monitor/settings.py: unit, range,
# description); tests/test_config_once.py checks this file against those fields, and a name no
# node declares, or a value of the wrong type, is refused at start-up.
/**:
  ros__parameters:
    # riser (all nodes that need it), read-only
    riser.youngs_modulus_pa: 2.1e+11         # E [Pa]
    riser.length_m: 2000.0                   # L [m]
    riser.outer_diameter_m: 0.25             # D_o [m]
    riser.inner_diameter_m: 0.22             # D_i [m]
    riser.mass_per_length_kg_m: 136.7        # M [kg/m]
    riser.submerged_weight_n_m: 735.3        # W_a [N/m]
    riser.pretension_factor: 1.3             # f [-]
    riser.water_density_kg_m3: 1025.0        # rho_f [kg/m^3]
    riser.water_viscosity_pa_s: 1.0e-3       # mu [kg/(m s)]
    riser.a1: 13500.0                        # A1 [-]
    riser.a2: 0.24                           # A2 [-]
    riser.critical_amplitude_m: 10.0         # a_c [m]
    riser.compensator_stiffness_n_m: 0.0     # k [N/m]; 0 -> L W_a / a_c
    riser.yield_stress_pa: 3.8e+8            # sigma_y [Pa]
    riser.steel_density_kg_m3: 7850.0        # rho_s [kg/m^3] (axial dynamics only)
    riser.internal_fluid_density_kg_m3: 1025.0  # rho_i [kg/m^3] (axial dynamics only)
    # extensible (issue 7, docs/extensible.md): axial waves make the tension fluctuation grow
    # toward the sea bed (1.35x at 1.65 rad/s); the monitor predicts the field, so it uses it
    # (shipped maps: floquet_a1_13500_extensible.nc, equilibrium_A1_13500_S400_extensible_*.nc).
    # inextensible = the paper's eq. (2), uniform k h(t); `analysis` defaults to that one.
    riser.tension_model: extensible
    # heave input, screening and estimator (heave_estimator)
    input_type: pointstamped                 # pointstamped | float64
    estimator.window_s: 200.0                # [s] >= 3 periods at 0.1 rad/s (188.5 s)
    estimator.min_frequency_rad_s: 0.05      # [rad/s] lowest frequency searched
    estimator.max_frequency_rad_s: 3.0       # [rad/s]
    estimator.max_abs_heave_m: 50.0          # [m] impossible heave
    estimator.spike_threshold: 6.0           # [-] robust z-score of a spike suspect
    estimator.max_spike_samples: 3           # [-]
    estimator.max_heave_rate_m_s: 15.0       # [m/s] fastest physical heave (issue 17)
    estimator.max_heave_accel_m_s2: 30.0     # [m/s^2]
    estimator.heave_noise_m: 0.25            # [m] noise allowed on top of those bounds
    estimator.hampel_window: 32              # [-] local spike scale (accepted samples)
    estimator.hampel_threshold: 6.0          # [-]
    estimator.max_stamp_jump_s: 5.0          # [s] stamps further ahead are held until confirmed
    estimator.clock_jump_samples: 5          # [-] consistent samples confirm a clock jump
    estimator.restart_gap_s: 20.0            # [s] a longer outage restarts the window
    estimator.stuck_after_s: 20.0            # [s] one value repeated longer: a frozen sensor
    estimator.max_input_rate_hz: 25.0        # [Hz] faster heave is thinned before screening
    estimator.gap_min_s: 1.5                 # [s]
    estimator.min_coverage: 0.3              # [-]
    estimator.full_coverage: 0.9             # [-]
    estimator.min_periods: 2.0               # [-]
    estimator.min_quality: 0.3               # [-]
    # standard-record sea state (heave_estimator; issue 10, docs/sea-state.md)
    sea_state.record_s: 1200.0               # [s] standard record the verdict rests on (20 min)
    sea_state.segment_s: 200.0               # [s] Welch segment (Hann)
    sea_state.overlap: 0.5                   # [-] Welch overlap
    sea_state.min_record_s: 60.0             # [s] shortest record estimated (provisional)
    sea_state.min_frequency_rad_s: 0.05      # [rad/s] band of the spectral moments
    sea_state.max_frequency_rad_s: 3.0       # [rad/s]
    sea_state.confidence: 0.95               # [-] level of the H_s interval
    sea_state.gap_s: 1.5                     # [s] longer spacings are gaps
    sea_state.harmonic_min_share: 0.9        # [-] trend-window R^2 for HARMONIC over the hold
    sea_state.harmonic_hold_s: 30.0          # [s]
    sea_state.harmonic_min_line_share: 0.9   # [-] or the record's strongest line ...
    sea_state.harmonic_line_min_share: 0.5   # [-] ... with at least this trend R^2
    sea_state.local_periods: 6.0             # [-] local (ramp-following) sine fit ...
    sea_state.local_min_share: 0.98          # [-] ... R^2 over the hold: HARMONIC, non-stationary
    sea_state.narrow_max_bandwidth: 0.3      # [-] q at most this: narrow-band
    sea_state.secondary_peak_ratio: 0.3      # [-] a second peak above this: multi-modal
    sea_state.tp_change_fraction: 0.15       # [-] T_p change that replaces the verdict basis
    sea_state.horizon_s: 10800.0             # [s] T of the extreme statistics (3 h)
    sea_state.simulate_extremes: true        # P(trough > a_cr in T) counted by simulation
    sea_state.realizations: 1000             # [-] simulated 3-h records per basis
    sea_state.seed: 0                        # [-]
    estimate_period_s: 1.0                   # [s] data time between estimates
    lowest_frequency_rad_s: 0.1              # [rad/s] the window holds min_periods periods of it
    # monitor
    synthetic: true                          # embedded default: no sensor needed
    record: false
    simulate: true                           # run the nonlinear simulator node
    executor: single                         # single | multi (docs/nodes.md: measured)
    status_period_s: 10.0
    # synthetic_heave
    source: scenario                         # harmonic | harmonic_noise | irregular | scenario
    scenario: build_up                       # stable -> parametric resonance -> local buckling
    scenario_hold_s: 300.0
    scenario_ramp_s: 300.0
    noise_std_m: 0.05
    amplitude_m: 2.0
    frequency_rad_s: 0.6
    rate_hz: 10.0
    # stability: THE heave point, the maps (the simulator's map look-ahead comes from here)
    floquet_map_path: ""                     # "" -> shipped map for this riser
    equilibrium_map_path: ""                 # "" -> shipped map for this riser, if any
    use_equilibrium_map: true
    heave_point: auto                        # auto | harmonic | spectral
    min_harmonic_fraction: 0.5               # [-] auto: harmonic fit from this variance share
    # random sea (issue 11, docs/random-seas.md): response map + on-demand ensembles
    sea_response.use_map: true               # shipped data/maps/seamap_* for this riser
    sea_response.map_path: ""                # "" -> shipped map for this riser, if any
    sea_response.on_demand: true             # outside the map: an ensemble in the background
    sea_response.scheduler: ""               # "" -> local process pool; tcp://HOST:8786 -> Dask
    sea_response.workers: 1                  # [-] processes of the local pool
    sea_response.realizations: 8             # [-] R of an on-demand ensemble
    sea_response.horizon_s: 600.0            # [s] T (probabilities within T)
    sea_response.segments: 200               # [-] S (the shipped maps: 200)
    sea_response.gamma: 3.3                  # [-] JONSWAP peak enhancement
    sea_response.seed: 0                     # [-]
    sea_response.hs_step_m: 0.25             # [m] sea states this close share one ensemble
    sea_response.tp_step_s: 0.5              # [s]
    sea_response.connect_timeout_s: 5.0      # [s] Dask scheduler
    # simulator
    segments: 400
    scheme: verlet4                          # verlet4 (the maps') | verlet (the paper's second order)
    stations: 101
    state_period_s: 0.5                      # [s] data time between RiserState (2 per second)
    initial_amplitude: 1.0e-5                # seed 0.02 m (eq. 20 with a small eta_hat)
    initial_shape: first_mode                # seed shape: first_mode | mode:N | static_buckling
    subtract_mean: true
    max_bridge_s: 30.0                       # [s] longer gaps hold the model still
    resume_ramp_s: 10.0                      # [s] after a hold the drive ramps back to the heave
    drive_cutoff_rad_s: 8.0                  # [rad/s] drive low-passed (4th-order Butterworth): noise is not heave
    lookahead: auto                          # map if the stability results carry one, else forward run
    lookahead_horizon_s: 600.0
    lookahead_period_s: 60.0
    markers: true
    # fatigue (issue 15, monitor/fatigue.py): rainflow + DNV-RP-C203 Miner damage, kept across
    # restarts in an SQLite store; "" = $XDG_STATE_HOME/riser_monitor (~/.local/state/riser_monitor)
    fatigue.store_path: ""
    fatigue.sn_curve: D-cp                   # <class>[-cp|-fc], DNV-RP-C203 Tables 2-1, 2-2, 2-4
    fatigue.scf: 1.0
    fatigue.design_fatigue_factor: 10.0
    fatigue.commit_interval_s: 60.0          # a SIGKILL loses at most this much counting
    fatigue.enabled: true
    fatigue.thickness_m: 0.0                 # [m] 0 = the riser's wall
    fatigue.mean_stress: "none"              # none | dnv_base_material
    fatigue.sample_period_s: 0.1             # [s]
    fatigue.count_period_s: 60.0             # [s]
    fatigue.rate_window_s: 600.0             # [s]
    # alarm (tunable at run time with ros2 param set, but stress_memory_s; docs/nodes.md)
    alarm.warn_utilization: 0.25             # [-] sigma / sigma_y
    alarm.alarm_utilization: 0.5             # [-]
    alarm.critical_utilization: 1.0          # [-] yield
    alarm.warn_amplitude_margin_m: 0.25      # [m]
    alarm.warn_static_margin_m: 0.25         # [m]
    alarm.min_quality: 0.3                   # [-]
    alarm.stale_after_s: 5.0                 # [s]
    alarm.stress_memory_s: 120.0             # [s]
    alarm.rise_updates: 2
    alarm.rise_hold_s: 0.0                   # [s]
    alarm.fall_updates: 5
    alarm.fall_hold_s: 30.0                  # [s]
    alarm.warn_probability: 0.01             # [-] random sea: P(trough > a_cr within T) -> WARN
    alarm.alarm_probability: 0.1             # [-] random sea: ... -> ALARM
    alarm.stale_exit_updates: 3              # [-] judged updates on fresh heave to leave STALE
    alarm.warn_fatigue_rate_per_year: 1.0    # [1/year] fatigue damage rate -> WARN
    diagnostics_period_s: 1.0                # [s] /diagnostics of every managed node; tunable
