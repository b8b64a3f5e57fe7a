# What rgbd-bench measures: the pipeline with {mode} (fast | paper), capture at
# {rate} Hz (0 = flat out) from {source}. Same keys as pipeline.yaml.
log_dir: out/bench
restart_delay_s: 0.5
modules:
  - name: hog-detector
    # Paper mode's segments come seconds after their frame: keep 256 frames (~8.5 s
    # at 30 Hz) waiting for them, or none can be joined.
    command: [hog-detector, --methods, multi-scale, --join-frames, "256"]
  - name: segmenter
    command: [segmenter, --mode, "{mode}"]
  - name: cloud-filter
    command: [cloud-filter, --mode, "{mode}"]
  - name: kinect-capture
    command: [kinect-capture, --source, "{source}", --loop, --max-rate, "{rate}", --stamp, now]
