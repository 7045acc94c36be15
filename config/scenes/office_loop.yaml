# The office loop: corridors around a block of rooms, offices along the outer walls (30 x 20 m).
# Walls: maps/office_loop.{yaml,pgm}, drawn by `scripts/run make_scene_maps config/scenes/maps`.
map: maps/office_loop.yaml
wall_height: 2.6
seed: 1
textures: {walls: posters, floor: tiles, ceiling: plaster}
start: [2.0, 4.75, 0.0]
debris:
  - {name: storeroom, min: [20.5, 0.5], max: [23.5, 3.2], damage: minor_destruction}
  - {name: north_office, min: [5.5, 17.0], max: [8.5, 19.5], damage: basically_intact}
objects:
  - {name: fire_extinguisher, class: hazard, colour: [220, 20, 20], shape: cylinder, size: [0.25, 0.25, 0.6], pose: [15.5, 4.0, 0.0]}
  - {name: exit_marker, class: marker, colour: [20, 200, 40], shape: box, size: [0.4, 0.1, 0.4], pose: [29.5, 12.0, 1.57]}
  - {name: victim_office, class: victim, colour: [240, 180, 120], shape: box, size: [1.7, 0.5, 0.3], pose: [12.0, 18.0, 0.3]}
