# segmenter (report 3.2). Keys are the program's long options ('_' or '-').
mode: fast                  # fast: organized grid + plane removal + merging; paper: k-d tree + union-find
distance_threshold: 0.015   # metres between joined neighbours (fast: times max(1, z^2), Kinect noise grows with z^2)
normal_dot_threshold: 0.985 # minimum dot product of joined unit normals (0.985 ~ 10 degrees; tuned on mOSD)
normal_reference_depth: 2.0 # fast: metres; beyond, the angle tolerance grows with z (36 deg at 7.3 m; 0 = fixed):
                            # the far bag of seg01 (6.7-7.9 m) fell apart into pieces below min_points
lab_threshold: 40           # maximum CIE76 Lab distance (Delta E) of joined neighbours (tuned on mOSD)
min_points: 100             # cloud points; smaller segments are dropped
max_points: 0               # cloud points; larger segments are dropped (0 = no limit)
# fast mode: plane removal (RANSAC)
remove_planes: true
plane_min_area: 0.12        # square metres; smaller planes stay (an object's face)
plane_distance: 0.012       # metres from the plane at 1 m (times max(1, z^2))
plane_angle: 20             # degrees between a point's normal and the plane's
max_planes: 4
plane_iterations: 200       # RANSAC hypotheses per plane
plane_face_skips: 0         # object faces (planes under plane_min_area) the search looks past before it stops:
                            # a near chair back has more pixels than the desk top behind it (0 = stop at the first;
                            # 1 with convexity: seg10's bag on the desk; see modules/segmenter/README.md)
plane_foot_distance: 0      # metres at 1 m (times max(1, z)): near-plane points that reach the plane through
                            # such points go with it (an object's foot); 0 = off. 0.004 with convexity (see README)
plane_foot_width: 2         # grid points: the foot strip reaches this far from the plane at most
# fast mode: merging adjacent segments (report 5.3)
merge: true
merge_min_edges: 6          # grid edges of continuous shared boundary needed
merge_min_continuity: 0.5   # fraction of the shared boundary that is continuous
merge_max_concave: 0.3      # largest fraction of concave edges (a concave crease separates objects)
merge_distance_factor: 1.0  # boundary edges this many distance thresholds apart count as continuous
concavity_tolerance: 0.05   # (n_p-n_q).(p-q)/|p-q| below minus this is concave
# fast mode: convexity (LCCP's local convexity on the grid, replaces merge when on): components cut
# into patches of convex_patch x convex_patch grid points; where patches of two components touch,
# centres and mean normals vote: convex or smooth joins, concave (normals > convex_tolerance apart) cuts
convexity: false            # on with grid_concavity 0.04, plane_foot_distance 0.004, min_points 40, plane_face_skips 1: mOSD WOv 0.956 / 0.981,
                            # but the detector trained on it finds fewer bags (modules/segmenter/README.md)
grid_concavity: 0           # grid pass: neighbours whose normals bend concavely by more than this stay apart (0 = off)
convex_patch: 6             # grid points
convex_patch_support: 0     # grid points: a smaller patch (a corner the tiling clips) adds its neighbours' normals (0 = off);
                            # 5: mOSD WOv 0.960; the detector's cross-validation on the set-up 0.375 / 0.062 -> 0.338 / 0.031
convex_tolerance: 10        # degrees (times z / normal_reference_depth beyond it, as the normals' tolerance)
convex_sanity: true         # LCCP's sanity check: no convex join along the crease line
convex_min_edges: 1         # continuous grid edges of joining connections two components need
convex_step: 0.002          # metres at 1 m (times max(1, z^2)): near-parallel patches further apart along their
                            # normals are a step (a bag in front of a cabinet of its colour), not a join
convex_fragment: 30         # cloud points: after joining, smaller components join their most-connected neighbour
# paper mode
splat_size: 0.01            # metres covered by one cloud point in the label image (the voxel leaf)
