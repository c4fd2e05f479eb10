//! Peer benchmark: the crates.io `nmea` crate on a file of NMEA sentences.
//!     usv_peer_nmea FILE REPETITIONS
//! Each repetition splits the file into lines and calls nmea::parse_str on every line, over and
//! over for at least 0.3 s of this process's CPU time, and records sentences per CPU second (as
//! Google Benchmark does for ours, so a loaded machine does not tilt the ratio). Prints one JSON
//! object: how many lines the crate parsed, reported unsupported or rejected, and the rate of
//! every repetition.

/// This process's CPU time [s].
fn cpu_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes the timespec it is given.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: usv_peer_nmea FILE REPETITIONS");
        std::process::exit(2);
    }
    let text = std::fs::read_to_string(&args[1]).expect("cannot read the stream file");
    let reps: usize = args[2].parse().expect("REPETITIONS must be a number");
    let lines: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
    let (mut ok, mut unsupported, mut errors) = (0usize, 0usize, 0usize);
    for l in &lines {
        match nmea::parse_str(l) {
            Ok(nmea::ParseResult::Unsupported(_)) => unsupported += 1,
            Ok(_) => ok += 1,
            Err(_) => errors += 1,
        }
    }
    let mut rates = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = cpu_seconds();
        let mut n = 0usize;
        loop {
            for l in text.lines() {
                if l.is_empty() {
                    continue;
                }
                let r = nmea::parse_str(l);
                std::hint::black_box(&r);
                n += 1;
            }
            if cpu_seconds() - t0 >= 0.3 {
                break;
            }
        }
        rates.push(n as f64 / (cpu_seconds() - t0));
    }
    let rates: Vec<String> = rates.iter().map(|r| format!("{:.1}", r)).collect();
    println!(
        "{{\"file\": \"{}\", \"lines\": {}, \"parsed\": {}, \"unsupported\": {}, \"errors\": {}, \"sentences_per_s\": [{}]}}",
        args[1],
        lines.len(),
        ok,
        unsupported,
        errors,
        rates.join(", ")
    );
}
