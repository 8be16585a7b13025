# Estimate of the platform heave over a sliding window, from riser_monitor's heave_estimator.
# Heave is the platform's vertical motion, positive UP (REP 103), in metres.
# Unknown values are NaN (for example the irregular-sea figures of a pure harmonic record).

std_msgs/Header header        # stamp = time of the newest sample used

# Harmonic fit h(t) ~ a sin(Omega t + phase) + mean
float64 amplitude_m           # a [m], amplitude of the dominant harmonic
float64 frequency_rad_s       # Omega [rad/s], frequency of the dominant harmonic
float64 period_s              # 2 pi / Omega [s]
float64 mean_m                # mean heave over the window [m]

# Spectral (irregular-sea) figures
float64 significant_amplitude_m   # 2 * std(h) = H_s / 2 [m]
float64 peak_frequency_rad_s      # frequency of the spectral peak [rad/s]

# Window and data quality
float64 window_s              # length of the estimation window [s]
uint32 sample_count           # good samples used
uint32 rejected_count         # samples rejected in this window (NaN/inf, spikes, duplicate or out-of-order stamps)
uint32 rejected_total         # samples rejected since start
float64 sample_rate_hz        # median sample rate in the window [Hz]
float64 gap_s                 # longest gap between accepted samples in the window [s]
float64 quality               # 0..1, 1 = clean harmonic record filling the window
bool valid                    # true when the estimate may be used (enough data, quality above threshold)

# Screening of the samples (riser_monitor/monitor/screening.py; docs/faults.md)
float64 age_s                 # data time from the newest accepted sample to this estimate [s]; > 0: samples stopped
uint32 epoch                  # screening discontinuities so far (level steps, clock jumps): the window restarted
string reason                 # why not valid, stamp faults, the latest discontinuity ("" when valid and clean)
string[] rejected_reasons     # screening reasons (nonfinite, rate, spike, duplicate, ...), parallel to rejected_counts
uint32[] rejected_counts      # samples rejected since start for each of rejected_reasons
