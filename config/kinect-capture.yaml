# kinect-capture defaults (command-line flags override these).
source: "openni2:"          # first OpenNI2 device; e.g. openni2:Dummy, oni:rec.oni, freenect:0, tum:DIR
channel: RGBD_FRAME
color-encoding: jpeg         # raw | jpeg
jpeg-quality: 90
depth-encoding: zstd         # raw | zlib | zstd (2-3x faster than zlib both ways, and smaller)
zlib-level: 1                # 1 is fast and already halves Kinect depth
zstd-level: 1
max-rate: 0                  # Hz, 0 = every frame
decimate: 1
speed: 1.0                   # file sources: recorded pace
stamp: now                   # file sources: publish times of publication (or: recorded)
retry-period: 1.0            # s between attempts to reopen a lost device
timeout-ms: 2000             # no frame for this long = device lost
# Intrinsics: given ones (--fx/--fy/--cx/--cy) override what a source reports or
# estimates, so they are not set here. Without them OpenNI2 devices use their field
# of view, PCD clouds a fit to their points, and everything else fx=fy=525,
# cx=319.5, cy=239.5 on a 640x480 grid (scaled to the sensor's grid).
