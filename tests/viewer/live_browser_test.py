#!/usr/bin/python3
"""Browser test of the live view (docs/viewer.md "Live view") in Debian's headless chromium
driven by python3-selenium (tools/install_deps.sh --viewer). Multi-process: each swarm on
its own domain.

usage: live_browser_test.py SWARM WORK_DIR DOMAIN_A DOMAIN_B

1. `swarm run paper_fig5 --set t_end=40 --max-rate 250 --view --port 0` on DOMAIN_A (lockstep):
   two browsers open the printed URL at once; both show three UAVs and two targets moving
   while the run goes on, and every state they report equals trajectory.csv at its tick (to
   the page's cm); one browser is closed mid-run; the other ends on the run's last tick,
   equal to trajectory.csv, with no console error; a screenshot has content. The same run
   without --view gives a byte-identical trajectory.csv (a monitor and its browsers change
   nothing in the run).
2. A realtime run on DOMAIN_B, and `swarm watch --domain DOMAIN_B --linger 2` started while
   it runs (joining mid-run): the page follows it to its last tick, equal to trajectory.csv;
   swarm watch exits 0 after --linger.
Exit 0 ok, 1 a check failed.
"""
import os
import re
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from replay_browser_test import check, chromium, compare_state, failures, nonblank  # noqa: E402

DT = 0.01
URL_RE = re.compile(r"live view: (http://127\.0\.0\.1:\d+/)")


class Proc:
    """A child whose stderr is collected by a thread (and searched for the live URL)."""

    started = []

    def __init__(self, argv, log_path):
        Proc.started.append(self)
        self.argv = argv
        self.log = open(log_path, "w")
        self.p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self.lines = []
        self.url = None
        self.got_url = threading.Event()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.p.stderr:
            self.log.write(line)
            self.log.flush()
            self.lines.append(line)
            m = URL_RE.search(line)
            if m and not self.url:
                self.url = m.group(1)
                self.got_url.set()

    def wait(self, timeout):
        try:
            return self.p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.p.terminate()
            try:
                self.p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.p.kill()
                self.p.wait()
            return None


def state(driver):
    return driver.execute_script("return window.swarmReplay ? window.swarmReplay.state() : null")


def wait_for(driver, pred, timeout, what):
    """Polls the page's state until pred(state) or timeout; returns the last state."""
    deadline = time.time() + timeout
    s = None
    while time.time() < deadline:
        try:
            s = state(driver)
        except Exception:  # the waiting page reloading itself
            s = None
        if s is not None and pred(s):
            return s
        time.sleep(0.1)
    check(False, f"{what} within {timeout} s (last state: {short(s)})")
    return s


def short(s):
    if not s:
        return s
    return {k: s[k] for k in ("frame", "tick", "live") if k in s}


def open_live(driver, url):
    driver.get(url)  # the waiting page first, maybe: it reloads itself until the run is known
    return wait_for(driver, lambda s: s["live"] and s["tick"] >= 0, 60, "the live page shows a first sample")


def no_console_error(driver, label):
    errors = driver.execute_script("return window.__errors || []")
    severe = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
    check(not errors and not severe, f"{label}: no console error ({errors}, {severe})")


