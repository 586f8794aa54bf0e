#!/usr/bin/env python3
"""The PyTorch reference for bench/learn_bench: the same DDPG + behaviour
cloning update as agrl's learn::Agent::Update (the paper's networks, 3 x 100
ReLU, tanh actor; Adam; soft target updates; a batch whose second half is
demonstrations), on one thread. Prints one line: `updates_per_second N`.

    python3 bench/torch_ddpg.py --obs 21 --act 7 --batch 64 --updates 2000
"""
import argparse
import time

import torch
import torch.nn as nn


def mlp(inp, out, tanh):
    layers = [nn.Linear(inp, 100), nn.ReLU(), nn.Linear(100, 100), nn.ReLU(), nn.Linear(100, 100), nn.ReLU(),
              nn.Linear(100, out)]
    if tanh:
        layers.append(nn.Tanh())
    return nn.Sequential(*layers)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--obs", type=int, default=21)
    p.add_argument("--act", type=int, default=7)
    p.add_argument("--batch", type=int, default=64)
    p.add_argument("--updates", type=int, default=2000)
    a = p.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    actor, critic = mlp(a.obs, a.act, True), mlp(a.obs + a.act, 1, False)
    actor_t, critic_t = mlp(a.obs, a.act, True), mlp(a.obs + a.act, 1, False)
    actor_t.load_state_dict(actor.state_dict())
    critic_t.load_state_dict(critic.state_dict())
    opt_a = torch.optim.Adam(actor.parameters(), lr=3e-4)
    opt_c = torch.optim.Adam(critic.parameters(), lr=3e-4)
    n, demo = a.batch, a.batch // 2
    obs, nxt = torch.randn(n, a.obs), torch.randn(n, a.obs)
    act = torch.rand(n, a.act) * 2 - 1
    rew, disc = torch.randn(n, 1), torch.full((n, 1), 0.99)
    w = torch.ones(n, 1)
    gamma_tau, lam = 0.005, 0.5

    def update():
        with torch.no_grad():
            y = rew + disc * critic_t(torch.cat([nxt, actor_t(nxt)], 1))
        q = critic(torch.cat([obs, act], 1))
        lc = (w * (q - y) ** 2).mean()
        opt_c.zero_grad()
        lc.backward()
        opt_c.step()
        pi = actor(obs)
        la = -critic(torch.cat([obs, pi], 1)).mean() + lam * ((pi[n - demo:] - act[n - demo:]) ** 2).sum(1).mean()
        opt_a.zero_grad()
        la.backward()
        opt_a.step()
        with torch.no_grad():
            for net, tgt in ((actor, actor_t), (critic, critic_t)):
                for p_, t_ in zip(net.parameters(), tgt.parameters()):
                    t_.mul_(1 - gamma_tau).add_(gamma_tau * p_)

    for _ in range(200):
        update()
    t0 = time.perf_counter()
    for _ in range(a.updates):
        update()
    dt = time.perf_counter() - t0
    print(f"updates_per_second {a.updates / dt:.1f}")
    print(f"torch {torch.__version__}")


if __name__ == "__main__":
    main()
