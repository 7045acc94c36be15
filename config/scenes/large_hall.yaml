# A warehouse hall (60 x 40 m) with pillars, shelving rows and an office corner, for scale tests.
# Walls: maps/large_hall.{yaml,pgm}.
map: maps/large_hall.yaml
wall_height: 6.0
seed: 5
textures: {walls: bricks, floor: tiles, ceiling: plaster}
start: [5.0, 5.0, 0.0]
debris:
  - {name: loading_bay, min: [40.0, 2.0], max: [56.0, 8.0], damage: moderately_destroyed}
objects:
  - {name: victim_shelves, class: victim, colour: [220, 170, 130], shape: box, size: [1.7, 0.5, 0.3], pose: [25.0, 16.0, 0.0]}
  - {name: drum, class: hazard, colour: [30, 60, 220], shape: cylinder, size: [0.6, 0.6, 0.9], pose: [48.0, 20.0, 0.0]}
