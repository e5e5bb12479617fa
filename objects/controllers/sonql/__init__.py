"""SONQL: Semi-Online Neural-Q-learning (Carreras 2003, chapter 5), one learner per DOF.

Public API::

    from objects.controllers.sonql import SONQL, SONQLConfig, save, load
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
