#!/usr/bin/env python3
"""Physics steps per second of python `mujoco` on one core, for scripts/bench-engines.

    rollout_bench.py MODEL.xml [--seconds S]

Loads MODEL.xml, then times two loops of the same open-loop gait-like controls (each
actuator a 1 Hz sinusoid over 80 % of its control range, phases from a fixed seed): a plain
Python loop of `mujoco.mj_step` (setting `data.ctrl` each step), and `mujoco.rollout` with
the controls precomputed (one trajectory, one thread). Prints one JSON object:
{"mujoco": version, "python_loop_steps_per_s": …, "rollout_steps_per_s": …}.
"""

import argparse
import json
import time

import mujoco
import numpy as np
from mujoco import rollout


def controls(model, nstep):
    rng = np.random.default_rng(7)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    t = np.arange(nstep)[:, None] * model.opt.timestep
    phase = rng.uniform(0, 2 * np.pi, model.nu)[None, :]
    return mid + 0.8 * half * np.sin(2 * np.pi * t + phase)


def python_loop(model, data, ctrl, seconds):
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        mujoco.mj_resetData(model, data)
        for row in ctrl:
            data.ctrl[:] = row
            mujoco.mj_step(model, data)
        steps += len(ctrl)
    return steps / (time.perf_counter() - start)


def rollout_loop(model, data, ctrl, seconds):
    mujoco.mj_resetData(model, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    control = ctrl[None, :, :]
    rollout.rollout(model, data, state, control)  # warm-up (allocations)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        rollout.rollout(model, data, state, control)
        steps += len(ctrl)
    return steps / (time.perf_counter() - start)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("model")
    p.add_argument("--seconds", type=float, default=10.0)
    args = p.parse_args()
    model = mujoco.MjModel.from_xml_path(args.model)
    data = mujoco.MjData(model)
    ctrl = controls(model, 640 * 3)  # three 5 s evaluations at 1/128 s
    print(json.dumps({
        "mujoco": mujoco.__version__,
        "python_loop_steps_per_s": python_loop(model, data, ctrl, args.seconds),
        "rollout_steps_per_s": rollout_loop(model, data, ctrl, args.seconds),
    }))


if __name__ == "__main__":
    main()
