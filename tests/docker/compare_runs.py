#!/usr/bin/python3
"""Checks of the compose swarm's outputs (Debian's python3, standard library only).

  compare_runs.py equal REF_DIR RUN_DIR     the compose run equals the in-process run
  compare_runs.py fault RUN_DIR UAV_ID      UAV_ID was lost, its target reassigned, the run completed
  compare_runs.py rejoin RUN_DIR UAV_ID     the same, then UAV_ID's restarted agent rejoined

Prints what it checked; exit 0 when everything holds, 1 otherwise (each failure named).
"""
import csv
import json
import math
import sys

TOL = 1e-9
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def load(path):
    with open(path) as f:
        return json.load(f)


def rows(path):
    """trajectory.csv as a list of dicts (strings)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def close(a, b):
    """The suite's one tolerance rule (tests/support/compare.hpp); a NaN never agrees."""
    return abs(a - b) <= TOL * max(1.0, abs(a), abs(b))


def equal(ref_dir, run_dir):
    ref = load(ref_dir + "/summary.json")
    run = load(run_dir + "/summary.json")
    check(run["status"] == ref["status"] == "completed",
          f"status: compose {run['status']!r}, in-process {ref['status']!r}")
    check(run["mode"] == "lockstep", f"compose run mode {run['mode']!r} is lockstep")
    check(run["ticks"] == ref["ticks"], f"ticks {run['ticks']} == {ref['ticks']}")
    ref_u = {u["id"]: u for u in ref["uavs"]}
    run_u = {u["id"]: u for u in run["uavs"]}
    check(sorted(run_u) == sorted(ref_u), f"uav ids {sorted(run_u)} == {sorted(ref_u)}")
    for uid in sorted(ref_u):
        if uid not in run_u:
            continue
        a, b = run_u[uid], ref_u[uid]
        check(a["final_assignment"] == b["final_assignment"],
              f"uav {uid} final_assignment {a['final_assignment']} == {b['final_assignment']}")
        check(a["assignment_switches"] == b["assignment_switches"],
              f"uav {uid} assignment_switches {a['assignment_switches']} == {b['assignment_switches']}")
        check(a["status"] == b["status"], f"uav {uid} status {a['status']!r} == {b['status']!r}")
        check(close(a["final_error_xy"], b["final_error_xy"]),
              f"uav {uid} final_error_xy {a['final_error_xy']} within {TOL} of {b['final_error_xy']}")
    m_run, m_ref = run["min_pair_distance"], ref["min_pair_distance"]
    check(close(m_run["value"], m_ref["value"]),
          f"min_pair_distance {m_run['value']!r} within {TOL} of {m_ref['value']!r}")
    check(m_run["pair"] == m_ref["pair"] and m_run["t"] == m_ref["t"],
          f"min_pair_distance pair/t {m_run['pair']}@{m_run['t']} == {m_ref['pair']}@{m_ref['t']}")
    check(run["collision"] == ref["collision"], "collision flag equal")
    dist = run.get("distributed", {})
    check(dist.get("assignment_mismatch_ticks") == 0,
          f"distributed.assignment_mismatch_ticks == 0 ({dist.get('assignment_mismatch_ticks')})")
    check(len(dist.get("losses", [])) == 0, f"no losses ({dist.get('losses')})")

    # Every cell of every row of trajectory.csv (numbers to 1e-9, the rest exactly).
    a, b = rows(run_dir + "/trajectory.csv"), rows(ref_dir + "/trajectory.csv")
    check(len(a) == len(b) and len(a) > 0, f"trajectory rows {len(a)} == {len(b)}")
    worst, first_bad = 0.0, None
    for i, (ra, rb) in enumerate(zip(a, b)):
        if ra.keys() != rb.keys():
            first_bad = first_bad or f"row {i}: columns differ"
            continue
        for k in rb:
            x, y = ra[k], rb[k]
            if x == y:
                continue
            try:
                fx, fy = float(x), float(y)
            except ValueError:
                first_bad = first_bad or f"row {i} {k}: {x!r} != {y!r}"
                continue
            d = abs(fx - fy)
            worst = max(worst, d if math.isfinite(d) else math.inf)
            if not close(fx, fy):
                first_bad = first_bad or f"row {i} {k}: {x} != {y}"
    check(first_bad is None, f"trajectory.csv agrees cell by cell to {TOL} (largest difference {worst:g})"
          + ("" if first_bad is None else f"; first: {first_bad}"))


