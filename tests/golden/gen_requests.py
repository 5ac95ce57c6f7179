#!/usr/bin/env python3
"""Random solve requests (JSON lines) for the before/after answer check.

    gen_requests.py [COUNT] [SEED] > requests.jsonl

Covers every model and integrator, damping, oblique and multi-bay scenes,
physical (SI) input and short histories; some requests are out of range on
purpose (their error answers are compared too).  Deterministic for a seed.
"""
import json
import random
import sys


def params(rng):
    p = {"m": round(10 ** rng.uniform(-0.5, 2.5), rng.choice([1, 3, 6, 12])),
         "v": round(10 ** rng.uniform(-1.3, 1.0), rng.choice([2, 4, 9])),
         "e": rng.choice([0, 0.001, 0.01, 0.05, round(rng.uniform(0, 0.1), 5)])}
    p["alpha"] = rng.choice([0, 0, 0.01, 0.05, round(rng.uniform(0, 0.2), 4)])
    if rng.random() < 0.2:
        p["N"] = rng.choice([1, 2, 3, 5])
    if rng.random() < 0.1:
        p["m"] = rng.choice([-1, 0, 1e9])  # out of range: an error answer
    return p


def request(rng):
    model = rng.choice(["first_order"] * 5 + ["linear", "auto", "auto", "fe"])
    r = {"model": model}
    opt = {"history": rng.choice([0, 0, 0, 2, 7, 40])}
    if rng.random() < 0.1:
        del opt["history"]  # the default 400 samples
    if model == "fe":
        p = params(rng)
        p["m"] = abs(p["m"]) or 6
        p["m"] = min(p["m"], 30)
        p["v"] = min(p["v"], 3)
        p["eps_E"] = rng.choice([1e-4, 1e-3, 5e-3])
        p["N"] = 1
        r["params"] = p
        opt["fe_elements"] = rng.choice([2, 4, 6])
    elif rng.random() < 0.15:
        r["physical"] = {"E": 70e9, "rho": 2700, "A": 1e-4, "r": round(rng.uniform(0.005, 0.02), 4),
                         "L": rng.choice([0.5, 1, 2]), "N": 1, "mass": round(rng.uniform(0.1, 50), 3),
                         "v0": round(rng.uniform(0.5, 20), 2), "angle_deg": rng.choice([0, 1, 10]),
                         "imperfection": 1e-4}
    else:
        r["params"] = params(rng)
        if model == "auto" and rng.random() < 0.5:
            r["params"]["eps_E"] = rng.choice([1e-4, 1e-3])
    if model == "first_order":
        opt["integrator"] = rng.choice(["rk4", "rk4", "explicit", "paper", "adaptive"])
        if opt["integrator"] == "paper":
            opt["step"] = 0.01
        if rng.random() < 0.2:
            opt["damping"] = {"zeta_u": round(rng.uniform(0, 0.3), 3), "zeta_f": round(rng.uniform(0, 0.3), 3)}
    if model in ("auto",) and rng.random() < 0.3:
        opt["tolerance"] = rng.choice([0.05, 0.01, 1e-3])
    r["options"] = opt
    return r


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    rng = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 10)
    for _ in range(count):
        print(json.dumps(request(rng), separators=(",", ":")))


if __name__ == "__main__":
    main()
