//! The live raster image: one row per neuron in group order, one column
//! per period, a pixel set exactly where the neuron spiked.

use snn_nav_brain::spike_image::SpikeImage;
use snn_nav_brain::{Brain, BrainConfig};
use snn_nav_config::file::ParamFile;
use snn_nav_config::shipped;
use snn_nav_spiking::NeuronId;

fn config() -> BrainConfig {
    ParamFile::parse(shipped::BRAIN, "config/brain.yaml")
        .unwrap()
        .node_params("/", "brain")
        .unwrap()
        .deserialize_keys(&BrainConfig::PARAMETER_KEYS)
        .unwrap()
}

#[test]
fn each_spike_is_one_pixel_at_its_neuron_and_period() {
    let mut brain = Brain::new(config(), 5).unwrap();
    let net = brain.network_mut();
    let mut image = SpikeImage::new(net, 100, 10);
    // The first call starts the window (and the raster).
    assert!(image.after_tick(net).is_none());
    let groups: Vec<_> = net.groups().to_vec();
    let rows: u32 = groups.iter().map(|g| g.len as u32).sum();
    // The third neuron of the second group spikes in step 25 (stamped 26:
    // the third period) and the first neuron of the last group in step 99
    // (the tenth period).
    let (g1, gl) = (&groups[1], &groups[groups.len() - 1]);
    let n1 = NeuronId {
        population: g1.population,
        index: (g1.start + 2) as u32,
    };
    let nl = NeuronId {
        population: gl.population,
        index: gl.start as u32,
    };
    let mut image_at = None;
    for step in 0..100u32 {
        if step == 25 {
            net.force_spike(n1).unwrap();
        }
        if step == 99 {
            net.force_spike(nl).unwrap();
        }
        net.step();
        if let Some(i) = image.after_tick(net) {
            image_at = Some((step, i));
        }
    }
    let (step, img) = image_at.expect("an image after 100 ms");
    assert_eq!(step, 99);
    assert_eq!((img.width, img.height), (10, rows));
    assert_eq!(img.end_ms, 100);
    let row1 = groups[0].len as u32 + 2;
    let rowl = rows - gl.len as u32;
    assert_eq!(img.pixels[(row1 * 10 + 2) as usize], 255);
    assert_eq!(img.pixels[(rowl * 10 + 9) as usize], 255);
    // Other neurons fire on their own (noise); with this seed the first
    // one does not, in any other period.
    for col in 0..10 {
        if col != 2 {
            assert_eq!(img.pixels[(row1 * 10 + col) as usize], 0, "col {col}");
        }
    }
    assert_eq!(img.groups[1], (g1.name.clone(), groups[0].len as u32));
}
