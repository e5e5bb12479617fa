"""Save and load a SONQL learner: configuration, network weights, database and counters."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np

from .agent import SONQL
from .config import SONQLConfig


def save(agent: SONQL, path: str | Path) -> Path:
    """Write ``agent`` to ``path`` (a ``.npz`` file; the suffix is added if missing)."""
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_suffix(path.suffix + ".npz")
    with agent.lock:
        cfg = dataclasses.asdict(agent.config)
        np.savez(
            path,
            config=np.array(json.dumps(cfg)),
            params=agent.params,
            counters=np.array([agent.updates, agent.sweeps], dtype=np.int64),
            **agent.database.state_dict(),
        )
    return path


def load(path: str | Path) -> SONQL:
    """Rebuild a learner written by :func:`save` (the ε-greedy random stream restarts)."""
    with np.load(Path(path), allow_pickle=False) as data:
        cfg = json.loads(str(data["config"]))
        cfg["hidden"] = tuple(cfg["hidden"])
        agent = SONQL(SONQLConfig(**cfg), params=data["params"])
        agent.database.load_state_dict({k: data[k] for k in data.files if k.startswith("db_")})
        agent.updates, agent.sweeps = (int(v) for v in data["counters"])
    return agent
