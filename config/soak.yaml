# The 30 Hz soak (scripts/soak.sh --pipeline config/soak.yaml): the main job's
# modules at the sensor's rate for as long as the soak runs, without the logger
# (its file grows by ~4 MB/s; its own RSS stays flat, config/pipeline.yaml's soak).
# The generated suite's first 240 frames (seg01-seg03) are rendered once and
# replayed from memory, so capture keeps 30 Hz on 2 cores, as a live sensor does.
log_dir: out/soak
restart_delay_s: 0.2
modules:
  - name: rgbd-viewer
    command: [rgbd-viewer, --out, "{log_dir}/viewer", --every, "300"]
  - name: hog-detector
    command: [hog-detector]
  - name: segmenter
    command: [segmenter]
  - name: cloud-filter
    command: [cloud-filter]
  - name: kinect-capture
    command: [kinect-capture, --source, "synthetic:suite", --loop, --preload, "240", --speed, "0", --max-rate, "30",
              --stamp, now, --color-encoding, raw, --depth-encoding, raw]
