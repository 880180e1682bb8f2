#!/usr/bin/env python3
"""Runs an experiment script's quick mode and checks what it wrote: the CSV columns, one row
per case, values that hold by construction (a makespan at least the fleet lower bound, a
completion rate in [0, 1], ratios that agree with their parts), an SVG that parses.

  check_experiments.py fleet-scaling|fault-campaign|bad-flags ROVERLOOP WORKDIR
"""
import csv
import os
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


def run_script(name, roverloop, *args):
    cmd = [os.path.join(ROOT, "scripts", name), "--roverloop", roverloop, *args]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {done.returncode}:\n{done.stdout}\n{done.stderr}")
    return done.stdout


def read_csv(path, columns):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    check(rows and rows[0] == columns, f"{path}: columns {rows[0] if rows else None}, expected {columns}")
    return [dict(zip(columns, r)) for r in rows[1:]]


def svg_elements(path, tag):
    root = ElementTree.parse(path).getroot()
    return root.findall(".//{http://www.w3.org/2000/svg}" + tag)


def fleet_scaling(roverloop, work):
    # central is skipped on 4 rovers, as the full sweep skips it above its limit.
    out = run_script("fleet-scaling", roverloop, "--quick", "--central-max", "2", "--out", work)
    columns = ["rovers", "jobs", "facilities", "dispatch", "delivered", "makespan_planned", "makespan",
               "lower_bound", "makespan_over_bound", "jobs_per_1000", "repairs", "messages", "auction_rounds",
               "bids", "wall_s", "cpu_s", "real_time_factor", "note"]
    rows = read_csv(os.path.join(work, "fleet-scaling.csv"), columns)
    check([(r["rovers"], r["dispatch"]) for r in rows] ==
          [(str(n), rule) for n in (1, 2, 4) for rule in ("auction", "round-robin", "central")],
          f"fleet-scaling: rows {[(r['rovers'], r['dispatch']) for r in rows]}")
    for r in rows:
        what = f"fleet-scaling {r['rovers']} rovers, {r['dispatch']}"
        if r["rovers"] == "4" and r["dispatch"] == "central":
            check(r["note"] == "skipped (> --central-max 2)" and r["makespan"] == "" and r["jobs"] == "8",
                  f"{what}: not skipped: {r}")
            continue
        n, jobs, span, bound = int(r["rovers"]), int(r["jobs"]), int(r["makespan"]), int(r["lower_bound"])
        check(jobs == 2 * n and int(r["delivered"]) == jobs, f"{what}: {r['delivered']}/{jobs} delivered, "
              "expected every one of 2 per rover (no faults)")
        check(0 < bound <= span, f"{what}: makespan {span} below the fleet lower bound {bound}")
        check(abs(float(r["makespan_over_bound"]) - span / bound) < 1e-3, f"{what}: makespan_over_bound")
        check(abs(float(r["jobs_per_1000"]) - 1000 * jobs / span) < 1e-2, f"{what}: jobs_per_1000")
        check(int(r["makespan_planned"]) >= bound, f"{what}: planned makespan below the bound")
        check(float(r["wall_s"]) > 0 and float(r["real_time_factor"]) > 0, f"{what}: wall time")
        check(float(r["cpu_s"]) > 0, f"{what}: CPU time")
        check(int(r["messages"]) > 0 and int(r["repairs"]) >= 0, f"{what}: messages, repairs")
        auction_rounds = int(r["auction_rounds"])
        check((auction_rounds >= jobs) if (r["dispatch"] == "auction" and n > 1) else auction_rounds == 0,
              f"{what}: {auction_rounds} auction rounds")
        check(r["note"] == "", f"{what}: note {r['note']!r}")
    one = {r["makespan"] for r in rows if r["rovers"] == "1"}
    check(len(one) == 1, f"fleet-scaling: one rover gets every job whatever the rule, makespans {one}")
    check(len(svg_elements(os.path.join(work, "fleet-scaling.svg"), "polyline")) == 12,
          "fleet-scaling.svg: 4 panels x 3 rules of lines")
    check("makespan_over_bound" in out.splitlines()[0], "fleet-scaling: the table's header on stdout")


