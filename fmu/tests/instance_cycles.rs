//! Many instances and many loads of the library (issue 17): 200 load/unload cycles, then 1 000
//! instantiate/initialize/free cycles with the resident memory flat (within 5 %) from cycle 500 to
//! 1 000; the change from cycle 100 is printed. Alone in its test binary so that the memory is this
//! test's. scripts/robustness.sh runs the same binary under valgrind memcheck (`PLUNGE_CYCLES` and
//! `PLUNGE_LOAD_CYCLES` set the counts).
//!
//! Why from 500: the level at cycle 100 is not always settled. Five runs gave 8.9–9.2 MB at cycle 100 and
//! within 2 % of it at 1 000, one (a CI run beside other work) 6.7 MB at 100 and 9.3 MB at 1 000; most
//! likely the allocator's per-thread arenas (each instance has its own worker thread) filling up over the
//! first cycles (valgrind finds no leak, scripts/robustness.sh).
//! A leak grows without end: a serialized state at dx 20 mm is about 117 kB, so leaking one instance per
//! cycle adds at least about 60 MB from cycle 500 to 1 000, and one state every tenth cycle about 6 MB.

mod common;
use common::*;

/// Resident set size in bytes (/proc/self/statm).
fn resident_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

fn count(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// One instance through its life: instantiate, initialize, every tenth one step and a saved,
/// serialized and freed state, free.
fn cycle(fmu: &Fmu, uri: &str, k: usize) {
    let inst = fmu.instantiate(&format!("cycle {k}"), None, uri);
    assert!(!inst.c.is_null());
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.log.take());
    if k.is_multiple_of(10) {
        inst.set_inputs(0.5, 0.37, 0.0, -1.0);
        assert_eq!(inst.do_step(0.0, 1e-3), OK);
        let (_, mut s) = inst.get_state();
        assert!(!inst.serialize(s).is_empty());
        assert_eq!(inst.free_state(&mut s), OK);
    }
}

#[test]
fn load_cycles_and_a_thousand_instances_leave_the_resident_memory_flat() {
    let (_dir, uri) = resources_with_scene("instance cycles", COARSE_SCENE);
    let loads = count("PLUNGE_LOAD_CYCLES", 200);
    for k in 0..loads {
        let fmu = Fmu::load();
        let inst = fmu.instantiate(&format!("load {k}"), None, &uri);
        assert!(!inst.c.is_null());
        drop(inst);
        drop(fmu);
    }
    let cycles = count("PLUNGE_CYCLES", 1000);
    let fmu = Fmu::load();
    let (mut at_100, mut at_500) = (0, 0);
    for k in 1..=cycles {
        cycle(&fmu, &uri, k);
        if k == 100 {
            at_100 = resident_bytes();
        }
        if k == 500 {
            at_500 = resident_bytes();
        }
    }
    let at_end = resident_bytes();
    let change = |from: u64| 100.0 * (at_end as f64 / from as f64 - 1.0);
    println!(
        "{loads} load/unload cycles, {cycles} instance cycles; resident memory {:.1} / {:.1} / {:.1} MB \
         at cycle 100 / 500 / {cycles} ({:+.2} % from 100, {:+.2} % from 500)",
        at_100 as f64 / 1e6,
        at_500 as f64 / 1e6,
        at_end as f64 / 1e6,
        change(at_100),
        change(at_500)
    );
    if cycles >= 1000 {
        assert!(
            (at_end as f64) <= 1.05 * at_500 as f64,
            "resident memory grew from {at_500} bytes at cycle 500 to {at_end} at cycle {cycles}"
        );
    }
}
