# Sensor noise preset `none` (`-p noise_preset:=none`, the default): exact
# sensors, the shipped results. It restates config/simulator.yaml.
#
# A noise preset is a parameter file holding only the simulator's sensor
# noise parameters. The simulator's `noise_preset` parameter names one
# (config/noise/NAME.yaml); it is laid over the shipped defaults and the
# robot profile, and under --params-file and -p, so a user's own value of
# any of these parameters still wins. Select one for a node with
# `-p noise_preset:=hcsr04`, for an experiment with
# `-p simulator:noise_preset:=hcsr04`, and sweep them with
# `snn-nav sweep --grid 'simulator:noise_preset=none,hcsr04,harsh'`.
# (`--params-file config/noise/hcsr04.yaml` sets the same values, as a
# user file.)
simulator:
  ros__parameters:
    noise_preset: none
    world:
      ultrasonic:
        noise_std: 0.0              # m
        noise_fraction: 0.0         # 1
        miss_probability: 0.0       # 1
      colour:
        intensity_noise_std: 0.0    # 1
        miss_probability: 0.0       # 1
