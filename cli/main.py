"""The ``subtraj`` command: the only place that decides exit codes.

Exit status: 0 done; 2 bad input or bad usage (``FILE:LINE:COL: message`` on stderr, no
traceback), an OS problem the user can fix (a missing folder, permission denied, a full disk,
a read-only file system, a closed stdin or stdout: one line naming the path), or not enough
memory; 1 an internal error (``SUBTRAJ_DEBUG=1`` shows its traceback); 128 + N when stopped by
signal N (130 SIGINT, 143 SIGTERM, 129 SIGHUP, 131 SIGQUIT: :mod:`subtraj.cli.signals`).  A
reader of stdout that goes away (``| head``) is not an error: exit 0.  :func:`failure` turns
an exception into its exit status and message, for one run here and for each input of a
batch (:mod:`subtraj.cli.batch`).

The exit status tells the truth whatever becomes of stderr: messages are written as far as
stderr takes them (a closed, full or gone stderr drops them, :mod:`subtraj.cli.streams`), and
a run whose output was written exits 0.  A standard stream closed at the start is held by
``/dev/null``, so that no file the run opens takes its number (a message would land in it).
No traceback reaches the user, from click's own output (``--help`` on a full stdout) either.
"""

from __future__ import annotations

import errno
import gc
import importlib
import os
import signal
import sys
import traceback
from typing import Any

import click

from subtraj.cli.signals import STOP_SIGNALS, handle_stop_signals, signal_number
from subtraj.cli.streams import guard_standard_streams, silence_stdout
from subtraj.core.errors import BatchError, SubtrajError

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
#: Exit status 128 + N: stopped by signal N.
EXIT_SIGNAL_BASE = 128

#: What an OS error means for the user, by errno; the message is ``subtraj: PATH: reason``.
OS_REASONS = {
    errno.ENOENT: "no such file or directory",
    errno.EACCES: "permission denied",
    errno.EPERM: "operation not permitted",
    errno.ENOSPC: "no space left on the device (the disk is full)",
    errno.EDQUOT: "disk quota exceeded",
    errno.EFBIG: "the file is too large (for its file system, or the file size limit)",
    errno.EROFS: "the file system is read-only",
    errno.EBADF: "the stream is closed",
    errno.EISDIR: "is a directory, not a file",
    errno.ENOTDIR: "a part of the path is not a folder",
    errno.ENAMETOOLONG: "the name is too long",
    errno.ELOOP: "too many levels of symbolic links",
    errno.EMFILE: "too many open files",
    errno.ENFILE: "too many open files in the system",
    errno.ENXIO: "no such device (or a socket, which cannot be written to)",
    errno.ENODEV: "no such device",
    errno.EIO: "input/output error",
    errno.EBUSY: "the device or file is busy",
    errno.ETXTBSY: "the file is busy",
}
#: The last line of defence against a run too big for the memory (the pipeline refuses
#: oversized runs before they start).
OUT_OF_MEMORY = (
    "out of memory: this input needs more memory than is available; fewer servo steps need "
    "less (a longer --period or a higher --feed), or split the program"
)

#: Subcommand -> (module, attribute): imported only when that subcommand runs (or for --help),
#: so that ``subtraj convert`` never pays for the imports of ``subtraj bench``.
LAZY_COMMANDS = {
    "convert": ("subtraj.cli.convert", "convert"),
    "metrics": ("subtraj.cli.metrics_cmd", "metrics"),
    "bench": ("subtraj.cli.bench", "bench"),
}


