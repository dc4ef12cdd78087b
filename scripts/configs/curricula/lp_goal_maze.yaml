# Learning-progress curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"):
# 300 episodes of one PPO run at the test difficulty, evenly spaced over its whole learning (first and
# last included), in learning order (update index) as ONE level; a sequence is 9 CONSECUTIVE picks
# from a uniformly drawn start: a local window of the learning history (the release's layout;
# lp_goal_maze_stage_bins.yaml is the earlier stage-bin layout).
# Data: `cec collect ppo scripts/configs/ppo_goal_maze_cpu.yaml --out data/goal_maze_lp` (PPO at the test
# level 20; the source goal_maze_lp is that run folder, data_dir the checkout's data/; the
# relative data_dir is relative to this file). Elsewhere: `cec train ... data.curriculum.data_dir=DIR`.
curriculum:
  name: lp_goal_maze
  data_dir: ../../../data
  sources: [goal_maze_lp]
  levels:
    - name: goal_maze learning progress
      task: goal_maze
      difficulties: [20]
      order: stage
      pick: even
      count: 300
loader:
  chunk_len: 500
  batch_size: 4
  c_min: 9
  c_max: 9
  shared_c: false
  consecutive: true
