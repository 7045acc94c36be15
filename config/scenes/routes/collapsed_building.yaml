# In through the west entrance, down the main corridor past the fallen slab to its east end, into
# the north dead end and back out.
waypoints: [[8.0, 9.1], [16.5, 9.1], [18.0, 9.3], [16.5, 9.1], [10.0, 9.1], [10.0, 12.5], [10.0, 9.1], [2.0, 8.5]]
