#!/usr/bin/python3
"""Draw the PNG plots of a finished dds-swarm run (like Schumacher et al., ACC 2006, Fig. 2-5).

Usage: /usr/bin/python3 tools/plot_run.py OUT_DIR [--every-n N]

Reads OUT_DIR/trajectory.csv and OUT_DIR/summary.json (written by `swarm run --out OUT_DIR`)
and writes into OUT_DIR:
  trajectories_3d.png  3-D paths of each UAV body (solid) and its sensor footprint on the
                       ground z = 0 (dashed), start markers, targets (final positions)
  top_view.png         the same seen from above, full view and a zoom on the end positions
  min_separation.png   minimum pairwise 3-D body distance over time and the collision radius
  assignment.png       assigned target of each UAV over time (-1 = centroid)
  limits.png           only when the scenario has vehicle limits (params.limits): v, omega,
                       vz and |u1|, |u2|, |u3| of every UAV over time against their bounds

With obstacles (summary.json "envelope.obstacles") the 3-D and top views draw them: cylinders
and spheres, in the top view with their clearance as a dashed ring; a moving obstacle at its
position at the first recorded tick, when a body came closest to it (min_margin_t) and at the
last recorded tick, with the path of its centre in between.

The inputs u are not in trajectory.csv: limits.png rebuilds them from the recorded states
(the rate states integrate a held u exactly, MODEL.md section 11.1): u1 = m dv/dt,
u2 = J domega/dt, u3 = dvz/dt between consecutive recorded ticks (with `--every K` the mean
of K held inputs). m and J come from the parameters replay.html carries (`swarm run` writes
it next to the outputs); without that page m = J = 1 is assumed and the plot says so.

Needs matplotlib (Debian: python3-matplotlib, with /usr/bin/python3). Exit codes: 0 ok,
1 plotting failed, 2 missing or malformed input. Every PNG is drawn to a temporary file
first; the set is renamed into place only once all of them have been drawn, so a failed
run never leaves a partial set behind (plots of an earlier run are left untouched). A
limits.png left by an earlier run is removed when this run has no limits.
"""

import argparse
import csv
import json
import math
import os
import sys
import warnings

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2

CSV_COLUMNS = ("t", "id", "rx", "ry", "theta", "v", "omega", "rz", "vz", "gamma_x", "gamma_y",
               "ref_x", "ref_y", "ref_z", "assigned")
PLOT_NAMES = ("trajectories_3d.png", "top_view.png", "min_separation.png", "assignment.png")
LIMITS_PLOT = "limits.png"      # only with vehicle limits
MOTION_TYPES = ("static", "constant_velocity", "circle")

# Automatic subsampling when --every-n is not given.
MAX_DRAWN_TICKS = 3000          # ticks per UAV drawn in the trajectory plots
MAX_SEPARATION_PAIRS = 40e6     # (ticks x UAV pairs) evaluated for the min-separation plot
MANY_UAVS = 10                  # above this: compact legend, colour bar, assignment raster

PROG = "plot_run.py"


class InputError(Exception):
    """Missing or malformed run outputs (exit code 2)."""


def fail(message, code):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return code


# --------------------------------------------------------------------------------------------
# Input
# --------------------------------------------------------------------------------------------

def _is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def read_summary(path):
    if not os.path.isfile(path):
        raise InputError(f"{path} is missing (is this the output folder of a finished `swarm run`?)")
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read {path}: {e}") from None
    except ValueError as e:
        raise InputError(f"{path} is not valid JSON: {e}") from None
    if not isinstance(s, dict):
        raise InputError(f"{path}: expected a JSON object at the top level")

    def need(key, check, what):
        if key not in s:
            raise InputError(f"{path}: missing key '{key}'")
        if not check(s[key]):
            raise InputError(f"{path}: '{key}' must be {what}, got {json.dumps(s[key])[:80]}")
        return s[key]

    need("scenario", lambda v: isinstance(v, str) and v != "", "a non-empty string")
    need("collision_radius", lambda v: _is_number(v) and v >= 0, "a number >= 0")
    need("footprint_spread", lambda v: isinstance(v, list), "a list")
    for i, fs in enumerate(s["footprint_spread"]):
        ok = (isinstance(fs, dict) and isinstance(fs.get("target"), int)
              and isinstance(fs.get("position"), list) and len(fs["position"]) >= 2
              and all(_is_number(p) for p in fs["position"][:2]))
        if not ok:
            raise InputError(f"{path}: footprint_spread[{i}] needs an integer 'target' and a "
                             f"'position' [x, y], got {json.dumps(fs)[:80]}")
    m = s.get("min_pair_distance")
    if m is not None:
        ok = (isinstance(m, dict) and _is_number(m.get("value")) and _is_number(m.get("t"))
              and isinstance(m.get("pair"), list) and len(m["pair"]) == 2)
        if not ok:
            raise InputError(f"{path}: min_pair_distance must be null or {{value, t, pair}}")
    if "uavs" in s and not isinstance(s["uavs"], list):
        raise InputError(f"{path}: 'uavs' must be a list")
    return s


def read_envelope(summary, path):
    """summary.json's "envelope" (docs/outputs.md; only with limits or obstacles) as
    {"obstacles": [...], "limits": {...} or None}; limits None when no bound is set.
    limits["own"] lists the UAVs with limits of their own (envelope.uav_limits), each a
    set like limits with its "uav" id; empty without per-UAV limits."""
    env = summary.get("envelope")
    if env is None:
        return {"obstacles": [], "limits": None}
    if not isinstance(env, dict):
        raise InputError(f"{path}: 'envelope' must be an object")
    where = f"{path}: envelope"

    def number(d, key, ctx, nullable=False):
        v = d.get(key)
        if v is None and nullable:
            return None
        if not _is_number(v):
            raise InputError(f"{ctx}: '{key}' must be a number, got {json.dumps(v)[:80]}")
        return float(v)

    obstacles = []
    raw = env.get("obstacles", [])
    if not isinstance(raw, list):
        raise InputError(f"{where}: 'obstacles' must be a list")
    for i, o in enumerate(raw):
        ctx = f"{where}.obstacles[{i}]"
        if not isinstance(o, dict):
            raise InputError(f"{ctx}: expected an object")
        shape = o.get("shape")
        if shape not in ("cylinder", "sphere"):
            raise InputError(f"{ctx}: 'shape' must be cylinder or sphere, got {shape!r}")
        ob = {"id": o.get("id", i), "shape": shape, "x": number(o, "x", ctx),
              "y": number(o, "y", ctx), "radius": number(o, "radius", ctx),
              "clearance": number(o, "clearance", ctx),
              "z": number(o, "z", ctx) if shape == "sphere" else 0.0,
              "height": number(o, "height", ctx) if shape == "cylinder" else 0.0,
              "breached": o.get("breached") is True,
              "closest_t": (float(o["min_margin_t"]) if _is_number(o.get("min_margin_t"))
                            and o.get("min_margin") is not None else None)}
        m = o.get("motion", {"type": "static"})
        if not isinstance(m, dict) or m.get("type") not in MOTION_TYPES:
            raise InputError(f"{ctx}: 'motion' must be {{type: {' | '.join(MOTION_TYPES)}}}")
        mctx = f"{ctx}.motion"
        if m["type"] == "constant_velocity":
            ob["motion"] = {"type": m["type"], "vx": number(m, "vx", mctx),
                            "vy": number(m, "vy", mctx)}
        elif m["type"] == "circle":
            ob["motion"] = {"type": m["type"], "radius": number(m, "radius", mctx),
                            "omega": number(m, "omega", mctx),
                            "phase_deg": number(m, "phase_deg", mctx)}
        else:
            ob["motion"] = {"type": "static"}
        obstacles.append(ob)

    def limit_set(lim, ctx0):
        if not isinstance(lim, dict):
            raise InputError(f"{ctx0}: expected an object")
        out = {}
        for key in ("v", "omega", "vz", "u1", "u2", "u3"):
            ctx = f"{ctx0}.{key}"
            d = lim.get(key)
            if not isinstance(d, dict):
                raise InputError(f"{ctx}: expected an object")
            if key == "v":
                band = d.get("band")
                if not (isinstance(band, list) and len(band) == 2):
                    raise InputError(f"{ctx}: 'band' must be [v_min, v_max]")
                lo, hi = (None if b is None else number({"b": b}, "b", f"{ctx}.band", True)
                          for b in band)
                out[key] = {"min": number(d, "min", ctx), "max": number(d, "max", ctx),
                            "bounds": (lo, hi)}
            else:
                out[key] = {"max_abs": number(d, "max_abs", ctx),
                            "bound": number(d, "bound", ctx, nullable=True)}
        return out

    def bounded(ls):
        return (any(b is not None for b in ls["v"]["bounds"])
                or any(ls[k]["bound"] is not None for k in ("omega", "vz", "u1", "u2", "u3")))

    limits = None
    lim = env.get("limits")
    if lim is not None:
        if not isinstance(lim, dict):
            raise InputError(f"{where}: 'limits' must be an object")
        limits = limit_set(lim, f"{where}.limits")
        # Per-UAV limits (MODEL.md §11): the UAVs whose own bounds differ, each with its
        # own bounds and extremes; absent without per-UAV limits.
        own = []
        raw_own = env.get("uav_limits", [])
        if not isinstance(raw_own, list):
            raise InputError(f"{where}: 'uav_limits' must be a list")
        for i, entry in enumerate(raw_own):
            ctx = f"{where}.uav_limits[{i}]"
            ls = limit_set(entry, ctx)
            uav = entry.get("uav")
            if not isinstance(uav, int) or isinstance(uav, bool):
                raise InputError(f"{ctx}: 'uav' must be an integer")
            ls["uav"] = uav
            own.append(ls)
        limits["own"] = own
        if not bounded(limits) and not any(bounded(ls) for ls in own):
            limits = None
    return {"obstacles": obstacles, "limits": limits}


