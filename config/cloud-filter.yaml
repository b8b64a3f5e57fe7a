# cloud-filter (report 3.1). Keys are the program's long options ('_' or '-').
mode: fast            # fast: organized grid, ms per frame; paper: VoxelGrid + MovingLeastSquares, ~1 s
min_depth: 0.3        # metres; nearer points are dropped
max_depth: 8.0        # metres; farther points are dropped (5.0 before depth_adaptive: far surfaces were too noisy)
# fast mode
grid_step: 2          # frame pixels per cloud point; 1 = 640x480 = 8.6 MB message, more than udpm's 4 MiB buffer
smooth_radius: 1      # grid pixels, half-window of the depth smoothing (0 = off)
discontinuity: 0.03   # a depth jump above this fraction of depth separates two surfaces
normal_radius: 2      # grid pixels spanned by the tangents of a normal
depth_adaptive: true  # beyond reference_depth_m both windows grow with z (spans ~fixed in metres; Kinect noise ~z^2)
reference_depth_m: 1.5 # metres; windows keep their pixel size up to here (mOSD table tops ~1 m unchanged)
# paper mode
voxel_leaf: 0.01      # metres, VoxelGrid leaf (0 = off)
mls_radius: 0.03      # metres, MovingLeastSquares search radius
mls_order: 2          # MovingLeastSquares polynomial order
