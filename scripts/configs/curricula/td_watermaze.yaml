# Task-difficulty curriculum (paper §2.3, appendix Table "Experiment details on DMLab tasks"),
# granularity "fine": spawn radius 150 -> 300 -> 450, 100 episodes per level, C in [1, 5].
# Data: the episode store(s) written by `cec collect ppo` for curriculum PPO on watermaze (every
# difficulty in one store, or one store per difficulty matching the glob); each level keeps
# episodes evenly spaced over its whole recording at that difficulty (the adapting agent's early,
# weaker episodes included), in learning order; one C per sequence for every level, C consecutive
# picks per level from a uniform start (the release's layout). `cec collect ppo
# scripts/configs/ppo_watermaze_curriculum_cpu.yaml --out data/watermaze_td` writes the run folder the
# glob matches (data_dir is relative to this file: the checkout's data/). Elsewhere:
# `cec train ... data.curriculum.data_dir=DIR`.
curriculum:
  name: td_watermaze
  data_dir: ../../../data
  sources: [watermaze_td*]
  levels:
    - name: watermaze difficulty 150
      task: watermaze
      difficulties: [150]
      order: stage
      pick: even
      count: 100
    - name: watermaze difficulty 300
      task: watermaze
      difficulties: [300]
      order: stage
      pick: even
      count: 100
    - name: watermaze difficulty 450
      task: watermaze
      difficulties: [450]
      order: stage
      pick: even
      count: 100
loader:
  chunk_len: 400
  batch_size: 4
  c_min: 1
  c_max: 5
  shared_c: true
  consecutive: true