def read_page_params(path, summary):
    """m and J from the run's replay.html (its embedded scenario data: "params" rows
    [key, value, unit]); None when the page is missing, unreadable or of another run."""
    marker = '<script type="application/json" id="swarm-data">'
    try:
        with open(path, encoding="utf-8") as f:
            page = f.read()
        start = page.index(marker) + len(marker)
        data = json.loads(page[start:page.index("</script>", start)])
        if (data.get("scenario", {}).get("name") != summary["scenario"]
                or data.get("dt") != summary.get("dt")):
            return None
        rows = {r[0]: r[1] for r in data["params"] if isinstance(r, list) and len(r) >= 2}
        m, j = float(rows["m"]), float(rows["J"])
    except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError, AttributeError):
        return None
    if not (math.isfinite(m) and m > 0 and math.isfinite(j) and j > 0):
        return None
    return {"m": m, "J": j}


class Run:
    """trajectory.csv as dense (tick x UAV) arrays; NaN (or -2 for `assigned`) where a UAV has
    no row at a tick."""

    def __init__(self, times, ids, cols, present):
        self.times = times              # (T,)
        self.ids = ids                  # (N,) int
        self.present = present          # (T, N) bool
        self.pos = cols["pos"]          # (T, N, 3) rx, ry, rz
        self.foot = cols["foot"]        # (T, N, 2) gamma_x, gamma_y
        self.ref = cols["ref"]          # (T, N, 2) ref_x, ref_y
        self.assigned = cols["assigned"]  # (T, N) int, -1 centroid, -2 no row
        self.rate = cols.get("rate")    # (T, N, 3) v, omega, vz (only when asked for)

    @property
    def n_ticks(self):
        return len(self.times)

    @property
    def n_uavs(self):
        return len(self.ids)


