"""What the experiment scripts share (scripts/fleet-scaling, scripts/fault-campaign,
scripts/fleet-bench): running roverloop, a text table, CSV, and SVG line plots written
with the standard library only."""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class ArgumentParser(argparse.ArgumentParser):
    """argparse's parser, but a bad flag exits with 1 (bad input, as roverloop does), naming it."""

    def error(self, message):
        self.print_usage(sys.stderr)
        sys.exit(f"{self.prog}: {message} (see --help)")


def roverloop_path(script, given=None):
    """The roverloop binary to run: `given`, else build/cli/roverloop; exits when it is not built."""
    path = given or os.path.join(ROOT, "build/cli/roverloop")
    if not os.access(path, os.X_OK):
        sys.exit(f"{script}: {path} is not an executable roverloop: build it (scripts/test), or give its path")
    return path


def generate(roverloop, path, rovers, jobs, facilities, seed, family=None, battery="loose"):
    """Writes a generated scenario (`roverloop generate`) to `path`."""
    cmd = [roverloop, "generate", "--rovers", str(rovers), "--jobs", str(jobs), "--facilities", str(facilities),
           "--battery", battery, "--seed", str(seed), "--out", path]
    if family:
        cmd += ["--family", family]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {done.returncode}:\n{done.stderr}")


def clear_out(out):
    """Makes the folder `out` of a run, without the report and trace of an earlier one."""
    os.makedirs(out, exist_ok=True)
    for stale in ("report.json", "trace.pb"):
        if os.path.exists(os.path.join(out, stale)):
            os.remove(os.path.join(out, stale))


def finish_run(process, out):
    """Waits for `process`, a `roverloop run` (or `coordinator`) writing into `out` with its
    stderr in out/stderr.txt; its report.json, or None when it stopped without
    one (the wall-clock cap). Exits on any other failure (bad input, a crash)."""
    code = process.wait()
    report = os.path.join(out, "report.json")
    if code in (0, 2) and os.path.exists(report):
        with open(report) as f:
            return json.load(f)
    if code == 2:
        return None
    with open(os.path.join(out, "stderr.txt")) as f:
        sys.exit(f"{' '.join(process.cmd)} exited {code}:\n{f.read()}")


def run(roverloop, scenario, out, *flags):
    """Runs `roverloop run` to its end, writing into `out` (its output in out/stdout.txt and
    out/stderr.txt); its report (see finish_run)."""
    clear_out(out)
    cmd = [roverloop, "run", scenario, "--out", out, *flags]
    with open(os.path.join(out, "stdout.txt"), "w") as stdout, open(os.path.join(out, "stderr.txt"), "w") as stderr:
        process = subprocess.Popen(cmd, stdout=stdout, stderr=stderr)
    process.cmd = cmd
    return finish_run(process, out)


def print_table(columns, rows):
    """Prints `rows` (lists of values) under `columns`, right-aligned; floats with 3 significant
    decimals at most, None as '-'."""
    def text(v):
        if v is None:
            return "-"
        if isinstance(v, float):
            return f"{v:.3f}" if abs(v) < 100 else f"{v:.1f}"
        return str(v)
    cells = [[text(v) for v in row] for row in rows]
    widths = [max([len(c)] + [len(r[i]) for r in cells]) for i, c in enumerate(columns)]
    print("  ".join(c.rjust(w) for c, w in zip(columns, widths)))
    for r in cells:
        print("  ".join(v.rjust(w) for v, w in zip(r, widths)))


def write_csv(path, columns, rows):
    """Writes `rows` under the header `columns`; None becomes an empty cell."""
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(columns)
        for row in rows:
            out.writerow("" if v is None else (f"{v:.6g}" if isinstance(v, float) else v) for v in row)


COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def _panel(x, y, w, h, title, xs, series, log_x, log_y, x_label):
    """The SVG elements of one line plot in the box (x, y, w, h): `series` [(name, ys)], each ys
    aligned with `xs`, None for a missing point."""
    m_left, m_right, m_top, m_bottom = 56, 110, 28, 36
    fx = (lambda v: math.log2(v)) if log_x else float
    fy = (lambda v: math.log10(v)) if log_y else float
    points = [v for _, ys in series for v in ys if v is not None and (not log_y or v > 0)]
    x0, x1 = min(fx(v) for v in xs), max(fx(v) for v in xs)
    if points:
        y0, y1 = min(fy(v) for v in points), max(fy(v) for v in points)
    else:
        y0, y1 = 0.0, 1.0
    if not log_y:
        y0 = min(0.0, y0)
    pad = (y1 - y0) * 0.05 or 0.5
    y1 += pad
    if log_y:
        y0 -= pad
    px = lambda v: x + m_left + (fx(v) - x0) / ((x1 - x0) or 1) * (w - m_left - m_right)
    py = lambda v: y + h - m_bottom - (fy(v) - y0) / ((y1 - y0) or 1) * (h - m_top - m_bottom)
    out = [f'<text x="{x + m_left}" y="{y + 18}" font-size="13">{title}</text>',
           f'<line x1="{x + m_left}" y1="{y + h - m_bottom}" x2="{x + w - m_right}" y2="{y + h - m_bottom}" stroke="black"/>',
           f'<line x1="{x + m_left}" y1="{y + m_top}" x2="{x + m_left}" y2="{y + h - m_bottom}" stroke="black"/>',
           f'<text x="{x + (w - m_right + m_left) / 2:.1f}" y="{y + h - 6}" text-anchor="middle">{x_label}</text>']
    for v in xs:
        out.append(f'<text x="{px(v):.1f}" y="{y + h - m_bottom + 14}" text-anchor="middle">{v}</text>')
    if log_y:  # a tick at each power of ten
        y0, y1 = math.floor(y0), math.ceil(y1)
        ticks = [float(t) for t in range(int(y0), int(y1) + 1)]
    else:
        ticks = [y0 + (y1 - y0) * k / 4 for k in range(5)]
    tick_format = "g" if log_y else ".3g"
    for t in ticks:
        value = 10 ** t if log_y else t
        ty = py(value)
        out.append(f'<text x="{x + m_left - 4}" y="{ty + 4:.1f}" text-anchor="end">{value:{tick_format}}</text>')
        out.append(f'<line x1="{x + m_left}" y1="{ty:.1f}" x2="{x + w - m_right}" y2="{ty:.1f}" stroke="#ddd"/>')
    for i, (name, ys) in enumerate(series):
        c = COLOURS[i % len(COLOURS)]
        pts = [(px(a), py(b)) for a, b in zip(xs, ys) if b is not None and (not log_y or b > 0)]
        if pts:
            out.append(f'<polyline fill="none" stroke="{c}" stroke-width="1.5" points="'
                       + " ".join(f"{a:.1f},{b:.1f}" for a, b in pts) + '"/>')
            out += [f'<circle cx="{a:.1f}" cy="{b:.1f}" r="2.5" fill="{c}"/>' for a, b in pts]
        out.append(f'<text x="{x + w - m_right + 8}" y="{y + m_top + 8 + 14 * i}" fill="{c}">{name}</text>')
    return out


def write_svg(path, panels, columns=1, width=640, height=340):
    """Writes line plots side by side in one self-contained SVG. Each panel is a dict with
    `title`, `xs`, `series` [(name, ys)], and optionally `log_x`, `log_y`, `x_label`."""
    rows = (len(panels) + columns - 1) // columns
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width * columns}" height="{height * rows}" '
           'font-family="sans-serif" font-size="11">',
           f'<rect width="{width * columns}" height="{height * rows}" fill="white"/>']
    for k, p in enumerate(panels):
        out += _panel((k % columns) * width, (k // columns) * height, width, height, p["title"], p["xs"],
                      p["series"], p.get("log_x", False), p.get("log_y", False), p.get("x_label", ""))
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def write_bars(path, panels, width=720, height=300):
    """Writes grouped bar charts, one above the other, in one self-contained SVG. Each panel is a
    dict with `title`, `groups` (the x categories) and `series` [(name, values)], one value per
    group, None for a missing bar."""
    m_left, m_right, m_top, m_bottom = 56, 110, 28, 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height * len(panels)}" '
           'font-family="sans-serif" font-size="11">',
           f'<rect width="{width}" height="{height * len(panels)}" fill="white"/>']
    for k, p in enumerate(panels):
        y = k * height
        values = [v for _, vs in p["series"] for v in vs if v is not None]
        lo, hi = min([0.0] + values), max([0.0] + values)
        hi = hi + (hi - lo) * 0.05 or 1.0
        plot_h = height - m_top - m_bottom
        py = lambda v: y + m_top + (hi - v) / ((hi - lo) or 1) * plot_h
        group_w = (width - m_left - m_right) / max(1, len(p["groups"]))
        bar_w = group_w * 0.8 / max(1, len(p["series"]))
        out += [f'<text x="{m_left}" y="{y + 18}" font-size="13">{p["title"]}</text>',
                f'<line x1="{m_left}" y1="{py(0):.1f}" x2="{width - m_right}" y2="{py(0):.1f}" stroke="black"/>',
                f'<line x1="{m_left}" y1="{y + m_top}" x2="{m_left}" y2="{y + height - m_bottom}" stroke="black"/>']
        for t in range(5):
            v = lo + (hi - lo) * t / 4
            out.append(f'<text x="{m_left - 4}" y="{py(v) + 4:.1f}" text-anchor="end">{v:.3g}</text>')
            out.append(f'<line x1="{m_left}" y1="{py(v):.1f}" x2="{width - m_right}" y2="{py(v):.1f}" stroke="#ddd"/>')
        for g, group in enumerate(p["groups"]):
            gx = m_left + g * group_w
            out.append(f'<text x="{gx + group_w / 2:.1f}" y="{y + height - m_bottom + 14}" '
                       f'text-anchor="middle">{group}</text>')
            for i, (_, vs) in enumerate(p["series"]):
                if vs[g] is None:
                    continue
                top, bottom = sorted((py(vs[g]), py(0)))
                out.append(f'<rect x="{gx + group_w * 0.1 + i * bar_w:.1f}" y="{top:.1f}" width="{bar_w:.1f}" '
                           f'height="{max(0.5, bottom - top):.1f}" fill="{COLOURS[i % len(COLOURS)]}"/>')
        for i, (name, _) in enumerate(p["series"]):
            out.append(f'<text x="{width - m_right + 8}" y="{y + m_top + 8 + 14 * i}" '
                       f'fill="{COLOURS[i % len(COLOURS)]}">{name}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