class SubtrajGroup(click.Group):
    """A click group that maps every outcome of a subcommand to subtraj's exit codes.

    Its subcommands (:data:`LAZY_COMMANDS`) are imported on first use."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*super().list_commands(ctx), *LAZY_COMMANDS})

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name in LAZY_COMMANDS and cmd_name not in self.commands:
            module, attribute = LAZY_COMMANDS[cmd_name]
            command = getattr(importlib.import_module(module), attribute)
            self.add_command(command, cmd_name)
            # what the imports made lives as long as the process: out of the cyclic
            # collector's generations, it is not traversed again by every full collection
            # that a program's many small objects start (5-8 % of a CAM program's time)
            gc.freeze()
        return super().get_command(ctx, cmd_name)

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.ClickException, click.exceptions.Abort):
            raise
        except BrokenPipeError:
            # the reader of our stdout went away (e.g. `| head`): not an error of ours
            silence_stdout()
            ctx.exit(EXIT_OK)
        except KeyboardInterrupt as stop:
            if os.environ.get("SUBTRAJ_DEBUG"):
                traceback.print_exc()  # where it stopped
            signum = signal_number(stop)
            click.echo("subtraj: interrupted" if signum == signal.SIGINT
                       else f"subtraj: stopped by {signal.Signals(signum).name}", err=True)
            ctx.exit(EXIT_SIGNAL_BASE + signum)
        except Exception as err:
            status, message = failure(err)
            if status == EXIT_INTERNAL and os.environ.get("SUBTRAJ_DEBUG"):
                traceback.print_exc()
            if isinstance(err, OSError) and err.filename == "stdout":
                silence_stdout()  # what it could not take is not tried again at exit
            click.echo(message, err=True)
            ctx.exit(status)


def failure(err: Exception, name: str | None = None) -> tuple[int, str]:
    """The exit status and the one-line message for ``err``; ``name`` is the input it
    happened to (a batch names each one), for messages that do not name a file."""
    prefix = f"subtraj: {name}: " if name is not None else "subtraj: "
    if isinstance(err, SubtrajError):
        # located errors read like a compiler's (FILE:LINE:COL: message), others are named
        located = err.file is not None or err.line is not None
        status = EXIT_INTERNAL if isinstance(err, BatchError) and err.internal else EXIT_BAD_INPUT
        return status, str(err) if located else prefix + str(err)
    if isinstance(err, MemoryError):
        return EXIT_BAD_INPUT, prefix + OUT_OF_MEMORY
    if isinstance(err, OSError) and err.errno is not None:
        return EXIT_BAD_INPUT, _os_message(err, prefix)
    # an internal error: say so; the traceback is for debugging
    return EXIT_INTERNAL, f"{prefix}internal error: {type(err).__name__}: {err}"


def _os_message(err: OSError, prefix: str) -> str:
    assert err.errno is not None
    reason = OS_REASONS.get(err.errno) or (err.strerror or os.strerror(err.errno)).lower()
    path = err.filename
    if path is None:
        return prefix + reason
    path = os.fsdecode(path) if isinstance(path, (bytes, str)) else str(path)  # or an fd
    folder = os.path.dirname(os.path.abspath(path)) if path not in ("stdin", "stdout") else ""
    if err.errno == errno.ENOENT and folder and not os.path.isdir(folder):
        reason = f"the folder {os.path.dirname(path) or folder} does not exist"
    return f"subtraj: {path}: {reason}"


def _show_version(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
    if not value or ctx.resilient_parsing:
        return
    from subtraj.cli.version import version_text

    if sys.stdout is None:  # closed: the version would go nowhere
        raise OSError(errno.EBADF, os.strerror(errno.EBADF), "stdout")
    click.echo(version_text())
    ctx.exit()


@click.group(cls=SubtrajGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--version", is_flag=True, expose_value=False, is_eager=True,
              callback=_show_version,
              help="Show the version, the form the compiled kernels run in, and exit.")
def cli() -> None:
    """Fixed-chord servo streams from toolpaths, by subdivision curves."""



#: BLAS thread pools, one thread each unless the user says otherwise: subtraj's arrays are a
#: window's, too small for threads to pay, and idle pool threads spin on the CPUs that the
#: window workers use (set before numpy is first imported: the commands import it on use).
BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def main() -> None:
    """Console-script entry point."""
    for name in BLAS_THREADS:
        os.environ.setdefault(name, "1")
    guard_standard_streams()
    handle_stop_signals()
    try:
        cli(prog_name="subtraj")
    except SystemExit as done:
        status = done.code if isinstance(done.code, int) else (EXIT_OK if done.code is None
                                                                else EXIT_BAD_INPUT)
    except OSError as err:  # click's own output (--help, --version, a usage error)
        status = _stream_failure(err)
    else:  # pragma: no cover - click exits
        status = EXIT_OK
    status = _flushed(status)
    # the run is over and its status decided: a stop signal now would only interrupt the
    # interpreter's exit (a traceback, a wrong status), so it waits until the process is gone
    signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    sys.exit(status)


def _stream_failure(err: OSError) -> int:
    """Exit status of an OS error outside a command (click writing help to a full stdout)."""
    if isinstance(err, BrokenPipeError):
        silence_stdout()
        return EXIT_OK
    named = OSError(err.errno, err.strerror, err.filename or "stdout")
    status, message = failure(named)
    silence_stdout()
    click.echo(message, err=True)
    return status


def _flushed(status: int) -> int:
    """``status``, once what waits in stdout's buffer is written (it is part of the output: a
    failure here fails the run, and is not left to the interpreter's exit, which would print
    a traceback and exit 120)."""
    stream = sys.stdout
    if stream is None:
        return status
    try:
        stream.flush()
    except BrokenPipeError:
        silence_stdout()
    except (OSError, ValueError) as err:
        if isinstance(err, OSError) and status == EXIT_OK:
            status = _stream_failure(err)
        silence_stdout()
    return status


if __name__ == "__main__":
    main()
