#!/usr/bin/python3
"""MO-Humanoid-v2 for the PyTorch reference trainer (torch_ref, kept outside this repository).

bench_parity runs this script in place of torch_ref's `mopg_bench.py`: it loads torch_ref's
trainer unchanged, gives it this MO-Humanoid-v2 env instead of its MO-Hopper, and evaluates as
the reference does on this problem (`--eval-episodes` episodes, episode k from a fresh env seeded
seed + k, reset noise, 1000-step limit, mean of the raw objective sums). Every other argument goes
to mopg_bench.py as it is (`--num-envs 8 --gamma 0.99 --total-iters 1220` are the problem's
settings, config/humanoid_v2.yaml).

The physics step is humanoid_shim.c, compiled here with cc on first use; the env does the per-step
numpy work of a gym env: the action is written to ctrl unclipped, reset adds uniform noise of
+-0.01 to every qpos and qvel entry, and the constructor takes one random step as gym's does.

Usage: mo_humanoid.py --torch-dir DIR --xml humanoid.xml [--eval-episodes 6] [mopg_bench.py options]
"""
import argparse
import ctypes
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.environ.get("PGMORL_TORCH_HUMANOID_BUILD", "/tmp/pgmorl_torch_humanoid")
HORIZON = 1000
FRAME_SKIP = 5
RESET_NOISE = 0.01


def _load_shim():
    src = os.path.join(HERE, "humanoid_shim.c")
    so = os.path.join(BUILD, "humanoid_shim.so")
    if not os.path.exists(so) or os.path.getmtime(so) < os.path.getmtime(src):
        os.makedirs(BUILD, exist_ok=True)
        tmp = so + ".%d" % os.getpid()
        subprocess.check_call(["cc", "-O2", "-fPIC", "-shared", "-o", tmp, src, "-lmujoco"])
        os.replace(tmp, so)
    lib = ctypes.CDLL(so)
    vp, dp, ip = ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)
    lib.hum_new.restype = vp
    lib.hum_new.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_int]
    lib.hum_free.argtypes = [vp]
    lib.hum_dims.argtypes = [vp, ip, dp]
    lib.hum_ctrlrange.argtypes = [vp, dp, dp]
    lib.hum_initial_state.argtypes = [vp, dp, dp]
    lib.hum_reset.argtypes = [vp, dp, dp, dp]
    lib.hum_step.restype = ctypes.c_int
    lib.hum_step.argtypes = [vp, dp, ctypes.c_int, dp, dp]
    return lib


_LIB = None


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class MOHumanoid:
    def __init__(self, xml_path, obj_dim=2, seed=0):
        global _LIB
        if obj_dim != 2:
            raise ValueError("MO-Humanoid-v2 has 2 objectives, not %d" % obj_dim)
        if _LIB is None:
            _LIB = _load_shim()
        err = ctypes.create_string_buffer(1000)
        self._h = _LIB.hum_new(xml_path.encode(), err, len(err))
        if not self._h:
            raise RuntimeError("cannot load %s: %s" % (xml_path, err.value.decode()))
        dims = (ctypes.c_int * 5)()
        ts = ctypes.c_double()
        _LIB.hum_dims(self._h, dims, ctypes.byref(ts))
        self.nq, self.nv, self.act_dim, self.nbody, self.obs_dim = list(dims)
        self.obj_dim = 2
        self.dt = ts.value * FRAME_SKIP
        self.act_low, self.act_high = np.zeros(self.act_dim), np.zeros(self.act_dim)
        _LIB.hum_ctrlrange(self._h, _ptr(self.act_low), _ptr(self.act_high))
        self.init_qpos, self.init_qvel = np.zeros(self.nq), np.zeros(self.nv)
        _LIB.hum_initial_state(self._h, _ptr(self.init_qpos), _ptr(self.init_qvel))
        self._obs = np.zeros(self.obs_dim)
        self.np_random = np.random.RandomState(seed)
        self.step(self.np_random.uniform(self.act_low, self.act_high))   # as gym's constructor

    def __del__(self):
        if getattr(self, "_h", None) and _LIB is not None:
            _LIB.hum_free(self._h)
            self._h = None

    def reset(self):
        c = RESET_NOISE
        qpos = self.init_qpos + self.np_random.uniform(low=-c, high=c, size=self.nq)
        qvel = self.init_qvel + self.np_random.uniform(low=-c, high=c, size=self.nv)
        _LIB.hum_reset(self._h, _ptr(qpos), _ptr(qvel), _ptr(self._obs))
        return self._obs.copy()

    def step(self, a):
        a = np.ascontiguousarray(a, dtype=np.float64)
        obj = np.zeros(2)
        done = bool(_LIB.hum_step(self._h, _ptr(a), FRAME_SKIP, _ptr(self._obs), _ptr(obj)))
        return self._obs.copy(), 0.0, done, {"obj": obj}


def main():
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("--torch-dir", required=True)
    p.add_argument("--eval-episodes", type=int, default=6)
    ours, rest = p.parse_known_args()
    if ours.eval_episodes < 1:
        sys.exit("mo_humanoid.py: --eval-episodes must be >= 1")
    if not os.path.exists(os.path.join(ours.torch_dir, "mopg_bench.py")):
        sys.exit("mo_humanoid.py: no mopg_bench.py in %s" % ours.torch_dir)
    sys.path.insert(0, ours.torch_dir)
    import torch  # noqa: E402
    import mo_hopper  # noqa: E402
    import mopg_bench  # noqa: E402

    def make_env(xml_path, obj_dim, seed):
        return mo_hopper.TimeLimitEnv(MOHumanoid(xml_path, obj_dim, seed), HORIZON)

    def evaluate(xml, m, ac, ob_rms, seed):
        total, steps = np.zeros(m), 0
        dtype = torch.get_default_dtype()
        for k in range(ours.eval_episodes):
            env = make_env(xml, m, seed + k)
            objs = np.zeros(m)
            with torch.no_grad():
                ob, done = env.reset(), False
                while not done:
                    ob = np.clip((ob - ob_rms.mean) / np.sqrt(ob_rms.var + 1e-8), -10.0, 10.0)
                    _, action, _ = ac.act(torch.as_tensor(ob, dtype=dtype).unsqueeze(0), deterministic=True)
                    ob, _, done, info = env.step(action.numpy()[0])
                    objs += info["obj"]
                    steps += 1
            total += objs
        return total / ours.eval_episodes, steps

    mopg_bench.make_env = make_env
    mopg_bench.evaluate = evaluate
    sys.argv = [os.path.join(ours.torch_dir, "mopg_bench.py")] + rest
    mopg_bench.main()


if __name__ == "__main__":
    main()
