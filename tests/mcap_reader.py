#!/usr/bin/env python3
"""Independent reader of an xcheck run log, with the PyPI `mcap` package (not the Rust crate that wrote it).

    python3 tests/mcap_reader.py RUN.mcap [--expected EXPECTED.json] [--summary SUMMARY.json]

Reads the whole file twice: once streaming (`NonSeekingReader`, CRCs validated) to count and decode every
message, once through its summary section (`make_reader`) for statistics, metadata and attachments. With
--expected, checks the counts per topic (exactly these topics), schema names, metadata values and the
attachment; with --summary (the run's summary.json), checks each side's impact messages against the summary's
impact records.

Exit status: 0 all checks pass, 1 a check failed, 2 the file could not be read (cut short, bad CRC, ...).
"""

import argparse
import hashlib
import json
import sys
import zlib
from collections import Counter, defaultdict

from mcap.reader import NonSeekingReader, make_reader


class Failed(Exception):
    pass


def read_stream(path):
    """Every message in file order, CRCs validated: (topic, schema name, log_time, publish_time, payload)."""
    out = []
    with open(path, "rb") as f:
        reader = NonSeekingReader(f, validate_crcs=True)
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            payload = json.loads(message.data)
            out.append((channel.topic, schema.name if schema else None, message.log_time, message.publish_time,
                        payload, channel.message_encoding, schema.encoding if schema else None))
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
        return summary.statistics, topics, metadata, attachments


def check(cond, what):
    if not cond:
        raise Failed(what)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--expected")
    ap.add_argument("--summary")
    args = ap.parse_args()

    try:
        messages = read_stream(args.file)
        stats, channel_topics, metadata, attachments = read_summary(args.file)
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
        per_channel = {channel_topics[cid]: n for cid, n in stats.channel_message_counts.items()}
        check(per_channel == dict(counts), f"statistics per channel {per_channel} != counted {dict(counts)}")
        times = [m[2] for m in messages]
        check(times == sorted(times), "messages are not in log-time order")
        check(stats.message_start_time == times[0] and stats.message_end_time == times[-1],
              "statistics time range differs from the messages'")
        for topic, schema, log_time, publish_time, payload, enc, schema_enc in messages:
            check(enc == "json" and schema_enc == "jsonschema", f"{topic}: encoding {enc}/{schema_enc}")
            check(publish_time == log_time, f"{topic}: publish_time != log_time")
            check(isinstance(payload, dict), f"{topic}: payload is not a JSON object")
            ts = payload.get("timestamp")
            if ts is not None:
                check(ts["sec"] * 1_000_000_000 + ts["nsec"] == log_time,
                      f"{topic}: timestamp {ts} != log time {log_time}")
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
            schemas = {m[0]: m[1] for m in messages}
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
            for topic, _, _, _, payload, _, _ in messages:
                if topic.endswith("/impacts"):
                    impacts[payload["side"]].append(payload)
            sides = {"analytic": summary["analytic"]["impacts"]}
            if summary.get("engine"):
                sides["engine"] = summary["engine"]["impacts"]
            for side, records in sides.items():
                got = impacts.get(side, [])
                check(len(got) == len(records), f"{side}: {len(got)} impact messages, summary has {len(records)}")
                for i, (msg, rec) in enumerate(zip(got, records)):
                    check(msg["index"] == i, f"{side} impact {i}: index {msg['index']}")
                    for key, value in rec.items():
                        if value is None:
                            check(key not in msg, f"{side} impact {i}: {key} should be absent")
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