def diagnose_csv(path, header):
    """The first malformed line of a CSV numpy refused (slow; only run after a failure)."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            for lineno, row in enumerate(csv.reader(f), start=1):
                if lineno == 1 or not row:
                    continue
                if len(row) != len(header):
                    return f"line {lineno}: {len(row)} fields, the header has {len(header)}"
                for name, value in zip(header, row):
                    try:
                        float(value)
                    except ValueError:
                        return f"line {lineno}: {name} = {value!r} is not a number"
    except (OSError, UnicodeDecodeError, csv.Error):
        return None
    return None


def read_trajectory(np, path, want_rates=False):
    if not os.path.isfile(path):
        raise InputError(f"{path} is missing (is this the output folder of a finished `swarm run`?)")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            header_line = f.readline()
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read {path}: {e}") from None
    if not header_line.strip():
        raise InputError(f"{path} is empty (no header line)")
    header = [h.strip() for h in next(csv.reader([header_line]))]
    missing = [c for c in CSV_COLUMNS if c not in header]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)} "
                         f"(header is: {','.join(header)})")
    dupes = sorted({h for h in header if header.count(h) > 1})
    if dupes:
        raise InputError(f"{path}: duplicate column(s) {', '.join(dupes)}")
    col = {name: header.index(name) for name in CSV_COLUMNS}

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data" is handled below
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=float,
                              encoding="utf-8")
    except ValueError as e:
        raise InputError(f"{path}: {diagnose_csv(path, header) or f'malformed data: {e}'}") \
            from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read {path}: {e}") from None
    if data.size == 0:
        raise InputError(f"{path} has a header but no data rows")
    if data.shape[1] != len(header):
        raise InputError(f"{path}: rows have {data.shape[1]} fields, header has {len(header)}")

    t = data[:, col["t"]]
    uid = data[:, col["id"]]
    asg = data[:, col["assigned"]]
    for name, v in (("t", t), ("id", uid), ("assigned", asg)):
        bad = np.flatnonzero(~np.isfinite(v))
        if bad.size:
            raise InputError(f"{path}: line {bad[0] + 2}: non-finite '{name}'")
    for name, v in (("id", uid), ("assigned", asg)):
        bad = np.flatnonzero(v != np.round(v))
        if bad.size:
            raise InputError(f"{path}: line {bad[0] + 2}: '{name}' is not an integer")
    bad = np.flatnonzero(asg < -1)
    if bad.size:
        raise InputError(f"{path}: line {bad[0] + 2}: 'assigned' below -1")
    bad = np.flatnonzero(np.diff(t) < 0)
    if bad.size:
        raise InputError(f"{path}: line {bad[0] + 3}: rows are not in time order")

    times, t_idx = np.unique(t, return_inverse=True)
    ids, u_idx = np.unique(uid.astype(np.int64), return_inverse=True)
    T, N = len(times), len(ids)
    flat = t_idx * N + u_idx
    if np.unique(flat).size != flat.size:
        raise InputError(f"{path}: more than one row for the same (t, id)")

    def dense(columns):
        out = np.full((T, N, len(columns)), np.nan)
        for k, name in enumerate(columns):
            out[t_idx, u_idx, k] = data[:, col[name]]
        return out

    present = np.zeros((T, N), dtype=bool)
    present[t_idx, u_idx] = True
    assigned = np.full((T, N), -2, dtype=np.int64)
    assigned[t_idx, u_idx] = asg.astype(np.int64)
    cols = {"pos": dense(("rx", "ry", "rz")), "foot": dense(("gamma_x", "gamma_y")),
            "ref": dense(("ref_x", "ref_y")), "assigned": assigned}
    if want_rates:
        cols["rate"] = dense(("v", "omega", "vz"))
    return Run(times, ids, cols, present)


# --------------------------------------------------------------------------------------------
# Derived data
# --------------------------------------------------------------------------------------------

def tick_indices(np, n_ticks, every):
    """Every `every`-th tick plus the last one."""
    idx = np.arange(0, n_ticks, every)
    if idx[-1] != n_ticks - 1:
        idx = np.append(idx, n_ticks - 1)
    return idx


def min_separation(np, pos):
    """Per tick: the smallest 3-D distance between two UAV bodies (NaN if < 2 UAVs present)."""
    T, N, _ = pos.shape
    out = np.full(T, np.nan)
    if N < 2:
        return out
    iu, ju = np.triu_indices(N, 1)
    chunk = max(1, int(2e6 // len(iu)))
    for s in range(0, T, chunk):
        p = pos[s:s + chunk]
        d = p[:, iu, :] - p[:, ju, :]
        dist = np.sqrt(np.einsum("cpk,cpk->cp", d, d))
        dist[np.isnan(dist)] = np.inf
        m = dist.min(axis=1)
        m[np.isinf(m)] = np.nan
        out[s:s + chunk] = m
    return out


def target_info(np, run, summary):
    """Targets (id >= 0) and centroid (-1): final position and, where it moved, its path from
    the references of the UAVs assigned to it."""
    final = {}
    for fs in summary["footprint_spread"]:
        final[int(fs["target"])] = (float(fs["position"][0]), float(fs["position"][1]))
    seen = set(int(a) for a in np.unique(run.assigned) if a >= -1)
    info = {}
    for k in sorted(seen | set(final)):
        mask = run.assigned == k
        rows = np.flatnonzero(mask.any(axis=1))
        path = None
        if rows.size:
            first = mask[rows].argmax(axis=1)
            path = run.ref[rows, first, :]
        pos = final.get(k)
        if pos is None and path is not None:
            pos = (float(path[-1, 0]), float(path[-1, 1]))
        moved = (path is not None and path.shape[0] > 1
                 and float(np.nanmax(np.ptp(path, axis=0))) > 0.5)
        info[k] = {"pos": pos, "path": path if moved else None, "label": f"T{k}",
                   "hidden": False}
    # A centroid on top of a target (a single target, say) is named in the target's label.
    c = info.get(-1)
    if c and c["pos"]:
        for k, v in info.items():
            if k >= 0 and v["pos"] and math.dist(v["pos"], c["pos"]) < 0.5:
                v["label"] += " (= centroid)"
                c["hidden"] = True
                break
    return info


def obstacle_centres(np, ob, t):
    """(x, y) of an obstacle's axis (cylinder) or centre (sphere) at the times t, as a target
    with the same motion moves (common/target_motion.hpp)."""
    t = np.asarray(t, dtype=float)
    m = ob["motion"]
    if m["type"] == "constant_velocity":
        return ob["x"] + m["vx"] * t, ob["y"] + m["vy"] * t
    if m["type"] == "circle":
        a = m["omega"] * t + math.radians(m["phase_deg"])
        return ob["x"] + m["radius"] * np.cos(a), ob["y"] + m["radius"] * np.sin(a)
    return np.full(t.shape, ob["x"]), np.full(t.shape, ob["y"])


def obstacle_tracks(np, obstacles, t0, t1):
    """Per obstacle: where it is drawn. "start"/"end" (x, y) at t0 and t1, "path" (K, 2) of
    its centre from t0 to t1 (None when it does not move), and for a moving one "closest"
    (t, x, y) where it was when a body came closest (summary.json min_margin_t; None when
    that is not strictly inside the run)."""
    out = []
    for ob in obstacles:
        m = ob["motion"]
        n = 2
        if m["type"] == "circle":
            turns = abs(m["omega"]) * (t1 - t0) / (2 * math.pi)
            n = int(min(5000, max(200, math.ceil(turns * 90))))
        ts = np.linspace(t0, t1, n)
        xs, ys = obstacle_centres(np, ob, ts)
        path = np.column_stack([xs, ys])
        moves = bool(np.ptp(path, axis=0).max() > 1e-9)
        closest = None
        tc = ob.get("closest_t")
        if moves and tc is not None and t0 < tc < t1:
            cx, cy = obstacle_centres(np, ob, np.array([tc]))
            closest = (tc, float(cx[0]), float(cy[0]))
            # Not drawn on top of the start or end drawing (it would hide nothing new).
            if min(math.dist(closest[1:], (xs[0], ys[0])),
                   math.dist(closest[1:], (xs[-1], ys[-1]))) < ob["radius"]:
                closest = None
        out.append({"ob": ob, "start": (float(xs[0]), float(ys[0])),
                    "end": (float(xs[-1]), float(ys[-1])), "path": path if moves else None,
                    "closest": closest})
    return out


def obstacle_extent(np, tracks, with_clearance):
    """(K, 2) corner points of every drawn obstacle (for the axis limits)."""
    pts = []
    for tr in tracks:
        ob = tr["ob"]
        r = ob["radius"] + (ob["clearance"] if with_clearance else 0.0)
        centres = [tr["start"], tr["end"]] + ([tr["closest"][1:]] if tr["closest"] else [])
        if tr["path"] is not None:
            centres += [tuple(p) for p in tr["path"]]
        for cx, cy in centres:
            pts += [(cx - r, cy - r), (cx + r, cy + r)]
    return np.array(pts) if pts else np.zeros((0, 2))


# --------------------------------------------------------------------------------------------
# Drawing
# --------------------------------------------------------------------------------------------

def uav_colours(plt, np, n):
    if n <= MANY_UAVS:
        cmap = plt.get_cmap("tab10")
        return [cmap(i) for i in range(n)]
    cmap = plt.get_cmap("turbo")
    return [cmap(x) for x in np.linspace(0.05, 0.95, n)]


def title_for(summary, what):
    return f"{summary['scenario']}: {what}"


def subtitle_for(summary, run):
    bits = [f"{run.n_uavs} UAV{'s' if run.n_uavs != 1 else ''}",
            f"t = {run.times[0]:g}-{run.times[-1]:g} s"]
    for key in ("repulsion", "assignment"):
        if isinstance(summary.get(key), str):
            bits.append(f"{key} {summary[key]}")
    return ", ".join(bits)


def style_handles(Line2D, targets, have_paths):
    h = [Line2D([], [], color="0.2", lw=1.5, label="UAV body"),
         Line2D([], [], color="0.2", lw=1.0, ls="--", label="sensor footprint (ground)"),
         Line2D([], [], color="0.2", marker="o", ls="", label="start"),
         Line2D([], [], color="0.2", marker="^", ls="", label="end")]
    if any(k >= 0 and v["pos"] for k, v in targets.items()):
        h.append(Line2D([], [], color="red", marker="*", markersize=13, markeredgecolor="k",
                        ls="", label="target (final position)"))
    if targets.get(-1, {}).get("pos") and not targets[-1]["hidden"]:
        h.append(Line2D([], [], color="0.35", marker="X", markersize=9, markeredgecolor="k",
                        ls="", label="centroid (final)"))
    if have_paths:
        h.append(Line2D([], [], color="red", lw=1.0, ls=":", label="target / centroid path"))
    return h


def add_uav_colourbar(plt, mpl, fig, ax, colours, ids, **kw):
    cmap = mpl.colors.ListedColormap(colours)
    bounds = list(range(len(ids) + 1))
    norm = mpl.colors.BoundaryNorm(bounds, cmap.N)
    sm = mpl.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=ax, **kw)
    step = max(1, int(math.ceil(len(ids) / 12)))
    ticks = list(range(0, len(ids), step))
    cb.set_ticks([i + 0.5 for i in ticks])
    cb.set_ticklabels([str(ids[i]) for i in ticks])
    cb.set_label("UAV id")
    return cb


def draw_targets_2d(ax, targets, label_ids=True):
    for k, v in targets.items():
        if v["path"] is not None:
            ax.plot(v["path"][:, 0], v["path"][:, 1], ":", color="red" if k >= 0 else "0.35",
                    lw=1.0, zorder=3)
    for k, v in targets.items():
        if not v["pos"] or v["hidden"]:
            continue
        x, y = v["pos"]
        if k >= 0:
            ax.plot(x, y, "*", color="red", markersize=15, markeredgecolor="k", zorder=6)
            if label_ids:
                ax.annotate(v["label"], (x, y), xytext=(7, 7), textcoords="offset points",
                            color="darkred", fontsize=9, fontweight="bold", zorder=7)
        else:
            ax.plot(x, y, "X", color="0.35", markersize=10, markeredgecolor="k", zorder=5)


OBSTACLE_STYLE = {"cylinder": {"face": (0.45, 0.45, 0.45), "edge": "0.2"},
                  "sphere": {"face": (0.72, 0.5, 0.25), "edge": (0.42, 0.26, 0.08)}}


def obstacle_label(ob, when=None):
    text = f"O{ob['id']}" + (f" t={when:g}s" if when is not None else "")
    return text + (" breached" if ob["breached"] else "")


def obstacle_instances(tr, t0, t1):
    """Where one obstacle is drawn: (kind, t, (x, y)), kind "static", or for a moving one
    "start" (t0), "closest" (a body's closest approach) and "end" (t1)."""
    if tr["path"] is None:
        return [("static", None, tr["end"])]
    out = [("start", t0, tr["start"])]
    if tr["closest"]:
        out.append(("closest", tr["closest"][0], tr["closest"][1:]))
    return out + [("end", t1, tr["end"])]


def draw_obstacles_2d(ax, tracks, t0, t1, labels=True):
    """Top view: each obstacle as a filled circle (a sphere: its widest section) and its
    clearance as a dashed ring; a moving one filled at t1, outlined dotted at t0 and solid at
    a body's closest approach, and the path of its centre (dash-dot)."""
    from matplotlib.patches import Circle
    for tr in tracks:
        ob = tr["ob"]
        st = OBSTACLE_STYLE[ob["shape"]]
        r, rc = ob["radius"], ob["radius"] + ob["clearance"]
        lc = "red" if ob["breached"] else st["edge"]
        if tr["path"] is not None:
            ax.plot(tr["path"][:, 0], tr["path"][:, 1], "-.", color=st["edge"], lw=1.0,
                    zorder=1)
        for kind, when, (x, y) in obstacle_instances(tr, t0, t1):
            solid = kind in ("static", "end")
            if solid:
                ax.add_patch(Circle((x, y), r, fc=st["face"] + (0.4,), ec=st["edge"], lw=1.0,
                                    zorder=1))
            else:
                ax.add_patch(Circle((x, y), r, fill=False, ls=":" if kind == "start" else "-",
                                    lw=1.3, ec=st["edge"], zorder=1))
            ax.add_patch(Circle((x, y), rc, fill=False, ls="--", lw=1.0 if solid else 0.8,
                                ec=lc, alpha=1.0 if solid else 0.7, zorder=1))
            if labels:
                text = obstacle_label(ob, when) + (" closest" if kind == "closest" else "")
                # The closest-approach label goes below its ring, the others above.
                below = kind == "closest"
                ax.annotate(text, (x, y - rc if below else y + rc),
                            xytext=(0, -1 if below else 1), textcoords="offset points",
                            ha="center", va="top" if below else "bottom",
                            fontsize=8 if solid else 7,
                            color=lc if ob["breached"] else ("0.1" if solid else "0.35"),
                            zorder=7 if solid else 1, annotation_clip=True)


def draw_obstacles_3d(ax, np, tracks, t0, t1):
    """3-D: cylinders (z 0..height) and spheres as translucent surfaces; a moving one solid
    at t1, as a dotted wireframe at t0 and a solid one at a body's closest approach, and the
    path of its centre (dash-dot)."""
    th = np.linspace(0, 2 * np.pi, 37)
    for tr in tracks:
        ob = tr["ob"]
        st = OBSTACLE_STYLE[ob["shape"]]
        r = ob["radius"]
        zc = ob["z"] if ob["shape"] == "sphere" else 0.0
        if tr["path"] is not None:
            ax.plot(tr["path"][:, 0], tr["path"][:, 1], np.full(len(tr["path"]), zc), "-.",
                    color=st["edge"], lw=1.0)
        for kind, when, (cx, cy) in obstacle_instances(tr, t0, t1):
            solid = kind in ("static", "end")
            ls = ":" if kind == "start" else "-"
            if ob["shape"] == "cylinder":
                h = ob["height"]
                X = cx + r * np.cos(th)
                Y = cy + r * np.sin(th)
                if solid:
                    ax.plot_surface(np.vstack([X, X]), np.vstack([Y, Y]),
                                    np.vstack([np.zeros_like(X), np.full_like(X, h)]),
                                    color=st["face"], alpha=0.22, linewidth=0, shade=False)
                for z in (0.0, h):
                    ax.plot(X, Y, np.full_like(X, z), ls, color=st["edge"], lw=0.8)
                if not solid:
                    for a in np.linspace(0, 2 * np.pi, 8, endpoint=False):
                        ax.plot([cx + r * np.cos(a)] * 2, [cy + r * np.sin(a)] * 2, [0, h],
                                ls, color=st["edge"], lw=0.6)
                top = h
            else:
                u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 25), np.linspace(0, np.pi, 13))
                X = cx + r * np.cos(u) * np.sin(v)
                Y = cy + r * np.sin(u) * np.sin(v)
                Z = zc + r * np.cos(v)
                if solid:
                    ax.plot_surface(X, Y, Z, color=st["face"], alpha=0.3, linewidth=0,
                                    shade=False)
                else:
                    ax.plot_wireframe(X, Y, Z, rstride=3, cstride=3, color=st["edge"],
                                      lw=0.5, linestyles=ls)
                top = zc + r
            text = obstacle_label(ob, when) + (" closest" if kind == "closest" else "")
            ax.text(cx, cy, top * 1.02, text, fontsize=8 if solid else 7,
                    color="red" if ob["breached"] else "0.1", ha="center")


