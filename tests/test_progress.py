"""Progress bars: drawn on a terminal, absent where output is a file or a pipe (CI, logs)."""

from __future__ import annotations

import io

from pipeline.progress import progress


class Terminal(io.StringIO):
    """A text stream that says it is a terminal, as a TTY does."""

    def isatty(self) -> bool:
        """A terminal."""
        return True


def test_a_terminal_gets_a_bar_and_every_item():
    """On a terminal a bar of the items out of their total is drawn; the items pass through."""
    stream = Terminal()
    assert list(progress(iter(range(5)), "jobs", total=5, stream=stream)) == list(range(5))
    text = stream.getvalue()
    assert "jobs:" in text and "0/5" in text  # redrawn at most every 0.1 s, then cleared


def test_a_pipe_gets_no_bar():
    """Not a terminal (a pipe, a file): nothing is written, the items still pass through."""
    stream = io.StringIO()
    assert list(progress(range(3), "jobs", stream=stream)) == [0, 1, 2]
    assert stream.getvalue() == ""
