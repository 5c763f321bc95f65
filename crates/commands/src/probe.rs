//! `snn-nav probe`: a single neuron's spike train or a single synapse's
//! DA-STDP trajectory, computed by the spiking crate's real network code
//! (`snn_nav_spiking::probe`), so that the reference numbers of SPEC
//! section 6 can be reproduced from the command line.

use std::io::Write;

use anyhow::{Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;
use snn_nav_spiking::probe::{SynapseProtocol, neuron_spike_train, synapse_trajectory};
use snn_nav_spiking::{Engine, IzhikevichParams};

/// `snn-nav probe ...`
#[derive(Debug, Args)]
pub struct ProbeArgs {
    #[command(subcommand)]
    what: ProbeCommand,
}

#[derive(Debug, Subcommand)]
enum ProbeCommand {
    /// One Izhikevich neuron under a constant current: its spike times
    /// (a spike in step k, covering [k, k+1] ms, is stamped k+1 ms).
    Neuron(NeuronArgs),
    /// One plastic synapse with forced pre/post spikes, reward and
    /// punishment: weight, eligibility and dopamine after every 1 ms step.
    Synapse(SynapseArgs),
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum EngineArg {
    /// Event-driven (the network's default).
    Lazy,
    /// The dense reference.
    Dense,
}

impl From<EngineArg> for Engine {
    fn from(e: EngineArg) -> Engine {
        match e {
            EngineArg::Lazy => Engine::Lazy,
            EngineArg::Dense => Engine::Dense,
        }
    }
}

#[derive(Debug, Args)]
struct NeuronArgs {
    /// Constant input current (model units, the I of v' = ... + I).
    #[arg(long, value_parser = finite, allow_negative_numbers = true)]
    current: f64,
    /// Simulated duration (ms, whole steps).
    #[arg(long, value_parser = duration, allow_hyphen_values = true)]
    duration_ms: u64,
    /// Izhikevich a (1/ms) [default: 0.02, Table 1].
    #[arg(long, value_parser = finite, allow_negative_numbers = true, default_value_t = 0.02)]
    a: f64,
    /// Izhikevich b [default: 0.2].
    #[arg(long, value_parser = finite, allow_negative_numbers = true, default_value_t = 0.2)]
    b: f64,
    /// Izhikevich c, reset potential (mV) [default: -65].
    #[arg(long, value_parser = finite, allow_negative_numbers = true, default_value_t = -65.0)]
    c: f64,
    /// Izhikevich d, reset increment of u [default: 8].
    #[arg(long, value_parser = finite, allow_negative_numbers = true, default_value_t = 8.0)]
    d: f64,
    /// Initial membrane potential (mV); u starts at b × v0.
    #[arg(long, value_parser = finite, allow_negative_numbers = true, default_value_t = -65.0)]
    v0: f64,
    /// Synapse engine of the network the neuron runs in.
    #[arg(long, value_enum, default_value_t = EngineArg::Lazy)]
    engine: EngineArg,
    /// Print `{"spike_times_ms": [...]}`.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct SynapseArgs {
    /// Steps in which the presynaptic neuron fires (ms, comma-separated, ascending).
    #[arg(long, value_parser = ms_list, default_value = "", allow_hyphen_values = true)]
    pre_ms: MsList,
    /// Steps in which the postsynaptic neuron fires (ms, comma-separated, ascending).
    #[arg(long, value_parser = ms_list, default_value = "", allow_hyphen_values = true)]
    post_ms: MsList,
    /// Steps before which a reward (+1) is given (ms, comma-separated, ascending).
    #[arg(long, value_parser = ms_list, default_value = "", allow_hyphen_values = true)]
    reward_ms: MsList,
    /// Steps before which a punishment (-1) is given (ms, comma-separated, ascending).
    #[arg(long, value_parser = ms_list, default_value = "", allow_hyphen_values = true)]
    punish_ms: MsList,
    /// Last step: the trajectory covers t = 0..=duration (ms).
    #[arg(long, value_parser = duration, allow_hyphen_values = true)]
    duration_ms: u64,
    /// Learning rate (w += rate × DA × eligibility).
    #[arg(long, value_parser = finite, default_value_t = 1.0)]
    learning_rate: f64,
    /// Synapse engine.
    #[arg(long, value_enum, default_value_t = EngineArg::Lazy)]
    engine: EngineArg,
    /// Human-readable output: one row every this many ms (and the last).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..), default_value_t = 100)]
    every: u64,
    /// Print `{"t_ms": [...], "w": [...], "eligibility": [...], "dopamine": [...]}`.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, PartialEq)]
struct MsList(Vec<u64>);

fn finite(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("must be finite, got {s}"))
    }
}

fn duration(s: &str) -> Result<u64, String> {
    let t = s.trim();
    if let Ok(v) = t.parse::<i128>() {
        if v < 0 {
            return Err(format!("must be >= 0 ms, got {v}"));
        }
        if v > snn_nav_spiking::probe::MAX_PROBE_MS as i128 {
            return Err(format!(
                "must be at most {} ms, got {v}",
                snn_nav_spiking::probe::MAX_PROBE_MS
            ));
        }
        return Ok(v as u64);
    }
    Err(format!("must be a whole number of ms, got {s:?}"))
}

fn ms_list(s: &str) -> Result<MsList, String> {
    let s = s.trim();
    if s.is_empty() {
        return Ok(MsList(Vec::new()));
    }
    let mut out: Vec<u64> = Vec::new();
    for (k, item) in s.split(',').enumerate() {
        let item = item.trim();
        if item.is_empty() {
            return Err(format!("entry {} is empty in {s:?}", k + 1));
        }
        let v: u64 = item
            .parse()
            .map_err(|_| format!("{item:?} is not a whole number of ms >= 0 (in {s:?})"))?;
        if let Some(&prev) = out.last()
            && v <= prev
        {
            return Err(format!("times must be strictly ascending: {prev} then {v}"));
        }
        out.push(v);
    }
    Ok(MsList(out))
}

#[derive(Serialize)]
struct NeuronJson<'a> {
    spike_times_ms: &'a [u64],
}

