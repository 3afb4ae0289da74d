"""Fuzz targets of the vision bindings (detector, renderer, camera model) and of the spatial
scene's array arguments.

Inputs are bytes in small fixed layouts (a header, then raw little-endian values), so that any
mutation of them still decodes to a call: headers choose dtypes, shapes and strides, the raw
values reach the core as they are (NaN, infinities, denormals and huge numbers included). The
seeds are valid calls: real rendered frames and scenes, so that mutations reach past the
argument checks into the detector's stages and the rasteriser.

Documented outcomes on bad input: ``ValueError`` (a bad shape, value, range or setting) and
``TypeError`` (a bad dtype or type), and for the spatial scene also ``CogbaxterError`` (an id it
does not know or already has).
"""

from __future__ import annotations

import functools
import math
import random
import struct

import numpy as np
from numpy.typing import NDArray
from tests.fuzz.target import Target

from cogbaxter import spatial, vision
from cogbaxter.errors import CogbaxterError

_BAD = (ValueError, TypeError)
# Eight-byte values that find edge cases: NaN, infinities, the extremes, zero, -1, a denormal.
_DOUBLES = (math.nan, math.inf, -math.inf, 1.7e308, -1.7e308, 0.0, -0.0, -1.0, 5e-324, 1e-9, 1e9)
_INTS = (0, -1, 1, 2**31 - 1, -(2**31), 127, 255, 65535, 0x10FFFF)
_DTYPES = (np.uint8, np.int8, np.uint16, np.int32, np.float32, np.float64, np.bool_)
_MAX_BYTES = 32 << 20  # arrays a header may ask for (bigger ones would test the runner)

# The detector and renderer of these targets: a small Baxter mode, so that each input is fast.
_WIDTH, _HEIGHT = 320, 200


