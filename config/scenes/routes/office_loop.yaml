# Round the corridor loop once, then along the first corridor again (a loop to close).
waypoints: [[13.5, 4.75], [27.0, 4.75], [27.5, 15.2], [3.0, 15.2], [2.5, 5.0], [13.5, 4.75]]
