# Watermaze at CPU scale (docs/reproducing.md): the paper's spawn radii (150 -> 300 -> 450 train,
# 580 test) with the quickstart's agent and budget; a 100-decision horizon at action repeat 3, on
# which PPO at 580 went from 15.6 % to 58.3 % success in 300k frames (docs/ppo.md). Run by
# `cec experiment FILE out=DIR`; paths in this file are relative to it.
title: "Reproduction: Watermaze"
env: {task: watermaze, horizon: 100}
test_difficulty: 580
train_levels: [150, 300, 450]
methods: [all]
dt_config: ../../configs/train_dt_goal_maze_md.yaml
at_config: ../../configs/train_at_goal_maze_md.yaml
