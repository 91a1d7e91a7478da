"""Progress on a terminal and Ctrl-C: analyze, render and export show their stages on stderr when
it is a terminal (silent otherwise and with --quiet); SIGINT or SIGTERM at any moment exits 128 + N,
leaves the existing outputs as they were and no temporary file behind.

usage: test_progress_cli.py TOPOVOL SCENES_DIR
"""
import os, pty, select, signal, subprocess, sys, time, unittest

import cli_case
from cli_case import CliCase, run

SCENES = None


def run_on_terminal(args):
    """Runs topovol with stderr on a pseudo-terminal; returns (exit status, what stderr showed)."""
    leader, follower = pty.openpty()
    p = subprocess.Popen([cli_case.TOPOVOL, *map(str, args)], stdout=subprocess.DEVNULL, stderr=follower)
    os.close(follower)
    shown = b""
    while True:
        ready, _, _ = select.select([leader], [], [], 0.1)
        if ready:
            try:
                chunk = os.read(leader, 4096)
            except OSError:  # the terminal closed with the process
                chunk = b""
            if not chunk and p.poll() is not None:
                break
            shown += chunk
        elif p.poll() is not None:
            break
    os.close(leader)
    return p.wait(), shown.decode(errors="replace")


def fastest_run(args):
    """The shorter of two whole runs, in seconds (the host is shared: a run may be slowed)."""
    times = []
    for _ in range(2):
        started = time.monotonic()
        run(*args, check=0)
        times.append(time.monotonic() - started)
    return min(times)


class ProgressTest(CliCase):
    def setUp(self):
        super().setUp()
        self.volume = self.path("g_128x128x128_float32.raw")
        run("generate", "gaussians", "--size", 128, "--type", "float32", "--count", 32, "--noise", 0.002,
            "-o", self.volume, check=0)

    def test_analyze_shows_stages_and_sweep_percentage_on_a_terminal(self):
        # Big enough that the sweeps outlast the line's first 300 ms on a quiet host (at 128^3 the
        # load, sort and sweeps were over before it).
        volume = self.path("g_192x192x192_float32.raw")
        run("generate", "gaussians", "--size", 192, "--type", "float32", "--count", 32, "--noise", 0.002,
            "-o", volume, check=0)
        status, shown = run_on_terminal(["analyze", volume, "--pairs", self.path("p.csv")])
        self.assertEqual(status, 0, shown)
        self.assertIn("topovol analyze: join and split sweeps", shown)
        self.assertRegex(shown, r"sweeps +\d+ %")
        self.assertIn("\r\x1b[K", shown)  # the line is cleared before the summary and at the end
        status, shown = run_on_terminal(["analyze", self.volume, "--quiet"])
        self.assertEqual(status, 0)
        self.assertNotIn("sweeps", shown)

    def test_render_shows_passes_done_of_total(self):
        status, shown = run_on_terminal(["render", "default", "-o", self.path("x.png"), "--width", 640,
                                         "--height", 640, "--passes", 12])
        self.assertEqual(status, 0, shown)
        self.assertRegex(shown, r"topovol render: rendering +\d+/12 passes")

    def test_silent_when_stderr_is_not_a_terminal(self):
        p = run("analyze", self.volume, "--pairs", self.path("p.csv"), check=0)
        self.assertEqual(p.stderr, "")


class InterruptTest(CliCase):
    OLD = b"old contents\n"

    def interrupt_at(self, args, outputs, delay, sig=signal.SIGINT):
        """Starts topovol, sends `sig` after `delay` s; checks the outcome; returns the exit status."""
        for name in outputs:
            with open(name, "wb") as f:
                f.write(self.OLD)
        p = subprocess.Popen([cli_case.TOPOVOL, *map(str, args)], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        p.send_signal(sig)
        _, err = p.communicate(timeout=120)
        kept = [open(name, "rb").read() == self.OLD for name in outputs]
        left = [n for n in os.listdir(self.dir) if ".tmp" in n]
        self.assertEqual(left, [], f"temporary files left after {sig.name} at {delay} s")
        if p.returncode == 0:  # finished before the signal: every output new
            self.assertEqual(kept, [False] * len(outputs), err)
        elif p.returncode == -sig:  # still starting (loading its libraries): killed, nothing written
            self.assertEqual(kept, [True] * len(outputs))
            return 128 + sig
        else:
            self.assertEqual(p.returncode, 128 + sig, err)
            self.assertEqual(kept, [True] * len(outputs), f"{sig.name} at {delay} s changed an output: {err}")
            self.assertIn("interrupted", err)
            self.assertNotIn("internal error", err)
        return p.returncode

    def setUp(self):
        super().setUp()
        self.volume = self.path("g_160x160x160_float32.raw")
        run("generate", "gaussians", "--size", 160, "--type", "float32", "--count", 32, "--noise", 0.002,
            "-o", self.volume, check=0)

    def test_analyze_at_several_moments(self):
        outputs = [self.path(n) for n in ("p.csv", "t.json", "s.raw")]
        args = ["analyze", self.volume, "--pairs", outputs[0], "--tree-json", outputs[1], "--segments", outputs[2]]
        whole = fastest_run(args)
        statuses = [self.interrupt_at(args, outputs, f * whole) for f in (0.15, 0.3, 0.45, 0.6, 0.75, 0.9, 0.98)]
        self.assertGreaterEqual(statuses.count(130), 3, f"too few runs interrupted ({whole:.1f} s a run)")
        self.assertEqual(self.interrupt_at(args, outputs, 0.5 * whole, signal.SIGTERM), 128 + signal.SIGTERM)

    def test_render_during_passes(self):
        out = self.path("x.png")
        args = ["render", "default", "-o", out, "--width", 1024, "--height", 1024, "--passes", 400]
        for delay in (1.0, 2.0, 4.0):
            self.assertEqual(self.interrupt_at(args, [out], delay), 130)

    def test_export(self):
        out = self.path("x.vdb")
        args = ["export", "default", "-o", out]
        whole = fastest_run(args)
        statuses = [self.interrupt_at(args, [out], f * whole) for f in (0.3, 0.6, 0.9)]
        self.assertIn(130, statuses)


if __name__ == "__main__":
    cli_case.TOPOVOL = sys.argv[1]
    SCENES = sys.argv[2]
    del sys.argv[1:]
    unittest.main(verbosity=2)
