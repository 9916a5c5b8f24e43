"""Named checks for the test scripts that walk a page or a cluster step by step: each prints
"ok   WHAT" or "FAIL WHAT" and the failures are kept, so that one run reports every check.

    from checklist import check, failures, stop_after
    stop_after(240)  # the script ends itself (SIGTERM) if it runs longer: bounded in time
    check(condition, "what it shows")
    ...
    sys.exit(1 if failures else 0)
"""
import os
import signal
import threading

failures = []


def stop_after(seconds):
    """Ends this script with SIGTERM after seconds, whatever it waits on (a hung browser or
    server), so that the test stays bounded in time and its cleanup handlers still run."""
    watchdog = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGTERM))
    watchdog.daemon = True
    watchdog.start()


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)
