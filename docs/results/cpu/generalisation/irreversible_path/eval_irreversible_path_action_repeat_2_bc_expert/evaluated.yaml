eval:
  name: eval_irreversible_path_action_repeat_2_bc_expert
  runs_dir: runs/reproduce/cpu/maze/irreversible_path
  policy: cec
  reset_each_episode: true
  label: BC w/ expert data
  setting: Irreversible Path (action repeat 2)
  greedy: true
  gmm_eval: low_noise
  suite: maze
  env:
    task: irreversible_path
    difficulty: 0.90000000000000002
    observation: symbolic
    height: 72
    width: 96
    symbolic_size: 9
    horizon: 200
    action_repeat: 6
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
      test_difficulty: 0.90000000000000002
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
policy_file: runs/reproduce/cpu/maze/irreversible_path/bc_expert/checkpoints/step_00000400.pt
policy_bytes: 5725496
policy_mtime_ns: -4639606858785390377
