# Goal Maze at CPU scale for the reproduction scripts (docs/reproducing.md): the quickstart's
# settings (docs/quickstart.md: symbolic view, test level 4 rooms, train levels 2 -> 3, action
# repeat 3, PPO 300k / 3 x 120k frames, CEC 400 updates, 20 runs x 20 test episodes) with every
# method of the paper's main figure. Run by `cec experiment FILE out=DIR` (the maze experiment
# runner); paths in this file are relative to it.
title: "Reproduction: Goal Maze"
methods: [all]
dt_config: ../../configs/train_dt_goal_maze_md.yaml
at_config: ../../configs/train_at_goal_maze_md.yaml
