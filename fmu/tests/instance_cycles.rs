//! Many instances and many loads of the library (issue 17): 200 load/unload cycles, then 1 000
//! instantiate/initialize/free cycles with the resident memory flat (within 5 %) from cycle 100 to
//! 1 000: the highest resident set of cycles 901–1 000 at most 5 % above the highest of cycles 100–199.
//! Alone in its test binary so that the memory is this test's. scripts/robustness.sh runs the same binary under valgrind memcheck (`PLUNGE_CYCLES` and
//! `PLUNGE_LOAD_CYCLES` set the counts).
//!
//! How the resident set is read: with glibc's mmap threshold fixed at its default 128 kB
//! (`mallopt(M_MMAP_THRESHOLD)`) and after `malloc_trim(0)`, the highest over a hundred cycles.
//! Left to itself glibc raises the threshold to the largest block freed so far, and the blocks of
//! a stepped instance then stay in the heap as free memory for a few cycles: readings jumped by
//! 0.4–2 MB (+7 % to +35 % of 6.3 MB) one to four cycles after every stepped cycle, with no leak
//! (valgrind finds none, scripts/robustness.sh), and the test failed on a clean CI run. With the
//! threshold fixed and the free memory given back, what is read is what the process holds: the
//! file-mapped part steady at 5.1 MB, the anonymous part 0.80 → 0.85 MB from cycle 100 to 1 000
//! (allocator caches filling, slower and slower: 1.17 MB after 4 000 cycles).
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

extern "C" {
    /// glibc (malloc.h): sets one of the allocator's parameters; returns 1 on success.
    fn mallopt(param: std::ffi::c_int, value: std::ffi::c_int) -> std::ffi::c_int;
    /// glibc (malloc.h): gives the free memory of every arena back to the system.
    fn malloc_trim(pad: usize) -> std::ffi::c_int;
}

/// glibc's M_MMAP_THRESHOLD (malloc.h).
const M_MMAP_THRESHOLD: std::ffi::c_int = -3;

/// Resident set once the allocator has given its free memory back.
fn trimmed_resident_bytes() -> u64 {
    // SAFETY: malloc_trim takes a size and works only on the allocator's own free lists.
    unsafe { malloc_trim(0) };
    resident_bytes()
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
    // SAFETY: sets an allocator parameter; no allocation is in flight in this thread. Setting it
    // also switches off glibc's dynamic threshold (see the module docs).
    assert_eq!(unsafe { mallopt(M_MMAP_THRESHOLD, 128 * 1024) }, 1);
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
        let r = trimmed_resident_bytes();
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
