# Sensor noise preset `hcsr04` (`-p noise_preset:=hcsr04`): ultrasonic
# range noise as an HC-SR04 sonar shows it, mild colour-detection noise.
# See none.yaml for what a preset is and how it is layered.
#
# From the HC-SR04 datasheet (Elec Freaks / Cytron "HC-SR04 User's
# Manual"): range 2 cm - 4 m, "ranging accuracy can reach 3 mm", a
# measuring angle of 15 degrees. The range limits and the cone are sensor
# geometry, set in config/simulator.yaml (world.ultrasonic.min_range 0.02,
# max_range 4.0, field_of_view 0.5236) and by each robot profile; this
# preset does not touch them. Nearer than min_range reads -inf, a missed
# echo +inf (REP-117).
#
# Assumptions (not from the datasheet):
# - noise_std 0.01 m: the datasheet's 3 mm is the resolution under ideal
#   conditions (a flat, hard target square to the beam); with targets at an
#   angle, edges inside the cone and a microcontroller timing the echo, a
#   spread of about 1 cm is a common bench figure. Taken as the constant
#   part of the std.
# - noise_fraction 0.005: the range is time of flight times the speed of
#   sound, c = 331.3 + 0.606 T m/s (T in deg C), about +0.18 % per kelvin;
#   firmware assumes a fixed c, so an uncompensated error of about 3 K
#   scales readings by about 0.5 % (a bias in reality, drawn here as noise
#   proportional to the range).
# - miss_probability 0.02: echoes lost to soft, narrow or oblique surfaces
#   (the pulse reflects away), about one reading in fifty.
# - colour: intensity_noise_std 0.02 and miss_probability 0.01, a blob
#   tracker that mostly holds its target and drops it now and then.
simulator:
  ros__parameters:
    noise_preset: hcsr04
    world:
      ultrasonic:
        noise_std: 0.01             # m, constant part of the range-noise std (assumption, above)
        noise_fraction: 0.005       # 1, part proportional to the range (assumption: ~3 K of uncompensated temperature)
        miss_probability: 0.02      # 1, missed echoes read +inf (assumption)
      colour:
        intensity_noise_std: 0.02   # 1, intensity noise std (assumption)
        miss_probability: 0.01      # 1, lost detections read nothing seen (assumption)