def fault(run_dir, uav, rejoined=False):
    s = load(run_dir + "/summary.json")
    check(s["status"] == "completed_with_faults", f"status {s['status']!r} == 'completed_with_faults'")
    losses = s.get("distributed", {}).get("losses", [])
    check(len(losses) == 1 and losses[0].get("uav") == uav, f"one loss, of uav {uav}: {losses}")
    if not losses:
        return
    loss = losses[0]
    check(loss.get("silent_s", 99) < 5.0,
          f"loss detected {loss.get('silent_s')} s after its last control (< 5 s)")
    print(f"[ measured ] uav {uav} lost at t = {loss.get('t')} s, "
          f"{loss.get('silent_s')} s after its last control")
    check(any(e["uav"] == uav and e["event"] == "lost" for e in s["events"]),
          f"events[] has 'lost' for uav {uav}")
    check(s["distributed"]["assignment_mismatch_ticks"] == 0, "assignment_mismatch_ticks == 0")
    # The target the lost UAV held just before the loss goes to another UAV at the loss tick.
    t_loss = float(loss["t"])
    dt = float(s["dt"])
    by_t = {}
    for r in rows(run_dir + "/trajectory.csv"):
        by_t.setdefault(round(float(r["t"]) / dt), {})[int(r["id"])] = int(r["assigned"])
    k_loss = round(t_loss / dt)
    held = by_t.get(k_loss - 1, {}).get(uav)
    check(held is not None and held != -1, f"uav {uav} held a target before the loss ({held})")
    takers = [i for i, a in by_t.get(k_loss, {}).items() if i != uav and a == held]
    check(len(takers) == 1, f"target {held} reassigned at the loss tick t = {t_loss} to uav {takers}")
    last = max(by_t)
    if not rejoined:
        final_holders = [i for i, a in by_t[last].items() if i != uav and a == held]
        check(len(final_holders) == 1, f"target {held} still covered at the end by uav {final_holders}")
        return
    # A restarted agent flew the vehicle again after the loss: 'rejoined' after 'lost', and at
    # the end every target held by exactly one UAV.
    rejoins = [e for e in s["events"] if e["uav"] == uav and e["event"] == "rejoined"]
    check(len(rejoins) == 1 and float(rejoins[0]["t"]) > t_loss,
          f"one 'rejoined' event of uav {uav} after the loss at t = {t_loss}: {rejoins}")
    if rejoins:
        print(f"[ measured ] uav {uav} rejoined at t = {rejoins[0]['t']} s "
              f"({float(rejoins[0]['t']) - t_loss:.2f} s of simulated time after the loss)")
    held_at_end = [a for a in by_t[last].values() if a != -1]
    check(len(held_at_end) == len(set(held_at_end)), f"no target held twice at the end: {by_t[last]}")
    check(by_t[last].get(uav, -1) != -1 or held in held_at_end,
          f"uav {uav}'s old target {held} still covered at the end: {by_t[last]}")


def main(argv):
    if len(argv) == 4 and argv[1] == "equal":
        equal(argv[2], argv[3])
    elif len(argv) == 4 and argv[1] == "fault":
        fault(argv[2], int(argv[3]))
    elif len(argv) == 4 and argv[1] == "rejoin":
        fault(argv[2], int(argv[3]), rejoined=True)
    else:
        print(__doc__, file=sys.stderr)
        return 2
    print(f"{len(failures)} check(s) failed" if failures else "all checks hold")
    return 1 if failures else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"FAIL cannot read the run outputs: {e!r}")
        sys.exit(1)
