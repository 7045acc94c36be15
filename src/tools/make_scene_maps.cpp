// make_scene_maps: draws the wall maps of the shipped simulator scenes (config/scenes/maps/) and
// writes them in map_server format. The maps are the project's own: rooms, corridors and rubble
// laid out here in metres.
//   make_scene_maps OUT_DIR        writes OUT_DIR/{office_loop,collapsed_building,large_hall}.{pgm,yaml}
#include "sar_slam/core/grid/map_io.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

namespace {

using sar_slam::core::MapData;

// A map of width_m x height_m metres, all free, origin at (0, 0).
MapData Blank(double width_m, double height_m, double resolution) {
  MapData map;
  map.resolution = resolution;
  map.width = static_cast<int>(std::lround(width_m / resolution));
  map.height = static_cast<int>(std::lround(height_m / resolution));
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, sar_slam::core::kMapFree);
  return map;
}

// Occupies every cell whose centre lies in [x0, x1] x [y0, y1] (metres).
void Fill(MapData& map, double x0, double y0, double x1, double y1) {
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const double x = (c + 0.5) * map.resolution, y = (r + 0.5) * map.resolution;
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) map.at(c, r) = sar_slam::core::kMapOccupied;
    }
  }
}

// A wall `thickness` thick along the straight line from (x0, y0) to (x1, y1): cells whose centre is
// within thickness / 2 of the segment.
void Wall(MapData& map, double x0, double y0, double x1, double y1, double thickness = 0.15) {
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const double x = (c + 0.5) * map.resolution, y = (r + 0.5) * map.resolution;
      double t = len2 > 0.0 ? ((x - x0) * dx + (y - y0) * dy) / len2 : 0.0;
      t = std::max(0.0, std::min(1.0, t));
      if (std::hypot(x - (x0 + t * dx), y - (y0 + t * dy)) <= thickness / 2.0) {
        map.at(c, r) = sar_slam::core::kMapOccupied;
      }
    }
  }
}

void Border(MapData& map, double w, double h) {
  Fill(map, 0.0, 0.0, w, 0.2);
  Fill(map, 0.0, h - 0.2, w, h);
  Fill(map, 0.0, 0.0, 0.2, h);
  Fill(map, w - 0.2, 0.0, w, h);
}

// 30 x 20 m: a corridor loop (2.5 m wide) around a block of four rooms, offices along the outside.
MapData OfficeLoop() {
  MapData m = Blank(30.0, 20.0, 0.05);
  Border(m, 30.0, 20.0);
  // The central block 6..24 x 6..14 with doors onto the corridor.
  Wall(m, 6.0, 6.0, 13.0, 6.0);
  Wall(m, 14.2, 6.0, 24.0, 6.0);
  Wall(m, 24.0, 6.0, 24.0, 9.0);
  Wall(m, 24.0, 10.2, 24.0, 14.0);
  Wall(m, 24.0, 14.0, 18.0, 14.0);
  Wall(m, 16.8, 14.0, 6.0, 14.0);
  Wall(m, 6.0, 14.0, 6.0, 6.0);
  Wall(m, 15.0, 6.0, 15.0, 14.0);  // between the two halves of the block
  Wall(m, 6.0, 10.0, 10.0, 10.0);
  Wall(m, 11.2, 10.0, 15.0, 10.0);
  // Offices along the south and north outer walls, 3.5 m deep, doors onto the corridor.
  for (double x = 4.0; x < 29.0; x += 5.0) {
    Wall(m, x, 0.0, x, 3.5);
    Wall(m, x, 16.5, x, 20.0);
  }
  for (double x = 0.0; x < 29.0; x += 5.0) {
    Wall(m, x + 0.2, 3.5, x + 2.8, 3.5);
    Wall(m, x + 4.0, 3.5, x + 5.0, 3.5);
    Wall(m, x + 0.2, 16.5, x + 2.0, 16.5);
    Wall(m, x + 3.2, 16.5, x + 5.0, 16.5);
  }
  // Furniture in the corridor: a cabinet and a copier.
  Fill(m, 26.5, 7.0, 27.2, 8.2);
  Fill(m, 2.2, 11.0, 3.0, 11.6);
  return m;
}

