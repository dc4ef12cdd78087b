eval:
  name: eval_can_cec_reversed
  runs_dir: runs/reproduce/cpu/robomimic/seed_0
  policy: cec
  reset_each_episode: ~
  label: Ours (expertise order reversed)
  setting: ""
  training_seed: 0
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
    symbolic_view: see_through
    horizon: 0
    action_repeat: 1
    reward_shaping: false
    world_episodes: 1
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
    prompt_episodes: 0
  checkpoints: all
  video: ""
  video_size: 256
  video_episodes: 3
  video_fps: 20
  tensorboard: true
  prompt_teacher: ""
policy_file: runs/reproduce/cpu/robomimic/seed_0/can_cec_reversed/checkpoints/step_00001000.pt
policy_bytes: 55278528
policy_mtime_ns: -4639491027310647432
