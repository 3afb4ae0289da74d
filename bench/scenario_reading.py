"""Reading a scenario file as its values grow: key positions must cost linear time.

Each case is a file with one long value (a string, an array of strings, an inline table
holding a string), timed through ``cogbaxter.config.parse`` (tomllib's parse plus the index
of every key's position) at growing sizes. The baseline, timed in the same run on the same
text, is ``tomllib.loads`` alone: the ratio is what locating the keys adds, and it stays flat
as the value grows when the index is linear (it grew with the size when it was quadratic).

    .venv/bin/python bench/scenario_reading.py [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import time
import tomllib
from collections.abc import Callable

from cogbaxter import config

CASES: dict[str, Callable[[int], str]] = {
    "string": lambda n: f'description = "{"a" * n}"\n',
    "array": lambda n: f'tags = ["{"a" * n}"]\n',
    "inline table": lambda n: f'x = {{ a = "{"a" * n}", b = 1 }}\n',
    "escapes": lambda n: 'description = "' + 'a\\" ' * (n // 4) + '"\n',
}


def timed(run: Callable[[], object], repeats: int) -> list[float]:
    """Seconds per call, one figure per repeat."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        samples.append(time.perf_counter() - start)
    return samples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes, fewer repeats")
    args = parser.parse_args()
    sizes = (10_000, 100_000) if args.quick else (10_000, 100_000, 1_000_000)
    repeats = 3 if args.quick else 7
    print("| value | size | config.parse (median, spread) | tomllib.loads | ratio |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for name, make in CASES.items():
        for size in sizes:
            text = make(size)
            ours = timed(lambda text=text: config.parse(text, "bench.toml"), repeats)
            base = timed(lambda text=text: tomllib.loads(text), repeats)
            median, spread = statistics.median(ours), max(ours) - min(ours)
            baseline = statistics.median(base)
            print(
                f"| {name} | {len(text):,} B | {median * 1e3:.1f} ms (± {spread * 1e3:.1f}) | "
                f"{baseline * 1e3:.1f} ms | {median / baseline:.2f} |"
            )


if __name__ == "__main__":
    main()
