//! The serialized FMU state: a versioned, self-checking byte format around the postcard
//! encoding of [`Core`].
//!
//! ```text
//! offset  size  content
//! 0       8     magic "ANMLFMU2"
//! 8       4     format version, u32 little endian
//! 12      2     GUID length n, u16 LE
//! 14      n     GUID of the model (a state of another model or interface is refused)
//! 14+n    8     payload length m, u64 LE
//! 22+n    m     payload: postcard(Core<M>)
//! 22+n+m  8     FNV-1a 64 of every byte before it, u64 LE
//! ```
//! Every way bytes can be wrong (foreign, truncated, padded, corrupted, from another model or
//! another format version) is detected before anything is decoded into a live instance.

use super::instance::Core;
use super::state_machine::State;
use crate::hash::fnv1a64;
use crate::FmuModel;

/// First bytes of every serialized state.
pub const MAGIC: &[u8; 8] = b"ANMLFMU2";
/// Bumped whenever the layout or the meaning of the payload changes.
pub const FORMAT_VERSION: u32 = 4;

/// Encodes a state of a model with GUID `guid`.
pub fn serialize<M: FmuModel>(core: &Core<M>, guid: &str) -> Result<Vec<u8>, String> {
    let payload =
        postcard::to_stdvec(core).map_err(|e| format!("cannot encode the FMU state: {e}"))?;
    let guid_len = u16::try_from(guid.len()).map_err(|_| "GUID too long".to_string())?;
    let mut out = Vec::with_capacity(30 + guid.len() + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&guid_len.to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    Ok(out)
}

/// A cursor that refuses to read past the end.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated FMU state: {} bytes, {what} needs {n} more from offset {}",
                    self.bytes.len(),
                    self.at
                )
            })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
}

/// Decodes bytes written by [`serialize`] for the model with GUID `guid`.
pub fn deserialize<M: FmuModel>(bytes: &[u8], guid: &str) -> Result<Core<M>, String> {
    let mut r = Reader { bytes, at: 0 };
    if r.take(8, "the magic number")? != MAGIC {
        return Err("not a serialized animalopter FMU state (wrong magic bytes)".into());
    }
    let version = u32::from_le_bytes(
        r.take(4, "the format version")?
            .try_into()
            .expect("4 bytes"),
    );
    if version != FORMAT_VERSION {
        return Err(format!(
            "FMU state format version {version}; this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let n = u16::from_le_bytes(r.take(2, "the GUID length")?.try_into().expect("2 bytes")) as usize;
    let their_guid = r.take(n, "the GUID")?;
    let m = u64::from_le_bytes(
        r.take(8, "the payload length")?
            .try_into()
            .expect("8 bytes"),
    );
    let m = usize::try_from(m).map_err(|_| format!("payload length {m} is absurd"))?;
    let payload = r.take(m, "the payload")?;
    let checked = r.at;
    let sum = u64::from_le_bytes(r.take(8, "the checksum")?.try_into().expect("8 bytes"));
    if r.at != bytes.len() {
        return Err(format!(
            "{} unexpected bytes after the FMU state",
            bytes.len() - r.at
        ));
    }
    if sum != fnv1a64(&bytes[..checked]) {
        return Err("corrupt FMU state: checksum mismatch".into());
    }
    if their_guid != guid.as_bytes() {
        return Err(format!(
            "the FMU state belongs to GUID {}, this FMU is {guid}",
            String::from_utf8_lossy(their_guid)
        ));
    }
    let (core, rest): (Core<M>, &[u8]) = postcard::take_from_bytes(payload)
        .map_err(|e| format!("cannot decode the FMU state: {e}"))?;
    if !rest.is_empty() {
        return Err("FMU state payload has trailing bytes".into());
    }
    let table = &M::variables().variables;
    if core.values.0.len() != table.len()
        || !core
            .values
            .0
            .iter()
            .zip(table)
            .all(|(v, var)| v.fits(var.ty))
    {
        return Err("FMU state does not match the variable table".into());
    }
    if matches!(
        core.state,
        State::StartAndEnd | State::StepInProgress | State::Fatal
    ) {
        return Err(format!(
            "FMU state in the impossible state {:?}",
            core.state
        ));
    }
    Ok(core)
}
