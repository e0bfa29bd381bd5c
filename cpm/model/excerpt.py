"""Quoting a user's file in messages without echoing it: at most one line of a file's content,
truncated, ever appears in the messages about that file (the file may be anything a model
points at, e.g. a system file), the rest of the report names lines by number only."""
from __future__ import annotations

WIDTH = 40          # characters of the one quoted line


class Excerpt:
    """``ex(text)`` gives ``'text'`` (repr, cut to WIDTH characters + '…') the first time and ""
    afterwards; ``Excerpt(False)`` never quotes."""

    def __init__(self, allowed: bool = True):
        self.left = 1 if allowed else 0

    def __call__(self, text: str) -> str:
        if self.left <= 0:
            return ""
        self.left -= 1
        t = text.strip()
        return repr(t if len(t) <= WIDTH else t[:WIDTH] + "…")

    def suffix(self, text: str, sep: str = ": ") -> str:
        """``sep + quote`` the first time, "" afterwards."""
        q = self(text)
        return sep + q if q else ""


def looks_binary(data: bytes) -> bool:
    """NUL bytes, or not UTF-8 and mostly control characters: not a text file."""
    head = data[:65536]
    if b"\0" in head:
        return True
    try:
        head.decode("utf-8")
        return False
    except UnicodeDecodeError as e:
        if e.start >= len(head) - 4:        # a multi-byte character cut by the 64 KiB window
            return False
    ctrl = sum(1 for b in head if b < 9 or 13 < b < 32 or b == 127)
    return ctrl > len(head) // 10
