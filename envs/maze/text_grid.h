// The one representation of a maze layout (labmaze's habit): a text grid with an entity layer
// (walls, floor, doors, spawn/goal candidates) and a variation layer (region letters or platform
// heights). Generators write it, the world, renderers and oracle read it, tests print it.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace cec::envs::maze {

// Entity layer characters.
inline constexpr char kWall = '*';
inline constexpr char kFloor = ' ';
inline constexpr char kSpawn = 'P';       // spawn candidate (a floor cell inside a room)
inline constexpr char kGoal = 'G';        // goal candidate (a floor cell inside a room)
inline constexpr char kDoor = 'D';        // open door between a room and a corridor/room
inline constexpr char kClosedDoor = 'X';  // closed door: solid like a wall
// Variation layer: '.' none; 'A'..'Z','a'..'z' region of a floor cell (rooms, corridor segments);
// '0'..'9' platform height (irreversible path).
inline constexpr char kNoVariation = '.';
// The four grid neighbours (dx, dy): +x, -x, +y, -y.
inline constexpr std::array<std::array<int, 2>, 4> kDirs{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};

struct TextGrid {
  int width = 0, height = 0;
  std::string entities;    // height rows of width chars, row-major (y down)
  std::string variations;  // same size

  TextGrid() = default;
  TextGrid(int w, int h, char entity = kWall, char variation = kNoVariation)
      : width(w), height(h), entities(static_cast<size_t>(w) * h, entity),
        variations(static_cast<size_t>(w) * h, variation) {}

  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  char& at(int x, int y) { return entities[static_cast<size_t>(y) * width + x]; }
  char at(int x, int y) const { return inside(x, y) ? entities[static_cast<size_t>(y) * width + x] : kWall; }
  char& var(int x, int y) { return variations[static_cast<size_t>(y) * width + x]; }
  char var(int x, int y) const {
    return inside(x, y) ? variations[static_cast<size_t>(y) * width + x] : kNoVariation;
  }
  // Walkable ignoring heights: floor, candidates and open doors.
  bool open(int x, int y) const {
    const char c = at(x, y);
    return c == kFloor || c == kSpawn || c == kGoal || c == kDoor;
  }
  int count(char entity) const;

  // "entities" rows, then a blank line, then "variations" rows (each row '\n'-terminated).
  std::string str() const;
  std::string entity_str() const;
  // Parses rows separated by '\n' (all of the same length) into the entity layer; the variation
  // layer is '.' everywhere, or parsed from `variations` when given.
  static TextGrid parse(const std::string& entities, const std::string& variations = "");
};

}  // namespace cec::envs::maze