class _Reader:
    """Reads values from the front of a byte string; past its end every value is zero."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.at = 0

    def take(self, n: int) -> bytes:
        chunk = self.data[self.at : self.at + n]
        self.at += n
        return chunk.ljust(n, b"\0")

    def u8(self) -> int:
        return self.take(1)[0]

    def u16(self) -> int:
        return int(struct.unpack("<H", self.take(2))[0])

    def i32(self) -> int:
        return int(struct.unpack("<i", self.take(4))[0])

    def f64(self) -> float:
        return float(struct.unpack("<d", self.take(8))[0])

    def f64s(self, n: int) -> list[float]:
        return [self.f64() for _ in range(n)]

    def rest(self) -> bytes:
        return self.data[self.at :]


def _array(raw: bytes, dtype: type, shape: tuple[int, ...]) -> NDArray[np.generic]:
    """An array of `shape` filled with `raw` repeated (zeros if `raw` is empty)."""
    itemsize = np.dtype(dtype).itemsize
    n = math.prod(shape)
    if n * itemsize > _MAX_BYTES:
        raise ValueError("input asks for more memory than the fuzz targets allow")
    if not raw:
        return np.zeros(shape, dtype)
    whole = (raw * (n * itemsize // len(raw) + 1))[: n * itemsize]
    return np.frombuffer(whole, dtype).reshape(shape).copy()


def _mutate(data: bytes, rng: random.Random, max_ops: int = 8) -> bytes:
    """Byte-level mutations: bit flips, random bytes, interesting values, cuts, inserts, copies."""
    b = bytearray(data)
    for _ in range(rng.randint(1, max_ops)):
        if not b:
            b.extend(rng.randbytes(rng.randint(1, 64)))
            continue
        i = rng.randrange(len(b))
        op = rng.randrange(7)
        if op == 0:
            b[i] ^= 1 << rng.randrange(8)
        elif op == 1:
            b[i] = rng.randrange(256)
        elif op == 2:
            b[i : i + 8] = struct.pack("<d", rng.choice(_DOUBLES))
        elif op == 3:
            b[i : i + 4] = struct.pack("<i", rng.choice(_INTS))
        elif op == 4:
            del b[i : i + rng.randint(1, 64)]
        elif op == 5:
            b[i:i] = rng.randbytes(rng.randint(1, 64))
        else:
            j, n = rng.randrange(len(b)), rng.randint(1, 64)
            b[i : i + n] = b[j : j + n]
    return bytes(b)


def _pick(rng: random.Random, seeds: tuple[bytes, ...], fresh: bytes) -> bytes:
    return rng.choice(seeds) if seeds and rng.random() < 0.85 else fresh


# --- Detector ------------------------------------------------------------------------------


@functools.cache
def _camera() -> vision.CameraModel:
    return vision.CameraModel.baxter_hand(_WIDTH, _HEIGHT)


@functools.cache
def _detector() -> vision.Detector:
    return vision.Detector(_camera())


@functools.cache
def _renderer(color: bool) -> vision.Renderer:
    return vision.Renderer(_camera(), color)


def _table_scene(letters: str, seed: int) -> vision.BoxScene:
    rng = random.Random(seed)
    builder = vision.SceneBuilder()
    builder.add_table(vision.pose_xyz_yaw((0.75, 0.0, -0.19)), (0.8, 1.2, 0.07))
    for i, letter in enumerate(letters):
        position = (0.66 + 0.08 * (i % 3), -0.06 + 0.1 * (i // 3), -0.13 + 0.05 * (i == 4))
        builder.add_block(letter, vision.pose_xyz_yaw(position, rng.uniform(-3, 3)))
    return builder.build()


def _down_camera(height: float) -> NDArray[np.float64]:
    return vision.look_at((0.75, 0.0, -0.155 + height), (0.75 + 1e-6, 0.0, -0.155), (1, 0, 0))


# Image inputs: a 36-byte header, then the pixels (repeated to fill the array).
#   0: dtype index   1: ndim   2-9: four uint16 extents   10: flags   11-34: up_Camera
#   flags: 1 Fortran order, 2 every other column (strided), 4 read-only, 8 up_Camera given,
#          16 the image is a Python list of rows (small images only)
_IMAGE_HEADER = 35


def _image_input(image: NDArray[np.uint8], flags: int = 0, up: tuple[float, ...] = ()) -> bytes:
    dims = list(image.shape) + [0] * (4 - image.ndim)
    header = struct.pack("<BB4HB", _DTYPES.index(np.uint8), image.ndim, *dims, flags)
    header += struct.pack("<3d", *(up or (0.0, 0.0, 0.0)))
    return header + image.tobytes()


def _decode_image(data: bytes) -> tuple[object, object]:
    r = _Reader(data)
    dtype = _DTYPES[r.u8() % len(_DTYPES)]
    ndim = r.u8() % 5
    dims = tuple(r.u16() for _ in range(4))[:ndim]
    flags = r.u8()
    up = r.f64s(3)
    r.at = _IMAGE_HEADER
    shape = tuple(dims)
    if flags & 2:
        shape = (*shape[:1], 2 * shape[1], *shape[2:]) if ndim >= 2 else shape
    image = _array(r.rest(), dtype, shape)
    if flags & 2 and ndim >= 2:
        image = image[:, ::2]
    if flags & 1:
        image = np.asfortranarray(image)
    if flags & 4:
        image.setflags(write=False)
    # Small images only: a zero-size array of large extents is millions of empty nested lists.
    if flags & 16 and math.prod(max(n, 1) for n in image.shape) <= 4096:
        image = image.tolist()
    return image, (up if flags & 8 else None)


def _run_detect(data: bytes) -> None:
    image, up = _decode_image(data)
    detector = _detector()
    for d in detector.detect(image, up):  # type: ignore[arg-type]
        # Whatever the frame, what is reported is finite and well formed.
        assert d.corners.shape == (4, 2) and np.isfinite(d.corners).all()
        assert np.isfinite(d.X_CameraFace).all() and np.isfinite(d.p_CameraBlock).all()
        assert -math.pi / 4 <= d.yaw < math.pi / 4 and 0 <= d.view_angle <= math.pi / 2
        assert d.letter is None or d.letter in detector.alphabet
    counts, _ = detector.statistics()
    assert counts["candidates"] >= 0


@functools.cache
def _frames() -> tuple[NDArray[np.uint8], ...]:
    frames = []
    for i, (letters, height) in enumerate((("ABCLTO", 0.35), ("OCB", 0.5), ("TLA", 0.25))):
        scene = _table_scene(letters, i)
        lighting = vision.Lighting(noise_sigma=3.0, seed=i)
        frames.append(_renderer(False).render(_down_camera(height), scene, lighting).copy())
    frames.append(_renderer(True).render(_down_camera(0.3), _table_scene("CAT", 7)).copy())
    return tuple(frames)


def _frame_seeds() -> tuple[bytes, ...]:
    return tuple(_image_input(f) for f in _frames())


def _generate_garbage_image(rng: random.Random) -> bytes:
    """A random header (mostly near the camera's shape) and random or patterned pixels."""
    ndim = rng.choice((2, 2, 3, 3, 0, 1, 4))
    dims = [rng.choice((_HEIGHT, _HEIGHT, 0, 1, rng.randrange(1024))) for _ in range(4)]
    if rng.random() < 0.6:
        dims[:3] = [_HEIGHT, _WIDTH, rng.choice((1, 3, 3, 4, 0))]
    dtype = 0 if rng.random() < 0.7 else rng.randrange(len(_DTYPES))
    flags = rng.randrange(32) if rng.random() < 0.5 else 0
    up = [rng.choice(_DOUBLES) if rng.random() < 0.3 else rng.uniform(-1, 1) for _ in range(3)]
    header = struct.pack("<BB4HB3d", dtype, ndim, *dims, flags, *up)
    pattern = rng.choice(
        (
            rng.randbytes(rng.randint(1, 4096)),  # noise, tiled
            bytes([rng.randrange(256)]) * rng.randint(1, 64),  # flat
            bytes(rng.choice((0, 255)) for _ in range(rng.randint(2, 700))),  # stripes
        )
    )
    return header + pattern


def _generate_frame(rng: random.Random) -> bytes:
    """A real frame with image-level damage: rectangles, rings, noise, shifted rows, bytes."""
    frame = rng.choice(_frames()).copy()
    h, w = frame.shape[:2]
    for _ in range(rng.randint(1, 6)):
        y, x = rng.randrange(h), rng.randrange(w)
        dy, dx = rng.randint(1, h // 2), rng.randint(1, w // 2)
        op = rng.randrange(5)
        if op == 0:  # a flat rectangle (a hand over a label, a glare)
            frame[y : y + dy, x : x + dx] = rng.randrange(256)
        elif op == 1:  # a dark ring on light paper: a candidate with no glyph, or a partial one
            s = rng.randint(6, 60)
            frame[y : y + s, x : x + s] = 230
            t = max(1, s // 6)
            frame[y + t : y + s - t, x + t : x + s - t] = 20
            frame[y + 2 * t : y + s - 2 * t, x + 2 * t : x + s - 2 * t] = rng.randrange(256)
        elif op == 2:  # noise
            region = frame[y : y + dy, x : x + dx]
            region[...] = np.random.default_rng(rng.randrange(2**32)).integers(
                0, 256, region.shape, np.uint8
            )
        elif op == 3:  # rows shifted sideways (a torn frame)
            frame[y : y + dy] = np.roll(frame[y : y + dy], rng.randint(-40, 40), axis=1)
        else:  # scaled contrast
            frame[...] = np.clip(frame.astype(np.float32) * rng.uniform(0.0, 3.0), 0, 255).astype(
                np.uint8
            )
    up: tuple[float, ...] = ()
    flags = 0
    if rng.random() < 0.5:
        flags |= 8
        up = (0.0, 0.0, -1.0) if rng.random() < 0.7 else tuple(rng.choice(_DOUBLES) for _ in "xyz")
    data = _image_input(frame, flags, up)
    return _mutate(data, rng, 3) if rng.random() < 0.3 else data


def _generate_detect(rng: random.Random) -> bytes:
    if rng.random() < 0.5:
        return _generate_frame(rng)
    if rng.random() < 0.5:
        return _generate_garbage_image(rng)
    return _mutate(rng.choice(_frame_seeds()), rng)


# --- Renderer and scenes -------------------------------------------------------------------

# Scene inputs: a header, then the camera pose, the lighting and the five arrays' raw values.
#   0-1: box count (uint16)   2: flags   3: which array gets a wrong dtype or shape
#   flags: 1 colour renderer, 2 count 20,000 (over the renderer's limit), 4 a wrong dtype for
#          the array named by byte 3, 8 a wrong shape for it, 16 non-contiguous, 32 also
#          validate_scene, 64 render into a caller's `out`
#   then X_WorldCamera (16 doubles), brightness, ambient, light (3), noise, blur (doubles),
#   seed (uint64), background (3 bytes), then pose, size, color, glyphs, kind of every box.
_SCENE_ARRAYS = ("pose", "size", "color", "glyphs", "kind")


def _scene_input(
    scene: vision.BoxScene, X: NDArray[np.float64], lighting: vision.Lighting
) -> bytes:
    header = struct.pack("<HBB", len(scene), 0, 0) + X.astype("<f8").tobytes()
    header += struct.pack(
        "<7d",
        lighting.brightness,
        lighting.ambient,
        *lighting.light_direction,
        lighting.noise_sigma,
        lighting.blur_sigma,
    )
    header += struct.pack("<Q3B", lighting.seed, *lighting.background)
    return header + b"".join(getattr(scene, name).tobytes() for name in _SCENE_ARRAYS)


def _decode_scene(
    data: bytes,
) -> tuple[int, NDArray[np.float64], dict[str, object], dict[str, float]]:
    r = _Reader(data)
    n, flags, which = r.u16(), r.u8(), r.u8() % len(_SCENE_ARRAYS)
    X = np.array(r.f64s(16)).reshape(4, 4)
    light = dict(
        zip(("brightness", "ambient", "lx", "ly", "lz", "noise", "blur"), r.f64s(7), strict=True)
    )
    light["seed"] = float(struct.unpack("<Q", r.take(8))[0])
    background = r.take(3)
    if flags & 2:
        n = 20_000
    shapes = {"pose": (n, 4, 4), "size": (n, 3), "color": (n, 3), "glyphs": (n, 6), "kind": (n,)}
    dtypes = {
        "pose": np.float64,
        "size": np.float64,
        "color": np.uint8,
        "glyphs": np.int32,
        "kind": np.int32,
    }
    arrays: dict[str, object] = {}
    for name in _SCENE_ARRAYS:
        shape, dtype = shapes[name], dtypes[name]
        raw = r.take(math.prod(shape) * np.dtype(dtype).itemsize)
        if _SCENE_ARRAYS[which] == name:
            if flags & 4:
                dtype = _DTYPES[(n + len(name)) % len(_DTYPES)]
            if flags & 8:
                shape = (*shape[:-1], shape[-1] + 1) if len(shape) > 1 else (n + 1,)
        array = _array(raw, dtype, shape) if math.prod(shape) else np.zeros(shape, dtype)
        if _SCENE_ARRAYS[which] == name and flags & 16 and array.ndim >= 1 and len(array) > 1:
            array = np.repeat(array, 2, axis=0)[::2]
        arrays[name] = array
    light["bg0"], light["bg1"], light["bg2"] = background[0], background[1], background[2]
    return flags, X, arrays, light


def _run_render(data: bytes) -> None:
    flags, X, arrays, light = _decode_scene(data)
    scene = vision.BoxScene(**arrays)  # type: ignore[arg-type]
    if flags & 32:
        scene.validate()
    lighting = vision.Lighting(
        brightness=light["brightness"],
        ambient=light["ambient"],
        light_direction=(light["lx"], light["ly"], light["lz"]),
        noise_sigma=light["noise"],
        blur_sigma=light["blur"],
        seed=int(light["seed"]),
        background=(int(light["bg0"]), int(light["bg1"]), int(light["bg2"])),
    )
    renderer = _renderer(bool(flags & 1))
    out = np.zeros(renderer.shape, np.uint8) if flags & 64 else None
    frame = renderer.render(X, scene, lighting, out=out)
    assert frame.shape == renderer.shape and frame.dtype == np.uint8
    ids = renderer.face_ids()
    assert ids.min() >= -1 and ids.max() < 6 * max(len(scene), 1)


def _scene_seeds() -> tuple[bytes, ...]:
    seeds = []
    for i, (letters, height) in enumerate((("ABCLTO", 0.35), ("OC", 0.6), ("", 0.4))):
        seeds.append(
            _scene_input(_table_scene(letters, i), _down_camera(height), vision.Lighting())
        )
    side = vision.look_at((0.2, -0.4, 0.1), (0.75, 0.0, -0.15))
    seeds.append(
        _scene_input(_table_scene("LT", 9), side, vision.Lighting(noise_sigma=4, blur_sigma=1))
    )
    return tuple(seeds)


def _generate_render(rng: random.Random) -> bytes:
    """A real scene with values replaced at the array level, or mutated as bytes."""
    data = bytearray(rng.choice(_SCENE_SEEDS))
    if rng.random() < 0.3:
        return _mutate(bytes(data), rng)
    n = struct.unpack_from("<H", data)[0]
    offsets = {"pose": 4 + 16 * 8 + 7 * 8 + 11}
    offsets["size"] = offsets["pose"] + n * 128
    offsets["color"] = offsets["size"] + n * 24
    offsets["glyphs"] = offsets["color"] + n * 3
    offsets["kind"] = offsets["glyphs"] + n * 24
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(8)
        i = rng.randrange(max(n, 1))
        if op == 0 and n:  # a translation, an extreme or non-finite value
            struct.pack_into(
                "<d",
                data,
                offsets["pose"] + i * 128 + 8 * rng.choice((3, 7, 11)),
                rng.choice((*_DOUBLES, rng.uniform(-5, 5))),
            )
        elif op == 1 and n:  # a size
            struct.pack_into(
                "<d",
                data,
                offsets["size"] + i * 24 + 8 * rng.randrange(3),
                rng.choice((*_DOUBLES, rng.uniform(0, 2))),
            )
        elif op == 2 and n:  # a glyph, drawable or not
            value = rng.choice((*_INTS, rng.randrange(33, 127)))
            struct.pack_into("<i", data, offsets["glyphs"] + i * 24 + 4 * rng.randrange(6), value)
        elif op == 3 and n:  # a kind, known or not
            struct.pack_into("<i", data, offsets["kind"] + 4 * i, rng.choice((0, 1, 2, 3, *_INTS)))
        elif op == 4:  # the camera pose's translation
            struct.pack_into(
                "<d",
                data,
                4 + 8 * rng.choice((3, 7, 11)),
                rng.choice((*_DOUBLES, rng.uniform(-2, 2))),
            )
        elif op == 5:  # a lighting value
            struct.pack_into(
                "<d",
                data,
                4 + 128 + 8 * rng.randrange(7),
                rng.choice((*_DOUBLES, rng.uniform(-1, 12))),
            )
        elif op == 6:  # flags and the array they corrupt
            data[2] = rng.randrange(128)
            data[3] = rng.randrange(5)
        else:  # a different box count: arrays then read each other's bytes
            struct.pack_into("<H", data, 0, rng.choice((0, 1, n + 1, max(n - 1, 0), 65535)))
    return bytes(data)


# --- Camera model --------------------------------------------------------------------------

# Camera inputs: width, height (int32), fx, fy, cx, cy, k1, k2, p1, p2, k3 (doubles), a depth,
# an operation byte and a point count (uint16), then the points' coordinates (doubles). The
# operations: project, distort, undistort, back_project, rays, window and scaled, or drawing a
# scene through the camera (a block `depth` below it).


def _camera_input(camera: vision.CameraModel, points: NDArray[np.float64], op: int) -> bytes:
    head = struct.pack("<ii", camera.width, camera.height)
    head += struct.pack("<9d", camera.fx, camera.fy, camera.cx, camera.cy, *camera.distortion)
    head += struct.pack("<dBH", 0.5, op, len(points))
    return head + points.astype("<f8").tobytes()


def _run_camera(data: bytes) -> None:
    r = _Reader(data)
    width, height = r.i32(), r.i32()
    fx, fy, cx, cy, *k = r.f64s(9)
    depth = r.f64()
    op, count = r.u8(), r.u16()
    camera = vision.CameraModel(width, height, fx, fy, cx, cy, tuple(k))
    dim = 3 if op % 7 == 0 else 2
    raw = r.take(count * dim * 8)
    points = np.frombuffer(raw, "<f8").reshape(count, dim)
    if op % 7 == 0:
        pixels = camera.project(points)
        assert pixels.shape == (count, 2)
    elif op % 7 == 1:
        camera.distort(points)
    elif op % 7 == 2:
        camera.undistort(points)
    elif op % 7 == 3:
        camera.back_project(points, depth)
    elif op % 7 == 4:
        rays = camera.rays(points)
        assert rays.shape == (count, 3)
    elif op % 7 == 5:
        x0 = int(abs(depth)) % 2**31 if math.isfinite(depth) else 0
        camera.window(x0, count, max(1, width // 2), max(1, height // 2))
        camera.scaled(depth)
    elif width * height <= 20_000:  # draw a block through this camera (small ones only)
        X = vision.look_at((0.0, 0.0, depth), (1e-6, 0.0, 0.0), (1, 0, 0))
        vision.Renderer(camera).render(X, _table_scene("A", count))
    assert camera.max_radius > 0 and all(math.isfinite(f) for f in camera.field_of_view)


def _camera_seeds() -> tuple[bytes, ...]:
    grid = np.array([[x, y] for x in (0.0, 100.0, 639.0) for y in (0.0, 399.0)])
    points = np.array([[0.1, -0.05, 0.5], [0.0, 0.0, 1.0], [1.0, 1.0, 0.2]])
    cams = [
        vision.CameraModel.baxter_hand(640, 400),
        vision.CameraModel(64, 48, 60, 60, 31.5, 23.5),
    ]
    return tuple(_camera_input(c, grid if op else points, op) for c in cams for op in range(7))


def _generate_camera(rng: random.Random) -> bytes:
    data = bytearray(rng.choice(_CAMERA_SEEDS))
    if rng.random() < 0.4:
        return _mutate(bytes(data), rng)
    for _ in range(rng.randint(1, 3)):
        field = rng.randrange(12)
        if field < 2:
            struct.pack_into("<i", data, 4 * field, rng.choice((*_INTS, rng.randint(1, 9000))))
        else:
            value = rng.choice((*_DOUBLES, rng.uniform(-1, 1), rng.uniform(0, 1000)))
            struct.pack_into("<d", data, 8 + 8 * (field - 2), value)
    if rng.random() < 0.3:
        data[88] = rng.randrange(256)  # the operation
    return bytes(data)


# --- Spatial scene -------------------------------------------------------------------------

# Spatial inputs: a count of bodies (byte), then per body: a kind byte (table, block, robot
# body), an id byte, the pose (16 doubles), three sizes, mass, friction (doubles), a colour
# (3 bytes), six glyphs (int32); then the queries: a ray (6 doubles), a camera pose (16
# doubles), intrinsics (4 doubles, 2 int32), a point count (uint16) and the points.
_BODY = 2 + 16 * 8 + 5 * 8 + 3 + 6 * 4


def _spatial_input(bodies: list[tuple[int, NDArray[np.float64], tuple[float, ...], str]]) -> bytes:
    out = bytes([len(bodies)])
    for i, (kind, pose, size, glyph) in enumerate(bodies):
        out += bytes([kind, i]) + pose.astype("<f8").tobytes()
        out += struct.pack("<5d3B6i", *size, 0.2, 0.6, 200, 60, 50, *([ord(glyph)] * 6))
    camera = vision.look_at((0.75, 0.0, 0.3), (0.75 + 1e-6, 0.0, -0.2), (1, 0, 0))
    out += struct.pack("<6d", 0.75, 0.0, 1.0, 0.75, 0.0, -1.0) + camera.astype("<f8").tobytes()
    out += struct.pack("<4d2iH", 400.0, 400.0, 320.0, 200.0, 640, 400, 3)
    return (
        out + np.array([[0.75, 0.0, -0.13], [0.8, 0.1, -0.13], [5, 5, 5]]).astype("<f8").tobytes()
    )


def _run_spatial(data: bytes) -> None:
    r = _Reader(data)
    scene = spatial.Scene()
    for _ in range(r.u8() % 24):
        kind, ident = r.u8() % 3, f"b{r.u8() % 16}"
        pose = np.array(r.f64s(16)).reshape(4, 4)
        sx, sy, sz, mass, friction = r.f64s(5)
        color = tuple(r.take(3))
        glyphs = [r.i32() for _ in range(6)]
        if kind == 0:
            scene.add_table(
                ident, pose, size=np.array([sx, sy, sz]), friction=friction, color=color
            )
        elif kind == 1:
            scene.add_block(
                ident, pose, size=sx, mass=mass, friction=friction, color=color, glyphs=glyphs
            )
        else:
            scene.add_robot_body(ident, pose, size=np.array([sx, sy, sz]), friction=friction)
    p_from, p_to = np.array(r.f64s(3)), np.array(r.f64s(3))
    X = np.array(r.f64s(16)).reshape(4, 4)
    fx, fy, cx, cy = r.f64s(4)
    width, height, count = r.i32(), r.i32(), r.u16()
    points = np.frombuffer(r.take(count * 24), "<f8").reshape(count, 3)
    scene.step(1)
    hit = scene.ray_cast(p_from, p_to)
    assert not hit or math.isfinite(hit.distance)
    view = scene.visibility(X, spatial.CameraIntrinsics(fx, fy, cx, cy, width, height), points)
    assert view.status.shape == (count,)
    snapshot = scene.snapshot()
    assert len(snapshot) == len(scene.ids())
    if len(snapshot):
        vision.BoxScene(
            snapshot.pose, snapshot.size, snapshot.color, snapshot.glyphs, snapshot.kind
        ).validate()


def _spatial_seeds() -> tuple[bytes, ...]:
    table = (0, vision.pose_xyz_yaw((0.75, 0.0, -0.19)), (0.8, 1.2, 0.07), "A")
    blocks = [
        (1, vision.pose_xyz_yaw((0.7 + 0.06 * i, 0.0, -0.13), 0.3 * i), (0.05, 0.05, 0.05), c)
        for i, c in enumerate("ABC")
    ]
    arm = (2, vision.pose_xyz_yaw((0.5, 0.3, 0.1)), (0.1, 0.1, 0.3), "A")
    return (_spatial_input([table, *blocks]), _spatial_input([table, arm, *blocks[:1]]))


def _generate_spatial(rng: random.Random) -> bytes:
    data = bytearray(rng.choice(_SPATIAL_SEEDS))
    if rng.random() < 0.4:
        return _mutate(bytes(data), rng)
    bodies = data[0]
    for _ in range(rng.randint(1, 4)):
        value = rng.choice((*_DOUBLES, rng.uniform(-2, 2)))
        if bodies and rng.random() < 0.6:
            at = (
                1
                + rng.randrange(bodies) * _BODY
                + 2
                + 8 * rng.choice((3, 7, 11, 16, 17, 18, 19, 20))
            )
        else:
            at = 1 + bodies * _BODY + 8 * rng.randrange(6 + 16 + 4)
        struct.pack_into("<d", data, at, value)
    return bytes(data)


_SCENE_SEEDS = _scene_seeds()
_CAMERA_SEEDS = _camera_seeds()
_SPATIAL_SEEDS = _spatial_seeds()

TARGETS = [
    Target(
        name="vision.detect",
        generate=_generate_detect,
        run=_run_detect,
        expected=_BAD,
        seeds=_frame_seeds(),
        time_limit=5.0,
    ),
    Target(
        name="vision.render",
        generate=_generate_render,
        run=_run_render,
        expected=_BAD,
        seeds=_SCENE_SEEDS,
    ),
    Target(
        name="vision.camera_model",
        generate=_generate_camera,
        run=_run_camera,
        expected=_BAD,
        seeds=_CAMERA_SEEDS,
    ),
    Target(
        name="vision.spatial_scene",
        generate=_generate_spatial,
        run=_run_spatial,
        expected=(*_BAD, CogbaxterError),
        seeds=_SPATIAL_SEEDS,
    ),
]