def obstacle_handles(Line2D, Patch, tracks, t0, t1, clearance):
    shapes = {tr["ob"]["shape"] for tr in tracks}
    h = []
    for shape, what in (("cylinder", "cylinder obstacle"),
                        ("sphere", "sphere" + (" (widest section)" if clearance
                                               else " obstacle"))):
        if shape in shapes:
            st = OBSTACLE_STYLE[shape]
            h.append(Patch(fc=st["face"] + ((0.4,) if clearance else (0.3,)), ec=st["edge"],
                           label=what))
    if clearance:
        h.append(Line2D([], [], color="0.2", ls="--", lw=1.0, label="obstacle clearance"))
    if any(tr["path"] is not None for tr in tracks):
        h.append(Patch(fill=False, ec="0.2", ls=":", lw=1.3,
                       label=f"moving: at t = {t0:g} s"))
        if any(tr["closest"] for tr in tracks):
            h.append(Patch(fill=False, ec="0.2", ls="-", lw=1.3,
                           label="moving: at closest approach"))
        h.append(Patch(fc=(0.45, 0.45, 0.45, 0.4), ec="0.2",
                       label=f"moving: at t = {t1:g} s"))
        h.append(Line2D([], [], color="0.2", ls="-.", lw=1.0, label="moving: centre's path"))
    if clearance and any(tr["ob"]["breached"] for tr in tracks):
        h.append(Line2D([], [], color="red", ls="--", lw=1.0, label="clearance breached"))
    return h


def square_limits(xs, ys, pad_frac=0.06, min_span=10.0):
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    span = max(x1 - x0, y1 - y0, min_span) * (1 + 2 * pad_frac)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    return (cx - span / 2, cx + span / 2), (cy - span / 2, cy + span / 2)


def finite_extent(np, *arrays):
    xs, ys = [], []
    for a in arrays:
        a = np.asarray(a, dtype=float).reshape(-1, a.shape[-1])
        good = np.all(np.isfinite(a[:, :2]), axis=1)
        if good.any():
            xs += [float(a[good, 0].min()), float(a[good, 0].max())]
            ys += [float(a[good, 1].min()), float(a[good, 1].max())]
    return xs, ys


def endpoints(np, run):
    """For every UAV with rows: (column j, first tick, last tick) as three int arrays."""
    has = run.present.any(axis=0)
    j = np.flatnonzero(has)
    first = run.present.argmax(axis=0)[has]
    last = (run.n_ticks - 1 - run.present[::-1].argmax(axis=0))[has]
    return j, first, last