def fault_campaign(roverloop, work):
    run_script("fault-campaign", roverloop, "--quick", "--out", work)
    kinds = ["duration_change", "facility_breakdown", "energy_loss", "rover_disabled", "agent_lost"]
    rules = ["auction", "round-robin", "central"]
    summary = read_csv(os.path.join(work, "fault-campaign.csv"),
                       ["kind", "dispatch", "runs", "faults_per_run", "completion_rate", "missions_completed",
                        "missions_failed", "growth_mean_pct", "growth_worst_pct", "repairs_per_run"])
    run_columns = ["kind", "dispatch", "seed", "faults", "delivered", "jobs", "completion", "completed", "makespan",
                   "baseline_makespan", "lower_bound", "growth_pct", "repairs", "agents_lost", "rovers_disabled",
                   "lost_on_board", "failed", "failure", "trace_hash"]
    runs = read_csv(os.path.join(work, "fault-campaign-runs.csv"), run_columns)
    check([(r["kind"], r["dispatch"]) for r in summary] == [(k, d) for k in kinds for d in rules],
          f"fault-campaign: summary rows {[(r['kind'], r['dispatch']) for r in summary]}")
    check(len(runs) == 2 * len(kinds) * len(rules), f"fault-campaign: {len(runs)} runs, expected 2 seeds x 15")
    for r in runs:
        what = f"fault-campaign {r['kind']}, {r['dispatch']}, seed {r['seed']}"
        delivered, jobs = int(r["delivered"]), int(r["jobs"])
        check(0 <= delivered <= jobs == 4, f"{what}: {delivered}/{jobs} delivered")
        check(0.0 <= float(r["completion"]) <= 1.0 and abs(float(r["completion"]) - delivered / jobs) < 1e-6,
              f"{what}: completion {r['completion']}")
        check(r["completed"] == ("1" if delivered == jobs else "0"), f"{what}: completed {r['completed']}")
        if r["completed"] == "1":
            span, base = int(r["makespan"]), int(r["baseline_makespan"])
            check(span >= int(r["lower_bound"]) > 0, f"{what}: makespan {span} below the bound {r['lower_bound']}")
            check(abs(float(r["growth_pct"]) - 100.0 * (span - base) / base) < 1e-3, f"{what}: growth")
        else:
            check(r["growth_pct"] == "", f"{what}: a growth for a mission not completed")
        if r["kind"] == "agent_lost":
            check(r["agents_lost"] == r["faults"] and r["faults"] in ("0", "1"), f"{what}: agents lost")
            check("did not join" not in r["failure"], f"{what}: the mission never started ({r['failure']})")
        if r["kind"] == "rover_disabled":
            check(r["rovers_disabled"] == r["faults"] and int(r["faults"]) <= 1, f"{what}: rovers disabled")
        if r["kind"] not in ("agent_lost", "rover_disabled"):
            check(r["agents_lost"] == "0" and r["rovers_disabled"] == "0", f"{what}: a rover lost without cause")
        check((r["failed"] == "1") == (r["failure"] != "") and not (r["failed"] == "1" and r["completed"] == "1"),
              f"{what}: failed {r['failed']}, failure {r['failure']!r}")
        check(len(r["trace_hash"]) == 16, f"{what}: trace hash {r['trace_hash']!r}")
        check(0 <= int(r["lost_on_board"]) <= jobs - delivered, f"{what}: {r['lost_on_board']} lost on board")
        if r["kind"] not in ("agent_lost", "rover_disabled"):
            check(r["lost_on_board"] == "0", f"{what}: items lost on board without a rover lost")
    check(any(r["kind"] == "agent_lost" and r["agents_lost"] == "1" for r in runs),
          "fault-campaign: no agent was lost in the agent_lost runs (the relay never cut a link)")
    for s in summary:
        sel = [r for r in runs if r["kind"] == s["kind"] and r["dispatch"] == s["dispatch"]]
        what = f"fault-campaign summary {s['kind']}, {s['dispatch']}"
        rate = float(s["completion_rate"])
        check(0.0 <= rate <= 1.0 and abs(rate - sum(float(r["completion"]) for r in sel) / len(sel)) < 1e-4,
              f"{what}: completion rate {rate}")
        check(int(s["runs"]) == len(sel) and int(s["missions_completed"]) == sum(r["completed"] == "1" for r in sel),
              f"{what}: runs, missions completed")
        check(int(s["missions_failed"]) == sum(r["failed"] == "1" for r in sel), f"{what}: missions failed")
        if s["growth_mean_pct"]:
            check(float(s["growth_worst_pct"]) >= float(s["growth_mean_pct"]), f"{what}: worst below mean")
    check(len(svg_elements(os.path.join(work, "fault-campaign.svg"), "rect")) > 1, "fault-campaign.svg: no bars")
    # The agent losses happen at the same cycle every time: a second campaign traces the same.
    again = os.path.join(work, "again")
    run_script("fault-campaign", roverloop, "--quick", "--kinds", "agent_lost", "--out", again)
    lost = lambda rows: [r for r in rows if r["kind"] == "agent_lost"]
    first, second = lost(runs), lost(read_csv(os.path.join(again, "fault-campaign-runs.csv"), run_columns))
    differ = [f"{a['dispatch']}, seed {a['seed']}: {a['trace_hash']} ({a['failure'] or 'no failure'}) then "
              f"{b['trace_hash']} ({b['failure'] or 'no failure'})"
              for a, b in zip(first, second) if a["trace_hash"] != b["trace_hash"]]
    check(len(first) == len(second) and not differ,
          "fault-campaign: agent_lost runs gave other trace hashes the second time: " + "; ".join(differ))


def bad_flags(roverloop, work):
    for script, args, words in (("fleet-scaling", ["--rovers", "1,x"], "--rovers '1,x'"),
                                ("fleet-scaling", ["--jobs-per-rover", "1"], "--jobs-per-rover 1"),
                                ("fault-campaign", ["--kinds", "meteor"], "unknown 'meteor'"),
                                ("fault-campaign", ["--roverloop", os.path.join(work, "none")], "not an executable")):
        cmd = [os.path.join(ROOT, "scripts", script), "--roverloop", roverloop, *args, "--out", work]
        done = subprocess.run(cmd, capture_output=True, text=True)
        check(done.returncode == 1 and words in done.stderr,
              f"{' '.join(cmd)}: exit {done.returncode}, stderr {done.stderr!r}: expected 1 and {words!r}")


def main(argv):
    if len(argv) != 4 or argv[1] not in ("fleet-scaling", "fault-campaign", "bad-flags"):
        sys.exit(__doc__)
    work = argv[3]
    os.makedirs(work, exist_ok=True)
    {"fleet-scaling": fleet_scaling, "fault-campaign": fault_campaign, "bad-flags": bad_flags}[argv[1]](argv[2], work)
    for f in failures:
        print("FAILED:", f)
    print(f"{argv[1]}: {len(failures)} failed checks")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
