#!/usr/bin/python3
"""Prints the findings of a sweep from what `frictionlab sweep` wrote (sweep.csv and sweep.json)."""
import json
import os
import sys

import numpy as np
import pandas as pd

pd.set_option("display.width", 250)
pd.set_option("display.max_rows", 500)

path = sys.argv[1] if len(sys.argv) > 1 else "results/sweep.csv"
target = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-6
sweep = pd.read_csv(path)
meta = json.load(open(os.path.splitext(path)[0] + ".json"))
env = meta["environment"]
print(f'sweep of {meta["cases"]} cases in {meta["wall_s"]:.1f} s with {meta["config"]["jobs"]} jobs on {env["cpu"]} '
      f'(frictionlab {env["frictionlab"]}, SUNDIALS {env["sundials"]}, {env["build_type"]})')
print("statuses:", ", ".join(f"{k} {v}" for k, v in meta["statuses"].items()))
ran = sweep[sweep.status.isin(["ok", "unstable"])].copy()
ran["bulk"] = ran.bulk_modulus_Pa.map(lambda b: "incompressible" if np.isinf(b) else f"{b:.0e} Pa")
print(f'reference trust: median {ran.reference_trust_m.median():.2e} m, worst {ran.reference_trust_m.max():.2e} m')

act = ran[(ran.system == "actuator") & (ran.model == "second-order")]
if "scenario" not in act:
    act = act.assign(scenario="figure3-step")
# Every method the sweep ran, from its JSON (the registry's description): the
# reference method and each method's family, so a new method is reported too.
families = {m["name"]: m["family"] for m in meta["config"]["methods"]}
reference = meta["config"]["reference"]["methods"][0]
others = [m for m in families if m != reference]


def cheapest_table(rows, title):
    good = rows[(rows.status == "ok") & (rows.err_linf_m <= target)]
    print(f"\n{title}: cheapest setting reaching err_linf_m <= {target:g} m (actuator, second-order jack):")
    if good.empty:
        print("  no method reaches it")
        return
    cheapest = good.loc[good.groupby(["bulk", "mass_kg", "method"]).wall_s.idxmin()]
    wall = cheapest.pivot_table(index=["bulk", "mass_kg"], columns="method", values="wall_s")
    setting = cheapest.pivot_table(index=["bulk", "mass_kg"], columns="method", values="accuracy_setting",
                                   aggfunc="first")
    columns = {}
    for method in families:
        columns[f"{method} setting"] = setting.get(method)
        columns[f"{method} wall_s"] = wall.get(method)
    table = pd.DataFrame(columns).reindex(rows.groupby(["bulk", "mass_kg"]).size().index)
    for method in others:
        if f"{method} wall_s" in table and f"{reference} wall_s" in table:
            table[f"{method} / {reference}"] = table[f"{method} wall_s"] / table[f"{reference} wall_s"]
    print(table.to_string(float_format=lambda x: f"{x:.4g}"))
    for method in others:
        column = f"{method} / {reference}"
        if column not in table:
            continue
        ratio = table[column].dropna()
        if ratio.empty:
            print(f"{method} reaches {target:g} m in none of the (mass, stiffness) cases on its ladder")
            continue
        print(f"{method} / {reference} wall time at that accuracy: min {ratio.min():.3g}, median {ratio.median():.3g}, "
              f"max {ratio.max():.3g}; {reference} cheaper in {int((ratio > 1).sum())} of {len(ratio)} (mass, stiffness) "
              f"cases; {method} reaches {target:g} m in {table[f'{method} wall_s'].notna().sum()} of {len(table)}")


def tracking_table(rows, title):
    # Each method at its finest setting: did it get the switching right?
    finest = rows[rows.status == "ok"].copy()
    finest["knob"] = finest.accuracy_setting.str.split("=").str[1].astype(float)
    finest = finest.loc[finest.groupby(["bulk", "mass_kg", "method"]).knob.idxmin()]
    summary = finest.groupby("method").agg(
        transitions_min=("stick_slip_transitions", "min"), transitions_max=("stick_slip_transitions", "max"),
        events_missed=("events_missed", "sum"), events_spurious=("events_spurious", "sum"),
        event_time_err_max_s=("event_time_err_s", "max"), lost_motion_err_max_s=("lost_motion_err_s", "max"),
        err_linf_max_m=("err_linf_m", "max"))
    print(f"\n{title}: every method at its finest setting, over all (mass, stiffness) cases:")
    print(summary.to_string(float_format=lambda x: f"{x:.3g}"))


for scenario, rows in act.groupby("scenario", sort=False):
    cheapest_table(rows, scenario)
    tracking_table(rows, scenario)

paper = "borello-fixed"  # the paper's scheme: its stability bound is the study's point
fixed = act[act.method == paper].copy()
if not fixed.empty:
    fixed["h"] = fixed.accuracy_setting.str.split("=").str[1].astype(float)
    fixed = fixed[fixed.scenario == fixed.scenario.iloc[0]]  # the bound does not depend on the input
    stable = fixed[fixed.status == "ok"].groupby(["bulk", "mass_kg"]).h.max()
    bound = fixed.groupby(["bulk", "mass_kg"]).explicit_step_bound_s.first()
    print(f"\nlargest stable {paper} step on the ladder against the computed forward-Euler bound:")
    print(pd.DataFrame({"largest stable h": stable, "bound": bound}).to_string(float_format=lambda x: f"{x:.3g}"))

first = ran[(ran.model == "first-order") & ran.method.map(families).eq("event-driven")]
if not first.empty:
    if "scenario" in first:
        first = first[first.scenario == first.scenario.iloc[0]]
    best = first.loc[first.groupby("mass_kg").err_linf_m.idxmin()].sort_values("mass_kg")
    print("\nfirst-order degraded model against the second-order reference (max position error):")
    print(best[["mass_kg", "model_err_linf_m"]].to_string(index=False, float_format=lambda x: f"{x:.3g}"))