def plot_3d(plt, mpl, np, run, summary, targets, idx, tracks=()):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    t0, t1 = float(run.times[0]), float(run.times[-1])
    N = run.n_uavs
    colours = uav_colours(plt, np, N)
    fig = plt.figure(figsize=(11, 7.5))
    ax = fig.add_subplot(projection="3d")
    pos, foot = run.pos[idx], run.foot[idx]
    for j in range(N):
        c = colours[j]
        ax.plot(pos[:, j, 0], pos[:, j, 1], pos[:, j, 2], "-", color=c, lw=1.4)
        ax.plot(foot[:, j, 0], foot[:, j, 1], np.zeros(len(idx)), "--", color=c, lw=0.9)
    js, first, last = endpoints(np, run)
    if js.size:
        cs = np.array([colours[j] for j in js]).reshape(-1, 4)
        p0, p1, f0 = run.pos[first, js], run.pos[last, js], run.foot[first, js]
        ax.scatter(p0[:, 0], p0[:, 1], p0[:, 2], c=cs, marker="o", s=30, edgecolors="k",
                   depthshade=False)
        ax.scatter(f0[:, 0], f0[:, 1], np.zeros(len(js)), c=cs, marker="o", s=12,
                   depthshade=False)
        ax.scatter(p1[:, 0], p1[:, 1], p1[:, 2], c=cs, marker="^", s=30, edgecolors="k",
                   depthshade=False)
        if N > MANY_UAVS:
            for k, j in enumerate(js):
                ax.text(p0[k, 0], p0[k, 1], p0[k, 2] + 1.5, str(run.ids[j]), fontsize=7,
                        color="0.15")
    for k, v in targets.items():
        if v["path"] is not None:
            ax.plot(v["path"][:, 0], v["path"][:, 1], np.zeros(len(v["path"])), ":",
                    color="red" if k >= 0 else "0.35", lw=1.0)
        if not v["pos"] or v["hidden"]:
            continue
        x, y = v["pos"]
        if k >= 0:
            ax.scatter([x], [y], [0], marker="*", s=220, color="red", edgecolors="k",
                       depthshade=False, zorder=10)
            ax.text(x, y, 1.0, " " + v["label"], color="darkred", fontsize=9, fontweight="bold")
        else:
            ax.scatter([x], [y], [0], marker="X", s=90, color="0.35", edgecolors="k",
                       depthshade=False, zorder=9)
    if tracks:
        draw_obstacles_3d(ax, np, tracks, t0, t1)

    tpos = [v["pos"] for v in targets.values() if v["pos"]]
    extents = [run.pos, run.foot, np.array(tpos) if tpos else np.zeros((0, 2))]
    if tracks:
        extents.append(obstacle_extent(np, tracks, with_clearance=False))
    xs, ys = finite_extent(np, *extents)
    xl, yl = square_limits(xs, ys)
    ax.set_xlim(*xl)
    ax.set_ylim(*yl)
    zmax = float(np.nanmax(run.pos[..., 2])) if np.isfinite(run.pos[..., 2]).any() else 1.0
    for tr in tracks:
        ob = tr["ob"]
        zmax = max(zmax, ob["height"] if ob["shape"] == "cylinder" else ob["z"] + ob["radius"])
    ax.set_zlim(0, max(zmax, 1.0) * 1.15)
    ax.set_box_aspect((1, 1, 0.4))
    ax.view_init(elev=24, azim=-60)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    fig.suptitle(title_for(summary, "3-D trajectories") + "\n" + subtitle_for(summary, run),
                 fontsize=12)

    have_paths = any(v["path"] is not None for v in targets.values())
    handles = style_handles(Line2D, targets, have_paths)
    if tracks:
        handles += obstacle_handles(Line2D, Patch, tracks, t0, t1, clearance=False)
    if N <= MANY_UAVS:
        handles = [Line2D([], [], color=colours[j], lw=2, label=f"UAV {run.ids[j]}")
                   for j in range(N)] + handles
        fig.legend(handles=handles, loc="center right", fontsize=9, framealpha=0.9)
        ax.set_position([-0.04, -0.1, 0.84, 1.12])
    else:
        fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=8, framealpha=0.9)
        ax.set_position([-0.05, 0.02, 0.93, 1.0])
        add_uav_colourbar(plt, mpl, fig, None, colours, list(run.ids),
                          cax=fig.add_axes([0.89, 0.25, 0.018, 0.5]))
    return fig


def plot_top(plt, mpl, np, run, summary, targets, idx, tracks=()):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle
    t0, t1 = float(run.times[0]), float(run.times[-1])
    N = run.n_uavs
    colours = uav_colours(plt, np, N)
    fig, (ax_full, ax_zoom) = plt.subplots(1, 2, figsize=(15, 7.6))
    pos, foot = run.pos[idx], run.foot[idx]
    js, first, last = endpoints(np, run)
    cs = np.array([colours[j] for j in js]).reshape(-1, 4)
    p0, p1, f1 = run.pos[first, js, :2], run.pos[last, js, :2], run.foot[last, js]
    ends = list(p1) + list(f1)
    for ax in (ax_full, ax_zoom):
        for j in range(N):
            c = colours[j]
            # The footprint runs cot(phi) * rz ahead of the body, so the two paths nearly
            # coincide from above: the body is a broad translucent band, the footprint a
            # thin dashed line on top of it.
            ax.plot(pos[:, j, 0], pos[:, j, 1], "-", color=c, lw=3.0, alpha=0.45, zorder=2,
                    solid_capstyle="butt")
            ax.plot(foot[:, j, 0], foot[:, j, 1], "--", color=c, lw=1.0, zorder=3)
        if js.size:
            ax.scatter(p0[:, 0], p0[:, 1], c=cs, marker="o", s=36, edgecolors="k", zorder=4)
            ax.scatter(p1[:, 0], p1[:, 1], c=cs, marker="^", s=49, edgecolors="k", zorder=4)
            ax.scatter(f1[:, 0], f1[:, 1], c=cs, marker="o", s=16, edgecolors="k",
                       linewidths=0.6, zorder=8)
        if ax is ax_full and N > MANY_UAVS:
            for k, j in enumerate(js):
                ax.annotate(str(run.ids[j]), p0[k], xytext=(4, 4), textcoords="offset points",
                            fontsize=7, color="0.15")
        draw_targets_2d(ax, targets)
        if tracks:
            draw_obstacles_2d(ax, tracks, t0, t1)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")

    tpos = [v["pos"] for v in targets.values() if v["pos"]]
    extents = [run.pos, run.foot, np.array(tpos) if tpos else np.zeros((0, 2))]
    if tracks:
        extents.append(obstacle_extent(np, tracks, with_clearance=True))
    xs, ys = finite_extent(np, *extents)
    xl, yl = square_limits(xs, ys)
    ax_full.set_xlim(*xl)
    ax_full.set_ylim(*yl)
    ax_full.set_title("full view")

    zx, zy = finite_extent(np, np.array(ends) if ends else np.zeros((0, 2)),
                           np.array(tpos) if tpos else np.zeros((0, 2)))
    if zx:
        zxl, zyl = square_limits(zx, zy, pad_frac=0.12, min_span=20.0)
        ax_zoom.set_xlim(*zxl)
        ax_zoom.set_ylim(*zyl)
        ax_full.add_patch(Rectangle((zxl[0], zyl[0]), zxl[1] - zxl[0], zyl[1] - zyl[0],
                                    fill=False, ls=":", lw=1.0, ec="0.3", zorder=1))
    ax_zoom.set_title("zoom on the end positions (dotted box at left)")

    fig.suptitle(title_for(summary, "top view (x-y)") + "\n" + subtitle_for(summary, run),
                 fontsize=12)
    have_paths = any(v["path"] is not None for v in targets.values())
    handles = style_handles(Line2D, targets, have_paths)
    handles[0] = Line2D([], [], color="0.2", lw=3.0, alpha=0.45, label="UAV body")
    handles.insert(4, Line2D([], [], color="0.2", marker="o", markersize=4, ls="",
                             markeredgecolor="k", label="final footprint"))
    if tracks:
        handles += obstacle_handles(Line2D, Patch, tracks, t0, t1, clearance=True)
    if N <= MANY_UAVS:
        handles = [Line2D([], [], color=colours[j], lw=2, label=f"UAV {run.ids[j]}")
                   for j in range(N)] + handles
        fig.legend(handles=handles, loc="center right", fontsize=9, framealpha=0.9)
        fig.subplots_adjust(left=0.05, right=0.83, top=0.87, bottom=0.08, wspace=0.18)
    else:
        fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=8, framealpha=0.9)
        # Obstacles add legend rows: keep them below the x labels.
        rows = math.ceil(len(handles) / 5)
        bottom = 0.13 + (0.025 * (rows - 2) if tracks and rows > 2 else 0.0)
        fig.subplots_adjust(left=0.05, right=0.92, top=0.87, bottom=bottom, wspace=0.15)
        add_uav_colourbar(plt, mpl, fig, [ax_full, ax_zoom], colours, list(run.ids),
                          shrink=0.8, pad=0.02)
    return fig


