# Learning-progress curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"):
# 300 episodes of one PPO run at the test difficulty, evenly spaced over its learning stages, split
# by stage into 9 consecutive levels; one episode per level gives 9 episodes per sequence.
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
      split: 9
loader:
  chunk_len: 500
  batch_size: 4
  c_min: 1
  c_max: 1
  shared_c: false
  consecutive: false
