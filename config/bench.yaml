# What rgbd-bench measures: the pipeline with {mode} (fast | paper), capture at
# {rate} Hz (0 = flat out) from {source}. Same keys as pipeline.yaml. {pace_by} is
# RGBD_DETECTIONS flat out (the capture keeps 2 frames in flight: as fast as the
# pipeline takes them, instead of flooding 2 cores with 70-160 raw frames a second)
# and none at a fixed rate.
log_dir: out/bench
restart_delay_s: 0.5
modules:
  - name: hog-detector
    # The node's defaults (config/hog-detector.yaml: whitened-hog alone).
    # Paper mode's segments come seconds after their frame: keep 256 frames (~8.5 s
    # at 30 Hz) waiting for them, or none can be joined.
    command: [hog-detector, --join-frames, "256"]
  - name: dnn-detector
    # The network's evidence (its config/dnn-detector.yaml); slower than the sensor, it takes the
    # newest frame, and hog-detector waits for it at most --evidence-wait-ms.
    command: [dnn-detector]
  - name: segmenter
    command: [segmenter, --mode, "{mode}"]
  - name: cloud-filter
    command: [cloud-filter, --mode, "{mode}"]
  - name: kinect-capture
    # --speed 0: the pace is --max-rate's ({rate} Hz, 0 = as fast as the pipeline takes them).
    # --preload: the sequence is read once and replayed from memory, as a live sensor
    # delivers decoded images: the source costs no file reading or PNG decoding.
    # Raw colour and depth: on one machine copying 1.5 MB is cheaper than JPEG and
    # zlib (capture 7.4 -> 2.3 ms CPU a frame, cloud-filter 7.0 -> 6.4 ms; README of
    # kinect-capture). Between machines keep the defaults (jpeg + zlib, 150 kB).
    command: [kinect-capture, --source, "{source}", --loop, --preload, "300", --speed, "0", --max-rate, "{rate}", --stamp, now,
              --color-encoding, raw, --depth-encoding, raw, --pace-by, "{pace_by}", --in-flight, "{in_flight}"]
