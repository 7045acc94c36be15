# Round the corridor loop once, then along the first corridor again (a loop to close).
waypoints: [[13.5, 4.75], [28.0, 4.75], [28.0, 15.2], [4.2, 15.2], [4.2, 4.75], [13.5, 4.75]]
