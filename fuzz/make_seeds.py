#!/usr/bin/env python3
"""Writes the hand-made corpus seeds of fuzz/seeds/<target>/ in the byte encoding that
crates/test-kit/src/fmi_calls.rs (`Run::op`) reads. Rerun after changing that encoding."""
import os

def inst(s=0, log=0): return [s, 0, log]
def free(s=0): return [s, 3]
def mode(which, s=0): return [s, 5, which, 2]          # 0 enter, 1 exit, 2 terminate, 3 reset
def step(s=0, n=1): return [s, 15, 0, 2, 2] * n        # default step at the current time
def bad_step(s=0): return [s, 15, 5, 2, 2]             # h = -step
def outputs(s=0): return [s, 8, 0, 0, 1, 1, 2]         # fmi2GetReal of every Real output
def state(which, k=0, s=0): return [s, 20, k, which, 1, 1, 2]  # 0 get, 1 set, 2 free, 3 size
def serialize(k=0, s=0): return [s, 23, k, 1, 1, 1]
def deserialize(k=1, s=0, mode=0): return [s, 23, k, 0, 1, mode, 1]
def last_time(s=0): return [s, 25, 3, 1, 1, 2]
def logging_all(s=0): return [s, 26, 0, 1, 2]          # n = 0, on

init = lambda s=0: mode(0, s) + mode(1, s)
seeds = {
    "lifecycle": inst() + init() + step(n=10) + outputs() + last_time() + mode(2) + free(),
    "fmu_states": inst() + init() + step() + state(0, 0) + step(n=3) + state(1, 0) + step()
        + serialize(0) + deserialize(1) + state(1, 1) + step() + outputs() + state(2, 0) + free(),
    "misuse_then_reset": inst() + step() + mode(3) + mode(0) + mode(0) + mode(3) + init()
        + bad_step() + mode(3) + init() + step(n=2) + free(),
    "two_instances": inst(0, 1) + logging_all(0) + inst(1) + init(0) + init(1) + step(0, 3)
        + step(1, 3) + state(0, 0, 0) + state(1, 0, 1) + outputs(1) + free(0) + step(1) + free(1),
    "truncated_state": inst() + init() + step() + state(0, 0) + serialize(0)
        + [0, 23, 1, 0, 1, 2, 40, 0, 0, 0, 1] + deserialize(1, mode=3) + free(),
}
here = os.path.dirname(os.path.abspath(__file__))
for target in ["plant", "controller", "atmosphere"]:
    d = os.path.join(here, "seeds", target)
    os.makedirs(d, exist_ok=True)
    for name, data in seeds.items():
        with open(os.path.join(d, name), "wb") as f:
            f.write(bytes(data))
