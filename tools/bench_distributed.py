#!/usr/bin/env python3
"""Distributed benchmarks of dds-swarm (BENCHMARKS.md "Distributed"), Python stdlib only.

For each N, interleaved and repeated (--rounds), every run on its own DDS domain:
  replay      build/bench/bare_pattern run --scenario bench/scenarios/lattice_N.yaml --status-mesh
              (the lockstep message pattern of that very run, no maths: the same rows, the same
              poses to the same agents, the same Pose re-addressing at the same ticks)
  bare        build/bench/bare_pattern run --pose-peers grid:C (every Pose to every agent, each
              waits for its 8 lattice neighbours': the all-to-all baseline)
  lockstep    build/swarm run bench/scenarios/lattice_N.yaml        (sim + N agent processes)
  in-process  build/swarm run bench/scenarios/lattice_N.yaml --in-process
and prints ticks/s, tick latency p50/p99 and the ratios of each round (same round = same
machine load). While a run goes, /proc/<pid>/status (VmRSS, VmHWM, Threads) of every process
it started is sampled, and the UDP counters of /proc/net/snmp are read before and after.

Sections (--sections, comma-separated):
  lockstep   the three programs above for --ns
  realtime   swarm run --mode realtime for --ns: missed-deadline fraction (summary.json)
  join       time until all matched (sim join_s) for --join-ns, `swarm run` and bare_pattern
  variants   bare_pattern for N = --variants-n with one change each (AgentStatus readers,
             neighbour-only poses as swarm-agent addresses them (the replay of lattice_N), SHM,
             peer range): what each costs or buys
  discovery  bare_pattern N = --discovery-n with --dds-max-participants / --dds-shm variants:
             time until all matched, CPU seconds and UDP datagrams until then
             (spawn_direct() starts swarm-sim + swarm-agent the same way, for experiments)

    tools/bench_distributed.py                       # lockstep + realtime, N = 3 10 30, 3 rounds
    tools/bench_distributed.py --sections join --join-ns 10,30,60
    tools/bench_distributed.py --sections discovery --discovery-n 60

Every wait is bounded (--timeout per run); only processes this script started are signalled,
by PID. Exit status: 0 ok, 1 a run failed, 2 bad arguments.
"""
import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLK_TCK = os.sysconf("SC_CLK_TCK")


class RunFailed(Exception):
    pass


# ---- /proc ----------------------------------------------------------------------------------

def read_status(pid):
    """VmRSS, VmHWM [KiB] and Threads of a pid, or None if it is gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            text = f.read()
    except OSError:
        return None
    out = {}
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key in ("VmRSS", "VmHWM"):
            out[key] = int(value.split()[0])
        elif key == "Threads":
            out[key] = int(value)
    return out if "VmRSS" in out else None


def read_stat(pid):
    """(ppid, utime + stime [s]) or None."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            text = f.read()
    except OSError:
        return None
    fields = text[text.rfind(")") + 2:].split()
    return int(fields[1]), (int(fields[11]) + int(fields[12])) / CLK_TCK


