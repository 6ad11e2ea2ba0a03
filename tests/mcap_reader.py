#!/usr/bin/env python3
"""Independent reader of an xcheck run log, with the PyPI `mcap` and `mcap-protobuf-support` packages (not the
Rust crates that wrote it), and the official Foxglove protobuf definitions (`foxglove-schemas-protobuf`).

    python3 tests/mcap_reader.py RUN.mcap [--expected EXPECTED.json] [--summary SUMMARY.json]

Reads the whole file twice: once streaming (`NonSeekingReader`, CRCs validated) to count and decode every
message with the schema the file carries for it, once through its summary section (`make_reader`) for
statistics, metadata and attachments. Every `foxglove.*` schema in the file must describe the same messages as
the official definition (field names, numbers, types, labels, nested types and enums), and every message on it
must parse with the official class and serialize back to the very same bytes (nothing unknown, nothing lost).
With --expected, checks the counts per topic (exactly these topics), schema names, metadata values, the
attachment and, with `lines` (the names of the lines the log carries values of: those near the body), that every
per-line array (`g_n` of each state and difference, the obstacles and forces of each contact message) and the
channels' `g_n` metadata hold exactly those lines; with --summary (the run's summary.json), checks each side's impact messages against the summary's
impact records.

Exit status: 0 all checks pass, 1 a check failed, 2 the file could not be read (cut short, bad CRC, ...).
"""

import argparse
import hashlib
import importlib
import json
import sys
import zlib
from collections import Counter, defaultdict

from google.protobuf import json_format
from google.protobuf.descriptor import FieldDescriptor
from mcap.reader import NonSeekingReader, make_reader
from mcap_protobuf.decoder import DecoderFactory


class Failed(Exception):
    pass


def read_stream(path):
    """Every message in file order, CRCs validated and decoded with the file's own schema:
    (topic, schema, log_time, publish_time, raw bytes, decoded, message encoding)."""
    out = []
    with open(path, "rb") as f:
        reader = NonSeekingReader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            out.append((channel.topic, schema, message.log_time, message.publish_time, bytes(message.data), decoded,
                        channel.message_encoding))
    return out


def read_summary(path):
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        if summary is None or summary.statistics is None:
            raise Failed("no summary section with statistics")
        metadata = [(m.name, dict(m.metadata)) for m in reader.iter_metadata()]
        attachments = [(a.name, a.media_type, bytes(a.data), a.log_time) for a in reader.iter_attachments()]
        topics = {c.id: c.topic for c in summary.channels.values()}
        channel_meta = {c.topic: dict(c.metadata) for c in summary.channels.values()}
        return summary.statistics, topics, metadata, attachments, channel_meta


def check(cond, what):
    if not cond:
        raise Failed(what)


def official_class(schema_name):
    """The official message class of a `foxglove.X` schema name, or None if there is none."""
    short = schema_name.split(".", 1)[1]
    try:
        module = importlib.import_module(f"foxglove_schemas_protobuf.{short}_pb2")
    except ImportError:
        return None
    return getattr(module, short, None)


def compare_descriptors(ours, theirs, at, problems, seen):
    """Field-by-field comparison of two message descriptors, nested message types included."""
    if theirs.full_name in seen:
        return
    seen.add(theirs.full_name)
    if ours.full_name != theirs.full_name:
        problems.append(f"{at}: message {ours.full_name} in the file, {theirs.full_name} officially")
    a = {f.name: f for f in ours.fields}
    b = {f.name: f for f in theirs.fields}
    if sorted(a) != sorted(b):
        problems.append(f"{at}: fields {sorted(a)} in the file, {sorted(b)} officially")
    for name in sorted(set(a) & set(b)):
        x, y = a[name], b[name]
        where = f"{at}.{name}"
        for what in ("number", "type", "is_repeated", "has_presence"):
            if getattr(x, what) != getattr(y, what):
                problems.append(f"{where}: {what} {getattr(x, what)} in the file, {getattr(y, what)} officially")
        if y.type == FieldDescriptor.TYPE_MESSAGE and x.message_type is not None:
            compare_descriptors(x.message_type, y.message_type, where, problems, seen)
        if y.type == FieldDescriptor.TYPE_ENUM and x.enum_type is not None:
            values = lambda e: sorted((v.name, v.number) for v in e.values)
            if x.enum_type.full_name != y.enum_type.full_name or values(x.enum_type) != values(y.enum_type):
                problems.append(f"{where}: enum {x.enum_type.full_name} differs from the official one")


