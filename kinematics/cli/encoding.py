"""Output on terminals and pipes that cannot show every character the tables use (``PYTHONIOENCODING=ascii``,
a Latin-1 locale): each such character is written as its closest ASCII spelling, never as a crash.

:func:`tolerant_streams` gives ``sys.stdout`` and ``sys.stderr`` the error handler ``"kinematics-ascii"``
when their encoding cannot write the package's symbols (×, ω, θ, −, 𝕊, ℝ …): ``ω`` becomes ``w``,
``×`` becomes ``x``, other letters lose their accents, and what has no spelling becomes ``?``.
"""

from __future__ import annotations

import codecs
import io
import sys
import unicodedata

SPELLINGS = {"×": "x", "ω": "w", "θ": "theta", "φ": "phi", "α": "alpha", "β": "beta", "γ": "gamma", "λ": "lambda",
             "−": "-", "–": "-", "—": "-", "…": "...", "→": "->", "←": "<-", "≤": "<=", "≥": ">=", "≈": "~",
             "±": "+/-", "·": "*", "°": " deg", "²": "^2", "³": "^3", "⁻¹": "^-1", "𝕊": "S", "ℝ": "R", "⊕": "(+)",
             "‖": "||", "⁺": "+", "ᵀ": "^T", "“": '"', "”": '"', "‘": "'", "’": "'"}
"""ASCII spellings of the characters the command line writes."""
HANDLER = "kinematics-ascii"
SYMBOLS = "×ωθ−𝕊"
"""If a stream's encoding cannot write these, it gets :data:`HANDLER`."""


def _spell(error: UnicodeError) -> tuple[str, int]:
    if not isinstance(error, UnicodeEncodeError):
        raise error
    out = []
    for character in error.object[error.start:error.end]:
        spelling = SPELLINGS.get(character)
        if spelling is None:
            spelling = unicodedata.normalize("NFKD", character).encode("ascii", "ignore").decode() or "?"
        out.append(spelling)
    return "".join(out), error.end


codecs.register_error(HANDLER, _spell)


def tolerant_streams() -> None:
    """Give ``sys.stdout`` and ``sys.stderr`` the ASCII-spelling error handler if their encoding needs it."""
    for stream in (sys.stdout, sys.stderr):
        encoding = getattr(stream, "encoding", None)
        if not isinstance(stream, io.TextIOWrapper) or not encoding:
            continue
        try:
            SYMBOLS.encode(encoding)
        except UnicodeEncodeError:
            stream.reconfigure(errors=HANDLER)
        except LookupError:
            pass
