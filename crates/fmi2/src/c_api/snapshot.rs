//! FMU states (fmi2GetFMUstate and friends) and their serialised form, for any model.
//!
//! A snapshot is what determines the instance's future: the FMI state, every parameter, the
//! start and stop times, every input, and the model's own part ([`FmuModel::Saved`]: for
//! TrackVehicle the exact modal state; the solved model is not stored, restoring re-solves it
//! when needed, which is deterministic, so a state serialised in one process continues
//! bit-identically in another).
//!
//! **Serialised format** (little-endian); the magic and the version are the model's:
//!
//! ```text
//! magic (8) | format version u32 | token length u16 | instantiation token
//! | FMI state u8 | every parameter in table order (Real f64, Integer i32, Boolean u8)
//! | start time f64 | stop-time flag u8, stop time f64
//! | every input in table order (as the parameters)
//! | the model's part (FmuModel::write_saved)
//! | FNV-1a 64 checksum of everything before it, u64
//! ```
//!
//! Bytes from another model (magic, token), an older or newer format (version), a truncated or
//! corrupted blob (length, checksum, values) are refused with a message.

use crate::fmu::bytes::fnv1a64;
use crate::fmu::{Causality, FmiState, FmuModel, StateReader, StateWriter, Value};

/// Everything that determines an instance's future.
pub struct Snapshot<M: FmuModel> {
    pub state: FmiState,
    /// Every parameter, in table order.
    pub parameters: Vec<Value>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Every input, in table order.
    pub inputs: Vec<Value>,
    pub saved: M::Saved,
}

impl<M: FmuModel> Clone for Snapshot<M> {
    fn clone(&self) -> Self {
        Snapshot {
            state: self.state,
            parameters: self.parameters.clone(),
            start_time: self.start_time,
            stop_time: self.stop_time,
            inputs: self.inputs.clone(),
            saved: self.saved.clone(),
        }
    }
}

fn write_value(w: &mut StateWriter, v: Value) {
    match v {
        Value::Real(x) => w.f64(x),
        Value::Integer(n) => w.i32(n),
        Value::Boolean(b) => w.bool(b),
    }
}

/// The values of the rows of `causality`, as written by [`write_value`]; Reals must be finite
/// (what fmi2SetReal refuses cannot be in a state either).
fn read_values<M: FmuModel>(
    r: &mut StateReader,
    causality: Causality,
) -> Result<Vec<Value>, String> {
    let mut values = Vec::new();
    for v in M::table()
        .rows()
        .iter()
        .filter(|v| v.causality == causality)
    {
        values.push(match v.ty {
            crate::fmu::ScalarType::Real => {
                let x = r.f64().map_err(|e| e.to_string())?;
                if !x.is_finite() {
                    return Err(format!(
                        "{} {} is not finite in the state",
                        match causality {
                            Causality::Input => "input",
                            _ => "parameter",
                        },
                        v.name
                    ));
                }
                Value::Real(x)
            }
            crate::fmu::ScalarType::Integer => Value::Integer(r.i32().map_err(|e| e.to_string())?),
            crate::fmu::ScalarType::Boolean => {
                Value::Boolean(r.bool(v.name).map_err(|e| e.to_string())?)
            }
        });
    }
    Ok(values)
}

impl<M: FmuModel> Snapshot<M> {
    pub fn serialize(&self) -> Vec<u8> {
        let token = M::token().as_bytes();
        let mut w = StateWriter::new();
        w.bytes(M::INFO.state_magic);
        w.u32(M::INFO.state_version);
        w.u16(token.len() as u16);
        w.bytes(token);
        w.u8(self.state as u8);
        for v in &self.parameters {
            write_value(&mut w, *v);
        }
        w.f64(self.start_time);
        w.bool(self.stop_time.is_some());
        w.f64(self.stop_time.unwrap_or(0.0));
        for v in &self.inputs {
            write_value(&mut w, *v);
        }
        M::write_saved(&self.saved, &mut w);
        let sum = fnv1a64(w.as_slice());
        w.u64(sum);
        w.into_bytes()
    }

    pub fn deserialize(bytes: &[u8]) -> Result<Snapshot<M>, String> {
        Self::parse(bytes).map_err(|why| format!("fmi2DeSerializeFMUstate: {why}"))
    }

    fn parse(bytes: &[u8]) -> Result<Snapshot<M>, String> {
        let info = &M::INFO;
        if bytes.len() < 8 + 4 + 2 + 8 {
            return Err(format!(
                "{} bytes are too few for an FMU state",
                bytes.len()
            ));
        }
        if &bytes[..8] != info.state_magic {
            return Err(format!("the bytes are not a {} FMU state", info.identifier));
        }
        let body_len = bytes.len() - 8;
        let mut r = StateReader::new(bytes, 8, body_len);
        let e = |e: crate::fmu::StateError| e.to_string();
        let version = r.u32().map_err(e)?;
        if version != info.state_version {
            return Err(format!(
                "the state has format version {version}; this FMU reads version {}",
                info.state_version
            ));
        }
        let (body, sum) = bytes.split_at(body_len);
        let mut sum_bytes = [0u8; 8];
        sum_bytes.copy_from_slice(sum);
        let token_len = r.u16().map_err(e)? as usize;
        let token = r.take(token_len).map_err(e)?;
        if token != M::token().as_bytes() {
            return Err(format!(
                "the state belongs to another model (token {}; this FMU is {})",
                String::from_utf8_lossy(token),
                M::token()
            ));
        }
        if fnv1a64(body) != u64::from_le_bytes(sum_bytes) {
            return Err("the checksum does not match: the bytes are corrupted or truncated".into());
        }
        let state = FmiState::from_byte(r.u8().map_err(e)?).ok_or("invalid FMI state")?;
        let parameters = read_values::<M>(&mut r, Causality::Parameter)?;
        let start_time = r.f64().map_err(e)?;
        let has_stop = r.bool("stop-time").map_err(e)?;
        let stop = r.f64().map_err(e)?;
        let inputs = read_values::<M>(&mut r, Causality::Input)?;
        let saved = M::read_saved(state, &mut r).map_err(e)?;
        if !r.at_end() {
            return Err("the state has trailing bytes".into());
        }
        if !start_time.is_finite() || (has_stop && !stop.is_finite()) {
            return Err("the start or stop time is not finite".into());
        }
        Ok(Snapshot {
            state,
            parameters,
            start_time,
            stop_time: has_stop.then_some(stop),
            inputs,
            saved,
        })
    }
}
