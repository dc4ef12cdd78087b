// Random maze layouts in DeepMind Lab's manner (labmaze's RandomMaze): rooms on the odd lattice,
// backtracking corridors between them, one door per joined pair of regions, dead ends and U-bends
// removed; rooms get spawn and goal candidate cells. The maze side grows with the room count.
#pragma once
#include <vector>

#include "cec/core/rng.h"
#include "envs/maze/text_grid.h"

namespace cec::envs::maze {

struct MazeGenOptions {
  int rooms = 5;
  int room_size = 3;  // odd; DeepMind Lab's explore_goal_locations_large uses 3x3 rooms
  // Probability of keeping a connector that joins two already-joined regions (0: a tree of
  // regions, as in Goal Maze; > 0 gives the loops the obstructed variant needs).
  double extra_connection_probability = 0.0;
  int side = 0;  // odd side of the square grid; 0 = maze_side_for_rooms(rooms)
};

struct Room {
  int x = 0, y = 0, w = 0, h = 0;  // top-left cell and size
  char region = kNoVariation;
  bool contains(int cx, int cy) const { return cx >= x && cy >= y && cx < x + w && cy < y + h; }
};

struct GeneratedMaze {
  TextGrid grid;
  std::vector<Room> rooms;
};

// Side of the square grid that fits `rooms` rooms of size `room_size` with room to spare
// (15 for 5 rooms, 27 for 20).
int maze_side_for_rooms(int rooms, int room_size = 3);

// Walls '*', floor ' ', doors 'D' (open cells next to a room that join it to another region),
// one 'G' and one 'P' candidate per room; variation layer: a letter per region (rooms 'A'...,
// then corridor segments of at most 10 cells). Every open cell is reachable from every other one.
GeneratedMaze generate_maze(const MazeGenOptions& options, core::Rng& rng);

// Region letter of index i (rooms first, then corridor segments); wraps after 52.
char region_letter(int i);
// Index of a region letter, or -1 for '.'.
int region_index(char c);

}  // namespace cec::envs::maze
