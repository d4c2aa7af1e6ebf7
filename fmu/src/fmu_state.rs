//! A saved instance state (`fmi2FMUstate`) and its byte form (`fmi2SerializeFMUstate`).
//!
//! A snapshot holds everything a step depends on: the call-sequence state, every variable's value (and
//! which ones the master set), the communication clock, and the simulation's scene and evolving state.
//! Restoring it and stepping with the same inputs reproduces the same outputs bit for bit.
//!
//! Byte form: the magic `plungeFS`, a format version (u32), the payload length (u64), an FNV-1a 64
//! checksum (u64) of the version, the length and the payload, all little-endian, then the payload
//! (bincode). The header keeps this layout in every format version, so a blob is told apart as:
//! truncated (shorter than its header says), damaged (checksum mismatch), written by another build
//! (intact, but another format version or GUID), and each refusal says which. Format 1 (before issue
//! 17) had the checksum over the payload alone; such a blob is recognised as another build's.

use crate::communication_clock::CommunicationClock;
use crate::fmu_error::FmuError;
use crate::model_description;
use crate::state_machine::MachineState;
use crate::value_store::ValueStore;
use plunge_core::{Scene, SimulationState};
use serde::{Deserialize, Serialize};

const MAGIC: &[u8; 8] = b"plungeFS";
const FORMAT_VERSION: u32 = 2;
const HEADER_LEN: usize = 8 + 4 + 8 + 8;

/// The simulation part of a snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationSnapshot {
    pub scene: Scene,
    pub state: SimulationState,
}

/// A saved instance state.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub machine_state: MachineState,
    pub store: ValueStore,
    pub clock: CommunicationClock,
    pub simulation: Option<SimulationSnapshot>,
}

/// The payload as written: the scene as TOML text (its serde form skips absent sections, which bincode
/// cannot read back), the GUID so that a blob from another build is refused.
#[derive(Serialize, Deserialize)]
struct Payload {
    guid: String,
    machine_state: u32,
    store: ValueStore,
    clock: CommunicationClock,
    scene_toml: Option<String>,
    simulation_state: Option<SimulationState>,
}

impl Snapshot {
    /// The byte form.
    pub fn to_bytes(&self) -> Vec<u8> {
        let payload = Payload {
            guid: model_description::guid(),
            machine_state: self.machine_state.bit(),
            store: self.store.clone(),
            clock: self.clock,
            scene_toml: self.simulation.as_ref().map(|s| s.scene.to_toml()),
            simulation_state: self.simulation.as_ref().map(|s| s.state.clone()),
        };
        let body = bincode::serialize(&payload).expect("a snapshot always serialises");
        let mut bytes = Vec::with_capacity(HEADER_LEN + body.len());
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
        let checksum = checksum(&bytes[8..20], &body);
        bytes.extend_from_slice(&checksum.to_le_bytes());
        bytes.extend_from_slice(&body);
        bytes
    }