def read_cmdline(pid):
    try:
        with open("/proc/%d/cmdline" % pid, "rb") as f:
            return [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
    except OSError:
        return []


def descendants(root):
    """Pids of every live descendant of root (root included)."""
    children = {}
    for name in os.listdir("/proc"):
        # Children get higher pids than their parent (barring pid wrap-around): skipping the
        # older processes keeps a scan cheap on a busy machine.
        if not name.isdigit() or int(name) < root:
            continue
        st = read_stat(int(name))
        if st is not None:
            children.setdefault(st[0], []).append(int(name))
    out, todo = [], [root]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(children.get(p, []))
    return out


def udp_counters():
    """Udp counters of this network namespace (/proc/net/snmp)."""
    with open("/proc/net/snmp") as f:
        lines = [l.split() for l in f if l.startswith("Udp:")]
    return {k: int(v) for k, v in zip(lines[0][1:], lines[1][1:])}


def classify(cmd):
    exe = os.path.basename(cmd[0]) if cmd else "?"
    if exe == "bare_pattern" and len(cmd) > 1:
        return "bare-" + cmd[1]  # bare-run / bare-sim / bare-agent
    return exe  # swarm / swarm-sim / swarm-agent


class Sampler(threading.Thread):
    """Samples /proc of root's process tree every `period` s until stop()."""

    def __init__(self, root, period=0.1):
        """root: a pid (its whole tree is sampled) or a callable returning the pids."""
        super().__init__(daemon=True)
        self.root, self.period = root, period
        self.procs = {}     # pid -> {kind, rss_max, hwm, threads_max, cpu}
        # (t, total cpu of the tree [s], udp counters); the first entry: before it started
        self.timeline = [(0.0, 0.0, udp_counters())]
        self._halt = threading.Event()
        self.t0 = time.monotonic()

    def sample(self):
        pids = self.root() if callable(self.root) else descendants(self.root)
        for pid in pids:
            st, stat = read_status(pid), read_stat(pid)
            if st is None or stat is None:
                continue
            p = self.procs.get(pid)
            if p is None:
                p = self.procs[pid] = {"kind": classify(read_cmdline(pid)), "rss_max": 0, "hwm": 0,
                                       "threads_max": 0, "cpu": 0.0}
            p["rss_max"] = max(p["rss_max"], st["VmRSS"])
            p["hwm"] = max(p["hwm"], st.get("VmHWM", 0))
            p["threads_max"] = max(p["threads_max"], st.get("Threads", 0))
            p["cpu"] = stat[1]
        # CPU of processes that have exited since stays at its last sample.
        total = sum(p["cpu"] for p in self.procs.values())
        self.timeline.append((time.monotonic() - self.t0, total, udp_counters()))

    def run(self):
        while not self._halt.is_set():
            self.sample()
            self._halt.wait(self.period)

    def stop(self):
        self._halt.set()
        self.join()

    def by_kind(self, kind):
        return [p for p in self.procs.values() if p["kind"] == kind]

    def at(self, t):
        """(cpu, udp) of the first sample at or after t seconds (else the last)."""
        for s in self.timeline:
            if s[0] >= t:
                return s
        return self.timeline[-1]


# ---- running one program ---------------------------------------------------------------------

def run_cmd(cmd, timeout, log_path, sample=True):
    """Runs cmd (own process group), samples it, returns (stdout, stderr text, sampler)."""
    os.makedirs(os.path.dirname(log_path), exist_ok=True)
    udp0 = udp_counters()
    with open(log_path, "w") as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=err, cwd=ROOT,
                                start_new_session=True)
        sampler = Sampler(proc.pid) if sample else None
        if sampler:
            sampler.start()
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGTERM)  # the program stops and reaps its own children
            try:
                proc.communicate(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.communicate()
            raise RunFailed("%s: timed out after %.0f s (log %s)" % (cmd[0], timeout, log_path))
        finally:
            if sampler:
                sampler.stop()
    udp1 = udp_counters()
    with open(log_path) as f:
        err_text = f.read()
    if proc.returncode != 0:
        raise RunFailed("%s exited %d; log %s:\n%s" % (" ".join(cmd), proc.returncode, log_path,
                                                        "\n".join(err_text.splitlines()[-8:])))
    if sampler:
        sampler.udp = {k: udp1[k] - udp0[k] for k in udp0}
    return out.decode(), err_text, sampler


FAILURES = []  # runs that failed and were repeated once (printed at the end)


def attempt(doms, run):
    """run(domain); a failed run is repeated once on a new domain, and the failure recorded."""
    try:
        return run(doms.take())
    except RunFailed as e:
        FAILURES.append(str(e))
        print("run failed, repeating it once: %s" % e, file=sys.stderr, flush=True)
        return run(doms.take())


class Domains:
    def __init__(self, base):
        self.next = base

    def take(self):
        d = self.next
        self.next = self.next + 1 if self.next < 99 else 43
        return d


def scenario_path(n):
    p = os.path.join(ROOT, "bench", "scenarios", "lattice_%d.yaml" % n)
    if not os.path.exists(p):
        raise RunFailed("no benchmark scenario %s (bench/scenarios/make_lattice.py)" % p)
    return p


GRID_COLUMNS = {3: 3, 10: 5, 30: 6, 60: 10}  # as bench/scenarios/make_lattice.py


def ticks_of(path):
    """t_end / dt + 1 of a lattice scenario (both keys are in its params)."""
    dt = t_end = None
    with open(path) as f:
        for line in f:
            key, _, rest = line.strip().partition(":")
            if key == "dt":
                dt = float(rest.split("#")[0])
            elif key == "t_end":
                t_end = float(rest.split("#")[0])
    return int(round(t_end / dt)) + 1


def run_bare(a, n, domain, tag, fanout=None, ticks=None, extra=(), replay=False, status_mesh=True):
    """bare_pattern run: replay=True replays lattice_N's pose traffic (--scenario, with
    --status-mesh unless status_mesh=False), else every Pose to every agent, each waiting for
    the fan-out `fanout` (default: the lattice's 8 neighbours)."""
    if replay:
        cmd = [a.bare, "run", "--scenario", scenario_path(n)] + (["--status-mesh"] if status_mesh else [])
    else:
        cmd = [a.bare, "run", "--n", str(n), "--ticks", str(ticks or ticks_of(scenario_path(n))),
               "--pose-peers", fanout or "grid:%d" % GRID_COLUMNS[n]]
    cmd += ["--domain", str(domain), "--timeout", str(a.timeout),
            "--logs", os.path.join(a.out, "logs", tag)] + list(extra)
    out, err, s = run_cmd(cmd, a.timeout + 30, os.path.join(a.out, "logs", tag + ".log"))
    r = json.loads(out)
    r["exit_warnings"] = [l for l in err.splitlines() if "warning:" in l]
    r["sampler"] = s
    r["udp_datagrams_per_tick"], r["cpu_ms_per_tick"] = mid_run_rates(r)
    return r


def run_swarm(a, n, domain, tag, mode="lockstep", sets=()):
    out_dir = os.path.join(a.out, tag)
    cmd = [a.swarm, "run", scenario_path(n), "--out", out_dir, "--domain", str(domain),
           "--quiet", "--join-timeout", str(a.join_timeout)]
    for x in sets:
        cmd += ["--set", x]
    if mode != "lockstep":
        cmd += ["--mode", mode]
    _, err, s = run_cmd(cmd, a.timeout, os.path.join(a.out, "logs", tag + ".log"))
    with open(os.path.join(out_dir, "summary.json")) as f:
        d = json.load(f)["distributed"]
    d["exit_warnings"] = [l for l in err.splitlines() if "warning:" in l]
    d["sampler"] = s
    d["udp_datagrams_per_tick"], d["cpu_ms_per_tick"] = mid_run_rates(d)
    return d


def run_in_process(a, n, tag):
    out_dir = os.path.join(a.out, tag)
    cmd = [a.swarm, "run", scenario_path(n), "--out", out_dir, "--in-process"]
    _, err, _ = run_cmd(cmd, a.timeout, os.path.join(a.out, "logs", tag + ".log"), sample=False)
    # Last progress line: "[swarm] t = ... tick K / K, R ticks/s"
    lines = [l for l in err.splitlines() if l.startswith("[swarm] t =")]
    if not lines:
        raise RunFailed("no progress line from the in-process run (%s)" % tag)
    return {"ticks_per_s": float(lines[-1].split(",")[-1].split()[0])}


# ---- formatting ------------------------------------------------------------------------------

def mid_run_rates(run):
    """(UDP datagrams sent, CPU ms of all processes) per tick, from the rates over the middle
    80 % of the ticking phase (discovery and teardown excluded). Datagrams are exact only in
    a network namespace of its own (e.g. under netsandbox): /proc/net/snmp counts the whole
    namespace."""
    s = run.get("sampler")
    if s is None or len(s.timeline) < 3:
        return float("nan"), float("nan")
    start = run["join_s"] + 0.15
    t1, t2 = start + 0.1 * run["wall_s"], start + 0.9 * run["wall_s"]
    a, b = s.at(t1), s.at(t2)
    if b[0] <= a[0]:
        return float("nan"), float("nan")
    ticks = (b[0] - a[0]) * run["ticks_per_s"]
    return ((b[2]["OutDatagrams"] - a[2]["OutDatagrams"]) / ticks, (b[1] - a[1]) * 1e3 / ticks)


def med(values):
    return statistics.median(values) if values else float("nan")


def table(rows, header):
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows)]
    line = lambda r: "| " + " | ".join(str(x).rjust(w) for x, w in zip(r, widths)) + " |"
    print(line(header))
    print("|" + "|".join("-" * (w + 1) + ":" for w in widths) + "|")
    for r in rows:
        print(line(r))
    print()


