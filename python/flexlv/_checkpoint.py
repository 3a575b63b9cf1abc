"""Append-only checkpoint file for chunked grid computations (used by :mod:`flexlv.maps`).

Layout (little-endian)::

    MAGIC (16 bytes) | header length (uint32) | header (JSON, utf-8)
    record*          : b"CHNK" | start (int64) | count (int64) | payload length (uint32)
                       | payload (an ``.npz`` archive, no pickles) | crc32 of payload (uint32)

Each finished chunk is appended as one record and flushed to disk (``fsync``) before the
computation goes on, so an interruption loses at most the chunks still running. A damaged record
(bad tag, length, CRC or archive) is dropped and reported (``Checkpoint.damaged``, and a logged
warning saying how many and why); reading resumes at the next record tag, so the valid records
after it are kept. A torn last record (the process died while writing it) is cut off before new
records are appended; the file is otherwise only ever appended to.
"""

from __future__ import annotations

import io
import json
import logging
import os
import struct
import zlib
from pathlib import Path

import numpy as np

from flexlv._core import __version__
from flexlv._validate import regular_file

__all__ = ["Checkpoint", "MAX_CHECKPOINT_BYTES"]

#: Largest checkpoint file read back (bytes).
MAX_CHECKPOINT_BYTES = 1 << 32


log = logging.getLogger(__name__)

MAGIC = b"FLEXLV-CKPT-v1\n\x00"
_REC = b"CHNK"
_REC_HEAD = struct.Struct("<4sqqI")
_CRC = struct.Struct("<I")


def _encode(arrays: dict) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return buf.getvalue()


def _decode(payload: bytes) -> dict:
    with np.load(io.BytesIO(payload), allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


class Checkpoint:
    """An append-only record file of finished chunks, tied to one set of arguments.

    Parameters
    ----------
    path : path-like
        The checkpoint file (created if missing).
    header : dict
        JSON-serialisable description of the computation (its ``"key"`` entry identifies the
        arguments), written with the flexlv version that wrote it (``"flexlv_version"``, added
        here). An existing file written for a different key raises ``ValueError``.

    Attributes
    ----------
    records : list of (start, count, dict of ndarray)
        The finished chunks read back from an existing file.
    damaged : list of (offset, reason)
        The damaged records that were dropped while reading it.
    """

    def __init__(self, path, header: dict):
        self.path = Path(path)
        self.header = {**header, "flexlv_version": __version__}
        self.records: list = []
        self.damaged: list[tuple[int, str]] = []
        regular_file("checkpoint", self.path, MAX_CHECKPOINT_BYTES, missing_ok=True)
        if self.path.exists() and self.path.stat().st_size > 0:
            self._read_existing()
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            h = json.dumps(header, sort_keys=True).encode()
            with open(self.path, "wb") as f:
                f.write(MAGIC + struct.pack("<I", len(h)) + h)
                f.flush()
                os.fsync(f.fileno())

    def _read_existing(self) -> None:
        with open(self.path, "rb") as f:
            data = f.read(MAX_CHECKPOINT_BYTES + 1)
        if len(data) > MAX_CHECKPOINT_BYTES:
            raise ValueError(f"checkpoint: {self.path} is larger than {MAX_CHECKPOINT_BYTES} bytes")
        if not data.startswith(MAGIC) or len(data) < len(MAGIC) + 4:
            raise ValueError(f"checkpoint: {self.path} is not a flexlv checkpoint file")
        (hlen,) = struct.unpack_from("<I", data, len(MAGIC))
        off = len(MAGIC) + 4
        try:
            old = json.loads(data[off : off + hlen].decode())
        except (UnicodeDecodeError, json.JSONDecodeError, RecursionError):
            raise ValueError(f"checkpoint: {self.path} has a damaged header") from None
        if not isinstance(old, dict):
            raise ValueError(f"checkpoint: {self.path} has a damaged header")
        if old.get("key") != self.header.get("key"):
            raise ValueError(
                f"checkpoint: {self.path} was written for other arguments "
                f"({_describe(old)}); this call is ({_describe(self.header)}). "
                "Use another checkpoint path or delete the file."
            )
        off += hlen
        good = off  # end of the last good record
        while off < len(data):
            reason = None
            if off + _REC_HEAD.size > len(data):
                reason = "truncated record header"
            else:
                tag, start, count, plen = _REC_HEAD.unpack_from(data, off)
                end = off + _REC_HEAD.size + plen + _CRC.size
                if tag != _REC:
                    reason = "bad record tag"
                elif end > len(data):
                    reason = "record runs past the end of the file"
                else:
                    payload = data[off + _REC_HEAD.size : end - _CRC.size]
                    (crc,) = _CRC.unpack_from(data, end - _CRC.size)
                    if crc != zlib.crc32(payload):
                        reason = "CRC mismatch"
                    else:
                        try:
                            arrays = _decode(payload)
                        except Exception as exc:  # noqa: BLE001 - any undecodable payload is damage
                            reason = f"undecodable payload ({type(exc).__name__})"
            if reason is None:
                self.records.append((int(start), int(count), arrays))
                off = good = end
                continue
            self.damaged.append((off, reason))
            nxt = data.find(_REC, off + 1)
            if nxt < 0:
                break
            off = nxt
        if self.damaged:
            reasons = "; ".join(f"at byte {o}: {r}" for o, r in self.damaged[:5])
            log.warning(
                "checkpoint %s: %d damaged record(s) dropped (%s); %d valid record(s) kept",
                self.path,
                len(self.damaged),
                reasons,
                len(self.records),
            )
        if good < len(data) and (not self.damaged or self.damaged[-1][0] >= good):
            # only damage after the last good record: cut it so that new records follow it
            with open(self.path, "r+b") as f:
                f.truncate(good)

    def append(self, start: int, count: int, arrays: dict) -> None:
        """Write one finished chunk (points ``start .. start + count - 1``) and flush it to disk."""
        payload = _encode(arrays)
        rec = _REC_HEAD.pack(_REC, start, count, len(payload)) + payload + _CRC.pack(zlib.crc32(payload))
        with open(self.path, "ab") as f:
            f.write(rec)
            f.flush()
            os.fsync(f.fileno())


def _describe(h: dict) -> str:
    keys = ("shape", "n_modes", "n_monitor", "flexlv_version")
    return ", ".join(f"{k}={h.get(k)}" for k in keys)
