# bcq on Can with both 84x84 cameras (robomimic's image setting: per network and camera a
# ResNet-18 + spatial softmax (32 keypoints) + Linear 64 on 76x76 random crops, with
# robot0_eef_pos, robot0_eef_quat, robot0_gripper_qpos; 600 epochs x 500 steps at batch 16 in
# robomimic). The paper's scale, far beyond this 2-core CPU; results here are of the low-dim
# configs (docs/baselines.md). Same demonstrations as CEC's expertise curriculum.
#   cec collect demos can --images --out data/robomimic/can/mh/image.hdf5
#   cec train scripts/configs/train_bcq_can_image.yaml
#   cec eval scripts/configs/eval_can.yaml manip.cameras=true --all-checkpoints --checkpoint runs/bcq_can_image
name: bcq_can_image
method: bcq
data_file: curricula/expertise_can.yaml
train:
  steps: 300000
  seed: 0
  log_every: 100
  checkpoint_every: 10000
bcq:
  observations:
    - {key: agentview_image, shape: [3, 84, 84], dtype: uint8}
    - {key: robot0_eye_in_hand_image, shape: [3, 84, 84], dtype: uint8}
    - {key: robot0_eef_pos, shape: [3], dtype: float32}
    - {key: robot0_eef_quat, shape: [4], dtype: float32}
    - {key: robot0_gripper_qpos, shape: [2], dtype: float32}
  critic_layers: [1024, 1024]
  vae_layers: [1024, 1024]
  latent_dim: 14
  kl_weight: 0.05            # image setting (prior N(0, I))
  lr_critic: 1.0e-4
  lr_vae: 1.0e-4
  batch: 16
