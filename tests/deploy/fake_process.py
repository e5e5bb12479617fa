"""A stand-in for an object process, driven by its arguments (used by the supervisor tests).

    python fake_process.py MODE [SECONDS] [PIDFILE]

MODE ``serve``: print a line, run until SIGTERM, exit 0. ``crash``: exit 3 after SECONDS.
``stubborn``: ignore SIGTERM. ``parent``: start a grandchild (``serve``) whose pid goes to PIDFILE.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time


def main() -> int:
    mode = sys.argv[1]
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
    print(f"fake {mode} up", flush=True)
    if mode == "crash":
        time.sleep(seconds)
        print("fake crashing", flush=True)
        return 3
    if mode == "stubborn":
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    if mode == "parent":
        grandchild = subprocess.Popen([sys.executable, __file__, "serve"])
        with open(sys.argv[3], "w") as out:
            out.write(str(grandchild.pid))
    stop = []
    if mode != "stubborn":
        signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    while not stop:
        time.sleep(0.02)
    print("fake stopping", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
