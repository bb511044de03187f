//! A ring buffer of samples, newest first: the storage of the measurement filter's window and
//! of the control history.
//!
//! Why not `VecDeque`: the controller FMU copies its state at every communication step (the
//! trial sample of `fmi2GetReal` runs on a copy of the committed state), and
//! `VecDeque::clone_from` copies element by element, a `memcpy` call per 72-byte sample. Here
//! the samples live in one `Vec` used circularly, so a copy is one `memcpy` of the buffer.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A double-ended queue of `Copy` values, indexed from the newest (front) to the oldest
/// (back). Serialized as the sequence of its values, newest first (as a `VecDeque`).
#[derive(Debug)]
pub struct Ring<T> {
    /// The storage; slots outside the `len` values from `head` on (circularly) are spare.
    buf: Vec<T>,
    /// Slot of the newest value.
    head: usize,
    len: usize,
}

impl<T> Default for Ring<T> {
    fn default() -> Self {
        Self {
            buf: Vec::new(),
            head: 0,
            len: 0,
        }
    }
}

impl<T: Copy> Ring<T> {
    /// The number of values.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Slot of the value `i` < `len` places from the newest (no division: head + i < 2·cap).
    fn slot(&self, i: usize) -> usize {
        let s = self.head + i;
        if s >= self.buf.len() {
            s - self.buf.len()
        } else {
            s
        }
    }

    /// The values as two slices, newest first: from the newest to the end of the storage,
    /// then the rest from its start.
    fn as_slices(&self) -> (&[T], &[T]) {
        let end = self.head + self.len;
        if end <= self.buf.len() {
            (&self.buf[self.head..end], &[])
        } else {
            (&self.buf[self.head..], &self.buf[..end - self.buf.len()])
        }
    }

    /// Adds `x` as the newest value.
    pub fn push_front(&mut self, x: T) {
        if self.len == self.buf.len() {
            // Full: into a buffer twice the size, newest first.
            let mut grown = Vec::with_capacity((2 * self.len).max(8));
            grown.extend(self.iter().copied());
            grown.resize(grown.capacity(), x);
            self.buf = grown;
            self.head = 0;
        }
        self.head = if self.head == 0 {
            self.buf.len() - 1
        } else {
            self.head - 1
        };
        self.buf[self.head] = x;
        self.len += 1;
    }

    /// The newest value.
    pub fn front_mut(&mut self) -> Option<&mut T> {
        (self.len > 0).then(|| &mut self.buf[self.head])
    }

    /// The oldest value.
    pub fn back(&self) -> Option<&T> {
        (self.len > 0).then(|| &self.buf[self.slot(self.len - 1)])
    }

    /// Drops the oldest value.
    pub fn pop_back(&mut self) {
        self.len = self.len.saturating_sub(1);
    }

    /// Drops all values (the storage is kept).
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// The values from the newest to the oldest (`.rev()`: oldest first).
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &T> + '_ {
        let (newer, older) = self.as_slices();
        newer.iter().chain(older)
    }
}

impl<T: Copy> Clone for Ring<T> {
    fn clone(&self) -> Self {
        Self {
            buf: self.buf.clone(),
            head: self.head,
            len: self.len,
        }
    }

    /// Into the storage of `self`: a storage of the same size receives the values alone (one
    /// or two copies of contiguous slots, the spare slots left as they are), another one a
    /// copy of the whole storage (no allocation once it is as large).
    fn clone_from(&mut self, source: &Self) {
        if self.buf.len() == source.buf.len() {
            let cap = source.buf.len();
            let end = source.head + source.len;
            if end <= cap {
                self.buf[source.head..end].copy_from_slice(&source.buf[source.head..end]);
            } else {
                self.buf[source.head..].copy_from_slice(&source.buf[source.head..]);
                self.buf[..end - cap].copy_from_slice(&source.buf[..end - cap]);
            }
        } else {
            self.buf.clone_from(&source.buf);
        }
        self.head = source.head;
        self.len = source.len;
    }
}

/// Equal values in the same order (wherever they sit in the storage).
impl<T: Copy + PartialEq> PartialEq for Ring<T> {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.iter().eq(other.iter())
    }
}

impl<T: Copy + Serialize> Serialize for Ring<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

impl<'de, T: Copy + Deserialize<'de>> Deserialize<'de> for Ring<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let buf = Vec::<T>::deserialize(d)?;
        let len = buf.len();
        Ok(Self { buf, head: 0, len })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::VecDeque;

    /// The ring against `VecDeque` (the reference) through pushes that wrap around and grow
    /// the storage, pops, front updates, clears and copies into a larger and a smaller ring.
    #[test]
    fn ring_behaves_as_a_vec_deque() {
        let mut ring = Ring::default();
        let mut reference = VecDeque::new();
        let mut copy = Ring::default();
        for k in 0..500u32 {
            match k % 7 {
                0 | 1 | 3 | 5 => {
                    ring.push_front(k);
                    reference.push_front(k);
                }
                2 | 4 => {
                    ring.pop_back();
                    reference.pop_back();
                }
                _ => {
                    if let (Some(a), Some(b)) = (ring.front_mut(), reference.front_mut()) {
                        *a += 1000;
                        *b += 1000;
                    }
                }
            }
            if k == 300 {
                ring.clear();
                reference.clear();
            }
            assert!(ring.iter().eq(reference.iter()), "at {k}");
            assert!(ring.iter().rev().eq(reference.iter().rev()), "at {k}");
            assert_eq!(ring.back(), reference.back());
            assert_eq!(ring.len(), reference.len());
            copy.clone_from(&ring);
            assert_eq!(copy, ring);
        }
        // Serialized as the VecDeque is (the same FMU-state format), and back.
        let bytes = postcard::to_stdvec(&ring).unwrap();
        assert_eq!(bytes, postcard::to_stdvec(&reference).unwrap());
        let back: Ring<u32> = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(back, ring);
    }
}
