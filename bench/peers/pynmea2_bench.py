#!/usr/bin/env python3
"""Peer benchmark: pynmea2 on a file of NMEA sentences.
    pynmea2_bench.py FILE REPETITIONS
Each repetition parses every line with pynmea2.parse(check=True), over and over for at least
0.3 s of CPU time, and records sentences per CPU second (time.process_time). Prints one JSON object like the Rust harness's."""
import json
import sys
import time

import pynmea2


def main():
    path, reps = sys.argv[1], int(sys.argv[2])
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if l]
    ok = errors = 0
    for l in lines:
        try:
            pynmea2.parse(l, check=True)
            ok += 1
        except pynmea2.ParseError:
            errors += 1
    rates = []
    for _ in range(reps):
        n = 0
        t0 = time.process_time()
        while True:
            for l in lines:
                try:
                    pynmea2.parse(l, check=True)
                except pynmea2.ParseError:
                    pass
                n += 1
            if time.process_time() - t0 >= 0.3:
                break
        rates.append(n / (time.process_time() - t0))
    print(json.dumps({"file": path, "lines": len(lines), "parsed": ok, "errors": errors,
                      "version": pynmea2.version, "sentences_per_s": [round(r, 1) for r in rates]}))


if __name__ == "__main__":
    main()
