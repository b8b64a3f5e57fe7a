# rgbd-composite: the split of the real material into train and unseen (issue #15).
# The one source of truth: rgbd-composite reads it, the trainer should read it, the README and
# the tests quote it. What is unseen must not be used in training, calibration or model selection.
# Paths are relative to data_dir; data_dir is relative to the project root (the parent of this
# file's folder); `rgbd-composite --data-dir DIR` overrides it.
data_dir: ../shared/data

backpacks:
  instances: backpacks/instances.csv
  # Split by photo: both instances of a photo go together. The other 10 photos are train.
  unseen_photos:
    - cocomini_000000215657
    - cocotiny_000000262146
    - coco128_000000000257
    - cocomini_000000434204
    - coco128_000000007511

tiny:
  # backpacks-32px/images/n02769748_<n>.JPEG is unseen when n % unseen_modulus == 0, else train.
  boxes: backpacks-32px/boxes.csv
  unseen_modulus: 5
  # rgbd-composite --instances tiny pastes those whose box is at least this wide and high (pixels).
  min_side: 20

novel:
  # Backpack photos that are not COCO images, so the COCO-trained networks never saw them
  # (rgbd-composite --split unseen --instances tiny,prototype): unseen only, cut out by GrabCut.
  unseen_prototypes:
    - prototypes/imagenet_backpack.jpg

