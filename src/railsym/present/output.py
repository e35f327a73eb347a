"""Writing results: only under the output folder the user names, each file atomically
(written to a temporary name, then renamed), so an interrupted run leaves no partial file
that looks complete."""

from __future__ import annotations

import io
import os
import tempfile
from pathlib import Path

from ..errors import InputError, RailsymError
from ..files import write_atomically

DEFAULT = "railsym-out"


def check_folder(text) -> str:
    """A folder to write into, checked before anything runs: it may not exist yet, but it
    must be creatable where it would be (InputError otherwise)."""
    if not str(text).strip():
        raise InputError("the output folder is empty: give a folder for the files written")
    path = Path(text)
    try:
        if path.exists() and not path.is_dir():
            raise InputError(f"{text} is a file, not a folder")
        probe = path
        while not probe.exists():
            probe = probe.parent
    except OSError:  # a name too long for a path
        raise InputError(f"cannot write to output folder {text}: not a path here") from None
    if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(f"cannot write to output folder {text} ({probe} is not writable)")
    return str(text)


def check_page(text) -> str:
    """An HTML page to write: named .html, not a folder, in a folder check_folder takes."""
    if not str(text).strip():
        raise InputError("the page is empty: give the page to write, e.g. modes.html")
    path = Path(text)
    if path.is_dir():
        raise InputError(f"{text} is a folder: give the page in it, e.g. {text}/modes.html")
    if path.suffix.lower() not in (".html", ".htm"):
        raise InputError(f"page {text!r}: the page is an HTML file, name it e.g. modes.html")
    check_folder(str(path.parent))
    return str(text)


class OutputFolder:
    """The folder a command writes into, named by the user. It is created at the first
    write, not before: a run that fails on its inputs or in its analysis leaves nothing,
    and `discard_if_empty` removes a folder this run created but never filled."""

    def __init__(self, path=DEFAULT):
        self.path = Path(path)
        self.created = False
        if self.path.exists() and not self.path.is_dir():
            raise RailsymError(f"cannot write to output folder {self.path}: it is a file")

    def _ready(self):
        if self.path.is_dir():
            return
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            self.created = True
            probe = tempfile.NamedTemporaryFile(dir=self.path, prefix=".railsym-probe-")
            probe.close()
        except OSError as exc:
            raise RailsymError(
                f"cannot write to output folder {self.path}: {exc.strerror or exc}"
            ) from None

    def discard_if_empty(self):
        if self.created and self.path.is_dir() and not any(self.path.iterdir()):
            self.path.rmdir()
            self.created = False

    def write_bytes(self, name, data: bytes) -> Path:
        self._ready()
        target = self.path / name
        target.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(target, data)
        return target

    def write_text(self, name, text: str) -> Path:
        return self.write_bytes(name, text.encode("utf-8"))

    def save_figure(self, name, figure) -> Path:
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=130, bbox_inches="tight")
        import matplotlib.pyplot as plt

        plt.close(figure)
        return self.write_bytes(name, buffer.getvalue())
