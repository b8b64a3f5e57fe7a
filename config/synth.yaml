# rgbd-synth defaults (command-line flags override these).
frames: 30               # frames per sequence (the report's sequences are longer; 30 = 1 s at 30 Hz)
seed: 1                  # the same seed gives the same bytes
min_visible_pixels: 150  # bags with fewer visible pixels get no label
channel: RGBD_FRAME      # channel of the frames written with --lcm-log
