"""Save an SVG screenshot of each console panel (docs/console.md).

    python docs/console/make_screenshots.py deployments/uris.yaml --base-port 27447

joins a running system (here: `o2ca2 launch deployments/uris.yaml --base-port 27447`), drives the
robot forward for a few seconds on the teleoperation panel, and writes docs/console/*.svg.
"""

from __future__ import annotations

import argparse
import asyncio
from pathlib import Path

from o2ca2.console.app import ConsoleApp
from o2ca2.console.backend import Backend
from o2ca2.console.connection import add_connection_arguments, config_from_args
from o2ca2.runtime.system import System

OUT = Path(__file__).parent


async def shoot(app: ConsoleApp) -> None:
    async with app.run_test(size=(160, 45)) as pilot:
        await pilot.pause(6.0)
        app.save_screenshot("objects.svg", str(OUT))
        await pilot.press("2")
        await pilot.pause(1.5)
        app.save_screenshot("control.svg", str(OUT))
        await pilot.press("down", "down", "e")  # enable a controller: the confirmation
        await pilot.pause(1.0)
        app.save_screenshot("confirm.svg", str(OUT))
        await pilot.press("n")
        await pilot.press("3")
        for _ in range(40):
            await pilot.press("w")
            await pilot.pause(0.1)
        app.save_screenshot("teleop.svg", str(OUT))
        await pilot.press("4")
        for _ in range(20):
            await pilot.press("w")  # the monitor panel ignores these: the robot coasts
            await pilot.pause(0.2)
        app.save_screenshot("monitor.svg", str(OUT))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    add_connection_arguments(parser, deployment=True)
    args = parser.parse_args()
    with System(config_from_args(args), configure_clock=False) as system:
        asyncio.run(shoot(ConsoleApp(Backend(system))))


if __name__ == "__main__":
    main()
