# Task-difficulty curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"),
# granularity "medium": difficulty .1 -> .5 -> .7, the same 400 episodes as fine.
# Data: the episode store(s) written by `cec collect ppo` for curriculum PPO on irreversible_path (every
# difficulty in one store, or one store per difficulty matching the glob); each level keeps
# episodes evenly spaced over its whole recording at that difficulty (the adapting agent's early,
# weaker episodes included), in learning order; one C per sequence for every level, C consecutive
# picks per level from a uniform start (the release's layout). `cec collect ppo
# scripts/configs/ppo_irreversible_path_curriculum_cpu.yaml --out data/irreversible_path_td` writes the run folder the
# glob matches (data_dir is relative to this file: the checkout's data/). Elsewhere:
# `cec train ... data.curriculum.data_dir=DIR`.
curriculum:
  name: td_irreversible_path_medium
  data_dir: ../../../data
  sources: [irreversible_path_td*]
  levels:
    - name: irreversible_path difficulty 0.1
      task: irreversible_path
      difficulties: [0.1]
      order: stage
      pick: even
      count: 134
    - name: irreversible_path difficulty 0.5
      task: irreversible_path
      difficulties: [0.5]
      order: stage
      pick: even
      count: 133
    - name: irreversible_path difficulty 0.7
      task: irreversible_path
      difficulties: [0.7]
      order: stage
      pick: even
      count: 133
loader:
  chunk_len: 1600
  batch_size: 2
  c_min: 1
  c_max: 3
  shared_c: true
  consecutive: true
