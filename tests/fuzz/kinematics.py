"""Fuzz targets of cogbaxter.kinematics: URDF loading, forward kinematics and IK.

URDF inputs are mutations of the Baxter model (byte flips, deletions, duplicated and deeply
nested elements, cycles and double parents among the joints, bad and non-finite numbers). A
URDF that loads must give a usable chain: finite forward kinematics at its mid configuration
and an IK solve that ends within its budget. FK and IK inputs are JSON cases (so that a
finding reads as what was passed): poses, seeds and options with NaN, infinities, zero and
negative budgets, wrong shapes, dtypes, layouts and types. A solve must end within its budget
and return a configuration within the limits.
"""

from __future__ import annotations

import functools
import json
import math
import os
import random
import re
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from tests.fuzz.target import Target

from cogbaxter import CogbaxterError, kinematics
from cogbaxter.kinematics import Chain, IkOptions, IkSolver, IkStatus

URDF = kinematics.baxter_urdf_path().read_bytes()
BASE, TIP = "base", "left_gripper"
NUMBER = re.compile(rb"-?\d+(\.\d+)?(e-?\d+)?")
# Whole <link> and <joint> elements of the model, found once: searching mutated text (50,000
# unclosed <link>s) with a lazy pattern is quadratic.
ELEMENTS = tuple(m.span() for m in re.finditer(rb"<(link|joint)\b.*?</\1>", URDF, re.S))
LINK_NAMES = re.findall(rb'<link name="([^"]+)"', URDF)
BAD_NUMBERS = (
    b"nan",
    b"NaN",
    b"inf",
    b"-inf",
    b"1e999",
    b"-1e999",
    b"1e308",
    b"1e-320",
    b"",
    b" ",
    b"0x10",
    b"1,5",
    b"--1",
    b"1e",
    b"9" * 400,
    b"-0",
    b"+1",
    b".5",
)
# Finite budgets the solver must honour well inside the time limit; inf only with attempts.
TIMEOUTS = (1e-3, 5e-3, 0.02, 0.0, -1.0, math.nan, 1e-300, math.inf)
ATTEMPTS = (0, 1, 2, 7, 60, -1, -(2**31), 2**31, 2**40)
SOLVE_SECONDS = 2.0  # slack on a solve's wall time beyond its timeout (a loaded machine)


# ---------------------------------------------------------------------------------------------
# URDF mutations


def _span(rng: random.Random, data: bytes, longest: int) -> tuple[int, int]:
    start = rng.randrange(len(data) + 1)
    return start, min(len(data), start + rng.randint(1, longest))


def _flip(rng: random.Random, data: bytes) -> bytes:
    out = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        if out:
            out[rng.randrange(len(out))] = rng.randrange(256)
    return bytes(out)


def _delete(rng: random.Random, data: bytes) -> bytes:
    start, end = _span(rng, data, 200)
    return data[:start] + data[end:]


def _element(rng: random.Random, data: bytes) -> tuple[int, int]:
    """A whole element while ``data`` is the model itself, else any span."""
    return rng.choice(ELEMENTS) if data is URDF else _span(rng, data, 400)


def _duplicate(rng: random.Random, data: bytes) -> bytes:
    start, end = _element(rng, data)
    return data[:end] + data[start:end] * rng.choice((1, 2, 50)) + data[end:]


def _nest(rng: random.Random, data: bytes) -> bytes:
    depth = rng.choice((2, 50, 99, 100, 101, 1000, 50_000))
    name = rng.choice((b"a", b"link", b"visual"))
    at = _element(rng, data)[0]
    closed = rng.random() < 0.5
    wrapper = b"<%s>" % name * depth + (b"</%s>" % name * depth if closed else b"")
    return data[:at] + wrapper + data[at:]


def _joint(name: bytes, parent: bytes, child: bytes) -> bytes:
    return b'<joint name="%s" type="fixed"><parent link="%s"/><child link="%s"/></joint>' % (
        name,
        parent,
        child,
    )


def _rewire(rng: random.Random, data: bytes) -> bytes:
    # Cycles, self-loops and second parents among the existing links.
    a, b = rng.choice(LINK_NAMES), rng.choice(LINK_NAMES)
    joints = [_joint(b"fuzz_%d" % i, x, y) for i, (x, y) in enumerate(((a, b), (b, a), (a, a)))]
    extra = b"".join(rng.sample(joints, rng.randint(1, 3)))
    end = data.rfind(b"</robot>")
    return data[:end] + extra + data[end:] if end >= 0 else data + extra


