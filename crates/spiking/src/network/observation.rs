//! What can be read back: time, dopamine, spike counts, weights,
//! eligibilities, traces, membranes, group mean weights, the raster.

use super::Network;
use crate::InputError;
use crate::engine::flush;
use crate::observe::{
    GroupCount, GroupCounts, GroupId, GroupWeight, PopulationId, ProjectionId, Raster,
};

impl Network {
    /// Simulated time: the number of steps done (ms).
    pub fn time_ms(&self) -> u64 {
        self.t
    }

    /// Dopamine level now.
    pub fn dopamine(&self) -> f64 {
        self.da
    }

    /// [`Network::take_group_spike_counts`] without the names: each
    /// group's count, in network group order, into `out` (its old content
    /// replaced, its storage reused); returns the simulated ms covered.
    pub fn take_group_spike_counts_into(&mut self, out: &mut Vec<u64>) -> u64 {
        out.clear();
        out.extend_from_slice(&self.counts);
        let window = self.t - self.counts_since;
        self.counts.fill(0);
        self.counts_since = self.t;
        window
    }

    /// Spikes per group since the previous take (or since start-up).
    pub fn take_group_spike_counts(&mut self) -> GroupCounts {
        let mut counts = Vec::with_capacity(self.groups.len());
        let window_ms = self.take_group_spike_counts_into(&mut counts);
        let groups = self
            .groups
            .iter()
            .zip(counts)
            .enumerate()
            .map(|(g, (info, spikes))| GroupCount {
                group: GroupId(g as u16),
                name: info.name.clone(),
                spikes,
            })
            .collect();
        GroupCounts { window_ms, groups }
    }

    /// Current weights of a projection, row-major pre × post (0 where no
    /// synapse exists).
    pub fn weights(&self, p: ProjectionId) -> Result<Vec<f64>, InputError> {
        Ok(self.proj_ref(p)?.engine.get().weights())
    }

    /// Current eligibilities of a projection, row-major pre × post.
    pub fn eligibility(&self, p: ProjectionId) -> Result<Vec<f64>, InputError> {
        Ok(self.proj_ref(p)?.engine.get().eligibility())
    }

    /// Which synapses exist, row-major pre × post; `None` when all-to-all.
    pub fn connections(&self, p: ProjectionId) -> Result<Option<&[bool]>, InputError> {
        Ok(self.proj_ref(p)?.exists.as_deref())
    }

    /// STDP traces of a population's neurons (after the last step's decay).
    pub fn traces(&self, p: PopulationId) -> Result<Vec<f64>, InputError> {
        let pi = self.pop_index(p)?;
        let td = self.cfg.plasticity.trace_decay_per_ms;
        Ok(self.traces[pi][..self.pops[pi].n]
            .iter()
            .map(|&x| flush(x * td))
            .collect())
    }

    /// Membrane potentials v and recovery variables u of a population.
    pub fn membrane(&self, p: PopulationId) -> Result<(&[f64], &[f64]), InputError> {
        let pi = self.pop_index(p)?;
        Ok((&self.pops[pi].v, &self.pops[pi].u))
    }

    /// Mean weight for every (pre group, post group) pair of every
    /// projection, projections in name order, then pre groups, then post
    /// groups: with the paper's network, the 8 curves of Figure 9 / Table 3.
    /// Does not change the network.
    pub fn group_mean_weights(&self) -> Vec<GroupWeight> {
        let mut out = Vec::new();
        for (q, pr) in self.projs.iter().enumerate() {
            let w = pr.engine.get().weights();
            let n_post = self.pops[pr.post].n;
            for (gi, pre_g) in self.groups.iter().enumerate() {
                if pre_g.population.index() != pr.pre {
                    continue;
                }
                for (gj, post_g) in self.groups.iter().enumerate() {
                    if post_g.population.index() != pr.post {
                        continue;
                    }
                    let (sum, count) = match &pr.exists {
                        // Eight partial sums, so that the adds do not wait
                        // on each other (and vectorise).
                        None => {
                            let mut acc = [0.0f64; 8];
                            for i in pre_g.range() {
                                let row = &w[i * n_post..][post_g.range()];
                                let (lines, rest) = row.as_chunks::<8>();
                                for line in lines {
                                    for (a, &x) in acc.iter_mut().zip(line) {
                                        *a += x;
                                    }
                                }
                                for (a, &x) in acc.iter_mut().zip(rest) {
                                    *a += x;
                                }
                            }
                            (acc.iter().sum::<f64>(), pre_g.len * post_g.len)
                        }
                        Some(m) => {
                            let (mut sum, mut count) = (0.0, 0usize);
                            for i in pre_g.range() {
                                for j in post_g.range() {
                                    let k = i * n_post + j;
                                    if m[k] {
                                        sum += w[k];
                                        count += 1;
                                    }
                                }
                            }
                            (sum, count)
                        }
                    };
                    out.push(GroupWeight {
                        projection: ProjectionId(q as u16),
                        pre: GroupId(gi as u16),
                        post: GroupId(gj as u16),
                        label: format!("{}->{}", pre_g.name, post_g.name),
                        mean: if count == 0 {
                            f64::NAN
                        } else {
                            sum / count as f64
                        },
                        synapses: count,
                    });
                }
            }
        }
        out
    }

    /// Starts recording spikes into a raster that keeps the newest `cap`
    /// spikes (0 turns recording off). Clears any previous raster.
    pub fn enable_raster(&mut self, cap: usize) {
        self.raster = Raster::with_capacity(cap);
    }

    /// The spike raster.
    pub fn raster(&self) -> &Raster {
        &self.raster
    }

    /// The spike raster, to clear it after reading.
    pub fn raster_mut(&mut self) -> &mut Raster {
        &mut self.raster
    }
}