def plot_min_separation(plt, np, run, summary, idx, every):
    fig, ax = plt.subplots(figsize=(11, 5.5))
    radius = float(summary["collision_radius"])
    collision = summary.get("collision")
    head = title_for(summary, "minimum pairwise body distance (3-D)")
    sub = subtitle_for(summary, run)
    if isinstance(collision, bool):
        pairs = summary.get("collision_pairs")
        n_pairs = len(pairs) if isinstance(pairs, list) else None
        sub += ", collision: " + (("YES" + (f" ({n_pairs} pair{'s' if n_pairs != 1 else ''})"
                                            if n_pairs else "")) if collision else "no")
    ax.set_title(head + "\n" + sub, fontsize=12)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("min distance between two UAV bodies [m]")
    ax.grid(True, which="both", alpha=0.3)

    if run.n_uavs < 2:
        ax.text(0.5, 0.5, "a single UAV: no pairs", transform=ax.transAxes, ha="center",
                fontsize=14)
        ax.axhline(radius, color="red", ls="--", lw=1.2)
        return fig

    t = run.times[idx]
    d = min_separation(np, run.pos[idx])
    label = "min over pairs" + (f" (1 in {every} recorded ticks)" if every > 1 else "")
    ax.plot(t, d, "-", color="tab:blue", lw=1.5, label=label)
    good = d[np.isfinite(d)]
    lo = float(good.min()) if good.size else radius
    hi = float(good.max()) if good.size else radius
    m = summary.get("min_pair_distance")
    if m is not None:
        lo = min(lo, float(m["value"]))
    use_log = lo > 0 and hi / max(lo, 1e-12) > 10
    if use_log:
        ax.set_yscale("log")
        ax.set_ylim(min(lo, radius) / 1.6, max(hi, radius) * 1.6)
    else:
        ax.set_ylim(0, max(hi, radius) * 1.1)
    ymin = ax.get_ylim()[0]
    ax.axhspan(ymin, radius, color="red", alpha=0.08, lw=0)
    ax.axhline(radius, color="red", ls="--", lw=1.2, label=f"collision radius {radius:g} m")
    if m is not None:
        pair = m["pair"]
        ax.plot([m["t"]], [m["value"]], "v", color="red", markeredgecolor="k", markersize=9,
                zorder=5, clip_on=False, label=f"minimum {m['value']:.3g} m at t = {m['t']:g} s "
                                f"(UAVs {pair[0]}, {pair[1]}; every simulated tick)")
    ax.set_xlim(float(run.times[0]), float(run.times[-1]))
    ax.legend(loc="best", fontsize=9, framealpha=0.9)
    fig.tight_layout()
    return fig


def assignment_steps(np, run, j):
    """Change points of UAV j's assignment: (t, value) arrays for a steps-post plot, exact
    (from every recorded tick); NaN where the UAV has no row."""
    a = run.assigned[:, j].astype(float)
    a[a < -1] = np.nan
    change = np.flatnonzero((a[1:] != a[:-1]) & ~(np.isnan(a[1:]) & np.isnan(a[:-1]))) + 1
    pts = np.concatenate(([0], change))
    t = np.append(run.times[pts], run.times[-1])
    v = np.append(a[pts], a[-1])
    return t, v


def plot_assignment(plt, mpl, np, run, summary, targets):
    from matplotlib.patches import Patch
    N = run.n_uavs
    values = sorted(set(int(v) for v in np.unique(run.assigned) if v >= -1)
                    | set(k for k in targets if k >= -1))
    labels = {v: ("centroid" if v < 0 else f"target {v}") for v in values}
    head = title_for(summary, "task assignment over time") + "\n" + subtitle_for(summary, run)
    t0, t1 = float(run.times[0]), float(run.times[-1])

    if N <= MANY_UAVS:
        colours = uav_colours(plt, np, N)
        fig, ax = plt.subplots(figsize=(11, 5))
        # One evenly spaced row per assignment (centroid, target 1, ...), whatever the ids.
        row = {v: i for i, v in enumerate(values)}
        lookup = np.full(max(values) + 2, np.nan)
        for v, i in row.items():
            lookup[v + 1] = i
        spread = 0.3 if N > 1 else 0.0
        for j in range(N):
            off = (j / (N - 1) - 0.5) * spread if N > 1 else 0.0
            t, v = assignment_steps(np, run, j)
            y = np.full(v.shape, np.nan)
            good = np.isfinite(v)
            y[good] = lookup[v[good].astype(np.int64) + 1]
            ax.plot(t, y + off, drawstyle="steps-post", color=colours[j], lw=2,
                    label=f"UAV {run.ids[j]}")
        ax.set_yticks(range(len(values)))
        ax.set_yticklabels([labels[v] for v in values])
        ax.set_ylim(-0.5, len(values) - 0.5)
        ax.set_xlim(t0, t1)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("assigned to")
        ax.grid(True, axis="x", alpha=0.3)
        for i in range(len(values)):
            ax.axhline(i, color="0.85", lw=0.8, zorder=0)
        ax.set_title(head, fontsize=12)
        if N > 1:
            ax.text(0.995, 0.01, "lines offset vertically so coinciding UAVs stay visible",
                    transform=ax.transAxes, ha="right", va="bottom", fontsize=8, color="0.4")
        ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=9)
        fig.tight_layout()
        return fig

    # Many UAVs: UAVs per target over time (steps) and a UAV x time raster.
    fig, (ax_n, ax_r) = plt.subplots(2, 1, figsize=(12, 9), sharex=True,
                                     gridspec_kw={"height_ratios": [1, 2.6]})
    cat_colours = {}
    tab = plt.get_cmap("tab10")
    k = 0
    for v in values:
        if v < 0:
            cat_colours[v] = (0.6, 0.6, 0.6, 1.0)
        else:
            cat_colours[v] = tab(k % 10)
            k += 1
    a = run.assigned
    # Down-sample columns for huge runs, keeping the last tick (both panels are at most a
    # few thousand pixels wide anyway).
    step = max(1, int(math.ceil(run.n_ticks / 4000)))
    cols = tick_indices(np, run.n_ticks, step)
    # Stacked: how many UAVs hold each assignment (targets at the bottom, centroid on top).
    lower = np.zeros(len(cols))
    for v in [v for v in values if v >= 0] + [v for v in values if v < 0]:
        upper = lower + (a[cols] == v).sum(axis=1)
        ax_n.fill_between(run.times[cols], lower, upper, step="post", color=cat_colours[v],
                          lw=0, label=labels[v])
        lower = upper
    ax_n.set_ylim(0, N)
    ax_n.set_ylabel("UAVs assigned (stacked)")
    ax_n.grid(True, alpha=0.3)
    ax_n.set_title(head, fontsize=12)

    cat_index = {v: i for i, v in enumerate(values)}
    grid = np.full(a.shape, np.nan)
    for v, i in cat_index.items():
        grid[a == v] = i
    cmap = mpl.colors.ListedColormap([cat_colours[v] for v in values])
    cmap.set_bad("white")
    norm = mpl.colors.BoundaryNorm(np.arange(len(values) + 1) - 0.5, cmap.N)
    ax_r.imshow(np.ma.masked_invalid(grid[cols].T), aspect="auto", interpolation="nearest",
                origin="lower", cmap=cmap, norm=norm,
                extent=(t0, t1, -0.5, N - 0.5))
    ystep = max(1, int(math.ceil(N / 25)))
    ax_r.set_yticks(range(0, N, ystep))
    ax_r.set_yticklabels([str(run.ids[j]) for j in range(0, N, ystep)], fontsize=8)
    ax_r.set_ylabel("UAV id")
    ax_r.set_xlabel("t [s]")
    ax_r.set_xlim(t0, t1)
    ax_r.legend(handles=[Patch(color=cat_colours[v], label=labels[v]) for v in values],
                loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=9)
    fig.tight_layout()
    return fig


