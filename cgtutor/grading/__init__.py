"""Batch grading: a file of answers (CSV, TSV or JSON Lines) against a sheet → a report.

Issue 4, "Batch grading". The library side of ``cgtutor grade`` (no click, no rich here), in
modules whose imports point one way: :mod:`~cgtutor.grading.results` (a record's status and
result row) and :mod:`~cgtutor.grading.fast` (the fast path for plain numbers) import no other
grading module; :mod:`~cgtutor.grading.grader` (:class:`~cgtutor.grading.grader.Grader`, one
answer at a time) uses both; :mod:`~cgtutor.grading.reader` (the answers file as records) and
:mod:`~cgtutor.grading.report` (the report, the totals and the side files) use ``results``;
:mod:`~cgtutor.grading.engine` (:func:`~cgtutor.grading.engine.grade_file`, the run and its
worker processes) uses them all.

* **Input** is read as a stream. CSV/TSV: the delimiter is ``--delimiter``, else a tab for a
  ``.tsv`` file or a header line holding a tab, else ``;`` when the header line holds more
  ``;`` than ``,`` (German spreadsheets), else ``,``. JSON Lines (``.jsonl``/``.ndjson``, or a
  first line starting with ``{``): one object per line. Column (key) names are configurable.
* **Encoding**, decided per file before reading
  (:func:`~cgtutor.grading.reader.detect_encoding`): a UTF-16 BOM → UTF-16; the whole file
  strictly valid UTF-8 (BOM or not) → UTF-8; otherwise, if no line of the file is non-ASCII
  valid UTF-8 → Windows-1252 (German Excel), with a notice; else UTF-8, and each row holding
  bytes that are not UTF-8 becomes ``malformed-row`` ("malformed row: not UTF-8").
  Undecodable bytes never stop the run, in any encoding
  (:data:`~cgtutor.grading.reader.DECODE_ERRORS`), and text that is not Unicode (a lone
  surrogate, e.g. from a JSON ``\\ud800`` escape) makes its row ``malformed-row``.
* **Nothing is lost**: every record after the header (a CSV record may span several physical
  lines through a quoted newline; a JSON Lines record is one line) becomes exactly one report
  row with a :class:`~cgtutor.grading.results.Status`;
  ``sum(summary["status"].values()) == summary["records"]``. Blank records (nothing but
  whitespace and delimiters) are reported with status ``blank``.
* **Limits** (:mod:`~cgtutor.grading.reader`): the answers file must be a regular file of at
  most ``MAX_INPUT_BYTES``; a field longer than ``MAX_FIELD`` characters makes its row
  ``malformed-row`` and the report keeps the first ``KEEP_CHARS`` characters plus a marker; a
  physical line longer than ``MAX_LINE`` characters (its line end not counted) is skipped
  (the record holding it is ``malformed-row``); a CSV record over several lines holding more
  than ``MAX_RECORD`` characters is stopped, read to its end and reported as one
  ``malformed-row``. Memory stays bounded by these limits, the grader's caches
  (``ANSWER_CACHE_BYTES``, ``ANSWER_CACHE_MAX``, ``VARIANT_CACHE_MAX``) and the
  per-student/per-item totals.
* **Output**: the report and its side files are one :class:`cgtutor.fsutil.FileSet`: unnamed
  temporary files in the report's folder (``O_TMPFILE`` on Linux, else hidden
  ``.NAME.*.tmp``), all fsynced, then put in place together (without overwriting: ``link()``,
  which refuses an existing name atomically); a character device or named pipe at the
  report's name is written to in place, alone, never replaced. CSV cells that would run as
  spreadsheet formulas, at their start or after any ``,`` ``;`` tab ``|`` or line break, get a
  ``'`` there (:func:`~cgtutor.grading.report.csv_cell`); ``csv_dialect`` ``de`` writes ``;``
  and decimal commas (:data:`~cgtutor.grading.report.CSV_DIALECTS`). The rows file
  holds no timestamp; rows keep the input order; the same input gives a byte-identical
  report, with any ``jobs``.
* **Speed**: prepared variants (key, misconceptions, exact comparison bounds) are cached;
  results are cached per (variant, answer text); plain numeric answers take a fast path
  (:func:`~cgtutor.grading.fast.fast_values`) that reads exactly what
  :func:`~cgtutor.answers.parse_answer` reads and decides with exact integer arithmetic (float
  keys: a float test with a safety margin, the exact
  :meth:`~cgtutor.answers.Tolerance.accepts` when inside the margin), for the kinds that allow
  it (``Kind.fast_parse``); anything else goes through the kind's own ``check``.
"""
