"""``python -m simulator``: warm the compiled kernels, print or write the simulator's defaults.

python -m simulator                      # compile/load the numba kernels (first start ~7 s CPU)
python -m simulator --params             # the default SimulatorParams as JSON
python -m simulator --cameras DIR        # write the TRUE forward.json / downward.json there
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from simulator.camera_model import default_downward_camera, default_forward_camera
from simulator.params import SimulatorParams
from simulator.world import Simulator


def main() -> None:
    parser = argparse.ArgumentParser(
        prog="python -m simulator", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--params", action="store_true", help="print the default parameters")
    parser.add_argument("--cameras", type=Path, help="write the true camera files to this folder")
    args = parser.parse_args()
    if args.params:
        print(SimulatorParams().model_dump_json(indent=2))
        return
    if args.cameras:
        args.cameras.mkdir(parents=True, exist_ok=True)
        for cam in (default_forward_camera(), default_downward_camera()):
            cam.save(args.cameras / f"{cam.name}.json")
            print(f"wrote {args.cameras / (cam.name + '.json')}")
        return
    t0 = time.perf_counter()
    sim = Simulator()
    sim.step()
    sim.render_forward()
    sim.render_downward()
    print(f"simulator ready: kernels compiled or loaded in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