def minmax_decimate(np, t, y, max_points):
    """(t, y) thinned to at most about max_points points without losing a peak: per window
    its smallest and its largest value, in time order (NaN where a window has none)."""
    n = len(t)
    if n <= max_points:
        return t, y
    w = int(math.ceil(n / max(1, max_points // 2)))
    nw = int(math.ceil(n / w))
    pad = nw * w - n
    yy = np.concatenate([y, np.full(pad, np.nan)]).reshape(nw, w)
    good = np.isfinite(yy)
    lo = np.where(good, yy, np.inf).argmin(axis=1)
    hi = np.where(good, yy, -np.inf).argmax(axis=1)
    base = np.arange(nw) * w
    first, second = np.minimum(lo, hi), np.maximum(lo, hi)
    idx = np.column_stack([base + first, base + second]).reshape(-1)
    keep = good.any(axis=1).repeat(2)
    yo = np.where(keep, np.concatenate([y, np.full(pad, np.nan)])[idx], np.nan)
    return np.concatenate([t, np.full(pad, t[-1])])[idx], yo


def limits_series(np, run, params):
    """The six quantities of limits.png: (name, times, (T', N) values) -- v, omega, vz at
    every recorded tick; |u1|, |u2|, |u3| rebuilt from consecutive recorded ticks (the
    interval [t_k, t_k+1) is drawn at t_k)."""
    rate = run.rate
    out = [("v", run.times, rate[:, :, 0]), ("omega", run.times, rate[:, :, 1]),
           ("vz", run.times, rate[:, :, 2])]
    if run.n_ticks < 2:
        empty = np.full((1, run.n_uavs), np.nan)
        return out + [(k, run.times[:1], empty) for k in ("u1", "u2", "u3")]
    dt = np.diff(run.times)[:, None]
    d = np.diff(rate, axis=0)
    scale = (params["m"], params["J"], 1.0)
    for i, key in enumerate(("u1", "u2", "u3")):
        out.append((key, run.times[:-1], np.abs(scale[i] * d[:, :, i] / dt)))
    return out


LIMIT_PANELS = {
    # key: (title, unit, bound symbol, signed)
    "v": ("speed v", "m/s", None, True),
    "omega": ("turn rate ω", "rad/s", "ω_max", True),
    "vz": ("climb rate vz", "m/s", "vz_max", True),
    "u1": ("|u1| (thrust)", "N", "u1_max", False),
    "u2": ("|u2| (yaw torque)", "N m", "u2_max", False),
    "u3": ("|u3| (vertical acceleration)", "m/s²", "u3_max", False),
}


def plot_limits(plt, mpl, np, run, summary, limits, params, params_known):
    from matplotlib.lines import Line2D
    N = run.n_uavs
    colours = uav_colours(plt, np, N)
    fig, axes = plt.subplots(3, 2, figsize=(14, 10.5), sharex=True)
    series = {k: (t, y) for k, t, y in limits_series(np, run, params)}
    layout = (("v", 0, 0), ("omega", 1, 0), ("vz", 2, 0), ("u1", 0, 1), ("u2", 1, 1),
              ("u3", 2, 1))
    t0, t1 = float(run.times[0]), float(run.times[-1])
    dt = summary.get("dt")
    every = 1
    if _is_number(dt) and dt > 0 and run.n_ticks > 1:
        every = max(1, int(round(float(np.median(np.diff(run.times))) / float(dt))))
    # With per-UAV limits the swarm-wide bounds are black, so no UAV colour is mistaken for them.
    swarm_colour = "black" if limits.get("own") else "red"
    for key, r, c in layout:
        ax = axes[r][c]
        title, unit, sym, signed = LIMIT_PANELS[key]
        t, y = series[key]
        for j in range(N):
            tt, yy = minmax_decimate(np, t, y[:, j], MAX_DRAWN_TICKS)
            ax.plot(tt, yy, "-", color=colours[j], lw=1.1 if N <= MANY_UAVS else 0.7)
        lim = limits[key]
        own = limits.get("own", [])
        swarm_flown = len(own) < N  # some UAV flies the swarm-wide set
        if key == "v":
            lo, hi = lim["bounds"]
            bounds = [(b, f"{name} = {b:g}", up)
                      for b, name, up in ((lo, "v_min", False), (hi, "v_max", True))
                      if b is not None]
            seen_lo, seen_hi = lim["min"], lim["max"]
            note = f"every tick (summary.json): {seen_lo:.4g} to {seen_hi:.4g}"
            band = (f"band [{'-∞' if lo is None else f'{lo:g}'}, "
                    f"{'∞' if hi is None else f'{hi:g}'}]") if bounds else ""
            unbounded = "" if bounds else " (unbounded)"
        else:
            b = lim["bound"]
            bounds = []
            if b is not None:
                bounds = [(b, f"{sym} = {b:g}", True)] + ([(-b, None, False)] if signed
                                                          else [])
            seen_lo, seen_hi = (-lim["max_abs"], lim["max_abs"]) if signed \
                else (0.0, lim["max_abs"])
            note = f"every tick (summary.json): max {lim['max_abs']:.4g}"
            band = f"bound {b:g}" if b is not None else ""
            unbounded = "" if b is not None else " (unbounded)"
        own_lines = []
        if own:
            # Each UAV's own bounds (envelope.uav_limits), one dashed line per distinct value
            # in the colour of its first UAV; a value equal to a drawn swarm-wide bound is
            # that line already. The extremes are over every UAV, each set's own.
            if not swarm_flown:
                bounds = []
                band = ""
            drawn = {round(bv, 12) for bv, _, _ in bounds}
            by_value = {}
            for ls in own:
                if key == "v":
                    lo_o, hi_o = ls["v"]["bounds"]
                    vals_o = [(lo_o, "v_min", False), (hi_o, "v_max", True)]
                else:
                    bo = ls[key]["bound"]
                    vals_o = [] if bo is None else (
                        [(bo, sym, True)] + ([(-bo, sym, False)] if signed else []))
                for value, name, upper in vals_o:
                    if value is None or round(value, 12) in drawn:
                        continue
                    by_value.setdefault((value, name, upper), []).append(ls["uav"])
            index = {uid: j for j, uid in enumerate(run.ids)}
            for (value, name, upper), uids in sorted(by_value.items(), key=lambda kv: kv[0][0]):
                colour = colours[index[uids[0]]] if uids[0] in index else "black"
                label = (f"{name} = {value:g} (UAV {', '.join(str(u) for u in uids)})"
                         if upper or not signed or key == "v" else None)
                own_lines.append((value, label, colour))
            sets = ([lim] if swarm_flown else []) + [ls[key] for ls in own]
            if key == "v":
                seen_lo = min(d["min"] for d in sets)
                seen_hi = max(d["max"] for d in sets)
                note = f"every tick (summary.json): {seen_lo:.4g} to {seen_hi:.4g}"
            else:
                m_all = max(d["max_abs"] for d in sets)
                seen_lo, seen_hi = (-m_all, m_all) if signed else (0.0, m_all)
                note = f"every tick (summary.json): max {m_all:.4g}"
            if own_lines:
                unbounded = ""
                band = (band + "; " if band else "") + "own bounds: UAV colours"
        for value, label, colour in own_lines:
            ax.axhline(value, color=colour, ls="--", lw=1.2, zorder=5)
            if label:
                ax.annotate(label, (0.0, value), xycoords=("axes fraction", "data"),
                            xytext=(4, 3), textcoords="offset points", ha="left",
                            va="bottom", fontsize=8, color=colour)
        for value, label, _ in bounds:
            ax.axhline(value, color=swarm_colour, ls="--", lw=1.2, zorder=5)
            if label:
                ax.annotate(label, (1.0, value), xycoords=("axes fraction", "data"),
                            xytext=(-4, 3), textcoords="offset points", ha="right",
                            va="bottom", fontsize=8, color=swarm_colour)
        good = y[np.isfinite(y)]
        vals = [float(good.min()), float(good.max())] if good.size else []
        vals += [seen_lo, seen_hi] + [b for b, _, _ in bounds] + [b for b, _, _ in own_lines]
        lo_y, hi_y = min(vals), max(vals)
        if not signed:
            lo_y = 0.0
        if signed and key != "v":
            m = max(abs(lo_y), abs(hi_y), 1e-9)
            lo_y, hi_y = -m, m
        span = max(hi_y - lo_y, 1e-9)
        ax.set_ylim(lo_y - (0.08 * span if (signed or lo_y < 0) else 0.0), hi_y + 0.12 * span)
        ylo, yhi = ax.get_ylim()
        for value, _, upper in bounds:
            if upper:
                ax.axhspan(value, yhi, color=swarm_colour, alpha=0.07, lw=0)
            else:
                ax.axhspan(ylo, value, color=swarm_colour, alpha=0.07, lw=0)
        ax.set_ylim(ylo, yhi)
        ax.set_title(f"{title} [{unit}]{unbounded}\n{note}" + (f"; {band}" if band else ""),
                     fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.set_xlim(t0, t1)
        if r == 2:
            ax.set_xlabel("t [s]")

    mass = (f"m = {params['m']:g} kg, J = {params['J']:g} kg m² (replay.html)" if params_known
            else "m = J = 1 ASSUMED: no replay.html of this run to read them from")
    how = ("u rebuilt from the recorded states: u1 = m Δv/Δt, u2 = J Δω/Δt, u3 = Δvz/Δt "
           f"({mass})" + (f"\ntrajectory.csv holds 1 tick in {every}, so each u is the mean over "
                          f"{every} held inputs" if every > 1 else ""))
    fig.suptitle(title_for(summary, "vehicle limits (MODEL.md §11), bounds dashed") + "\n"
                 + subtitle_for(summary, run) + "\n" + how, fontsize=11)
    top = 0.86 if every == 1 else 0.845
    bound_h = Line2D([], [], color=swarm_colour, ls="--", lw=1.2, label="bound (swarm-wide)")
    extra = []
    if limits.get("own"):
        extra = [Line2D([], [], color="grey", ls="--", lw=1.2,
                        label="a UAV's own bound\n(its colour)")]
    if N <= MANY_UAVS:
        handles = [Line2D([], [], color=colours[j], lw=2, label=f"UAV {run.ids[j]}")
                   for j in range(N)] + [bound_h] + extra
        fig.legend(handles=handles, loc="center right", fontsize=9, framealpha=0.9)
        fig.subplots_adjust(left=0.06, right=0.87, top=top, bottom=0.06, hspace=0.38,
                            wspace=0.16)
    else:
        fig.legend(handles=[bound_h] + extra, loc="lower center", fontsize=9, framealpha=0.9,
                   ncol=1 + len(extra))
        fig.subplots_adjust(left=0.06, right=0.9, top=top, bottom=0.08, hspace=0.38,
                            wspace=0.16)
        add_uav_colourbar(plt, mpl, fig, list(axes.ravel()), colours, list(run.ids),
                          shrink=0.8, pad=0.02)
    return fig


# --------------------------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------------------------

def parse_args(argv):
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Draw trajectories_3d.png, top_view.png, min_separation.png and "
                    "assignment.png (and limits.png when the scenario has vehicle limits) "
                    "for a finished `swarm run` into its output folder; obstacles are drawn "
                    "in the 3-D and top views.")
    p.add_argument("out_dir", metavar="OUT_DIR",
                   help="output folder of a run (holds trajectory.csv and summary.json)")

    def positive(s):
        try:
            n = int(s)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {s!r}") from None
        if n < 1:
            raise argparse.ArgumentTypeError("must be >= 1")
        return n

    p.add_argument("--every-n", type=positive, default=None, metavar="N",
                   help="use every N-th recorded tick (plus the last) for the trajectory and "
                        "min-separation plots; default: automatic (at most "
                        f"{MAX_DRAWN_TICKS} drawn ticks, and the separation at full resolution "
                        "unless that is very large). Assignment changes are always exact.")
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    out_dir = args.out_dir
    if not os.path.isdir(out_dir):
        what = "not a folder" if os.path.exists(out_dir) else "no such folder"
        return fail(f"{out_dir}: {what}", EXIT_BAD_INPUT)

    try:
        import numpy as np
    except ImportError as e:
        return fail(f"numpy is not available to {sys.executable} ({e}); "
                    "run with /usr/bin/python3 (Debian python3-matplotlib)", EXIT_FAILURE)
    try:
        summary_path = os.path.join(out_dir, "summary.json")
        summary = read_summary(summary_path)
        envelope = read_envelope(summary, summary_path)
        limits = envelope["limits"]
        run = read_trajectory(np, os.path.join(out_dir, "trajectory.csv"),
                              want_rates=limits is not None)
    except InputError as e:
        return fail(f"{e}; no plots written", EXIT_BAD_INPUT)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib as mpl
        import matplotlib.pyplot as plt
    except ImportError as e:
        return fail(f"matplotlib is not available to {sys.executable} ({e}); "
                    "run with /usr/bin/python3 (Debian python3-matplotlib)", EXIT_FAILURE)

    T, N = run.n_ticks, run.n_uavs
    if args.every_n is not None:
        every_traj = every_sep = args.every_n
    else:
        every_traj = max(1, int(math.ceil(T / MAX_DRAWN_TICKS)))
        pairs = N * (N - 1) / 2
        every_sep = max(1, int(math.ceil(T * pairs / MAX_SEPARATION_PAIRS)))
    idx_traj = tick_indices(np, T, every_traj)
    idx_sep = tick_indices(np, T, every_sep)
    targets = target_info(np, run, summary)
    tracks = obstacle_tracks(np, envelope["obstacles"], float(run.times[0]),
                             float(run.times[-1]))
    names = PLOT_NAMES + ((LIMITS_PLOT,) if limits else ())
    page_params = read_page_params(os.path.join(out_dir, "replay.html"), summary) \
        if limits else None

    plt.rcParams.update({"figure.dpi": 100, "savefig.dpi": 110})
    makers = {
        "trajectories_3d.png": lambda: plot_3d(plt, mpl, np, run, summary, targets, idx_traj,
                                               tracks),
        "top_view.png": lambda: plot_top(plt, mpl, np, run, summary, targets, idx_traj,
                                         tracks),
        "min_separation.png": lambda: plot_min_separation(plt, np, run, summary, idx_sep,
                                                          every_sep),
        "assignment.png": lambda: plot_assignment(plt, mpl, np, run, summary, targets),
        LIMITS_PLOT: lambda: plot_limits(plt, mpl, np, run, summary, limits,
                                         page_params or {"m": 1.0, "J": 1.0},
                                         page_params is not None),
    }
    temps = {}
    try:
        for name in names:
            fig = makers[name]()
            tmp = os.path.join(out_dir, f".{name}.{os.getpid()}.partial")
            temps[name] = tmp
            try:
                fig.savefig(tmp, format="png")
            finally:
                plt.close(fig)
        for name in names:
            os.replace(temps.pop(name), os.path.join(out_dir, name))
    except Exception as e:  # noqa: BLE001 - report any drawing failure, clean up, exit 1
        for tmp in temps.values():
            try:
                os.remove(tmp)
            except OSError:
                pass
        return fail(f"plotting failed: {type(e).__name__}: {e}; no plots written",
                    EXIT_FAILURE)

    if not limits:
        # A limits.png of an earlier run in this folder does not belong to this one.
        try:
            os.remove(os.path.join(out_dir, LIMITS_PLOT))
        except OSError:
            pass
    note = f" (1 in {every_traj} recorded ticks drawn)" if every_traj > 1 else ""
    if tracks:
        moving = sum(tr["path"] is not None for tr in tracks)
        note += (f"; {len(tracks)} obstacle{'s' if len(tracks) != 1 else ''} drawn"
                 + (f" ({moving} moving)" if moving else ""))
    if limits and page_params is None:
        note += "; limits.png: m = J = 1 assumed (no replay.html of this run)"
    print(f"plots in {out_dir}: {', '.join(names)}{note}")
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
