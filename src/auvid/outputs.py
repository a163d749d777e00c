"""Writing stage outputs so that a failed run leaves the previous outputs intact."""

import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path


@contextmanager
def staged_dir(final: str | Path) -> Iterator[Path]:
    """Yield an empty folder beside `final`; on success it replaces `final`, on error it is removed
    and `final` is left as it was."""
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.", dir=final.parent))
    tmp.chmod(0o755)  # mkdtemp makes it private
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = final.with_name(f".{final.name}.old")
    shutil.rmtree(old, ignore_errors=True)
    if final.exists():
        final.rename(old)
    tmp.rename(final)
    shutil.rmtree(old, ignore_errors=True)


@contextmanager
def staged_file(final: str | Path) -> Iterator[Path]:
    """Yield a temporary path with `final`'s name, beside it; what is written there replaces
    `final` on success and is discarded on error."""
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    folder = Path(tempfile.mkdtemp(prefix=f".{final.name}.", dir=final.parent))
    try:
        yield folder / final.name
        os.replace(folder / final.name, final)
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@contextmanager
def staged_files(*finals: str | Path) -> Iterator[list[Path]]:
    """`staged_file` for several outputs: all of them replace the old ones, or none do."""
    with ExitStack() as stack:
        yield [stack.enter_context(staged_file(final)) for final in finals]


def write_json(path: str | Path, data: dict) -> None:
    """Atomically write `data` as pretty JSON."""
    with staged_file(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2) + "\n")
