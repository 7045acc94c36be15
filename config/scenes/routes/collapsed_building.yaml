# In through the west entrance, down the main corridor to its east end, into the north dead end
# and back out.
waypoints: [[8.0, 8.5], [16.5, 8.5], [19.0, 9.6], [16.5, 8.5], [10.0, 9.0], [10.0, 12.5], [10.0, 9.0], [2.0, 8.5]]
