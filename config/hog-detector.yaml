# hog-detector: the report's defaults (ARL-TN-0474 sections 3.3-3.4). Flags override.
# prototype: one or more with --prototype PATH; without, the bag the build
# renders from the generated scenes (build/share/rgbd/prototype_backpack.png).
# whitened-hog (issue #8, not in the report) decides, alone: a report method beside it costs
# 3 ms a frame (multi-scale) to 45 ms (all five) that nobody downstream reads. Add them with
# --methods whitened-hog,multi-scale,... to see them; rgbd-eval runs all five for Table 1.
methods: [whitened-hog]   # the first decides the best detection
# model: build/share/rgbd/whitened_hog_model.json (the default: trained by the build; --model FILE)
whitened-terms: auto   # the model's default terms; or any of hog,shape,colour,net-scores,net-embedding (each subset has its own weights and threshold)
whitened-threshold: -1             # < 0: the model's learned threshold
whitened-min-side: 12              # pixels
hog-weighting: opencv
prototype-max-side: 300   # the report's prototype was 300x300 pixels
min-scale: 0.4
max-scale: 1.0
scale-step: 0.1
size-prior: true
size-prior-mean: 0.15     # metres
size-prior-sd: 0.10       # metres
min-segment-side: 8       # pixels
nms-iou: 0.5
max-detections: 50
frame-channel: RGBD_FRAME
segments-channel: RGBD_SEGMENTS
detections-channel: RGBD_DETECTIONS
join-frames: 8
join-segments: 2
# dnn-detector's evidence (the network's terms of the model): while the network is alive (evidence in
# the last evidence-alive-s), a frame waits up to evidence-wait-ms for its evidence, else it is scored
# without the network's terms. "" as the channel: never.
evidence-channel: RGBD_EVIDENCE
evidence-wait-ms: 50
evidence-alive-s: 2
