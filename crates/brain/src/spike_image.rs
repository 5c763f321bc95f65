//! The spike raster as an image, for a live view: one row per neuron
//! (every group's neurons in network group order, as the raster figures
//! number them), one column per control period of a window, a white pixel
//! where the neuron spiked in that period. The brain node publishes it as
//! a `sensor_msgs/Image` (`mono8`) on `~/spike_raster`, so that Foxglove's
//! Image panel shows the network firing while it learns.
//!
//! It reads the network's spike raster, which it keeps on (the raster is
//! a bounded buffer of the newest spikes, so reading it never clears it).
//! The figures' [`Recorder`](crate::record::Recorder) restarts the raster
//! at each phase start and stops it when its window closes; the image of
//! the window in which that happens misses the spikes from before.

use snn_nav_spiking::Network;

use crate::record::RASTER_CAPACITY;

/// Row of a neuron that belongs to no group.
const NO_ROW: u32 = u32::MAX;

/// Builds one image per window from the network's spikes.
#[derive(Debug, Clone)]
pub struct SpikeImage {
    window_ms: u64,
    bin_ms: u64,
    rows: u32,
    /// `row_of[population][index]`.
    row_of: Vec<Vec<u32>>,
    /// The current window's start (ms of network time).
    start_ms: Option<u64>,
}

/// One window's raster.
#[derive(Debug, Clone, PartialEq)]
pub struct RasterImage {
    /// Columns: periods of the window.
    pub width: u32,
    /// Rows: neurons.
    pub height: u32,
    /// Row-major, one byte per pixel: 255 where the neuron spiked, else 0.
    pub pixels: Vec<u8>,
    /// Network time at the window's end (ms).
    pub end_ms: u64,
    /// The group names and their first rows, top to bottom.
    pub groups: Vec<(String, u32)>,
}

impl SpikeImage {
    /// Images of `window_ms` (rounded to whole bins) with columns of
    /// `bin_ms` (the control period), for `net`'s groups.
    pub fn new(net: &Network, window_ms: u64, bin_ms: u64) -> Self {
        let bin_ms = bin_ms.max(1);
        let mut row_of: Vec<Vec<u32>> = Vec::new();
        let mut rows = 0u32;
        for g in net.groups() {
            let p = g.population.index();
            if row_of.len() <= p {
                row_of.resize(p + 1, Vec::new());
            }
            let pop = &mut row_of[p];
            if pop.len() < g.start + g.len {
                pop.resize(g.start + g.len, NO_ROW);
            }
            for (k, i) in g.range().enumerate() {
                pop[i] = rows + k as u32;
            }
            rows += g.len as u32;
        }
        Self {
            window_ms: (window_ms / bin_ms).max(1) * bin_ms,
            bin_ms,
            rows,
            row_of,
            start_ms: None,
        }
    }

    /// After a period: the image of the window that ended, once one has
    /// (else `None`). Keeps the network's raster on.
    pub fn after_tick(&mut self, net: &mut Network) -> Option<RasterImage> {
        if !net.raster().enabled() {
            net.enable_raster(RASTER_CAPACITY);
        }
        let now = net.time_ms();
        let start = *self.start_ms.get_or_insert(now);
        if now < start + self.window_ms {
            return None;
        }
        let end = start + self.window_ms;
        let width = (self.window_ms / self.bin_ms) as usize;
        let mut pixels = vec![0u8; width * self.rows as usize];
        // A spike of step k is stamped k + 1: the window holds (start, end].
        for s in net.raster().spikes() {
            if s.time_ms <= start || s.time_ms > end {
                continue;
            }
            let row = self
                .row_of
                .get(s.neuron.population.index())
                .and_then(|p| p.get(s.neuron.index as usize))
                .copied()
                .unwrap_or(NO_ROW);
            if row == NO_ROW {
                continue;
            }
            let col = ((s.time_ms - start - 1) / self.bin_ms) as usize;
            pixels[row as usize * width + col] = 255;
        }
        self.start_ms = Some(end);
        let mut groups = Vec::new();
        let mut row = 0u32;
        for g in net.groups() {
            groups.push((g.name.clone(), row));
            row += g.len as u32;
        }
        Some(RasterImage {
            width: width as u32,
            height: self.rows,
            pixels,
            end_ms: end,
            groups,
        })
    }
}
