# Expertise curriculum (paper §2.3 and appendix "RoboMimic Main Experiment"): Multi-Human demos of
# lift ordered worse -> okay -> better operators, the training split of each (90 demos per level in
# the real MH data), a fresh C in {1..4} per level and
# the demos [start, start + C) of the level's list, start uniform over the list (a window near the
# end is shorter: clip_at_end), the release's layout; context 200, batch 1.
# Data: robomimic's download layout (<data_dir>/lift/mh/image.hdf5) or a file written by
# `cec collect demos`; for a low-dim file set data.curriculum.sources=[lift/mh/low_dim.hdf5] and
# data.loader.obs_keys=[robot0_eef_pos,robot0_eef_quat,robot0_gripper_qpos,object].
curriculum:
  name: expertise_lift
  data_dir: ../../../data/robomimic
  sources: [lift/mh/image.hdf5]
  levels:
    - name: worse
      filter_keys: [worse, train]
      order: file
    - name: okay
      filter_keys: [okay, train]
      order: file
    - name: better
      filter_keys: [better, train]
      order: file
loader:
  chunk_len: 200
  batch_size: 1
  c_min: 1
  c_max: 4
  shared_c: false
  consecutive: true
  clip_at_end: true
  obs_keys: [agentview_image, robot0_eye_in_hand_image, robot0_eef_pos, robot0_eef_quat, robot0_gripper_qpos]
