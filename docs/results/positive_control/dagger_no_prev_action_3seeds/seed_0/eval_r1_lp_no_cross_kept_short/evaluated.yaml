eval:
  name: eval_r1_lp_no_cross_kept_short
  runs_dir: runs/dagger_cpu/dagger_no_prev_action/seed_0
  policy: trained
  reset_each_episode: false
  label: Ours (LP), DAgger, no previous action w/o cross-episodic attention, memory kept
  setting: Goal Maze, runs of 9 episodes
  training_seed: 0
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
    symbolic_view: occluded
    horizon: 60
    action_repeat: 3
    reward_shaping: false
    world_episodes: 0
  manip:
    task: lift
    horizon: 500
    cameras: false
    image_size: 84
    control_freq: 20
  eval:
    runs: 500
    batch: 50
    threads: 2
    seed: 950000
    sequencing:
      mode: none
      levels:
        []
      test_difficulty: 4
      test_episodes: 9
      fixed_episodes: 3
      auto_successes: 3
      auto_cap: 100
    prompt_episodes: 0
  checkpoints: newest
  video: ""
  video_size: 256
  video_episodes: 3
  video_fps: 20
  tensorboard: true
  prompt_teacher: ""
policy_file: runs/dagger_cpu/dagger_no_prev_action/seed_0/cec_lp_no_cross_episodic_dagger/checkpoints/step_00001200.pt
policy_bytes: 5710080
policy_mtime_ns: -4639460490346647432
