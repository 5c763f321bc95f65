//! Run-time inputs (currents, noise, forced spikes, reward, learning
//! mode) and their checks.

use super::{Learning, MAX_CURRENT, Network, Noise};
use crate::InputError;
use crate::observe::{GroupId, NeuronId, PopulationId};

pub(super) fn check_current(what: impl FnOnce() -> String, x: f64) -> Result<(), InputError> {
    if !x.is_finite() {
        return Err(InputError::NotFinite {
            what: what(),
            value: x,
        });
    }
    if x.abs() > MAX_CURRENT {
        return Err(InputError::OutOfRange {
            what: what(),
            value: x,
            min: -MAX_CURRENT,
            max: MAX_CURRENT,
        });
    }
    Ok(())
}

pub(super) fn check_noise(what: &str, noise: Noise) -> Result<(), InputError> {
    check_current(|| format!("{what} noise mean"), noise.mean)?;
    if !noise.std.is_finite() {
        return Err(InputError::NotFinite {
            what: format!("{what} noise std"),
            value: noise.std,
        });
    }
    if !(0.0..=MAX_CURRENT).contains(&noise.std) {
        return Err(InputError::OutOfRange {
            what: format!("{what} noise std"),
            value: noise.std,
            min: 0.0,
            max: MAX_CURRENT,
        });
    }
    Ok(())
}

pub(super) fn check_rate(mode: Learning) -> Result<(), InputError> {
    if let Learning::On { rate } = mode {
        if !rate.is_finite() {
            return Err(InputError::NotFinite {
                what: "learning rate".into(),
                value: rate,
            });
        }
        if !(0.0..=1e6).contains(&rate) {
            return Err(InputError::OutOfRange {
                what: "learning rate".into(),
                value: rate,
                min: 0.0,
                max: 1e6,
            });
        }
    }
    Ok(())
}

impl Network {
    /// Sets the constant drive of every neuron of group `g`, held until
    /// changed.
    pub fn set_group_current(&mut self, g: GroupId, current: f64) -> Result<(), InputError> {
        let info = self.group_ref(g)?;
        let (p, range) = (info.population.index(), info.range());
        check_current(|| format!("current of group {}", info.name), current)?;
        self.pops[p].drive[range].fill(current);
        Ok(())
    }

    /// Sets the constant drive of each neuron of population `p`
    /// (`currents.len()` = population size), held until changed.
    pub fn set_neuron_currents(
        &mut self,
        p: PopulationId,
        currents: &[f64],
    ) -> Result<(), InputError> {
        let pi = self.pop_index(p)?;
        let pop = &self.pops[pi];
        if currents.len() != pop.n {
            return Err(InputError::Length {
                what: format!("currents of population {}", pop.name),
                expected: pop.n,
                got: currents.len(),
            });
        }
        for (k, &c) in currents.iter().enumerate() {
            check_current(
                || format!("current of neuron {k} of population {}", pop.name),
                c,
            )?;
        }
        self.pops[pi].drive.copy_from_slice(currents);
        Ok(())
    }

    /// Sets the Gaussian noise of every neuron of population `p`.
    pub fn set_noise(&mut self, p: PopulationId, noise: Noise) -> Result<(), InputError> {
        let pi = self.pop_index(p)?;
        check_noise(&format!("population {}", self.pops[pi].name), noise)?;
        let n = self.pops[pi].n;
        self.set_noise_range(pi, 0..n, noise);
        Ok(())
    }

    /// Sets the Gaussian noise of every neuron of group `g`.
    pub fn set_group_noise(&mut self, g: GroupId, noise: Noise) -> Result<(), InputError> {
        let info = self.group_ref(g)?.clone();
        check_noise(&format!("group {}", info.name), noise)?;
        self.set_noise_range(info.population.index(), info.range(), noise);
        Ok(())
    }

    fn set_noise_range(&mut self, pi: usize, r: std::ops::Range<usize>, noise: Noise) {
        let pop = &mut self.pops[pi];
        pop.noise_mean[r.clone()].fill(noise.mean);
        pop.noise_std[r].fill(noise.std);
        pop.noisy = pop.noise_std.iter().any(|&s| s != 0.0);
    }

    /// Makes a neuron spike in the next step whatever its potential (its
    /// state is integrated as usual, then reset as after a spike).
    pub fn force_spike(&mut self, n: NeuronId) -> Result<(), InputError> {
        let pi = self.pop_index(n.population)?;
        let pop = &mut self.pops[pi];
        let k = n.index as usize;
        if k >= pop.n {
            return Err(InputError::UnknownId {
                kind: "neuron",
                id: k,
            });
        }
        if !pop.forced_flag[k] {
            pop.forced_flag[k] = true;
            pop.forced.push(n.index);
        }
        Ok(())
    }

    /// Makes every neuron of group `g` spike in the next step.
    pub fn force_group_spike(&mut self, g: GroupId) -> Result<(), InputError> {
        let info = self.group_ref(g)?.clone();
        for k in info.range() {
            self.force_spike(NeuronId {
                population: info.population,
                index: k as u32,
            })?;
        }
        Ok(())
    }

    /// Reward (r > 0) or punishment (r < 0): `DA ← clamp(DA + r, min, max)`
    /// at once (it counts for the next step's weight update).
    pub fn reward(&mut self, r: f64) -> Result<(), InputError> {
        if !r.is_finite() {
            return Err(InputError::NotFinite {
                what: "reward".into(),
                value: r,
            });
        }
        let d = &self.cfg.dopamine;
        self.da = (self.da + r).max(d.min).min(d.max);
        Ok(())
    }

    /// Switches between learning and frozen weights.
    pub fn set_learning(&mut self, mode: Learning) -> Result<(), InputError> {
        check_rate(mode)?;
        if mode == Learning::Frozen && self.learning != Learning::Frozen {
            for pr in &mut self.projs {
                pr.engine.get_mut().freeze(self.t);
            }
        }
        self.learning = mode;
        Ok(())
    }

    /// The current learning mode.
    pub fn learning(&self) -> Learning {
        self.learning
    }
}
