"""Visual persistence: which blocks a controller believes are in view, frame after frame.

Each block in view is a :class:`Track`: its name, position and yaw in ``base``, and its
persistence p in 0..4 (the paper's L_Controller). A frame in which the track's block is
identified raises p by one (at most 4); a frame in which it is not lowers p by one, and a track
at p = 0 is dropped. A new block starts at p = 1, so it reaches 4, and goes up to the Spatial
node, on the fourth frame in a row it is seen; a block gone from view falls below 4 at the
first frame that misses it.

A *disturbed* frame (:mod:`cogbaxter.nodes.controller.perception`: a hand across the view, a
person's arm) lowers nothing: what it fails to show is hidden, not gone. It still raises the
tracks it shows, so a block can only enter the p = 4 set through four frames that show it.

Matching: a sighting of a letter continues the track of that letter within
:data:`MATCH_RADIUS` of it; a sighting of an unknown symbol continues the nearest unknown track
within that radius, or starts one under a generated id (``?1``, ``?2``, ...). A letter seen far
from its track starts a second track of that letter; the old one fades as its place stays
empty, so a block that was moved appears at its new place only once the view there is stable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from cogbaxter.nodes.records import Position, SeenBlock

FULL = 4
"""The persistence at which a block counts as seen (and goes up to the Spatial node)."""

MATCH_RADIUS = 0.03
"""Farthest (m) a sighting may be from a track to continue it: less than a block's edge, more
than the frame-to-frame scatter of one block's position (a few millimetres)."""


@dataclass(frozen=True)
class Sighting:
    """A block identified in one frame, placed in ``base``.

    Attributes:
        letter: its letter, or None for a symbol outside the alphabet.
        position: its centre in ``base`` (m).
        yaw: its yaw about ``base`` z, folded to [-π/4, π/4).
        p_Camera: its centre in the camera frame (m), for servoing.
    """

    letter: str | None
    position: Position
    yaw: float
    p_Camera: Position


@dataclass(frozen=True)
class Track:
    """One block the controller believes is in view.

    Attributes:
        name: its letter, or a generated id (``?3``) for an unknown symbol.
        known: whether ``name`` is a letter.
        position: its centre in ``base`` from the newest frame it was seen in.
        yaw: its yaw, folded.
        p: persistence, 1..4.
        last_seen: capture time of that frame (s).
    """

    name: str
    known: bool
    position: Position
    yaw: float
    p: int
    last_seen: float

    def seen(self) -> SeenBlock:
        """The record that goes up to the Spatial node."""
        return SeenBlock(self.name, self.known, self.position, self.yaw, self.last_seen)


def update_tracks(
    tracks: tuple[Track, ...],
    sightings: tuple[Sighting, ...],
    time: float,
    next_id: int,
    *,
    disturbed: bool = False,
) -> tuple[tuple[Track, ...], int]:
    """One frame's persistence bookkeeping.

    Args:
        tracks: the tracks before the frame.
        sightings: the blocks identified in it.
        time: its capture time.
        next_id: the number of the next generated id.
        disturbed: whether the frame is disturbed (then no track is lowered).

    Returns:
        The tracks after the frame (sorted by name) and the next generated id.
    """
    remaining = list(tracks)
    updated: list[Track] = []
    for s in sightings:
        best, best_d = -1, MATCH_RADIUS
        for k, t in enumerate(remaining):
            if (t.name == s.letter) if s.letter is not None else not t.known:
                d = math.dist(t.position, s.position)
                if d <= best_d:
                    best, best_d = k, d
        if best >= 0:
            t = remaining.pop(best)
            p = t.p + 1 if t.p < FULL else FULL
            updated.append(Track(t.name, t.known, s.position, s.yaw, p, time))
        elif s.letter is not None:
            updated.append(Track(s.letter, True, s.position, s.yaw, 1, time))
        else:
            updated.append(Track(f"?{next_id}", False, s.position, s.yaw, 1, time))
            next_id += 1
    for t in remaining:
        if disturbed:
            updated.append(t)
        elif t.p > 1:
            updated.append(Track(t.name, t.known, t.position, t.yaw, t.p - 1, t.last_seen))
    updated.sort(key=lambda t: (t.name, t.last_seen))
    return tuple(updated), next_id


def reported(tracks: tuple[Track, ...]) -> tuple[SeenBlock, ...]:
    """The blocks that go up: tracks at full persistence, one per name (the newest)."""
    chosen: dict[str, Track] = {}
    for t in tracks:
        if t.p == FULL and (t.name not in chosen or t.last_seen > chosen[t.name].last_seen):
            chosen[t.name] = t
    return tuple(chosen[name].seen() for name in sorted(chosen))


__all__ = ["FULL", "MATCH_RADIUS", "Sighting", "Track", "reported", "update_tracks"]
