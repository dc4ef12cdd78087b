eval:
  name: eval_dt_sd
  runs_dir: runs/reproduce/cpu/maze/watermaze
  policy: cec
  reset_each_episode: false
  label: DT (SD)
  setting: ""
  greedy: true
  gmm_eval: low_noise
  suite: maze
  env:
    task: watermaze
    difficulty: 580
    observation: symbolic
    height: 72
    width: 96
    symbolic_size: 9
    horizon: 100
    action_repeat: 3
    reward_shaping: false
  manip:
    task: lift
    horizon: 500
    cameras: false
    image_size: 84
    control_freq: 20
  eval:
    runs: 20
    batch: 20
    threads: 2
    seed: 12345
    sequencing:
      mode: none
      levels:
        []
      test_difficulty: 580
      test_episodes: 20
      fixed_episodes: 3
      auto_successes: 3
      auto_cap: 100
  checkpoints: newest
  video: ""
  video_size: 256
  video_episodes: 3
  video_fps: 20
  tensorboard: true
policy_file: runs/reproduce/cpu/maze/watermaze/dt_sd/checkpoints/step_00002000.pt
policy_bytes: 3447548
policy_mtime_ns: -4639597509925390377
