"""The language a person reads: German (the lecture's, and the default) or English.

The frame around the exercises (help texts, errors, progress and summary lines) follows the
same choice as the exercises: ``--lang`` on the command line, else the environment variable
``CGTUTOR_LANG``, else German. Codes (``light-not-normalized``) stay stable identifiers in
JSON and reports whatever the language.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence

LANGS = ("de", "en")
DEFAULT_LANG = "de"
#: The environment variable that chooses the language when ``--lang`` is not given.
ENV_VAR = "CGTUTOR_LANG"


def env_lang(environ: Mapping[str, str] | None = None) -> str | None:
    """The language ``CGTUTOR_LANG`` names (``de`` or ``en``, any case), or None.

    >>> env_lang({"CGTUTOR_LANG": "EN"}), env_lang({"CGTUTOR_LANG": "fr"}), env_lang({})
    ('en', None, None)
    """
    value = (os.environ if environ is None else environ).get(ENV_VAR, "").strip().lower()
    return value if value in LANGS else None


def arg_lang(args: Sequence[str]) -> str | None:
    """The last ``--lang X`` or ``--lang=X`` among ``args`` (before a ``--``), if it names a
    language.

    >>> arg_lang(["check", "x", "1", "--lang", "en"]), arg_lang(["--lang=de"]), arg_lang([])
    ('en', 'de', None)
    """
    found = None
    for i, a in enumerate(args):
        if a == "--":
            break
        value = None
        if a == "--lang" and i + 1 < len(args):
            value = args[i + 1]
        elif a.startswith("--lang="):
            value = a.partition("=")[2]
        if value is not None and value.lower() in LANGS:
            found = value.lower()
    return found


def frame_lang(args: Sequence[str], environ: Mapping[str, str] | None = None) -> str:
    """The language of the frame for a command line: ``--lang``, else ``CGTUTOR_LANG``, else
    German.

    >>> frame_lang(["--help"], {}), frame_lang(["--help"], {"CGTUTOR_LANG": "en"})
    ('de', 'en')
    >>> frame_lang(["check", "--lang", "de"], {"CGTUTOR_LANG": "en"})
    'de'
    """
    return arg_lang(args) or env_lang(environ) or DEFAULT_LANG


#: A comma between two numbers (a tuple separator in English digits), and a decimal point.
_TUPLE_COMMA = re.compile(r"(?<=[\d)\]]),\s+(?=[-−+]?[\d(\[])")
_DECIMAL_POINT = re.compile(r"(?<=\d)\.(?=\d)")


def german_numbers(text: str) -> str:
    """``text`` with German number punctuation, for a cell of the frame that was written with
    English digits (the ``gl`` comparison): a comma between two numbers becomes ``; `` (the
    tuple separator once commas are decimal), then a decimal point between digits a comma.

    >>> german_numbers("0,75 ≈ 0.750000"), german_numbers("(24, 47)"), german_numbers("71.6000")
    ('0,75 ≈ 0,750000', '(24; 47)', '71,6000')
    >>> german_numbers("(i, j)"), german_numbers("GL_REPEAT s=-2.3"), german_numbers("1, -0.5")
    ('(i, j)', 'GL_REPEAT s=-2,3', '1; -0,5')
    """
    return _DECIMAL_POINT.sub(",", _TUPLE_COMMA.sub("; ", text))