def check_official(messages):
    """Problems of the `foxglove.*` messages against the official definitions (empty: none)."""
    problems = []
    checked = {}
    for topic, schema, _, _, data, decoded, _ in messages:
        if not schema.name.startswith("foxglove."):
            continue
        if schema.name not in checked:
            cls = official_class(schema.name)
            if cls is None:
                problems.append(f"{schema.name}: no such message in foxglove-schemas-protobuf")
            else:
                compare_descriptors(decoded.DESCRIPTOR, cls.DESCRIPTOR, schema.name, problems, set())
            checked[schema.name] = [cls, 0]
        cls = checked[schema.name][0]
        if cls is None:
            continue
        official = cls.FromString(data)
        official.DiscardUnknownFields()  # recursively: a field the official type lacks changes the bytes
        if official.SerializeToString(deterministic=True) != data:
            problems.append(f"{topic} ({schema.name}): the official class does not give back the same bytes "
                            f"(unknown or malformed fields)")
        checked[schema.name][1] += 1
    for name, (_, n) in sorted(checked.items()):
        print(f"  {name}: {n} messages match the official definition")
    return problems


def as_dict(decoded):
    """A decoded message as a dict keyed by field name, every field without presence written."""
    return json_format.MessageToDict(decoded, preserving_proto_field_name=True,
                                     always_print_fields_with_no_presence=True)


