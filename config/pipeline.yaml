# The main job (scripts/run-pipeline.sh -> rgbd-launch): the whole pipeline
# as separate processes. Consumers start first, capture last, so nothing
# misses the first frames. {log_dir} is the run's output folder.
private_network: auto   # auto: a private network namespace unless an LCM URL is configured
log_dir: out/pipeline
restart_delay_s: 0.2   # seconds before a module that died is started again
# A module that dies within quick_exit_s of its start (a missing model file, a busy
# sensor) waits twice as long each time, up to restart_delay_max_s; after start_limit
# such exits in a row (0 = never) it is given up and the launcher stops, exit code 1.
quick_exit_s: 2.0
restart_delay_max_s: 10.0
start_limit: 5
stop_timeout_s: 3.0
modules:
  - name: lcm-logger
    # Everything but RGBD_CLOUD (1.1 MB a frame, ~33 MB/s at 30 Hz; the cloud-filter
    # makes it again from the logged frames). For every channel drop the two flags.
    command: [lcm-logger, --quiet, --invert-channels, --channel=RGBD_CLOUD, "{log_dir}/pipeline.lcmlog"]
  - name: rgbd-viewer
    command: [rgbd-viewer, --out, "{log_dir}/viewer", --every, "15"]
  - name: hog-detector
    # --prototype PHOTO for a real object (default: the generated bag);
    # with paper mode add --join-frames 256: its segments come seconds after their frame.
    command: [hog-detector]
  - name: dnn-detector
    # The network's evidence per segment (YOLOX-Nano; config/dnn-detector.yaml). Without the
    # network file it runs idle and says the evidence is off; hog-detector then decides without it.
    command: [dnn-detector]
  - name: segmenter
    command: [segmenter]               # --mode paper for the report's kd-tree + union-find
  - name: cloud-filter
    command: [cloud-filter]            # --mode paper for the report's VoxelGrid + MLS
  - name: kinect-capture
    # The generated 13-sequence suite (20 frames each), looped, at the sensor's 30 Hz. It is
    # rendered once at start (5 s, ~470 MB) and replayed from memory, so that capture costs
    # what a sensor's driver costs (decoded frames; encoding stays per frame), not the renderer's
    # ~11 ms a frame. For a sensor:
    # [kinect-capture, --source, "openni2:"] or "freenect:0"; a recording: --source rec.oni
    command: [kinect-capture, --source, "synthetic:suite?frames=20", --preload, "260", --loop, --max-rate, "30",
              --stamp, now]