// 24 x 18 m: a damaged building with broken, leaning walls, dead-end corridors and collapsed rooms.
MapData CollapsedBuilding() {
  MapData m = Blank(24.0, 18.0, 0.05);
  Border(m, 24.0, 18.0);
  // A main corridor from the entrance (west) east, with dead ends branching north and south.
  Wall(m, 0.0, 7.0, 9.0, 7.0);
  Wall(m, 10.5, 7.0, 18.0, 7.0);
  Wall(m, 0.0, 10.0, 5.0, 10.0);
  Wall(m, 6.5, 10.0, 9.0, 10.0);
  Wall(m, 11.0, 10.0, 20.0, 10.0);
  Wall(m, 18.0, 7.0, 18.0, 2.5);   // dead end to the south-east
  Wall(m, 14.0, 0.0, 14.0, 5.0);
  Wall(m, 20.0, 10.0, 20.0, 15.0);
  Wall(m, 9.0, 10.0, 9.0, 14.5);   // dead-end corridor north
  Wall(m, 11.0, 10.0, 11.0, 16.0);
  // Broken and leaning walls: oblique pieces where the structure gave way.
  Wall(m, 3.0, 12.5, 6.5, 15.5, 0.2);
  Wall(m, 13.0, 12.0, 17.0, 13.8, 0.2);
  Wall(m, 4.0, 4.5, 7.5, 2.0, 0.2);
  Wall(m, 20.5, 5.0, 22.5, 8.5, 0.2);
  Wall(m, 15.5, 16.0, 18.5, 14.8, 0.2);
  // Collapsed slabs: solid blocks of rubble the laser cannot see past.
  Fill(m, 21.0, 14.0, 23.8, 17.8);
  Fill(m, 7.0, 0.2, 9.0, 1.6);
  Fill(m, 12.0, 7.5, 13.2, 8.3);
  return m;
}

// 60 x 40 m: a warehouse hall with pillars, shelving rows and a partitioned office corner.
MapData LargeHall() {
  MapData m = Blank(60.0, 40.0, 0.1);
  Border(m, 60.0, 40.0);
  for (double x = 10.0; x < 60.0; x += 10.0) {
    for (double y = 10.0; y < 40.0; y += 10.0) Fill(m, x - 0.3, y - 0.3, x + 0.3, y + 0.3);
  }
  for (double y = 14.0; y <= 26.0; y += 4.0) Fill(m, 14.0, y, 36.0, y + 1.0);  // shelving rows
  Wall(m, 44.0, 28.0, 60.0, 28.0, 0.2);
  Wall(m, 44.0, 28.0, 44.0, 33.0, 0.2);
  Wall(m, 44.0, 35.0, 44.0, 40.0, 0.2);
  Wall(m, 52.0, 28.0, 52.0, 40.0, 0.2);
  Wall(m, 5.0, 30.0, 12.0, 36.0, 0.3);  // a fallen beam
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const char kUsage[] = "usage: make_scene_maps OUT_DIR\n";
  if (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::cout << kUsage;
    return 0;
  }
  if (argc != 2 || argv[1][0] == '-') {  // an option is not a folder's name
    std::cerr << kUsage;
    return 2;
  }
  const std::string dir = argv[1];
  const std::pair<const char*, MapData> maps[] = {
      {"office_loop", OfficeLoop()}, {"collapsed_building", CollapsedBuilding()}, {"large_hall", LargeHall()}};
  try {
    for (const auto& [name, map] : maps) {
      sar_slam::core::SaveMap(map, dir + "/" + name);
      std::printf("make_scene_maps: %s %d x %d cells of %.2f m\n", name, map.width, map.height, map.resolution);
    }
  } catch (const sar_slam::core::MapIoError& e) {
    std::cerr << "make_scene_maps: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
