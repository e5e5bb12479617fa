"""The Neural-Q network Q(s, a) (§5.3): a torch module and its flat layout for the kernels."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from .kernels import PHI_A, PHI_B


class ScaledTanh(nn.Module):
    """φ(x) = 1.7159·tanh(0.6667·x), the hidden-layer activation of Algorithm 3."""

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return PHI_A * torch.tanh(PHI_B * x)


class Layout:
    """Sizes and offsets of a feed-forward net in one flat parameter vector (see ``kernels``).

    Args:
        n_inputs: state dimensions + action dimensions.
        hidden: neurons of each hidden layer.
    """

    def __init__(self, n_inputs: int, hidden: Sequence[int]):
        self.sizes = np.array([n_inputs, *[int(h) for h in hidden], 1], dtype=np.int64)
        w = [0]
        for layer in range(1, self.sizes.size):
            w.append(w[-1] + int(self.sizes[layer] * (self.sizes[layer - 1] + 1)))
        self.woff = np.array(w, dtype=np.int64)
        self.aoff = np.concatenate([[0], np.cumsum(self.sizes)]).astype(np.int64)

    @property
    def n_params(self) -> int:
        """Number of weights, biases included."""
        return int(self.woff[-1])

    def matrices(self, params: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        """Views of the flat vector as per-layer matrices ``(out, in + 1)``, bias in column 0."""
        out = []
        for layer in range(1, self.sizes.size):
            n_out, n_in = int(self.sizes[layer]), int(self.sizes[layer - 1])
            a, b = int(self.woff[layer - 1]), int(self.woff[layer])
            out.append(params[a:b].reshape(n_out, n_in + 1))
        return out


def init_params(layout: Layout, mode: str, rng: np.random.Generator) -> NDArray[np.float64]:
    """Random initial weights keeping every neuron in the non-saturated range (§5.3.3).

    Inputs are normalized to [−1, 1]; hidden outputs lie in [−1.7159, 1.7159].

    - ``"bounded"``: uniform in ±1 / (1 + n_in·y_max), so |local field| ≤ 1 for every input in
      range: each neuron starts inside the linear part of φ.
    - ``"lecun"``: uniform with variance 1 / (n_in + 1) (bias counted), Haykin's recipe for
      a local field of unit variance.
    """
    params = np.empty(layout.n_params)
    for layer, mat in enumerate(layout.matrices(params), start=1):
        n_in = int(layout.sizes[layer - 1])
        y_max = 1.0 if layer == 1 else PHI_A
        if mode == "bounded":
            bound = 1.0 / (1.0 + n_in * y_max)
        elif mode == "lecun":
            bound = float(np.sqrt(3.0 / (n_in + 1)))
        else:
            raise ValueError(f"unknown init mode {mode!r}")
        mat[...] = rng.uniform(-bound, bound, size=mat.shape)
    return params


class QNetwork(nn.Module):
    """Q(s, a) as a torch module: normalized [state, action] in, one linear Q value out.

    Args:
        n_inputs: state dimensions + action dimensions.
        hidden: neurons of each hidden layer.
        dtype: torch dtype of the weights (float64 matches the compiled kernels to rounding).
    """

    def __init__(self, n_inputs: int, hidden: Sequence[int], dtype: torch.dtype = torch.float64):
        super().__init__()
        self.layout = Layout(n_inputs, hidden)
        mods: list[nn.Module] = []
        sizes = [int(s) for s in self.layout.sizes]
        for layer in range(1, len(sizes)):
            mods.append(nn.Linear(sizes[layer - 1], sizes[layer], dtype=dtype))
            if layer < len(sizes) - 1:
                mods.append(ScaledTanh())
        self.body = nn.Sequential(*mods)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Q values for a batch of normalized inputs ``(batch, n_inputs)`` → ``(batch,)``."""
        return self.body(x).squeeze(-1)

    def linears(self) -> list[nn.Linear]:
        """The linear layers, input side first."""
        return [m for m in self.body if isinstance(m, nn.Linear)]

    def load_flat(self, params: NDArray[np.float64]) -> None:
        """Copy a flat parameter vector (kernel layout) into the module."""
        with torch.no_grad():
            for lin, mat in zip(self.linears(), self.layout.matrices(params), strict=True):
                m = torch.as_tensor(np.ascontiguousarray(mat), dtype=lin.weight.dtype)
                lin.bias.copy_(m[:, 0])
                lin.weight.copy_(m[:, 1:])

    def to_flat(self) -> NDArray[np.float64]:
        """The module's weights as a flat float64 vector (kernel layout)."""
        params = np.empty(self.layout.n_params)
        for lin, mat in zip(self.linears(), self.layout.matrices(params), strict=True):
            mat[:, 0] = lin.bias.detach().cpu().double().numpy()
            mat[:, 1:] = lin.weight.detach().cpu().double().numpy()
        return params
