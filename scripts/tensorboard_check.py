#!/usr/bin/env python3
# Reads a run folder's TensorBoard events files with Python's protobuf (Debian python3-protobuf), an
# independent reader (scripts/tfevents_dump.py, which the tests use too), and
# compares every train/<column> scalar with metrics.csv. Usage: /usr/bin/python3 scripts/tensorboard_check.py RUN_DIR
import csv, glob, os, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tfevents_dump import events  # noqa: E402  (the tests' decoder)


def read_into(out, path):
    for e in events(path):
        if e.WhichOneof("what") == "session_log":  # a restart drops the points at and after its step
            for tag in out:
                out[tag] = [p for p in out[tag] if p[0] < e.step]
        if e.WhichOneof("what") == "summary":
            for v in e.summary.value:
                out.setdefault(v.tag, []).append((e.step, v.simple_value))

run = sys.argv[1]
seen = {}  # what TensorBoard shows: the files in order, each restart dropping the later points before it
for f in sorted(glob.glob(os.path.join(run, "events.out.tfevents.*"))):
    read_into(seen, f)
rows = list(csv.DictReader(open(os.path.join(run, "metrics.csv"))))
print(len(rows), "metrics.csv rows, steps", rows[0]["step"], "...", rows[-1]["step"])
ok_all = True
for col in [c for c in rows[0] if c not in ("step", "elapsed_s")]:
    want = [(int(r["step"]), float(r[col])) for r in rows if r[col] != ""]
    got = seen.get("train/" + col, [])
    # metrics.csv prints 6 to 9 significant digits; the events hold float32.
    ok = len(want) == len(got) and all(a[0] == b[0] and abs(a[1] - b[1]) <= 5e-6 * abs(a[1]) + 1e-12
                                       for a, b in zip(want, got))
    ok_all &= ok
    print("train/" + col, len(got), "points:", "equal to metrics.csv" if ok else "DIFFER")
sys.exit(0 if ok_all else 1)
