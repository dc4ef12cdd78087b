# Learning-progress curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"):
# 400 episodes of one PPO run at the test difficulty, evenly spaced over its whole learning (first and
# last included), in learning order (update index) as ONE level; a sequence is 8 CONSECUTIVE picks
# from a uniformly drawn start: a local window of the learning history (the release's layout;
# lp_goal_maze_stage_bins.yaml is the earlier stage-bin layout).
# Data: `cec collect ppo scripts/configs/ppo_irreversible_path_cpu.yaml --out data/irreversible_path_lp` (PPO at the test
# level 0.9; the source irreversible_path_lp is that run folder, data_dir the checkout's data/; the
# relative data_dir is relative to this file). Elsewhere: `cec train ... data.curriculum.data_dir=DIR`.
curriculum:
  name: lp_irreversible_path
  data_dir: ../../../data
  sources: [irreversible_path_lp]
  levels:
    - name: irreversible_path learning progress
      task: irreversible_path
      difficulties: [0.9]
      order: stage
      pick: even
      count: 400
loader:
  chunk_len: 1600
  batch_size: 2
  c_min: 8
  c_max: 8
  shared_c: false
  consecutive: true
