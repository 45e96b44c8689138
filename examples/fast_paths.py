"""The compiled engine: compile once (nothing is compiled at run time: the native core was built by
pip install), then single configurations in a loop and big batches in chunks.

Where the native core is missing (a source tree never built), `kinetree.compile` says so and `robot.fk`
takes the exact numpy reference for every call.
"""

import sys
import time

import numpy as np

import kinetree

robot = kinetree.load("scara")
try:
    t = time.perf_counter()
    tool = kinetree.compile(robot, "tool")  # the object a control loop holds
    every_link = kinetree.compile(robot)
    print(f"{tool}\n{every_link}\nready in {(time.perf_counter() - t) * 1e3:.2f} ms (no compilation at run time)")
except kinetree.KinetreeError as e:
    print(f"{e}: robot.fk takes the numpy reference for every call")
    sys.exit(0)

# a control loop: one configuration at a time, the tool's pose written into one preallocated array
q = robot.neutral_configuration()
T_base_tool = np.empty((4, 4))
n = 20_000
t = time.perf_counter()
for k in range(n):
    q[0] = 1e-4 * k
    tool.fk(q, T_base_tool)
print(f"one configuration: {(time.perf_counter() - t) / n * 1e6:.2f} µs a call, "
      f"last tool position {T_base_tool[:3, 3].round(4)}")

# a big batch in chunks, every link into one preallocated buffer (no fresh gigabytes to fault in)
qs = robot.random_configuration(np.random.default_rng(1), (200_000,))
size = 50_000
buffer = np.empty((size, len(robot.link_names), 4, 4))
i_tool = robot.link_index("tool")
reach = 0.0
t = time.perf_counter()
for start in range(0, len(qs), size):  # the last chunk may be shorter
    chunk = qs[start : start + size]
    Ts_base_link = every_link.fk(chunk, buffer[: len(chunk)])
    reach = max(reach, float(np.hypot(Ts_base_link[:, i_tool, 0, 3], Ts_base_link[:, i_tool, 1, 3]).max()))
print(f"{len(qs)} configurations, all links: {(time.perf_counter() - t) / len(qs) * 1e9:.0f} ns each; "
      f"reach {reach:.4f} m (l1 + l2 = 0.65 m)")

# every compiled result equals the exact reference
err = float(np.abs(every_link.fk(qs[:500]) - robot.fk(qs[:500], method="reference")).max())
err = max(err, float(np.abs(tool.fk(qs[0]) - robot.fk(qs[0], "tool", method="reference")).max()))
err = max(err, float(np.abs(robot.fk(qs[:500]) - robot.fk(qs[:500], method="reference")).max()))
print(f"max |compiled - reference| = {err:.1e}")
sys.exit(0 if err <= 1e-12 and reach <= 0.65 + 1e-12 else 1)