def _renumber(rng: random.Random, data: bytes) -> bytes:
    numbers = list(NUMBER.finditer(data))
    if not numbers:
        return data
    out = data
    for match in sorted(
        rng.sample(numbers, min(len(numbers), rng.randint(1, 4))), key=lambda m: -m.start()
    ):
        out = out[: match.start()] + rng.choice(BAD_NUMBERS) + out[match.end() :]
    return out


def _truncate(rng: random.Random, data: bytes) -> bytes:
    return data[: rng.randrange(len(data) + 1)]


def _junk(rng: random.Random, data: bytes) -> bytes:
    pieces = (
        b"<",
        b">",
        b"/>",
        b"</",
        b"<!--",
        b"-->",
        b"<![CDATA[",
        b"]]>",
        b"&#x",
        b";",
        b"&#",
        b'"',
        b"'",
        b"=",
        b"<?xml",
        b"?>",
        b"<!DOCTYPE",
        b"\xf0",
        b"\xc0",
        b"\x00",
        b"&amp;",
        b"<robot>",
        b"</robot>",
        b"<link name='x'/>",
    )
    at = rng.randrange(len(data) + 1)
    return data[:at] + b"".join(rng.choices(pieces, k=rng.randint(1, 6))) + data[at:]


MUTATIONS = (_flip, _delete, _duplicate, _nest, _rewire, _renumber, _truncate, _junk)


def mutate_urdf(rng: random.Random) -> bytes:
    """The Baxter URDF after one to three random mutations."""
    data = URDF
    for _ in range(rng.choice((1, 1, 2, 3))):
        data = rng.choice(MUTATIONS)(rng, data)
    return data


def _check_chain(chain: Chain) -> None:
    """A chain that loaded must be usable: finite FK at its middle, a solve that ends."""
    q = chain.mid_configuration()
    assert q.shape == (chain.num_joints,) and np.all(np.isfinite(q)), q
    X = chain.fk(q)
    assert np.all(np.isfinite(X)), f"fk at the mid configuration is not finite:\n{X}"
    assert np.all(np.isfinite(chain.jacobian(q)))
    assert np.all(np.isfinite(chain.link_poses(q)))
    options = IkOptions(timeout=0.01, max_attempts=30)
    result = IkSolver(chain).solve(X, q, options)
    assert result.status in (IkStatus.SUCCESS, IkStatus.TIMEOUT), result
    assert np.all(result.q >= chain.lower) and np.all(result.q <= chain.upper)


def run_urdf_string(data: bytes) -> None:
    text = data.decode("utf-8", errors="surrogateescape")
    _check_chain(Chain.from_urdf_string(text, BASE, TIP, "fuzz.urdf"))


@functools.cache
def _scratch() -> Path:
    return Path(tempfile.mkdtemp(prefix="fuzz-urdf-")) / "robot.urdf"


def run_urdf_file(data: bytes) -> None:
    path = _scratch()
    path.write_bytes(data)
    try:
        _check_chain(Chain.from_urdf(path, BASE, TIP))
    finally:
        os.unlink(path)


# ---------------------------------------------------------------------------------------------
# FK and IK cases, as JSON


@functools.cache
def _arm() -> Chain:
    return kinematics.baxter_chain("left")


def _odd_number(rng: random.Random) -> float:
    return rng.choice((math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, -0.0, 1e20, 0.0))


def _perturb(rng: random.Random, values: list[Any]) -> list[Any]:
    """A few entries (at any depth) replaced by odd numbers."""
    flat = np.array(values, dtype=float)
    for _ in range(rng.choice((0, 0, 1, 2))):
        flat.flat[rng.randrange(flat.size)] = _odd_number(rng)
    return flat.tolist()


def _pose(rng: random.Random) -> list[list[float]]:
    arm = _arm()
    q = [rng.uniform(lo, hi) for lo, hi in zip(arm.lower, arm.upper, strict=True)]
    X = arm.fk(q)
    if rng.random() < 0.3:  # beyond the reach, or a rotation that is not one
        X[:3, 3] *= rng.choice((2.0, 10.0, 1e6))
    if rng.random() < 0.1:
        X[:3, :3] *= rng.choice((1.0001, -1.0, 0.0))
    return X.tolist()


def _form(rng: random.Random) -> str:
    return rng.choice(
        (
            "array",
            "array",
            "array",
            "list",
            "float32",
            "int",
            "fortran",
            "strided",
            "str",
            "none",
            "nested",
            "short",
            "long",
            "bool",
            "object",
        )
    )


