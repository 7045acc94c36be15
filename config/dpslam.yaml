# dpslam node: private parameters (loaded into ~ by launch/dpslam.launch; core/dpslam/dpslam_node_options.h).
#   roslaunch sar_slam dpslam.launch config:=/abs/path/this.yaml
# Every key is checked at start-up: a misspelt name or a value out of range stops the node with a
# message naming the key. The values below are the defaults; a key left out keeps its default.

# Frames (REP-105), as slam_gmapping names them.
map_frame: map
odom_frame: odom
base_frame: base_link
# Seed of the particle filter's random engine (~reset starts again from it).
seed: 0
# Scan-time seconds between /map updates.
map_update_interval: 5.0
# map -> odom is re-broadcast every transform_publish_period s (at most 0.05: 20 Hz), stamped
# transform_tolerance s ahead of the clock.
transform_publish_period: 0.05
transform_tolerance: 0.1
publish_map_to_odom: true
# The best particle's trajectory (nav_msgs/Path, latched) on /trajectory with each /map update;
# false when a level above dpslam publishes /trajectory.
publish_trajectory: true
# Scans waiting for their odometry in tf; when the queue is full the oldest is dropped and counted.
scan_queue_size: 100
# Seconds between /diagnostics reports.
diagnostic_period: 1.0

# The DP-SLAM particle filter: the keys of offline_mapper.yaml's dpslam: section
# (`scripts/run offline_mapper --describe dpslam` lists them with their ranges).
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
  # (core/dpslam/odometry_scale_estimate.h), off by default (it broke the malaga loop, real raw
  # odometry); the keys and figures of offline_mapper.yaml's dpslam.odometry_scale section. The
  # diagnostics report the scale in use ("odometry scale").
  odometry_scale:
    enabled: false
    half_life: 20.0
    prior_weight: 50.0
    min_scale: 0.8
    max_scale: 1.25

# Sub-maps on /dpslam/submap (sar_slam/Submap, for the IEKF level): the best particle's segment is
# frozen when the odometry has travelled max_distance m, turned max_rotation rad or the segment
# holds max_scans scans; the keys of offline_mapper.yaml's submap: section.
submap:
  max_distance: 5.0
  max_rotation: 1.5707963267948966
  max_scans: 100
  # The local grid of each sub-map, in its start frame.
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