def mib(kib):
    return kib / 1024.0


def process_stats(samplers, kind):
    procs = [p for s in samplers for p in s.by_kind(kind)]
    if not procs:
        return None
    hwm = [mib(p["hwm"]) for p in procs]
    thr = [p["threads_max"] for p in procs]
    return {"count": len(procs), "hwm_med": med(hwm), "hwm_max": max(hwm),
            "rss_max": max(mib(p["rss_max"]) for p in procs), "thr_med": med(thr), "thr_max": max(thr)}


# ---- sections --------------------------------------------------------------------------------

def section_lockstep(a, doms, results):
    runs = {n: {"replay": [], "bare": [], "dist": [], "inproc": []} for n in a.ns}
    for r in range(1, a.rounds + 1):
        for n in a.ns:
            tag = "r%d_n%d" % (r, n)
            p = attempt(doms, lambda dom: run_bare(a, n, dom, tag + "_replay", replay=True))
            d = attempt(doms, lambda dom: run_swarm(a, n, dom, tag + "_lockstep"))
            i = run_in_process(a, n, tag + "_inproc")
            b = attempt(doms, lambda dom: run_bare(a, n, dom, tag + "_bare"))
            for k, x in (("replay", p), ("bare", b), ("dist", d), ("inproc", i)):
                runs[n][k].append(x)
            print("round %d N=%d: replay %.0f ticks/s (p50 %.2f ms), lockstep %.0f ticks/s (p50 %.2f ms), "
                  "in-process %.0f ticks/s, bare all-to-all %.0f ticks/s"
                  % (r, n, p["ticks_per_s"], p["tick_latency_ms"]["p50"], d["ticks_per_s"],
                     d["tick_latency_ms"]["p50"], i["ticks_per_s"], b["ticks_per_s"]),
                  file=sys.stderr, flush=True)
    lat = lambda x: "%.2f / %.2f" % (x["tick_latency_ms"]["p50"], x["tick_latency_ms"]["p99"])
    print("### Lockstep: ticks/s and tick latency, per round (same round = same load)\n")
    rows = []
    for n in a.ns:
        R = runs[n]
        for r, (p, d, i, b) in enumerate(zip(R["replay"], R["dist"], R["inproc"], R["bare"]), 1):
            rows.append([n, r, "%.0f" % p["ticks_per_s"], lat(p), "%.0f" % d["ticks_per_s"], lat(d),
                         "%.2f" % (p["ticks_per_s"] / d["ticks_per_s"]),
                         "%.2f" % (d["tick_latency_ms"]["p50"] / p["tick_latency_ms"]["p50"]),
                         "%.0f" % i["ticks_per_s"], "%.0f" % (i["ticks_per_s"] / d["ticks_per_s"]),
                         "%.0f (%s)" % (b["ticks_per_s"], lat(b)),
                         "%.2f" % (b["ticks_per_s"] / d["ticks_per_s"]),
                         "%.0f / %.0f" % (p["udp_datagrams_per_tick"], d["udp_datagrams_per_tick"]),
                         "%.2f / %.2f" % (p["cpu_ms_per_tick"], d["cpu_ms_per_tick"]),
                         "%d / %d" % (len(d.get("losses", [])), d.get("rounds_repeated", 0))])
    table(rows, ["N", "round", "replay ticks/s", "replay p50 / p99 ms", "lockstep ticks/s",
                 "lockstep p50 / p99 ms", "tick time lockstep/replay", "p50 lockstep/replay",
                 "in-process ticks/s", "tick time lockstep/in-process",
                 "bare all-to-all ticks/s (p50 / p99 ms)", "tick time lockstep/all-to-all",
                 "UDP datagrams/tick replay / lockstep", "CPU ms/tick replay / lockstep",
                 "lockstep losses / rounds repeated"])
    print("### Lockstep: medians over %d rounds (ratios: median of the per-round ratios)\n" % a.rounds)
    rows = []
    for n in a.ns:
        P, D, I, B = runs[n]["replay"], runs[n]["dist"], runs[n]["inproc"], runs[n]["bare"]
        ratio = med([p["ticks_per_s"] / d["ticks_per_s"] for p, d in zip(P, D)])
        rows.append([n, "%.0f" % med([p["ticks_per_s"] for p in P]),
                     "%.2f / %.2f" % (med([p["tick_latency_ms"]["p50"] for p in P]), med([p["tick_latency_ms"]["p99"] for p in P])),
                     "%.0f" % med([d["ticks_per_s"] for d in D]),
                     "%.2f / %.2f" % (med([d["tick_latency_ms"]["p50"] for d in D]), med([d["tick_latency_ms"]["p99"] for d in D])),
                     "%.2f" % ratio, "yes" if ratio <= 1.25 else "NO",
                     "%.2f" % med([b["ticks_per_s"] / d["ticks_per_s"] for b, d in zip(B, D)]),
                     "%.0f" % med([i["ticks_per_s"] for i in I]),
                     "%.0f" % med([i["ticks_per_s"] / d["ticks_per_s"] for i, d in zip(I, D)]),
                     "%.0f" % med([p["pose_deliveries"] for p in P]),
                     "%.2f" % med([d["join_s"] for d in D])])
    table(rows, ["N", "replay ticks/s", "replay p50 / p99 ms", "lockstep ticks/s", "lockstep p50 / p99 ms",
                 "lockstep/replay tick time", "<= 1.25x", "lockstep/all-to-all bare tick time",
                 "in-process ticks/s", "lockstep/in-process", "poses delivered (replay schedule)",
                 "join s"])
    print("### Memory and threads per process (sampled every 0.1 s during the lockstep runs)\n")
    rows = []
    for n in a.ns:
        for label, runs_of, kinds in (("lockstep", runs[n]["dist"], ("swarm-agent", "swarm-sim")),
                                      ("replay", runs[n]["replay"], ("bare-agent", "bare-sim"))):
            samplers = [x["sampler"] for x in runs_of]
            for kind in kinds:
                st = process_stats(samplers, kind)
                if st is None:
                    continue
                rows.append([n, kind, st["count"], "%.1f" % st["hwm_med"], "%.1f" % st["hwm_max"],
                             "%d / %d" % (st["thr_med"], st["thr_max"]),
                             ("yes" if st["hwm_max"] <= 20.0 else "NO") if kind.endswith("agent") else ""])
    table(rows, ["N", "process", "processes sampled", "VmHWM median MiB", "VmHWM max MiB",
                 "threads median / max", "agent <= 20 MiB"])
    warnings = ["N=%d %s round %d: %s" % (n, k, i + 1, w) for n in a.ns for k in ("replay", "bare", "dist")
                for i, x in enumerate(runs[n][k]) for w in x.get("exit_warnings", [])]
    if warnings:
        print("Exit warnings (after the timed ticks):\n\n" + "\n".join("    " + w for w in warnings) + "\n")
    results["lockstep"] = {n: {k: [{kk: vv for kk, vv in x.items() if kk != "sampler"} for x in v]
                               for k, v in runs[n].items()} for n in a.ns}


