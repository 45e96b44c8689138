"""The compiled FK paths: warm up once, then single configurations in a loop and big batches in chunks.

Needs numba (pip install "kinetree[fast]"); without it every call below takes the exact numpy reference.
"""

import sys
import time

import numpy as np

import kinetree
from kinetree.fk import warm_up

robot = kinetree.load("scara")
try:
    t = time.perf_counter()
    warm_up(robot)  # all links
    warm_up(robot, "tool")
    print(f"compiled kernels ready in {time.perf_counter() - t:.2f} s "
          "(compiled the first time on a machine, then loaded from the disk cache)")
except kinetree.KinetreeError as e:
    print(f"{e}: the numpy reference serves every call")

# a control loop: one configuration at a time, the tool's pose written into one preallocated array
q = robot.neutral_configuration()
T_base_tool = np.empty((4, 4))
n = 20_000
t = time.perf_counter()
for k in range(n):
    q[0] = 1e-4 * k
    robot.fk(q, "tool", out=T_base_tool)
print(f"one configuration: {(time.perf_counter() - t) / n * 1e6:.1f} µs a call, "
      f"last tool position {T_base_tool[:3, 3].round(4)}")

# a big batch in chunks, every link into one preallocated buffer (no fresh gigabytes to fault in)
qs = robot.random_configuration(np.random.default_rng(1), (200_000,))
buffer = np.empty((50_000, len(robot.link_names), 4, 4))
tool = robot.link_index("tool")
reach = 0.0
t = time.perf_counter()
for chunk in np.array_split(qs, 4):
    Ts_base_link = robot.fk(chunk, out=buffer[: len(chunk)])
    reach = max(reach, float(np.hypot(Ts_base_link[:, tool, 0, 3], Ts_base_link[:, tool, 1, 3]).max()))
print(f"{len(qs)} configurations, all links: {(time.perf_counter() - t) / len(qs) * 1e9:.0f} ns each; "
      f"reach {reach:.4f} m (l1 + l2 = 0.65 m)")

# every compiled result equals the exact reference
err = float(np.abs(robot.fk(qs[:500]) - robot.fk(qs[:500], method="reference")).max())
err = max(err, float(np.abs(robot.fk(qs[0], "tool") - robot.fk(qs[0], "tool", method="reference")).max()))
print(f"max |compiled - reference| = {err:.1e}")
sys.exit(0 if err <= 1e-12 and reach <= 0.65 + 1e-12 else 1)
