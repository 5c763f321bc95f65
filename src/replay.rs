//! `snn-nav figures --from RUN.mcap`: the figures from a recording of
//! `snn-nav run --record` (see `snn_nav_record::replay`).

use std::io::Write;
use std::path::Path;

use snn_nav_commands::figures::{self, FiguresArgs};
use snn_nav_config::Configs;

/// Whether `--from` names a recording rather than results JSON.
pub fn is_recording(from: &Path) -> bool {
    from.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
}

/// Reads the recording into the experiment's results and draws them.
pub fn figures(args: &FiguresArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let c = Configs::load(&args.params_files, &args.params)?;
    let period_ns = (c.sim.control_period * 1e9).round() as u64;
    let every = c.launcher.protocol.record.trajectory_every;
    let r = snn_nav_record::replay(&args.from, every, period_ns)?;
    if let Some(why) = &r.truncated {
        writeln!(
            out,
            "{}: cut short ({why}); read up to its last whole chunk",
            args.from.display()
        )?;
    }
    figures::draw(&r.result, args, out)
}
