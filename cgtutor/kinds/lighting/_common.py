"""Shared machinery of the lighting kinds ``diffuse``, ``specular`` and ``phong``: the one name
the kinds import (``from cgtutor.kinds.lighting import _common as lc``), re-exporting the
modules beside it, split by responsibility. The worked solution's and the tutor steps' names
(``_explain``, ``_steps``) are re-exported lazily (:data:`LAZY`, the module's ``__getattr__``):
a ``check`` needs neither, and they are a third of the lighting kinds' code.

* :mod:`~cgtutor.kinds.lighting._codes`: precision and limits, misconception codes, messages;
* :mod:`~cgtutor.kinds.lighting._scene`: scenes, their fields, validation and reading;
* :mod:`~cgtutor.kinds.lighting._key`: the key, the mistaken evaluator, separated mistakes and
  null answers;
* :mod:`~cgtutor.kinds.lighting._explain`: texts and the exact (sympy) worked solutions;
* :mod:`~cgtutor.kinds.lighting._generate`: slide-like scenes for generators;
* :mod:`~cgtutor.kinds.lighting._steps`: the tutor steps with follow-through.

A rule is changed in its module; this one only names them.

One shape for the three kinds (docs/conventions.md §1):

* :class:`SceneFields` says which fields a kind takes; :func:`validate_scene` checks a sheet's
  table field by field (SheetError naming the field) and returns the normalised JSON form;
  :func:`scene_of` turns that form into a :class:`Scene`.
* :func:`key_terms` is the answer key's path: :func:`cgtutor.math.lighting.phong_terms` (float64,
  scale-safe, no sympy).
* :func:`mistaken_terms` evaluates the same model in plain floats *while making named
  mistakes* (a set of misconception codes); with no mistakes it is the model itself. The kinds
  compose their answers from its terms, so every misconception is computed, never hard-coded.
* :func:`separated_misconceptions` drops the mistakes whose answers coincide with the key or
  with an earlier mistake, with a safety margin so that a rounded mistaken answer can never
  be read as another one.
* :func:`exact_scene` and the ``*_step`` helpers build the worked solution with sympy, which
  they import inside (never at module import time).
* :func:`tutor_steps` (through :func:`steps_of`, memoised) is the kinds' ``Kind.steps``: the
  slides' chain N, E, L_j, N·L_j, the terms, the sum, each step from the student's own earlier
  values (follow-through) and from the right ones (the key), with the mistakes at their step;
  exact (Fractions) where the values are, 60-digit decimals rounded once to a float where not.
* :func:`generate_scene` draws slide-like scenes (small integers, simple normals, one-decimal
  reflectances) from a :class:`random.Random` using only ``randint``/``choice``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from cgtutor.kinds.lighting._codes import ALL_LIGHTS_SUMMED as ALL_LIGHTS_SUMMED
from cgtutor.kinds.lighting._codes import AMBIENT_ONLY as AMBIENT_ONLY
from cgtutor.kinds.lighting._codes import AMBIENT_PER_LIGHT as AMBIENT_PER_LIGHT
from cgtutor.kinds.lighting._codes import (
    AMBIENT_WITH_DIFFUSE_REFLECTANCE as AMBIENT_WITH_DIFFUSE_REFLECTANCE,
)
from cgtutor.kinds.lighting._codes import BLINN_FOR_PHONG as BLINN_FOR_PHONG
from cgtutor.kinds.lighting._codes import CACHE_SIZE as CACHE_SIZE
from cgtutor.kinds.lighting._codes import CHANNELS as CHANNELS
from cgtutor.kinds.lighting._codes import CLAMPED_TO_ONE as CLAMPED_TO_ONE
from cgtutor.kinds.lighting._codes import COLOR_NOT_COMPONENTWISE as COLOR_NOT_COMPONENTWISE
from cgtutor.kinds.lighting._codes import DEFAULT_PLACES as DEFAULT_PLACES
from cgtutor.kinds.lighting._codes import DEFAULT_TOLERANCE as DEFAULT_TOLERANCE
from cgtutor.kinds.lighting._codes import DIFFUSE_COSINE_IN_SPECULAR as DIFFUSE_COSINE_IN_SPECULAR
from cgtutor.kinds.lighting._codes import EARLY_PLACES as EARLY_PLACES
from cgtutor.kinds.lighting._codes import EXPLAIN_PLACES as EXPLAIN_PLACES
from cgtutor.kinds.lighting._codes import EXPONENT_AS_FACTOR as EXPONENT_AS_FACTOR
from cgtutor.kinds.lighting._codes import EXPONENT_ON_COLOR as EXPONENT_ON_COLOR
from cgtutor.kinds.lighting._codes import EYE_NOT_NORMALIZED as EYE_NOT_NORMALIZED
from cgtutor.kinds.lighting._codes import EYE_POSITION_AS_DIRECTION as EYE_POSITION_AS_DIRECTION
from cgtutor.kinds.lighting._codes import EYE_REVERSED as EYE_REVERSED
from cgtutor.kinds.lighting._codes import GENERATE_TRIES as GENERATE_TRIES
from cgtutor.kinds.lighting._codes import GLSL_REFLECT_SIGN as GLSL_REFLECT_SIGN
from cgtutor.kinds.lighting._codes import HALFWAY_NOT_NORMALIZED as HALFWAY_NOT_NORMALIZED
from cgtutor.kinds.lighting._codes import LIGHT_COLOR_IGNORED as LIGHT_COLOR_IGNORED
from cgtutor.kinds.lighting._codes import LIGHT_NOT_NORMALIZED as LIGHT_NOT_NORMALIZED
from cgtutor.kinds.lighting._codes import LONG_DECIMAL_PLACES as LONG_DECIMAL_PLACES
from cgtutor.kinds.lighting._codes import MAX_COLOR as MAX_COLOR
from cgtutor.kinds.lighting._codes import MAX_EXACT_BITS as MAX_EXACT_BITS
from cgtutor.kinds.lighting._codes import MAX_EXACT_TEXT as MAX_EXACT_TEXT
from cgtutor.kinds.lighting._codes import MAX_EXPAND_POWER as MAX_EXPAND_POWER
from cgtutor.kinds.lighting._codes import MAX_LIGHTS as MAX_LIGHTS
from cgtutor.kinds.lighting._codes import MAX_MISCONCEPTION_MAGNITUDE as MAX_MISCONCEPTION_MAGNITUDE
from cgtutor.kinds.lighting._codes import MAX_SHININESS as MAX_SHININESS
from cgtutor.kinds.lighting._codes import MESSAGES as MESSAGES
from cgtutor.kinds.lighting._codes import MISSING_AMBIENT as MISSING_AMBIENT
from cgtutor.kinds.lighting._codes import MISSING_DIFFUSE as MISSING_DIFFUSE
from cgtutor.kinds.lighting._codes import MISSING_SPECULAR as MISSING_SPECULAR
from cgtutor.kinds.lighting._codes import NO_CLAMP as NO_CLAMP
from cgtutor.kinds.lighting._codes import NO_EXPONENT as NO_EXPONENT
from cgtutor.kinds.lighting._codes import NO_HIGHLIGHT as NO_HIGHLIGHT
from cgtutor.kinds.lighting._codes import NORMAL_NOT_NORMALIZED as NORMAL_NOT_NORMALIZED
from cgtutor.kinds.lighting._codes import NOTHING_NORMALIZED as NOTHING_NORMALIZED
from cgtutor.kinds.lighting._codes import OBSERVER_IN_DIFFUSE as OBSERVER_IN_DIFFUSE
from cgtutor.kinds.lighting._codes import ONLY_FIRST_LIGHT as ONLY_FIRST_LIGHT
from cgtutor.kinds.lighting._codes import PHONG_FOR_BLINN as PHONG_FOR_BLINN
from cgtutor.kinds.lighting._codes import POSITION_AS_DIRECTION as POSITION_AS_DIRECTION
from cgtutor.kinds.lighting._codes import REFLECT_PLUS as REFLECT_PLUS
from cgtutor.kinds.lighting._codes import REFLECTANCE_FORGOTTEN as REFLECTANCE_FORGOTTEN
from cgtutor.kinds.lighting._codes import ROUNDED_EARLY as ROUNDED_EARLY
from cgtutor.kinds.lighting._codes import SEPARATION_FACTOR as SEPARATION_FACTOR
from cgtutor.kinds.lighting._codes import SPECULAR_COLOR_FROM_DIFFUSE as SPECULAR_COLOR_FROM_DIFFUSE
from cgtutor.kinds.lighting._codes import VECTOR_REVERSED as VECTOR_REVERSED
from cgtutor.kinds.lighting._codes import WRONG_LIGHT as WRONG_LIGHT
from cgtutor.kinds.lighting._codes import FVec as FVec
from cgtutor.kinds.lighting._codes import Vec as Vec
from cgtutor.kinds.lighting._generate import COLORS as COLORS
from cgtutor.kinds.lighting._generate import NICE_OFFSETS as NICE_OFFSETS
from cgtutor.kinds.lighting._generate import NORMALS as NORMALS
from cgtutor.kinds.lighting._generate import TENTHS as TENTHS
from cgtutor.kinds.lighting._generate import UNIT_LENGTH_NORMALS as UNIT_LENGTH_NORMALS
from cgtutor.kinds.lighting._generate import blinn_observer as blinn_observer
from cgtutor.kinds.lighting._generate import coloured_rgb as coloured_rgb
from cgtutor.kinds.lighting._generate import frac_dot as frac_dot
from cgtutor.kinds.lighting._generate import generate_until as generate_until
from cgtutor.kinds.lighting._generate import json_int as json_int
from cgtutor.kinds.lighting._generate import json_rgb as json_rgb
from cgtutor.kinds.lighting._generate import mirror_offset as mirror_offset
from cgtutor.kinds.lighting._generate import nice_offset as nice_offset
from cgtutor.kinds.lighting._generate import nice_offset_on_side as nice_offset_on_side
from cgtutor.kinds.lighting._generate import offset as offset
from cgtutor.kinds.lighting._generate import one_decimal_rgb as one_decimal_rgb
from cgtutor.kinds.lighting._key import MAX_GENERATED_EXACT as MAX_GENERATED_EXACT
from cgtutor.kinds.lighting._key import SceneKind as SceneKind
from cgtutor.kinds.lighting._key import Terms as Terms
from cgtutor.kinds.lighting._key import behind as behind
from cgtutor.kinds.lighting._key import clamped_to_one as clamped_to_one
from cgtutor.kinds.lighting._key import conventions_differ as conventions_differ
from cgtutor.kinds.lighting._key import copied_inputs as copied_inputs
from cgtutor.kinds.lighting._key import cosine_is_one as cosine_is_one
from cgtutor.kinds.lighting._key import exact_short as exact_short
from cgtutor.kinds.lighting._key import expected_rgb as expected_rgb
from cgtutor.kinds.lighting._key import facing as facing
from cgtutor.kinds.lighting._key import key_terms as key_terms
from cgtutor.kinds.lighting._key import mistaken_terms as mistaken_terms
from cgtutor.kinds.lighting._key import more_misconceptions as more_misconceptions
from cgtutor.kinds.lighting._key import rational_answer as rational_answer
from cgtutor.kinds.lighting._key import scene_vectors as scene_vectors
from cgtutor.kinds.lighting._key import separated_misconceptions as separated_misconceptions
from cgtutor.kinds.lighting._key import summed as summed
from cgtutor.kinds.lighting._key import total as total
from cgtutor.kinds.lighting._key import well_separated as well_separated
from cgtutor.kinds.lighting._scene import ALL_LIGHTS as ALL_LIGHTS
from cgtutor.kinds.lighting._scene import ZERO as ZERO
from cgtutor.kinds.lighting._scene import Light as Light
from cgtutor.kinds.lighting._scene import Scene as Scene
from cgtutor.kinds.lighting._scene import SceneFields as SceneFields
from cgtutor.kinds.lighting._scene import _vec3 as _vec3
from cgtutor.kinds.lighting._scene import scene_of as scene_of
from cgtutor.kinds.lighting._scene import validate_scene as validate_scene
from cgtutor.kinds.text import num as num
from cgtutor.kinds.text import point_text as point_text

if TYPE_CHECKING:  # pragma: no cover - for the type checker; at run time see __getattr__
    from cgtutor.kinds.lighting._explain import ExactLight as ExactLight
    from cgtutor.kinds.lighting._explain import ExactScene as ExactScene
    from cgtutor.kinds.lighting._explain import answer_format as answer_format
    from cgtutor.kinds.lighting._explain import backface_note as backface_note
    from cgtutor.kinds.lighting._explain import channel_step as channel_step
    from cgtutor.kinds.lighting._explain import convention_sentence as convention_sentence
    from cgtutor.kinds.lighting._explain import dec as dec
    from cgtutor.kinds.lighting._explain import dec_vec as dec_vec
    from cgtutor.kinds.lighting._explain import exact_scene as exact_scene
    from cgtutor.kinds.lighting._explain import exact_sum as exact_sum
    from cgtutor.kinds.lighting._explain import expandable as expandable
    from cgtutor.kinds.lighting._explain import final_decimal as final_decimal
    from cgtutor.kinds.lighting._explain import light_steps as light_steps
    from cgtutor.kinds.lighting._explain import luminance_note as luminance_note
    from cgtutor.kinds.lighting._explain import model_name as model_name
    from cgtutor.kinds.lighting._explain import normal_step as normal_step
    from cgtutor.kinds.lighting._explain import observer_steps as observer_steps
    from cgtutor.kinds.lighting._explain import paren as paren
    from cgtutor.kinds.lighting._explain import scene_table as scene_table
    from cgtutor.kinds.lighting._explain import simpler as simpler
    from cgtutor.kinds.lighting._explain import sym_dec_vec as sym_dec_vec
    from cgtutor.kinds.lighting._explain import sym_float as sym_float
    from cgtutor.kinds.lighting._explain import sym_tex as sym_tex
    from cgtutor.kinds.lighting._explain import sym_text as sym_text
    from cgtutor.kinds.lighting._explain import sym_vec_tex as sym_vec_tex
    from cgtutor.kinds.lighting._explain import sym_vec_text as sym_vec_text
    from cgtutor.kinds.lighting._steps import MAX_STEP_BITS as MAX_STEP_BITS
    from cgtutor.kinds.lighting._steps import MAX_STEP_MAGNITUDE as MAX_STEP_MAGNITUDE
    from cgtutor.kinds.lighting._steps import STEP_DIGITS as STEP_DIGITS
    from cgtutor.kinds.lighting._steps import Mistakes as Mistakes
    from cgtutor.kinds.lighting._steps import Values as Values
    from cgtutor.kinds.lighting._steps import X as X
    from cgtutor.kinds.lighting._steps import XVec as XVec
    from cgtutor.kinds.lighting._steps import steps_of as steps_of
    from cgtutor.kinds.lighting._steps import tutor_steps as tutor_steps
    from cgtutor.kinds.lighting._steps import x_div as x_div
    from cgtutor.kinds.lighting._steps import x_mul as x_mul
    from cgtutor.kinds.lighting._steps import x_neg as x_neg
    from cgtutor.kinds.lighting._steps import x_out as x_out
    from cgtutor.kinds.lighting._steps import x_pow as x_pow
    from cgtutor.kinds.lighting._steps import x_round as x_round
    from cgtutor.kinds.lighting._steps import x_sqrt as x_sqrt
    from cgtutor.kinds.lighting._steps import x_sum as x_sum
    from cgtutor.kinds.lighting._steps import xv as xv
    from cgtutor.kinds.lighting._steps import xv_add as xv_add
    from cgtutor.kinds.lighting._steps import xv_dot as xv_dot
    from cgtutor.kinds.lighting._steps import xv_scale as xv_scale
    from cgtutor.kinds.lighting._steps import xv_sub as xv_sub
    from cgtutor.kinds.lighting._steps import xv_unit as xv_unit

#: The worked solution's and the tutor steps' names, imported on first use (a ``check``
#: needs neither): name -> module.
LAZY: dict[str, str] = {
    "ExactLight": "cgtutor.kinds.lighting._explain",
    "ExactScene": "cgtutor.kinds.lighting._explain",
    "answer_format": "cgtutor.kinds.lighting._explain",
    "backface_note": "cgtutor.kinds.lighting._explain",
    "channel_step": "cgtutor.kinds.lighting._explain",
    "convention_sentence": "cgtutor.kinds.lighting._explain",
    "dec": "cgtutor.kinds.lighting._explain",
    "dec_vec": "cgtutor.kinds.lighting._explain",
    "exact_scene": "cgtutor.kinds.lighting._explain",
    "exact_sum": "cgtutor.kinds.lighting._explain",
    "expandable": "cgtutor.kinds.lighting._explain",
    "final_decimal": "cgtutor.kinds.lighting._explain",
    "light_steps": "cgtutor.kinds.lighting._explain",
    "luminance_note": "cgtutor.kinds.lighting._explain",
    "model_name": "cgtutor.kinds.lighting._explain",
    "normal_step": "cgtutor.kinds.lighting._explain",
    "observer_steps": "cgtutor.kinds.lighting._explain",
    "paren": "cgtutor.kinds.lighting._explain",
    "scene_table": "cgtutor.kinds.lighting._explain",
    "simpler": "cgtutor.kinds.lighting._explain",
    "sym_dec_vec": "cgtutor.kinds.lighting._explain",
    "sym_float": "cgtutor.kinds.lighting._explain",
    "sym_tex": "cgtutor.kinds.lighting._explain",
    "sym_text": "cgtutor.kinds.lighting._explain",
    "sym_vec_tex": "cgtutor.kinds.lighting._explain",
    "sym_vec_text": "cgtutor.kinds.lighting._explain",
    "MAX_STEP_BITS": "cgtutor.kinds.lighting._steps",
    "MAX_STEP_MAGNITUDE": "cgtutor.kinds.lighting._steps",
    "STEP_DIGITS": "cgtutor.kinds.lighting._steps",
    "Mistakes": "cgtutor.kinds.lighting._steps",
    "Values": "cgtutor.kinds.lighting._steps",
    "X": "cgtutor.kinds.lighting._steps",
    "XVec": "cgtutor.kinds.lighting._steps",
    "steps_of": "cgtutor.kinds.lighting._steps",
    "tutor_steps": "cgtutor.kinds.lighting._steps",
    "x_div": "cgtutor.kinds.lighting._steps",
    "x_mul": "cgtutor.kinds.lighting._steps",
    "x_neg": "cgtutor.kinds.lighting._steps",
    "x_out": "cgtutor.kinds.lighting._steps",
    "x_pow": "cgtutor.kinds.lighting._steps",
    "x_round": "cgtutor.kinds.lighting._steps",
    "x_sqrt": "cgtutor.kinds.lighting._steps",
    "x_sum": "cgtutor.kinds.lighting._steps",
    "xv": "cgtutor.kinds.lighting._steps",
    "xv_add": "cgtutor.kinds.lighting._steps",
    "xv_dot": "cgtutor.kinds.lighting._steps",
    "xv_scale": "cgtutor.kinds.lighting._steps",
    "xv_sub": "cgtutor.kinds.lighting._steps",
    "xv_unit": "cgtutor.kinds.lighting._steps",
}

if not TYPE_CHECKING:  # (the type checker sees the imports above, and flags a name not there)

    def __getattr__(name: str) -> Any:
        """A lazily re-exported name (:data:`LAZY`), imported and then kept in this module."""
        try:
            module = LAZY[name]
        except KeyError:
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
        import importlib

        value = getattr(importlib.import_module(module), name)
        globals()[name] = value
        return value
