"""Benchmark of traces (not a test): what a trace every 10 ms costs the 30 ms control loop of
bench_control_loop.py, measured in one process, and the memory it takes a row.

    python benchmarks/bench_trace.py [SIMULATED_SECONDS [PROGRAM.c [DIALECT]]]
    valgrind --tool=callgrind --collect-atstart=no --toggle-collect=functools_reduce \
        python benchmarks/bench_trace.py --one traced|plain [SIMULATED_SECONDS [PROGRAM.c [DIALECT]]]

Prints the real-time factor with and without the trace and their ratio (aim: at most 1.15), by
wall and by CPU time (the steadier on a shared machine), the time to write the CSV, and the
bytes a row of the trace holds: the memory a traced run's result keeps beyond an untraced
one's (tracemalloc), over the rows (aim: at most 100). Given a program file (dialect robotc2
unless named, e.g. programs/track_circle.c, whose powers change at every turn), the same for
it instead of the control loop. With `--one`, one run after a warm-up, inside functools.reduce
so that callgrind counts its instructions alone (the machine's load does not move them): the
traced run's count over the untraced run's is the trace's cost.
"""

from __future__ import annotations

import functools
import sys
import time
import tracemalloc
from pathlib import Path

from bench_control_loop import PROGRAM

from nxtemu.api import load_source, run_program


def _best_times(program, seconds: float, rounds: int) -> tuple[dict[str, tuple[float, float]], object]:
    """The best wall and CPU time of each run, untraced and traced, taken in turn round after
    round, so that a load that comes and goes on a shared machine weighs on both alike; the
    CPU time leaves out the time other processes held the core."""
    best = {"plain": (float("inf"), float("inf")), "traced": (float("inf"), float("inf"))}
    result = None
    for _ in range(rounds):
        for name, options in (("plain", {}), ("traced", {"trace_period_s": 0.01})):
            wall, cpu = time.perf_counter(), time.process_time()
            run = run_program(program, time_limit_s=seconds, **options)
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            best[name] = (min(best[name][0], wall), min(best[name][1], cpu))
            if options:
                result = run
    return best, result


def _kept_bytes(program, seconds: float, **options) -> tuple[int, object]:
    """The memory the result of a run holds (allocated during the run and still alive)."""
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    result = run_program(program, time_limit_s=seconds, **options)
    kept = tracemalloc.get_traced_memory()[0] - before
    tracemalloc.stop()
    return kept, result


def main() -> None:
    args = sys.argv[1:]
    one = None
    if args[:1] == ["--one"]:
        if len(args) < 2 or args[1] not in ("traced", "plain"):
            sys.exit("bench_trace.py: --one takes traced or plain")
        one, args = args[1], args[2:]
    seconds = float(args[0]) if args else 60.0
    if len(args) > 1:
        path = Path(args[1])
        name, dialect = path.name, args[2] if len(args) > 2 else "robotc2"
        program = load_source(path.read_text(), str(path), dialect=dialect)
    else:
        name = "the 30 ms control loop"
        program = load_source(PROGRAM, "control_loop.c", dialect="robotc4")
    if one is not None:
        options = {"trace_period_s": 0.01} if one == "traced" else {}
        run_program(program, time_limit_s=seconds, **options)  # the warm-up: imports, caches
        functools.reduce(lambda _, __: run_program(program, time_limit_s=seconds, **options), range(1), None)
        return
    rounds = 5
    best, result = _best_times(program, seconds, rounds)
    (plain, plain_cpu), (traced, traced_cpu) = best["plain"], best["traced"]
    trace = result.trace
    start = time.perf_counter()
    trace.to_csv()
    csv_s = time.perf_counter() - start
    print(f"{seconds:g} s of {name}, best of {rounds} taken in turn (wall; CPU)")
    print(f"  no trace:          {seconds / plain:8.0f}x real time; {seconds / plain_cpu:.0f}x")
    print(f"  trace every 10 ms: {seconds / traced:8.0f}x real time; {seconds / traced_cpu:.0f}x, "
          f"{len(trace.rows)} rows")
    print(f"  traced / untraced: {traced / plain:.2f} wall, {traced_cpu / plain_cpu:.2f} CPU (aim <= 1.15)")
    print(f"  writing its CSV:   {csv_s:.3f} s ({csv_s / traced * 100:.0f}% of the traced run)")
    memory_s = min(seconds, 120.0)
    untraced_kept, _ = _kept_bytes(program, memory_s)
    traced_kept, traced_result = _kept_bytes(program, memory_s, trace_period_s=0.01)
    rows = len(traced_result.trace.rows)
    print(f"  memory of the trace: {(traced_kept - untraced_kept) / rows:.0f} bytes a row "
          f"({rows} rows of {len(traced_result.trace.columns)} columns over {memory_s:g} s; aim <= 100)")


if __name__ == "__main__":
    main()
