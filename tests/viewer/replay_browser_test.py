#!/usr/bin/python3
"""Browser test of the replay page (docs/viewer.md), in Debian's headless chromium driven by
Debian's chromedriver through python3-selenium (tools/install_deps.sh --viewer).

usage: replay_browser_test.py SWARM WORK_DIR [SCREENSHOT]

Runs `SWARM run paper_fig5 --in-process` into WORK_DIR/paper_fig5, opens its replay.html
(file://, nothing else is loaded) and checks: no console error and no resource fetched; three
UAVs and two targets shown; moving the slider moves them and the positions the page reports
match trajectory.csv at the frame's tick (to the page's 1 cm rounding); a click on the
minimum-separation chart moves the slider; a screenshot has non-blank content. Exit 0 ok,
1 a check failed.
"""
import csv
import os
import subprocess
import sys

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

CM = 0.0051  # the page stores positions rounded to cm

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def trajectory_at(path, tick, dt):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if round(float(r["t"]) / dt) == tick:
                rows[int(r["id"])] = r
    return rows


def compare_state(state, traj, dt, label):
    rows = trajectory_at(traj, state["tick"], dt)
    check(len(rows) == 3, f"{label}: trajectory.csv has 3 rows at tick {state['tick']}")
    worst = 0.0
    for u in state["uavs"]:
        r = rows.get(u["id"])
        if r is None:
            check(False, f"{label}: uav {u['id']} in trajectory.csv")
            continue
        for key, col in (("x", "rx"), ("y", "ry"), ("z", "rz"), ("gx", "gamma_x"), ("gy", "gamma_y")):
            worst = max(worst, abs(u[key] - float(r[col])))
        check(u["assigned"] == int(r["assigned"]), f"{label}: uav {u['id']} assignment {u['assigned']} == csv")
    check(worst <= CM, f"{label}: positions match trajectory.csv at tick {state['tick']} (max |diff| {worst:.4f} m)")


