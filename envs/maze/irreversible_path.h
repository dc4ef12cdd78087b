// Irreversible Path layouts (after DeepMind Lab's skymaze_irreversible_path_hard): a square grid
// of platforms over a void where every step goes down, so a wrong turn cannot be undone. One
// path leads from the start to the goal; the others branch off it and end in dead ends.
#pragma once
#include "cec/core/rng.h"
#include "envs/maze/text_grid.h"

namespace cec::envs::maze {

// DeepMind Lab's formulas for built-in difficulty d in [0, 1].
struct IrreversiblePathParams {
  int size = 0;         // 4 + floor(6d + 0.5): platforms per side
  int paths = 0;        // 1 + floor(7d + 0.5): the goal path plus paths - 1 dead-end branches
  int max_extra_steps;  // floor(size * (0.3 + d)): how much longer than Manhattan the goal path may be
  static IrreversiblePathParams from_difficulty(double d);
};

struct IrreversiblePath {
  // Entities: '*' void (an invisible wall keeps the agent from falling), ' ' platform, 'P' the
  // start, 'G' the goal. Variations: platform height as a base-62 digit (height_digit).
  TextGrid grid;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;
  int goal_path_length = 0;  // steps from start to goal
  int paths_placed = 0;      // paths actually laid out (dead-end branches may not all fit)
};

// Start in the first third of the rows, goal in the last third; platforms form a tree rooted at
// the start (no two path cells touch except consecutive ones) and height = max depth - depth, so
// every move along the tree away from the start goes down by exactly one level.
IrreversiblePath generate_irreversible_path(double difficulty, core::Rng& rng);

char height_digit(int h);
int digit_height(char c);  // -1 for a non-digit

}  // namespace cec::envs::maze
