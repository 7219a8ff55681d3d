"""Which renderer drew a synthetic capture: a fingerprint of the synthetic world's source.

Generated data (``data/generated/``) is not in git and its builders keep what is already on
disk (resumable runs), so a checkout can carry captures that an earlier version of the renderer
drew. Networks score differently on them (the splits kept until 2026-12-17 were drawn before
the soft furniture shadows, and the bundled networks lost 0.1 of depth δ1 on a fresh render),
so numbers on synthetic data are only comparable within one renderer. Every capture's
``synth.json`` records :func:`renderer_fingerprint` under ``"renderer"``; the builders draw a
capture again when its fingerprint is not this checkout's (:func:`is_current`), and evaluation
scripts write :func:`describe` into their result headers.

The fingerprint is the SHA-256 of the ``griha/synth`` package's Python sources (file names and
bytes, sorted by name), so any edit there, even a comment, makes earlier renders stale: a
re-render costs minutes, a silently stale benchmark cost a session's conclusions.
"""

from __future__ import annotations

import hashlib
import json
from collections import Counter
from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

__all__ = ["renderer_fingerprint", "rendered_by", "is_current", "describe"]

_PACKAGE = Path(__file__).resolve().parent


@lru_cache(maxsize=1)
def renderer_fingerprint() -> str:
    """12 hex digits identifying this checkout's synthetic-world sources (``griha/synth``)."""
    h = hashlib.sha256()
    for path in sorted(_PACKAGE.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:12]


def rendered_by(folder: str | Path) -> str | None:
    """The renderer fingerprint a capture folder's ``synth.json`` records.

    None: no readable record or no fingerprint in it (a capture from before fingerprints, or
    not a synthetic one).
    """
    try:
        record = json.loads((Path(folder) / "synth.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    value = record.get("renderer") if isinstance(record, dict) else None
    return value if isinstance(value, str) else None


def is_current(folder: str | Path) -> bool:
    """Whether this checkout's renderer drew the capture in ``folder``."""
    return rendered_by(folder) == renderer_fingerprint()


def describe(folders: Iterable[str | Path]) -> str:
    """One line for a result file's header: which renderers drew these captures.

    >>> describe([])
    'Renders: no synthetic captures.'
    """
    counts = Counter(rendered_by(f) for f in folders)
    total = sum(counts.values())
    if not total:
        return "Renders: no synthetic captures."
    current = renderer_fingerprint()
    if set(counts) == {current}:
        return f"Renders: all {total} captures by this checkout's renderer `{current}`."
    parts = ", ".join(f"{n} by `{fp}`" if fp else f"{n} unrecorded (earlier renderer)"
                      for fp, n in counts.most_common())
    return (f"Renders: **{total - counts.get(current, 0)} of {total} captures are not by this "
            f"checkout's renderer `{current}`** ({parts}): compare only with numbers on the "
            "same renders.")
