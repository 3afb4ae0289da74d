"""Logical inferences per second of the TR deductive engine on naive reverse of 30 elements.

The classic benchmark: ``nrev`` of a 30-element list makes 496 logical inferences (31 calls
of nrev, 465 of append). The program below is compiled by cogbaxter's QuLog compiler; the
same-run baseline is the same algorithm written directly in Python over the same cons
cells (one Python call per inference, no unification), so the ratio says what the logic
engine costs over hand-written code.

    .venv/bin/python bench/tr_lips.py [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import time

from cogbaxter.tr import load
from cogbaxter.tr.runtime import stop_continuation
from cogbaxter.tr.terms import CONS, NIL, make_list

PROGRAM = """\
rel app(??list(int), ??list(int), ??list(int))
app([], L, L)
app([H,..T], L, [H,..R]) <= app(T, L, R)

rel nrev(!list(int), ?list(int))
nrev([], [])
nrev([H,..T], R) <= nrev(T, RT) & app(RT, [H], R)
"""

INFERENCES = 496
REFERENCE = (
    ("Qu-Prolog 10.10 compiled", 19.4),
    ("Qu-Prolog consulted (as TeleoR loads)", 7.0),
    ("SWI-Prolog 9.0.4", 22.0),
)


def python_app(first: object, second: object) -> object:
    if first is NIL:
        return second
    return (CONS, first[1], python_app(first[2], second))  # type: ignore[index]


def python_nrev(items: object) -> object:
    if items is NIL:
        return NIL
    return python_app(python_nrev(items[2]), (CONS, items[1], NIL))  # type: ignore[index]


def sample(run: object, repeats: int) -> float:
    """Seconds per call, over ``repeats`` calls."""
    start = time.perf_counter()
    for _ in range(repeats):
        run()  # type: ignore[operator]
    return (time.perf_counter() - start) / repeats


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--samples", type=int, default=15)
    parser.add_argument("--repeats", type=int, default=2000)
    args = parser.parse_args()
    samples, repeats = (3, 200) if args.quick else (args.samples, args.repeats)

    program = load(PROGRAM, "nrev.qlg")
    nrev = program.relation(("nrev", 2))
    trail = program.machine.trail
    stop = stop_continuation
    data = make_list(range(1, 31))

    def engine() -> None:
        mark = len(trail)
        result = [None]
        nrev(data, result, stop)
        while len(trail) > mark:
            trail.pop()[0] = None

    def baseline() -> None:
        python_nrev(data)

    check = program.compile_query("nrev([1, 2, 3], R)")[0]()
    assert check is not None and check[0] == make_list([3, 2, 1])
    engine_times, baseline_times = [], []
    for _ in range(samples):
        engine_times.append(sample(engine, repeats))
        baseline_times.append(sample(baseline, repeats))
    lips = sorted(INFERENCES / t for t in engine_times)
    median = statistics.median(lips)
    ratio = statistics.median(e / b for e, b in zip(engine_times, baseline_times, strict=True))
    print(f"naive reverse of 30 ({INFERENCES} inferences), {samples} samples x {repeats} runs")
    print(
        f"  TR engine: median {median / 1e6:.2f} M LIPS "
        f"(spread {lips[0] / 1e6:.2f} - {lips[-1] / 1e6:.2f} M), "
        f"{statistics.median(engine_times) * 1e6:.0f} us per nrev30"
    )
    print(
        f"  plain-Python nrev (baseline): {statistics.median(baseline_times) * 1e6:.0f} us; "
        f"engine / baseline = {ratio:.2f}x"
    )
    print("  target >= 1 M LIPS: " + ("met" if median >= 1e6 else "NOT met"))
    for name, figure in REFERENCE:
        print(f"  reference (measured on this kind of machine): {name} {figure} M LIPS")


if __name__ == "__main__":
    main()
