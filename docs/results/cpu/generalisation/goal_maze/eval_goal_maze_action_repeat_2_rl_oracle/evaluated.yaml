eval:
  name: eval_goal_maze_action_repeat_2_rl_oracle
  runs_dir: runs/reproduce/cpu/maze/goal_maze
  policy: ppo
  reset_each_episode: false
  label: RL oracle
  setting: Goal Maze (action repeat 2)
  greedy: true
  gmm_eval: low_noise
  suite: maze
  env:
    task: goal_maze
    difficulty: 4
    observation: symbolic
    height: 72
    width: 96
    symbolic_size: 9
    horizon: 60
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
      test_difficulty: 4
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
policy_file: runs/reproduce/cpu/maze/goal_maze/ppo_lp/policy_final.pt
policy_bytes: 798381
policy_mtime_ns: -4639602959481390377
