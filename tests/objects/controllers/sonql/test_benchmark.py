"""Smoke test of the mountain-car benchmark in quick mode, and the torch reference modes."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from objects.controllers.sonql.kernels import sweep
from objects.controllers.sonql.network import Layout, QNetwork, init_params
from objects.controllers.sonql.reference import torch_batched_step, torch_sweep

ROOT = Path(__file__).resolve().parents[4]


def load_benchmark():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("mc_bench", ROOT / "benchmarks/mountain_car.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["mc_bench"] = mod
    spec.loader.exec_module(mod)
    return mod


def test_quick_benchmark_runs(tmp_path: Path) -> None:
    bench = load_benchmark()
    argv = ["--quick", "--trials", "1", "--only", "baselines,sonql,ablation",
            "--configs", "improved", "--out", str(tmp_path)]  # fmt: skip
    assert bench.main(argv) == 0
    res = json.loads((tmp_path / "mountain-car.json").read_text())
    b = res["baselines"]
    assert b["sign_v"]["mean"] < b["forward"]["mean"] < b["random_uniform"]["mean"]
    trial = res["sonql"]["improved"]["trials"][0]
    assert trial["db_final"] > 10 and trial["updates"] > 1000
    assert set(res["ablation"]) == {"1", "85", "150", "280"}


def _samples(n: int, rng: np.random.Generator):  # type: ignore[no-untyped-def]
    S = rng.uniform(-1, 1, (n, 2))
    A = rng.choice([-1.0, 0.0, 1.0], (n, 1))
    R = rng.choice([-1.0, 1.0], n)
    S2 = rng.uniform(-1, 1, (n, 2))
    T = rng.random(n) < 0.2
    return S, A, R, S2, T


def test_torch_reference_sweep_matches_kernel() -> None:
    rng = np.random.default_rng(11)
    lay = Layout(3, (6, 5))
    params = init_params(lay, "bounded", rng)
    net = QNetwork(3, (6, 5))
    net.load_flat(params)
    S, A, R, S2, T = _samples(30, rng)
    acts = np.array([[-1.0], [0.0], [1.0]])
    sweep(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, np.arange(30), 0, 30, acts,
          0.05, 0.9)  # fmt: skip
    torch_sweep(net, S, A, R, S2, T, acts, 0.05, 0.9)
    np.testing.assert_allclose(net.to_flat(), params, atol=1e-12, rtol=0)


def test_batched_step_is_summed_gradient() -> None:
    rng = np.random.default_rng(12)
    net = QNetwork(3, (4,))
    S, A, R, S2, T = _samples(10, rng)
    acts = np.array([[-1.0], [1.0]])
    before = net.to_flat()
    loss = torch_batched_step(net, S, A, R, S2, T, acts, 0.0, 0.9)
    assert np.array_equal(before, net.to_flat()) and loss > 0  # α = 0: no change
    with torch.no_grad():
        q = net(torch.tensor(np.concatenate([S, A], axis=1)))
    torch_batched_step(net, S, A, R, S2, T, acts, 1e-3, 0.9)
    with torch.no_grad():
        q2 = net(torch.tensor(np.concatenate([S, A], axis=1)))
    assert not torch.equal(q, q2)


def test_parallel_trials_equal_sequential() -> None:
    """Trials in worker processes give the same results, in order, as in one process."""
    bench = load_benchmark()
    rng = np.random.default_rng(0)
    starts, valid = rng.uniform(-0.5, 0.0, (20, 2)) * [1, 0.1], rng.uniform(-0.5, 0, (10, 2)) * 0.1
    kw = dict(iters=200, eval_every=100, density=0.09)
    seen: list[int] = []
    par = bench.run_sonql_config("p", starts, valid, 2, 7, jobs=2,
                                 on_trial=lambda s: seen.append(s["final"]["n"]), **kw)  # fmt: skip
    seq = bench.run_sonql_config("s", starts, valid, 2, 7, **kw)
    assert seen == [1, 2]
    assert [t["final"] for t in par["trials"]] == [t["final"] for t in seq["trials"]]
    assert par["updates"] == seq["updates"]


def _load_report():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(
        "mc_report", ROOT / "benchmarks/mountain_car_report.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _result_file(path: Path, seeds: list[int], finals: list[float], argv: list[str]) -> str:
    trials = [{"seed": s, "final": f, "selected": f - 1, "ensemble": f, "db_final": 500,
               "updates": 8e6, "seconds": 1.0, "rows": []}
              for s, f in zip(seeds, finals, strict=True)]  # fmt: skip
    cfg = {"config": {"density": 0.075}, "trials": trials}
    path.write_text(json.dumps({"argv": argv, "sonql": {"c": cfg}}))
    return str(path)


def test_report_merge_pools_trials_by_seed(tmp_path: Path) -> None:
    report = _load_report()
    a = _result_file(tmp_path / "a.json", [102, 100], [55.0, 53.0], [])
    b = _result_file(tmp_path / "b.json", [101], [51.0], [])
    out = tmp_path / "m.json"
    report.merge(str(out), [a, b])
    cfg = json.loads(out.read_text())["sonql"]["c"]
    assert [t["seed"] for t in cfg["trials"]] == [100, 101, 102]
    assert cfg["final"]["n"] == 3 and cfg["final"]["mean"] == 53.0
    assert cfg["selected"]["max"] == 54.0


def test_report_seed_twice_and_old_files_without_seeds(tmp_path: Path) -> None:
    report = _load_report()
    a = _result_file(tmp_path / "a.json", [100], [55.0], [])
    b = _result_file(tmp_path / "b.json", [100], [51.0], [])
    with pytest.raises(ValueError, match="seed 100 twice with different scores"):
        report.pooled([a, b])
    again = _result_file(tmp_path / "c.json", [100, 101], [55.0, 52.0], [])  # 100 retraced
    assert [t["seed"] for t in report.pooled([a, again])["sonql"]["c"]["trials"]] == [100, 101]
    old = tmp_path / "old.json"  # written before trials recorded their seed
    res = json.loads(Path(a).read_text())
    del res["sonql"]["c"]["trials"][0]["seed"]
    res["argv"] = ["--seed0", "134"]
    old.write_text(json.dumps(res))
    assert report.pooled([str(old)])["sonql"]["c"]["trials"][0]["seed"] == 134
