# offline_mapper --config: options of the mapping pipelines.
#   scripts/run offline_mapper --bag BAG --pipeline odometry --out DIR --config config/offline_mapper.yaml
# Every key is checked at start-up: a value out of range, of the wrong type or a misspelt name is
# an error naming the key. The values below are the defaults (core/grid/grid_options.h); a key left
# out keeps its default.

# The log-odds occupancy grid (every pipeline that builds a grid).
grid:
  # Cell size in metres.
  resolution: 0.05
  # false: the bounds grow as the robot explores. true: the grid is fixed to width_m x height_m
  # with the lower-left corner of cell (0, 0) at (origin_x, origin_y); updates outside are dropped.
  fixed_size: false
  width_m: 100.0
  height_m: 100.0
  origin_x: -50.0
  origin_y: -50.0
  # Log-odds added to the end cell of a hit (p = 0.7) and to every cell a beam passes through
  # (p = 0.4); hit > 0 > miss.
  log_odds_hit: 0.85
  log_odds_miss: -0.4
  # Clamps of a cell's log-odds (p = 0.0067 and 0.9933), so a cell can change when the world does.
  log_odds_min: -5.0
  log_odds_max: 5.0
  # Free space along a no-return beam (+inf, REP-117) is cleared only up to this distance in
  # metres, 0 = not at all: a no-return reading only says nothing was within range.
  no_return_clear_distance: 4.0
  # Hits farther than this (metres) are treated as no-return beams; 0 = each scan's range_max.
  max_usable_range: 0.0
  # map_server thresholds on a cell's occupancy probability: occupied above, free below.
  occupied_threshold: 0.65
  free_threshold: 0.196