def section_realtime(a, doms, results):
    runs = {n: [] for n in a.ns}
    for r in range(1, a.rounds + 1):
        for n in a.ns:
            d = attempt(doms, lambda dom: run_swarm(a, n, dom, "r%d_n%d_realtime" % (r, n), mode="realtime"))
            runs[n].append(d)
            print("round %d N=%d realtime: missed fraction %.4f" % (r, n, d["missed_fraction"]),
                  file=sys.stderr, flush=True)
    print("### Realtime at 100 Hz (dt = 0.01 s): missed-deadline fraction\n")
    rows = []
    for n in a.ns:
        for r, d in enumerate(runs[n], 1):
            rows.append([n, r, d["missed_controls"], (len(d.get("missed_controls_by_uav", {}))),
                         "%.4f" % d["missed_fraction"], d["late_controls"], "%.1f" % d["ticks_per_s"],
                         "%.2f / %.2f" % (d["tick_latency_ms"]["p50"], d["tick_latency_ms"]["p99"])])
    table(rows, ["N", "round", "missed controls", "UAVs that missed", "missed fraction", "late controls",
                 "ticks/s", "tick p50 / p99 ms"])
    results["realtime"] = {n: [{k: v for k, v in d.items() if k != "sampler"} for d in runs[n]] for n in a.ns}


