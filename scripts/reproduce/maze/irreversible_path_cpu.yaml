# Irreversible Path at CPU scale (docs/reproducing.md): the paper's difficulties (0.1 -> 0.3 ->
# 0.5 -> 0.7 train, 0.9 test) with the quickstart's agent and budget, a 200-decision horizon at
# action repeat 3, and the release's IP sequencing (2 episodes per lower level; auto: promote
# after 2 successes). PPO at 0.9 from scratch does not learn at this budget (docs/ppo.md: 5.9 % ->
# 8.0 % in 300k frames): the curriculum agent is the one to watch. Run by
# `cec experiment FILE out=DIR`; paths in this file are relative to it.
title: "Reproduction: Irreversible Path"
env: {task: irreversible_path, horizon: 200}
test_difficulty: 0.9
train_levels: [0.1, 0.3, 0.5, 0.7]
# The release's Irreversible Path sizes: 400 learning-progress episodes, 8 per sequence, one C in
# [1, 3] per task-difficulty sequence, 50 test episodes per run (window 12).
lp_episodes: 400
lp_sequence_episodes: 8
td_c_max: 3
eval:
  sequencing: {fixed_episodes: 2, auto_successes: 2, test_episodes: 50}
# Every method. AT with the release's Irreversible Path settings (chains of 1-3 episodes, batch 1,
# a test cache of 2 episodes: train_at_irreversible_path_md.yaml); with Goal Maze's (1-4, batch 2)
# its chains of up to 4000 tokens at this horizon measured 0.2 steps/s (SD), about 2.8 h.
methods: [all]
dt_config: ../../configs/train_dt_goal_maze_md.yaml
at_config: ../../configs/train_at_irreversible_path_md.yaml
