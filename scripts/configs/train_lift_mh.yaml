# CEC on Lift, low-dim observations, with the Multi-Human expertise curriculum (paper Table 2 / 3):
# the manipulation preset (400/2/8/4, context 200, memory 400, GMM head with 5 modes, AdamW 1e-4
# without warm-up, cosine to 1e-5, batch 1) on robot0_eef_pos, robot0_eef_quat,
# robot0_gripper_qpos and object, as robomimic's low-dim agents read them.
# Data: robomimic's layout, data/robomimic/lift/mh/low_dim.hdf5 (the real MH file, or ours):
#   cec collect demos lift --out data/robomimic/lift/mh/low_dim.hdf5
#   cec train scripts/configs/train_lift_mh.yaml
#   cec train scripts/configs/train_lift_mh.yaml name=lift_mh_no_cross train.cross_episodic=false
# CPU scale (docs/manipulation.md): 3000 steps, about 16 min with 2 threads on this 2-core machine.
name: lift_mh
preset: manip
data_file: curricula/expertise_lift.yaml
policy:
  observations:
    - {key: robot0_eef_pos, shape: [3], dtype: float32}
    - {key: robot0_eef_quat, shape: [4], dtype: float32}
    - {key: robot0_gripper_qpos, shape: [2], dtype: float32}
    - {key: object, shape: [10], dtype: float32}
data:
  curriculum: {sources: [lift/mh/low_dim.hdf5]}
  loader: {obs_keys: [robot0_eef_pos, robot0_eef_quat, robot0_gripper_qpos, object]}
train:
  steps: 3000
  total_steps: 3000
  log_every: 50
  checkpoint_every: 1000