def _options(rng: random.Random) -> dict[str, Any]:
    options: dict[str, Any] = {
        "tolerance": rng.choice((1e-5, 1e-3, 1e-12, 0.0, -1.0, math.nan, math.inf, 1e-300)),
        "timeout": rng.choice(TIMEOUTS),
        "max_attempts": rng.choice(ATTEMPTS),
        "random_seed": rng.choice((0, 7, 2**64 - 1, 2**64, -1)),
    }
    if rng.random() < 0.05:
        options[rng.choice(list(options))] = rng.choice(("1", None, [1], True, 1.5))
    return options


def arrange(value: Any, form: str, dtype: type = float) -> Any:  # noqa: PLR0911
    """``value`` (nested lists) in one of the forms a careless caller might pass it."""
    array = np.array(value, dtype=float)
    if form == "list":
        return value
    if form == "float32":
        return array.astype(np.float32)
    if form == "int":
        return array.astype(np.int64) if np.all(np.isfinite(array)) else array.astype(np.float32)
    if form == "fortran":
        return np.asfortranarray(array)
    if form == "strided":
        return np.repeat(array, 2, axis=-1)[..., ::2]
    if form == "str":
        return str(value)
    if form == "none":
        return None
    if form == "nested":
        return [value]
    if form == "short":
        return array.reshape(-1)[:-1]
    if form == "long":
        return np.append(array.reshape(-1), 0.0)
    if form == "bool":
        return array.astype(bool)
    if form == "object":
        return array.astype(object)
    return np.ascontiguousarray(array, dtype=dtype)


def _case(data: bytes) -> dict[str, Any] | None:
    try:
        case = json.loads(data)
    except (ValueError, RecursionError):
        return None  # a mangled case is not an input of the entry point
    return case if isinstance(case, dict) else None


def generate_solve(rng: random.Random) -> bytes:
    arm = _arm()
    seed = [rng.uniform(lo, hi) for lo, hi in zip(arm.lower, arm.upper, strict=True)]
    case = {
        "target": _perturb(rng, _pose(rng)),
        "target_form": _form(rng),
        "seed": _perturb(rng, seed),
        "seed_form": _form(rng),
        "options": _options(rng),
    }
    return json.dumps(case).encode()


def generate_top_down(rng: random.Random) -> bytes:
    case = json.loads(generate_solve(rng))
    X = case.pop("target")
    case.pop("target_form")
    case["position"] = _perturb(rng, [row[3] for row in X[:3]])
    case["position_form"] = _form(rng)
    case["yaw"] = rng.choice((0.0, 0.4, -7.0, 1e300, math.nan, math.inf))
    case["yaw_symmetry"] = rng.choice((1, 2, 4, 360, 0, -1, 361, 2**40, 4.0, True))
    if case["options"]["timeout"] == math.inf and isinstance(case["options"]["max_attempts"], int):
        # Every yaw gets the whole attempt budget: keep the solve well inside the time limit.
        case["options"]["max_attempts"] = min(case["options"]["max_attempts"], 7)
    return json.dumps(case).encode()


def _build(value: Any, form: str) -> Any:
    try:
        return arrange(value, form)
    except (ValueError, TypeError, OverflowError):
        return value  # a value numpy cannot hold goes in as it is


def _solve_options(case: dict[str, Any]) -> IkOptions | None:
    options = case.get("options")
    return IkOptions(**options) if isinstance(options, dict) else None


def _check_result(chain: Chain, result: Any, options: IkOptions | None) -> None:
    options = options or IkOptions()
    limit = options.timeout if math.isfinite(options.timeout) else math.inf
    assert result.elapsed <= limit + SOLVE_SECONDS, f"{result.elapsed} s for {options}"
    if options.max_attempts > 0:
        assert result.attempts <= options.max_attempts * 360, result
    assert result.q.shape == (chain.num_joints,) and np.all(np.isfinite(result.q)), result
    assert np.all(result.q >= chain.lower) and np.all(result.q <= chain.upper), result
    if result.ok:  # every component of the error below the tolerance
        assert result.position_error <= options.tolerance * math.sqrt(3) * (1 + 1e-9), result


def run_solve(data: bytes) -> None:
    case = _case(data)
    if case is None or not {"target", "seed"} <= case.keys():
        return
    options = _solve_options(case)
    solver = IkSolver(_arm())
    target = _build(case["target"], str(case.get("target_form")))
    seed = _build(case["seed"], str(case.get("seed_form")))
    _check_result(_arm(), solver.solve(target, seed, options), options)


def run_top_down(data: bytes) -> None:
    case = _case(data)
    if case is None or not {"position", "seed", "yaw", "yaw_symmetry"} <= case.keys():
        return
    options = _solve_options(case)
    solver = IkSolver(_arm())
    position = _build(case["position"], str(case.get("position_form")))
    seed = _build(case["seed"], str(case.get("seed_form")))
    result = solver.solve_top_down(
        position, case["yaw"], seed, yaw_symmetry=case["yaw_symmetry"], options=options
    )
    _check_result(_arm(), result, options)