def section_join(a, doms, results):
    rows, res = [], {}
    for r in range(1, a.rounds + 1):
        for n in a.join_ns:
            tag = "r%d_n%d_join" % (r, n)
            b = attempt(doms, lambda dom: run_bare(a, n, dom, tag + "_bare", ticks=11))
            try:
                d = run_swarm(a, n, doms.take(), tag + "_lockstep", sets=["t_end=0.1"])
                dj = "%.2f" % d["join_s"]
            except RunFailed as e:  # reported, not repeated: joining is what is measured
                FAILURES.append(str(e))
                d, dj = None, "failed (see the end)"
            res.setdefault(n, []).append({"bare_join_s": b["join_s"], "join_s": d and d["join_s"]})
            rows.append([n, r, dj, "%.2f" % b["join_s"]])
            print("round %d N=%d: join %s s (bare %.2f s)" % (r, n, dj, b["join_s"]),
                  file=sys.stderr, flush=True)
    print("### Time until all matched (sim join_s; runs of 11 ticks)\n")
    table(rows, ["N", "round", "swarm run join s", "bare_pattern join s (all endpoints matched)"])
    results["join"] = res


def spawn_direct(a, n, domain, extra, tag):
    """swarm-sim + N swarm-agent started here, as the launcher does; returns the join figures."""
    out_dir = os.path.join(a.out, tag)
    logs = os.path.join(out_dir, "logs")
    os.makedirs(logs, exist_ok=True)
    bin_dir = os.path.dirname(a.swarm)
    common = ["--domain", str(domain), "--join-timeout", str(a.join_timeout)] + extra
    procs = []
    udp0 = udp_counters()
    t0 = time.monotonic()
    sampler = Sampler(lambda: [p.pid for p in procs])
    sampler.t0 = t0
    try:
        with open(os.path.join(logs, "sim.log"), "w") as f:
            procs.append(subprocess.Popen([os.path.join(bin_dir, "swarm-sim"), scenario_path(n), "--out",
                                           out_dir, "--quiet"] + common, stdout=f, stderr=f, cwd=ROOT))
        for i in range(1, n + 1):
            with open(os.path.join(logs, "agent_%d.log" % i), "w") as f:
                procs.append(subprocess.Popen([os.path.join(bin_dir, "swarm-agent"), "--id", str(i)] + common,
                                              stdout=f, stderr=f, cwd=ROOT))
        sampler.start()
        try:
            procs[0].wait(timeout=a.timeout)
        except subprocess.TimeoutExpired:
            raise RunFailed("%s: swarm-sim did not finish within %d s" % (tag, a.timeout))
        for p in procs[1:]:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
    finally:
        sampler.stop()
        for p in procs:  # only ours, by PID
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    if procs[0].returncode != 0:
        raise RunFailed("%s: swarm-sim exited %d (logs %s)" % (tag, procs[0].returncode, logs))
    with open(os.path.join(out_dir, "summary.json")) as f:
        d = json.load(f)["distributed"]
    _, cpu, udp = sampler.at(d["join_s"] + 0.3)  # sim start + its join
    return {"join_s": d["join_s"], "ticks_per_s": d["ticks_per_s"], "cpu_s_join": cpu,
            "udp_out_join": udp["OutDatagrams"] - udp0["OutDatagrams"],
            "udp_rcvbuf_err_join": udp["RcvbufErrors"] - udp0["RcvbufErrors"],
            "udp_noports_join": udp["NoPorts"] - udp0["NoPorts"],
            "udp_in_err_join": udp["InErrors"] - udp0["InErrors"]}


