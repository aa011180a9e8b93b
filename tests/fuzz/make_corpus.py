#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into tests/fuzz/corpus/<target>/: small valid and
near-valid inputs from protocol.md's examples and the shipped resources. Run it again after a
format change: python3 tests/fuzz/make_corpus.py [CALIBRATION.json]
(CALIBRATION.json: a file written by `cdhm calibrate --sim`, compacted into the calibration seeds;
without it the calibration seeds already in the tree are kept)."""
import json
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CORPUS = os.path.join(ROOT, "tests", "fuzz", "corpus")


def put(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# --- can_frame: [id lo][id hi][dlc][8 data][request kind, node, index lo, index hi, sub, size, value]
def frame(cob, data, dlc=None, request=b""):
    data = bytes.fromhex(data)
    dlc = len(data) if dlc is None else dlc
    return struct.pack("<HB", cob, dlc) + data.ljust(8, b"\0") + request


def request(kind, node, index, sub, size=4, value=0):
    return struct.pack("<BBHBBB", kind, node, index, sub, size, value)


UPLOAD, DOWNLOAD, ABORT = 0, 1, 2
frames = {
    "sync": frame(0x080, ""),
    "sync-counter": frame(0x080, "01"),
    "nmt-start-all": frame(0x000, "0100"),
    "nmt-start-node5": frame(0x000, "0105"),
    "nmt-reset-node": frame(0x000, "8105"),
    "nmt-bad-command": frame(0x000, "0305"),
    "heartbeat-console": frame(0x77F, "05"),
    "heartbeat-preop": frame(0x705, "7F"),
    "bootup": frame(0x707, "00"),
    "heartbeat-toggle": frame(0x705, "85"),
    "emcy-following-error": frame(0x087, "1186000000000000"),
    "emcy-overcurrent": frame(0x081, "1023020102030405"),
    "emcy-short": frame(0x087, "118600"),
    "rpdo1-setpoint": frame(0x201, "A0860100"),
    "tpdo1-drive": frame(0x185, "2700A0860100"),
    "tpdo1-drive-short": frame(0x185, "2700A08601"),
    "rpdo2-controlword": frame(0x305, "0F00"),
    "tpdo1-sensor": frame(0x1C1, "FF07000800000100"),
    "tpdo1-sensor-over-4095": frame(0x1C1, "FF0F000800000100"),
    "sdo-download-mode": frame(0x605, "2F606000FF000000"),
    "sdo-download-heartbeat": frame(0x605, "2B17100064000000"),
    "sdo-upload-request": frame(0x605, "4017100000000000"),
    "sdo-segmented-request": frame(0x605, "2117100004000000"),
    "sdo-ack-for-download": frame(0x585, "6060600000000000", request=request(DOWNLOAD, 5, 0x6060, 0, 1, 0xFF)),
    "sdo-upload-answer": frame(0x585, "4B17100064000000", request=request(UPLOAD, 5, 0x1017, 0)),
    "sdo-upload-no-size": frame(0x585, "4217100064000000", request=request(UPLOAD, 5, 0x1017, 0)),
    "sdo-upload-other-object": frame(0x585, "4B16100164000000", request=request(UPLOAD, 5, 0x1017, 0)),
    "sdo-abort-no-object": frame(0x585, "8017100000000206", request=request(UPLOAD, 5, 0x1017, 0)),
    "sdo-ack-wrong-node": frame(0x586, "6060600000000000", request=request(DOWNLOAD, 5, 0x6060, 0, 1, 0xFF)),
    "sdo-segment-response": frame(0x585, "4117100004000000", request=request(UPLOAD, 5, 0x1017, 0)),
    "sdo-client-abort": frame(0x585, "6060600000000000", request=request(ABORT, 5, 0x6060, 0)),
    "invalid-dlc-9": frame(0x185, "2700A08601000000", dlc=9),
    "invalid-id-0x800": struct.pack("<HB", 0x800, 0) + bytes(8),
    "unknown-cob-0x6ff": frame(0x6FF, "00"),
}
for name, data in frames.items():
    put("can_frame", name, data)

# --- candump: one line each (protocol.md's example first).
lines = {
    "protocol-example": "(1436509052.249713) can0 185#2700A0860100",
    "sync": "(1436509052.249800) can1 080#",
    "lowercase-newline": "(1436509052.249713) can0 185#2700a0860100\n",
    "crlf": "(0000000001.000001) vcan0 77F#05\r\n",
    "long-interface": "(1436509052.249713) abcdefghijklmno 7FF#0102030405060708",
    "extended-id": "(1436509052.249713) can0 12345678#00",
    "remote-frame": "(1436509052.249713) can0 185#R",
    "fd-frame": "(1436509052.249713) can0 185##1112233",
    "odd-hex": "(1436509052.249713) can0 185#270",
    "trailing-text": "(1436509052.249713) can0 185#27 R",
    "short-seconds": "(1.249713) can0 185#27",
}
for name, text in lines.items():
    put("candump", name, text)

# --- arm_file: the shipped arm and near-valid edits.
with open(os.path.join(ROOT, "resources", "arms", "sjtu-cdhm12.json")) as f:
    arm = json.load(f)
put("arm_file", "sjtu-cdhm12.json", json.dumps(arm, separators=(",", ":")))
no_can = dict(arm)
no_can.pop("can", None)
no_can.pop("notes", None)
put("arm_file", "no-can-section.json", json.dumps(no_can, separators=(",", ":")))
cal_file = json.loads(json.dumps(no_can))
cal_file["sensors"].pop("calibration", None)
cal_file["sensors"]["calibration_file"] = "missing-calibration.json"
put("arm_file", "calibration-file.json", json.dumps(cal_file, separators=(",", ":")))
small = json.loads(json.dumps(no_can))
small["geometry"]["joints"] = 2
put("arm_file", "inconsistent-joints.json", json.dumps(small, separators=(",", ":")))
put("arm_file", "truncated.json", json.dumps(arm, separators=(",", ":"))[:700])

# --- calibration_file: [joints selector: even = any, odd = the shipped arm's 12] [file]
cal_path = sys.argv[1] if len(sys.argv) > 1 else None
if cal_path:
    with open(cal_path) as f:
        cal = json.load(f)
    cal["date"] = "2024-05-01T12:00:00Z"
    text = json.dumps(cal, separators=(",", ":"))
    put("calibration_file", "sim-12-joints", b"\x01" + text.encode())
    put("calibration_file", "sim-any-joints", b"\x00" + text.encode())
    two = dict(cal)
    two["sensors"] = cal["sensors"][:2]
    put("calibration_file", "two-sensors", b"\x00" + json.dumps(two, separators=(",", ":")).encode())
    flagged = json.loads(json.dumps(two))
    flagged["sensors"][0]["flags"] = ["residual RMS 0.2 deg > 0.05 deg"]
    flagged["sensors"][0]["usable"] = False
    flagged["sensors"][0]["accept_poor"] = True
    put("calibration_file", "flagged-accepted", b"\x00" + json.dumps(flagged, separators=(",", ":")).encode())
    put("calibration_file", "missing-sensors-for-12", b"\x01" + json.dumps(two, separators=(",", ":")).encode())

# --- experiment: the shipped experiments and a few with paths.
exp_dir = os.path.join(ROOT, "resources", "experiments")
for name in sorted(os.listdir(exp_dir)):
    with open(os.path.join(exp_dir, name)) as f:
        put("experiment", name, json.dumps(json.load(f), separators=(",", ":")))
put("experiment", "waypoints-path.json", json.dumps({
    "name": "w", "duration_s": 20,
    "path": {"waypoints_m": [[0, 0, 0], [0.1, 0.02, 0], [0.2, 0.05, 0.01]], "feed_speed_mm_s": 20,
             "markers": [{"name": "M1", "waypoint": 1}], "reverse": True, "dwell_s": 0.5}}))
put("experiment", "file-path.json", json.dumps({
    "name": "f", "duration_s": 20, "path": {"file": "missing.csv", "feed_speed_mm_s": 10}}))
put("experiment", "overrides.json", json.dumps({
    "name": "o", "duration_s": 5, "pretension": False,
    "controller": {"type": "puller-follower", "rate_hz": 1000, "soft_limit_deg": 20},
    "sim": {"seed": 3},
    "targets": [{"t_s": 0, "joint": 1, "alpha_deg": 10}, {"t_s": 1, "joint": 1, "beta_deg": -5}],
    "waveforms": [{"joint": 1, "axis": "alpha", "shape": "triangle", "amplitude_deg": 9,
                   "period_s": 2, "start_s": 1, "cycles": 2}]}))
put("experiment", "two-waveforms-one-axis.json", json.dumps({
    "name": "two", "duration_s": 10, "waveforms": [
        {"joint": 1, "axis": "alpha", "shape": "sine", "amplitude_deg": 14, "period_s": 2},
        {"joint": 1, "axis": "alpha", "shape": "triangle", "amplitude_deg": 14, "period_s": 3,
         "start_s": 1}]}))
put("experiment", "negative-amplitude.json", json.dumps({
    "name": "neg", "duration_s": 10, "targets": [{"t_s": 0, "joint": 2, "beta_deg": 8}],
    "waveforms": [{"joint": 2, "axis": "beta", "shape": "sine", "amplitude_deg": -15,
                   "period_s": 2}]}))

# --- path_csv
put("path_csv", "header-markers.csv",
    "# a curved path\nx_m,y_m,z_m,marker\n2.0,0,0\n2.17,0.02,0.01,M1\n2.3,0.08,0.02\n2.4,0.15,0.05,M2\n")
put("path_csv", "no-header.csv", "2.0, 0, 0\n 2.1, 0.01, 0\n\n2.2,0.03,0.0\n")
put("path_csv", "crlf.csv", "x_m,y_m,z_m\r\n0,0,0\r\n0.1,0,0\r\n")
put("path_csv", "duplicate-point.csv", "0,0,0\n0,0,0\n")
put("path_csv", "bad-number.csv", "x_m,y_m,z_m\n0,0,0\n0.1,abc,0\n")
put("path_csv", "one-point.csv", "1,2,3\n")
put("path_csv", "far-waypoint.csv", "2.0,0,0\n3.1,5.00,0\n0.03,99.9,0.2\n")

# --- mcap: files written here from the MCAP specification (uncompressed chunks; a second writer,
# independent of core/io's), a recording of the shipped arm's shape among them; and, if present,
# a real recording (tests/fuzz/corpus/mcap/recorded.mcap, `cdhm record --cycles 3 --formats mcap`).
import zlib

MAGIC = b"\x89MCAP0\r\n"


def rec(op, content):
    return struct.pack("<BQ", op, len(content)) + content


def s(text):
    b = text.encode() if isinstance(text, str) else text
    return struct.pack("<I", len(b)) + b


def kv(d):
    body = b"".join(s(k) + s(v) for k, v in d.items())
    return struct.pack("<I", len(body)) + body


def mcap(topics, messages, metadata=None, summary=True, cut=None):
    """topics: [(topic, schema_name)]; messages: [(channel index 0-based, log_time, json text)]."""
    out = bytearray(MAGIC + rec(1, s("") + s("make_corpus")))
    chunk = bytearray()
    schemas, channels = [], []
    for i, (topic, schema) in enumerate(topics):
        schemas.append(rec(3, struct.pack("<H", i + 1) + s(schema) + s("jsonschema") + s('{"type":"object"}')))
        channels.append(rec(4, struct.pack("<HH", i + 1, i + 1) + s(topic) + s("json") + kv({})))
        chunk += schemas[-1] + channels[-1]
    index = {}
    for ch, t, text in messages:
        index.setdefault(ch + 1, []).append((t, len(chunk)))
        chunk += rec(5, struct.pack("<HIQQ", ch + 1, 0, t, t) + text.encode())
    times = [t for _, t, _ in messages] or [0]
    chunk_at = len(out)
    out += rec(6, struct.pack("<QQQI", min(times), max(times), len(chunk), zlib.crc32(chunk)) + s("") +
               struct.pack("<Q", len(chunk)) + chunk)
    chunk_len = len(out) - chunk_at
    offsets = {}
    for ch, entries in index.items():
        offsets[ch] = len(out)
        out += rec(7, struct.pack("<H", ch) + struct.pack("<I", 16 * len(entries)) +
                   b"".join(struct.pack("<QQ", t, o) for t, o in entries))
    index_len = len(out) - chunk_at - chunk_len
    meta_at = len(out)
    if metadata:
        out += rec(12, s(metadata[0]) + kv(metadata[1]))
    meta_len = len(out) - meta_at
    out += rec(15, struct.pack("<I", zlib.crc32(out)))
    summary_at = len(out)
    if summary:
        out += b"".join(schemas) + b"".join(channels)
        counts = b"".join(struct.pack("<HQ", ch, len(e)) for ch, e in sorted(index.items()))
        out += rec(11, struct.pack("<QHIIIIQQ", len(messages), len(topics), len(topics), 0, 1 if metadata else 0, 1,
                                   min(times), max(times)) + s(counts))
        om = b"".join(struct.pack("<HQ", ch, o) for ch, o in sorted(offsets.items()))
        out += rec(8, struct.pack("<QQQQ", min(times), max(times), chunk_at, chunk_len) + s(om) +
                   struct.pack("<Q", index_len) + s("") + struct.pack("<QQ", len(chunk), len(chunk)))
        if metadata:
            out += rec(13, struct.pack("<QQ", meta_at, meta_len) + s(metadata[0]))
    footer = struct.pack("<BQQQ", 2, 20, summary_at if summary else 0, 0)
    out += footer + struct.pack("<I", zlib.crc32(bytes(out[summary_at:]) + footer[0:0]))
    # The footer's CRC covers the summary and the footer up to summary_offset_start.
    out = out[:-4] + struct.pack("<I", zlib.crc32(bytes(out[summary_at:-4])))
    out += MAGIC
    return bytes(out[:cut] if cut else out)


put("mcap", "empty.mcap", mcap([], []))
put("mcap", "two-topics.mcap", mcap([("/a", "test.A"), ("/b", "test.B")],
                                    [(0, 10, '{"k":1}'), (1, 20, '{"k":2}'), (0, 30, '{"k":3}')]))
put("mcap", "no-summary.mcap", mcap([("/a", "test.A")], [(0, 5, "{}")], summary=False))
put("mcap", "cut.mcap", mcap([("/a", "test.A")], [(0, 5, "{}"), (0, 6, "{}")], cut=120))
z24, z36 = json.dumps([0.0] * 24), json.dumps([0.001] * 36)
cycle = lambda n: [
    (0, n, '{"t_s":%g,"cycle":%d,"desired_rad":%s,"measured_rad":%s,"controller_desired_rad":%s,"sensor_counts":%s}'
     % (n * 0.01, n, z24, z24, z24, json.dumps([2048] * 24))),
    (1, n, '{"t_s":%g,"cycle":%d,"motor_m":%s,"eps_m":%s,"role":"%s","tension_N":%s,"pretension":false,'
           '"setpoint_m":%s,"motor_origin_m":%s,"setpoint_zero_m":%s}'
     % (n * 0.01, n, z36, z36, "P" * 18 + "F" * 18, z36, z36, z36, z36)),
    (2, n, '{"t_s":%g,"cycle":%d,"pose":{"position":{"x":1,"y":0,"z":0}},"feed_m":0}' % (n * 0.01, n)),
    (3, n, '{"t_s":%g,"cycle":%d,"state":"Running","calls":"rR"}' % (n * 0.01, n)),
]
header = json.dumps({"format": "cdhm-recording", "version": 2, "rate_hz": 100})
put("mcap", "recording.mcap", mcap([("/arm/joints", "cdhm.JointState"), ("/arm/cables", "cdhm.CableState"),
                                    ("/arm/tip", "foxglove.PoseInFrame"), ("/arm/state", "cdhm.ArmState")],
                                   cycle(1) + cycle(2), metadata=("cdhm.recording", {"header_json": header})))
