//! Izhikevich populations and dopamine-modulated STDP: a pure, deterministic spiking-network engine.
