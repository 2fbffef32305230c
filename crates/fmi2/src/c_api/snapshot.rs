//! FMU states (fmi2GetFMUstate and friends) and their serialised form, for any model.
//!
//! A snapshot is what determines the instance's future: the FMI state, every parameter, the
//! start and stop times, every input, and the model's own part ([`FmuModel::Saved`]: for
//! TrackVehicle the exact modal state; the solved model is not stored, restoring re-solves it
//! when needed, which is deterministic, so a state serialised in one process continues
//! bit-identically in another).
//!
//! **Serialised format**: a fixed header, then the snapshot through serde in postcard's format
//! (a stable, documented wire format: <https://postcard.jamesmunns.com/wire-format>), then a
//! checksum; the magic and the version are the model's:
//!
//! ```text
//! magic (8 bytes) | format version u32 LE
//! | postcard: instantiation token (string), FMI state (u8), every parameter in table order
//!   (Value), start time f64, stop time Option<f64>, every input in table order (Value),
//!   the model's part (FmuModel::Saved)
//! | CRC-32 (IEEE, zlib's) of everything before it, u32 LE
//! ```
//!
//! Bytes from another model or from another definition of this one (magic, token), an older or
//! newer format (version), a truncated or corrupted blob (length, checksum), and a well-formed
//! blob no instance can have (the parameters and inputs not those of the table, values out of
//! range, FmuModel::check_saved) are refused with a message.

use serde::{Deserialize, Serialize};

use crate::fmu::{Causality, FmiState, FmuModel, ScalarType, Table, Value};

/// Everything that determines an instance's future.
pub struct Snapshot<M: FmuModel> {
    /// The instantiation token of the instance that wrote it: its definition. An instance of
    /// another definition (another configuration, through the same binary) refuses the state,
    /// whether it is restored in memory or deserialised.
    pub token: &'static str,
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
            token: self.token,
            state: self.state,
            parameters: self.parameters.clone(),
            start_time: self.start_time,
            stop_time: self.stop_time,
            inputs: self.inputs.clone(),
            saved: self.saved.clone(),
        }
    }
}

/// The serialised body: the snapshot, token first (checked before the checksum, so that
/// another model's state says so).
#[derive(Serialize, Deserialize)]
#[serde(bound(
    serialize = "S: Serialize",
    deserialize = "S: serde::de::DeserializeOwned"
))]
struct Body<S> {
    token: String,
    /// The FMI state's byte ([`FmiState::from_byte`]).
    state: u8,
    parameters: Vec<Value>,
    start_time: f64,
    stop_time: Option<f64>,
    inputs: Vec<Value>,
    saved: S,
}

/// Magic (8) and format version (4).
const HEADER: usize = 12;
/// The trailing CRC-32.
const CHECKSUM: usize = 4;

/// Whether `values` are those of the rows of `causality` in `table`: as many, of their types,
/// Reals finite (what fmi2SetReal refuses cannot be in a state either).
fn check_values<A: Copy>(
    table: &Table<A>,
    values: &[Value],
    causality: Causality,
) -> Result<(), String> {
    let what = match causality {
        Causality::Input => "input",
        _ => "parameter",
    };
    let rows: Vec<_> = table
        .rows()
        .iter()
        .filter(|v| v.causality == causality)
        .collect();
    if rows.len() != values.len() {
        return Err(format!(
            "the state has {} {what}s, the model {}",
            values.len(),
            rows.len()
        ));
    }
    for (row, value) in rows.iter().zip(values) {
        match (row.ty, value) {
            (ScalarType::Real, Value::Real(x)) if !x.is_finite() => {
                return Err(format!("{what} {} is not finite in the state", row.name));
            }
            (ScalarType::Real, Value::Real(_))
            | (ScalarType::Integer, Value::Integer(_))
            | (ScalarType::Boolean, Value::Boolean(_))
            | (ScalarType::String, Value::String(_)) => {}
            _ => {
                return Err(format!(
                    "{what} {} has the wrong type in the state",
                    row.name
                ))
            }
        }
    }
    Ok(())
}

impl<M: FmuModel> Snapshot<M> {
    pub fn serialize(&self) -> Vec<u8> {
        let body = Body {
            token: self.token.to_string(),
            state: self.state as u8,
            parameters: self.parameters.clone(),
            start_time: self.start_time,
            stop_time: self.stop_time,
            inputs: self.inputs.clone(),
            saved: &self.saved,
        };
        let mut bytes = Vec::with_capacity(2048);
        bytes.extend_from_slice(M::INFO.state_magic);
        bytes.extend_from_slice(&M::INFO.state_version.to_le_bytes());
        // (Serialising into memory fails only for types serde cannot express: none here.)
        let mut bytes = postcard::to_extend(&body, bytes).expect("a serialisable snapshot");
        let sum = crc32fast::hash(&bytes);
        bytes.extend_from_slice(&sum.to_le_bytes());
        bytes
    }

    /// The state serialised in `bytes`, for an instance of `model`'s definition (its token and
    /// table), or why it cannot be one.
    pub fn deserialize(bytes: &[u8], model: &M) -> Result<Snapshot<M>, String> {
        Self::parse(bytes, model).map_err(|why| format!("fmi2DeSerializeFMUstate: {why}"))
    }

    fn parse(bytes: &[u8], model: &M) -> Result<Snapshot<M>, String> {
        let info = &M::INFO;
        if bytes.len() < HEADER + 1 + CHECKSUM {
            return Err(format!(
                "{} bytes are too few for an FMU state",
                bytes.len()
            ));
        }
        if &bytes[..8] != info.state_magic {
            return Err(format!("the bytes are not a {} FMU state", info.identifier));
        }
        let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if version != info.state_version {
            return Err(format!(
                "the state has format version {version}; this FMU reads version {}",
                info.state_version
            ));
        }
        let (content, sum) = bytes.split_at(bytes.len() - CHECKSUM);
        let body = &content[HEADER..];
        let malformed = |e: postcard::Error| format!("the state is malformed ({e})");
        // The token first: another model's state is named as such even if corrupted (a token
        // that cannot be read is a corruption the checksum names).
        let ours = model.token();
        if let Ok((token, _)) = postcard::take_from_bytes::<&str>(body) {
            if token != ours {
                return Err(format!(
                    "the state belongs to another model (token {token}; this FMU is {ours})"
                ));
            }
        }
        if crc32fast::hash(content) != u32::from_le_bytes([sum[0], sum[1], sum[2], sum[3]]) {
            return Err("the checksum does not match: the bytes are corrupted or truncated".into());
        }
        let (body, rest) = postcard::take_from_bytes::<Body<M::Saved>>(body).map_err(malformed)?;
        if !rest.is_empty() {
            return Err("the state has trailing bytes".into());
        }
        let state = FmiState::from_byte(body.state)
            .ok_or_else(|| format!("invalid FMI state {} in the state", body.state))?;
        let table = model.table();
        check_values(table, &body.parameters, Causality::Parameter)?;
        check_values(table, &body.inputs, Causality::Input)?;
        if !body.start_time.is_finite() || body.stop_time.is_some_and(|t| !t.is_finite()) {
            return Err("the start or stop time is not finite".into());
        }
        M::check_saved(state, &body.saved)?;
        Ok(Snapshot {
            token: ours,
            state,
            parameters: body.parameters,
            start_time: body.start_time,
            stop_time: body.stop_time,
            inputs: body.inputs,
            saved: body.saved,
        })
    }
}
