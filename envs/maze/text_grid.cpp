// Text-grid layout representation: printing and parsing.
#include "envs/maze/text_grid.h"

#include <algorithm>
#include <sstream>

#include "cec/core/error.h"

namespace cec::envs::maze {

int TextGrid::count(char entity) const {
  return static_cast<int>(std::count(entities.begin(), entities.end(), entity));
}

static std::string rows(const std::string& layer, int w, int h) {
  std::string out;
  for (int y = 0; y < h; ++y) out += layer.substr(static_cast<size_t>(y) * w, w) + "\n";
  return out;
}

std::string TextGrid::entity_str() const { return rows(entities, width, height); }

std::string TextGrid::str() const { return entity_str() + "\n" + rows(variations, width, height); }

static std::vector<std::string> split_rows(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line))
    if (!line.empty()) out.push_back(line);
  return out;
}

TextGrid TextGrid::parse(const std::string& entities, const std::string& variations) {
  const auto er = split_rows(entities);
  check(!er.empty(), "TextGrid::parse: empty grid");
  TextGrid g(static_cast<int>(er[0].size()), static_cast<int>(er.size()));
  for (int y = 0; y < g.height; ++y) {
    check(static_cast<int>(er[y].size()) == g.width, "TextGrid::parse: rows of different lengths");
    for (int x = 0; x < g.width; ++x) g.at(x, y) = er[y][x];
  }
  if (!variations.empty()) {
    const auto vr = split_rows(variations);
    check(static_cast<int>(vr.size()) == g.height, "TextGrid::parse: variation layer has another height");
    for (int y = 0; y < g.height; ++y) {
      check(static_cast<int>(vr[y].size()) == g.width, "TextGrid::parse: variation layer has another width");
      for (int x = 0; x < g.width; ++x) g.var(x, y) = vr[y][x];
    }
  }
  return g;
}

}  // namespace cec::envs::maze
