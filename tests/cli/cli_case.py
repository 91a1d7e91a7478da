"""What the command-line tests share: running topovol and a test case with a scratch folder."""
import os, shutil, subprocess, tempfile, unittest

TOPOVOL = None  # set by each test script from its arguments


def run(*args, check=None):
    p = subprocess.run([TOPOVOL, *map(str, args)], capture_output=True, text=True)
    if check is not None and p.returncode != check:
        raise AssertionError(f"topovol {' '.join(map(str, args))}: exit {p.returncode}, wanted {check}\n{p.stderr}")
    return p


class CliCase(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="topovol_cli_")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def path(self, name):
        return os.path.join(self.dir, name)

    def assert_bad_input(self, *args, says=()):
        """Exit status 2, each of `says` in the message, and no internal error."""
        p = run(*args)
        self.assertEqual(p.returncode, 2, p.stderr)
        for text in says:
            self.assertIn(text, p.stderr)
        self.assertNotIn("internal error", p.stderr)
        return p
