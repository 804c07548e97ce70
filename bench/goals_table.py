# SPDX-License-Identifier: MIT
"""The goals table every section of docs/benchmarks.md ends with (bench/run.py
and its section modules): one row per goal, its target, what was measured,
and whether it was met (with the note of a miss or of a goal not measured)."""
from __future__ import annotations

from typing import Callable, List


def verdict(gl: dict, yes: str = "yes", no: str = "no") -> str:
    if gl["met"] is None:
        return f"not measured: {gl.get('note', '')}"
    if gl["met"]:
        return yes
    return f"{no}: {gl['note']}" if gl.get("note") else no


def write(w: Callable[[str], None], goals: List[dict], label: str = "goal") -> None:
    w(f"| {label} | target | measured | met |")
    w("|---|---|---|---|")
    for gl in goals:
        w(f"| {gl['goal']} | {gl['target']} | {gl['measured']} | {verdict(gl)} |")
    w("")