# The DP-SLAM particle filter (--pipeline dpslam; core/dpslam/dpslam_filter.h). `offline_mapper
# --describe dpslam` lists every option with its range.
dpslam:
  particles: 30
  resolution: 0.05
  # Resample when the effective sample size falls below this fraction of the particles.
  resample_fraction: 0.5
  # Longer beams only clear free space up to this distance (m); 0 = each scan's range_max.
  max_usable_range: 15.0
  # No-return beams (+inf) clear free space up to this distance (m); 0 = not at all. A URG indoors
  # can report half its beams as no-returns (glass, dark or glancing walls): there 0 keeps the walls
  # (tinySLAM's logs: map agreement 0.74 -> 0.96, 0.6x the CPU; BENCHMARKS.md).
  no_return_clear_distance: 4.0
  # Every n-th beam enters the particle weight (the penetration likelihood traces the whole beam).
  weight_beam_stride: 4
  # A scan's log-likelihood is divided by this: its beams are not independent (GMapping's ogain).
  weight_gain: 3.0
  # Threads for the particles' proposals, weights and map insertions; 0 = one per core. The result
  # is the same for any value.
  threads: 0
  # Odometry motion model (Probabilistic Robotics 5.4) of the sample scan matching starts from.
  motion:
    rot_per_rot: 0.05
    rot_per_trans: 0.01
    trans_per_trans: 0.05
    trans_per_rot: 0.01
  # DP-SLAM 2.0 laser penetration model.
  observation:
    range_sigma: 0.05
    prior_distance: 0.5
    prior_stops: 0.5
    unexplained_fraction: 0.05
    window_sigmas: 3.0
  # Hill-climbing scan matcher of the improved proposal.
  matcher:
    enabled: true
    linear_step: 0.02
    angular_step: 0.01
    refinements: 3
    max_iterations: 30
    endpoint_sigma: 0.05
    # Every n-th beam in the climb and its covariance; 1 (every beam) was more accurate than 2 on
    # both Radish logs over seeds 0-19, at 1.1-1.3x the CPU (BENCHMARKS.md).
    beam_stride: 1
    # Climb the posterior: the endpoints' log field plus the motion model's log prior around the
    # particle's prediction (false: the endpoint score alone, which slides along corridors).
    motion_prior: true
    log_field_floor: -3.0
    # false: the particle is the top of its climb. true: it is drawn from the Gaussian around the
    # top, the scan's curvature counted proposal_sharpness times in its covariance. The draw did
    # worse on the scored and the real-odometry logs but intel's ATE (seeds 0-19: aces 0.157
    # against 0.118 m; loop5 closed 24 of 40 seeds against 36) and made the demo's trajectories
    # 0.6-1.1 % short; it did better on the Radish logs with their heading drift taken out and
    # on aces and loop5 with the laser turned half a degree (BENCHMARKS.md, "the draw").
    sample_posterior: false
    proposal_sharpness: 20.0
    # Start the climb from the prediction instead of a motion sample (GMapping's choice): copies
    # of one particle then climb once, a median 0.94x the CPU. With beam_stride 2 the errors over
    # seeds 0-9 were the same within their spread, and with particles 24 as well aces and intel
    # ran in 10.3 s and 19.2 s (medians), at about 12 % more 10 m error on intel. With every beam
    # it loses aces's gain (ATE median 0.13 -> 0.18 m; BENCHMARKS.md).
    climb_from_prediction: false
    # The climb's field reaches two cells from a wall. Where its top leaves fewer than wide_gate of
    # the endpoints within that reach, a climb on a wide field (sigma wide_sigma over wide_reach
    # cells each way) runs too, then the usual climb from its top; the higher posterior wins. It
    # pulls back a particle that returns to a mapped place 0.2-0.35 m off (0 = never).
    wide_gate: 0.5
    wide_sigma: 0.12
    wide_reach: 4
    wide_linear_step: 0.05
    wide_angular_step: 0.02
    wide_refinements: 1
    # Standard deviations added to every step's motion prior (m, rad): odometry noise that does
    # not shrink with the step, as loop5's real odometry at 5 Hz has. With prior_floor_adaptive
    # they are the ceiling: the floor is estimated from the local matcher's corrections of the
    # odometry over the last prior_floor_window steps, within [prior_floor_min_*, prior_floor_*].
    # On the Radish logs it stays at the ceiling; on the demo bag's clean simulated odometry it
    # falls to 1 mm and the ATE from 0.235 to 0.082 m (BENCHMARKS.md, "the floor from the data").
    prior_floor_linear: 0.01
    prior_floor_angular: 0.0031622776601683794
    prior_floor_adaptive: true
    prior_floor_window: 200
    prior_floor_min_linear: 0.001
    prior_floor_min_angular: 0.000316
  # Correlative matching of each scan to the last scans (Olson 2009) before the particles sample:
  # corrects the odometry increment they start from (core/dpslam/local_scan_matcher.h).
  local_matcher:
    enabled: true
    window_scans: 30
    # The field's cell and its Gaussians' sigma (m), and the exhaustive search's grid steps (m,
    # rad). 0.025 / 0.0625 / 0.025 / 0.005 instead of 0.05 / 0.05 / 0.05 / 0.01: intel's ATE median
    # 0.058 -> 0.050 m, the demo bag's 0.050 -> 0.030, aces's 0.118 -> 0.161, loop5 closed on 34
    # of 40 seeds (36 before); 1.3-1.4x the CPU (BENCHMARKS.md, "the local matcher's field").
    resolution: 0.025
    sigma: 0.0625
    max_range: 15.0
    beam_stride: 2
    search_linear: 0.2
    search_angular: 0.12
    linear_step: 0.025
    angular_step: 0.005
    # The odometry error prior per step the search weighs poses with (m, rad): the scan alone says
    # little about a step's length along a corridor. 0.3 / 0.3 did better on real odometry (loop5,
    # malaga) and on aces without its simulated drift (BENCHMARKS.md).
    prior_linear_sigma: 0.15
    prior_angular_sigma: 0.1
    min_score: 0.3
    min_points: 20
  # The odometry's distance scale estimated online from the local matcher's scan tops
  # (core/dpslam/odometry_scale_estimate.h); with enabled: true the odometry's steps are scaled by
  # it before the local matcher predicts from them. Off: with the Radish logs' odometry made 5 %
  # long it took the ATE medians from 0.082 to 0.050 m (intel) and 0.333 to 0.141 m (aces), but it
  # broke the malaga loop, real raw odometry, on every seed tried (BENCHMARKS.md, "the odometry's
  # scale estimated online"). Turn it on for wheels or tracks known to be off by percents.
  # half_life: m of odometry after which a step counts half, 0 = never (then malaga closes, but
  # loop5 misses grossly on 6 of 40 seeds); prior_weight: the weight of scale 1 (in the units of a
  # step's weight, the scan's information along the step times its length squared); the estimate
  # is held within [min_scale, max_scale].
  odometry_scale:
    enabled: false
    half_life: 20.0
    prior_weight: 50.0
    min_scale: 0.8
    max_scale: 1.25

