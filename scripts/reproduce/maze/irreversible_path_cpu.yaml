# Irreversible Path at CPU scale (docs/reproducing.md): the paper's difficulties (0.1 -> 0.3 ->
# 0.5 -> 0.7 train, 0.9 test) with the quickstart's agent and budget, a 200-decision horizon at
# action repeat 3, and the release's IP sequencing (2 episodes per lower level; auto: promote
# after 2 successes). PPO at 0.9 from scratch does not learn at this budget (docs/ppo.md: 5.9 % ->
# 8.0 % in 300k frames): the curriculum agent is the one to watch. Run by
# `cec quickstart FILE out=DIR`; paths in this file are relative to it.
title: "Reproduction: Irreversible Path"
env: {task: irreversible_path, horizon: 200}
test_difficulty: 0.9
train_levels: [0.1, 0.3, 0.5, 0.7]
eval:
  sequencing: {fixed_episodes: 2, auto_successes: 2}
# Every method but AT: AT reads chains of up to 4 episodes, 4000 tokens at this horizon (twice
# Watermaze's 2000, where its two trainings ran at 0.2 steps/s each, about 2.8 h for 2000 steps);
# with attention quadratic in the chain that is beyond a few hours on 2 cores. The paper scale
# (irreversible_path_paper.yaml) and the smoke scale train it.
methods: [td_auto, td_fixed, lp, dt_md, dt_sd, bc_expert, rl_oracle, curriculum_rl_oracle, td_no_cross, lp_no_cross]
dt_config: ../../configs/train_dt_goal_maze_md.yaml
at_config: ../../configs/train_at_goal_maze_md.yaml
