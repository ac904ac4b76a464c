"""The tutor: practice sessions (attempts, hints that escalate, steps), independent of the
terminal that shows them (:mod:`cgtutor.cli.practice` draws them with rich)."""

from cgtutor.tutor.session import KEYS, Session, SessionLog, Settings, Terminal, command_of

__all__ = ["KEYS", "Session", "SessionLog", "Settings", "Terminal", "command_of"]
