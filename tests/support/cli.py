"""Running the command line in-process, for the CLI tests: exit code, output and one-line errors."""

from __future__ import annotations

from shapeinterp.app import cli

__all__ = ["run", "one_error"]


def run(capsys, *argv):
    """main(argv) -> (exit code, stdout, stderr lines)."""
    code = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err.splitlines()


def one_error(err, *fragments):
    """Assert stderr is one ``shapeinterp: error:`` line holding every fragment."""
    assert len(err) == 1, err
    assert err[0].startswith("shapeinterp: error: ") and "Traceback" not in err[0]
    for fragment in fragments:
        assert fragment in err[0], err[0]
