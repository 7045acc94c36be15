# Round the shelving block and back to the start.
waypoints: [[38.0, 5.0], [39.0, 32.0], [12.0, 32.0], [7.0, 12.0], [5.0, 5.0]]
