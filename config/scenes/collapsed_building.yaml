# A collapsed building (24 x 18 m): broken and leaning walls, dead-end corridors, rubble in every
# damage level, victims and hazards to find. Walls: maps/collapsed_building.{yaml,pgm}.
map: maps/collapsed_building.yaml
wall_height: 2.4
seed: 3
textures: {walls: plaster, floor: rubble, ceiling: plaster}
start: [1.5, 8.5, 0.0]
debris:
  - {name: south_hall, min: [1.0, 0.8], max: [13.0, 6.2], damage: heavily_damaged}
  - {name: north_west_room, min: [0.8, 14.0], max: [8.2, 17.4], damage: completely_collapsed}
  - {name: north_room, min: [11.8, 10.6], max: [19.4, 12.0], damage: minor_destruction}
  - {name: south_east_room, min: [14.6, 0.8], max: [17.4, 6.2], damage: moderately_destroyed}
  - {name: east_wing, min: [18.6, 0.8], max: [23.2, 6.4], damage: basically_intact}
objects:
  - {name: victim_corridor_end, class: victim, colour: [230, 170, 120], shape: box, size: [1.6, 0.5, 0.3], pose: [19.0, 8.5, 1.2]}
  - {name: victim_north, class: victim, colour: [200, 60, 60], shape: cylinder, size: [0.5, 0.5, 0.4], pose: [10.0, 13.5, 0.0]}
  - {name: gas_cylinder, class: hazard, colour: [240, 220, 20], shape: cylinder, size: [0.3, 0.3, 1.0], pose: [16.0, 7.6, 0.0]}
  - {name: hazard_sign, class: marker, colour: [255, 120, 0], shape: box, size: [0.5, 0.05, 0.5], pose: [6.0, 7.3, 0.0]}
