# Sensor noise preset `harsh` (`-p noise_preset:=harsh`): a stress test,
# about twice the hcsr04 preset's noise and five times its losses. Every
# value is an assumption, chosen to be clearly worse than a sonar and a
# camera in good order (a dirty or loose sensor, a cluttered room, poor
# light). See none.yaml for what a preset is and how it is layered, and
# hcsr04.yaml for the sources of the milder numbers.
simulator:
  ros__parameters:
    noise_preset: harsh
    world:
      ultrasonic:
        noise_std: 0.02             # m, constant part of the range-noise std
        noise_fraction: 0.01        # 1, part proportional to the range (about 6 K of uncompensated temperature)
        miss_probability: 0.1       # 1, missed echoes read +inf
      colour:
        intensity_noise_std: 0.05   # 1, intensity noise std
        miss_probability: 0.05      # 1, lost detections read nothing seen