def generate_fk(rng: random.Random) -> bytes:
    arm = _arm()
    rows = rng.choice((0, 1, 3, 17))
    q = [
        [
            rng.uniform(lo, hi) * rng.choice((1, 1, 1, 10))
            for lo, hi in zip(arm.lower, arm.upper, strict=True)
        ]
        for _ in range(max(rows, 1))
    ]
    case = {
        "call": rng.choice(
            (
                "fk",
                "fk_batch",
                "fk_batch_out",
                "link_poses",
                "jacobian",
                "link_index",
                "baxter_chain",
            )
        ),
        "q": _perturb(rng, q),
        "form": _form(rng),
        "out_form": _form(rng),
        "out_rows": rows + rng.choice((0, 0, 0, 1, -1)),
        "name": rng.choice(
            (
                "left_hand",
                "left_gripper",
                "",
                "x" * 1000,
                "left_s0",
                "\u00e9",
                "right_hand",
                "left",
                "gripper",
                "hand_camera",
            )
        ),
    }
    return json.dumps(case).encode()


def run_fk(data: bytes) -> None:
    case = _case(data)
    if case is None or not {"call", "q", "form"} <= case.keys():
        return
    arm = _arm()
    call, form = case["call"], str(case["form"])
    q = case["q"]
    if call == "link_index":
        index = arm.link_index(str(case.get("name")))
        assert arm.link_names[index] == case.get("name")
        return
    if call == "baxter_chain":
        name = str(case.get("name"))
        chain = (
            kinematics.baxter_chain(name)
            if name in kinematics.ARMS
            else (kinematics.baxter_chain("left", tip=name))
        )
        assert np.all(np.isfinite(chain.fk(chain.mid_configuration())))
        return
    if call in ("fk_batch", "fk_batch_out"):
        batch = _build(q, form)
        out = None
        if call == "fk_batch_out":
            rows = case.get("out_rows")
            out = _build(
                np.zeros(
                    (rows if isinstance(rows, int) and 0 <= rows < 10**4 else 1, 4, 4)
                ).tolist(),
                str(case.get("out_form")),
            )
        result = arm.fk_batch(batch, out)
        assert out is None or result is out, "fk_batch did not write into out"
        assert np.all(np.isfinite(result)) and result.shape == (len(np.asarray(batch)), 4, 4)
        return
    single = _build(q[0] if isinstance(q, list) and q else q, form)
    result = getattr(arm, call if call in ("fk", "link_poses", "jacobian") else "fk")(single)
    assert np.all(np.isfinite(result)), result


def _json_seed(case: dict[str, Any]) -> bytes:
    return json.dumps(case).encode()


_MID = [0.0, -0.55, 0.0, 1.284, 0.0, 0.2616, 0.0]
_POSE = [[1.0, 0.0, 0.0, 0.6], [0.0, -1.0, 0.0, 0.4], [0.0, 0.0, -1.0, -0.1], [0, 0, 0, 1.0]]

# The same mutated URDFs through both loaders: text, and raw bytes from a file.
URDF_TARGETS = [
    Target(f"kinematics.{name}", mutate_urdf, run, (CogbaxterError,), (URDF,), time_limit=10.0)
    for name, run in (("from_urdf_string", run_urdf_string), ("from_urdf_file", run_urdf_file))
]

TARGETS = [
    *URDF_TARGETS,
    Target(
        name="kinematics.solve",
        generate=generate_solve,
        run=run_solve,
        expected=(ValueError, TypeError),
        seeds=(
            _json_seed(
                {
                    "target": _POSE,
                    "target_form": "array",
                    "seed": _MID,
                    "seed_form": "array",
                    "options": {"timeout": 0.01},
                }
            ),
        ),
    ),
    Target(
        name="kinematics.solve_top_down",
        generate=generate_top_down,
        run=run_top_down,
        expected=(ValueError, TypeError),
        seeds=(
            _json_seed(
                {
                    "position": [0.6, 0.4, -0.1],
                    "position_form": "array",
                    "yaw": 0.3,
                    "yaw_symmetry": 4,
                    "seed": _MID,
                    "seed_form": "list",
                    "options": {"timeout": 0.02},
                }
            ),
        ),
    ),
    Target(
        name="kinematics.fk",
        generate=generate_fk,
        run=run_fk,
        expected=(ValueError, TypeError, CogbaxterError),
        seeds=(_json_seed({"call": "fk_batch", "q": [_MID, _MID], "form": "array"}),),
    ),
]
