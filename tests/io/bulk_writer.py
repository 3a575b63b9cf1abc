"""Writes a :class:`flexlv.Vehicle` as a Nastran beam-stick deck, the way Nastran pre-processors
write one (for the reader's tests; not part of the package).

Fields are written in the forms Nastran writers use: small field (8 columns, reals compressed to
``1.5+10``), large field (``GRID*`` with 16-column fields and ``*`` continuations), free field
(commas), or a mix (small-field cards with large-field springs and ``+`` continuation markers).
Reals are written exactly (their shortest Nastran form that reads back to the same float) where
that fits the field, otherwise rounded to the field (as a pre-processor does).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def nastran_real(v: float, width: int | None) -> str:
    """The shortest Nastran form of ``v`` that reads back to exactly ``v`` and fits ``width``."""
    v = float(v)
    if v == 0.0:
        return "0."
    for p in range(17):
        s = f"{v:.{p}e}"
        if float(s) == v:
            break
    mant, exp = s.split("e")
    if "." not in mant:
        mant += "."
    mant = mant.rstrip("0")
    e = int(exp)
    compact = mant + (f"{e:+d}" if e else "")
    plain = np.format_float_positional(v, unique=True, trim=".")
    if plain.startswith("0."):
        plain = plain[1:]
    elif plain.startswith("-0."):
        plain = "-" + plain[2:]
    cands = [c for c in (compact, plain) if float(_py(c)) == v]
    best = min(cands, key=len)
    if width is None or len(best) <= width:
        return best
    for p in range(15, -1, -1):  # rounded to fit, as a writer does (a grid at 2.4000000000000004)
        mant, exp = f"{v:.{p}e}".split("e")
        mant = (mant if "." in mant else mant + ".").rstrip("0")
        e = int(exp)
        t = mant + (f"{e:+d}" if e else "")
        if len(t) <= width:
            return t
    raise ValueError(f"{v!r} does not fit in {width} columns")


def _py(t: str) -> str:
    """Python float syntax of a Nastran real (for the writer's own check)."""
    body = t.lstrip("+-")
    sign = t[: len(t) - len(body)]
    for i in range(1, len(body)):
        if body[i] in "+-" and body[i - 1] not in "eE":
            return f"{sign}{body[:i]}e{body[i:]}"
    return t


class Deck:
    """Cards in one of the formats: ``small``, ``large``, ``free`` or ``mixed``."""

    def __init__(self, fmt: str):
        self.fmt = fmt
        self.lines: list[str] = []
        self._cont = 0

    def _marker(self) -> str:
        self._cont += 1
        return f"+C{self._cont:05d}"

    def card(self, name: str, *fields, large: bool | None = None) -> None:
        fmt = self.fmt
        if fmt == "mixed":
            fmt = "large" if large else "small"
        width = {"small": 8, "large": 16, "free": None}[fmt]
        text = [self._text(f, width) for f in fields]
        rows = [text[i : i + 8] for i in range(0, max(len(text), 1), 8)]
        if fmt == "free":
            for k, row in enumerate(rows):
                head = name if k == 0 else ""
                self.lines.append(",".join([head, *row]).rstrip(","))
            return
        if fmt == "small":
            for k, row in enumerate(rows):
                last = k == len(rows) - 1
                mark = "" if last else self._marker()
                head = name if k == 0 else self._prev
                self.lines.append((f"{head:<8}" + "".join(f"{t:>8}" for t in row)).ljust(72) + mark)
                self._prev = mark
            return
        # large: each row of eight is two half lines of four
        halves = []
        for row in rows:
            row = row + [""] * (8 - len(row))
            halves += [row[:4], row[4:]]
        while halves and not any(halves[-1]) and len(halves) % 2 == 0 and len(halves) > 2:
            halves = halves[:-2]
        prev = ""
        for k, half in enumerate(halves):
            last = k == len(halves) - 1
            mark = "" if last else "*" + self._marker()[1:]
            head = f"{name}*" if k == 0 else prev
            self.lines.append((f"{head:<8}" + "".join(f"{t:>16}" for t in half)).ljust(72) + mark)
            prev = mark

    @staticmethod
    def _text(f, width) -> str:
        if f is None:
            return ""
        if isinstance(f, str):
            return f
        if isinstance(f, (int, np.integer)) and not isinstance(f, bool):
            return str(int(f))
        return nastran_real(float(f), width)

    def write(self, path, head: str = "SOL 103\nCEND\nBEGIN BULK\n", tail: str = "ENDDATA\n") -> Path:
        p = Path(path)
        p.write_text(head + "\n".join(self.lines) + "\n" + tail, encoding="ascii")
        return p


def write_vehicle(
    vehicle,
    path,
    fmt: str = "small",
    *,
    elements_per_segment: int = 4,
    element_length: float | None = None,
    beam: str = "CBAR",
    joint: str = "CELAS2",
    wtmass: float = 1.0,
    e: float | None = None,
    x0: float = 0.0,
    nose: str = "x_min",
    yz: tuple[float, float] = (0.0, 0.0),
    plane: str = "xz",
    yaw_inertia: float = 0.7,
    extra: list | None = None,
) -> Path:
    """Writes ``vehicle`` as a stick along x (grids ``x0 + x`` or ``x0 - x``).

    Each segment is ``elements_per_segment`` beam elements (or as many as elements of at most
    ``element_length`` need, as the finite-element oracle meshes it) of one property (``E``: ``e`` or the
    segment's ``ei``, ``I = ei / E``, ``RHO = mass_per_length / WTMASS`` with ``A = 1``); the other
    bending plane gets ``yaw_inertia`` times the pitch inertia (so the orientation vector matters).
    Joints: two coincident grids joined by springs in the pitch components (``CELAS2``,
    ``CELAS1`` + ``PELAS`` or ``CBUSH`` + ``PBUSH``; rigid joints share a grid). Point masses:
    CONM2 on a grid at their position.
    """
    deck = Deck(fmt)
    t, r = (3, 5) if plane == "xz" else (2, 6)
    sgn = 1.0 if nose == "x_min" else -1.0
    deck.card("PARAM", "WTMASS", wtmass)
    gid = [0]
    eid = [100]

    def grid(x: float) -> int:
        gid[0] += 1
        deck.card("GRID", gid[0], None, x0 + sgn * x, yz[0], yz[1], large=True)
        return gid[0]

    xs_pm = {pm.x for pm in vehicle.point_masses}
    x = 0.0
    g_prev = grid(0.0)
    grid_at = {0.0: g_prev}
    for k, seg in enumerate(vehicle.segments):
        pid = k + 1
        ee = seg.ei if e is None else e
        i_pitch = seg.ei / ee
        i_other = yaw_inertia * i_pitch
        deck.card("MAT1", pid, ee, None, 0.3, seg.mass_per_length / wtmass, large=True)
        # plane 1 (I1) is the element x-y plane of the orientation vector v
        if beam == "CBAR":
            # v along the basic lateral axis of the pitch plane: plane 1 is the pitch plane
            deck.card("PBAR", pid, pid, 1.0, i_pitch, i_other, 0.5 * i_pitch, None, large=True)
            v = (0.0, 0.0, 1.0) if plane == "xz" else (0.0, 1.0, 0.0)
        else:
            # v along the other axis: plane 2 (I2) is the pitch plane
            deck.card("PBEAM", pid, pid, 1.0, i_other, i_pitch, 0.0, 0.5 * i_pitch, 0.0, large=True)
            v = (0.0, 1.0, 0.0) if plane == "xz" else (0.0, 0.0, 1.0)
        ne = elements_per_segment if element_length is None else math.ceil(seg.length / element_length - 1e-9)
        bounds = np.linspace(x, x + seg.length, ne + 1)
        # a point mass closer to another grid than the 16-column fields resolve sits on that
        # grid (the deck could not tell the two places apart)
        tol = 1e-9 * vehicle.length
        cuts: list[float] = []
        for c in sorted({float(b) for b in bounds[1:-1]} | {p for p in xs_pm if x < p < x + seg.length}):
            if c - (cuts[-1] if cuts else x) > tol and x + seg.length - c > tol:
                cuts.append(c)
        for xe in [*cuts, x + seg.length]:
            g = grid(xe)
            grid_at[xe] = g
            eid[0] += 1
            deck.card(beam, eid[0], pid, g_prev, g, *v)
            g_prev = g
        x += seg.length
        if k < len(vehicle.joints):
            jt = vehicle.joints[k]
            if math.isinf(jt.kr) and math.isinf(jt.ks):
                continue  # rigid: the next segment starts on the same grid
            g2 = grid(x)
            eid[0] += 1
            if joint == "CELAS2":
                deck.card("CELAS2", eid[0], jt.ks, g_prev, t, g2, t, large=True)
                eid[0] += 1
                deck.card("CELAS2", eid[0], jt.kr, g_prev, r, g2, r, large=True)
            elif joint == "CELAS1":
                deck.card("PELAS", 900 + 2 * k, jt.ks, None, None, 901 + 2 * k, jt.kr, large=True)
                deck.card("CELAS1", eid[0], 900 + 2 * k, g_prev, t, g2, t)
                eid[0] += 1
                deck.card("CELAS1", eid[0], 901 + 2 * k, g_prev, r, g2, r)
            else:
                kk = [1e12, 1e12, 1e12, 1e12, 1e12, 1e12]
                bb = [0.0] * 6
                kk[t - 1], kk[r - 1] = jt.ks, jt.kr
                bb[t - 1], bb[r - 1] = jt.cs, jt.cr
                deck.card("PBUSH", 800 + k, "K", *kk, None, "B", *bb, large=True)
                deck.card("CBUSH", eid[0], 800 + k, g_prev, g2, None, None, None, 0)
            g_prev = g2
    for k, pm in enumerate(vehicle.point_masses):
        g = grid_at[min(grid_at, key=lambda p: abs(p - pm.x))]
        i22 = pm.inertia if plane == "xz" else 0.0
        i33 = pm.inertia if plane == "xy" else 0.0
        deck.card("CONM2", 500 + k, g, None, pm.mass / wtmass, None, None, None, None,
                  0.0, 0.0, i22 / wtmass, 0.0, 0.0, i33 / wtmass, large=True)  # fmt: skip
    deck.card("EIGRL", 10, None, None, 12)
    for card in extra or []:
        deck.card(*card)
    return deck.write(path)
