"""What the CLI test scripts share: a temporary folder removed at exit, and a failing check."""
import atexit
import shutil
import tempfile


def work_dir(prefix):
    """A fresh temporary folder, removed when the test exits (tests clean up after themselves)."""
    path = tempfile.mkdtemp(prefix=prefix)
    atexit.register(shutil.rmtree, path, True)
    return path


def expect(condition, what):
    if not condition:
        raise AssertionError(what)
