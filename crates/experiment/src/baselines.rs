//! Baselines run on the same scenarios as the spiking brain (filled in by
//! the baselines work).
