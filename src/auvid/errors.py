"""One exception type for every problem a user can fix, and the wrapper that turns it into a
one-line message and a non-zero exit in the stage scripts."""

import argparse
import sys
from collections.abc import Callable


class AuvidError(Exception):
    """A problem with the user's input (params, a log, an envelope); the message says the fix."""


def run_stage(main: Callable[..., object], *args: str) -> int:
    """Call a stage's main; an AuvidError becomes `error: <message>` on stderr and exit code 1."""
    try:
        main(*args)
    except AuvidError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except FileNotFoundError as exc:  # an input an earlier stage should have written
        print(
            f"error: {exc.filename}: not found; run the stages before this one (dvc repro)",
            file=sys.stderr,
        )
        return 1
    except KeyboardInterrupt:
        print("interrupted; the outputs of this stage are unchanged", file=sys.stderr)
        return 130
    return 0


def stage_cli(main: Callable[..., object], doc: str, *names: str) -> None:
    """A stage script's command line: positional paths `names`, passed to `main` in order, and
    `--params FILE` (params.yaml; a vessel's, e.g. vessels/kvlcc2/params.yaml) after them."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    for name in names:
        parser.add_argument(name)
    parser.add_argument("--params", default="params.yaml", help="the params file")
    args = parser.parse_args()
    sys.exit(run_stage(main, *(getattr(args, name) for name in names), args.params))
