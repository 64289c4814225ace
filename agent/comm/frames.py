"""Length-prefixed framing of rcssserver3d's TCP stream (4-byte big-endian length, then the
payload), without sockets: :class:`FrameReader` splits what arrives, :func:`encode_frame` prefixes."""

from __future__ import annotations

import struct

from agent.errors import FrameTooLarge

__all__ = ["DEFAULT_MAX_FRAME", "FrameReader", "encode_frame"]

#: Default cap on an incoming frame's announced length (1 MiB).
DEFAULT_MAX_FRAME = 1 << 20
_HEADER = struct.Struct(">I")


def encode_frame(payload: bytes | str) -> bytes:
    """``payload`` with its 4-byte big-endian length prefix (str is encoded as ASCII)."""
    if isinstance(payload, str):
        payload = payload.encode("ascii")
    if len(payload) > 0xFFFFFFFF:
        raise ValueError("payload longer than 2**32 - 1 bytes")
    return _HEADER.pack(len(payload)) + payload


class FrameReader:
    """Sans-IO frame splitter: ``feed`` raw TCP bytes, get complete payloads back.

    An announced length above ``max_frame`` raises :class:`FrameTooLarge` as soon as the header is
    complete, before any of the body is buffered; the reader is then unusable (``failed``).
    """

    __slots__ = ("max_frame", "_buf", "_need", "failed")

    def __init__(self, max_frame: int = DEFAULT_MAX_FRAME) -> None:
        if max_frame < 0:
            raise ValueError("max_frame must be >= 0")
        self.max_frame = max_frame
        self._buf = bytearray()
        self._need = -1  # body length of the frame in progress, -1 = header not complete yet
        self.failed = False

    @property
    def buffered(self) -> int:
        """Bytes received but not yet returned as a frame."""
        return len(self._buf)

    @property
    def in_frame(self) -> bool:
        """True while part of a frame (header or body) has been received."""
        return bool(self._buf)

    def feed(self, data: bytes) -> list[bytes]:
        """Add ``data``; return the payloads completed by it, in order."""
        if self.failed:
            raise FrameTooLarge(-1, self.max_frame)
        buf = self._buf
        buf += data
        out: list[bytes] = []
        while True:
            if self._need < 0:
                if len(buf) < 4:
                    return out
                (n,) = _HEADER.unpack_from(buf)
                if n > self.max_frame:
                    self.failed = True
                    buf.clear()
                    raise FrameTooLarge(n, self.max_frame)
                del buf[:4]
                self._need = n
            n = self._need
            if len(buf) < n:
                return out
            out.append(bytes(buf[:n]))
            del buf[:n]
            self._need = -1
