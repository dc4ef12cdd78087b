# Learning-progress curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"):
# 400 episodes of one PPO run at the test difficulty, evenly spaced over its learning stages, split
# by stage into 8 consecutive levels; one episode per level gives 8 episodes per sequence.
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
      split: 8
loader:
  chunk_len: 1600
  batch_size: 2
  c_min: 1
  c_max: 1
  shared_c: false
  consecutive: false