def lockstep_part(swarm, work, domain):
    out_view, out_plain = os.path.join(work, "view"), os.path.join(work, "plain")
    common = ["run", "paper_fig5", "--set", "t_end=40", "--max-rate", "250", "--domain", str(domain), "-q"]
    run = Proc([swarm] + common + ["--view", "--port", "0", "--out", out_view], os.path.join(work, "view.log"))
    check(run.got_url.wait(30), f"swarm run --view prints the live URL ({run.url})")
    if not run.url:
        run.wait(5)
        return
    a = chromium(os.path.join(work, "profile-a"), loopback=True)
    b = chromium(os.path.join(work, "profile-b"), loopback=True)
    try:
        samples = []
        sa, sb = open_live(a, run.url), open_live(b, run.url)
        check(sa is not None and sb is not None, "two browsers show the live view at once")
        for _ in range(4):
            time.sleep(0.7)
            for d, name in ((a, "A"), (b, "B")):
                s = state(d)
                if s and s["tick"] >= 0:
                    samples.append((name, s))
        ticks_a = [s["tick"] for n, s in samples if n == "A"]
        ticks_b = [s["tick"] for n, s in samples if n == "B"]
        check(len(set(ticks_a)) >= 3 and len(set(ticks_b)) >= 3 and ticks_a == sorted(ticks_a),
              f"both pages follow the running swarm (A ticks {ticks_a}, B ticks {ticks_b})")
        last = samples[-1][1]
        check(len(last["uavs"]) == 3 and last["drawn"]["uavs"] == 3 and last["drawn"]["targets"] == 2,
              f"three UAVs and two targets drawn ({last['drawn']})")
        b.quit()  # a browser closed mid-run
        b = None
        still = state(a)
        check(still["live"]["phase"] == "running", f"browser B closed while the run goes on (A at tick {still['tick']})")
        rc = run.wait(120)
        check(rc == 0, f"swarm run --view exits 0 (got {rc})")
        traj = os.path.join(out_view, "trajectory.csv")
        for name, s in samples:
            compare_state(s, traj, DT, f"browser {name} live at tick {s['tick']}")
        end = wait_for(a, lambda s: s["live"]["done"], 10, "browser A receives the final state")
        check(end["tick"] == 4000 and end["live"]["phase"] == "finished",
              f"browser A ends on the last tick, finished ({short(end)})")
        compare_state(end, traj, DT, "browser A after the run")
        # The page holds the run from tick 0 (the browser may join after the UAVs settled):
        # its first frame against its last one, and against trajectory.csv.
        a.execute_script("window.swarmReplay.setFrame(0)")
        first = state(a)
        moved = max(abs(u["x"] - v["x"]) + abs(u["y"] - v["y"]) for u, v in zip(first["uavs"], end["uavs"]))
        check(first["tick"] == 0 and moved > 1.0,
              f"the UAVs move on the page: tick {first['tick']} to {end['tick']} ({moved:.1f} m)")
        compare_state(first, traj, DT, "browser A at its first frame")
        no_console_error(a, "browser A")
        a.execute_script("window.swarmReplay.setFrame(Math.floor(window.swarmReplay.frameCount * 0.5))")
        shot = os.path.join(work, "live.png")
        a.save_screenshot(shot)
        ncol, frac = nonblank(shot)
        check(ncol > 50 and frac > 0.03, f"screenshot {shot} has content ({ncol} colours, {frac:.1%} non-background)")
    finally:
        a.quit()
        if b:
            b.quit()
    rc = subprocess.call([swarm] + common + ["--out", out_plain], stderr=subprocess.DEVNULL)
    check(rc == 0, f"the same run without --view exits 0 (got {rc})")
    same = open(os.path.join(out_view, "trajectory.csv"), "rb").read() == \
        open(os.path.join(out_plain, "trajectory.csv"), "rb").read()
    check(same, "trajectory.csv with --view (2 browsers, one closed mid-run) == without --view, byte for byte")


def realtime_part(swarm, work, domain):
    out = os.path.join(work, "realtime")
    run = Proc([swarm, "run", "paper_fig5", "--mode", "realtime", "--set", "t_end=6", "--domain", str(domain),
                "-q", "--out", out], os.path.join(work, "realtime.log"))
    time.sleep(2.0)  # the swarm gathers and starts: the watcher joins a run under way
    watch = Proc([swarm, "watch", "--domain", str(domain), "--port", "0", "--wait", "30", "--linger", "2"],
                 os.path.join(work, "watch.log"))
    check(watch.got_url.wait(30), f"swarm watch prints the live URL ({watch.url})")
    if not watch.url:
        watch.wait(5)
        run.wait(60)
        return
    d = chromium(os.path.join(work, "profile-rt"), loopback=True)
    try:
        s0 = open_live(d, watch.url)
        s1 = wait_for(d, lambda s: s["tick"] > (s0["tick"] if s0 else 0) + 20, 20, "the realtime page advances")
        rc = run.wait(60)
        check(rc == 0, f"the realtime run exits 0 (got {rc})")
        end = wait_for(d, lambda s: s["live"]["done"], 10, "the watch page receives the final state")
        check(end["tick"] == 600, f"the watch page ends on the last tick ({short(end)})")
        compare_state(end, os.path.join(out, "trajectory.csv"), DT, "swarm watch page after the run")
        no_console_error(d, "swarm watch page")
    finally:
        d.quit()
    rc = watch.wait(30)
    check(rc == 0, f"swarm watch exits 0 after --linger 2 (got {rc})")


def main():
    try:
        return run_parts()
    finally:
        for p in Proc.started:
            if p.p.poll() is None:
                print(f"stopping {p.argv[:3]} (pid {p.p.pid})", flush=True)
                p.wait(0)


def run_parts():
    if len(sys.argv) < 5:
        print(__doc__, file=sys.stderr)
        return 2
    swarm, work, domain_a, domain_b = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    os.makedirs(work, exist_ok=True)
    lockstep_part(swarm, work, domain_a)
    realtime_part(swarm, work, domain_b)
    print("live_browser_test: " + ("PASS" if not failures else f"{len(failures)} FAILED"))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
