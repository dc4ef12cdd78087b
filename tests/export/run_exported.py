"""Runs a cec exported policy with Python's torch.jit.load on the deterministic inputs of
tests/export/test_policy_export.cpp (formula_obs) and writes one action per line
(an integer, or the continuous action's values separated by spaces).

An exported baseline (its `interface` attribute; tests/baselines/test_baseline_export.cpp) runs
through its own step interface on the same observations: an episode starts every 7 steps, the
reward of the previous action is 1 every third step, and BCQ's forward_noise takes the latents
sin(0.37 * k + t) (k the element index)."""
import sys

import torch


def formula_obs(m, t):
    obs = {}
    for i, (key, shape, dtype) in enumerate(zip(m.obs_keys, m.obs_shapes, m.obs_dtypes)):
        shape = [1] + list(shape)
        n = 1
        for s in shape:
            n *= s
        idx = torch.arange(n, dtype=torch.int64)
        if dtype == "uint8":
            x = ((idx * 31 + t * 17 + i * 7) % 256).to(torch.uint8)
        else:
            x = torch.sin(idx.to(torch.float64) * 0.1 + t).to(torch.float32)
        obs[key] = x.reshape(shape)
    return obs


def baseline_inputs(m, t):
    reward = torch.tensor([1.0 if t % 3 == 1 else 0.0], dtype=torch.float32)
    episode_start = torch.tensor([t % 7 == 0])
    first = torch.tensor([t == 0])
    return reward, episode_start, first


def formula_noise(shape, t):
    n = 1
    for s in shape:
        n *= s
    return torch.sin(torch.arange(n, dtype=torch.float64) * 0.37 + t).to(torch.float32).reshape(shape)


def run_baseline(m, steps):
    state = m.initial_state(1)
    lines = []
    with torch.no_grad():
        for t in range(steps):
            reward, episode_start, first = baseline_inputs(m, t)
            obs = formula_obs(m, t)
            if m.stochastic:
                noise = formula_noise([1] + list(m.noise_shape), t)
                action, state = m.forward_noise(obs, reward, episode_start, first, state, noise)
            else:
                action, state = m(obs, reward, episode_start, first, state)
            if m.action_discrete:
                lines.append(str(int(action.item())))
            else:
                lines.append(" ".join("%.9g" % v for v in action.reshape(-1).tolist()))
    return lines


def run(path, steps, out):
    m = torch.jit.load(path)
    if hasattr(m, "interface"):
        with open(out, "w") as f:
            f.write("\n".join(run_baseline(m, steps)) + "\n")
        return
    state = m.initial_state(1)
    prev = torch.full([1], -1, dtype=torch.int64) if m.uses_prev_action else None
    lines = []
    with torch.no_grad():
        for t in range(steps):
            action, state = m(formula_obs(m, t), prev, torch.tensor([t == 0]), state)
            if m.uses_prev_action:
                prev = action
            if m.action_discrete:
                lines.append(str(int(action.item())))
            else:
                lines.append(" ".join("%.9g" % v for v in action.reshape(-1).tolist()))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    args = sys.argv[1:]
    if not args or len(args) % 3:
        sys.exit("usage: run_exported.py POLICY.pt STEPS OUT.txt [POLICY.pt STEPS OUT.txt ...]")
    for i in range(0, len(args), 3):
        run(args[i], int(args[i + 1]), args[i + 2])


if __name__ == "__main__":
    main()