def nonblank(png_path):
    from PIL import Image

    img = Image.open(png_path).convert("RGB")
    w, h = img.size
    small = img.resize((w // 4, h // 4))
    colours = small.getcolors(maxcolors=1 << 20) or []
    bg = max(colours)[1] if colours else (0, 0, 0)
    differing = sum(n for n, c in colours if sum(abs(a - b) for a, b in zip(c, bg)) > 30)
    frac = differing / float(small.size[0] * small.size[1])
    return len(colours), frac


def chromium(profile_dir, loopback=False):
    """Headless chromium with no name resolution and a proxy that goes nowhere (so nothing
    off this host can be fetched; with loopback, http://127.0.0.1 is reachable, which
    chromium never sends through a proxy), its console collected in window.__errors."""
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1500,1000",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--no-first-run", "--disable-default-apps",
              "--host-resolver-rules=MAP * ~NOTFOUND" + (", EXCLUDE 127.0.0.1" if loopback else ""),
              "--proxy-server=127.0.0.1:9", "--user-data-dir=" + profile_dir):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path="/usr/bin/chromedriver"), options=opts)
    driver.execute_cdp_cmd("Page.addScriptToEvaluateOnNewDocument", {"source": """
        window.__errors = [];
        window.addEventListener('error', e => window.__errors.push(String(e.message)));
        const ce = console.error.bind(console);
        console.error = (...a) => { window.__errors.push(a.join(' ')); ce(...a); };"""})
    return driver


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    swarm, work = sys.argv[1], sys.argv[2]
    shot = sys.argv[3] if len(sys.argv) > 3 else os.path.join(work, "replay.png")
    os.makedirs(work, exist_ok=True)
    out = os.path.join(work, "paper_fig5")
    rc = subprocess.call([swarm, "run", "paper_fig5", "--in-process", "--quiet", "--out", out])
    check(rc == 0, f"swarm run paper_fig5 --in-process exits 0 (got {rc})")
    page = os.path.join(out, "replay.html")
    check(os.path.isfile(page), "replay.html written")
    if failures:
        return 1
    traj = os.path.join(out, "trajectory.csv")
    dt = 0.01

    driver = chromium(os.path.join(work, "chromium-profile"))
    try:
        driver.get("file://" + os.path.abspath(page))
        driver.execute_script("return document.readyState")
        has_hook = driver.execute_script("return typeof window.swarmReplay === 'object'")
        check(has_hook, "page exposes window.swarmReplay")
        if not has_hook:
            return 1
        errors = driver.execute_script("return window.__errors")
        severe = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
        check(not errors and not severe, f"no console error (page: {errors}, log: {severe})")
        resources = driver.execute_script("return performance.getEntriesByType('resource').map(e => e.name)")
        check(resources == [], f"nothing fetched by the page ({resources})")

        s0 = driver.execute_script("return window.swarmReplay.state()")
        check(len(s0["uavs"]) == 3 and s0["drawn"]["uavs"] == 3, f"three UAVs shown ({s0['drawn']})")
        check(len(s0["targets"]) == 2 and s0["drawn"]["targets"] == 2, f"two targets shown ({s0['drawn']})")
        check(s0["frame"] == 0 and s0["tick"] == 0, "starts at frame 0")
        compare_state(s0, traj, dt, "frame 0")
        frames = driver.execute_script("return window.swarmReplay.frameCount")

        slider = driver.find_element(By.ID, "slider")
        # A real click on the slider's track at 40 %, then keyboard steps (native input events).
        width = slider.size["width"]
        ActionChains(driver).move_to_element_with_offset(slider, int(-width / 2 + 0.4 * width), 0).click().perform()
        slider.send_keys(Keys.ARROW_RIGHT, Keys.ARROW_RIGHT, Keys.ARROW_RIGHT)
        s1 = driver.execute_script("return window.swarmReplay.state()")
        value = int(slider.get_attribute("value"))
        check(0 < s1["frame"] < frames - 1 and value == s1["frame"],
              f"the slider moved to frame {s1['frame']} of {frames} (slider value {value})")
        moved = max(abs(a["x"] - b["x"]) + abs(a["y"] - b["y"]) for a, b in zip(s0["uavs"], s1["uavs"]))
        check(moved > 1.0, f"the UAVs moved with the slider ({moved:.2f} m)")
        compare_state(s1, traj, dt, f"frame {s1['frame']}")
        slider.send_keys(Keys.END)
        s2 = driver.execute_script("return window.swarmReplay.state()")
        check(s2["frame"] == frames - 1 and s2["tick"] == 8000, f"END goes to the last tick ({s2['tick']})")
        compare_state(s2, traj, dt, "last frame")

        chart = driver.find_element(By.ID, "sepchart")
        cw = chart.size["width"]
        before = int(slider.get_attribute("value"))
        ActionChains(driver).move_to_element_with_offset(chart, int(-cw / 2 + 0.25 * cw), 0).click().perform()
        s3 = driver.execute_script("return window.swarmReplay.state()")
        after = int(slider.get_attribute("value"))
        check(after != before and after == s3["frame"], f"a chart click moves the slider ({before} -> {after})")
        # The chart's time axis spans [42 px, width - 16 px] (replay.js PAD) over 0 .. 80 s.
        expected_t = (0.25 * cw - 42) / (cw - 58) * 80.0
        check(abs(s3["t"] - expected_t) < 0.5, f"the click time {s3['t']:.2f} s ~ {expected_t:.2f} s")
        compare_state(s3, traj, dt, f"frame {s3['frame']} (chart click)")

        play = driver.find_element(By.ID, "play")
        play.click()
        driver.execute_script("return new Promise(r => setTimeout(r, 600))")
        s4 = driver.execute_script("return window.swarmReplay.state()")
        check(s4["t"] > s3["t"], f"play advances the replay ({s3['t']:.2f} -> {s4['t']:.2f} s)")
        play.click()
        driver.execute_script("window.swarmReplay.setFrame(Math.floor(window.swarmReplay.frameCount * 0.3))")

        driver.save_screenshot(shot)
        ncol, frac = nonblank(shot)
        check(ncol > 50 and frac > 0.03, f"screenshot {shot} has content ({ncol} colours, {frac:.1%} non-background)")
        errors = driver.execute_script("return window.__errors")
        severe = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
        check(not errors and not severe, f"still no console error ({errors}, {severe})")
    finally:
        driver.quit()
    print("replay_browser_test: " + ("PASS" if not failures else f"{len(failures)} FAILED"))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
