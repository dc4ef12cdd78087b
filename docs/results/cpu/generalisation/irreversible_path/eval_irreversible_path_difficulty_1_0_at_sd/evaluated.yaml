eval:
  name: eval_irreversible_path_difficulty_1_0_at_sd
  runs_dir: runs/reproduce/cpu/maze/irreversible_path
  policy: cec
  reset_each_episode: false
  label: AT (SD)
  setting: Irreversible Path (difficulty 1.0)
  greedy: true
  gmm_eval: low_noise
  suite: maze
  env:
    task: irreversible_path
    difficulty: 1
    observation: symbolic
    height: 72
    width: 96
    symbolic_size: 9
    horizon: 200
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
      test_difficulty: 1
      test_episodes: 20
      fixed_episodes: 2
      auto_successes: 2
      auto_cap: 100
  checkpoints: newest
  video: ""
  video_size: 256
  video_episodes: 3
  video_fps: 20
  tensorboard: true
policy_file: runs/reproduce/cpu/maze/irreversible_path/at_sd/checkpoints/step_00002000.pt
policy_bytes: 3828576
policy_mtime_ns: -4639594156705390377
