"""Checks that the checked-in models compile and stand in a newer MuJoCo (>= 3).

Run by `scripts/check-mujoco3`, which sets up a venv with the `mujoco` Python package.
For every models/robot*.xml: load it, check the actuator count and the time step, then
simulate 10 s (1280 steps) with all controls at 0 and check that the body named `torso`
stays within 10 degrees of vertical and within 1 cm of its initial height (the models
place the torso 2 mm above its standing height). Prints one line per robot and exits
non-zero when any check fails.
"""

import glob
import math
import os
import sys

import mujoco

EXPECTED_NU = {"robot2": 6, "robot3": 9, "robot4": 10, "robot5": 14}
TIMESTEP = 1.0 / 128.0
STEPS = 1280  # 10 s at 1/128 s
MAX_TILT_DEG = 10.0
MAX_HEIGHT_CHANGE_M = 0.01


def check(path):
    """Returns (line, ok) for one model file."""
    name = os.path.splitext(os.path.basename(path))[0]
    problems = []
    try:
        model = mujoco.MjModel.from_xml_path(path)
    except Exception as e:  # MuJoCo raises ValueError on XML or compile errors
        return f"{name}: FAIL: does not load: {e}", False

    expected_nu = EXPECTED_NU.get(name)
    if expected_nu is None:
        problems.append("no expected actuator count for this robot name")
    elif model.nu != expected_nu:
        problems.append(f"nu = {model.nu}, expected {expected_nu}")
    if model.opt.timestep != TIMESTEP:
        problems.append(f"timestep = {model.opt.timestep}, expected {TIMESTEP}")

    torso = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "torso")
    if torso < 0:
        problems.append("no body named torso")
        return f"{name}: FAIL: " + "; ".join(problems), False

    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    z0 = float(data.xpos[torso][2])
    max_tilt = 0.0
    max_dz = 0.0
    for _ in range(STEPS):
        data.ctrl[:] = 0.0
        mujoco.mj_step(model, data)
        # Body z axis in world coordinates is the third column of the row-major xmat;
        # its z component is the cosine of the tilt from vertical.
        up_z = max(-1.0, min(1.0, float(data.xmat[torso][8])))
        max_tilt = max(max_tilt, math.degrees(math.acos(up_z)))
        max_dz = max(max_dz, abs(float(data.xpos[torso][2]) - z0))
    z_end = float(data.xpos[torso][2])

    bad_qacc = int(data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)
    if bad_qacc:
        problems.append(f"{bad_qacc} BADQACC warning(s): simulation unstable")
    if not all(math.isfinite(v) for v in data.qpos):
        problems.append("non-finite state")
    if not max_tilt <= MAX_TILT_DEG:
        problems.append(f"tilt {max_tilt:.2f} deg > {MAX_TILT_DEG} deg")
    if not max_dz <= MAX_HEIGHT_CHANGE_M:
        problems.append(f"height change {max_dz * 1000:.2f} mm > {MAX_HEIGHT_CHANGE_M * 1000:.0f} mm")

    line = (
        f"{name}: MuJoCo {mujoco.__version__}: nu={model.nu} timestep={model.opt.timestep:g} "
        f"torso z0={z0:.4f} m z(10 s)={z_end:.4f} m max|dz|={max_dz * 1000:.2f} mm "
        f"max tilt={max_tilt:.2f} deg"
    )
    if problems:
        return f"{line}: FAIL: " + "; ".join(problems), False
    return f"{line}: ok", True


def main(argv):
    models_dir = argv[1] if len(argv) > 1 else "models"
    paths = sorted(glob.glob(os.path.join(models_dir, "robot*.xml")))
    if not paths:
        print(f"check-mujoco3: FAIL: no robot*.xml under {models_dir}")
        return 1
    failures = 0
    for path in paths:
        line, ok = check(path)
        print(line, flush=True)
        failures += 0 if ok else 1
    if failures:
        print(f"check-mujoco3: {failures} of {len(paths)} robots FAILED in MuJoCo {mujoco.__version__}")
        return 1
    print(f"check-mujoco3: all {len(paths)} robots load and stand in MuJoCo {mujoco.__version__}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
