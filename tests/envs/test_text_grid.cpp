// The text grid (envs/maze/text_grid.h): cell addressing against the source rows, what is open,
// what lies outside, counting, printing and the parse errors. The plain print/parse round trip of
// a generated maze is in test_maze_generator.cpp.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "cec/core/error.h"
#include "envs/maze/text_grid.h"

using namespace cec::envs::maze;

namespace {

// Entity and variation rows of a 6x4 grid with every entity character in it.
const std::vector<std::string> kRows{"******", "*P DG*", "*X  D*", "******"};
const std::vector<std::string> kVars{"......", ".AABB.", ".A0z9.", "......"};

std::string joined(const std::vector<std::string>& rows) {
  std::string s;
  for (const auto& r : rows) s += r + "\n";
  return s;
}

}  // namespace

TEST_CASE("text grid: cells address the source rows (x right, y down), both layers", "[text_grid]") {
  const TextGrid g = TextGrid::parse(joined(kRows), joined(kVars));
  REQUIRE(g.width == 6);
  REQUIRE(g.height == 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) {
      INFO("cell " << x << "," << y);
      CHECK(g.at(x, y) == kRows[y][x]);
      CHECK(g.var(x, y) == kVars[y][x]);
      CHECK(g.entities[static_cast<size_t>(y) * 6 + x] == kRows[y][x]);  // row-major storage
    }
  // Writes through the mutable accessors land in the row-major layers.
  TextGrid m = g;
  m.at(2, 1) = kWall;
  m.var(3, 2) = 'q';
  CHECK(m.entities[1 * 6 + 2] == '*');
  CHECK(m.variations[2 * 6 + 3] == 'q');
}

TEST_CASE("text grid: open cells are floor, candidates and open doors, outside is wall", "[text_grid]") {
  const TextGrid g = TextGrid::parse(joined(kRows), joined(kVars));
  // Hand-listed: which entity characters the agent may walk on.
  auto walkable = [](char c) { return c == ' ' || c == 'P' || c == 'G' || c == 'D'; };
  int open_cells = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) {
      CHECK(g.open(x, y) == walkable(kRows[y][x]));
      open_cells += g.open(x, y);
    }
  CHECK(open_cells == 7);  // P, ' ', D, G on row 1; ' ', ' ', D on row 2
  CHECK_FALSE(g.open(1, 2));  // closed door 'X' is solid
  for (auto [x, y] : {std::pair{-1, 0}, {0, -1}, {6, 1}, {1, 4}, {-5, -5}, {100, 2}}) {
    INFO("outside " << x << "," << y);
    CHECK_FALSE(g.inside(x, y));
    CHECK(g.at(x, y) == kWall);
    CHECK(g.var(x, y) == kNoVariation);
    CHECK_FALSE(g.open(x, y));
  }
  CHECK(g.inside(0, 0));
  CHECK(g.inside(5, 3));
}

TEST_CASE("text grid: count, constructor fill and the default variation layer", "[text_grid]") {
  const TextGrid g = TextGrid::parse(joined(kRows));
  CHECK(g.count('*') == 6 + 2 + 2 + 6);
  CHECK(g.count('D') == 2);
  CHECK(g.count(' ') == 3);
  CHECK(g.count('P') == 1);
  CHECK(g.count('G') == 1);
  CHECK(g.count('X') == 1);
  CHECK(g.count('Q') == 0);
  CHECK(g.variations == std::string(24, '.'));

  const TextGrid filled(3, 2, kFloor, 'A');
  CHECK(filled.entities == "      ");
  CHECK(filled.variations == "AAAAAA");
  const TextGrid walls(4, 3);
  CHECK(walls.count(kWall) == 12);
  CHECK(walls.variations == std::string(12, kNoVariation));
}

TEST_CASE("text grid: printing is the rows, a blank line, the variation rows", "[text_grid]") {
  const TextGrid g = TextGrid::parse(joined(kRows), joined(kVars));
  CHECK(g.entity_str() == "******\n*P DG*\n*X  D*\n******\n");
  CHECK(g.str() == "******\n*P DG*\n*X  D*\n******\n\n......\n.AABB.\n.A0z9.\n......\n");
  // Parsing skips blank lines, so the printed entity layer parses back to the same grid.
  const TextGrid again = TextGrid::parse("\n" + g.entity_str() + "\n\n", joined(kVars));
  CHECK(again.entities == g.entities);
  CHECK(again.variations == g.variations);
}

TEST_CASE("text grid: parse rejects empty, ragged and mismatched layers", "[text_grid]") {
  auto message = [](const std::string& e, const std::string& v) {
    try {
      TextGrid::parse(e, v);
    } catch (const cec::Error& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message("", ""), Catch::Contains("empty grid"));
  CHECK_THAT(message("\n\n", ""), Catch::Contains("empty grid"));
  CHECK_THAT(message("***\n**\n", ""), Catch::Contains("rows of different lengths"));
  CHECK_THAT(message("***\n***\n", "...\n"), Catch::Contains("another height"));
  CHECK_THAT(message("***\n***\n", "...\n....\n"), Catch::Contains("another width"));
}
