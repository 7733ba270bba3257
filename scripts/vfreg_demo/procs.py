"""Running the demo's programs: named steps, logs, background processes that never outlive it."""

import os
import signal
import subprocess
import sys
import time


class StepFailed(Exception):
    """A step of the demo went wrong; the message says what, and where its log is."""

    def __init__(self, step, reason):
        super().__init__(f"step '{step}' failed: {reason}")
        self.step = step


class Runner:
    """Runs commands with their output in per-command log files, tracks every child it starts (each
    in its own process group) and kills whatever is left at the end, even after a failure."""

    def __init__(self, log_dir, quiet=False):
        self.log_dir = log_dir
        self.quiet = quiet
        self.children = []
        self.step = "set-up"
        self.t0 = time.monotonic()
        self.timings = []
        os.makedirs(log_dir, exist_ok=True)

    def say(self, text):
        if not self.quiet:
            print(f"[{time.monotonic() - self.t0:6.1f} s] {text}", flush=True)

    def begin(self, step):
        self.step = step
        self._step_t0 = time.monotonic()
        self.say(step)

    def end(self):
        self.timings.append({"step": self.step, "seconds": round(time.monotonic() - self._step_t0, 3)})

    def start(self, name, argv):
        """Starts argv in the background (its own session); its output goes to LOG_DIR/name.log."""
        log = open(os.path.join(self.log_dir, name + ".log"), "w")
        try:
            p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                 start_new_session=True)
        except OSError as e:
            log.close()
            raise StepFailed(self.step, f"cannot start {argv[0]}: {e}")
        p.vfreg_name, p.vfreg_log = name, log
        self.children.append(p)
        return p

    def finish(self, p, ok_codes=(0,)):
        """Waits for a background process; raises StepFailed naming it unless it exits in ok_codes."""
        rc = p.wait()
        p.vfreg_log.close()
        if rc not in ok_codes:
            raise StepFailed(self.step, f"{p.vfreg_name} exited {rc}: {self.tail(p.vfreg_name)}")
        return rc

    def wait(self, processes, progress_every_s=0.0, hook=None):
        """Waits until every one of `processes` has ended, printing which still run every
        progress_every_s seconds and calling hook() (other work to tend) meanwhile."""
        t0 = time.monotonic()
        next_note = progress_every_s
        while any(p.poll() is None for p in processes):
            time.sleep(0.05)
            if hook:
                hook()
            if progress_every_s > 0 and time.monotonic() - t0 >= next_note:
                states = [f"{p.vfreg_name} {'running' if p.poll() is None else 'done'}"
                          for p in processes]
                self.say(f"  {time.monotonic() - t0:.0f} s: " + ", ".join(states))
                next_note += progress_every_s

    def run(self, name, argv, ok_codes=(0,), hook=None):
        """Runs argv to the end (calling hook() while it waits)."""
        p = self.start(name, argv)
        self.wait([p], hook=hook)
        return self.finish(p, ok_codes)

    def tail(self, name, lines=4):
        try:
            with open(os.path.join(self.log_dir, name + ".log")) as f:
                text = f.read().strip().splitlines()
        except OSError:
            return "(no log)"
        shown = " | ".join(text[-lines:]) if text else "(no output)"
        return f"{shown} (log: {os.path.join(self.log_dir, name + '.log')})"

    def stop_all(self):
        """SIGTERM to every child's process group still running, SIGKILL after 3 s."""
        alive = [p for p in self.children if p.poll() is None]
        for p in alive:
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + 3.0
        for p in alive:
            try:
                p.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait()
        for p in self.children:
            if not p.vfreg_log.closed:
                p.vfreg_log.close()


def exit_on_signals():
    """SIGTERM / SIGINT become SystemExit so that the finally blocks stop the children."""
    def handler(signum, _frame):
        raise SystemExit(128 + signum)
    signal.signal(signal.SIGTERM, handler)
    signal.signal(signal.SIGINT, handler)


def die(message):
    print(f"demo: {message}", file=sys.stderr, flush=True)
    sys.exit(1)
