//! Many instances and many loads of the library (issue 17): 200 load/unload cycles, then 1 000
//! instantiate/initialize/free cycles with the resident memory flat (within 5 %) from cycle 100 to
//! 1 000: the highest resident set of cycles 901–1 000 at most 5 % above the highest of cycles 100–199.
//! Alone in its test binary so that the memory is this test's. scripts/robustness.sh runs the same binary under valgrind memcheck (`PLUNGE_CYCLES` and
//! `PLUNGE_LOAD_CYCLES` set the counts).
//!
//! Why the highest over a hundred cycles, not the value at one cycle: the resident set toggles between
//! levels about 1.1 MB apart from one cycle to the next (anonymous memory 1.0 / 2.2 / 3.2 MB, the mapped
//! files steady at 5.1 MB; in either direction, with `malloc_trim(0)` as well: thread stacks and
//! allocator caches that the next instance may or may not reuse). Compared at single cycles, runs gave
//! −27 % to +41 % with no leak (valgrind finds none, scripts/robustness.sh); the highest level over a
//! window is steady, and a leak raises it.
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
    // Lowest and highest resident set over cycles 100–199 and over the last hundred.
    let mut early = (u64::MAX, 0);
    let mut late = (u64::MAX, 0);
    for k in 1..=cycles {
        cycle(&fmu, &uri, k);
        let window = if (100..200).contains(&k) {
            &mut early
        } else if k + 100 > cycles && k >= 200 {
            &mut late
        } else {
            continue;
        };
        let r = resident_bytes();
        *window = (window.0.min(r), window.1.max(r));
    }
    let mb = |b: u64| b as f64 / 1e6;
    println!(
        "{loads} load/unload cycles, {cycles} instance cycles; resident memory {:.1}–{:.1} MB over \
         cycles 100–199, {:.1}–{:.1} MB over the last 100 (highest {:+.2} %)",
        mb(early.0),
        mb(early.1),
        mb(late.0),
        mb(late.1),
        100.0 * (late.1 as f64 / early.1 as f64 - 1.0)
    );
    if cycles >= 1000 {
        assert!(
            (late.1 as f64) <= 1.05 * early.1 as f64,
            "resident memory grew: highest {} bytes over cycles 100–199, {} over the last 100",
            early.1,
            late.1
        );
    }
}
