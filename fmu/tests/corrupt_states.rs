//! Damaged serialized states (issue 17): every truncation and thousands of single-byte flips of a state
//! of the coarse scene (dx = 20 mm) are refused with fmi2Error and a message that says the bytes were
//! truncated or damaged; flips that keep the checksum right (the damage a checksum cannot see) are
//! refused or give a state that steps normally, never a panic, never a NaN.

mod common;
use common::*;
use std::ffi::{c_char, c_void};
use std::ptr::null_mut;

const HEADER_LEN: usize = 28;
const H: f64 = 1e-3;

/// The FNV-1a 64 checksum of the byte form (fmu/src/fmu_state.rs: over the version and length fields,
/// then the payload), to write blobs whose damage the checksum cannot see.
fn reseal(bytes: &mut [u8]) {
    let fnv = |hash: u64, data: &[u8]| {
        data.iter()
            .fold(hash, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100000001b3))
    };
    let sum = fnv(fnv(0xcbf29ce484222325, &bytes[8..20]), &bytes[HEADER_LEN..]);
    bytes[20..28].copy_from_slice(&sum.to_le_bytes());
}

fn deserialize_raw(inst: &Instance, bytes: &[u8], size: usize) -> (Status, *mut c_void) {
    let mut s = null_mut();
    // SAFETY: `size` ≤ `bytes.len()` readable bytes, a writable slot.
    let status = unsafe {
        (inst.fmu.f.fmi2DeSerializeFMUstate)(inst.c, bytes.as_ptr() as *const c_char, size, &mut s)
    };
    (status, s)
}

/// The coarse scene after three steps of the entry, and its serialized state.
fn stepped(fmu: &Fmu) -> (Instance<'_>, Vec<u8>) {
    let (_dir, uri) = resources_with_scene("corrupt states", COARSE_SCENE);
    let inst = fmu.instantiate("corrupt", None, &uri);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter(), OK);
    assert_eq!(inst.exit(), OK, "{:#?}", inst.log.take());
    let mut t = 0.0;
    for _ in 0..3 {
        inst.set_inputs(0.5, 0.37 - t, 0.0, -1.0);
        assert_eq!(inst.do_step(t, H), OK, "{:#?}", inst.log.take());
        t += H;
    }
    let (_, saved) = inst.get_state();
    let bytes = inst.serialize(saved);
    inst.log.take();
    (inst, bytes)
}

fn refusal(inst: &Instance) -> String {
    let messages = inst.log.take();
    let errors: Vec<&Message> = messages.iter().filter(|m| m.status == ERROR).collect();
    assert_eq!(errors.len(), 1, "one error message: {messages:#?}");
    assert!(
        !errors[0].text.contains("internal error"),
        "{}",
        errors[0].text
    );
    errors[0].text.clone()
}

#[test]
fn every_truncation_of_a_serialized_state_is_refused_as_truncated() {
    let fmu = Fmu::load();
    let (inst, bytes) = stepped(&fmu);
    for n in 0..bytes.len() {
        let (status, s) = deserialize_raw(&inst, &bytes, n);
        assert_eq!(status, ERROR, "{n} of {} bytes", bytes.len());
        assert!(s.is_null());
        let m = refusal(&inst);
        assert!(m.contains("truncated"), "{n} bytes: {m}");
    }
    println!(
        "{} truncations of a {}-byte state refused",
        bytes.len(),
        bytes.len()
    );
}

#[test]
fn thousands_of_single_byte_flips_are_refused_as_damage() {
    let fmu = Fmu::load();
    let (inst, bytes) = stepped(&fmu);
    let mut rng = Rng(17);
    let flips = 3000;
    for k in 0..flips {
        // The header's 28 bytes one by one, then random positions.
        let at = if k < HEADER_LEN * 8 {
            k / 8
        } else {
            (rng.next() % bytes.len() as u64) as usize
        };
        let mask = if k < HEADER_LEN * 8 {
            1u8 << (k % 8)
        } else {
            (rng.next() % 255 + 1) as u8
        };
        let mut damaged = bytes.clone();
        damaged[at] ^= mask;
        let (status, s) = deserialize_raw(&inst, &damaged, damaged.len());
        assert_eq!(status, ERROR, "byte {at} ^ {mask:#x}");
        assert!(s.is_null());
        let m = refusal(&inst);
        assert!(
            m.contains("damaged") && !m.contains("another build"),
            "byte {at} ^ {mask:#x}: {m}"
        );
    }
    println!(
        "{flips} single-byte flips of a {}-byte state refused",
        bytes.len()
    );
}

#[test]
fn flips_the_checksum_cannot_see_are_refused_or_step_normally() {
    let fmu = Fmu::load();
    let (inst, bytes) = stepped(&fmu);
    let mut rng = Rng(4242);
    let (mut refused, mut restored, mut stepped_ok, mut step_refused) = (0, 0, 0, 0);
    for _ in 0..400 {
        let at = HEADER_LEN + (rng.next() % (bytes.len() - HEADER_LEN) as u64) as usize;
        let mut damaged = bytes.clone();
        damaged[at] ^= (rng.next() % 255 + 1) as u8;
        reseal(&mut damaged);
        let (status, s) = deserialize_raw(&inst, &damaged, damaged.len());
        if status != OK {
            assert_eq!(status, ERROR);
            refusal(&inst);
            refused += 1;
            continue;
        }
        restored += 1;
        assert_eq!(inst.set_state(s), OK, "{:#?}", inst.log.take());
        let mut s = s;
        assert_eq!(inst.free_state(&mut s), OK);
        for v in inst.output_bits().iter().take(OUTPUTS_REAL.len()) {
            assert!(
                f64::from_bits(*v).is_finite(),
                "byte {at}: an output is not finite"
            );
        }
        // Three steps from the restored state, at its own time.
        let mut t = inst_time(&inst);
        for _ in 0..3 {
            let status = inst.do_step(t, H);
            if status == ERROR {
                refusal(&inst);
                step_refused += 1;
                break;
            }
            assert!(status == OK || status == WARNING, "byte {at}: {status}");
            for v in inst.output_bits().iter().take(OUTPUTS_REAL.len()) {
                assert!(
                    f64::from_bits(*v).is_finite(),
                    "byte {at}: an output is not finite"
                );
            }
            stepped_ok += 1;
            t += H;
        }
        inst.log.take();
    }
    println!(
        "400 resealed flips: {refused} refused at deserialization, {restored} restored, \
         {stepped_ok} steps after them fmi2OK/fmi2Warning with finite outputs, {step_refused} refused by a step"
    );
}

/// fmi2LastSuccessfulTime.
fn inst_time(inst: &Instance) -> f64 {
    let mut t = f64::NAN;
    // SAFETY: live instance, writable slot.
    let status = unsafe { (inst.fmu.f.fmi2GetRealStatus)(inst.c, 2, &mut t) };
    assert_eq!(status, OK);
    t
}

#[test]
fn an_intact_state_with_the_body_high_above_the_basin_is_read_back() {
    let fmu = Fmu::load();
    let (inst, _) = stepped(&fmu);
    // 30 m up: legal (under the height the cell grid can span), far outside the basin's own box.
    inst.set_inputs(0.5, 30.0, 0.0, 0.0);
    assert_eq!(inst.do_step(3.0 * H, H), WARNING, "{:#?}", inst.log.take());
    let (_, saved) = inst.get_state();
    let bytes = inst.serialize(saved);
    let (status, s) = deserialize_raw(&inst, &bytes, bytes.len());
    assert_eq!(status, OK, "{:#?}", inst.log.take());
    assert_eq!(inst.set_state(s), OK);
}
