eval:
  name: eval_can_cec
  runs_dir: runs/reproduce/cpu/robomimic
  policy: cec
  reset_each_episode: false
  label: Ours
  setting: ""
  greedy: true
  gmm_eval: low_noise
  suite: manip
  env:
    task: goal_maze
    difficulty: -1
    observation: rgb
    height: 72
    width: 96
    symbolic_size: 9
    horizon: 0
    action_repeat: 1
    reward_shaping: false
  manip:
    task: can
    horizon: 500
    cameras: false
    image_size: 84
    control_freq: 20
  eval:
    runs: 10
    batch: 10
    threads: 1
    seed: 12345
    sequencing:
      mode: none
      levels:
        []
      test_difficulty: -1
      test_episodes: 5
      fixed_episodes: 3
      auto_successes: 3
      auto_cap: 100
  checkpoints: all
  video: ""
  video_size: 256
  video_episodes: 3
  video_fps: 20
  tensorboard: true
policy_file: runs/reproduce/cpu/robomimic/can_cec/checkpoints/step_00002000.pt
policy_bytes: 55278528
policy_mtime_ns: -4639590559013390377
