#!/usr/bin/env python3
# Decodes TensorBoard events files with Python's protobuf (Debian python3-protobuf), independently
# of the C++ writer: the record framing by struct, each Event by a message class built here from a
# FileDescriptorProto written from TensorFlow's field numbers. Used by the tests
# (tests/core/test_tensorboard.cpp) and by scripts/tensorboard_check.py.
# Usage: /usr/bin/python3 scripts/tfevents_dump.py FILE   prints "file_version V",
# "scalar STEP WALL TAG VALUE" (spaces in TAG as %20) and "session STEP STATUS" lines.
import struct, sys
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


def events(path):
    """The Event messages of one file, in order."""
    data = open(path, "rb").read()
    pos = 0
    while pos < len(data):
        (n,) = struct.unpack_from("<Q", data, pos)
        e = Event()
        e.ParseFromString(data[pos + 12:pos + 12 + n])
        pos += 12 + n + 4
        yield e


if __name__ == "__main__":
    for e in events(sys.argv[1]):
        what = e.WhichOneof("what")
        if what == "file_version":
            print("file_version", e.file_version)
        elif what == "summary":
            for v in e.summary.value:
                print("scalar", e.step, repr(e.wall_time), v.tag.replace(" ", "%20"), "%.9g" % v.simple_value)
        elif what == "session_log":
            print("session", e.step, e.session_log.status)
