# dnn-detector: a COCO-trained network's evidence per segment (not in the report; issue #32).
# network: the YOLOX-Nano ONNX file (default: the build's, ../shared/models/yolox-nano/yolox_nano.onnx;
# installed: /usr/share/rgbd/models/yolox-nano/yolox_nano.onnx). hog-detector's model scores the
# evidence only when it was trained on evidence made with the same crop, context and IoU below.
crop-px: 128        # the network's input side for one segment's crop (a multiple of 32)
context: 1.6        # crop side = this x the longer side of the segment's box
min-crop-px: 32     # frame pixels
min-points: 100     # segments of fewer cloud points are not looked at (the model's min_segment_points)
min-side: 12        # pixels; nor boxes thinner than this
max-segments: 8     # a frame's segments looked at, those nearest a backpack's size first (two largest extents)
min-iou: 0.3        # a network box speaks for a segment when it overlaps the segment's box this much
batch: 4            # crops per forward pass
threads: 1          # OpenCV threads; the network runs at whatever rate one core gives it (latest frame first)
frame-channel: RGBD_FRAME
segments-channel: RGBD_SEGMENTS
evidence-channel: RGBD_EVIDENCE
join-frames: 8
