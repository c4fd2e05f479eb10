#!/usr/bin/env python3
"""Seed corpora for the fuzz targets, from what the project reads for real:
../shared/data/nmea/ (each capture whole, and each line alone), test/data/input/, the checked-in
seeds/ and regressions/, and config/usv_fusion.yaml (whole, and each section alone).

    make_corpus.py OUT_DIR            writes OUT_DIR/<target>/ for every target
    make_corpus.py --write-seeds      regenerates the checked-in test/fuzz/seeds/ (deterministic)

Targets whose first byte is a control byte (nmea, log) get one prepended to each seed."""
import math
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
SHARED = ROOT.parent / "shared" / "data" / "nmea"
CONTROL_BYTE_TARGETS = {"nmea", "log"}


def nmea(body):
    c = 0
    for ch in body.encode():
        c ^= ch
    return "$%s*%02X" % (body, c)


def dense_log(seconds=3.0, gps_hz=5, hdg_hz=5, imu_hz=10, start=100.0):
    """A short, dense timestamped log on a straight course: enough fixes in a few KiB for the
    engine to initialise, so the replay fuzzer reaches the filter."""
    lines = []
    lat0, lon0 = 47.0 + 12.345 / 60, -(122.0 + 45.678 / 60)
    speed, course = 3.0, 40.0
    n = int(seconds * imu_hz)
    for k in range(n):
        t = start + k / imu_hz
        el = speed * math.sin(math.radians(course)) * (t - start)
        nl = speed * math.cos(math.radians(course)) * (t - start)
        lat = lat0 + nl / 111_132.0
        lon = lon0 + el / (111_320.0 * math.cos(math.radians(lat0)))
        if k % (imu_hz // gps_hz) == 0:
            utc = 36000.0 + (t - start)
            hh, mm, ss = int(utc // 3600), int(utc // 60) % 60, utc % 60
            la, lo = abs(lat), abs(lon)
            lat_s = "%02d%08.5f,%s" % (int(la), (la - int(la)) * 60, "N" if lat >= 0 else "S")
            lon_s = "%03d%08.5f,%s" % (int(lo), (lo - int(lo)) * 60, "E" if lon >= 0 else "W")
            lines.append("%.6f gps %s" % (t, nmea("GPGGA,%02d%02d%05.2f,%s,%s,1,09,0.9,12.0,M,-18.2,M,," % (hh, mm, ss, lat_s, lon_s))))
            lines.append("%.6f gps %s" % (t + 0.001, nmea("GPRMC,%02d%02d%05.2f,A,%s,%s,%.3f,%.2f,131226,15.4,E,A" % (
                hh, mm, ss, lat_s, lon_s, speed * 3600 / 1852, course))))
        if k % (imu_hz // hdg_hz) == 0:
            lines.append("%.6f compass %s" % (t + 0.002, nmea("HCHDG,%.1f,0.0,E,15.4,E" % ((course - 15.4) % 360))))
        yaw = course - 180.0 if course > 180 else course
        lines.append("%.6f imu %s" % (t + 0.003, nmea(
            "VNYMR,%+08.3f,%+08.3f,%+08.3f,%+07.4f,%+07.4f,%+07.4f,%+07.3f,%+07.3f,%+07.3f,%+09.6f,%+09.6f,%+09.6f" % (
                yaw, 0.5, -0.3, 0.21, -0.05, 0.43, 0.01, -0.02, -9.806, 0.0001, -0.0002, 0.0003))))
    return "\n".join(lines) + "\n"


CONTROL_SEEDS = {
    "auth.txt": "AUTH s3cret-token\r\n",
    "session.txt": "AUTH abc\nSTART\nSTATUS\nGET\nSTREAM nmea 10\nSTREAM json 0.5\nSTREAM off\nSTOP\nQUIT\n",
    "errors.txt": "start now\nSTREAM\nSTREAM xml\nSTREAM nmea 1e3\nSTREAM off 5\nAUTH\nAUTH a b\n\n   \nFOO\n",
}


def write_seeds():
    d = HERE / "seeds"
    (d / "replay").mkdir(parents=True, exist_ok=True)
    (d / "replay" / "dense_3s.log").write_text(dense_log())
    (d / "replay" / "dense_gap.log").write_text(dense_log(2.0) + dense_log(2.0, start=200.0))
    (d / "control").mkdir(parents=True, exist_ok=True)
    for name, text in CONTROL_SEEDS.items():
        (d / "control" / name).write_text(text)


def files(*dirs):
    for d in dirs:
        if d.is_dir():
            yield from sorted(p for p in d.rglob("*") if p.is_file())


def main():
    if sys.argv[1:] == ["--write-seeds"]:
        write_seeds()
        return
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    if not SHARED.is_dir():
        print("make_corpus: %s not found: seeds from the project's own data only" % SHARED)
    captures = list(files(SHARED))
    inputs = list(files(ROOT / "test" / "data" / "input"))
    seeds = {t: [] for t in ("nmea", "log", "replay", "config", "control")}
    for p in captures + inputs:
        data = p.read_bytes()
        seeds["nmea"].append(data)
        seeds["log"].append(data)
        for line in data.splitlines():
            if line.strip():
                seeds["nmea"].append(line + b"\r\n")
        # The capture as a timestamped log (10 Hz), for the reader and the replay.
        stamped = b"".join(b"%.3f gps %s\n" % (100 + 0.1 * i, l) for i, l in enumerate(data.splitlines()))
        seeds["log"].append(stamped)
        seeds["replay"].append(stamped)
    for p in inputs:
        seeds["replay"].append(p.read_bytes())
    for p in files(HERE / "seeds" / "replay"):
        data = p.read_bytes()
        seeds["replay"].append(data)
        seeds["log"].append(data)
        seeds["nmea"].append(b"".join(l.split(b" ", 2)[-1] + b"\r\n" for l in data.splitlines()))
    for p in files(HERE / "seeds" / "control"):
        seeds["control"].append(p.read_bytes())
    cfg = (ROOT / "config" / "usv_fusion.yaml").read_bytes()
    seeds["config"].append(cfg)
    section = []
    for line in cfg.splitlines(keepends=True):
        if line[:1].isalpha() and section:
            seeds["config"].append(b"".join(section))
            section = []
        if not line.startswith(b"#"):
            section.append(line)
    if section:
        seeds["config"].append(b"".join(section))
    for t in seeds:
        for p in files(HERE / "regressions" / t):
            seeds[t].append(p.read_bytes())
    for t, items in seeds.items():
        d = out / t
        d.mkdir(parents=True, exist_ok=True)
        for i, data in enumerate(items):
            if t in CONTROL_BYTE_TARGETS:
                data = bytes([(i * 37) & 0xFF]) + data
            (d / ("seed_%05d" % i)).write_bytes(data)
        print("make_corpus: %s: %d seeds" % (t, len(items)))


if __name__ == "__main__":
    main()
