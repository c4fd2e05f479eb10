#!/usr/bin/env python3
"""Collects scripts/bench_all.sh's results into one JSON file (bench_all.json) and prints the
tables for BENCHMARKS.md: min, median and max over the repetitions, and the peer ratios.
    summarize.py RESULTS_DIR FUSE_LOG_LINES CARGO_PKGID"""
import json
import os
import platform
import statistics
import subprocess
import sys
import time


def mmm(values):
    v = sorted(values)
    return {"min": v[0], "median": statistics.median(v), "max": v[-1], "n": len(v)}


def gbench(path):
    """name -> list of per-repetition results (iterations, not the aggregates)."""
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        out.setdefault(b["run_name"], []).append(b)
    return data["context"], out


def machine():
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load = os.getloadavg()
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "load_average_1_5_15": [round(x, 2) for x in load],
            "date_utc": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
            "compiler": subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()[0]}


def main():
    d, fuse_lines, pkgid = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    res = {"machine": machine(), "rust_nmea": pkgid, "ours": {}, "peers": {}, "ratios": {}}
    for prog in ("bench_nmea", "bench_ukf", "bench_engine", "bench_peer_decoder", "bench_peer_ukf"):
        path = os.path.join(d, prog + ".json")
        if prog.startswith("bench_") and not prog.startswith("bench_peer") and not os.path.exists(path):
            continue  # bench_all.sh --peers-only
        ctx, runs = gbench(path)
        res["ours"][prog] = {}
        for name, reps in runs.items():
            entry = {"real_time": mmm([r["real_time"] for r in reps]), "time_unit": reps[0]["time_unit"]}
            if "items_per_second" in reps[0]:
                entry["items_per_second"] = mmm([r["items_per_second"] for r in reps])
            res["ours"][prog][name] = entry
            if prog == "bench_peer_ukf":
                res["ours_ukf_final_x"] = [reps[-1][k] for k in ("x_px", "x_py", "x_vx", "x_vy", "x_th")]
    for name in ("rust_nmea_mixed", "rust_nmea_common", "pynmea2_mixed", "pynmea2_common", "filterpy"):
        with open(os.path.join(d, name + ".json")) as f:
            r = json.load(f)
        key = "sentences_per_s" if "sentences_per_s" in r else "steps_per_s"
        r["rate"] = mmm(r[key])
        res["peers"][name] = r
    def fuse_log_times(name):
        wall, cpu = [], []
        with open(os.path.join(d, name)) as f:
            for line in f:
                w, u, s = map(float, line.split())
                wall.append(w)
                cpu.append(u + s)
        return {"lines": fuse_lines, "wall_seconds": mmm(wall), "cpu_seconds": mmm(cpu),
                "sentences_per_s": mmm([fuse_lines / t for t in cpu]),
                "sentences_per_wall_s": mmm([fuse_lines / t for t in wall])}
    res["fuse_log"] = fuse_log_times("fuse_log_times.txt")  # --threads 1
    res["fuse_log_2_threads"] = fuse_log_times("fuse_log_times_2.txt")
    native = os.path.exists(os.path.join(d, "fuse_log_times_native_2.txt"))  # -DUSV_FUSION_NATIVE=ON
    if native:
        res["fuse_log_native_2_threads"] = fuse_log_times("fuse_log_times_native_2.txt")

    ours_dec = res["ours"]["bench_peer_decoder"]
    ours_mixed = ours_dec["BM_PeerDecoderMixed"]["items_per_second"]["median"]
    ours_common = ours_dec["BM_PeerDecoderCommon"]["items_per_second"]["median"]
    ours_ukf = res["ours"]["bench_peer_ukf"]["BM_PeerUkfSteps"]["items_per_second"]["median"]
    P = res["peers"]
    res["ratios"] = {
        "decoder_vs_rust_nmea_common": ours_common / P["rust_nmea_common"]["rate"]["median"],
        "decoder_vs_rust_nmea_mixed": ours_mixed / P["rust_nmea_mixed"]["rate"]["median"],
        "decoder_vs_pynmea2_common": ours_common / P["pynmea2_common"]["rate"]["median"],
        "decoder_vs_pynmea2_mixed": ours_mixed / P["pynmea2_mixed"]["rate"]["median"],
        "ukf_vs_filterpy": ours_ukf / P["filterpy"]["rate"]["median"],
    }
    fx = P["filterpy"]["final_x"]
    ox = res.get("ours_ukf_final_x", [float("nan")] * 5)
    res["ukf_final_state_max_abs_difference"] = max(abs(a - b) for a, b in zip(fx, ox))
    res["targets"] = {
        "decoder_at_least_1.5x_compiled_peer": res["ratios"]["decoder_vs_rust_nmea_common"] >= 1.5,
        "fuse_log_1_thread_at_least_1M_sentences_per_cpu_s": res["fuse_log"]["sentences_per_s"]["median"] >= 1e6,
        "fuse_log_2_threads_at_least_1M_sentences_per_wall_s":
            res["fuse_log_2_threads"]["sentences_per_wall_s"]["median"] >= 1e6,
    }
    if native:
        res["targets"]["fuse_log_native_2_threads_at_least_1M_sentences_per_wall_s"] = \
            res["fuse_log_native_2_threads"]["sentences_per_wall_s"]["median"] >= 1e6
    with open(os.path.join(d, "bench_all.json"), "w") as f:
        json.dump(res, f, indent=2)

    def row(what, m, unit, scale=1.0):
        return "| %s | %.3g | %.3g | %.3g | %s |" % (what, m["min"] * scale, m["median"] * scale, m["max"] * scale, unit)

    m = res["machine"]
    print("Machine: %s, %d cores, Linux %s, %s; load average at the end %s; %s.\n" % (
        m["cpu"], m["cores"], m["kernel"], m["compiler"], m["load_average_1_5_15"], m["date_utc"]))
    print("| what | min | median | max | unit |\n|---|---|---|---|---|")
    print(row("our framer + decoder, mixed stream (%d sentences)" % P["rust_nmea_mixed"]["lines"],
              ours_dec["BM_PeerDecoderMixed"]["items_per_second"], "M sentences/s", 1e-6))
    print(row("Rust nmea crate (%s), mixed stream" % pkgid.split("#")[-1], P["rust_nmea_mixed"]["rate"], "M sentences/s", 1e-6))
    print(row("pynmea2 %s, mixed stream" % P["pynmea2_mixed"]["version"], P["pynmea2_mixed"]["rate"], "M sentences/s", 1e-6))
    print(row("our framer + decoder, GGA + RMC (%d sentences)" % P["rust_nmea_common"]["lines"],
              ours_dec["BM_PeerDecoderCommon"]["items_per_second"], "M sentences/s", 1e-6))
    print(row("Rust nmea crate, GGA + RMC", P["rust_nmea_common"]["rate"], "M sentences/s", 1e-6))
    print(row("pynmea2, GGA + RMC", P["pynmea2_common"]["rate"], "M sentences/s", 1e-6))
    print(row("our paper UKF, %d steps" % P["filterpy"]["steps"], res["ours"]["bench_peer_ukf"]["BM_PeerUkfSteps"]["items_per_second"], "M steps/s", 1e-6))
    print(row("FilterPy %s UKF, same steps" % P["filterpy"]["filterpy"], P["filterpy"]["rate"], "k steps/s", 1e-3))
    print(row("fuse_log --threads 1 end to end, %d lines, per CPU second" % fuse_lines, res["fuse_log"]["sentences_per_s"], "M sentences/s", 1e-6))
    print(row("fuse_log --threads 1, per wall second", res["fuse_log"]["sentences_per_wall_s"], "M sentences/s", 1e-6))
    print(row("fuse_log --threads 2, per wall second", res["fuse_log_2_threads"]["sentences_per_wall_s"], "M sentences/s", 1e-6))
    print(row("fuse_log --threads 2, per CPU second", res["fuse_log_2_threads"]["sentences_per_s"], "M sentences/s", 1e-6))
    if native:
        print(row("fuse_log --threads 2 built for this CPU (USV_FUSION_NATIVE), per wall second",
                  res["fuse_log_native_2_threads"]["sentences_per_wall_s"], "M sentences/s", 1e-6))
    print("\n| ratio (medians) | value |\n|---|---|")
    for k, v in res["ratios"].items():
        print("| %s | %.2f |" % (k, v))
    print("\nUKF final state, ours vs FilterPy: max |difference| %.3g" % res["ukf_final_state_max_abs_difference"])
    print("Targets: %s" % json.dumps(res["targets"]))
    print("\nOur Google Benchmark programs (real time per iteration, min / median / max):\n")
    print("| program | benchmark | min | median | max | unit |\n|---|---|---|---|---|---|")
    for prog in ("bench_nmea", "bench_ukf", "bench_engine"):
        for name, e in res["ours"].get(prog, {}).items():
            t = e["real_time"]
            print("| %s | %s | %.4g | %.4g | %.4g | %s |" % (prog, name, t["min"], t["median"], t["max"], e["time_unit"]))


if __name__ == "__main__":
    main()
