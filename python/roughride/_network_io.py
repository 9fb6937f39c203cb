"""Files and text from outside, for :mod:`roughride.network`: what a study
reads and writes is checked with ``os.stat`` before it is opened, and what
an error message quotes of a file is a short printable excerpt.

- :func:`file_problem` says why a path cannot be read as a file (a FIFO, a
  device, a folder, a dangling link) without opening it, so that a FIFO
  named as an input never blocks the run; :func:`read_regular` reads a
  regular file (opened non-blocking and checked again, against a swap
  between the check and the open) up to a size limit.
- :func:`excerpt` quotes a value read from a file: at most 40 characters,
  the non-printable ones escaped; :func:`printable` bounds and escapes a
  whole message.
"""

from __future__ import annotations

import os
import re
import stat
from typing import Optional

# What YAML 1.1 (PyYAML's reader) accepts; everything else is a control
# character (NUL, ESC, DEL, C1) or a non-character. Tab, LF and CR are the
# only control characters a study or sections file may hold.
NON_PRINTABLE = re.compile("[^\x09\x0A\x0D\x20-\x7E\x85\xA0-\uD7FF\uE000-\uFFFD\U00010000-\U0010FFFF]")
_LINE_BREAK = re.compile("\r\n|[\r\n\x85\u2028\u2029]")


def line_of(text: str, offset: int) -> int:
    """The 1-based line of a character offset, counting line breaks as YAML does."""
    return len(_LINE_BREAK.findall(text, 0, offset)) + 1


def printable(text: str, limit: int = 40) -> str:
    """`text` with its non-printable characters escaped (\\x00, \\n, \\u200b),
    cut to `limit` characters with an ellipsis."""
    text = str(text)
    cut = text[:limit]
    out = "".join(c if c.isprintable() else repr(c)[1:-1] for c in cut)
    return out + "…" if len(text) > limit else out


def excerpt(value, limit: int = 40) -> str:
    """A value read from a file, quoted for an error message: a string as
    'text' (its first `limit` characters, the non-printable ones escaped),
    anything else as its short repr; never the whole of a long value."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 128:
        return f"an integer of {value.bit_length()} bits"
    if isinstance(value, bytes):
        return f"{len(value)} bytes of binary data"
    if isinstance(value, str):
        return repr(printable(value, limit))
    try:
        text = repr(value)
    except (ValueError, RecursionError):
        return f"a {type(value).__name__}"
    return printable(text, limit)


_KINDS = ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISDIR, "a folder"), (stat.S_ISSOCK, "a socket"))


def kind_of(mode: int) -> Optional[str]:
    """None for a regular file, else what it is ('a FIFO (named pipe)', 'a folder', …)."""
    if stat.S_ISREG(mode):
        return None
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def file_problem(path: str) -> Optional[str]:
    """Why `path` is not a readable regular file (None when it is), found
    with os.stat: nothing is opened."""
    try:
        st = os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return "a symbolic link to nothing" if os.path.islink(path) else "no such file"
    except (OSError, ValueError) as e:        # ValueError: a NUL in the path
        return f"cannot read it: {getattr(e, 'strerror', None) or e}"
    kind = kind_of(st.st_mode)
    if kind is not None:
        return f"{kind}, not a regular file"
    return None


class FileProblem(OSError):
    """A file that is not a regular file, too large, or unreadable: str() is the cause alone."""


def read_regular(path: str, limit: Optional[int] = None, what: str = "file") -> bytes:
    """The bytes of a regular file, at most `limit` of them; FileProblem
    (the cause, one phrase) when it is not a regular file, is larger or
    cannot be read. A FIFO or a device is refused by os.stat before any
    open, and the open is non-blocking, checked again with fstat."""
    problem = file_problem(path)
    if problem is not None:
        raise FileProblem(problem)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except OSError as e:
        raise FileProblem(f"cannot read it: {e.strerror or e}") from None
    try:
        st = os.fstat(fd)
        kind = kind_of(st.st_mode)
        if kind is not None:
            raise FileProblem(f"{kind}, not a regular file")
        if limit is not None and st.st_size > limit:
            raise FileProblem(f"{st.st_size} bytes, larger than a {what} may be ({limit >> 20} MiB)")
        chunks, size = [], 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
            if limit is not None and size > limit:
                raise FileProblem(f"larger than a {what} may be ({limit >> 20} MiB)")
        return b"".join(chunks)
    except OSError as e:
        if isinstance(e, FileProblem):
            raise
        raise FileProblem(f"cannot read it: {e.strerror or e}") from None
    finally:
        os.close(fd)


def decode_text(data: bytes, bom: bool = False) -> tuple[Optional[str], Optional[tuple[int, str]]]:
    """(text, None), or (None, (line, cause)) for bytes that are not UTF-8
    or hold a control character. bom: a leading UTF-8 byte-order mark is dropped."""
    if bom and data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        return None, (line, f"not UTF-8 text (byte 0x{data[e.start]:02x} at offset {e.start})")
    m = NON_PRINTABLE.search(text)
    if m:
        return None, (line_of(text, m.start()), f"a control character U+{ord(m.group()):04X} (only tab, line feed "
                      "and carriage return may be in the file)")
    return text, None