def bare_discovery(a, n, domain, extra, tag):
    """bare_pattern (11 ticks) with `extra`: join_s, CPU and datagrams until all matched."""
    b = run_bare(a, n, domain, tag, ticks=11, extra=extra)
    s = b["sampler"]
    t0 = s.timeline[0]
    _, cpu, udp = s.at(b["join_s"] + 0.3)
    return {"join_s": b["join_s"], "ticks_per_s": b["ticks_per_s"], "cpu_s_join": cpu - t0[1],
            "udp_out_join": udp["OutDatagrams"] - t0[2]["OutDatagrams"],
            "udp_noports_join": udp["NoPorts"] - t0[2]["NoPorts"],
            "udp_rcvbuf_err_join": udp["RcvbufErrors"] - t0[2]["RcvbufErrors"]}


def section_discovery(a, doms, results):
    n = a.discovery_n
    variants = [("max-participants 120 (default)", []),
                ("max-participants %d" % (n + 4), ["--dds-max-participants", str(n + 4)]),
                ("socket buffers 4 MiB", ["--dds-socket-buffer", "4194304"]),
                ("discovery server (hosted by the sim)", ["--dds-discovery", "server"]),
                ("discovery server + socket buffers 4 MiB",
                 ["--dds-discovery", "server", "--dds-socket-buffer", "4194304"])]
    rows, res = [], {}
    for r in range(1, a.rounds + 1):
        for name, extra in variants:
            x = attempt(doms, lambda dom: bare_discovery(
                a, n, dom, extra, "r%d_disc_%d_%s_d%d" % (r, n, "_".join(extra).replace("-", "") or "default", dom)))
            res.setdefault(name, []).append(x)
            rows.append([name, r, "%.2f" % x["join_s"], "%.1f" % x["cpu_s_join"],
                         "%.2f" % (x["cpu_s_join"] / max(x["join_s"] + 0.3, 1e-9)),
                         x["udp_out_join"], x["udp_noports_join"], x["udp_rcvbuf_err_join"],
                         "%.1f" % x["ticks_per_s"]])
            print("round %d N=%d %s: join %.2f s, cpu %.1f s, %d datagrams, %d rcvbuf errors" % (
                r, n, name, x["join_s"], x["cpu_s_join"], x["udp_out_join"], x["udp_rcvbuf_err_join"]),
                file=sys.stderr, flush=True)
    print("### Discovery of N = %d agents + 1 sim started back to back (bare_pattern, 11 ticks)\n" % n)
    print("CPU and datagrams: all processes, from the first start until join_s + 0.3 s; "
          "UDP counters are per network namespace (exact only when nothing else uses it).\n")
    table(rows, ["variant", "round", "join s", "CPU s until joined", "cores busy", "UDP datagrams sent",
                 "to closed ports (NoPorts)", "UDP rcvbuf errors", "ticks/s"])
    results["discovery"] = res