def log_time_of(decoded):
    """The message's own `timestamp` field in ns, if it has one."""
    fields = decoded.DESCRIPTOR.fields_by_name
    if "timestamp" not in fields:
        return None
    ts = decoded.timestamp
    if fields["timestamp"].message_type.full_name == "google.protobuf.Timestamp":
        return ts.seconds * 1_000_000_000 + ts.nanos
    return ts.sec * 1_000_000_000 + ts.nsec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--expected")
    ap.add_argument("--summary")
    args = ap.parse_args()

    try:
        messages = read_stream(args.file)
        stats, channel_topics, metadata, attachments, channel_meta = read_summary(args.file)
    except Exception as e:  # anything the reader raises means the file is not a whole, valid MCAP
        print(f"error: {args.file}: unreadable: {type(e).__name__}: {e}", file=sys.stderr)
        return 2

    counts = Counter(m[0] for m in messages)
    print(f"{args.file}: {len(messages)} messages on {len(counts)} topics, "
          f"{len(metadata)} metadata, {len(attachments)} attachments")
    for topic in sorted(counts):
        print(f"  {topic:<28} {counts[topic]:>7}")

    try:
        # The streamed read agrees with the summary's statistics.
        check(stats.message_count == len(messages),
              f"statistics say {stats.message_count} messages, {len(messages)} read")
        per_channel = {channel_topics[cid]: n for cid, n in stats.channel_message_counts.items() if n}
        check(per_channel == dict(counts), f"statistics per channel {per_channel} != counted {dict(counts)}")
        times = [m[2] for m in messages]
        check(times == sorted(times), "messages are not in log-time order")
        check(stats.message_start_time == times[0] and stats.message_end_time == times[-1],
              "statistics time range differs from the messages'")
        for topic, schema, log_time, publish_time, _, decoded, enc in messages:
            check(enc == "protobuf" and schema.encoding == "protobuf", f"{topic}: encoding {enc}/{schema.encoding}")
            check(schema.name.split(".")[0] in ("foxglove", "xcheck"), f"{topic}: schema {schema.name}")
            check(publish_time == log_time, f"{topic}: publish_time != log_time")
            own = log_time_of(decoded)
            check(own is None or own == log_time, f"{topic}: timestamp {own} != log time {log_time}")
        problems = check_official(messages)
        check(not problems, "not the official Foxglove messages:\n  " + "\n  ".join(problems))
        for name, media_type, data, _ in attachments:
            print(f"  attachment {name} ({media_type}, {len(data)} bytes, crc32 {zlib.crc32(data):08x})")

        if args.expected:
            with open(args.expected) as f:
                exp = json.load(f)
            want = exp["topics"]
            missing = {t: n for t, n in want.items() if counts.get(t, 0) != n}
            extra = sorted(set(counts) - set(want))
            check(not missing and not extra,
                  "counts differ: " + ", ".join(f"{t}: want {n}, got {counts.get(t, 0)}" for t, n in missing.items())
                  + (f"; unexpected topics {extra}" if extra else ""))
            schemas = {m[0]: m[1].name for m in messages}
            for topic, name in exp.get("schemas", {}).items():
                check(schemas.get(topic) == name, f"{topic}: schema {schemas.get(topic)}, want {name}")
            if "time_range" in exp:
                lo, hi = exp["time_range"]
                check(times[0] == lo and times[-1] == hi, f"time range {times[0]}..{times[-1]}, want {lo}..{hi}")
            m = exp.get("metadata")
            if m:
                found = [md for name, md in metadata if name == m["name"]]
                check(len(found) == 1, f"metadata '{m['name']}': {len(found)} records")
                for k, v in m["values"].items():
                    check(found[0].get(k) == v, f"metadata {k} = {found[0].get(k)!r}, want {v!r}")
            lines = exp.get("lines")
            if lines is not None:
                per_line = Counter()
                for topic, _, _, _, _, decoded, _ in messages:
                    kind = topic.rsplit("/", 1)[1]
                    if kind in ("state", "diff"):
                        check(len(decoded.g_n) == len(lines), f"{topic}: {len(decoded.g_n)} gaps, want {len(lines)}")
                    elif kind == "contact":
                        check(list(decoded.obstacles) == lines, f"{topic}: obstacles {list(decoded.obstacles)}")
                        for field in ("normal_force", "tangential_force", "slip_velocity", "friction_work"):
                            check(len(getattr(decoded, field)) == len(lines), f"{topic}.{field}: not one per line")
                    else:
                        continue
                    per_line[kind] += 1
                for topic, meta in channel_meta.items():
                    if "g_n" in meta:
                        check(meta["g_n"] == ", ".join(lines), f"{topic}: g_n metadata {meta['g_n']!r}, want {lines}")
                print(f"  per-line values of {len(lines)} lines {lines}: {dict(per_line)} messages checked")
            a = exp.get("attachment")
            if a:
                found = [x for x in attachments if x[0] == a["name"]]
                check(len(found) == 1, f"attachment '{a['name']}': {len(found)} found")
                check(found[0][1] == a["media_type"], f"attachment media type {found[0][1]}")
                digest = hashlib.sha256(found[0][2]).hexdigest()
                check(digest == a["sha256"], f"attachment sha256 {digest}, want {a['sha256']}")

        if args.summary:
            with open(args.summary) as f:
                summary = json.load(f)
            impacts = defaultdict(list)
            for topic, _, _, _, _, decoded, _ in messages:
                if topic.endswith("/impacts"):
                    msg = as_dict(decoded)
                    impacts[msg["side"]].append(msg)
            sides = {"analytic": summary["analytic"]["impacts"]}
            for entry in summary.get("engines", []):
                sides[entry["engine"]] = entry["run"]["impacts"]
            for side, records in sides.items():
                got = impacts.get(side, [])
                check(len(got) == len(records), f"{side}: {len(got)} impact messages, summary has {len(records)}")
                for i, (msg, rec) in enumerate(zip(got, records)):
                    check(msg["index"] == i, f"{side} impact {i}: index {msg['index']}")
                    for key, value in rec.items():
                        if key == "notes":
                            # Data in the summary, words in the log: one line per note.
                            check(len(msg.get(key, [])) == len(value), f"{side} impact {i}: {len(msg.get(key, []))} "
                                                                        f"notes, summary has {len(value)}")
                        elif value is None:
                            # An absent optional field; a list has no absent state in protobuf: empty.
                            check(msg.get(key, []) == [], f"{side} impact {i}: {key} should be absent")
                        else:
                            check(msg.get(key) == value, f"{side} impact {i}: {key} = {msg.get(key)!r}, "
                                                         f"summary {value!r}")
                print(f"  {side}: {len(got)} impact messages match the summary")
    except Failed as e:
        print(f"FAILED: {args.file}: {e}", file=sys.stderr)
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
