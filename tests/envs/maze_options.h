// The maze env options of the envs tests: a task at a difficulty, symbolic view unless named.
#pragma once
#include <string>

#include "envs/maze/maze_env.h"

namespace cec::envs::maze::test {

inline MazeEnvOptions maze_options(const std::string& task, double difficulty,
                                   ObservationMode observation = ObservationMode::kSymbolic) {
  MazeEnvOptions o;
  o.task = task;
  o.difficulty = difficulty;
  o.observation = observation;
  return o;
}

}  // namespace cec::envs::maze::test
