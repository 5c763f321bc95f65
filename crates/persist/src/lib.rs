//! Atomic, checksummed, versioned files and checkpoint rotation, so that nothing learned is lost.