# Sub-maps of the dpslam pipeline (core/dpslam/submap.h): the best particle's trajectory is cut
# into segments, written to submaps.json and submaps/NNN.pgm+yaml. A segment ends when the
# odometry has travelled max_distance (m), turned max_rotation (rad, summed |heading changes|;
# pi/2: one corridor corner per sub-map) or the segment holds max_scans scans (boundaries included).
submap:
  max_distance: 5.0
  max_rotation: 1.5707963267948966
  max_scans: 100
  # The local grid of each sub-map, in its start frame; as `grid:` above except max_usable_range
  # (15 m, the dpslam value, so a long-range laser does not make each sub-map 160 m wide).
  grid:
    resolution: 0.05
    fixed_size: false
    width_m: 100.0
    height_m: 100.0
    origin_x: -50.0
    origin_y: -50.0
    log_odds_hit: 0.85
    log_odds_miss: -0.4
    log_odds_min: -5.0
    log_odds_max: 5.0
    no_return_clear_distance: 4.0
    max_usable_range: 15.0
    occupied_threshold: 0.65
    free_threshold: 0.196
# Hierarchical DP-SLAM (Eliazar & Parr, NIPS 2005; core/dpslam/hierarchical_dpslam.h): with
# enabled: true, --pipeline dpslam runs a fresh low-level DP-SLAM (the dpslam section above, with
# low_particles particles) over each trajectory segment, and high-level particles that each
# sample a drift of the segment, climb it to the top of the segment's posterior in their own maps
# (match_drift) and are weighted against them. Always validated, even when off.
hierarchical:
  enabled: false
  # A segment ends after segment_scans scans or segment_distance metres of odometry (0 = scans
  # only), whichever comes first.
  segment_scans: 25
  segment_distance: 5.0
  # Particles of each segment's low-level filter (0 = dpslam/particles) and of the high level.
  low_particles: 10
  high_particles: 20
  # Resample the high level when its effective sample size falls below this fraction.
  resample_fraction: 0.5
  # Every n-th beam of each segment scan enters the high-level weight, whose log is divided by
  # weight_gain (as the dpslam section's: neighbouring beams are not independent).
  weight_beam_stride: 8
  weight_gain: 3.0
  # Climb each particle's drift sample to the top of the segment's posterior in its own map (the
  # endpoint field of every match_beam_stride-th beam of the segment's scans, plus the drift
  # prior; the dpslam section's matcher steps, sigma and floor). false: the blind sample, as in
  # the paper; with the defaults of before (weight_gain 1, twice the drift) that left intel's ATE
  # at 0.85-1.55 m with 20 particles (BENCHMARKS.md, "the drift climb").
  match_drift: true
  match_beam_stride: 2
  # Each segment's low-level filter goes on with the last one's estimates of the motion prior's
  # floor and the odometry's scale (the dpslam section's prior_floor_adaptive and odometry_scale).
  # false: each starts afresh, its floor at the ceiling for its first 20 scans, most of a segment.
  carry_estimates: true
  # Standard deviation of a segment's end-point drift (x, y each; heading), proportional to the
  # segment's path length L (m) and rotation R (rad): trans_per_metre L + trans_per_rad R (m),
  # rot_per_metre L + rot_per_rad R (rad). Spread linearly along the segment. Half of what the
  # blind sample needed: the climb corrects the rest.
  drift:
    trans_per_metre: 0.01
    trans_per_rad: 0.005
    rot_per_metre: 0.0025
    rot_per_rad: 0.005