# A background is a path (.pcd: an organized cloud; a folder: its *_rgb/*_depth pairs) or
# {path: "COLOR,DEPTH", name, depth_units_per_metre} for an image pair (.ppm,.pgm: the NYU raw frame);
# path may be a list of pairs (one room's frames), fx/fy/cx/cy give a pair's intrinsics (pixels of the
# stored image), scale resizes the frames, and `negatives: all` writes every frame bare as well.
# The rooms/ (no backpack; depth in mm) are split by room: 5 rooms train, 4 unseen; left out are
# SUN 005 (no depth) and SUN 006 (a probable backpack on a desk that has no label).
backgrounds:
  train:
    - mosd-learn/learn1.pcd
    - mosd-learn/learn2.pcd
    - mosd-learn/learn4.pcd
    - mosd-learn/learn5.pcd
    - mosd-learn/learn7.pcd
    - mosd-learn/learn9.pcd
    - mosd-learn/learn11.pcd
    - mosd-learn/learn13.pcd
    - mosd-learn/learn14.pcd
    - mosd-learn/learn15.pcd
    - mosd-learn/learn16.pcd
    - mosd-learn/learn17.pcd
    - mosd-learn/learn18.pcd
    - mosd-learn/learn19.pcd
    - mosd-learn/learn20.pcd
    - mosd-learn/learn21.pcd
    - mosd-learn/learn22.pcd
    - mosd-learn/learn23.pcd
    - mosd-learn/learn24.pcd
    - mosd-learn/learn27.pcd
    - mosd-learn/learn29.pcd
    - mosd/test0.pcd
    - mosd/test5.pcd
    - mosd/test10.pcd
    - mosd/test16.pcd
    - mosd/test20.pcd
    - mosd/test24.pcd
    - mosd/test28.pcd
    - mosd/test31.pcd
    - pcl/office1.pcd
    - pcl/milk_cartoon_all_small_clorox.pcd
    - {path: pcl/grabber_sequences/tiff, name: grabber_tiff}   # 3 consecutive frames, kept together
    - {path: "nyu/NYU_color.ppm,nyu/NYU_depth.pgm", name: nyu}
    - {path: "rooms/sunrgbd-samples/rgb/001.jpg,rooms/sunrgbd-samples/depth/001.png", name: sun-bedroom1,
       fx: 529.5, fy: 529.5, cx: 365, cy: 265}
    - {path: "rooms/sunrgbd-samples/rgb/002.jpg,rooms/sunrgbd-samples/depth/002.png", name: sun-bedroom2,
       fx: 529.5, fy: 529.5, cx: 365, cy: 265}
    - {path: "rooms/sunrgbd-samples/rgb/003.jpg,rooms/sunrgbd-samples/depth/003.png", name: sun-bedroom3,
       fx: 529.5, fy: 529.5, cx: 365, cy: 265}
    - {path: "rooms/sunrgbd-samples/rgb/007.jpg,rooms/sunrgbd-samples/depth/007.png", name: sun-office-shelves,
       fx: 520.532, fy: 520.744, cx: 277.926, cy: 215.115}
    - {path: ["rooms/nyu-metric3d-demo/rgb/001.jpg,rooms/nyu-metric3d-demo/depth/001.png",
              "rooms/nyu-metric3d-demo/rgb/003.jpg,rooms/nyu-metric3d-demo/depth/003.png"],
       name: nyu-storage, fx: 518.858, fy: 519.470, cx: 325.582, cy: 253.736, negatives: all}
    - {path: "rooms/tui-nicr-kinect2-lounge/rgb/001.png,rooms/tui-nicr-kinect2-lounge/depth/001.png",
       name: lounge-kv2-512, fx: 365, fy: 365, cx: 256, cy: 212}
    - {path: "rooms/tui-nicr-kinect2-lounge/rgb/002.png,rooms/tui-nicr-kinect2-lounge/depth/002.png",
       name: lounge-kv2-1440, fx: 1060, fy: 1060, cx: 720, cy: 540, scale: 0.5}
  unseen:
    - mosd/test36.pcd
    - mosd/test40.pcd
    # mosd/test43.pcd is left out: it is not organized (170986 x 1 points), so it has no pixel grid to paste into
    - mosd/test48.pcd
    - mosd/test52.pcd
    - mosd/test55.pcd
    - mosd/test60.pcd
    - mosd/test64.pcd
    - pcl/five_people.pcd                    # corridor
    - pcl/region_growing_rgb_tutorial.pcd    # office floor
    - {path: "tum/TUM_color.png,tum/TUM_depth.png", name: tum, depth_units_per_metre: 5000}
    - {path: "rooms/sunrgbd-samples/rgb/004.jpg,rooms/sunrgbd-samples/depth/004.png", name: sun-bedroom4,
       fx: 529.5, fy: 529.5, cx: 365, cy: 265}
    - {path: "rooms/sunrgbd-samples/rgb/008.jpg,rooms/sunrgbd-samples/depth/008.png", name: sun-cubicles,
       fx: 525, fy: 525, cx: 319.5, cy: 239.5}   # intrinsics not stated; Open3D's PrimeSense default
    - {path: "rooms/nyu-metric3d-demo/rgb/002.jpg,rooms/nyu-metric3d-demo/depth/002.png", name: nyu-boiler,
       fx: 518.858, fy: 519.470, cx: 325.582, cy: 253.736}   # a tote bag, not a backpack
    - {path: [
              "rooms/7scenes-redkitchen-tsdf/rgb/001.jpg,rooms/7scenes-redkitchen-tsdf/depth/001.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/002.jpg,rooms/7scenes-redkitchen-tsdf/depth/002.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/003.jpg,rooms/7scenes-redkitchen-tsdf/depth/003.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/004.jpg,rooms/7scenes-redkitchen-tsdf/depth/004.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/005.jpg,rooms/7scenes-redkitchen-tsdf/depth/005.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/006.jpg,rooms/7scenes-redkitchen-tsdf/depth/006.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/007.jpg,rooms/7scenes-redkitchen-tsdf/depth/007.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/008.jpg,rooms/7scenes-redkitchen-tsdf/depth/008.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/009.jpg,rooms/7scenes-redkitchen-tsdf/depth/009.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/010.jpg,rooms/7scenes-redkitchen-tsdf/depth/010.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/011.jpg,rooms/7scenes-redkitchen-tsdf/depth/011.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/012.jpg,rooms/7scenes-redkitchen-tsdf/depth/012.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/013.jpg,rooms/7scenes-redkitchen-tsdf/depth/013.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/014.jpg,rooms/7scenes-redkitchen-tsdf/depth/014.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/015.jpg,rooms/7scenes-redkitchen-tsdf/depth/015.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/016.jpg,rooms/7scenes-redkitchen-tsdf/depth/016.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/017.jpg,rooms/7scenes-redkitchen-tsdf/depth/017.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/018.jpg,rooms/7scenes-redkitchen-tsdf/depth/018.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/019.jpg,rooms/7scenes-redkitchen-tsdf/depth/019.png",
              "rooms/7scenes-redkitchen-tsdf/rgb/020.jpg,rooms/7scenes-redkitchen-tsdf/depth/020.png"],
       name: 7scenes-kitchen, fx: 585, fy: 585, cx: 320, cy: 240, negatives: all}   # 20 views of one room
