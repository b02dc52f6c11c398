//! Where the large fixed-capacity arrays of `Model`, `Data` and `ModelBuilder` live.
//!
//! With feature `alloc` (implied by `std`) each is boxed once when its owner is made, so a
//! `Data` is a few hundred bytes on the caller's stack whatever [`crate::MAX_NV`] is, and a
//! debug build's deep call chains do not overflow a 2 MiB thread. Without `alloc` the arrays
//! are stored inline, as before (a `no_std` target picks a small capacity). Nothing is
//! allocated after construction: the algorithms only index into these arrays.

use core::ops::{Deref, DerefMut};

/// A value stored on the heap (feature `alloc`) or inline.
#[derive(Clone, PartialEq)]
pub(crate) struct Store<T>(
    #[cfg(feature = "alloc")] alloc::boxed::Box<T>,
    #[cfg(not(feature = "alloc"))] T,
);

impl<T> Store<T> {
    /// Store `value`.
    #[inline]
    pub(crate) fn new(value: T) -> Self {
        #[cfg(feature = "alloc")]
        {
            Store(alloc::boxed::Box::new(value))
        }
        #[cfg(not(feature = "alloc"))]
        {
            Store(value)
        }
    }
}

impl<T> Deref for Store<T> {
    type Target = T;
    #[inline(always)]
    fn deref(&self) -> &T {
        &self.0
    }
}

impl<T> DerefMut for Store<T> {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut T {
        &mut self.0
    }
}