BARE_VARIANTS = [  # (name, extra arguments (None: peer range N + 4), replay of lattice_N)
    ("all poses to all", [], False),
    ("+ AgentStatus reader in every agent", ["--status-mesh"], False),
    ("neighbour-only poses, as swarm-agent (replay)", [], True),
    ("SHM transport", ["--dds-shm"], False),
    ("peer range = N + 4", None, False),  # --dds-max-participants N + 4
    ("replay + SHM + peer range N + 4", None, True),
]


def section_variants(a, doms, results):
    """bare_pattern variants of N = --variants-n, interleaved: what each change would buy."""
    n = a.variants_n
    res = {}
    for r in range(1, a.rounds + 1):
        for name, extra, replay in BARE_VARIANTS:
            if extra is None:
                extra = ["--dds-max-participants", str(n + 4)] + (["--dds-shm"] if replay else [])
            b = attempt(doms, lambda dom: run_bare(
                a, n, dom, "r%d_variant_%d_d%d_%s" % (r, n, dom, "replay_" if replay else "") +
                "_".join(x.strip("-") for x in extra), extra=extra, replay=replay, status_mesh=False))
            res.setdefault(name, []).append(b)
            print("round %d N=%d %s: %.1f ticks/s, %.0f datagrams/tick, %.2f CPU ms/tick" % (
                r, n, name, b["ticks_per_s"], b["udp_datagrams_per_tick"], b["cpu_ms_per_tick"]),
                file=sys.stderr, flush=True)
    print("### bare_pattern variants, N = %d (medians over %d interleaved rounds)\n" % (n, a.rounds))
    base = res[BARE_VARIANTS[0][0]]
    rows = []
    for name, _, _ in BARE_VARIANTS:
        v = res[name]
        rows.append([name, "%.1f" % med([x["ticks_per_s"] for x in v]),
                     "%.2f / %.2f" % (med([x["tick_latency_ms"]["p50"] for x in v]),
                                      med([x["tick_latency_ms"]["p99"] for x in v])),
                     "%.0f" % med([x["udp_datagrams_per_tick"] for x in v]),
                     "%.2f" % med([x["cpu_ms_per_tick"] for x in v]),
                     "%.2f" % med([x["ticks_per_s"] / b["ticks_per_s"] for x, b in zip(v, base)]),
                     "%.2f" % med([x["join_s"] for x in v])])
    table(rows, ["bare_pattern variant", "ticks/s", "p50 / p99 ms", "UDP datagrams/tick",
                 "CPU ms/tick (all processes)", "ticks/s vs first row (same round)", "join s"])
    results["variants"] = {k: [{kk: vv for kk, vv in x.items() if kk != "sampler"} for x in v]
                           for k, v in res.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder (default build/)")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench"), help="outputs and logs")
    ap.add_argument("--sections", default="lockstep,realtime")
    ap.add_argument("--ns", default="3,10,30")
    ap.add_argument("--join-ns", default="10,30,60")
    ap.add_argument("--discovery-n", type=int, default=60)
    ap.add_argument("--variants-n", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--domain-base", type=int, default=43)
    ap.add_argument("--timeout", type=int, default=600, help="seconds one run may take")
    ap.add_argument("--join-timeout", type=float, default=120.0)
    ap.add_argument("--json", help="also write every figure to this file")
    a = ap.parse_args()
    try:
        a.ns = [int(x) for x in a.ns.split(",")]
        a.join_ns = [int(x) for x in a.join_ns.split(",")]
        sections = a.sections.split(",")
        for s in sections:
            if s not in ("lockstep", "realtime", "join", "discovery", "variants"):
                raise ValueError("unknown section '%s'" % s)
        if not 43 <= a.domain_base <= 99:
            raise ValueError("--domain-base must be in 43..99")
        if a.rounds < 1:
            raise ValueError("--rounds must be >= 1")
        for n in set(a.ns + a.join_ns + ([a.discovery_n] if "discovery" in sections else []) +
                     ([a.variants_n] if "variants" in sections else [])):
            scenario_path(n)
    except (ValueError, RunFailed) as e:
        print("error: %s" % e, file=sys.stderr)
        return 2
    a.swarm = os.path.join(a.build, "swarm")
    a.bare = os.path.join(a.build, "bench", "bare_pattern")
    for exe in (a.swarm, a.bare):
        if not os.access(exe, os.X_OK):
            print("error: %s not built (cmake --build --preset default)" % exe, file=sys.stderr)
            return 2
    os.makedirs(a.out, exist_ok=True)
    print("# bench_distributed %s, %s, nproc %d, load %s\n" % (
        time.strftime("%Y-%m-%d %H:%M"), os.uname().release, os.cpu_count(),
        " ".join("%.2f" % x for x in os.getloadavg())))
    doms = Domains(a.domain_base)
    results = {}
    try:
        for s in sections:
            {"lockstep": section_lockstep, "realtime": section_realtime, "join": section_join,
             "discovery": section_discovery, "variants": section_variants}[s](a, doms, results)
    except RunFailed as e:
        print("error: %s" % e, file=sys.stderr)
        return 1
    finally:
        if FAILURES:
            print("Runs that failed and were repeated (%d):\n" % len(FAILURES))
            for f in FAILURES:
                print("    " + f.replace("\n", "\n    "))
            print()
        print("load average at the end: %s" % " ".join("%.2f" % x for x in os.getloadavg()))
        if a.json:
            with open(a.json, "w") as f:
                json.dump(results, f, indent=1, default=str)
    return 0


if __name__ == "__main__":
    sys.exit(main())
