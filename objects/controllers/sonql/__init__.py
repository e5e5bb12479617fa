"""SONQL: Semi-Online Neural-Q-learning (Carreras 2003, chapter 5), one learner per DOF.

Typical use by a behaviour object (§5.7: a control thread and a low-priority learning thread)::

    from objects.controllers.sonql import SONQL, SONQLConfig, save, load

    agent = SONQL(SONQLConfig(state_low=(-1.0,), state_high=(1.0,),
                              actions=np.linspace(-1, 1, 21), hidden=(15, 15),
                              alpha=1e-4, gamma=0.95, epsilon=0.3, density=0.09,
                              use_previous_action=True, seed=0))
    # control thread, every period:
    sample = agent.assemble_sample(state, reward)   # phase 1 (None on the first call)
    agent.update_database(sample)                   # phase 2
    action = agent.select_action(state)             # phase 4 (ε-greedy, recorded as executed)
    agent.record_action(final_action)               # if the coordinator executed another one
    # learning thread, in a loop:
    agent.learn_step(max_samples=50)                # phase 3, resumable partial sweep
    save(agent, "sonql.npz"); agent = load("sonql.npz")

All methods lock internally, so the two threads can share one learner.
"""

from .agent import SONQL
from .config import SONQLConfig
from .database import LearningSample, SampleDatabase
from .network import Layout, QNetwork, init_params
from .normalization import Normalizer
from .persistence import load, save
from .tabular import TabularQ

__all__ = [
    "SONQL",
    "Layout",
    "LearningSample",
    "Normalizer",
    "QNetwork",
    "SONQLConfig",
    "SampleDatabase",
    "TabularQ",
    "init_params",
    "load",
    "save",
]
