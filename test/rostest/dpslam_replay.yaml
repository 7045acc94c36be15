# dpslam parameters of dpslam_replay.test: far fewer particles and beams than config/dpslam.yaml
# (which takes 0.8 s a scan on the demo bag on this shared 2-core machine), so the filter keeps up
# with the replay and the test stays short.
diagnostic_period: 0.2
dpslam:
  particles: 5
  weight_beam_stride: 16
  matcher:
    beam_stride: 8
    max_iterations: 30
# Short segments, so that the 12 s replay yields several sub-maps to check.
submap:
  max_distance: 1.0
