//! The per-step loop, compiled per instruction set.

use super::{Learning, Network};
use crate::config::TraceMode;
use crate::engine::{Side, flush};
use crate::neuron::{Cells, Input, population_step};
use crate::observe::{NeuronId, PopulationId, RasterSpike};
use crate::simd::per_isa;

impl Network {
    /// Advances the network by one 1 ms step (see the crate documentation
    /// for the order) and returns the neurons that fired in it, population
    /// by population, ascending.
    pub fn step(&mut self) -> &[NeuronId] {
        step(self);
        &self.spikes
    }

    /// The step itself; compiled once per instruction set (the same IEEE
    /// operations on every path, so the same bits).
    #[inline(always)]
    fn step_inner(&mut self) {
        let t = self.t;
        let Network {
            cfg,
            pops,
            traces,
            syn,
            fired,
            projs,
            spikes,
            counts,
            raster,
            ..
        } = self;
        spikes.clear();
        // (8 of the previous step: trace decay) and 1-3: input currents,
        // neuron update, spikes, in one pass per population.
        let td = cfg.plasticity.trace_decay_per_ms;
        for (p, pop) in pops.iter_mut().enumerate() {
            let n = pop.n;
            if pop.noisy {
                pop.rng.fill(&mut pop.z);
            }
            let f = &mut fired[p];
            f.clear();
            population_step(
                Cells {
                    v: &mut pop.v,
                    u: &mut pop.u,
                    syn: &mut syn[p][..n],
                    trace: &mut traces[p][..n],
                },
                Input {
                    drive: &pop.drive,
                    mean: &pop.noise_mean,
                    std: &pop.noise_std,
                    z: if pop.noisy { Some(&pop.z[..n]) } else { None },
                },
                td,
                &pop.params,
                &mut pop.fired_mask,
                f,
            );
            for &k in &pop.forced {
                let ku = k as usize;
                if let Err(pos) = f.binary_search(&k) {
                    f.insert(pos, k);
                    pop.v[ku] = pop.params.c;
                    pop.u[ku] += pop.params.d;
                }
                pop.forced_flag[ku] = false;
            }
            pop.forced.clear();
        }
        // 4-5. pairing (traces before this step's spikes), transmission.
        for pr in projs.iter_mut() {
            pr.engine.get_mut().pair_and_transmit(
                t,
                Side {
                    fired: &fired[pr.pre],
                    trace: &traces[pr.pre],
                },
                Side {
                    fired: &fired[pr.post],
                    trace: &traces[pr.post],
                },
                &mut syn[pr.post],
            );
        }
        // 6. traces of the neurons that fired.
        let set = cfg.plasticity.trace_on_spike == TraceMode::Set;
        for (p, f) in fired.iter().enumerate() {
            let tr = &mut traces[p];
            for &k in f {
                let x = &mut tr[k as usize];
                *x = if set { 1.0 } else { *x + 1.0 };
            }
        }
        // 7. weight update.
        if t.is_multiple_of(cfg.plasticity.update_period_ms as u64) {
            let inc = match self.learning {
                Learning::On { rate } => Some(rate * self.da),
                Learning::Frozen => None,
            };
            for pr in projs.iter_mut() {
                pr.engine.get_mut().update(t, inc);
            }
        }
        // 8. decays (the traces' decay is done at the start of the next
        // step, fused with the neuron update: equivalent, nothing reads them
        // in between; `traces()` applies it).
        self.da = flush(self.da * cfg.dopamine.decay_per_ms);
        // 9. observation.
        for (p, f) in fired.iter().enumerate() {
            let pop = &pops[p];
            for &k in f {
                let id = NeuronId {
                    population: PopulationId(p as u16),
                    index: k,
                };
                spikes.push(id);
                counts[pop.group_of[k as usize] as usize] += 1;
                raster.push(RasterSpike {
                    time_ms: t + 1,
                    neuron: id,
                });
            }
        }
        self.t = t + 1;
    }

    /// Runs `ms` steps (spikes are counted per group and recorded in the
    /// raster as usual).
    pub fn run(&mut self, ms: u32) {
        for _ in 0..ms {
            self.step();
        }
    }
}

per_isa! {
    avx512 ["avx512f"] avx2 ["avx2"]
    /// [`Network::step_inner`] on the best instruction set the CPU has.
    fn step(net: &mut Network)
    |V| { net.step_inner() }
}
