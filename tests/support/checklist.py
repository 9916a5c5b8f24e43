"""Named checks for the test scripts that walk a page or a cluster step by step: each prints
"ok   WHAT" or "FAIL WHAT" and the failures are kept, so that one run reports every check.

    from checklist import check, failures
    check(condition, "what it shows")
    ...
    sys.exit(1 if failures else 0)
"""
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)
