# rgbd-viewer (report Figures 1 and 3). Keys are the program's long options ('_' or '-').
frame_channel: RGBD_FRAME
segments_channel: RGBD_SEGMENTS      # "" = show frames without segments
detections_channel: RGBD_DETECTIONS  # "" = show frames without detections
queue: 4              # messages per channel LCM keeps before dropping old ones
join_buffer: 8        # frames waiting at once for their segments and detections
out: rgbd-viewer-out  # folder of frame_<seq>.png (ignored with --display)
every: 1              # render every Nth joined frame
display: false        # true = HighGUI window (needs DISPLAY)
max_frames: 0         # exit after this many panels (0 = never)
panels: [overlay, labels, cloud]
caption: true
# 3-D view of the segmented cloud
view_yaw: 30          # degrees about the vertical, positive = viewpoint to the right
view_pitch: 20        # degrees of elevation, positive = raised, looking down
view_distance: 0      # metres to the scene centre (0 = as far as the real camera)
view_width: 0         # pixels (0 = frame width)
view_height: 0        # pixels (0 = frame height)
point_step: 2         # back-project every Nth pixel
sphere_radius: 0.08   # metres, the best detection's red sphere
show_unsegmented: true
