"""Torch implementations of the NQL sweep: the per-sample reference and a batched variant.

``torch_sweep`` applies Algorithm 3 sample by sample through autograd (SGD on ½e² with the
target held fixed): the same rule as the compiled ``kernels.sweep``, about 200× slower; it exists
to check the kernels and to time the straightforward approach. ``torch_batched_step`` is the
extra "batched" mode: one gradient step on the summed error of the whole database per iteration
(targets from the weights before the step), not the thesis's sequential rule.
"""

from __future__ import annotations

import numpy as np
import torch
from numpy.typing import NDArray

from .network import QNetwork


def _targets(
    net: QNetwork, S2: torch.Tensor, R: torch.Tensor, T: torch.Tensor, actions: torch.Tensor,
    gamma: float,
) -> torch.Tensor:  # fmt: skip
    n, k = S2.shape[0], actions.shape[0]
    with torch.no_grad():
        xs = torch.cat(
            [S2.repeat_interleave(k, dim=0), actions.repeat(n, 1)], dim=1
        )  # (n·k, inputs)
        q_next = net(xs).reshape(n, k).max(dim=1).values
        return torch.where(T, R, R + gamma * q_next)


def torch_sweep(
    net: QNetwork,
    S: NDArray, A: NDArray, R: NDArray, S2: NDArray, T: NDArray,
    actions: NDArray, alpha: float, gamma: float,
) -> None:  # fmt: skip
    """Sequential per-sample NQL updates of ``net`` over the given (normalized) samples."""
    dt = net.linears()[0].weight.dtype
    opt = torch.optim.SGD(net.parameters(), lr=alpha)
    acts = torch.as_tensor(actions, dtype=dt)
    for k in range(S.shape[0]):
        d = _targets(
            net, torch.as_tensor(S2[k : k + 1], dtype=dt), torch.as_tensor(R[k : k + 1], dtype=dt),
            torch.as_tensor(T[k : k + 1]), acts, gamma,
        )  # fmt: skip
        x = torch.as_tensor(np.concatenate([S[k], A[k]])[None], dtype=dt)
        opt.zero_grad()
        (0.5 * (d - net(x)) ** 2).sum().backward()
        opt.step()


def torch_batched_step(
    net: QNetwork,
    S: NDArray, A: NDArray, R: NDArray, S2: NDArray, T: NDArray,
    actions: NDArray, alpha: float, gamma: float,
) -> float:  # fmt: skip
    """One summed-gradient step over all samples (batched mode); returns the summed ½e²."""
    dt = net.linears()[0].weight.dtype
    d = _targets(
        net, torch.as_tensor(S2, dtype=dt), torch.as_tensor(R, dtype=dt), torch.as_tensor(T),
        torch.as_tensor(actions, dtype=dt), gamma,
    )  # fmt: skip
    x = torch.as_tensor(np.concatenate([S, A], axis=1), dtype=dt)
    loss = (0.5 * (d - net(x)) ** 2).sum()
    net.zero_grad()
    loss.backward()
    with torch.no_grad():
        for p in net.parameters():
            p -= alpha * p.grad
    return float(loss.detach())