#[derive(Serialize)]
struct SynapseJson<'a> {
    t_ms: &'a [u64],
    w: &'a [f64],
    eligibility: &'a [f64],
    dopamine: &'a [f64],
}

/// Runs a probe, writing to `out`.
pub fn run(args: &ProbeArgs, out: &mut dyn Write) -> Result<()> {
    match &args.what {
        ProbeCommand::Neuron(a) => {
            let iz = IzhikevichParams {
                a: a.a,
                b: a.b,
                c: a.c,
                d: a.d,
            };
            let train = neuron_spike_train(iz, a.v0, a.current, a.duration_ms, a.engine.into())
                .context("probe neuron")?;
            if a.json {
                serde_json::to_writer(
                    &mut *out,
                    &NeuronJson {
                        spike_times_ms: &train,
                    },
                )?;
                writeln!(out)?;
            } else {
                writeln!(
                    out,
                    "Izhikevich neuron a={} b={} c={} d={}, v0={} mV, I={} for {} ms",
                    a.a, a.b, a.c, a.d, a.v0, a.current, a.duration_ms
                )?;
                let rate = if a.duration_ms > 0 {
                    train.len() as f64 * 1000.0 / a.duration_ms as f64
                } else {
                    0.0
                };
                writeln!(out, "{} spikes ({rate:.1} Hz)", train.len())?;
                let times: Vec<String> = train.iter().map(u64::to_string).collect();
                writeln!(out, "spike times (ms): {}", times.join(" "))?;
            }
        }
        ProbeCommand::Synapse(a) => {
            let mut p =
                SynapseProtocol::table_2(a.pre_ms.0.clone(), a.post_ms.0.clone(), a.duration_ms);
            p.reward_ms = a.reward_ms.0.clone();
            p.punish_ms = a.punish_ms.0.clone();
            p.learning_rate = a.learning_rate;
            let tr = synapse_trajectory(&p, a.engine.into()).context("probe synapse")?;
            if a.json {
                serde_json::to_writer(
                    &mut *out,
                    &SynapseJson {
                        t_ms: &tr.t_ms,
                        w: &tr.w,
                        eligibility: &tr.eligibility,
                        dopamine: &tr.dopamine,
                    },
                )?;
                writeln!(out)?;
            } else {
                writeln!(
                    out,
                    "DA-STDP synapse (Table 2): pre {:?} ms, post {:?} ms, reward {:?} ms, punishment {:?} ms",
                    p.pre_ms, p.post_ms, p.reward_ms, p.punish_ms
                )?;
                writeln!(
                    out,
                    "{:>8} {:>20} {:>22} {:>20}",
                    "t_ms", "w", "eligibility", "dopamine"
                )?;
                let last = tr.t_ms.len() - 1;
                for k in 0..tr.t_ms.len() {
                    if tr.t_ms[k] % a.every == 0 || k == last {
                        writeln!(
                            out,
                            "{:>8} {:>20.15} {:>22.15e} {:>20.15}",
                            tr.t_ms[k], tr.w[k], tr.eligibility[k], tr.dopamine[k]
                        )?;
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn argument_parsers() {
        assert_eq!(ms_list("10, 40").unwrap(), MsList(vec![10, 40]));
        assert_eq!(ms_list("").unwrap(), MsList(vec![]));
        assert!(ms_list("40,10").unwrap_err().contains("strictly ascending"));
        assert!(ms_list("10,10").is_err());
        assert!(ms_list("10,,40").unwrap_err().contains("empty"));
        assert!(ms_list("-3").is_err());
        assert!(ms_list("1.5").is_err());
        assert!(duration("-1").unwrap_err().contains(">= 0"));
        assert!(duration("ten").is_err());
        assert_eq!(duration("1000").unwrap(), 1000);
        assert!(finite("NaN").unwrap_err().contains("finite"));
        assert!(finite("inf").is_err());
        assert_eq!(finite("-4.5").unwrap(), -4.5);
    }
}
