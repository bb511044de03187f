//! Small, stable, dependency-free hashes: FNV-1a (64 and 128 bit). Used for the GUID (a hash
//! of the interface) and for the checksum of serialized FMU states. Not cryptographic: they
//! detect accidents (a changed table, a corrupted or truncated byte string), not attacks.

const FNV64_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV64_PRIME: u64 = 0x0000_0100_0000_01b3;
const FNV128_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV128_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;

/// FNV-1a, 64 bit. `const`, so that a hash of a constant costs nothing at run time.
pub const fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h = FNV64_OFFSET;
    let mut i = 0;
    while i < bytes.len() {
        h = (h ^ bytes[i] as u64).wrapping_mul(FNV64_PRIME);
        i += 1;
    }
    h
}

/// FNV-1a, 128 bit.
pub fn fnv1a128(bytes: &[u8]) -> u128 {
    bytes.iter().fold(FNV128_OFFSET, |h, &b| {
        (h ^ b as u128).wrapping_mul(FNV128_PRIME)
    })
}

/// A 128-bit hash written as a GUID, `{8-4-4-4-12}` lowercase hex.
pub fn guid_of(bytes: &[u8]) -> String {
    let h = format!("{:032x}", fnv1a128(bytes));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The published FNV-1a test vectors (draft-eastlake-fnv, "a" and "foobar").
    #[test]
    fn fnv_test_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
        assert_eq!(fnv1a128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }

    #[test]
    fn guid_format() {
        let g = guid_of(b"x");
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        let parts: Vec<usize> = g[1..37].split('-').map(str::len).collect();
        assert_eq!(parts, [8, 4, 4, 4, 12]);
        assert_ne!(g, guid_of(b"y"));
    }
}
