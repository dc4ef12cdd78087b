"""Runs a cec exported policy with Python's torch.jit.load on the deterministic inputs of
tests/export/policy_export_test.cpp (formula_obs) and writes one action per line
(an integer, or the continuous action's values separated by spaces)."""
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


def run(path, steps, out):
    m = torch.jit.load(path)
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
