//! Sizing a stage buffer without allocating: cleared to the default, or kept for overwriting.

/// Makes `buffer` hold `len` elements, every one reset to the default, reusing its allocation.
pub(crate) fn reset_to_default<T: Default + Clone>(buffer: &mut Vec<T>, len: usize) {
    buffer.clear();
    buffer.resize(len, T::default());
}

/// Makes `buffer` hold `len` elements, keeping the old values (no clearing pass): for a stage
/// buffer whose every element the step writes before reading it.
pub(crate) fn size_to_overwrite<T: Default + Clone>(buffer: &mut Vec<T>, len: usize) {
    buffer.resize(len, T::default());
}
