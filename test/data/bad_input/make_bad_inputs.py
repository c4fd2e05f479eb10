#!/usr/bin/env python3
"""Writes the regression logs of test/data/bad_input/ (bad input at the program level).

Every log is one synthetic boat run with one kind of damage. The boat goes due East at 2 m/s
from 50.8 N, 1.3 W (the truth: east = 2 m/s * (t - t_origin), north = 0, heading 090), with
GGA + RMC at 1 Hz, HDT and VNYMR at 5 Hz, small seeded noise and correct checksums.
test/test_programs_fuse_log.cpp runs fuse_log on each and checks the outcome the file's first
comment line states. Deterministic: running it again writes the same bytes.

    /usr/bin/python3 test/data/bad_input/make_bad_inputs.py
"""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
LAT0, LON0 = 50.8, -1.3
SPEED = 2.0          # m/s, due East
UTC0 = 10 * 3600.0   # UTC of t = 0

A, F = 6378137.0, 1 / 298.257223563
E2 = F * (2 - F)


def checksum(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return "%02X" % c


def nmea(body):
    return "$%s*%s" % (body, checksum(body))


def en_to_latlon(east, north):
    phi = math.radians(LAT0)
    s = math.sin(phi)
    n = A / math.sqrt(1 - E2 * s * s)
    m = A * (1 - E2) / (1 - E2 * s * s) ** 1.5
    return LAT0 + math.degrees(north / m), LON0 + math.degrees(east / (n * math.cos(phi)))


def utc_text(t):
    u = (UTC0 + t) % 86400.0
    h = int(u // 3600)
    mi = int((u - 3600 * h) // 60)
    s = u - 3600 * h - 60 * mi
    return "%02d%02d%05.2f" % (h, mi, s)


def lat_text(lat):
    a = abs(lat)
    d = int(a)
    return "%02d%08.5f,%s" % (d, (a - d) * 60.0, "N" if lat >= 0 else "S")


def lon_text(lon):
    a = abs(lon)
    d = int(a)
    return "%03d%08.5f,%s" % (d, (a - d) * 60.0, "E" if lon >= 0 else "W")


def gga(t, lat, lon, alt="0.1"):
    return nmea("GPGGA,%s,%s,%s,1,10,1.0,%s,M,47.0,M,," % (utc_text(t), lat_text(lat), lon_text(lon), alt))


def rmc(t, lat, lon, knots="3.888", course="90.00"):
    return nmea("GPRMC,%s,A,%s,%s,%s,%s,030624,1.0,W,A" % (utc_text(t), lat_text(lat), lon_text(lon), knots, course))


def vtg(speed_field_kn="", speed_field_kmh=""):
    return nmea("GPVTG,90.00,T,,M,%s,N,%s,K,A" % (speed_field_kn, speed_field_kmh))


def hdt(heading):
    return nmea("HCHDT,%.1f,T" % heading)


def vnymr(rng):
    ax, ay, az = rng.gauss(0, 0.02), rng.gauss(0, 0.02), -9.81 + rng.gauss(0, 0.02)
    gx, gy, gz = (rng.gauss(0, 0.0005) for _ in range(3))
    return nmea("VNYMR,+090.000,+000.000,+000.000,+0.2000,+0.0000,+0.4000,%+07.3f,%+07.3f,%+07.3f,%+09.6f,%+09.6f,%+09.6f"
                % (ax, ay, az, gx, gy, gz))


def run(t_from, t_to, t_origin=0.0, seed=1, gps=None):
    """Records (t, source, sentence) of the boat from t_from to t_to (exclusive), in time order.
    gps(t, lat, lon) may return the GPS sentences of an epoch instead of the true ones."""
    rng = random.Random(seed)
    out = []
    k0, k1 = int(round(t_from * 10)), int(round(t_to * 10))
    for k in range(k0, k1):
        t = k / 10.0
        if k % 2 == 0:
            out.append((t, "imu", vnymr(rng)))
            out.append((t, "compass", hdt(90.0 + rng.gauss(0, 0.3))))
        if k % 10 == 0:
            lat, lon = en_to_latlon(SPEED * (t - t_origin) + rng.gauss(0, 1.0), rng.gauss(0, 1.0))
            if gps is not None and gps(t, lat, lon) is not None:
                out.extend((t, "gps", s) for s in gps(t, lat, lon))
            else:
                out.append((t, "gps", gga(t, lat, lon)))
                out.append((t, "gps", rmc(t, lat, lon)))
    return out


def time_text(t):
    if isinstance(t, str):
        return t
    return "%.6f" % t


def write(name, what, records, eol="\n", comments=()):
    lines = ["# " + what] + ["# " + c for c in comments]
    lines += ["%s %s %s" % (time_text(t), src, s) for t, src, s in records]
    with open(os.path.join(HERE, name), "w", newline="") as f:
        f.write(eol.join(lines) + eol)


def insert_after(records, t_at, extra):
    """records with `extra` inserted after the last record at time t_at."""
    i = max(j for j, r in enumerate(records) if r[0] == t_at) + 1
    return records[:i] + extra + records[i:]


def main():
    base = run(0.0, 60.0)
    write("base.log", "base: 60 s due East at 2 m/s; every later file is this run with one kind of damage", base)

    # Item 1: absurd altitudes with valid checksums (the first usable GGA sets the origin).
    def absurd_alt(t, lat, lon):
        alt = {0.0: "1" + "0" * 125, 20.0: "10000000.0", 40.0: "100000000000000000000.0"}.get(t)
        return None if alt is None else [gga(t, lat, lon, alt), rmc(t, lat, lon)]
    write("issue1_absurd_altitudes.log", "item 1: GGA altitudes 1e125 (the first fix), 1e7 and 1e20: rejected, track unharmed",
          run(0.0, 60.0, gps=absurd_alt))

    # Item 3: junk times far ahead: 1e9 s in the middle, 1e12 s (beyond the replay's 1e10 s), 1000 s after the end.
    rng = random.Random(7)
    junk = insert_after(base, 30.0, [(1e9, "imu", vnymr(rng)), (1e12, "gps", gga(30.0, *en_to_latlon(60.0, 0.0)))])
    junk.append((1059.9, "gps", gga(1059.9, *en_to_latlon(119.8, 0.0))))
    write("issue3_junk_times.log", "item 3: one IMU line at t = 1e9 s, one GGA at 1e12 s, one GGA 1000 s after the end",
          junk)

    # Item 3: two recording sessions 600 s apart (the boat kept going).
    write("issue3_two_sessions.log", "item 3: two sessions, 0..60 s and 660..720 s, on one time base",
          run(0.0, 60.0) + run(660.0, 720.0, seed=2))

    # Item 7: negative receive times.
    write("issue7_negative_times.log", "item 7: the base run on times -100..-40 s", run(-100.0, -40.0, t_origin=-100.0))

    # Item 8: one bad timestamp.
    write("issue8_imu_future_4s9.log", "item 8: one IMU line 4.9 s in the future at t = 30 s",
          insert_after(base, 30.0, [(34.9, "imu", vnymr(random.Random(8)))]))
    write("issue8_future_6s.log", "item 8: one IMU line and one HDT 6 s in the future at t = 30 s",
          insert_after(base, 30.0, [(36.0, "imu", vnymr(random.Random(9))), (36.0, "compass", hdt(90.0))]))
    far = en_to_latlon(60.0, -6.0e6)  # 6000 km South
    write("issue8_minus20_far_fix.log", "item 8: one IMU line at -20 s at t = 30 s, then a fix 6000 km away",
          insert_after(base, 30.0, [(10.0, "imu", vnymr(random.Random(10))),
                                    (30.05, "gps", gga(30.05, *far)), (30.05, "gps", rmc(30.05, *far))]))

    # Item 8: after a re-initialisation (a 90 s silence), a fix far away comes first.
    def far_first(t, lat, lon):
        if t != 120.0:
            return None
        f = en_to_latlon(SPEED * t, -6.0e6)
        return [gga(t, *f), rmc(t, *f)]
    write("issue8_reinit_far_fix.log", "item 8: 0..30 s, 90 s of silence, then a fix 6000 km away first, then 120..180 s",
          run(0.0, 30.0) + run(120.0, 180.0, seed=3, gps=far_first))

    # Item 9: implausible speeds: RMC 99 999 kn, VTG 200 000 km/h (parser ranges), VTG 1940 kn (engine).
    fast = list(base)
    for t in (20.0, 21.0, 22.0):
        lat, lon = en_to_latlon(SPEED * t, 0.0)
        fast = insert_after(fast, t, [(t, "gps", rmc(t, lat, lon, knots="99999")),
                                      (t, "gps", vtg(speed_field_kmh="200000")),
                                      (t, "gps", vtg(speed_field_kn="1940.0", speed_field_kmh="3592.9"))])
    write("issue9_fast_velocity.log", "item 9: RMC at 99 999 kn, VTG at 200 000 km/h and at 1940 kn, at 20, 21, 22 s", fast)

    # Item 9: the GPS replaced by 60 crafted fixes, each 66.7 km further North (4000 km in all).
    def crafted(t, lat, lon):
        if not (20.0 <= t < 80.0):
            return None
        k = int(round(t)) - 19
        f = en_to_latlon(SPEED * t, k * 66.7e3)
        return [gga(t, *f), rmc(t, *f)]
    write("issue9_crafted_fixes.log", "item 9: from 20 s to 80 s the GPS sends 60 fixes walking 4000 km North",
          run(0.0, 100.0, gps=crafted))

    # Item 11: CR-only line ends.
    write("issue11_cr_only.log", "item 11: the base run with CR-only line ends (an old Mac-style logger)", base, eol="\r")

    # Item 12: source tokens that do not match the sentence; non-finite times.
    mism = [(t, "compass" if (src == "gps" and s.startswith("$GPGGA") and t in (10.0, 11.0, 12.0)) else
             "gps" if (src == "compass" and t == 10.2) else src, s) for t, src, s in base]
    write("issue12_source_mismatch.log", "item 12: GGA at 10, 11, 12 s tagged compass, HDT at 10.2 s tagged gps", mism)
    bad_t = insert_after(base, 5.0, [("nan", "gps", gga(5.0, LAT0, LON0)), ("inf", "imu", vnymr(random.Random(11))),
                                     ("-inf", "compass", hdt(90.0)), ("1e400", "gps", gga(5.0, LAT0, LON0))])
    write("issue12_bad_times.log", "item 12: receive times nan, inf, -inf, 1e400 at 5 s", bad_t)


if __name__ == "__main__":
    main()