    /// Reads the byte form, checking magic, length, checksum, version, GUID and the table's shape.
    pub fn from_bytes(bytes: &[u8]) -> Result<Snapshot, FmuError> {
        let bad = |why: String| FmuError::new(format!("serialized FMU state refused: {why}"));
        if bytes.len() < HEADER_LEN {
            return Err(bad(format!(
                "{} bytes, shorter than the {HEADER_LEN}-byte header: truncated, or no FMU state",
                bytes.len()
            )));
        }
        if &bytes[0..8] != MAGIC {
            return Err(bad(
                "it does not start with the plunge state marker `plungeFS`: not a state of this FMU, or \
                 damaged in its first bytes"
                    .into(),
            ));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        let length = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let stored = u64::from_le_bytes(bytes[20..28].try_into().expect("8 bytes"));
        let body = &bytes[HEADER_LEN..];
        if length != body.len() as u64 {
            return Err(bad(format!(
                "the header announces {length} payload bytes, {} are given: truncated or damaged",
                body.len()
            )));
        }
        if checksum(&bytes[8..20], body) != stored {
            if version == 1 && fnv1a_64(body) == stored {
                return Err(bad(format!(
                    "it was written by another build of plunge (format version 1, this FMU reads \
                     {FORMAT_VERSION}); the bytes are intact"
                )));
            }
            return Err(bad(
                "checksum mismatch: the bytes were damaged (altered or cut) after they were written"
                    .into(),
            ));
        }
        if version != FORMAT_VERSION {
            return Err(bad(format!(
                "it was written by another build of plunge (format version {version}, this FMU reads \
                 {FORMAT_VERSION}); the bytes are intact"
            )));
        }
        let payload: Payload = bincode::deserialize(body).map_err(|e| {
            bad(format!(
                "unreadable payload (intact bytes, same format version): {e}"
            ))
        })?;
        if payload.guid != model_description::guid() {
            return Err(bad(format!(
                "it was written by another build of plunge (GUID {}, this one is {}); the bytes are intact",
                payload.guid,
                model_description::guid()
            )));
        }
        if !payload.store.matches_table() {
            return Err(bad(
                "its variables do not match this FMU's table, or hold a value that is not finite"
                    .into(),
            ));
        }
        let machine_state = MachineState::from_bit(payload.machine_state)
            .filter(|s| SAVABLE_STATES.contains(s))
            .ok_or_else(|| bad(format!("unknown instance state {}", payload.machine_state)))?;
        let simulation = match (payload.scene_toml, payload.simulation_state) {
            (Some(text), Some(state)) => {
                let scene = Scene::from_toml(&text).map_err(|e| bad(format!("its scene: {e}")))?;
                if !is_finite(&state) {
                    return Err(bad(
                        "its simulation state holds a value that is not finite".into()
                    ));
                }
                Some(SimulationSnapshot { scene, state })
            }
            (None, None) => None,
            _ => return Err(bad("scene and simulation state must come together".into())),
        };
        if simulation.is_none()
            != matches!(
                machine_state,
                MachineState::Instantiated | MachineState::InitializationMode
            )
        {
            return Err(bad(format!(
                "a state saved in `{machine_state}` must {}carry a simulation",
                if simulation.is_none() { "" } else { "not " }
            )));
        }
        Ok(Snapshot {
            machine_state,
            store: payload.store,
            clock: payload.clock,
            simulation,
        })
    }
}

/// The states a snapshot can be taken in (the error state is not saved: a snapshot taken there records
/// the last state before the error).
pub const SAVABLE_STATES: [MachineState; 5] = [
    MachineState::Instantiated,
    MachineState::InitializationMode,
    MachineState::StepComplete,
    MachineState::StepFailed,
    MachineState::Terminated,
];

/// Refuses a decoded state that does not fit the layout its scene gives (`fresh`, the state at t = 0):
/// the particles' kinds, layers and walls, the fixed wall particles and the body's shape must be the
/// same, and every particle and the body inside the region the neighbour search can grid. Intact bytes
/// written by this FMU always fit; this catches damage that a checksum cannot see.
///
/// `highest` is the highest centre a body may have (`plunge_core::scene::highest_body_centre`), the
/// upper bound of the region for the particles too.
pub fn check_fits_layout(
    state: &SimulationState,
    fresh: &SimulationState,
    highest: f64,
) -> Result<(), FmuError> {
    let bad = |why: &str| {
        Err(FmuError::new(format!(
            "serialized FMU state refused: {why} (the bytes are intact but were not written by this FMU as they are)"
        )))
    };
    let (p, q) = (&state.particles, &fresh.particles);
    if p.len() != q.len()
        || p.fluid_count != q.fluid_count
        || p.body_start != q.body_start
        || p.kind != q.kind
        || p.layer != q.layer
        || p.wall_side != q.wall_side
    {
        return bad("its particles are not laid out as its scene lays them out");
    }
    let walls = p.fluid_count..p.body_start;
    if p.position[walls.clone()] != q.position[walls.clone()]
        || p.normal[walls.clone()] != q.normal[walls]
    {
        return bad("its wall particles are not where its scene puts them");
    }
    match (&state.body, &fresh.body) {
        (Some(b), Some(f)) => {
            if b.radius != f.radius
                || b.mass != f.mass
                || b.inertia != f.inertia
                || b.offsets != f.offsets
            {
                return bad("its body is not the body of its scene");
            }
            let k = b.kinematics.as_ref();
            let kinematics_finite = k.is_none_or(|k| {
                k.t0.is_finite()
                    && [k.position, k.velocity, k.acceleration]
                        .iter()
                        .all(|v| v.x.is_finite() && v.y.is_finite())
            });
            if !kinematics_finite {
                return bad("its body's kinematics are not finite");
            }
        }
        (None, None) => {}
        _ => return bad("its body is not the body of its scene"),
    }
    let (lo, hi) = bounding_box(&q.position);
    let margin = (hi - lo).norm();
    let inside = |v: &nalgebra::Vector2<f64>| {
        v.x >= lo.x - margin
            && v.x <= hi.x + margin
            && v.y >= lo.y - margin
            && v.y <= highest.max(hi.y) + margin
    };
    if !p.position.iter().all(inside) || !state.body.as_ref().is_none_or(|b| inside(&b.center)) {
        return bad("it has particles far outside the basin");
    }
    if !(state.time >= 0.0 && state.last_dt >= 0.0) {
        return bad("its clock runs backwards");
    }
    Ok(())
}

fn bounding_box(
    points: &[nalgebra::Vector2<f64>],
) -> (nalgebra::Vector2<f64>, nalgebra::Vector2<f64>) {
    points.iter().fold(
        (
            nalgebra::Vector2::repeat(f64::INFINITY),
            nalgebra::Vector2::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

/// Whether every number a step reads from `state` is finite (a state this FMU saved always is).
fn is_finite(state: &SimulationState) -> bool {
    let vectors =
        |v: &[nalgebra::Vector2<f64>]| v.iter().all(|x| x.x.is_finite() && x.y.is_finite());
    let numbers = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let p = &state.particles;
    let load = &state.body_load;
    numbers(&[
        state.time,
        state.max_acceleration,
        state.last_dt,
        load.torque,
    ]) && vectors(&[load.pressure, load.viscous, load.pressure_pairwise])
        && vectors(&p.position)
        && vectors(&p.velocity)
        && vectors(&p.normal)
        && numbers(&p.pressure)
        && vectors(&state.pressure_gradient)
        && numbers(&state.response_x)
        && numbers(&state.response_y)
        && state.body.as_ref().is_none_or(|b| {
            numbers(&[
                b.radius,
                b.mass,
                b.inertia,
                b.angle,
                b.angular_velocity,
                b.angular_acceleration,
            ]) && vectors(&[b.center, b.velocity, b.acceleration])
                && vectors(&b.offsets)
                && numbers(&b.added_mass.concat())
        })
}

/// The checksum of the byte form: FNV-1a 64 over the version and length fields, then the payload.
fn checksum(version_and_length: &[u8], payload: &[u8]) -> u64 {
    fnv1a_64_from(fnv1a_64(version_and_length), payload)
}

/// FNV-1a, 64 bits.
fn fnv1a_64(bytes: &[u8]) -> u64 {
    fnv1a_64_from(0xcbf29ce484222325, bytes)
}

/// FNV-1a, 64 bits, continued from `hash`.
fn fnv1a_64_from(hash: u64, bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(hash, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x100000001b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot() -> Snapshot {
        Snapshot {
            machine_state: MachineState::Instantiated,
            store: ValueStore::new(),
            clock: CommunicationClock::starting_at(0.25, None),
            simulation: None,
        }
    }

    #[test]
    fn bytes_round_trip() {
        let s = snapshot();
        assert_eq!(Snapshot::from_bytes(&s.to_bytes()).unwrap(), s);
    }

    #[test]
    fn a_flipped_bit_anywhere_is_refused() {
        let bytes = snapshot().to_bytes();
        for k in (0..bytes.len()).step_by(7) {
            let mut bad = bytes.clone();
            bad[k] ^= 0x10;
            assert!(Snapshot::from_bytes(&bad).is_err(), "byte {k}");
        }
    }

    #[test]
    fn a_state_of_another_build_is_told_apart_from_a_damaged_one() {
        let bytes = snapshot().to_bytes();
        let refusal = |b: &[u8]| Snapshot::from_bytes(b).unwrap_err().message;
        // Format 1 (before issue 17): the checksum over the payload alone.
        let mut v1 = bytes.clone();
        v1[8..12].copy_from_slice(&1u32.to_le_bytes());
        let sum = fnv1a_64(&v1[HEADER_LEN..]);
        v1[20..28].copy_from_slice(&sum.to_le_bytes());
        let m = refusal(&v1);
        assert!(
            m.contains("another build") && m.contains("format version 1"),
            "{m}"
        );
        // A later format, intact.
        let mut v3 = bytes.clone();
        v3[8..12].copy_from_slice(&3u32.to_le_bytes());
        let sum = checksum(&v3[8..20], &v3[HEADER_LEN..]);
        v3[20..28].copy_from_slice(&sum.to_le_bytes());
        let m = refusal(&v3);
        assert!(
            m.contains("another build") && m.contains("format version 3"),
            "{m}"
        );
        // The version field damaged is damage, not another build.
        let mut hit = bytes.clone();
        hit[9] ^= 4;
        let m = refusal(&hit);
        assert!(m.contains("damaged") && !m.contains("another build"), "{m}");
    }

    #[test]
    fn a_non_finite_value_in_an_intact_blob_is_refused() {
        let mut s = snapshot();
        s.store
            .publish_real(crate::variables::Var::ForceY, f64::NAN);
        let m = Snapshot::from_bytes(&s.to_bytes()).unwrap_err().message;
        assert!(m.contains("not finite"), "{m}");
    }

    #[test]
    fn truncation_and_garbage_are_refused() {
        let bytes = snapshot().to_bytes();
        assert!(Snapshot::from_bytes(&bytes[..bytes.len() - 1]).is_err());
        assert!(Snapshot::from_bytes(&bytes[..10]).is_err());
        assert!(Snapshot::from_bytes(&[]).is_err());
        assert!(Snapshot::from_bytes(&[0xAB; 100]).is_err());
    }
}
