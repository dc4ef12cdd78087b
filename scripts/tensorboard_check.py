#!/usr/bin/env python3
# Reads a run folder's TensorBoard events files with Python's protobuf (Debian python3-protobuf), an
# independent reader (the message classes are built here from TensorFlow's field numbers), and
# compares every train/<column> scalar with metrics.csv. Usage: /usr/bin/python3 scripts/tensorboard_check.py RUN_DIR
import csv, glob, os, struct, sys
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
F = descriptor_pb2.FieldDescriptorProto
fdp = descriptor_pb2.FileDescriptorProto(name="tb_check.proto", package="tensorflow", syntax="proto3")
def msg(name, fields, oneofs=()):
    m = fdp.message_type.add(name=name)
    for o in oneofs:
        m.oneof_decl.add(name=o)
    for (fname, number, ftype, label, type_name, oneof) in fields:
        f = m.field.add(name=fname, number=number, type=ftype, label=label)
        if type_name: f.type_name = type_name
        if oneof is not None: f.oneof_index = oneof
    return m
OPT, REP = F.LABEL_OPTIONAL, F.LABEL_REPEATED
msg("SummaryValue", [("tag", 1, F.TYPE_STRING, OPT, None, None), ("simple_value", 2, F.TYPE_FLOAT, OPT, None, 0)], ["value"])
msg("Summary", [("value", 1, F.TYPE_MESSAGE, REP, ".tensorflow.SummaryValue", None)])
msg("SessionLog", [("status", 1, F.TYPE_INT32, OPT, None, None)])
msg("Event", [("wall_time", 1, F.TYPE_DOUBLE, OPT, None, None), ("step", 2, F.TYPE_INT64, OPT, None, None),
              ("file_version", 3, F.TYPE_STRING, OPT, None, 0), ("summary", 5, F.TYPE_MESSAGE, OPT, ".tensorflow.Summary", 0),
              ("session_log", 7, F.TYPE_MESSAGE, OPT, ".tensorflow.SessionLog", 0)], ["what"])
pool = descriptor_pool.DescriptorPool()
pool.Add(fdp)
desc = pool.FindMessageTypeByName("tensorflow.Event")
Event = message_factory.GetMessageClass(desc) if hasattr(message_factory, "GetMessageClass") \
    else message_factory.MessageFactory(pool).GetPrototype(desc)

def read_into(out, path):
    data = open(path, "rb").read()
    pos = 0
    while pos < len(data):
        (n,) = struct.unpack_from("<Q", data, pos)
        e = Event()
        e.ParseFromString(data[pos + 12:pos + 12 + n])
        pos += 12 + n + 4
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
