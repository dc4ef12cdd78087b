# BCQ (robomimic's variant) on Can (docs/baselines.md), low-dim observations, on the same
# demonstrations CEC's expertise curriculum reads (the training split of the worse, okay and
# better operators; the levels only order CEC's sequences and are all loaded here).
# Data: data/robomimic/can/mh/low_dim.hdf5 (robomimic's MH file, or ours):
#   cec collect demos can --out data/robomimic/can/mh/low_dim.hdf5
#   cec train scripts/configs/train_bcq_can.yaml
#   cec eval scripts/configs/eval_can.yaml --all-checkpoints --checkpoint runs/bcq_can
# CPU scale (docs/baselines.md): the paper's algorithm settings, smaller networks, fewer steps.
name: bcq_can
method: bcq
data_file: curricula/expertise_can.yaml
data:
  curriculum: {sources: [can/mh/low_dim.hdf5]}
  loader: {obs_keys: [robot0_eef_pos, robot0_eef_quat, robot0_gripper_qpos, object]}
train:
  steps: 5000
  seed: 0
  log_every: 100
  checkpoint_every: 1000
bcq:
  observations:
    - {key: robot0_eef_pos, shape: [3], dtype: float32}
    - {key: robot0_eef_quat, shape: [4], dtype: float32}
    - {key: robot0_gripper_qpos, shape: [2], dtype: float32}
    - {key: object, shape: [14], dtype: float32}
  critic_layers: [256, 256]   # paper (MH) 1024, 1024
  vae_layers: [256, 256]      # paper (MH) 1024, 1024
  latent_dim: 14
  kl_weight: 0.5
  lr_critic: 1.0e-4
  lr_vae: 1.0e-4
  batch: 100
  # The VAE's prior, robomimic's for MH low-dim (its paper configs): obs-conditioned GMM, 10 modes,
  # learned weights; its MLP is scaled down for CPU like the others (paper (MH) 1024, 1024).
  prior: gmm
  prior_modes: 10
  prior_layers: [256, 256]
  prior_learn_weights: true
